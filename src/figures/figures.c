#include "figures/figures.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "plot/canvas.h"
#include "figures/figure_path.h"
#include "figures/figure_phase.h"
#include "pd_config.h"
#include "pd_error.h"
#include "plot/plot.h"
#include "plot/text.h"

/* Torque-direction panels after the first add this share of torque_height. */
#define EXTRA_JOINT_SHARE (2.0 / 3.0)
/* Text of the summary page, pt: body, page title, section headings. */
#define SUMMARY_PT       10.0
#define SUMMARY_TITLE_PT 16.0
#define SUMMARY_HEAD_PT  12.0

const pd_figure_format pd_figure_formats[PD_FIGURE_NFORMATS] = {
    { PD_FMT_PNG, PDR_FORMAT_PNG }, { PD_FMT_SVG, PDR_FORMAT_SVG }, { PD_FMT_PDF, PDR_FORMAT_PDF },
};

typedef struct fig_ctx {
    const pd_figures_input* in;
    const pd_scenario_figures* fig;  // sizes and dpi
    pdr_text*               text;
    char*                   alert;    // stopped-early line (markup) or NULL
    char*                   err;
    size_t                  errlen;
} fig_ctx;

/* Writing a figure fails as its file does (pd_err_from_errno: a full disk
 * or the file-size limit is an output error, a bad place the user's input);
 * a size out of range is input too. */
static int map_err(int r)
{
    return pd_err_is_class(r) ? r : pd_err_from_errno(-r);
}

static int render_fail(fig_ctx* c, const char* what, int r)
{
    snprintf(c->err, c->errlen, "%s: %s", what, strerror(-r));
    return PD_ERR_RENDER;
}

static double column_max_dev(const double* v, int n)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) {
            lo = fmin(lo, v[i]);
            hi = fmax(hi, v[i]);
        }
    return lo <= hi ? hi - lo : NAN;
}

/* A column the run's formulation does not have is NaN throughout
 * (trajectory.h); its panel says so instead of counting NaNs. */
static int absent(const double* v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isnan(v[i])) return 0;
    return n > 0;
}

static void settings(const fig_ctx* c, pdp_figure_settings* fs, double height)
{
    pdp_figure_default_settings(fs);
    fs->width = c->fig->width;
    fs->height = height;
    fs->dpi = c->fig->dpi;
    fs->alert = c->alert;
    fs->xlabel = "Time [s]";
    fs->software = "pendulum " PD_VERSION;
}

