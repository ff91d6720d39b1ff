#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot_priv.h"

/* Colorbar proportions, in units of the base font size. */
#define CBAR_WIDTH   1.2   // the bar
#define CBAR_GAP     1.0   // axes box to bar
#define SWATCH       1.0   // NaN swatch under the bar (square)
#define SWATCH_PAD   0.4   // swatch to its label
#define ENTRY_SPACE  0.4   // between swatch rows

void pdp_colorscale_default(pdp_colorscale* c)
{
    c->cmap = PDP_CMAP_VIRIDIS;
    c->scale = PDP_SCALE_LINEAR;
    c->lo = c->hi = NAN;
    c->nan_color = 0xc8c8c8;
}

void pdp__panel_init_colors(pdp_panel* p)
{
    pdp_colorscale_default(&p->cs);
    p->cbar = 0;
    p->cbar_label = NULL;
}

void pdp__series_free(series* s)
{
    free(s->z);
    free(s->c);
    s->z = s->c = NULL;
}

void pdp__panel_free_colors(pdp_panel* p) { free(p->cbar_label); }

int pdp__panel_has_image(const pdp_panel* p)
{
    for (int j = 0; j < p->nseries; j++)
        if (p->s[j].kind == K_IMAGE) return 1;
    return 0;
}

void pdp_panel_set_colorscale(pdp_panel* p, const pdp_colorscale* c)
{
    int lo = !isnan(c->lo), hi = !isnan(c->hi);
    if ((int)c->cmap < 0 || c->cmap >= PDP_CMAP_COUNT || c->nan_color > 0xffffff ||
        (lo && !isfinite(c->lo)) || (hi && !isfinite(c->hi)) || (lo && hi && !(c->lo < c->hi)) ||
        (c->scale == PDP_SCALE_LOG && ((lo && !(c->lo > 0)) || (hi && !(c->hi > 0))))) {
        pdp__fail(p->fig, -EINVAL);
        return;
    }
    p->cs = *c;
}

/* A value the norm cannot place: drawn in nan_color. */
static int bad_value(const pdp_panel* p, double v)
{
    return !isfinite(v) || (p->cs.scale == PDP_SCALE_LOG && !(v > 0));
}

static double norm(const pdp_panel* p, double v)
{
    if (p->cs.scale == PDP_SCALE_LOG)
        return (log10(v) - log10(p->clo)) / (log10(p->chi) - log10(p->clo));
    return (v - p->clo) / (p->chi - p->clo);
}

static uint32_t value_color(const pdp_panel* p, double v)
{
    if (bad_value(p, v)) return p->cs.nan_color;
    return pdp_colormap_color(p->cs.cmap, norm(p, v));
}

void pdp_panel_image(pdp_panel* p, const double* z, int nx, int ny, const double ext[4],
                     const char* nan_label)
{
    pdp_figure* f = p->fig;
    if (nx < 1 || ny < 1 || !z || !ext || (size_t)nx > ((size_t)1 << 28) / (size_t)ny ||
        !(isfinite(ext[0]) && isfinite(ext[1]) && isfinite(ext[2]) && isfinite(ext[3])) ||
        ext[0] == ext[1] || ext[2] == ext[3]) {
        pdp__fail(f, -EINVAL);
        return;
    }
    size_t n = (size_t)nx * (size_t)ny;
    double* copy = malloc(sizeof(double) * n);
    if (!copy) {
        pdp__fail(f, -ENOMEM);
        return;
    }
    memcpy(copy, z, sizeof(double) * n);
    double x[2] = { ext[0], ext[1] }, y[2] = { ext[2], ext[3] };
    pdp_style st;
    pdp_style_default(&st);
    st.color = p->cs.nan_color;
    series* s = pdp__add_series(p, K_IMAGE, x, y, 2, nan_label ? nan_label : "NaN", &st);
    if (!s) {
        free(copy);
        return;
    }
    s->z = copy;
    s->nx = nx;
    s->ny = ny;
}

void pdp_panel_cline(pdp_panel* p, const double* x, const double* y, const double* c, int n,
                     const char* label, const pdp_style* st)
{
    if (n > 0 && !c) {
        pdp__fail(p->fig, -EINVAL);
        return;
    }
    double* copy = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!copy) {
        pdp__fail(p->fig, -ENOMEM);
        return;
    }
    if (n > 0) memcpy(copy, c, sizeof(double) * (size_t)n);
    pdp_style s2;
    if (st) s2 = *st;
    else pdp_style_default(&s2);
    s2.color = pdp_colormap_color(p->cs.cmap, 0.5);
    series* s = pdp__add_series(p, K_CLINE, x, y, n, label, &s2);
    if (!s) {
        free(copy);
        return;
    }
    s->c = copy;
}

