/* plot_draw — a laid-out figure in Cairo strokes and text.
 *
 * Data map to px through each panel's box and ticks (log10 on a log axis,
 * where values <= 0 map to NaN).  Lines break at NaN, isolated points become
 * dots, segments are clipped to a margin of two line widths round the box;
 * steps go through their corners.  A panel is drawn as grid, series, frame,
 * ticks, labels, then legend and colorbar over the data, then its title and
 * note.  pdp_figure_draw lays the figure out anew each time (plot_layout.c),
 * so drawing twice gives the same picture; afterwards pdp_figure_axes and
 * pdp_figure_legend report where things went.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot_priv.h"

void pdp__set_color(cairo_t* cr, uint32_t c, double alpha)
{
    cairo_set_source_rgba(cr, ((c >> 16) & 255) / 255.0, ((c >> 8) & 255) / 255.0,
                          (c & 255) / 255.0, alpha);
}

double pdp__map_x(const pdp_figure* f, const pdp_panel* p, double v)
{
    return p->box[0] + (v - f->xlo) / (f->xhi - f->xlo) * p->box[2];
}

double pdp__map_y(const pdp_panel* p, double v)
{
    double a = p->yt.lo, b = p->yt.hi, t;
    if (p->yscale == PDP_SCALE_LOG) {
        if (!(v > 0)) return NAN;
        t = (log10(v) - log10(a)) / (log10(b) - log10(a));
    } else {
        t = (v - a) / (b - a);
    }
    return p->box[1] + p->box[3] * (1 - t);
}

int pdp__clip_segment(const double r[4], double x0, double y0, double x1, double y1,
                      double* ta, double* tb)
{
    double dx = x1 - x0, dy = y1 - y0, a = 0, b = 1;
    double pq[4][2] = { { -dx, x0 - r[0] }, { dx, r[2] - x0 }, { -dy, y0 - r[1] }, { dy, r[3] - y0 } };
    for (int i = 0; i < 4; i++) {
        double pp = pq[i][0], q = pq[i][1];
        if (pp == 0) {
            if (q < 0) return 0;
        } else {
            double t = q / pp;
            if (pp < 0) {
                if (t > b) return 0;
                if (t > a) a = t;
            } else {
                if (t < a) return 0;
                if (t < b) b = t;
            }
        }
    }
    *ta = a;
    *tb = b;
    return 1;
}

/* Path of a polyline in px; NaN points break it, isolated points become
 * dots (zero-length segments with round caps), segments are clipped to r. */
static void path_polyline(cairo_t* cr, const double* X, const double* Y, int n, const double r[4])
{
    int pen = 0;
    for (int i = 0; i < n; i++) {
        int ok = isfinite(X[i]) && isfinite(Y[i]);
        int prev = i > 0 && isfinite(X[i - 1]) && isfinite(Y[i - 1]);
        int next = i + 1 < n && isfinite(X[i + 1]) && isfinite(Y[i + 1]);
        if (ok && !prev && !next) {
            if (X[i] >= r[0] && X[i] <= r[2] && Y[i] >= r[1] && Y[i] <= r[3]) {
                cairo_move_to(cr, X[i], Y[i]);
                cairo_line_to(cr, X[i], Y[i]);
            }
            pen = 0;
            continue;
        }
        if (!ok || !next) {
            pen = 0;
            continue;
        }
        double a, b;
        double dx = X[i + 1] - X[i], dy = Y[i + 1] - Y[i];
        if (!pdp__clip_segment(r, X[i], Y[i], X[i + 1], Y[i + 1], &a, &b)) {
            pen = 0;
            continue;
        }
        if (!pen || a > 0) cairo_move_to(cr, X[i] + a * dx, Y[i] + a * dy);
        cairo_line_to(cr, X[i] + b * dx, Y[i] + b * dy);
        pen = b >= 1;
    }
}

