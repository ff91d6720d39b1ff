/* pendulum — the command line as the module runs it: one table of
 * commands, one command context (cli.h) built here and handed to each.
 * `pendulum --version` and `pendulum compare` never reach this file: the
 * light launcher (launcher.c) runs them without loading the module. */
#define _GNU_SOURCE  // pthread_setattr_default_np
#include <errno.h>
#include <glib.h>
#include <malloc.h>
#include <pthread.h>
#include <sys/resource.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/cmd_plot.h"
#include "cli/cmd_run.h"
#include "cli/cmd_scenario.h"
#include "cli/cmd_study.h"
#include "cli/cmd_sweep.h"
#include "pd_config.h"
#include "plot/text.h"

/* The one piece of process state: a signal handler can only talk through a
 * static flag.  Everything else is passed down explicitly. */
static volatile sig_atomic_t g_interrupted;

static void on_stop(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

/* Whatever a command printed must have reached stdout (`>/dev/full`),
 * whichever way it returned. */
static void check_stdout(void)
{
    pd_cli c = { .out = stdout, .err = stderr };
    if (pd_cli_check_stdout(&c)) _exit(PD_EXIT_OUTPUT);
}

/* GLib ends the process on what it cannot recover from (g_error): a thread
 * that cannot be created, memory that cannot be had -- under an
 * address-space limit, inside Pango or GIO.  That is a trap with a core, not
 * an exit; this writer says what happened and exits as memory running out
 * mid-run does (4), before GLib's abort.  Other levels go to GLib's writer. */
static GLogWriterOutput on_glib_log(GLogLevelFlags level, const GLogField* fields, gsize n, gpointer user)
{
    if (level & G_LOG_LEVEL_ERROR) {
        const char* msg = "";
        for (gsize i = 0; i < n; i++)
            if (strcmp(fields[i].key, "MESSAGE") == 0 && fields[i].length < 0) msg = fields[i].value;
        fprintf(stderr, "pendulum: out of memory or threads (GLib: %s); lower -j or the sizes, or raise the "
                "address-space limit\n", msg);
        _exit(PD_EXIT_RENDER);
    }
    return g_log_writer_default(level, fields, n, user);
}

/* A library that gives up on memory aborts (LLVM in Mesa's llvmpipe:
 * "LLVM ERROR: out of memory"; libstdc++'s bad_alloc): the words it printed
 * stand, and the exit is memory running out mid-run (4), not a core. */
static void on_abort(int sig)
{
    (void)sig;
    static const char msg[] = "pendulum: a library aborted (the line above says why; under a memory limit "
                              "that is memory running out): lower -j or the sizes, or raise the limit\n";
    ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)w;
    _exit(PD_EXIT_RENDER);
}

/* Under an address-space limit (ulimit -v) address space, not memory, is
 * what runs out first: every thread reserves a stack of RLIMIT_STACK (8 MiB)
 * and glibc a 64 MiB heap arena per thread that mallocs -- Mesa's llvmpipe,
 * Pango, the encoder and the workers together reserved ~1 GB for a default
 * run that touches 175 MB.  With a limit set: two arenas and 1 MiB stacks
 * (none of the threads recurses deeply).  Without one nothing changes. */