void pdp_panel_colorbar(pdp_panel* p, const char* label, const char* units)
{
    free(p->cbar_label);
    p->cbar_label = NULL;
    p->cbar = 1;
    if (!label && !units) return;
    size_t n = (label ? strlen(label) : 0) + (units ? strlen(units) : 0) + 4;
    p->cbar_label = malloc(n);
    if (!p->cbar_label) {
        pdp__fail(p->fig, -ENOMEM);
        return;
    }
    if (label && units) snprintf(p->cbar_label, n, "%s [%s]", label, units);
    else snprintf(p->cbar_label, n, "%s", label ? label : units);
}

int pdp__in_legend(const pdp_panel* p, const series* s)
{
    if (!s->label) return 0;
    if (s->kind == K_IMAGE) return s->nnan > 0 && !p->cbar;
    return 1;
}

/* The colour range from the data of the panel's images and coloured lines,
 * and the count of NaN cells of each image. */
static void color_range(pdp_panel* p)
{
    double a = INFINITY, b = -INFINITY;
    for (int j = 0; j < p->nseries; j++) {
        series* s = &p->s[j];
        const double* v = s->kind == K_IMAGE ? s->z : s->kind == K_CLINE ? s->c : NULL;
        long n = s->kind == K_IMAGE ? (long)s->nx * s->ny : s->n;
        if (!v) continue;
        s->nnan = 0;
        for (long k = 0; k < n; k++) {
            if (bad_value(p, v[k])) {
                s->nnan++;
                continue;
            }
            a = fmin(a, v[k]);
            b = fmax(b, v[k]);
        }
    }
    int log = p->cs.scale == PDP_SCALE_LOG;
    if (!isnan(p->cs.lo)) a = p->cs.lo;
    if (!isnan(p->cs.hi)) b = p->cs.hi;
    if (a > b || !isfinite(a) || !isfinite(b)) {
        a = log ? 1 : 0;
        b = log ? 10 : 1;
    } else if (!(a < b)) {
        pdp_view_limits(a, b, p->cs.scale, &a, &b);
    }
    p->clo = a;
    p->chi = b;
}

static int swatch_entries(const pdp_panel* p)
{
    int n = 0;
    for (int j = 0; j < p->nseries; j++) n += p->s[j].kind == K_IMAGE && p->s[j].nnan > 0;
    return n;
}

double pdp__colorbar_reserve(pdp_figure* f, double ah)
{
    double need = 0;
    for (int i = 0; i < f->npanel; i++) {
        pdp_panel* p = f->p[i];
        color_range(p);
        if (!p->cbar) continue;
        int ne = swatch_entries(p);
        double row = fmax(SWATCH * f->font, f->lab_h);
        double legend_h = ne ? ne * row + (ne - 1) * ENTRY_SPACE * f->font + f->pad : 0;
        double bar_h = fmax(1, ah - legend_h);
        pdp_ticks* t = &p->ct;
        if (pdp_ticks_make(p->clo, p->chi, p->cs.scale, pdp_max_ticks(bar_h, f->font, 0), t) < 0) {
            memset(t, 0, sizeof(*t));
            t->scale = p->cs.scale;
        }
        t->lo = p->clo;
        t->hi = p->chi;
        double lw = 0;
        for (int k = 0; k < t->n; k++) lw = fmax(lw, pdp__measure(f, t->label[k], f->font).w);
        double w = CBAR_GAP * f->font + CBAR_WIDTH * f->font + f->tick + f->tickpad + lw;
        if (p->cbar_label) w += f->pad + pdp__measure(f, p->cbar_label, f->font).h;
        for (int j = 0; j < p->nseries; j++) {
            const series* s = &p->s[j];
            if (s->kind != K_IMAGE || !s->nnan) continue;
            double e = CBAR_GAP * f->font + (SWATCH + SWATCH_PAD) * f->font +
                       pdp__measure(f, s->label, f->font).w;
            w = fmax(w, e);
        }
        p->cbar_box[3] = bar_h;
        need = fmax(need, w);
    }
    return need;
}

