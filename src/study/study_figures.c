#include "study/study_figures.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <stdint.h>

#include "figures/figures.h"
#include "plot/canvas.h"
#include "pd_config.h"
#include "pd_error.h"
#include "plot/plot.h"
#include "plot/text.h"

/* Pango markup of plain text. */
static void escape(const char* s, char* out, size_t n)
{
    size_t o = 0;
    for (; *s && o + 6 < n; s++) {
        const char* r = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" : NULL;
        if (r) {
            memcpy(out + o, r, strlen(r));
            o += strlen(r);
        } else {
            out[o++] = *s;
        }
    }
    out[o] = 0;
}

static void fig_settings(const pd_scenario_figures* fig, pdp_figure_settings* fs, double w, double h)
{
    pdp_figure_default_settings(fs);
    fs->width = w;
    fs->height = h;
    fs->dpi = fig->dpi;
}

static int build_formulations(const pd_study* st, const pd_scenario* sc, pdr_text* text, pdp_figure** out)
{
    char title[4096], tol[32], ref[512], why[400];
    pdp_format_sci(st->rtol, 0, tol, sizeof tol);
    // The key lives in the title (one colour per formulation): seven entries
    // and the failure reasons do not fit in a panel's corner.
    size_t o = (size_t)snprintf(title, sizeof title, "Formulations side by side: %d link%s, rtol = atol = %s\n",
                                sc->model.links, sc->model.links == 1 ? "" : "s", tol);
    int on_line = 0;
    for (int i = 0; i < st->nentry && o < sizeof title; i++) {
        const pd_study_entry* e = &st->entry[i];
        uint32_t col = pdp_cycle_color(i);
        if (e->success) {
            o += (size_t)snprintf(title + o, sizeof title - o, "%s<span foreground=\"#%06x\">\xe2\x94\x81\xe2\x94\x81 %s</span>",
                                  on_line ? "    " : "", (unsigned)col, e->name);
            on_line++;
        } else {
            escape(e->reason, why, sizeof why);
            o += (size_t)snprintf(title + o, sizeof title - o,
                                  "%s<span foreground=\"#%06x\">\xe2\x94\x85\xe2\x94\x85 %s \xe2\x80\x94 failed at t = %.3g s: %s</span>\n",
                                  on_line ? "\n" : "", (unsigned)col, e->name, e->t_reached, why);
            on_line = 0;
        }
        if (on_line == 4 && i + 1 < st->nentry && o < sizeof title) {
            o += (size_t)snprintf(title + o, sizeof title - o, "\n");
            on_line = 0;
        }
    }
    while (o > 0 && o < sizeof title && title[o - 1] == '\n') title[--o] = 0;
    escape(st->reference, ref, sizeof ref);
    char xlabel[] = "t [s]";
    char dpos_title[700];
    snprintf(dpos_title, sizeof dpos_title, "Position difference to the reference, max over coordinates\n"
             "reference: %s", ref);
    pdp_figure_settings fs;
    fig_settings(&sc->figures, &fs, sc->figures.width, sc->figures.height * 1.25);
    fs.title = title;
    fs.xlabel = xlabel;
    int r = pdp_figure_create(out, text, &fs);
    if (r < 0) return r;
    pdp_figure* f = *out;
    pdp_figure_set_xlimits(f, st->t[0], st->t[st->nsample - 1]);
    static const char* const ylabel[4] = { "|g| [m<sup>2</sup>]", "|W<sup>T</sup>u| [m<sup>2</sup>/s]", "[J]", "[m]" };
    const char* const ptitle[4] = {
        "Position constraint |g|, max over links",
        "Velocity constraint |W<sup>T</sup>u|, max over links",
        st->friction > 0 ? "Energy balance error |E(t) + W(t) \xe2\x88\x92 E(0)|\n"
                           "W = friction work so far, Simpson's rule on the samples"
                         : "Energy error |E(t) \xe2\x88\x92 E(0)| (no friction)",
        dpos_title,
    };
    for (int k = 0; k < 4; k++) {
        pdp_panel* p = pdp_figure_add_panel(f);
        if (!p) break;
        pdp_panel_set_title(p, ptitle[k]);
        pdp_panel_set_ylabel(p, ylabel[k]);
        pdp_panel_set_yscale(p, PDP_SCALE_LOG);
        pdp_panel_set_legend(p, PDP_LEGEND_NONE);
        if (k == 2 && st->energy_note[0]) {
            char note[300];
            escape(st->energy_note, note, sizeof note);
            pdp_panel_add_note(p, note);
        }
        for (int i = 0; i < st->nentry; i++) {
            const pd_study_entry* e = &st->entry[i];
            const double* v = k == 0 ? e->g : k == 1 ? e->wu : k == 2 ? e->energy : e->dpos;
            pdp_style sty;
            pdp_style_default(&sty);
            sty.color = pdp_cycle_color(i);
            sty.width_pt = 1.0;
            sty.dashed = !e->success;
            pdp_panel_line(p, st->t, v, e->n, NULL, &sty);
        }
    }
    return pdp_figure_status(f);
}

