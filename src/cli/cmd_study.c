#include "cli/cmd_study.h"
#include "cli/cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/afile.h"
#include "model/formulation.h"
#include "pd_error.h"
#include "pipeline/outdir.h"
#include "scenario/scenario.h"
#include "study/study.h"
#include "study/study_figures.h"


static const char usage_study[] =
    "Usage: pendulum study KIND [SCENARIO.ini] [-o DIR] [--set SECTION.KEY=VALUE]... [options]\n"
    "\n"
    "Compares the formulations of the one chain model (ha-index1, ggl, index1,\n"
    "index3, ode-projection, minimal with bdf and adams), all in process.\n"
    "\n"
    "KIND:\n"
    "  formulations   every formulation at the scenario's rtol/atol: |g|, |W^T u|,\n"
    "                 energy (balance) error and position difference to a reference;\n"
    "                 DIR/study/formulations.{png,svg,pdf}, .csv, .json\n"
    "  tolerances     work-precision: max position error against integration time\n"
    "                 and steps over rtol = atol; DIR/study/work_precision.{png,svg,pdf}, .csv\n"
    "  all            both\n"
    "Each writes DIR/study/report.pdf with one page per study it ran.\n"
    "\n"
    "  -o, --output DIR          output directory (default [output] dir)\n"
    "  -s, --set S.K=V           override one scenario value\n"
    "      --rtol HI:LO          tolerance range, decades (default 1e-3:1e-11)\n"
    "      --repeats N           timing repetitions, the median is used (default 3, at least 3)\n"
    "  -q, --quiet               print nothing but errors\n"
    "  -h, --help                this text\n";

/* Decades from hi down to lo (either order given), e.g. 1e-3:1e-11. */
static int parse_range(const char* s, double* v, int* n, char* err, size_t errlen)
{
    char* end;
    errno = 0;
    double a = strtod(s, &end);
    double b = a;
    if (end != s && *end == ':') {
        const char* p = end + 1;
        b = strtod(p, &end);
        if (end == p) end = (char*)p - 1;
    }
    if (end == s || *end || errno || !(a > 0) || !(b > 0) || !isfinite(a) || !isfinite(b) || a > 1 || b > 1
        || a < 1e-14 || b < 1e-14) {
        snprintf(err, errlen, "--rtol '%.60s': expected HI:LO, two tolerances in [1e-14, 1] such as 1e-3:1e-11", s);
        return -1;
    }
    double hi = fmax(a, b), lo = fmin(a, b);
    *n = 0;
    // Each value from hi directly (repeated division would drift: 1.0000000000000003e-10);
    // decades of a power of ten are the powers themselves.
    double e = log10(hi);
    int decade = fabs(e - round(e)) < 1e-12;
    for (int k = 0; *n < PD_STUDY_MAX_TOLS; k++) {
        double x = decade ? pow(10.0, round(e) - k) : hi / pow(10.0, k);
        if (x < lo * (1 - 1e-9)) break;
        v[(*n)++] = x;
    }
    return 0;
}

static int write_file(const char* path, int (*fn)(const void*, const void*, FILE*), const void* a, const void* b,
                      char* err, size_t errlen)
{
    pdr_afile f;
    int r = pdr_afile_open(&f, path);
    if (r == 0) {
        errno = 0;
        if ((r = fn(a, b, f.fp)) < 0) pdr_afile_abort(&f);
        else r = pdr_afile_commit(&f);
    }
    if (r < 0) r = pd_err_errno(-r, err, errlen, "%.900s: cannot write", path);
    return r;
}

static int w_csv(const void* a, const void* b, FILE* fp) { (void)b; return pd_study_write_csv(a, fp); }
static int w_json(const void* a, const void* b, FILE* fp) { return pd_study_write_json(a, b, fp); }
static int w_wp(const void* a, const void* b, FILE* fp) { (void)b; return pd_study_wp_write_csv(a, fp); }