void pdp__draw_image(pdp_figure* f, cairo_t* cr, const pdp_panel* p, const series* s)
{
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, s->nx, s->ny);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(img);
        pdp__fail(f, -ENOMEM);
        return;
    }
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    int stride = cairo_image_surface_get_stride(img);
    for (int r = 0; r < s->ny; r++) {
        uint32_t* row = (uint32_t*)(void*)(data + (size_t)r * (size_t)stride);
        const double* z = s->z + (size_t)(s->ny - 1 - r) * (size_t)s->nx;  // row 0 on top = y1
        for (int i = 0; i < s->nx; i++) row[i] = 0xff000000u | value_color(p, z[i]);
    }
    cairo_surface_mark_dirty(img);
    double px0 = pdp__map_x(f, p, s->x[0]), px1 = pdp__map_x(f, p, s->x[1]);
    double py0 = pdp__map_y(p, s->y[0]), py1 = pdp__map_y(p, s->y[1]);
    if (!(isfinite(px0) && isfinite(px1) && isfinite(py0) && isfinite(py1)) || px0 == px1 ||
        py0 == py1) {
        cairo_surface_destroy(img);
        return;
    }
    cairo_pattern_t* pat = cairo_pattern_create_for_surface(img);
    cairo_matrix_t m;
    double sx = s->nx / (px1 - px0), sy = s->ny / (py0 - py1);
    cairo_matrix_init(&m, sx, 0, 0, sy, -px0 * sx, -py1 * sy);
    cairo_pattern_set_matrix(pat, &m);
    // Cells of a pixel or more stay sharp; smaller ones are averaged.
    int small = fabs(px1 - px0) < s->nx || fabs(py1 - py0) < s->ny;
    cairo_pattern_set_filter(pat, small ? CAIRO_FILTER_GOOD : CAIRO_FILTER_NEAREST);
    cairo_pattern_set_extend(pat, CAIRO_EXTEND_PAD);
    cairo_save(cr);
    cairo_set_source(cr, pat);
    cairo_rectangle(cr, fmin(px0, px1), fmin(py0, py1), fabs(px1 - px0), fabs(py1 - py0));
    cairo_fill(cr);
    cairo_restore(cr);
    cairo_pattern_destroy(pat);
    cairo_surface_destroy(img);
}

void pdp__draw_cline(pdp_figure* f, cairo_t* cr, const pdp_panel* p, const series* s)
{
    pdp__stroke_style(f, cr, &s->st);
    // Consecutive segments of one colour are stroked as one path, so the
    // joins inside a run are round and the file stays small.
    uint32_t cur = 0;
    int open = 0;
    double lx = 0, ly = 0;
    for (int i = 0; i + 1 < s->n; i++) {
        double x0 = pdp__map_x(f, p, s->x[i]), y0 = pdp__map_y(p, s->y[i]);
        double x1 = pdp__map_x(f, p, s->x[i + 1]), y1 = pdp__map_y(p, s->y[i + 1]);
        if (!(isfinite(x0) && isfinite(y0) && isfinite(x1) && isfinite(y1)) ||
            fabs(x0) > 1e6 || fabs(y0) > 1e6 || fabs(x1) > 1e6 || fabs(y1) > 1e6) {
            if (open) cairo_stroke(cr);
            open = 0;
            continue;
        }
        uint32_t c = value_color(p, 0.5 * (s->c[i] + s->c[i + 1]));
        if (open && (c != cur || lx != x0 || ly != y0)) {
            cairo_stroke(cr);
            open = 0;
        }
        if (!open) {
            pdp__set_color(cr, c, s->st.alpha);
            cairo_move_to(cr, x0, y0);
            cur = c;
            open = 1;
        }
        cairo_line_to(cr, x1, y1);
        lx = x1;
        ly = y1;
    }
    if (open) cairo_stroke(cr);
}

void pdp__draw_swatch(pdp_figure* f, cairo_t* cr, const pdp_panel* p, double x, double y,
                      double w, double h)
{
    pdp__set_color(cr, p->cs.nan_color, 1);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
    cairo_set_line_width(cr, 0.5 * f->pt);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_stroke(cr);
}

