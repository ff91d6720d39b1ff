#define _GNU_SOURCE  // fopencookie
#include "cli/cli.h"

#include <getopt.h>
#include <stdarg.h>
#include <stdlib.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pd_error.h"

/* One row per class: the same cause exits with the same code and is named
 * with the same words by every command (doc/ARCHITECTURE.md). */
static const struct {
    int         err;    // PD_ERR_* class
    int         code;   // enum pd_exit
    const char* words;
} exit_table[] = {
    { PD_OK,              PD_EXIT_OK,          "ok" },
    { PD_ERR_INPUT,       PD_EXIT_INPUT,       "bad input" },
    { PD_ERR_SOLVER,      PD_EXIT_SOLVER,      "solver failure" },
    { PD_ERR_RENDER,      PD_EXIT_RENDER,      "rendering failure" },
    { PD_ERR_NOMEM,       PD_EXIT_RENDER,      "out of memory" },
    { PD_ERR_OUTPUT,      PD_EXIT_OUTPUT,      "output error" },
    { PD_ERR_INTERRUPTED, PD_EXIT_INTERRUPTED, "interrupted" },
};
enum { NROW = sizeof exit_table / sizeof exit_table[0] };

int pd_cli_exit(int rc)
{
    if (rc > 0) return rc;
    int cls = pd_err_is_class(rc) || rc == 0 ? rc : pd_err_from_errno(-rc);
    for (int i = 0; i < NROW; i++)
        if (exit_table[i].err == cls) return exit_table[i].code;
    return PD_EXIT_RENDER;  // a class added to pd_error.h without a row
}

const char* pd_cli_exit_words(int code)
{
    if (code == PD_EXIT_DIFF) return "difference found";
    for (int i = 0; i < NROW; i++)
        if (exit_table[i].code == code) return exit_table[i].words;
    return "failure";
}

int pd_cli_fail(const pd_cli* c, int rc, const char* msg)
{
    int code = pd_cli_exit(rc);
    if (c->err) {
        const char* what = msg && msg[0] ? msg : pd_cli_exit_words(code);
        pd_cli_textf(c->err, "pendulum%s%s: %s\n", c->cmd ? " " : "", c->cmd ? c->cmd : "", what);
    }
    return code;
}

/* Length of the valid UTF-8 sequence at s (n bytes left) that is not a C1
 * control, or 0. */
static int utf8_printable(const unsigned char* s, size_t n)
{
    unsigned c = s[0];
    int len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
    if (!len || (size_t)len > n) return 0;
    unsigned cp = c & (0x7f >> len);
    for (int i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80) return 0;
        cp = cp << 6 | (s[i] & 0x3f);
    }
    static const unsigned min[5] = { 0, 0, 0x80, 0x800, 0x10000 };
    if (cp < min[len] || cp > 0x10ffff || (cp >= 0xd800 && cp < 0xe000)) return 0;
    if (cp < 0xa0) return 0;  // C1 controls
    return len;
}

int pd_cli_vtextf(FILE* o, const char* fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    char* s = n < 0 ? NULL : malloc((size_t)n + 1);
    if (!s) return -1;
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    const unsigned char* u = (const unsigned char*)s;
    for (size_t i = 0; i < (size_t)n;) {
        unsigned c = u[i];
        int len = c >= 0x80 ? utf8_printable(u + i, (size_t)n - i) : (c >= 0x20 && c != 0x7f);
        if (c == '\n' && i + 1 == (size_t)n) len = 1;
        if (len) {
            fwrite(u + i, 1, (size_t)len, o);
            i += (size_t)len;
        } else {
            fprintf(o, "\\x%02x", c);
            i++;
        }
    }
    free(s);
    return n;
}

/* The escaping stream: what pd_cli_vtextf does, over any text a layer below
 * prints through the command's streams (the pipeline's summary, the run
 * directory it names).  Line structure stays (newline, carriage return for
 * the progress line, tab); ESC and the other controls, DEL, C1 and invalid
 * UTF-8 become \xHH.  A sequence cut by a write waits for the next one. */
typedef struct esc_stream {
    FILE*         to;
    unsigned char carry[4];  // an incomplete UTF-8 sequence (nc bytes)
    size_t        nc;
} esc_stream;

static void esc_put(esc_stream* e, const unsigned char* u, size_t n, int final)
{
    for (size_t i = 0; i < n;) {
        unsigned c = u[i];
        if (c >= 0x80) {
            size_t want = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 1;
            if (!final && want > 1 && n - i < want) {
                memcpy(e->carry, u + i, n - i);
                e->nc = n - i;
                return;
            }
        }
        int len = c >= 0x80 ? utf8_printable(u + i, n - i)
                            : (c >= 0x20 && c != 0x7f) || c == '\n' || c == '\r' || c == '\t';
        if (len) {
            fwrite(u + i, 1, (size_t)len, e->to);
            i += (size_t)len;
        } else {
            fprintf(e->to, "\\x%02x", c);
            i++;
        }
    }
}

