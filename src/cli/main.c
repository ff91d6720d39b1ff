/* pendulum — the command line as the module runs it: one table of
 * commands, one command context (cli.h) built here and handed to each.
 * `pendulum --version` and `pendulum compare` never reach this file: the
 * light launcher (launcher.c) runs them without loading the module. */
#include <errno.h>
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
        .out       = stdout,
        .err       = stderr,
    };
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(name, commands[i].name) != 0) continue;
        int rc = commands[i].fn(&cli, argc - 1, argv + 1);
        if (commands[i].draws) pdr_text_release_globals();
        return rc;
    }
    fprintf(stderr, "pendulum: unknown command '%s'\n\n%s", name, usage_main);
    return PD_EXIT_INPUT;
}