int pdp__series_vertices(const pdp_figure* f, const pdp_panel* p, const series* s,
                         double** X, double** Y, int* nv)
{
    int n = s->n, m = s->kind == K_STEP && n > 0 ? 2 * n : n;
    *X = malloc(sizeof(double) * (size_t)(m ? m : 1));
    *Y = malloc(sizeof(double) * (size_t)(m ? m : 1));
    if (!*X || !*Y) {
        free(*X);
        free(*Y);
        *X = *Y = NULL;
        return -ENOMEM;
    }
    double* x = *X;
    double* y = *Y;
    int k = 0;
    if (s->kind != K_STEP) {
        for (int i = 0; i < n; i++) {
            x[k] = pdp__map_x(f, p, s->x[i]);
            y[k++] = pdp__map_y(p, s->y[i]);
        }
    } else if (n > 0) {
        x[k] = pdp__map_x(f, p, s->x[0]);
        y[k++] = pdp__map_y(p, s->y[0]);
        for (int i = 1; i < n; i++) {
            double xs = s->where == PDP_STEP_POST  ? s->x[i]
                        : s->where == PDP_STEP_PRE ? s->x[i - 1]
                                                   : 0.5 * (s->x[i - 1] + s->x[i]);
            x[k] = pdp__map_x(f, p, xs);
            y[k++] = pdp__map_y(p, s->y[i - 1]);
            x[k] = pdp__map_x(f, p, xs);
            y[k++] = pdp__map_y(p, s->y[i]);
        }
        x[k] = pdp__map_x(f, p, s->x[n - 1]);
        y[k++] = pdp__map_y(p, s->y[n - 1]);
    }
    *nv = k;
    return 0;
}

void pdp__stroke_style(pdp_figure* f, cairo_t* cr, const pdp_style* st)
{
    pdp__set_color(cr, st->color, st->alpha);
    double w = st->width_pt * f->pt;
    cairo_set_line_width(cr, w);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (st->dashed) {
        double d[2] = { 3.7 * w, 1.6 * w };  // matplotlib's "--" in line widths
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        cairo_set_dash(cr, d, 2, 0);
    } else {
        cairo_set_dash(cr, NULL, 0, 0);
    }
}

static void draw_series(pdp_figure* f, cairo_t* cr, const pdp_panel* p, const series* s)
{
    const double* b = p->box;
    pdp__stroke_style(f, cr, &s->st);
    double lw = s->st.width_pt * f->pt;
    if (s->kind == K_IMAGE) {
        pdp__draw_image(f, cr, p, s);
        return;
    }
    if (s->kind == K_CLINE) {
        pdp__draw_cline(f, cr, p, s);
        return;
    }
    if (s->kind == K_VLINES) {
        for (int i = 0; i < s->n; i++) {
            double x = pdp__map_x(f, p, s->x[i]);
            if (!(x >= b[0] - lw && x <= b[0] + b[2] + lw)) continue;
            cairo_move_to(cr, x, b[1]);
            cairo_line_to(cr, x, b[1] + b[3]);
        }
        cairo_stroke(cr);
        return;
    }
    double *X, *Y;
    int nv;
    if (pdp__series_vertices(f, p, s, &X, &Y, &nv) < 0) {
        pdp__fail(f, -ENOMEM);
        return;
    }
    if (s->kind == K_POINTS) {
        // A zero-length segment with round caps is a dot of the line's width.
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        cairo_set_dash(cr, NULL, 0, 0);
        for (int i = 0; i < nv; i++) {
            if (!(X[i] >= b[0] - lw && X[i] <= b[0] + b[2] + lw && Y[i] >= b[1] - lw && Y[i] <= b[1] + b[3] + lw))
                continue;
            cairo_move_to(cr, X[i], Y[i]);
            cairo_line_to(cr, X[i], Y[i]);
        }
        cairo_stroke(cr);
        free(X);
        free(Y);
        return;
    }
    double r[4] = { b[0] - 2 * lw, b[1] - 2 * lw, b[0] + b[2] + 2 * lw, b[1] + b[3] + 2 * lw };
    path_polyline(cr, X, Y, nv, r);
    cairo_stroke(cr);
    free(X);
    free(Y);
}

