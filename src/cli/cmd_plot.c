#include "cli/cmd_plot.h"
#include "cli/cli.h"
#include "figures/figures.h"
#include "pipeline/outdir.h"
#include "pd_config.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/afile.h"
#include "figures/figure_path.h"
#include "pd_error.h"
#include "plot/plot.h"
#include "data/rundir.h"
#include "scenario/scenario.h"
#include "plot/text.h"

enum { MAX_RUNS = 64 };

static const char usage_text[] =
    "Usage: pendulum plot DIR1 [DIR2 ...] [-o DIR] [--label LABEL]... [-f LIST]\n"
    "\n"
    "Draws finished runs (their trajectory.csv and summary.json) overlaid:\n"
    "DIR/diagnostics, DIR/energy and DIR/path in each format.\n"
    "\n"
    "  -o, --output DIR     where the figures go (default plot)\n"
    "  -l, --label LABEL    the next run's name in the legends (default: its directory)\n"
    "  -f, --format LIST    comma list of png,svg,pdf (default all three)\n"
    "  -h, --help           this text\n"
    "Exit status: 0 ok, 2 usage or a malformed input file (named with its line),\n"
    "4 drawing failed.\n";

typedef struct plot_ctx {
    int            nrun;
    pd_run_files*  run;     // (nrun)
    const char**   label;   // plain text (nrun)
    pdr_text*      text;
} plot_ctx;

static void settings(pdp_figure_settings* fs, double w, double h)
{
    pdp_figure_default_settings(fs);
    fs->width = w;
    fs->height = h;
    fs->dpi = 100;
    fs->xlabel = "Time [s]";
    fs->software = "pendulum " PD_VERSION;
}

static pdp_style run_style(int k, int i, int nlink)
{
    pdp_style st;
    pdp_style_default(&st);
    st.color = pdp_cycle_color(k);
    st.alpha = i == nlink - 1 ? 1.0 : 0.5;  // the outer link's series strongest
    st.width_pt = 1.2;
    return st;
}

/* Labels escaped for markup, or NULL. */
static char* esc_label(const char* s) { return pdr_text_escape(s); }

static int build_diagnostics(const plot_ctx* c, pdp_figure** out)
{
    pdp_figure_settings fs;
    settings(&fs, 800, 900);
    fs.title = "Diagnostics, runs overlaid";
    int r = pdp_figure_create(out, c->text, &fs);
    if (r < 0) return r;
    static const char* const title[3] = { "Configuration constraints over time",
                                          "Time derivatives of Lagrange multipliers",
                                          "Time derivatives of multipliers \xce\xbd (absolute, log scale)" };
    static const char* const ylabel[3] = { "x<sub>i</sub>² + y<sub>i</sub>² − l<sub>i</sub>²  [m²]", "d\xce\xbb/dt",
                                           "|d\xce\xbd/dt|" };
    static const char* const col[3] = { "constraint%d", "lam%dd", "nu%dd" };
    for (int k = 0; k < 3; k++) {
        pdp_panel* p = pdp_figure_add_panel(*out);
        if (!p) break;
        pdp_panel_set_title(p, title[k]);
        pdp_panel_set_ylabel(p, ylabel[k]);
        if (k == 2) pdp_panel_set_yscale(p, PDP_SCALE_LOG);
        for (int j = 0; j < c->nrun; j++) {
            const pd_run_files* rf = &c->run[j];
            const double* t = pd_run_files_col(rf, "t");
            char* lab = esc_label(c->label[j]);
            double* a = malloc(sizeof(double) * (size_t)rf->nrow);
            if (!lab || !a) {
                free(lab);
                free(a);
                return -ENOMEM;
            }
            for (int i = 0; i < rf->nlink; i++) {
                const double* v = pd_run_files_coli(rf, col[k], i + 1);
                for (int s = 0; s < rf->nrow; s++) a[s] = k == 2 ? fabs(v[s]) : v[s];
                pdp_style st = run_style(j, i, rf->nlink);
                pdp_panel_line(p, t, a, rf->nrow, i == rf->nlink - 1 ? lab : NULL, &st);
            }
            free(a);
            free(lab);
        }
    }
    return pdp_figure_status(*out);
}