void pdp__draw_colorbar(pdp_figure* f, cairo_t* cr, pdp_panel* p)
{
    if (!p->cbar) return;
    const double* b = p->box;
    double x = b[0] + b[2] + CBAR_GAP * f->font, y = b[1], w = CBAR_WIDTH * f->font;
    double h = p->cbar_box[3];
    p->cbar_box[0] = x;
    p->cbar_box[1] = y;
    p->cbar_box[2] = w;

    // The ramp: one pixel per table entry, top = high end.
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, PDP_CMAP_SIZE);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(img);
        pdp__fail(f, -ENOMEM);
        return;
    }
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    int stride = cairo_image_surface_get_stride(img);
    for (int r = 0; r < PDP_CMAP_SIZE; r++)
        *(uint32_t*)(void*)(data + (size_t)r * (size_t)stride) =
            0xff000000u | pdp_colormap_entry(p->cs.cmap, PDP_CMAP_SIZE - 1 - r);
    cairo_surface_mark_dirty(img);
    cairo_pattern_t* pat = cairo_pattern_create_for_surface(img);
    cairo_matrix_t m;
    cairo_matrix_init(&m, 1 / w, 0, 0, PDP_CMAP_SIZE / h, -x / w, -y * PDP_CMAP_SIZE / h);
    cairo_pattern_set_matrix(pat, &m);
    cairo_pattern_set_filter(pat, CAIRO_FILTER_NEAREST);
    cairo_pattern_set_extend(pat, CAIRO_EXTEND_PAD);
    cairo_save(cr);
    cairo_set_source(cr, pat);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
    cairo_restore(cr);
    cairo_pattern_destroy(pat);
    cairo_surface_destroy(img);

    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_line_width(cr, 0.8 * f->pt);
    cairo_rectangle(cr, x, y, w, h);
    cairo_stroke(cr);
    const pdp_ticks* t = &p->ct;
    double eps = 1e-9;
    double lw = 0;
    for (int k = 0; k < t->n; k++) {
        double u = norm(p, t->v[k]);
        if (!(u >= -eps && u <= 1 + eps)) continue;
        double ty = y + h * (1 - u);
        cairo_move_to(cr, x + w, ty);
        cairo_line_to(cr, x + w + f->tick, ty);
        cairo_stroke(cr);
        pdp__text(f, cr, t->label[k], f->font, x + w + f->tick + f->tickpad, ty, 0, 0.5, 0);
        lw = fmax(lw, pdp__measure(f, t->label[k], f->font).w);
    }
    for (int k = 0; k < t->nminor; k++) {
        double u = norm(p, t->minor[k]);
        if (!(u >= -eps && u <= 1 + eps)) continue;
        cairo_move_to(cr, x + w, y + h * (1 - u));
        cairo_line_to(cr, x + w + 0.6 * f->tick, y + h * (1 - u));
    }
    cairo_set_line_width(cr, 0.6 * f->pt);
    cairo_stroke(cr);
    pdp__text(f, cr, t->corner, f->font, x, y - 0.25 * f->pad, 0, 1, 0);
    if (p->cbar_label) {
        double lh = pdp__measure(f, p->cbar_label, f->font).h;
        pdp__text(f, cr, p->cbar_label, f->font, x + w + f->tick + f->tickpad + lw + f->pad + lh / 2,
                  y + h / 2, 0.5, 0.5, -M_PI / 2);
    }
    // NaN swatches under the bar.
    double row = fmax(SWATCH * f->font, f->lab_h);
    double ey = y + h + f->pad;
    for (int j = 0; j < p->nseries; j++) {
        const series* s = &p->s[j];
        if (s->kind != K_IMAGE || !s->nnan) continue;
        double sw = SWATCH * f->font;
        pdp__draw_swatch(f, cr, p, x, ey + (row - sw) / 2, sw, sw);
        cairo_set_source_rgb(cr, 0, 0, 0);
        pdp__text(f, cr, s->label, f->font, x + sw + SWATCH_PAD * f->font, ey + row / 2, 0, 0.5, 0);
        ey += row + ENTRY_SPACE * f->font;
    }
}

int pdp_figure_colorbar(const pdp_figure* f, int i, double box[4], pdp_ticks* ct)
{
    if (i < 0 || i >= f->npanel || !f->laid_out) return -EINVAL;
    const pdp_panel* p = f->p[i];
    if (!p->cbar) return 0;
    if (box) memcpy(box, p->cbar_box, 4 * sizeof(double));
    if (ct) *ct = p->ct;
    return 1;
}

uint32_t pdp_panel_value_color(const pdp_figure* f, int i, double v)
{
    if (i < 0 || i >= f->npanel) return 0;
    return value_color(f->p[i], v);
}