static int build_diagnostics(fig_ctx* c, pdp_figure** out)
{
    const pd_traj* tr = c->in->traj;
    int n = tr->nrow, N = tr->nlink;
    const double* t = tr->col[tr->c_t];
    pdp_figure_settings fs;
    settings(c, &fs, c->fig->height);
    pdp_figure* f;
    int r = pdp_figure_create(&f, c->text, &fs);
    if (r < 0) return r;
    char label[128];

    pdp_panel* p = pdp_figure_add_panel(f);
    if (p) {
        pdp_panel_set_title(p, "Configuration constraints over time");
        // The constraints are x_i^2 + y_i^2 - l_i^2: an area, not a length as the example labels it.
        pdp_panel_set_ylabel(p, "x<sub>i</sub>² + y<sub>i</sub>² − l<sub>i</sub>²  [m²]");
        for (int i = 0; i < N; i++) {
            snprintf(label, sizeof label, "constraint %d", i + 1);
            pdp_panel_line(p, t, tr->col[tr->c_constraint + i], n, label, NULL);
        }
    }
    p = pdp_figure_add_panel(f);
    if (p) {
        pdp_panel_set_title(p, "Time derivatives of Lagrange multipliers");
        pdp_panel_set_ylabel(p, "d\xce\xbb/dt");
        for (int i = 0; i < N; i++) {
            snprintf(label, sizeof label, "d\xce\xbb<sub>%d</sub>/dt", i + 1);
            if (!absent(tr->col[tr->c_lamd + i], n)) pdp_panel_line(p, t, tr->col[tr->c_lamd + i], n, label, NULL);
        }
        if (absent(tr->col[tr->c_lamd], n)) pdp_panel_add_note(p, "not part of this formulation");
    }
    p = pdp_figure_add_panel(f);
    double* a = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!a) {
        pdp_figure_destroy(f);
        return -ENOMEM;
    }
    if (p) {
        pdp_panel_set_title(p, "Time derivatives of multipliers \xce\xbd (absolute, log scale)");
        pdp_panel_set_ylabel(p, "|d\xce\xbd/dt|");
        pdp_panel_set_yscale(p, PDP_SCALE_LOG);
        if (absent(tr->col[tr->c_nud], n)) pdp_panel_add_note(p, "not part of this formulation");
        for (int i = 0; i < N && !absent(tr->col[tr->c_nud], n); i++) {
            const double* v = tr->col[tr->c_nud + i];
            for (int k = 0; k < n; k++) a[k] = fabs(v[k]);
            snprintf(label, sizeof label, "|d\xce\xbd<sub>%d</sub>/dt|", i + 1);
            pdp_panel_line(p, t, a, n, label, NULL);
        }
    }
    free(a);
    p = pdp_figure_add_panel(f);
    if (p) {
        char fr[64], dev[64], title[320];
        pdp_format_shortest(c->in->friction, fr, sizeof fr);
        const double* E = tr->col[tr->c_energy + 3];
        const double* W = tr->col[tr->c_dissipated];
        double* bal = NULL;
        int balance = c->in->friction > 0 && (bal = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1)));
        if (balance) for (int k = 0; k < n; k++) bal[k] = E[k] + W[k];
        double d = column_max_dev(balance ? bal : E, n);
        if (isfinite(d)) pdp_format_sci(d, 2, dev, sizeof dev);
        else snprintf(dev, sizeof dev, "n/a");
        if (balance)
            // Friction removes energy; the balance E + W_diss is what must stay constant.
            snprintf(title, sizeof title,
                     "Energies over time, friction = %s\n"
                     "max. deviation of E + W<sub>diss</sub> from being constant = %s J", fr, dev);
        else
            snprintf(title, sizeof title,
                     "Energies over time, friction = %s\n"
                     "max. deviation of total energy from being constant = %s", fr, dev);
        pdp_panel_set_title(p, title);
        pdp_panel_set_ylabel(p, "[J]");
        static const char* const name[4] = { "kinetic", "potential", "spring", "total" };
        for (int i = 0; i < 4; i++)
            pdp_panel_line(p, t, tr->col[tr->c_energy + i], n, name[i], NULL);
        if (balance) {
            pdp_style bs;
            pdp_style_default(&bs);
            bs.color = pdp_cycle_color(4);
            bs.dashed = 1;
            pdp_panel_line(p, t, bal, n, "total + dissipated", &bs);
        }
        free(bal);
    }
    *out = f;
    return 0;
}

static int build_torque(fig_ctx* c, pdp_figure** out)
{
    const pd_traj* tr = c->in->traj;
    int n = tr->nrow, nj = tr->njoint;
    const double* t = tr->col[tr->c_t];
    pdp_figure_settings fs;
    double h = c->fig->torque_height * (1 + EXTRA_JOINT_SHARE * (nj > 1 ? nj - 1 : 0));
    settings(c, &fs, h);
    fs.title = "Switching of torque direction";
    pdp_figure* f;
    int r = pdp_figure_create(&f, c->text, &fs);
    if (r < 0) return r;
    static const double tv[3] = { -1, 0, 1 };
    static const char* const tl[3] = { ("\xe2\x88\x92" "1"), "0", "+1" };  // U+2212 minus, then the digit
    pdp_style sw;
    pdp_style_default(&sw);
    sw.color = pdp_cycle_color(3);  // red, over the blue steps
    sw.width_pt = 0.8;
    sw.dashed = 1;
    for (int j = 0; j < (nj > 0 ? nj : 1); j++) {
        pdp_panel* p = pdp_figure_add_panel(f);
        if (!p) break;
        pdp_panel_set_yticks(p, 3, tv, tl);
        pdp_panel_set_legend(p, PDP_LEGEND_NONE);
        if (nj == 0) {
            pdp_panel_add_note(p, "one link: no joint, no torque");
            break;
        }
        char lab[96];
        if (nj == 1) snprintf(lab, sizeof lab, "sign of h<sub>z</sub>");
        else snprintf(lab, sizeof lab, "joint %d: sign of h<sub>z</sub>", j + 1);
        pdp_panel_set_ylabel(p, lab);
        int ns = c->in->nswitch && c->in->switch_t && j < c->in->njoint ? c->in->nswitch[j] : 0;
        // Mid steps put each change halfway between the samples around it,
        // within half a sample of the root-found time.
        pdp_panel_step(p, t, tr->col[tr->c_torque + j], n, PDP_STEP_MID, NULL, NULL);
        if (ns > 0 && c->in->switch_t[j]) {
            pdp_panel_vlines(p, c->in->switch_t[j], ns, NULL, &sw);
            snprintf(lab, sizeof lab, "dashed red: %d switch%s found by root finding", ns,
                     ns == 1 ? "" : "es");
        } else {
            snprintf(lab, sizeof lab, "no switch found by root finding");
        }
        pdp_panel_add_note(p, lab);
    }
    *out = f;
    return 0;
}

