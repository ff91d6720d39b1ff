#include "figures/figure_path.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot_image.h"
#include "plot/text.h"

/* Longer paths are thinned to every k-th sample for drawing. */
#define MAX_PATH_POINTS 20000
/* Layout passes for equal aspect: the axes box depends on the tick labels,
 * which depend on the limits. */
#define ASPECT_PASSES 3

/* Every k-th of n values (and the last) into out; returns the count. */
static int thin(const double* v, int n, int k, double* out)
{
    int m = 0;
    for (int i = 0; i < n; i += k) out[m++] = v[i];
    if (n > 0 && (n - 1) % k != 0) out[m++] = v[n - 1];
    return m;
}

/* Widens the smaller of the two ranges about its centre so that one metre
 * takes as many px across as up in the axes box the figure gets. */
static int equal_aspect(pdp_figure* f, pdp_panel* p, double xlo, double xhi, double ylo, double yhi)
{
    cairo_surface_t* rs = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, NULL);
    double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    int r = 0;
    pdp_figure_set_xlimits(f, xlo, xhi);
    pdp_panel_set_ylimits(p, ylo, yhi);
    for (int pass = 0; pass < ASPECT_PASSES && r == 0; pass++) {
        cairo_t* cr = cairo_create(rs);
        r = pdp_figure_draw(f, cr);
        cairo_destroy(cr);
        double box[4];
        if (r < 0 || pdp_figure_axes(f, 0, box, NULL, NULL) < 0 || !(box[2] > 0 && box[3] > 0)) break;
        double s = fmax((xhi - xlo) / box[2], (yhi - ylo) / box[3]);  // m per px
        pdp_figure_set_xlimits(f, cx - 0.5 * s * box[2], cx + 0.5 * s * box[2]);
        pdp_panel_set_ylimits(p, cy - 0.5 * s * box[3], cy + 0.5 * s * box[3]);
    }
    cairo_surface_destroy(rs);
    return r;
}

int pd_path_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs0,
                   const pd_path_run* runs, int nrun)
{
    *out = NULL;
    if (nrun < 1 || !runs) return -EINVAL;
    pdp_figure_settings fs = *fs0;
    fs.xlabel = "<i>X</i> [m]";
    fs.title = nrun == 1 ? "Paths of the masses in the plane" : "Paths of the masses in the plane, runs overlaid";
    pdp_figure* f;
    int r = pdp_figure_create(&f, text, &fs);
    if (r < 0) return r;
    pdp_panel* p = pdp_figure_add_panel(f);
    if (!p) {
        r = pdp_figure_status(f);
        pdp_figure_destroy(f);
        return r < 0 ? r : -ENOMEM;
    }
    pdp_panel_set_ylabel(p, "<i>Y</i> [m]");
    int nmax = 1;
    for (int k = 0; k < nrun; k++) nmax = runs[k].n > nmax ? runs[k].n : nmax;
    double* bx = malloc(sizeof(double) * (size_t)(MAX_PATH_POINTS + 2));
    double* by = malloc(sizeof(double) * (size_t)(MAX_PATH_POINTS + 2));
    double* bt = malloc(sizeof(double) * (size_t)(MAX_PATH_POINTS + 2));
    if (!bx || !by || !bt) {
        r = -ENOMEM;
        goto done;
    }
    // The pivot belongs in the picture even when the masses stay away from it.
    double xlo = 0, xhi = 0, ylo = 0, yhi = 0, tlo = INFINITY, thi = -INFINITY;
    for (int k = 0; k < nrun; k++)
        for (int i = 0; i < runs[k].nlink; i++)
            for (int j = 0; j < runs[k].n; j++) {
                double x = runs[k].X[i][j], y = runs[k].Y[i][j];
                if (!isfinite(x) || !isfinite(y)) continue;
                xlo = fmin(xlo, x);
                xhi = fmax(xhi, x);
                ylo = fmin(ylo, y);
                yhi = fmax(yhi, y);
            }
    if (nrun == 1 && runs[0].n > 0) {
        tlo = runs[0].t[0];
        thi = runs[0].t[runs[0].n - 1];
        if (thi > tlo) {
            pdp_colorscale cs;
            pdp_colorscale_default(&cs);
            cs.lo = tlo;
            cs.hi = thi;
            pdp_panel_set_colorscale(p, &cs);
        }
    }
    for (int k = 0; k < nrun; k++) {
        const pd_path_run* rn = &runs[k];
        int step = (rn->n + MAX_PATH_POINTS - 1) / MAX_PATH_POINTS;
        if (step < 1) step = 1;
        char* esc = rn->label ? pdr_text_escape(rn->label) : NULL;
        if (rn->label && !esc) {
            r = -ENOMEM;
            goto done;
        }
        for (int i = 0; i < rn->nlink; i++) {
            int m = thin(rn->X[i], rn->n, step, bx);
            thin(rn->Y[i], rn->n, step, by);
            thin(rn->t, rn->n, step, bt);
            pdp_style st;
            pdp_style_default(&st);
            // The outer mass widest; inner ones thinner (and lighter when overlaid).
            st.width_pt = rn->nlink > 1 ? 0.8 + 0.9 * i / (rn->nlink - 1) : 1.5;
            char label[256];
            if (nrun == 1) {
                snprintf(label, sizeof label, "mass %d", i + 1);
                if (thi > tlo) pdp_panel_cline(p, bx, by, bt, m, NULL, &st);
                else pdp_panel_line(p, bx, by, m, label, &st);
            } else {
                st.color = pdp_cycle_color(k);
                st.alpha = i == rn->nlink - 1 ? 1.0 : 0.45;
                snprintf(label, sizeof label, "%s", esc ? esc : "run");
                pdp_panel_line(p, bx, by, m, i == rn->nlink - 1 ? label : NULL, &st);
            }
        }
        free(esc);
    }
    if (nrun == 1 && thi > tlo) {
        pdp_panel_colorbar(p, "time", "s");
        pdp_panel_set_legend(p, PDP_LEGEND_NONE);
        char note[96];
        snprintf(note, sizeof note, "%d mass%s; the outer drawn widest", runs[0].nlink,
                 runs[0].nlink == 1 ? "" : "es");
        pdp_panel_add_note(p, note);
    }
    // The pivot: a small black cross.
    {
        double span = fmax(fmax(xhi - xlo, yhi - ylo), 1e-3), a = 0.015 * span;
        double cxs[2] = { -a, a }, cys[2] = { 0, 0 }, vxs[2] = { 0, 0 }, vys[2] = { -a, a };
        pdp_style ps;
        pdp_style_default(&ps);
        ps.color = 0x000000;
        ps.width_pt = 1.2;
        pdp_panel_line(p, cxs, cys, 2, "pivot", &ps);
        pdp_panel_line(p, vxs, vys, 2, NULL, &ps);
        double pad = 0.05 * span;
        xlo -= pad;
        xhi += pad;
        ylo -= pad;
        yhi += pad;
    }
    if ((r = pdp_figure_status(f)) == 0) r = equal_aspect(f, p, xlo, xhi, ylo, yhi);
done:
    free(bx);
    free(by);
    free(bt);
    if (r < 0) {
        pdp_figure_destroy(f);
        return r;
    }
    *out = f;
    return 0;
}