static ssize_t esc_write(void* cookie, const char* buf, size_t size)
{
    esc_stream* e = cookie;
    if (e->nc) {
        // The carried bytes and what completes them, then the rest.
        unsigned char head[8];
        size_t take = size < 4 ? size : 4, n = e->nc;
        memcpy(head, e->carry, n);
        memcpy(head + n, buf, take);
        e->nc = 0;
        size_t lead = n;
        unsigned c = head[0];
        size_t want = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : 2;
        size_t use = want > n ? want - n : 0;
        if (use > take) use = take;
        esc_put(e, head, lead + use, 1);
        buf += use;
        size -= use;
        if (ferror(e->to)) return -1;
        esc_put(e, (const unsigned char*)buf, size, 0);
        return ferror(e->to) ? -1 : (ssize_t)(size + use);
    }
    esc_put(e, (const unsigned char*)buf, size, 0);
    return ferror(e->to) ? -1 : (ssize_t)size;
}

static int esc_close(void* cookie)
{
    esc_stream* e = cookie;
    if (e->nc) esc_put(e, e->carry, e->nc, 1);
    fflush(e->to);
    free(e);
    return 0;
}

FILE* pd_cli_escaping(FILE* to)
{
    esc_stream* e = calloc(1, sizeof *e);
    if (!e) return to;
    e->to = to;
    cookie_io_functions_t io = { .read = NULL, .write = esc_write, .seek = NULL, .close = esc_close };
    FILE* f = fopencookie(e, "w", io);
    if (!f) {
        free(e);
        return to;
    }
    // Unbuffered: every write lands in `to` at once, in order with what
    // goes there directly, and its errors show on `to` (check_stdout).
    setvbuf(f, NULL, _IONBF, 0);
    return f;
}

int pd_cli_textf(FILE* o, const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = pd_cli_vtextf(o, fmt, ap);
    va_end(ap);
    return n;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int pd_cli_check_stdout(const pd_cli* c)
{
    errno = 0;
    // c->out may be the escaping stream over stdout (pd_cli_escaping): its
    // bytes wait in stdout's buffer, and stdout's error is the one to report.
    int flush_failed = fflush(c->out) != 0 || (c->out != stdout && fflush(stdout) != 0);
    int e = errno;
    if (!flush_failed && !ferror(c->out) && !ferror(stdout)) return 0;
    // An earlier failed write leaves only the error flag, not its cause.
    fprintf(c->err, "pendulum%s%s: cannot write to standard output: %s\n", c->cmd ? " " : "",
            c->cmd ? c->cmd : "", flush_failed && e ? strerror(e) : "a write failed");
    clearerr(c->out);
    clearerr(stdout);
    return PD_EXIT_OUTPUT;
}

int pd_cli_progress_on(const pd_cli* c)
{
    // err is usually the escaping stream over stderr (no descriptor of its own).
    int fd = c->err ? fileno(c->err) : -1;
    return !c->quiet && c->err && isatty(fd >= 0 ? fd : STDERR_FILENO);
}

void pd_cli_progress(void* cli, const char* line, int final)
{
    pd_cli* c = cli;
    if (!pd_cli_progress_on(c)) return;
    double now = now_s();
    if (!c->begun_at) c->begun_at = now;
    // Short stages print nothing; long ones a line ten times a second.
    if (!final && (now - c->begun_at < 0.2 || now - c->shown_at < 0.1)) return;
    if (line) {
        fprintf(c->err, "\r%s   ", line);
        c->shown = 1;
        c->shown_at = now;
    }
    if (final) {
        if (c->shown) fputc('\n', c->err);
        c->shown = 0;
        c->begun_at = 0;
    }
    fflush(c->err);
}

void pd_cli_bad_option(const pd_cli* c, int ch, char** argv)
{
    const char* arg = argv[optind - 1];
    const char* cmd = c->cmd;
    if (ch == ':')
        pd_cli_textf(c->err, "pendulum %s: option '%s' needs a value (see pendulum %s --help)\n", cmd,
                arg, cmd);
    else if (optopt && strncmp(arg, "--", 2) != 0)
        pd_cli_textf(c->err, "pendulum %s: unknown option '-%c' (see pendulum %s --help)\n", cmd,
                optopt, cmd);
    else
        pd_cli_textf(c->err, "pendulum %s: unknown option '%.*s' (see pendulum %s --help)\n", cmd,
                (int)strcspn(arg, "="), arg, cmd);
}
