/* plot_legend — the legend of a panel: its entries (series with a label)
 * in rows and up to LEG_MAX_COLS columns of a line sample (or an image's
 * NaN swatch) and the label, in a framed box inside the axes.  Of the
 * corners and edge middles, in matplotlib's order of preference, the box
 * goes where it hides the fewest points and segments.  A legend that does
 * not fit, or would cover too much of its axes, is not drawn; the layout
 * says so in the panel's note (pdp__legend_fits).  The drawn box is kept in
 * the panel's legend_box for pdp_figure_legend(). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot_priv.h"

/* Proportions, in units of the base font size (matplotlib's defaults). */
#define LEG_BORDER   0.4    // legend: frame to content
#define LEG_HANDLE   2.0    // legend: length of the line sample
#define LEG_TEXTPAD  0.8    // legend: sample to label
#define LEG_SPACING  0.5    // legend: between rows
#define LEG_COLSPACE 2.0    // legend: between columns
#define LEG_INSET    0.5    // legend: axes edge to frame
/* A legend larger than this share of its axes box, or of more columns,
 * would hide more than it explains: it is left out, with a note. */
#define LEG_MAX_AREA 0.35
#define LEG_MAX_COLS 3

typedef struct legend_geom {
    int    n, rows, cols;
    double w, h, row_h, col_w[PDP_MAX_TICKS];
} legend_geom;

static int legend_measure(pdp_figure* f, const pdp_panel* p, legend_geom* g)
{
    memset(g, 0, sizeof(*g));
    double wmax = 0, hmax = 0;
    for (int j = 0; j < p->nseries; j++) {
        if (!pdp__in_legend(p, &p->s[j])) continue;
        pdr_text_box tb = pdp__measure(f, p->s[j].label, f->font);
        wmax = fmax(wmax, tb.w);
        hmax = fmax(hmax, tb.h);
        g->n++;
    }
    if (g->n == 0) return 0;
    double bp = LEG_BORDER * f->font, sp = LEG_SPACING * f->font;
    g->row_h = fmax(hmax, f->lab_h);
    double avail = p->box[3] - 2 * LEG_INSET * f->font - 2 * bp;
    int rows = (int)floor((avail + sp) / (g->row_h + sp));
    if (rows < 1) rows = 1;
    g->cols = (g->n + rows - 1) / rows;
    if (g->cols > LEG_MAX_COLS) return 0;
    g->rows = (g->n + g->cols - 1) / g->cols;
    // Column widths from their own labels.
    int k = 0;
    for (int j = 0; j < p->nseries; j++) {
        if (!pdp__in_legend(p, &p->s[j])) continue;
        int c = k++ / g->rows;
        g->col_w[c] = fmax(g->col_w[c], pdp__measure(f, p->s[j].label, f->font).w);
    }
    double w = 2 * bp + (g->cols - 1) * LEG_COLSPACE * f->font;
    for (int c = 0; c < g->cols; c++) w += (LEG_HANDLE + LEG_TEXTPAD) * f->font + g->col_w[c];
    g->w = w;
    g->h = 2 * bp + g->rows * g->row_h + (g->rows - 1) * sp;
    return g->w <= p->box[2] - 2 * LEG_INSET * f->font && g->h <= p->box[3] &&
           g->cols <= LEG_MAX_COLS && g->w * g->h <= LEG_MAX_AREA * p->box[2] * p->box[3];
}

int pdp__legend_fits(pdp_figure* f, const pdp_panel* p, int* entries)
{
    legend_geom g;
    int fits = legend_measure(f, p, &g);
    *entries = g.n;
    return fits;
}

/* How much data a legend at rectangle r (x0, y0, x1, y1) would hide:
 * points inside plus segments crossing it. */