/* One side of the work-precision diagram: error against log10(time) or log10(steps). */
static int build_wp(const pd_study_wp* wp, const pd_scenario* sc, pdr_text* text, int by_steps, pdp_figure** out)
{
    char title[256], lo[32], hi[32];
    pdp_format_sci(wp->rtol[0], 0, lo, sizeof lo);
    pdp_format_sci(wp->rtol[wp->ntol - 1], 0, hi, sizeof hi);
    snprintf(title, sizeof title, by_steps ? "Work-precision: error against steps"
                                           : "Work-precision: error against integration time (median of %d)",
             wp->repeats);
    pdp_figure_settings fs;
    fig_settings(&sc->figures, &fs, sc->figures.width, sc->figures.height);
    fs.title = title;
    fs.xlabel = by_steps ? "log<sub>10</sub> steps" : "log<sub>10</sub> (integration time / ms)";
    int r = pdp_figure_create(out, text, &fs);
    if (r < 0) return r;
    pdp_panel* p = pdp_figure_add_panel(*out);
    if (!p) return pdp_figure_status(*out);
    char pt[600], ref[400];
    escape(wp->reference, ref, sizeof ref);
    snprintf(pt, sizeof pt, "max position error over the samples, rtol = atol from %s to %s\nreference: %s\n"
             "at most %d steps per output interval", lo, hi, ref, PD_STUDY_MAX_STEPS);
    pdp_panel_set_title(p, pt);
    pdp_panel_set_ylabel(p, "max |q \xe2\x88\x92 q<sub>ref</sub>| [m]");
    pdp_panel_set_yscale(p, PDP_SCALE_LOG);
    pdp_panel_set_legend(p, by_steps ? PDP_LEGEND_BEST : PDP_LEGEND_NONE);
    double x[PD_STUDY_MAX_TOLS], y[PD_STUDY_MAX_TOLS];
    for (int i = 0; i < wp->nentry; i++) {
        int nok = 0;
        for (int k = 0; k < wp->ntol; k++) {
            size_t at = (size_t)i * (size_t)wp->ntol + (size_t)k;
            double w = by_steps ? (double)wp->steps[at] : 1e3 * wp->time_s[at];
            x[k] = wp->success[at] && w > 0 ? log10(w) : NAN;
            y[k] = wp->success[at] ? wp->pos_err[at] : NAN;
            nok += wp->success[at];
        }
        pdp_style sty;
        pdp_style_default(&sty);
        sty.color = pdp_cycle_color(i);
        char label[96];
        if (nok == wp->ntol) snprintf(label, sizeof label, "%s", wp->name[i]);
        else if (nok == 0) snprintf(label, sizeof label, "%s (failed at every tolerance)", wp->name[i]);
        else snprintf(label, sizeof label, "%s (failed at %d of %d tolerances)", wp->name[i], wp->ntol - nok, wp->ntol);
        pdp_panel_line(p, x, y, wp->ntol, label, &sty);
    }
    return pdp_figure_status(*out);
}

