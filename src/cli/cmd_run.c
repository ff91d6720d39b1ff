/* cmd_run — `pendulum run [SCENARIO.ini] [-o DIR] [--set S.K=V]... [-f LIST]
 * [--no-frames] [--no-video] [--no-figures] [-q]`: one run through
 * pipeline.h with the command context's font, cancel flag and progress
 * printer.  argv[0] is "run".  Returns the exit code (cli.h's table). */
#include "cli/cmd_run.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pd_config.h"
#include "pd_error.h"
#include "pipeline/pipeline.h"
#include "sweep/sweep.h"
#include "scenario/scenario.h"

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

typedef struct run_options {
    const char*  scenario_path;  // NULL = embedded default
    int          nset;           // overrides
    const char** set;            // "section.key=value" (nset)
    int          quiet;
    int          figures;        // draw figures and report.pdf
} run_options;

static int run_main(pd_cli* cli, const run_options* o)
{
    char err[1024] = "";
    pd_scenario sc;
    pd_pipeline_result res;
    int rc = pd_scenario_default(&sc);
    if (rc == 0) rc = pd_scenario_load(&sc, o->scenario_path, err, sizeof err);
    for (int i = 0; rc == 0 && i < o->nset; i++) rc = pd_scenario_set(&sc, o->set[i], err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&sc, err, sizeof err);
    if (rc < 0) {
        // the scenario's messages name file, key and value; no command prefix (as before)
        fprintf(cli->err, "pendulum: %s\n", err[0] ? err : pd_cli_exit_words(pd_cli_exit(rc)));
    } else {
        pd_pipeline_settings ps;
        pd_pipeline_default_settings(&ps);
        ps.figures = o->figures;
        if (!o->quiet) {
            ps.progress = pd_cli_progress;
            ps.progress_user = cli;
        }
        ps.log = o->quiet ? NULL : cli->out;
        ps.errlog = cli->err;
        ps.cancel = cli->cancel;
        ps.font_file = cli->font_file;
        // The ensemble animation's runs on the sweep's worker pool, one
        // thread per core.
        long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
        ps.parallel = pd_sweep_parallel;
        ps.jobs = ncpu > 0 ? (int)ncpu : 1;
        rc = pd_pipeline_run(&sc, &ps, &res, err, sizeof err);
        pd_pipeline_result_free(&res);
    }
    pd_scenario_free(&sc);
    return pd_cli_exit(rc);
}

int pd_cmd_run(pd_cli* cli, int argc, char** argv)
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
    int nown = 0, rc = PD_EXIT_INPUT, c;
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
        case 'q': o.quiet = cli->quiet = 1; continue;
        case 'h': fputs(usage_run, cli->out); rc = 0; goto done;
        default:
            pd_cli_bad_option(cli, c, argv);
            goto done;
        }
        size_t n = strlen(key) + strlen(val) + 2;
        if (!(own[nown] = malloc(n))) goto done;
        snprintf(own[nown], n, "%s=%s", key, val);
        o.set[o.nset++] = own[nown++];
    }
    if (argc - optind > 1) {
        fprintf(cli->err, "pendulum run: more than one scenario given ('%s', '%s')\n", argv[optind], argv[optind + 1]);
        goto done;
    }
    if (optind < argc) o.scenario_path = argv[optind];
    rc = run_main(cli, &o);
done:
    for (int i = 0; i < nown; i++) free(own[i]);
    free(own);
    free((void*)o.set);
    return rc;
}