void pdp__text(pdp_figure* f, cairo_t* cr, const char* m, double size, double x, double y,
               double ax, double ay, double angle)
{
    if (m && *m && pdr_text_draw(f->text, cr, m, size, x, y, ax, ay, angle) < 0)
        pdp__fail(f, -ENOMEM);
}

/* ---- panels ------------------------------------------------------------ */

static int in_view(double v, double lo, double hi)
{
    double eps = 1e-9 * (hi - lo);
    return v >= lo - eps && v <= hi + eps;
}

static int in_view_log(double v, double lo, double hi)
{
    return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9);
}

static void draw_panel(pdp_figure* f, cairo_t* cr, pdp_panel* p, int bottom, double ylabel_x)
{
    const double* b = p->box;
    const pdp_ticks* yt = &p->yt;
    const pdp_ticks* xt = &f->xt;
    int logy = p->yscale == PDP_SCALE_LOG;

    // Light grid under the data, at the major ticks.
    cairo_save(cr);
    cairo_rectangle(cr, b[0], b[1], b[2], b[3]);
    cairo_clip(cr);
    cairo_set_source_rgb(cr, 0.92, 0.92, 0.92);
    cairo_set_line_width(cr, 0.8 * f->pt);
    for (int i = 0; i < xt->n; i++) {
        double x = pdp__map_x(f, p, xt->v[i]);
        cairo_move_to(cr, x, b[1]);
        cairo_line_to(cr, x, b[1] + b[3]);
    }
    for (int i = 0; i < yt->n; i++) {
        double y = pdp__map_y(p, yt->v[i]);
        if (!isfinite(y)) continue;
        cairo_move_to(cr, b[0], y);
        cairo_line_to(cr, b[0] + b[2], y);
    }
    cairo_stroke(cr);
    for (int j = 0; j < p->nseries; j++) draw_series(f, cr, p, &p->s[j]);
    cairo_restore(cr);

    // Frame and ticks.
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_set_line_width(cr, 0.8 * f->pt);
    cairo_rectangle(cr, b[0], b[1], b[2], b[3]);
    cairo_stroke(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    for (int i = 0; i < yt->n; i++) {
        if (!(logy ? in_view_log(yt->v[i], yt->lo, yt->hi) : in_view(yt->v[i], yt->lo, yt->hi)))
            continue;
        double y = pdp__map_y(p, yt->v[i]);
        cairo_move_to(cr, b[0], y);
        cairo_line_to(cr, b[0] - f->tick, y);
    }
    for (int i = 0; i < xt->n; i++) {
        double x = pdp__map_x(f, p, xt->v[i]);
        cairo_move_to(cr, x, b[1] + b[3]);
        cairo_line_to(cr, x, b[1] + b[3] + f->tick);
    }
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.6 * f->pt);
    for (int i = 0; i < yt->nminor; i++) {
        if (!in_view_log(yt->minor[i], yt->lo, yt->hi)) continue;
        double y = pdp__map_y(p, yt->minor[i]);
        cairo_move_to(cr, b[0], y);
        cairo_line_to(cr, b[0] - 0.6 * f->tick, y);
    }
    cairo_stroke(cr);

    for (int i = 0; i < yt->n; i++) {
        if (!(logy ? in_view_log(yt->v[i], yt->lo, yt->hi) : in_view(yt->v[i], yt->lo, yt->hi)))
            continue;
        pdp__text(f, cr, yt->label[i], f->font, b[0] - f->tick - f->tickpad,
                  pdp__map_y(p, yt->v[i]), 1, 0.5, 0);
    }
    if (bottom) {
        double y = b[1] + b[3] + f->tick + f->tickpad;
        for (int i = 0; i < xt->n; i++)
            pdp__text(f, cr, xt->label[i], f->font, pdp__map_x(f, p, xt->v[i]), y, 0.5, 0, 0);
        y += f->lab_h + 0.5 * f->pad;
        pdp__text(f, cr, f->s.xlabel, f->font, b[0] + b[2] / 2, y, 0.5, 0, 0);
        pdp__text(f, cr, xt->corner, f->font, b[0] + b[2], y, 1, 0, 0);
    }
    pdp__text(f, cr, p->ylabel, f->font, ylabel_x, b[1] + b[3] / 2, 0.5, 0.5, -M_PI / 2);

    pdp__draw_legend(f, cr, p);
    pdp__draw_colorbar(f, cr, p);

    // Title area: title centred; corner label left and note right, on the
    // title's line when there is room, else on a line of their own below it.
    double base = b[1] - 0.5 * f->pad;
    pdp__text(f, cr, p->title, f->tfont, b[0] + b[2] / 2, base - p->row2, 0.5, 1, 0);
    pdp__text(f, cr, yt->corner, f->font, b[0], base, 0, 1, 0);
    char note[512];
    pdp__note_text(p, note, sizeof note);
    cairo_set_source_rgb(cr, 0.33, 0.33, 0.33);
    pdp__text(f, cr, note, f->nfont, b[0] + b[2], base, 1, 1, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
}

int pdp_figure_draw(pdp_figure* f, cairo_t* cr)
{
    if (f->status) return f->status;
    pdp__layout(f);
    if (f->status) return f->status;
    cairo_save(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, 0, 0, f->s.width, f->s.height);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    double y = f->pad;
    if (f->s.title) {
        pdp__text(f, cr, f->s.title, f->tfont, f->s.width / 2, y, 0.5, 0, 0);
        y += pdp__measure(f, f->s.title, f->tfont).h + 0.5 * f->pad;
    }
    if (f->s.alert) {
        cairo_set_source_rgb(cr, 0.8, 0, 0);
        pdp__text(f, cr, f->s.alert, f->font, f->s.width / 2, y, 0.5, 0, 0);
        cairo_set_source_rgb(cr, 0, 0, 0);
    }
    double ylabel_w = 0;
    for (int i = 0; i < f->npanel; i++)
        ylabel_w = fmax(ylabel_w, pdp__measure(f, f->p[i]->ylabel, f->font).h);
    for (int i = 0; i < f->npanel; i++)
        draw_panel(f, cr, f->p[i], i == f->npanel - 1, f->pad + ylabel_w / 2);
    cairo_restore(cr);
    if (f->status) return f->status;
    cairo_status_t cs = cairo_status(cr);
    if (cs == CAIRO_STATUS_SUCCESS) return 0;
    return cs == CAIRO_STATUS_WRITE_ERROR ? -EIO : -ENOMEM;
}

int pdp_figure_write(pdp_figure* f, const char* path, pdr_format fmt, char* err, size_t errlen)
{
    if (f->status) {
        if (err) snprintf(err, errlen, "%s: figure not drawn: %s", path, strerror(-f->status));
        return f->status;
    }
    pdr_canvas* c;
    int r = pdr_canvas_open(&c, path, fmt, f->s.width, f->s.height, f->s.dpi, err, errlen);
    if (r < 0) return r;
    if (f->s.software) pdr_canvas_set_software(c, f->s.software);
    r = pdp_figure_draw(f, pdr_canvas_cairo(c));
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: drawing failed: %s", path, strerror(-r));
        pdr_canvas_abort(c);
        return r;
    }
    return pdr_canvas_close(c, err, errlen);
}

int pdp_figure_axes(const pdp_figure* f, int i, double box[4], pdp_ticks* xt, pdp_ticks* yt)
{
    if (i < 0 || i >= f->npanel || !f->laid_out) return -EINVAL;
    if (box) memcpy(box, f->p[i]->box, 4 * sizeof(double));
    if (xt) *xt = f->xt;
    if (yt) *yt = f->p[i]->yt;
    return 0;
}

int pdp_figure_legend(const pdp_figure* f, int i, double box[4])
{
    if (i < 0 || i >= f->npanel || !f->laid_out) return -EINVAL;
    memcpy(box, f->p[i]->legend_box, 4 * sizeof(double));
    return box[2] > 0;
}
