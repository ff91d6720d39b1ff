/* plot — the figure builder of render/plot/plot.h: figures, panels and their
 * settings, styles and the colour cycle, and series copied in when added.
 * Long ordered lines are thinned to the samples that shape them, step series
 * to their corners; non-finite samples are counted for the notes and
 * warnings.  Errors are sticky in the figure's status (pdp__fail).  Layout,
 * drawing and legends: plot_layout.c, plot_draw.c, plot_legend.c;
 * images: plot_image.c; what they share: plot_priv.h.
 */
#include "plot/plot.h"
#include "plot/plot_priv.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Long lines are thinned when added: per bucket of consecutive samples only
 * the first, last, lowest, highest and lowest positive sample (and the first
 * non-finite one, to keep its gap) stay, in their order.  2048 buckets are
 * more than two per pixel column of any sensible figure, so the drawing does
 * not change visibly, and 10^7 samples cost about 10^4 points. */
#define THIN_ABOVE   16384
#define THIN_BUCKETS 2048

static const uint32_t tab10[10] = {
    0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
    0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf,
};

uint32_t pdp_cycle_color(int i) { return tab10[((i % 10) + 10) % 10]; }

void pdp_style_default(pdp_style* st)
{
    st->color = PDP_COLOR_AUTO;
    st->width_pt = 0;
    st->alpha = 1;
    st->dashed = 0;
}

void pdp_figure_default_settings(pdp_figure_settings* s)
{
    memset(s, 0, sizeof(*s));
    s->width = 800;
    s->height = 600;
    s->dpi = 100;
    s->font_pt = 10;
    s->title_pt = 12;
    s->line_pt = 1.5;
}

void pdp__fail(pdp_figure* f, int r)
{
    if (f->status == 0) f->status = r;
}

static char* dup_or_null(pdp_figure* f, const char* s)
{
    if (!s) return NULL;
    char* d = strdup(s);
    if (!d) pdp__fail(f, -ENOMEM);
    return d;
}

static void set_str(pdp_figure* f, char** field, const char* s)
{
    free(*field);
    *field = dup_or_null(f, s);
}

int pdp_figure_create(pdp_figure** out, pdr_text* text, const pdp_figure_settings* s)
{
    *out = NULL;
    if (!text || !(s->width >= 1) || !(s->height >= 1) || !(s->dpi > 0) ||
        !(s->font_pt > 0) || !(s->title_pt > 0) || !(s->line_pt > 0))
        return -EINVAL;
    pdp_figure* f = calloc(1, sizeof(*f));
    if (!f) return -ENOMEM;
    f->text = text;
    f->s = *s;
    f->s.title = dup_or_null(f, s->title);
    f->s.alert = dup_or_null(f, s->alert);
    f->s.xlabel = dup_or_null(f, s->xlabel);
    f->s.software = dup_or_null(f, s->software);
    if (f->status) {
        pdp_figure_destroy(f);
        return -ENOMEM;
    }
    *out = f;
    return 0;
}

static void free_panel(pdp_panel* p)
{
    if (!p) return;
    for (int i = 0; i < p->nseries; i++) {
        free(p->s[i].x);
        free(p->s[i].y);
        free(p->s[i].label);
        pdp__series_free(&p->s[i]);
    }
    for (int i = 0; i < p->nyt; i++) free(p->ytl[i]);
    free(p->ytl);
    free(p->ytv);
    free(p->s);
    free(p->title);
    free(p->ylabel);
    free(p->note);
    pdp__panel_free_colors(p);
    free(p);
}

void pdp_figure_destroy(pdp_figure* f)
{
    if (!f) return;
    for (int i = 0; i < f->npanel; i++) free_panel(f->p[i]);
    free(f->p);
    free((char*)f->s.title);
    free((char*)f->s.alert);
    free((char*)f->s.xlabel);
    free((char*)f->s.software);
    free(f);
}

int  pdp_figure_status(const pdp_figure* f) { return f->status; }
long pdp_figure_nonfinite(const pdp_figure* f) { return f->nonfinite; }

void pdp_figure_size(const pdp_figure* f, double* width, double* height, double* dpi)
{
    if (width) *width = f->s.width;
    if (height) *height = f->s.height;
    if (dpi) *dpi = f->s.dpi;
}