static void print_study(const pd_study* st)
{
    printf("pendulum study formulations: rtol = %.3g, atol = %.3g; reference: %s\n", st->rtol, st->atol, st->reference);
    printf("  %-22s %7s %8s %9s %10s %10s %10s %10s\n", "formulation", "ok", "steps", "ms", "max|g|", "max|Wtu|",
           "energy", "position");
    for (int i = 0; i < st->nentry; i++) {
        const pd_study_entry* e = &st->entry[i];
        printf("  %-22s %7s %8ld %9.2f %10.2e %10.2e %10.2e %10.2e\n", e->name, e->success ? "yes" : "FAILED",
               e->stats.steps, 1e3 * e->time_s, e->max_g, e->max_wu, e->energy_err, e->pos_err);
        if (!e->success) printf("    %s\n", e->message);
    }
    if (st->energy_note[0]) printf("  energy: %s\n", st->energy_note);
}

static void print_wp(const pd_study_wp* wp)
{
    printf("pendulum study tolerances: median of %d runs; reference: %s\n", wp->repeats, wp->reference);
    printf("  %-22s %8s %8s %10s %10s\n", "formulation", "rtol", "steps", "ms", "position");
    for (int i = 0; i < wp->nentry; i++)
        for (int k = 0; k < wp->ntol; k++) {
            size_t at = (size_t)i * (size_t)wp->ntol + (size_t)k;
            printf("  %-22s %8.0e %8ld %10.3f %10.2e%s\n", wp->name[i], wp->rtol[k], wp->steps[at],
                   1e3 * wp->time_s[at], wp->pos_err[at], wp->success[at] ? "" : "  (failed)");
        }
}