/* ---- summary page ---------------------------------------------------------- */

typedef struct page {
    pdr_canvas* cv;
    cairo_t*    cr;
    double      w, h, margin, y;
    int         first;
} page;

static int summary_break(fig_ctx* c, page* pg, double need, double font)
{
    if (pg->y + need <= pg->h - pg->margin) return 0;
    int r = pdr_canvas_new_page(pg->cv, pg->w, pg->h);
    if (r < 0) return r;
    pg->cr = pdr_canvas_cairo(pg->cv);
    pg->y = pg->margin;
    cairo_set_source_rgb(pg->cr, 0.33, 0.33, 0.33);
    double hh;
    r = pdr_text_draw_wrap(c->text, pg->cr, "Run summary (continued)", font, pg->margin, pg->y,
                           pg->w - 2 * pg->margin, &hh);
    pg->y += hh + 0.8 * font;
    cairo_set_source_rgb(pg->cr, 0, 0, 0);
    return r;
}

static int draw_summary(fig_ctx* c, pdr_canvas* cv, double w, double h)
{
    double pt = c->fig->dpi / 72.0, font = SUMMARY_PT * pt, big = SUMMARY_TITLE_PT * pt;
    double head = SUMMARY_HEAD_PT * pt;
    int r = pdr_canvas_new_page(cv, w, h);
    if (r < 0) return r;
    page pg = { cv, pdr_canvas_cairo(cv), w, h, 4 * font, 4 * font, 1 };
    double hh, width = w - 2 * pg.margin;
    r = pdr_text_draw_wrap(c->text, pg.cr, "<b>Run summary</b>", big, pg.margin, pg.y, width, &hh);
    pg.y += hh + 0.6 * font;
    if (r == 0 && c->alert) {
        cairo_set_source_rgb(pg.cr, 0.8, 0, 0);
        r = pdr_text_draw_wrap(c->text, pg.cr, c->alert, font, pg.margin, pg.y, width, &hh);
        cairo_set_source_rgb(pg.cr, 0, 0, 0);
        pg.y += hh + 0.6 * font;
    }
    // One key column for every section, as wide as the widest key (at most
    // 40 % of the line), so the values line up down the whole page.
    double kw = 0;
    for (int si = 0; si < c->in->nsection; si++) {
        const pd_report_section* sec = &c->in->section[si];
        for (int i = 0; i < sec->n; i++) {
            char* k = pdr_text_escape(sec->key[i]);
            if (!k) return -ENOMEM;
            pdr_text_box tb;
            pdr_text_measure(c->text, k, font, &tb);
            kw = fmax(kw, tb.w);
            free(k);
        }
    }
    kw = fmin(kw, 0.4 * width);
    double gap = 1.5 * font;
    for (int si = 0; si < c->in->nsection && r == 0; si++) {
        const pd_report_section* sec = &c->in->section[si];
        char* title = pdr_text_escape(sec->title ? sec->title : "");
        if (!title) return -ENOMEM;
        char* mk = malloc(strlen(title) + 8);
        if (!mk) {
            free(title);
            return -ENOMEM;
        }
        sprintf(mk, "<b>%s</b>", title);
        free(title);
        pdr_text_box tb;
        pdr_text_measure_wrap(c->text, mk, head, width, &tb);
        // Keep a heading with at least its first line.
        r = summary_break(c, &pg, tb.h + 0.4 * font + 2 * font, font);
        if (r == 0) {
            pg.y += si > 0 ? 0.8 * font : 0;
            r = pdr_text_draw_wrap(c->text, pg.cr, mk, head, pg.margin, pg.y, width, &hh);
            pg.y += hh + 0.4 * font;
        }
        free(mk);
        for (int i = 0; i < sec->n && r == 0; i++) {
            char* k = pdr_text_escape(sec->key[i]);
            char* v = pdr_text_escape(sec->value[i]);
            if (!k || !v) {
                free(k);
                free(v);
                return -ENOMEM;
            }
            pdr_text_box kb, vb, one;
            pdr_text_measure_wrap(c->text, k, font, kw, &kb);
            double vx = pg.margin + kw + gap, vw = width - kw - gap;
            pdr_text_measure_wrap(c->text, v, font, vw, &vb);
            pdr_text_measure(c->text, "X", font, &one);
            // A value without a key that needs more than one line of the
            // value column (a warning) takes the whole line, indented, and
            // wraps there rather than running down the page.
            if (!sec->key[i][0] && vb.h > 1.5 * one.h) {
                vx = pg.margin + 2 * font;
                vw = width - 2 * font;
                pdr_text_measure_wrap(c->text, v, font, vw, &vb);
            }
            double rh = fmax(kb.h, vb.h);
            r = summary_break(c, &pg, rh, font);
            if (r == 0) {
                cairo_set_source_rgb(pg.cr, 0.33, 0.33, 0.33);
                pdr_text_draw_wrap(c->text, pg.cr, k, font, pg.margin, pg.y, kw, NULL);
                cairo_set_source_rgb(pg.cr, 0, 0, 0);
                pdr_text_draw_wrap(c->text, pg.cr, v, font, vx, pg.y, vw, NULL);
                pg.y += rh + 0.25 * font;
            }
            free(k);
            free(v);
        }
    }
    return r;
}