static void fit_address_space(void)
{
    struct rlimit rl;
    if (getrlimit(RLIMIT_AS, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return;
    mallopt(M_ARENA_MAX, 2);
    pthread_attr_t a;
    if (pthread_attr_init(&a) == 0) {
        if (pthread_attr_setstacksize(&a, 1 << 20) == 0) pthread_setattr_default_np(&a);
        pthread_attr_destroy(&a);
    }
}

static const char usage_main[] =
    "Usage: pendulum COMMAND [OPTIONS]\n"
    "\n"
    "A double pendulum (a chain of N links) in nonminimal cartesian coordinates,\n"
    "integrated as a stabilized index-1 DAE with SUNDIALS IDA.\n"
    "\n"
    "Commands:\n"
    "  run [SCENARIO.ini]        simulate; write trajectory.csv, summary.json,\n"
    "                            figures, report.pdf, frames and animation.mp4\n"
    "  compare EXPECTED ACTUAL   compare PNG images, directories or videos (CI)\n"
    "  scenario [NAME|--keys]    print the default scenario with every key, or an example\n"
    "  sweep SWEEP.ini           many runs with keys varied, on all cores or sharded\n"
    "  study KIND [SCENARIO.ini] formulations side by side, work-precision (see study --help)\n"
    "  plot DIR1 DIR2 ...        finished runs overlaid: diagnostics, energy, path\n"
    "\n"
    "Options:\n"
    "  -h, --help                this text (`pendulum COMMAND --help` for a command)\n"
    "  -V, --version             print the version and the build (version-gCOMMIT)\n"
    "\n"
    "Exit codes: 0 ok, 1 difference found (compare), 2 bad input or usage,\n"
    "3 solver failure (partial result kept), 4 rendering/encoding failure,\n"
    "5 output error (disk full, I/O error), 130 interrupted (SIGINT, SIGTERM, SIGHUP).\n";

static const struct command {
    const char* name;
    int       (*fn)(pd_cli* cli, int argc, char** argv);
    int         draws;  // uses the font: release fontconfig's caches after it
} commands[] = {
    { "run",      pd_cmd_run,      1 },
    { "scenario", pd_cmd_scenario, 0 },
    { "sweep",    pd_cmd_sweep,    1 },
    { "study",    pd_cmd_study,    1 },
    { "plot",     pd_cmd_plot,     1 },
};

/* The whole command line; the light launcher (launcher.c) calls it from
 * the module for every command it does not run itself. */
int pd_main(int argc, char** argv);
int pd_main(int argc, char** argv)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    // SIGTERM is a cluster's preemption, SIGHUP a closed terminal: both stop
    // every command as SIGINT does, with what is complete kept.
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    // Past the file-size limit a write fails with EFBIG (an output error,
    // exit 5) instead of the signal killing the process mid-file.
    signal(SIGXFSZ, SIG_IGN);
    g_log_set_writer_func(on_glib_log, NULL, NULL);
    fit_address_space();
    struct sigaction ab;
    memset(&ab, 0, sizeof ab);
    ab.sa_handler = on_abort;
    ab.sa_flags = SA_RESETHAND;
    sigaction(SIGABRT, &ab, NULL);
    atexit(check_stdout);
    // The launcher blocks these while it loads this module (launcher.c).
    sigset_t intr;
    sigemptyset(&intr);
    sigaddset(&intr, SIGINT);
    sigaddset(&intr, SIGTERM);
    sigaddset(&intr, SIGHUP);
    sigprocmask(SIG_UNBLOCK, &intr, NULL);
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 2) {
        fputs(usage_main, stderr);
        return PD_EXIT_INPUT;
    }
    const char* name = argv[1];
    if (!strcmp(name, "--help") || !strcmp(name, "-h") || !strcmp(name, "help")) {
        fputs(usage_main, stdout);
        return 0;
    }
    const char* font = getenv("PENDULUM_FONT_FILE");
    pd_cli cli = {
        .cmd       = name,
        .font_file = font && font[0] ? font : PD_FONT_FILE,
        .cancel    = &g_interrupted,
        .out       = pd_cli_escaping(stdout),
        .err       = pd_cli_escaping(stderr),
    };
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(name, commands[i].name) != 0) continue;
        int rc = commands[i].fn(&cli, argc - 1, argv + 1);
        if (commands[i].draws) pdr_text_release_globals();
        if (cli.out != stdout) fclose(cli.out);
        if (cli.err != stderr) fclose(cli.err);
        return rc;
    }
    fprintf(stderr, "pendulum: unknown command '%s'\n\n%s", name, usage_main);
    return PD_EXIT_INPUT;
}