void pdp_figure_set_xlimits(pdp_figure* f, double lo, double hi)
{
    if (!(isfinite(lo) && isfinite(hi) && lo < hi)) {
        pdp__fail(f, -EINVAL);
        return;
    }
    f->fixed_x = 1;
    f->xlo = lo;
    f->xhi = hi;
}

pdp_panel* pdp_figure_add_panel(pdp_figure* f)
{
    if (f->npanel == f->cap) {
        int cap = f->cap ? 2 * f->cap : 4;
        pdp_panel** p = realloc(f->p, sizeof(*p) * (size_t)cap);
        if (!p) {
            pdp__fail(f, -ENOMEM);
            return NULL;
        }
        f->p = p;
        f->cap = cap;
    }
    pdp_panel* p = calloc(1, sizeof(*p));
    if (!p) {
        pdp__fail(f, -ENOMEM);
        return NULL;
    }
    p->fig = f;
    p->yscale = PDP_SCALE_LINEAR;
    p->legend = PDP_LEGEND_BEST;
    pdp__panel_init_colors(p);
    f->p[f->npanel++] = p;
    return p;
}

void pdp_panel_set_title(pdp_panel* p, const char* m) { set_str(p->fig, &p->title, m); }
void pdp_panel_set_ylabel(pdp_panel* p, const char* m) { set_str(p->fig, &p->ylabel, m); }
void pdp_panel_set_yscale(pdp_panel* p, pdp_scale s) { p->yscale = s; }
void pdp_panel_set_legend(pdp_panel* p, pdp_legend where) { p->legend = where; }

void pdp_panel_set_ylimits(pdp_panel* p, double lo, double hi)
{
    if (!(isfinite(lo) && isfinite(hi) && lo < hi) ||
        (p->yscale == PDP_SCALE_LOG && !(lo > 0))) {
        pdp__fail(p->fig, -EINVAL);
        return;
    }
    p->fixed_y = 1;
    p->ylo = lo;
    p->yhi = hi;
}

void pdp_panel_set_yticks(pdp_panel* p, int n, const double* v, const char* const* labels)
{
    if (n < 0 || n > PDP_MAX_TICKS) {
        pdp__fail(p->fig, -EINVAL);
        return;
    }
    for (int i = 0; i < p->nyt; i++) free(p->ytl[i]);
    free(p->ytl);
    free(p->ytv);
    p->nyt = 0;
    p->ytv = malloc(sizeof(double) * (size_t)(n ? n : 1));
    p->ytl = calloc((size_t)(n ? n : 1), sizeof(char*));
    if (!p->ytv || !p->ytl) {
        pdp__fail(p->fig, -ENOMEM);
        return;
    }
    for (int i = 0; i < n; i++) {
        p->ytv[i] = v[i];
        p->ytl[i] = dup_or_null(p->fig, labels[i] ? labels[i] : "");
    }
    p->nyt = n;
}

void pdp_panel_add_note(pdp_panel* p, const char* m)
{
    if (!m || !*m) return;
    if (!p->note) {
        p->note = dup_or_null(p->fig, m);
        return;
    }
    size_t a = strlen(p->note), b = strlen(m);
    char* s = realloc(p->note, a + b + 3);
    if (!s) {
        pdp__fail(p->fig, -ENOMEM);
        return;
    }
    memcpy(s + a, "; ", 2);
    memcpy(s + a + 2, m, b + 1);
    p->note = s;
}

static int nondecreasing(const double* x, int n)
{
    for (int i = 1; i < n; i++)
        if (!(x[i] >= x[i - 1])) return 0;
    return 1;
}

/* Indices of the samples a line keeps (see THIN_ABOVE); returns their count. */
static int thin_line(const double* y, int n, int* keep)
{
    int m = 0;
    for (int b = 0; b < THIN_BUCKETS; b++) {
        int i0 = (int)((long long)n * b / THIN_BUCKETS);
        int i1 = (int)((long long)n * (b + 1) / THIN_BUCKETS);
        if (i1 <= i0) continue;
        int c[6] = { i0, i1 - 1, -1, -1, -1, -1 };
        for (int i = i0; i < i1; i++) {
            double v = y[i];
            if (!isfinite(v)) {
                if (c[5] < 0) c[5] = i;
                continue;
            }
            if (c[2] < 0 || v < y[c[2]]) c[2] = i;
            if (c[3] < 0 || v > y[c[3]]) c[3] = i;
            if (v > 0 && (c[4] < 0 || v < y[c[4]])) c[4] = i;
        }
        // Sort the (at most six) candidates and drop repeats.
        for (int i = 1; i < 6; i++)
            for (int j = i; j > 0 && c[j] < c[j - 1]; j--) {
                int t = c[j];
                c[j] = c[j - 1];
                c[j - 1] = t;
            }
        for (int i = 0; i < 6; i++)
            if (c[i] >= 0 && (m == 0 || keep[m - 1] != c[i])) keep[m++] = c[i];
    }
    return m;
}

