/* pd_error — the vocabulary of failure for src/.
 *
 * Functions of src/ return 0 or a PD_ERR_* class and write the words into a
 * message buffer.  The classes lie below -4095 (Linux's MAX_ERRNO), so a
 * class is never mistaken for the -errno that render/ and libc-level code
 * return unflattened.  An errno becomes a class in one place only,
 * pd_err_from_errno(): the same cause is the same class in every command,
 * and src/cli/cli.h maps each class to its one exit code and its words.
 */
#ifndef PD_ERROR_H
#define PD_ERROR_H

#include <errno.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

enum pd_error {
    PD_OK              = 0,
    PD_ERR_INPUT       = -10002,  // bad scenario, option or path; nothing was written
    PD_ERR_SOLVER      = -10003,  // the integration stopped; the partial result is kept
    PD_ERR_RENDER      = -10004,  // GL, Cairo, PNG or encoder failure
    PD_ERR_NOMEM       = -10005,  // memory ran out while running (budgets are input checks)
    PD_ERR_OUTPUT      = -10006,  // an output could not be written after the checks passed
    PD_ERR_INTERRUPTED = -10130,  // SIGINT, SIGTERM or SIGHUP
};

/* A class (PD_ERR_*), as opposed to a -errno. */
static inline int pd_err_is_class(int rc)
{
    return rc <= PD_ERR_INPUT && rc >= PD_ERR_INTERRUPTED;
}

/* The class of an errno: the disk, the quota, the file-size limit, the
 * device or a read-only file system failing a write is an output error;
 * ENOMEM is memory; a cancelled call is an interruption; anything else
 * (missing, unreadable or misnamed paths, locks held) is the user's input. */
static inline int pd_err_from_errno(int errnum)
{
    switch (errnum) {
    case ENOSPC: case EDQUOT: case EFBIG: case EIO: case EROFS: case EPIPE: case ENXIO:
        return PD_ERR_OUTPUT;
    case ENOMEM:
        return PD_ERR_NOMEM;
    case EINTR: case ECANCELED:
        return PD_ERR_INTERRUPTED;
    default:
        return PD_ERR_INPUT;
    }
}

/* The class of what a render/ call returned (0 or -errno): output errors
 * and memory as pd_err_from_errno(), anything else a rendering failure. */
static inline int pd_err_from_render(int rc)
{
    if (rc >= 0 || pd_err_is_class(rc)) return rc;
    int c = pd_err_from_errno(-rc);
    return c == PD_ERR_OUTPUT || c == PD_ERR_NOMEM ? c : PD_ERR_RENDER;
}

/* err = "<printf(fmt, ...)>: <strerror(errnum)>", keeping the errno's own
 * words ("File too large", not "Input/output error"); returns its class. */
static inline int pd_err_errno(int errnum, char* err, size_t errlen, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));
static inline int pd_err_errno(int errnum, char* err, size_t errlen, const char* fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
        if (n >= 0 && (size_t)n < errlen) snprintf(err + n, errlen - (size_t)n, ": %s", strerror(errnum));
    }
    return pd_err_from_errno(errnum);
}

#endif
