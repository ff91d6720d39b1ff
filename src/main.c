/* pendulum — command line: `run` simulates and writes data, figures and the
 * animation; `compare` checks images and videos for CI.  Exit codes
 * (DESIGN.md): 0 ok, 1 comparison found a difference, 2 bad input or usage,
 * 3 solver failure (partial result kept), 4 rendering or encoding failure,
 * 130 interrupted. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "afile.h"
#include "animate.h"
#include "cmd_compare.h"
#include "figures.h"
#include "files.h"
#include "model.h"
#include "pd_config.h"
#include "pd_error.h"
#include "report_page.h"
#include "run.h"
#include "scenario.h"
#include "start.h"
#include "summary.h"
#include "text.h"
#include "trajectory.h"

enum { EXIT_DIFF = 1, EXIT_INPUT = 2, EXIT_SOLVER = 3, EXIT_RENDER = 4, EXIT_INTERRUPTED = 130 };

/* The one piece of process state: a signal handler can only talk through a
 * static flag.  Everything else is passed down explicitly. */
static volatile sig_atomic_t g_interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
    "\n"
    "Options:\n"
    "  -h, --help                this text (`pendulum COMMAND --help` for a command)\n"
    "  -V, --version             print the version\n"
    "\n"
    "Exit codes: 0 ok, 1 difference found (compare), 2 bad input or usage,\n"
    "3 solver failure (partial result kept), 4 rendering/encoding failure, 130 interrupted.\n";

static const char usage_run[] =
    "Usage: pendulum run [SCENARIO.ini] [-o DIR] [--set SECTION.KEY=VALUE]... [-q]\n"
    "\n"
    "Without SCENARIO.ini the embedded default runs (the published example;\n"
    "the same as assets/scenarios/seed.ini).\n"
    "\n"
    "  -o, --output DIR          output directory (default [output] dir = out)\n"
    "  -s, --set S.K=V           override one scenario value, e.g. --set solver.tf=5;\n"
    "                            applied in order after the file\n"
    "  -f, --format LIST         figure formats, comma list of png,svg,pdf (or none)\n"
    "      --no-frames           do not write PNG frames\n"
    "      --no-video            do not write animation.mp4\n"
    "      --no-figures          do not draw figures or report.pdf\n"
    "  -q, --quiet               print nothing but errors\n"
    "  -h, --help                this text\n";

typedef struct run_options {
    const char*  scenario_path;  // NULL = embedded default
    int          nset;           // overrides
    const char** set;            // "section.key=value" (nset)
    int          quiet;
    int          figures;        // draw figures and report.pdf
} run_options;

/* Collects the run's outputs: samples go to the trajectory, frame times to
 * the frame states. */
typedef struct run_sink {
    const pd_model* m;
    pd_traj*        traj;
    double*         frame_q;   // (nframe * nq)
    int             nframe_got;
} run_sink;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    run_sink* s = user;
    if (stream == 0) {
        pd_traj_append(s->traj, s->m, t, y, yp);
    } else {
        memcpy(s->frame_q + (size_t)k * (size_t)s->m->nq, y + s->m->iq, sizeof(double) * (size_t)s->m->nq);
        s->nframe_got = k + 1;
    }
}

/* Writes <dir>/<name> through a temporary file; fn produces the content. */
static int write_output(const char* dir, const char* name, int (*fn)(const void*, FILE*),
                        const void* arg, char* err, size_t errlen)
{
    char path[4096];
    pdr_afile f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int r = pdr_afile_open(&f, path);
    if (r == 0) {
        errno = 0;
        if ((r = fn(arg, f.fp)) < 0) {
            pdr_afile_abort(&f);
        } else {
            r = pdr_afile_commit(&f);
        }
    }
    if (r < 0) snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(-r));
    return r;
}

static int csv_writer(const void* tr, FILE* fp) { return pd_traj_write_csv(tr, fp); }
static int summary_writer(const void* in, FILE* fp) { return pd_summary_write(in, fp); }