int pd_cmd_study(pd_cli* cli, int argc, char** argv)
{
    const volatile sig_atomic_t* cancel = cli->cancel;
    static const struct option opts[] = {
        { "output", required_argument, NULL, 'o' }, { "set", required_argument, NULL, 's' },
        { "rtol", required_argument, NULL, 'r' },   { "repeats", required_argument, NULL, 'n' },
        { "quiet", no_argument, NULL, 'q' },        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    char err[1024] = "";
    const char** set = calloc((size_t)argc + 1, sizeof(char*));
    char* outset = NULL;
    int nset = 0, quiet = 0, repeats = 3, ntol = 0, c;
    double tols[PD_STUDY_MAX_TOLS];
    const char* range = "1e-3:1e-11";
    if (!set) return pd_cli_fail(cli, PD_ERR_NOMEM, NULL);
    optind = 1;
    opterr = 0;
    int rc = PD_ERR_INPUT;
    pd_outdir od = { .lock_fd = -1 };
    while ((c = getopt_long(argc, argv, "o:s:qh", opts, NULL)) != -1) {
        switch (c) {
        case 'o':
            free(outset);
            if (!(outset = malloc(strlen(optarg) + 16))) goto out;
            sprintf(outset, "output.dir=%s", optarg);
            set[nset++] = outset;
            break;
        case 's': set[nset++] = optarg; break;
        case 'r': range = optarg; break;
        case 'n': {
            char* end;
            long v = strtol(optarg, &end, 10);
            if (*end || end == optarg || v < 3 || v > 1000) {
                fprintf(stderr, "pendulum study: --repeats '%.40s': expected an integer from 3 to 1000\n", optarg);
                goto out;
            }
            repeats = (int)v;
            break;
        }
        case 'q': quiet = cli->quiet = 1; break;
        case 'h': fputs(usage_study, stdout); rc = 0; goto out;
        default:
            fprintf(stderr, "pendulum study: unknown option or missing value: '%s' (see pendulum study --help)\n",
                    argv[optind - 1]);
            goto out;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, "pendulum study: which study? formulations, tolerances or all (see pendulum study --help)\n");
        goto out;
    }
    const char* kind = argv[optind++];
    int do_f = !strcmp(kind, "formulations") || !strcmp(kind, "all");
    int do_t = !strcmp(kind, "tolerances") || !strcmp(kind, "all");
    if (!do_f && !do_t) {
        fprintf(stderr, "pendulum study: unknown study '%.60s' (formulations, tolerances or all)\n", kind);
        goto out;
    }
    if (argc - optind > 1) {
        fprintf(stderr, "pendulum study: more than one scenario given ('%s', '%s')\n", argv[optind], argv[optind + 1]);
        goto out;
    }
    if (parse_range(range, tols, &ntol, err, sizeof err) < 0) {
        fprintf(stderr, "pendulum study: %s\n", err);
        goto out;
    }
    pd_scenario sc;
    pd_study st;
    pd_study_wp wp;
    memset(&st, 0, sizeof st);
    memset(&wp, 0, sizeof wp);
    rc = pd_scenario_default(&sc);
    if (rc == 0) rc = pd_scenario_load(&sc, optind < argc ? argv[optind] : NULL, err, sizeof err);
    for (int i = 0; rc == 0 && i < nset; i++) rc = pd_scenario_set(&sc, set[i], err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&sc, err, sizeof err);
    // DIR/study is the study's own output directory, written through the
    // contract every command shares (outdir.h): locked, staged, committed.
    static const char* const planned[] = { "formulations.csv", "formulations.json", "work_precision.csv",
                                           "report.pdf", NULL };
    char final_dir[4200], dir[4200];
    if (rc == 0) {
        snprintf(final_dir, sizeof final_dir, "%s/study", sc.output.dir);
        rc = pd_outdir_open(&od, final_dir, planned, err, sizeof err);
        if (rc == 0) snprintf(dir, sizeof dir, "%s", od.stage);
    }
    if (rc < 0) goto fail;
    if (do_f) {
        rc = pd_study_formulations(&sc, cancel, &st, err, sizeof err);
        if (rc < 0) goto fail;
        if (!quiet) print_study(&st);
        char path[4300];
        snprintf(path, sizeof path, "%s/formulations.csv", dir);
        if ((rc = write_file(path, w_csv, &st, NULL, err, sizeof err)) < 0) goto fail;
        snprintf(path, sizeof path, "%s/formulations.json", dir);
        if ((rc = write_file(path, w_json, &st, &sc, err, sizeof err)) < 0) goto fail;
    }
    if (do_t) {
        rc = pd_study_tolerances(&sc, tols, ntol, repeats, cancel, &wp, err, sizeof err);
        if (rc < 0) goto fail;
        if (!quiet) print_wp(&wp);
        char path[4300];
        snprintf(path, sizeof path, "%s/work_precision.csv", dir);
        if ((rc = write_file(path, w_wp, &wp, NULL, err, sizeof err)) < 0) goto fail;
    }
    const char* font = pd_cli_font(cli, err, sizeof err);
    rc = font ? pd_study_figures_write(do_f ? &st : NULL, do_t ? &wp : NULL, &sc, dir, font, err, sizeof err)
              : PD_ERR_RENDER;
    // what is complete stays, as after a run's failure past its first write
    if (od.stage) {
        char cerr[512];
        int cr = pd_outdir_commit(&od, cerr, sizeof cerr);
        if (cr < 0 && rc == 0) {
            rc = cr;
            snprintf(err, sizeof err, "%s", cerr);
        }
    }
    if (rc == 0 && !quiet) printf("  output in %s/\n", final_dir);
fail:
    pd_outdir_unstage(err);
    if (rc < 0) rc = pd_cli_fail(cli, rc, err);
    pd_outdir_close(&od);
    pd_study_free(&st);
    pd_study_wp_free(&wp);
    pd_scenario_free(&sc);
out:
    free(outset);
    free((void*)set);
    return pd_cli_exit(rc);
}