static int build_energy(const plot_ctx* c, pdp_figure** out)
{
    pdp_figure_settings fs;
    settings(&fs, 800, 700);
    fs.title = "Energy balance, runs overlaid";
    int r = pdp_figure_create(out, c->text, &fs);
    if (r < 0) return r;
    pdp_panel* pe = pdp_figure_add_panel(*out);
    pdp_panel* pw = pdp_figure_add_panel(*out);
    if (!pe || !pw) return pdp_figure_status(*out);
    pdp_panel_set_title(pe, "Total energy E (solid) and, with friction, E + W<sub>diss</sub> (dashed)");
    pdp_panel_set_ylabel(pe, "[J]");
    pdp_panel_set_title(pw, "Work done against friction W<sub>diss</sub>");
    pdp_panel_set_ylabel(pw, "[J]");
    for (int j = 0; j < c->nrun; j++) {
        const pd_run_files* rf = &c->run[j];
        const double* t = pd_run_files_col(rf, "t");
        const double* E = pd_run_files_col(rf, "total");
        const double* W = pd_run_files_col(rf, "dissipated");
        char* lab = esc_label(c->label[j]);
        double* b = malloc(sizeof(double) * (size_t)rf->nrow);
        if (!lab || !b) {
            free(lab);
            free(b);
            return -ENOMEM;
        }
        pdp_style st = run_style(j, 0, 1);
        pdp_panel_line(pe, t, E, rf->nrow, lab, &st);
        double lo = INFINITY, hi = -INFINITY;
        if (W) {
            for (int s = 0; s < rf->nrow; s++) {
                b[s] = E[s] + W[s];
                lo = fmin(lo, b[s]);
                hi = fmax(hi, b[s]);
            }
            if (rf->friction > 0) {
                pdp_style sd = st;
                sd.dashed = 1;
                pdp_panel_line(pe, t, b, rf->nrow, NULL, &sd);
            }
            pdp_panel_line(pw, t, W, rf->nrow, lab, &st);
        }
        char note[320], dev[64];
        if (W && hi >= lo) {
            pdp_format_sci(hi - lo, 2, dev, sizeof dev);
            snprintf(note, sizeof note, "%.120s: max. deviation of E + W<sub>diss</sub> = %s J", lab, dev);
        } else {
            snprintf(note, sizeof note, "%.120s: no dissipated work recorded", lab);
        }
        pdp_panel_add_note(pe, note);
        free(b);
        free(lab);
    }
    return pdp_figure_status(*out);
}

static int build_path(const plot_ctx* c, pdp_figure** out)
{
    pd_path_run* runs = calloc((size_t)c->nrun, sizeof *runs);
    const double** cols = calloc((size_t)c->nrun * 2 * PD_MAX_LINKS, sizeof *cols);
    int r = -ENOMEM;
    if (runs && cols) {
        for (int j = 0; j < c->nrun; j++) {
            const pd_run_files* rf = &c->run[j];
            const double** X = cols + (size_t)j * 2 * PD_MAX_LINKS;
            const double** Y = X + PD_MAX_LINKS;
            for (int i = 0; i < rf->nlink; i++) {
                X[i] = pd_run_files_coli(rf, "X%d", i + 1);
                Y[i] = pd_run_files_coli(rf, "Y%d", i + 1);
            }
            runs[j] = (pd_path_run){ c->label[j], rf->nrow, rf->nlink, pd_run_files_col(rf, "t"), X, Y };
        }
        pdp_figure_settings fs;
        settings(&fs, 800, 800);
        r = pd_path_figure(out, c->text, &fs, runs, c->nrun);
    }
    free(runs);
    free(cols);
    return r;
}

static const char* base_name(const char* dir)
{
    size_t n = strlen(dir);
    while (n > 1 && dir[n - 1] == '/') n--;
    const char* s = dir + n;
    while (s > dir && s[-1] != '/') s--;
    return s;
}