/* Two figures side by side on one canvas page (or file). */
static int draw_pair(pdp_figure* a, pdp_figure* b, cairo_t* cr)
{
    double w;
    pdp_figure_size(a, &w, NULL, NULL);
    int r = pdp_figure_draw(a, cr);
    if (r < 0) return r;
    cairo_save(cr);
    cairo_translate(cr, w, 0);
    r = pdp_figure_draw(b, cr);
    cairo_restore(cr);
    return r;
}

static int write_pair(pdp_figure* a, pdp_figure* b, const char* path, pdr_format fmt, char* err, size_t errlen)
{
    double w, h, dpi;
    pdp_figure_size(a, &w, &h, &dpi);
    pdr_canvas* cv;
    int r = pdr_canvas_open(&cv, path, fmt, 2 * w, h, dpi, err, errlen);
    if (r < 0) return r;
    r = draw_pair(a, b, pdr_canvas_cairo(cv));
    if (r < 0) {
        pdr_canvas_abort(cv);
        snprintf(err, errlen, "%s: drawing failed: %s", path, strerror(-r));
        return r;
    }
    return pdr_canvas_close(cv, err, errlen);
}

int pd_study_figures_write(const pd_study* st, const pd_study_wp* wp, const pd_scenario* sc, const char* dir,
                           const char* font_file,
                           char* err, size_t errlen)
{
    pdr_text* text = NULL;
    pdp_figure *ff = NULL, *wt = NULL, *ws = NULL;
    char terr[256], path[4200];
    int r = pdr_text_create(&text, font_file, terr, sizeof terr);
    if (r < 0) {
        snprintf(err, errlen, "study figures: %s", terr);
        return PD_ERR_RENDER;
    }
    int rc = PD_ERR_RENDER;
    if (st && (r = build_formulations(st, sc, text, &ff)) < 0) {
        snprintf(err, errlen, "study figures: formulations: %s", strerror(-r));
        goto done;
    }
    if (wp && ((r = build_wp(wp, sc, text, 0, &wt)) < 0 || (r = build_wp(wp, sc, text, 1, &ws)) < 0)) {
        snprintf(err, errlen, "study figures: work-precision: %s", strerror(-r));
        goto done;
    }
    const pd_figure_format* fmts = pd_figure_formats;
    for (int i = 0; i < PD_FIGURE_NFORMATS; i++) {
        if (!(sc->output.formats & fmts[i].bit)) continue;
        const char* ext = pdr_format_ext(fmts[i].fmt);
        if (ff) {
            snprintf(path, sizeof path, "%s/formulations.%s", dir, ext);
            if ((r = pdp_figure_write(ff, path, fmts[i].fmt, err, errlen)) < 0) goto io;
        }
        if (wt) {
            snprintf(path, sizeof path, "%s/work_precision.%s", dir, ext);
            if ((r = write_pair(wt, ws, path, fmts[i].fmt, err, errlen)) < 0) goto io;
        }
    }
    // report.pdf: one page per study.
    {
        snprintf(path, sizeof path, "%s/report.pdf", dir);
        double w, h, dpi;
        pdp_figure_size(ff ? ff : wt, &w, &h, &dpi);
        pdr_canvas* cv;
        if ((r = pdr_canvas_open(&cv, path, PDR_FORMAT_PDF, ff ? w : 2 * w, h, dpi, err, errlen)) < 0) goto io;
        if (ff) r = pdp_figure_draw(ff, pdr_canvas_cairo(cv));
        if (r == 0 && wt) {
            double w2, h2;
            pdp_figure_size(wt, &w2, &h2, NULL);
            if (ff) r = pdr_canvas_new_page(cv, 2 * w2, h2);
            if (r == 0) r = draw_pair(wt, ws, pdr_canvas_cairo(cv));
        }
        if (r < 0) {
            pdr_canvas_abort(cv);
            snprintf(err, errlen, "%s: drawing failed: %s", path, strerror(-r));
            goto done;
        }
        if ((r = pdr_canvas_close(cv, err, errlen)) < 0) goto io;
    }
    rc = 0;
    goto done;
io:
    rc = pd_err_is_class(r) ? r : pd_err_from_errno(-r);
done:
    pdp_figure_destroy(ff);
    pdp_figure_destroy(wt);
    pdp_figure_destroy(ws);
    pdr_text_destroy(text);
    return rc;
}