/* figures/path: every mass's absolute path, equal aspect, coloured by time. */
static int build_path(fig_ctx* c, pdp_figure** out)
{
    const pd_traj* tr = c->in->traj;
    const double* X[PD_MAX_LINKS];
    const double* Y[PD_MAX_LINKS];
    for (int i = 0; i < tr->nlink && i < PD_MAX_LINKS; i++) {
        X[i] = tr->col[tr->c_abs + 2 * i];
        Y[i] = tr->col[tr->c_abs + 2 * i + 1];
    }
    pd_path_run run = { NULL, tr->nrow, tr->nlink, tr->col[tr->c_t], X, Y };
    pdp_figure_settings fs;
    settings(c, &fs, c->fig->width);
    return pd_path_figure(out, c->text, &fs, &run, 1);
}

/* Height of a figure of one panel per link: the diagnostics' panel share,
 * within the pixel limit. */
static double per_link_height(const fig_ctx* c, int nlink)
{
    double h = 140.0 + 300.0 * nlink, hmax = (double)PD_MAX_PIXELS / c->fig->width;
    return fmin(fmin(h, 8192.0), hmax);
}

/* The dynamics figures [figures] analysis asks for (figure_phase.h), in
 * every format; path is a buffer of plen bytes. */
static int write_analysis(fig_ctx* c, unsigned formats, const char* outdir, char* path, size_t plen)
{
    const pd_figures_input* in = c->in;
    static const struct { unsigned bit; const char* name; } figs[] = {
        { PD_AFIG_PHASE, "phase" }, { PD_AFIG_POINCARE, "poincare" }, { PD_AFIG_SPECTRUM, "spectrum" },
    };
    for (size_t k = 0; k < sizeof figs / sizeof figs[0]; k++) {
        if (!(in->analysis & figs[k].bit)) continue;
        pdp_figure_settings fs;
        pdp_figure* f = NULL;
        int e;
        if (figs[k].bit == PD_AFIG_PHASE) {
            settings(c, &fs, per_link_height(c, in->traj->nlink));
            e = pd_phase_figure(&f, c->text, &fs, in->traj);
        } else if (figs[k].bit == PD_AFIG_POINCARE) {
            if (!in->section_points || !in->surface) continue;
            settings(c, &fs, c->fig->width);
            e = pd_poincare_figure(&f, c->text, &fs, in->surface, in->section_points);
        } else {
            if (!in->spectrum) continue;
            settings(c, &fs, per_link_height(c, in->spectrum->nlink));
            e = pd_spectrum_figure(&f, c->text, &fs, in->spectrum);
        }
        if (e < 0) {
            snprintf(c->err, c->errlen, "%s: %s (figure %d px wide at %g dpi)", figs[k].name, strerror(-e),
                     c->fig->width, c->fig->dpi);
            return e == -EINVAL ? PD_ERR_INPUT : PD_ERR_RENDER;
        }
        for (int i = 0; i < PD_FIGURE_NFORMATS; i++) {
            if (!(formats & pd_figure_formats[i].bit)) continue;
            snprintf(path, plen, "%s/figures/%s.%s", outdir, figs[k].name, pdr_format_ext(pd_figure_formats[i].fmt));
            if ((e = pdp_figure_write(f, path, pd_figure_formats[i].fmt, c->err, c->errlen)) < 0) {
                pdp_figure_destroy(f);
                return map_err(e);
            }
        }
        pdp_figure_destroy(f);
    }
    return 0;
}