int pd_cmd_plot(pd_cli* cli, int argc, char** argv)
{
    static const struct option opts[] = {
        { "output", required_argument, NULL, 'o' }, { "label", required_argument, NULL, 'l' },
        { "format", required_argument, NULL, 'f' }, { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    const char* outdir = "plot";
    const char* labels[MAX_RUNS];
    int nlabel = 0, ch;
    unsigned formats = PD_FMT_PNG | PD_FMT_SVG | PD_FMT_PDF;  // enum pd_format bits
    optind = 1;
    opterr = 0;
    while ((ch = getopt_long(argc, argv, "o:l:f:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'o': outdir = optarg; break;
        case 'l':
            if (nlabel == MAX_RUNS) {
                fprintf(stderr, "pendulum plot: at most %d labels\n", MAX_RUNS);
                return PD_EXIT_INPUT;
            }
            labels[nlabel++] = optarg;
            break;
        case 'f': {
            // The names [output] formats takes, read the same way.
            char why[256] = "";
            if (pd_scenario_parse_formats(optarg, &formats, why, sizeof why) < 0 || !formats) {
                fprintf(stderr, "pendulum plot: --format '%s': %s\n", optarg,
                        why[0] ? why : "expected a comma list of png, svg, pdf");
                return PD_EXIT_INPUT;
            }
            break;
        }
        case 'h': fputs(usage_text, stdout); return 0;
        default:
            fprintf(stderr, "pendulum plot: unknown option '%s'\n(see pendulum plot --help)\n", argv[optind - 1]);
            return PD_EXIT_INPUT;
        }
    }
    int nrun = argc - optind;
    if (nrun < 1) {
        fprintf(stderr, "pendulum plot: no run directory given\n(see pendulum plot --help)\n");
        return PD_EXIT_INPUT;
    }
    if (nrun > MAX_RUNS) {
        fprintf(stderr, "pendulum plot: %d runs; at most %d\n", nrun, MAX_RUNS);
        return PD_EXIT_INPUT;
    }
    if (nlabel && nlabel != nrun) {
        fprintf(stderr, "pendulum plot: %d labels for %d runs (give one --label per run, or none)\n", nlabel, nrun);
        return PD_EXIT_INPUT;
    }
    if (!*outdir) {
        fprintf(stderr, "pendulum plot: --output: empty directory name\n");
        return PD_EXIT_INPUT;
    }
    plot_ctx c = { nrun, calloc((size_t)nrun, sizeof(pd_run_files)), NULL, NULL };
    const char* lab[MAX_RUNS];
    c.label = lab;
    int code = 0;
    char err[1024] = "";
    pd_outdir od = { .lock_fd = -1 };
    if (!c.run) return pd_cli_fail(cli, PD_ERR_NOMEM, NULL);
    // Everything read and checked before the first write.
    for (int j = 0; j < nrun; j++) {
        int r = pd_run_files_read(&c.run[j], argv[optind + j], err, sizeof err);
        if (r < 0) {
            code = pd_cli_fail(cli, r, err);
            goto done;
        }
        lab[j] = nlabel ? labels[j] : base_name(argv[optind + j]);
    }
    // The figures directory is written as every command writes one
    // (outdir.h): locked, staged, committed as one set.
    static const char* const planned[] = { "diagnostics.png", "energy.png", "path.png", NULL };
    int mr = pd_outdir_open(&od, outdir, planned, err, sizeof err);
    if (mr < 0) {
        code = pd_cli_fail(cli, mr, err);
        goto done;
    }
    const char* font = pd_cli_font(cli, err, sizeof err);
    if (!font) {
        code = pd_cli_fail(cli, PD_ERR_RENDER, err);
        goto done;
    }
    char terr[256];
    if ((mr = pdr_text_create(&c.text, font, terr, sizeof terr)) < 0) {
        code = pd_cli_fail(cli, pd_err_from_render(mr), terr);
        goto done;
    }
    static const char* const fname[3] = { "diagnostics", "energy", "path" };
    int (*const build[3])(const plot_ctx*, pdp_figure**) = { build_diagnostics, build_energy, build_path };
    for (int k = 0; k < 3 && !code; k++) {
        // a stop signal ends the command between figures; what is complete stays
        if (cli->cancel && *cli->cancel) {
            code = pd_cli_fail(cli, PD_ERR_INTERRUPTED, "interrupted; complete figures kept");
            break;
        }
        pdp_figure* f = NULL;
        int r = build[k](&c, &f);
        if (r < 0) {
            snprintf(err, sizeof err, "%s: %s", fname[k], strerror(-r));
            code = pd_cli_fail(cli, pd_err_from_render(r), err);
        }
        for (int i = 0; i < PD_FIGURE_NFORMATS && !code; i++) {
            if (!(formats & pd_figure_formats[i].bit)) continue;
            pdr_format fmt = pd_figure_formats[i].fmt;
            char path[4200];
            snprintf(path, sizeof path, "%s/%s.%s", od.stage, fname[k], pdr_format_ext(fmt));
            r = pdp_figure_write(f, path, fmt, err, sizeof err);
            // after the first write nothing is "bad input" (exit 2 means nothing was written)
            if (r < 0) {
                pd_outdir_unstage(err);
                int cls = pd_err_from_errno(-r);
                code = pd_cli_fail(cli, cls == PD_ERR_INPUT && (k || i) ? PD_ERR_OUTPUT : cls, err);
            }
        }
        pdp_figure_destroy(f);
    }
    // what is complete stays
    if (od.stage && (mr = pd_outdir_commit(&od, err, sizeof err)) < 0 && !code) code = pd_cli_fail(cli, mr, err);
done:
    pd_outdir_close(&od);
    for (int j = 0; j < nrun; j++) pd_run_files_free(&c.run[j]);
    free(c.run);
    pdr_text_destroy(c.text);
    return code;
}