static long legend_cover(const pdp_figure* f, const pdp_panel* p, const double r[4])
{
    long c = 0;
    for (int j = 0; j < p->nseries; j++) {
        const series* s = &p->s[j];
        if (s->kind == K_VLINES) {
            for (int i = 0; i < s->n; i++) {
                double x = pdp__map_x(f, p, s->x[i]);
                c += x >= r[0] && x <= r[2];
            }
            continue;
        }
        double *X, *Y;
        int nv;
        if (pdp__series_vertices(f, p, s, &X, &Y, &nv) < 0) return 0;
        for (int i = 0; i < nv; i++) {
            if (!isfinite(X[i]) || !isfinite(Y[i])) continue;
            int in = X[i] >= r[0] && X[i] <= r[2] && Y[i] >= r[1] && Y[i] <= r[3];
            c += in;
            if (!in && i + 1 < nv && isfinite(X[i + 1]) && isfinite(Y[i + 1])) {
                double a, b;
                c += pdp__clip_segment(r, X[i], Y[i], X[i + 1], Y[i + 1], &a, &b);
            }
        }
        free(X);
        free(Y);
    }
    return c;
}

void pdp__draw_legend(pdp_figure* f, cairo_t* cr, pdp_panel* p)
{
    legend_geom g;
    memset(p->legend_box, 0, sizeof p->legend_box);
    if (p->legend == PDP_LEGEND_NONE) return;
    if (!legend_measure(f, p, &g)) return;
    const double* b = p->box;
    double in = LEG_INSET * f->font;
    double xl = b[0] + in, xr = b[0] + b[2] - in - g.w, xc = b[0] + (b[2] - g.w) / 2;
    double yt = b[1] + in, yb = b[1] + b[3] - in - g.h, yc = b[1] + (b[3] - g.h) / 2;
    // matplotlib's order of preference for "best".
    const double cand[9][2] = {
        { xr, yt }, { xl, yt }, { xl, yb }, { xr, yb }, { xr, yc },
        { xl, yc }, { xc, yb }, { xc, yt }, { xc, yc },
    };
    int best = 0;
    long best_c = -1;
    for (int i = 0; i < 9; i++) {
        double r[4] = { cand[i][0], cand[i][1], cand[i][0] + g.w, cand[i][1] + g.h };
        long c = legend_cover(f, p, r);
        if (best_c < 0 || c < best_c) {
            best_c = c;
            best = i;
        }
        if (c == 0) break;
    }
    double x = cand[best][0], y = cand[best][1], rad = 0.2 * f->font;
    p->legend_box[0] = x;
    p->legend_box[1] = y;
    p->legend_box[2] = g.w;
    p->legend_box[3] = g.h;
    cairo_new_sub_path(cr);
    cairo_arc(cr, x + g.w - rad, y + rad, rad, -M_PI / 2, 0);
    cairo_arc(cr, x + g.w - rad, y + g.h - rad, rad, 0, M_PI / 2);
    cairo_arc(cr, x + rad, y + g.h - rad, rad, M_PI / 2, M_PI);
    cairo_arc(cr, x + rad, y + rad, rad, M_PI, 1.5 * M_PI);
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 0.8 * f->pt);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_stroke(cr);
    double bp = LEG_BORDER * f->font, sp = LEG_SPACING * f->font;
    int k = 0;
    double cx = x + bp;
    for (int j = 0; j < p->nseries; j++) {
        const series* s = &p->s[j];
        if (!pdp__in_legend(p, s)) continue;
        int c = k / g.rows, r = k % g.rows;
        if (r == 0 && c > 0) cx += (LEG_HANDLE + LEG_TEXTPAD + LEG_COLSPACE) * f->font + g.col_w[c - 1];
        k++;
        double ym = y + bp + r * (g.row_h + sp) + g.row_h / 2;
        if (s->kind == K_IMAGE) {
            pdp__draw_swatch(f, cr, p, cx, ym - 0.35 * f->font, LEG_HANDLE * f->font, 0.7 * f->font);
        } else {
            pdp__stroke_style(f, cr, &s->st);
            cairo_move_to(cr, cx, ym);
            cairo_line_to(cr, cx + LEG_HANDLE * f->font, ym);
            cairo_stroke(cr);
        }
        cairo_set_source_rgb(cr, 0, 0, 0);
        pdp__text(f, cr, s->label, f->font, cx + (LEG_HANDLE + LEG_TEXTPAD) * f->font, ym,
                  0, 0.5, 0);
    }
}