/* Indices of a step series without the inside of constant runs: they add
 * no corner, so the drawing is exactly the same. */
static int thin_step(const double* y, int n, int* keep)
{
    int m = 0;
    for (int i = 0; i < n; i++)
        if (i == 0 || i == n - 1 || !(y[i] == y[i - 1]) || !(y[i] == y[i + 1])) keep[m++] = i;
    return m;
}

series* pdp__add_series(pdp_panel* p, kind k, const double* x, const double* y, int n,
                        const char* label, const pdp_style* st)
{
    pdp_figure* f = p->fig;
    if (n < 0 || (n > 0 && (!x || (k != K_VLINES && !y)))) {
        pdp__fail(f, -EINVAL);
        return NULL;
    }
    if (p->nseries == p->cap) {
        int cap = p->cap ? 2 * p->cap : 8;
        series* s = realloc(p->s, sizeof(*s) * (size_t)cap);
        if (!s) {
            pdp__fail(f, -ENOMEM);
            return NULL;
        }
        p->s = s;
        p->cap = cap;
    }
    long bad = 0;
    for (int i = 0; i < n; i++) bad += !isfinite(x[i]) || (y && k != K_VLINES && !isfinite(y[i]));
    int* keep = NULL;
    int m = n;
    if (k == K_STEP || (k == K_LINE && n > THIN_ABOVE && nondecreasing(x, n))) {
        keep = malloc(sizeof(int) * (size_t)(n ? n : 1));
        if (!keep) {
            pdp__fail(f, -ENOMEM);
            return NULL;
        }
        m = k == K_STEP ? thin_step(y, n, keep) : thin_line(y, n, keep);
    }
    series* s = &p->s[p->nseries];
    memset(s, 0, sizeof(*s));
    s->kind = k;
    s->n = m;
    size_t bytes = sizeof(double) * (size_t)(m ? m : 1);
    s->x = malloc(bytes);
    s->y = k == K_VLINES ? NULL : malloc(bytes);
    s->label = dup_or_null(f, label);
    if (!s->x || (k != K_VLINES && !s->y) || (label && !s->label)) {
        free(s->x);
        free(s->y);
        free(s->label);
        free(keep);
        pdp__fail(f, -ENOMEM);
        return NULL;
    }
    for (int i = 0; i < m; i++) {
        int j = keep ? keep[i] : i;
        s->x[i] = x[j];
        if (s->y) s->y[i] = y[j];
    }
    free(keep);
    p->nonfinite += bad;
    f->nonfinite += bad;
    if (st) s->st = *st;
    else pdp_style_default(&s->st);
    if (s->st.color == PDP_COLOR_AUTO) s->st.color = pdp_cycle_color(p->ncolor++);
    if (!(s->st.alpha >= 0 && s->st.alpha <= 1)) s->st.alpha = 1;
    if (!(s->st.width_pt > 0)) s->st.width_pt = f->s.line_pt;
    p->nseries++;
    return s;
}

void pdp_panel_line(pdp_panel* p, const double* x, const double* y, int n, const char* label,
                    const pdp_style* st)
{
    pdp__add_series(p, K_LINE, x, y, n, label, st);
}

void pdp_panel_step(pdp_panel* p, const double* x, const double* y, int n, pdp_step where,
                    const char* label, const pdp_style* st)
{
    series* s = pdp__add_series(p, K_STEP, x, y, n, label, st);
    if (s) s->where = where;
}

void pdp_panel_points(pdp_panel* p, const double* x, const double* y, int n, const char* label,
                      const pdp_style* st)
{
    pdp__add_series(p, K_POINTS, x, y, n, label, st);
}

void pdp_panel_vlines(pdp_panel* p, const double* x, int n, const char* label,
                      const pdp_style* st)
{
    pdp__add_series(p, K_VLINES, x, NULL, n, label, st);
}
