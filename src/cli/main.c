/* pendulum — command line: `run` simulates and writes data, figures and the
 * animation; `compare` checks images and videos for CI.  Exit codes
 * (DESIGN.md): 0 ok, 1 comparison found a difference, 2 bad input or usage,
 * 3 solver failure (partial result kept), 4 rendering or encoding failure,
 * 5 output error (disk full, I/O, standard output unwritable), 130
 * interrupted (SIGINT, SIGTERM, SIGHUP). */
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cmd_compare.h"
#include "cli/cmd_scenario.h"
#include "cli/cmd_sweep.h"
#include "cli/cmd_study.h"
#include "cli/cmd_plot.h"
#include "pd_config.h"
#include "pd_error.h"
#include "pipeline/pipeline.h"
#include "scenario/scenario.h"
#include "plot/text.h"

enum { EXIT_DIFF = 1, EXIT_INPUT = 2, EXIT_SOLVER = 3, EXIT_RENDER = 4, EXIT_OUTPUT = 5,
       EXIT_INTERRUPTED = 130 };

/* The one piece of process state: a signal handler can only talk through a
 * static flag.  Everything else is passed down explicitly. */
static volatile sig_atomic_t g_interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

/* Whatever a command printed must have reached stdout (`>/dev/full`). */
static void check_stdout(void)
{
    errno = 0;
    int flush_failed = fflush(stdout) != 0;
    int e = errno;
    if (flush_failed || ferror(stdout)) {
        // An earlier failed write leaves only the error flag, not its cause.
        fprintf(stderr, "pendulum: cannot write to standard output: %s\n",
                flush_failed && e ? strerror(e) : "a write failed");
        _exit(EXIT_OUTPUT);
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
    "  -V, --version             print the version\n"
    "\n"
    "Exit codes: 0 ok, 1 difference found (compare), 2 bad input or usage,\n"
    "3 solver failure (partial result kept), 4 rendering/encoding failure,\n"
    "5 output error (disk full, I/O error), 130 interrupted (SIGINT, SIGTERM, SIGHUP).\n";

static const char usage_run[] =
    "Usage: pendulum run [SCENARIO.ini] [-o DIR] [--set SECTION.KEY=VALUE]... [-f LIST]\n"
    "                    [--no-frames] [--no-video] [--no-figures] [-q]\n"
    "\n"
    "Without SCENARIO.ini the embedded default runs (the published example;\n"
    "`pendulum scenario` prints it with every key, `pendulum scenario --list`\n"
    "names the installed examples, in " PD_DATADIR "/scenarios).\n"
    "\n"
    "  -o, --output DIR          output directory (default [output] dir = out)\n"
    "  -s, --set S.K=V           override one scenario value, e.g. --set solver.tf=5;\n"
    "                            applied in order after the file\n"
    "                            (`pendulum scenario --keys` lists the keys)\n"
    "  -f, --format LIST         figure formats, comma list of png,svg,pdf (or none)\n"
    "      --no-frames           do not write PNG frames\n"
    "      --no-video            do not write animation.mp4\n"
    "      --no-figures          do not draw figures or report.pdf\n"
    "  -q, --quiet               print nothing but errors\n"
    "  -h, --help                this text\n"
    "\n"
    "Environment: PENDULUM_FONT_FILE replaces the configured font file\n"
    "(" PD_FONT_FILE ").\n";

/* The option getopt_long() stopped at, named: c is ':' for a missing value
 * (optstring starts with ':'), '?' for an unknown option. */
static void bad_option(const char* cmd, int c, char** argv)
{
    const char* arg = argv[optind - 1];
    if (c == ':')
        fprintf(stderr, "pendulum %s: option '%s' needs a value (see pendulum %s --help)\n", cmd,
                arg, cmd);
    else if (optopt && strncmp(arg, "--", 2) != 0)
        fprintf(stderr, "pendulum %s: unknown option '-%c' (see pendulum %s --help)\n", cmd,
                optopt, cmd);
    else
        fprintf(stderr, "pendulum %s: unknown option '%.*s' (see pendulum %s --help)\n", cmd,
                (int)strcspn(arg, "="), arg, cmd);
}

typedef struct run_options {
    const char*  scenario_path;  // NULL = embedded default
    int          nset;           // overrides
    const char** set;            // "section.key=value" (nset)
    int          quiet;
    int          figures;        // draw figures and report.pdf
} run_options;

static int exit_code(int rc)
{
    switch (rc) {
    case PD_OK:              return 0;
    case PD_ERR_INPUT:       return EXIT_INPUT;
    case PD_ERR_SOLVER:      return EXIT_SOLVER;
    case PD_ERR_INTERRUPTED: return EXIT_INTERRUPTED;
    case PD_ERR_OUTPUT:      return EXIT_OUTPUT;
    default:                 return EXIT_RENDER;
    }
}

static int run_main(const run_options* o)
{
    char err[1024] = "";
    pd_scenario sc;
    pd_pipeline_result res;
    int rc = pd_scenario_default(&sc);
    if (rc == 0) rc = pd_scenario_load(&sc, o->scenario_path, err, sizeof err);
    for (int i = 0; rc == 0 && i < o->nset; i++) rc = pd_scenario_set(&sc, o->set[i], err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&sc, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "pendulum: %s\n", err[0] ? err : "out of memory");
    } else {
        pd_pipeline_settings ps;
        pd_pipeline_default_settings(&ps);
        ps.figures = o->figures;
        ps.progress = !o->quiet;
        ps.log = o->quiet ? NULL : stdout;
        ps.errlog = stderr;
        ps.cancel = &g_interrupted;
        const char* font = getenv("PENDULUM_FONT_FILE");
        if (font && font[0]) ps.font_file = font;
        rc = pd_pipeline_run(&sc, &ps, &res, err, sizeof err);
        pd_pipeline_result_free(&res);
    }
    pd_scenario_free(&sc);
    return exit_code(rc);
}

static int cmd_run(int argc, char** argv)
{
    static const struct option opts[] = {
        { "output", required_argument, NULL, 'o' }, { "set", required_argument, NULL, 's' },
        { "format", required_argument, NULL, 'f' }, { "no-frames", no_argument, NULL, 'F' },
        { "no-video", no_argument, NULL, 'v' },     { "no-figures", no_argument, NULL, 'G' },
        { "quiet", no_argument, NULL, 'q' },        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    run_options o = { .figures = 1 };
    // Every override in the order given, the short options as the
    // "section.key=value" they stand for; the strings live until the run ends.
    char** own = calloc((size_t)argc, sizeof(char*));
    o.set = calloc((size_t)argc, sizeof(char*));
    int nown = 0, rc = EXIT_INPUT, c;
    if (!own || !o.set) goto done;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:s:f:qh", opts, NULL)) != -1) {
        const char* key = NULL;
        const char* val = "";
        switch (c) {
        case 'o': key = "output.dir"; val = optarg; break;
        case 'f': key = "output.formats"; val = optarg; break;
        case 'F': key = "output.frames"; val = "false"; break;
        case 'v': key = "output.video"; val = "false"; break;
        case 's': o.set[o.nset++] = optarg; continue;
        case 'G': o.figures = 0; continue;
        case 'q': o.quiet = 1; continue;
        case 'h': fputs(usage_run, stdout); rc = 0; goto done;
        default:
            bad_option("run", c, argv);
            goto done;
        }
        size_t n = strlen(key) + strlen(val) + 2;
        if (!(own[nown] = malloc(n))) goto done;
        snprintf(own[nown], n, "%s=%s", key, val);
        o.set[o.nset++] = own[nown++];
    }
    if (argc - optind > 1) {
        fprintf(stderr, "pendulum run: more than one scenario given ('%s', '%s')\n", argv[optind], argv[optind + 1]);
        goto done;
    }
    if (optind < argc) o.scenario_path = argv[optind];
    rc = run_main(&o);
done:
    for (int i = 0; i < nown; i++) free(own[i]);
    free(own);
    free((void*)o.set);
    return rc;
}

/* The whole command line; the light launcher (launcher.c) calls it from
 * the module for every command it does not run itself. */
int pd_main(int argc, char** argv);
int pd_main(int argc, char** argv)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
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
        return EXIT_INPUT;
    }
    const char* cmd = argv[1];
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
        printf("pendulum %s\n", PD_VERSION);
        return 0;
    }
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        fputs(usage_main, stdout);
        return 0;
    }
    if (!strcmp(cmd, "run")) {
        int rc = cmd_run(argc - 1, argv + 1);
        pdr_text_release_globals();
        return rc;
    }
    if (!strcmp(cmd, "compare")) return pd_cmd_compare(argc - 1, argv + 1);
    if (!strcmp(cmd, "scenario")) return pd_cmd_scenario(argc - 1, argv + 1);
    if (!strcmp(cmd, "sweep")) return pd_cmd_sweep(argc - 1, argv + 1);
    if (!strcmp(cmd, "study")) {
        int rc = pd_cmd_study(argc - 1, argv + 1, &g_interrupted);
        pdr_text_release_globals();
        return rc;
    }
    if (!strcmp(cmd, "plot")) { int rc = pd_cmd_plot(argc - 1, argv + 1); pdr_text_release_globals(); return rc; }
    fprintf(stderr, "pendulum: unknown command '%s'\n\n%s", cmd, usage_main);
    return EXIT_INPUT;
}