static void print_summary(const pd_run_data* rd, const pd_digest* d, const double* timing,
                          const char* dir)
{
    printf("pendulum: %s (%s)\n", rd->success ? "success" : "FAILED", rd->message);
    printf("  steps %ld  (residual evals %ld, jacobian evals %ld, error test failures %ld)\n",
           rd->stats.steps, rd->stats.residual_evals, rd->stats.jacobian_evals,
           rd->stats.error_test_failures);
    printf("  max |constraint|");
    for (int i = 0; i < d->nc; i++) printf(" %.3g", d->max_abs_constraint[i]);
    printf(" m^2\n  total energy deviation %.3g J\n", d->energy_deviation);
    for (int j = 0; j < d->njoint; j++) printf("  joint %d: %d torque switches\n", j + 1, d->nswitch[j]);
    for (int i = 0; i < d->nwarning; i++) printf("  warning: %s\n", d->warning[i]);
    printf("  wall time %.3f s (start %.4f, integration %.4f, output %.4f", timing[PD_T_TOTAL],
           timing[PD_T_START], timing[PD_T_INTEGRATION], timing[PD_T_OUTPUT]);
    if (timing[PD_T_FIGURES] >= 0) printf(", figures %.3f", timing[PD_T_FIGURES]);
    if (timing[PD_T_ANIMATION] >= 0) printf(", animation %.3f", timing[PD_T_ANIMATION]);
    printf(")\n  output in %s/\n", dir);
}

static int exit_code(int rc)
{
    switch (rc) {
    case PD_OK:              return 0;
    case PD_ERR_INPUT:       return EXIT_INPUT;
    case PD_ERR_SOLVER:      return EXIT_SOLVER;
    case PD_ERR_INTERRUPTED: return EXIT_INTERRUPTED;
    default:                 return EXIT_RENDER;
    }
}