static int write_report(fig_ctx* c, pdp_figure* diag, pdp_figure* torque, pdp_figure* pathf,
                        const char* path)
{
    double w, h, dpi, tw, th;
    pdp_figure_size(diag, &w, &h, &dpi);
    pdp_figure_size(torque, &tw, &th, NULL);
    pdr_canvas* cv;
    int r = pdr_canvas_open(&cv, path, PDR_FORMAT_PDF, w, h, dpi, c->err, c->errlen);
    if (r < 0) return map_err(r);
    pdr_canvas_set_software(cv, "pendulum " PD_VERSION);
    r = pdp_figure_draw(diag, pdr_canvas_cairo(cv));
    if (r == 0) r = pdr_canvas_new_page(cv, tw, th);
    if (r == 0) r = pdp_figure_draw(torque, pdr_canvas_cairo(cv));
    if (pathf) {
        double pw, ph;
        pdp_figure_size(pathf, &pw, &ph, NULL);
        if (r == 0) r = pdr_canvas_new_page(cv, pw, ph);
        if (r == 0) r = pdp_figure_draw(pathf, pdr_canvas_cairo(cv));
    }
    if (r == 0) r = draw_summary(c, cv, w, h);
    if (r < 0) {
        pdr_canvas_abort(cv);
        snprintf(c->err, c->errlen, "%s: drawing failed: %s", path, strerror(-r));
        return map_err(r);
    }
    r = pdr_canvas_close(cv, c->err, c->errlen);
    return r < 0 ? map_err(r) : 0;
}

static char* make_alert(const pd_figures_input* in)
{
    if (!in->stopped_early) return NULL;
    const pd_traj* tr = in->traj;
    char ts[64] = "?";
    if (tr->nrow > 0) snprintf(ts, sizeof ts, "%.6g", tr->col[tr->c_t][tr->nrow - 1]);
    char* why = pdr_text_escape(in->stopped_early);
    if (!why) return NULL;
    size_t n = strlen(why) + 128;
    char* s = malloc(n);
    if (s) snprintf(s, n, "<b>Run stopped early at t = %s s: %s</b>", ts, why);
    free(why);
    return s;
}

int pd_figures_font(const char* requested, char* used, size_t usedlen, int* fallback,
                    char* warn, size_t warnlen, char* err, size_t errlen)
{
    char fam[128];
    int fr = pdr_text_font_resolve(requested, "DejaVu Sans", used, usedlen, fam, sizeof fam);
    *fallback = fr == 1;
    if (warn && warnlen) warn[0] = 0;
    if (fr < 0) {
        snprintf(err, errlen, "%.400s: cannot load font file, and fontconfig has no match for"
                 " DejaVu Sans (install fonts-dejavu-core)", requested);
        return PD_ERR_RENDER;
    }
    if (*fallback && warn)
        snprintf(warn, warnlen, "warning: %.400s: cannot load font file; drawing with"
                 " fontconfig's match for DejaVu Sans instead (%s, %.400s): figures and frames"
                 " are not byte-reproducible", requested, fam, used);
    return 0;
}

