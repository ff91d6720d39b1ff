/* cli — what every command shares, built once by main.c and handed to each.
 *
 * The exit table: the one map from what a call returned (0, a PD_ERR_*
 * class of pd_error.h, or a -errno) to the process's exit code and the
 * class's words, so the same cause exits the same way in every command.
 * The command context: the font (PENDULUM_FONT_FILE, else the build's),
 * the cancel flag that SIGINT, SIGTERM and SIGHUP set, -q, the output and
 * message streams, and the one progress printer.  Only src/cli touches the
 * process; everything below gets these as arguments.
 */
#ifndef PD_CLI_H
#define PD_CLI_H

#include <signal.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdio.h>

enum pd_exit {
    PD_EXIT_OK          = 0,
    PD_EXIT_DIFF        = 1,    // compare found a difference
    PD_EXIT_INPUT       = 2,    // bad input or usage; nothing was written
    PD_EXIT_SOLVER      = 3,    // the solver stopped; the partial result is kept
    PD_EXIT_RENDER      = 4,    // rendering or encoding failed (or memory ran out)
    PD_EXIT_OUTPUT      = 5,    // an output could not be written (disk, quota, size limit)
    PD_EXIT_INTERRUPTED = 130,  // SIGINT, SIGTERM or SIGHUP
};

typedef struct pd_cli {
    const char*                  cmd;        // the command's name, for messages ("run")
    const char*                  font_file;  // PENDULUM_FONT_FILE if set, else PD_FONT_FILE
    const volatile sig_atomic_t* cancel;     // non-zero once a stop signal arrived (NULL: none)
    int                          quiet;      // -q: nothing but errors
    FILE*                        out;        // results and the run's log (stdout)
    FILE*                        err;        // messages (stderr)
    char                         font_used[512];  // the resolved font (pd_cli_font), "" = not yet
    double                       shown_at;   // s, monotonic, of the last progress line
    double                       begun_at;   // s, monotonic, of the first progress call
    int                          shown;      // a progress line is on the terminal
} pd_cli;

/* The exit code of rc: 0, a PD_ERR_* class, a -errno (classed by
 * pd_err_from_errno) or a positive exit code, which passes through. */
int         pd_cli_exit(int rc);
/* The class's words: "bad input", "solver failure", "output error", … */
const char* pd_cli_exit_words(int code);
/* Prints "pendulum CMD: MSG" (or the class's words when msg is empty) on the
 * message stream and returns pd_cli_exit(rc). */
int         pd_cli_fail(const pd_cli* c, int rc, const char* msg);

/* The font file the command draws with (src/cli/font.c; not in the light
 * launcher): font_file when it loads, else fontconfig's DejaVu Sans with a
 * warning on the message stream, once per context.  NULL, with err set,
 * when neither loads. */
const char* pd_cli_font(pd_cli* c, char* err, size_t errlen);
/* The one way text that may quote a name reaches a terminal: printf into o
 * with every byte that could steer a terminal escaped as \xHH — C0 controls
 * (ESC, CR, BS, tab, a newline inside a name) and DEL, the C1 controls
 * U+0080..U+009F (CSI and friends), and bytes that are not valid UTF-8.
 * Only a newline ending the formatted text stays a newline.  Backslashes are
 * left as they are.  (JSON, XML and HTML outputs escape by their own rules.)
 * Returns what vfprintf would, or -1. */
int         pd_cli_textf(FILE* o, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
/* A stream writing into `to` with the same escapes for everything but line
 * structure (newline, carriage return, tab pass): the command context's out
 * and err, so what the layers below print (the run directory they name)
 * cannot steer the terminal either.  Unbuffered; `to` itself if it cannot
 * be made. */
FILE*       pd_cli_escaping(FILE* to);
int         pd_cli_vtextf(FILE* o, const char* fmt, va_list ap);

/* The one progress printer, for pd_progress_fn: an updating line on the
 * message stream when it is a terminal and not -q, ten updates a second;
 * final != 0 prints the line whatever the time and ends it. */
void        pd_cli_progress(void* cli, const char* line, int final);
/* The option getopt_long() stopped at, named: ch is ':' for a missing value
 * (optstring starts with ':'), '?' for an unknown option. */
void        pd_cli_bad_option(const pd_cli* c, int ch, char** argv);
/* Whatever the command printed has reached standard output (`>/dev/full`)?
 * 0, or "pendulum CMD: cannot write to standard output: …" and
 * PD_EXIT_OUTPUT. */
int         pd_cli_check_stdout(const pd_cli* c);
/* Whether progress lines would show (a terminal, not -q). */
int         pd_cli_progress_on(const pd_cli* c);

#endif