static int run_main(const run_options* o)
{
    char err[1024] = "";
    int rc = PD_ERR_INPUT;
    double t_begin = now_s();
    double timing[PD_NTIMING];
    for (int k = 0; k < PD_NTIMING; k++) timing[k] = -1;
    pd_scenario sc;
    pd_model m;
    pd_traj tr;
    pd_run_data rd;
    pd_digest dg;
    pd_start_report rep;
    double *y0 = NULL, *yp0 = NULL, *ts = NULL, *tf_frames = NULL, *frame_q = NULL;
    memset(&m, 0, sizeof m);
    memset(&tr, 0, sizeof tr);
    memset(&rd, 0, sizeof rd);
    memset(&dg, 0, sizeof dg);

    pd_scenario_default(&sc);
    if (pd_scenario_load(&sc, o->scenario_path, err, sizeof err) < 0) goto fail;
    for (int i = 0; i < o->nset; i++)
        if (pd_scenario_set(&sc, o->set[i], err, sizeof err) < 0) goto fail;
    if (pd_scenario_finish(&sc, err, sizeof err) < 0) goto fail;

    rc = PD_ERR_NOMEM;
    if (pd_model_init(&m, sc.links, sc.mass, sc.length, sc.gravity, sc.friction, sc.spring) < 0) goto fail;
    y0 = malloc(sizeof(double) * (size_t)m.ny);
    yp0 = malloc(sizeof(double) * (size_t)m.ny);
    if (!y0 || !yp0) goto fail;
    double t0 = now_s();
    rc = pd_start(&m, sc.pos, sc.vel, y0, yp0, &rep, err, sizeof err);
    if (rc < 0) goto fail;
    timing[PD_T_START] = now_s() - t0;
    if (!o->quiet && rep.projected)
        printf("pendulum: initial state projected onto the constraints (position offset %.3g, "
               "velocity offset %.3g)\n", rep.pos_offset, rep.vel_offset);
    rc = pd_outdir_prepare(sc.dir, err, sizeof err);
    if (rc < 0) goto fail;

    // Output times: the samples, and the animation's frame times, both from
    // the one integration.
    rc = PD_ERR_NOMEM;
    ts = malloc(sizeof(double) * (size_t)sc.samples);
    if (!ts || pd_traj_init(&tr, m.nlink, sc.samples) < 0) goto fail;
    for (int k = 0; k < sc.samples; k++) ts[k] = sc.t0 + (sc.tf - sc.t0) * k / (sc.samples - 1);
    ts[sc.samples - 1] = sc.tf;
    pd_run_stream streams[2] = { { ts, sc.samples }, { NULL, 0 } };
    int nstream = 1;
    if (sc.frames || sc.video) {
        int nframe = 0;
        if (pd_frame_times(sc.t0, sc.tf, sc.fps, &tf_frames, &nframe) < 0) goto fail;
        frame_q = malloc(sizeof(double) * (size_t)nframe * (size_t)m.nq);
        if (!frame_q) goto fail;
        streams[1] = (pd_run_stream){ tf_frames, nframe };
        nstream = 2;
    }
    run_sink sink = { &m, &tr, frame_q, 0 };
    pd_run_settings rs;
    pd_run_default_settings(&rs);
    rs.t0 = sc.t0;
    rs.tf = sc.tf;
    rs.rtol = sc.rtol;
    rs.atol = sc.atol;
    rs.max_steps = sc.max_steps;
    rs.cancel = &g_interrupted;
    t0 = now_s();
    int run_rc = pd_run(&m, &rs, y0, yp0, nstream, streams, on_output, &sink, &rd);
    timing[PD_T_INTEGRATION] = now_s() - t0;
    if (run_rc == PD_ERR_NOMEM) { rc = run_rc; goto fail; }
    if (run_rc == PD_ERR_SOLVER) fprintf(stderr, "pendulum: solver failure: %s\n", rd.message);
    if (run_rc == PD_ERR_INTERRUPTED) fprintf(stderr, "pendulum: %s\n", rd.message);

    t0 = now_s();
    rc = pd_digest_make(&dg, &m, &tr, &rd);
    if (rc < 0) goto fail;
    rc = write_output(sc.dir, "trajectory.csv", csv_writer, &tr, err, sizeof err);
    if (rc < 0) { rc = PD_ERR_INPUT; goto fail; }
    timing[PD_T_OUTPUT] = now_s() - t0;
    int stage_rc = 0;

    if (o->figures && sc.formats && run_rc != PD_ERR_INTERRUPTED && !g_interrupted) {
        t0 = now_s();
        pd_figures_input fi = { .traj = &tr, .friction = sc.friction, .njoint = m.njoint,
                                .nswitch = dg.nswitch, .switch_t = (const double* const*)dg.switch_t,
                                .stopped_early = rd.success ? NULL : rd.reason };
        pd_summary_input si = { &sc, &rep, &rd, &dg, { 0 }, 0 };
        pd_report_page page;
        if (pd_report_page_build(&page, &si) < 0) { rc = PD_ERR_NOMEM; goto fail; }
        fi.nsection = page.nsection;
        fi.section = page.section;
        err[0] = 0;
        int r = pd_figures_write(&fi, &sc, sc.dir, err, sizeof err);
        pd_report_page_free(&page);
        timing[PD_T_FIGURES] = now_s() - t0;
        if (r < 0) {
            fprintf(stderr, "pendulum: figures: %s\n", err);
            stage_rc = r;
        } else if (err[0]) {
            fprintf(stderr, "pendulum: %s\n", err);  // e.g. non-finite samples left out
        }
    }
    if ((sc.frames || sc.video) && sink.nframe_got > 0 && run_rc != PD_ERR_INTERRUPTED && !g_interrupted) {
        pd_anim_input ai = { m.nlink, m.length, sink.nframe_got, tf_frames, frame_q, &g_interrupted };
        pd_anim_stats as;
        memset(&as, 0, sizeof as);
        t0 = now_s();
        int r = pd_animate(&ai, &sc, sc.dir, o->quiet, &as, err, sizeof err);
        timing[PD_T_ANIMATION] = now_s() - t0;
        if (r < 0) {
            fprintf(stderr, "pendulum: animation: %s\n", err);
            if (!stage_rc || r == PD_ERR_INTERRUPTED) stage_rc = r;
        } else if (as.note[0] && !o->quiet) {
            printf("pendulum: animation: %s\n", as.note);
        }
    }
    timing[PD_T_TOTAL] = now_s() - t_begin;
    pd_summary_input si = { &sc, &rep, &rd, &dg, { 0 }, g_interrupted != 0 };
    memcpy(si.timing, timing, sizeof timing);
    rc = write_output(sc.dir, "summary.json", summary_writer, &si, err, sizeof err);
    if (rc < 0) { rc = PD_ERR_INPUT; goto fail; }
    if (!o->quiet) print_summary(&rd, &dg, timing, sc.dir);
    rc = run_rc ? run_rc : g_interrupted ? PD_ERR_INTERRUPTED : stage_rc;
    if (rc == PD_ERR_INTERRUPTED) fprintf(stderr, "pendulum: interrupted; complete files kept\n");
    err[0] = 0;
fail:
    if (rc < 0 && err[0]) fprintf(stderr, "pendulum: %s\n", err);
    pd_digest_free(&dg);
    pd_run_data_free(&rd);
    pd_traj_free(&tr);
    pd_model_free(&m);
    pd_scenario_free(&sc);
    free(y0);
    free(yp0);
    free(ts);
    free(tf_frames);
    free(frame_q);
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
    while ((c = getopt_long(argc, argv, "o:s:f:qh", opts, NULL)) != -1) {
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
            fprintf(stderr, "pendulum run: unknown option or missing value: '%s' (see pendulum run --help)\n", argv[optind - 1]);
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

int main(int argc, char** argv)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, NULL);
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
    fprintf(stderr, "pendulum: unknown command '%s'\n\n%s", cmd, usage_main);
    return EXIT_INPUT;
}