int pd_figures_write(const pd_figures_input* in, const pd_scenario_figures* fig, unsigned formats,
                     const char* outdir, char* err, size_t errlen)
{
    char dummy[8];
    if (!err || errlen == 0) {
        err = dummy;
        errlen = sizeof dummy;
    }
    err[0] = 0;
    if (!in || !in->traj || !fig || !outdir) {
        snprintf(err, errlen, "missing input");
        return PD_ERR_INPUT;
    }
    size_t plen = strlen(outdir) + 64;
    char* path = malloc(plen);
    if (!path) {
        snprintf(err, errlen, "out of memory");
        return PD_ERR_RENDER;
    }
    fig_ctx c = { in, fig, NULL, NULL, err, errlen };
    pdp_figure *diag = NULL, *torque = NULL, *pathf = NULL;
    int r = 0, e;
    // The font first: a run that cannot draw leaves no empty figures/.
    char terr[256];
    e = pdr_text_create(&c.text, in->font_file, terr, sizeof terr);
    if (e < 0) {
        snprintf(err, errlen, "%s", terr);
        r = PD_ERR_RENDER;
        goto done;
    }
    snprintf(path, plen, "%s/figures", outdir);
    // One level only: the output directory itself was checked by the caller.
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        r = pd_err_errno(errno, err, errlen, "%s: cannot create directory", path);
        goto done;
    }
    if (in->stopped_early && !(c.alert = make_alert(in))) {
        r = render_fail(&c, "alert line", -ENOMEM);
        goto done;
    }
    if ((e = build_diagnostics(&c, &diag)) < 0 || (e = pdp_figure_status(diag)) < 0) {
        r = e == -EINVAL ? PD_ERR_INPUT : PD_ERR_RENDER;
        snprintf(err, errlen, "diagnostics: %s (figure %dx%d px at %g dpi)",
                 strerror(-e), fig->width, fig->height, fig->dpi);
        goto done;
    }
    if ((e = build_torque(&c, &torque)) < 0 || (e = pdp_figure_status(torque)) < 0) {
        r = e == -EINVAL ? PD_ERR_INPUT : PD_ERR_RENDER;
        snprintf(err, errlen, "torque direction: %s (figure %dx%d px at %g dpi)",
                 strerror(-e), fig->width, fig->torque_height, fig->dpi);
        goto done;
    }
    if ((e = build_path(&c, &pathf)) < 0 || (e = pdp_figure_status(pathf)) < 0) {
        r = e == -EINVAL ? PD_ERR_INPUT : PD_ERR_RENDER;
        snprintf(err, errlen, "figures: path: %s (figure %dx%d px at %g dpi)", strerror(-e), fig->width,
                 fig->width, fig->dpi);
        goto done;
    }
    const pd_figure_format* fmts = pd_figure_formats;
    for (int i = 0; i < PD_FIGURE_NFORMATS; i++) {
        if (!(formats & fmts[i].bit)) continue;
        const char* ext = pdr_format_ext(fmts[i].fmt);
        snprintf(path, plen, "%s/figures/diagnostics.%s", outdir, ext);
        if ((e = pdp_figure_write(diag, path, fmts[i].fmt, err, errlen)) < 0) {
            r = map_err(e);
            goto done;
        }
        snprintf(path, plen, "%s/figures/torque_direction.%s", outdir, ext);
        if ((e = pdp_figure_write(torque, path, fmts[i].fmt, err, errlen)) < 0) {
            r = map_err(e);
            goto done;
        }
        snprintf(path, plen, "%s/figures/path.%s", outdir, ext);
        if ((e = pdp_figure_write(pathf, path, fmts[i].fmt, err, errlen)) < 0) {
            r = map_err(e);
            goto done;
        }
    }
    if ((r = write_analysis(&c, formats, outdir, path, plen)) < 0) goto done;
    snprintf(path, plen, "%s/report.pdf", outdir);
    r = write_report(&c, diag, torque, pathf, path);
    if (r == 0) {
        // Success may still carry a warning for the caller to print.
        long bad = pdp_figure_nonfinite(diag) + pdp_figure_nonfinite(torque);
        if (bad > 0)
            snprintf(err, errlen, "warning: %ld non-finite sample%s left out of the plots",
                     bad, bad == 1 ? "" : "s");
    }
done:
    pdp_figure_destroy(diag);
    pdp_figure_destroy(torque);
    pdp_figure_destroy(pathf);
    pdr_text_destroy(c.text);
    free(c.alert);
    free(path);
    return r;
}
