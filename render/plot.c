#include "plot.h"
#include "plot_priv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Proportions of the layout, in units of the base font size (matplotlib's
 * defaults where it has one). */
#define PAD          0.5    // general gap
#define TICK_LEN     0.35   // major tick length
#define TICK_PAD     0.35   // tick to tick label
#define NOTE_SCALE   0.85   // notes relative to the base font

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

void pdp_panel_vlines(pdp_panel* p, const double* x, int n, const char* label,
                      const pdp_style* st)
{
    pdp__add_series(p, K_VLINES, x, NULL, n, label, st);
}

/* ---- layout ----------------------------------------------------------- */

pdr_text_box pdp__measure(pdp_figure* f, const char* m, double size)
{
    pdr_text_box b = { 0, 0, 0 };
    if (m && *m && pdr_text_measure(f->text, m, size, &b) < 0) pdp__fail(f, -ENOMEM);
    return b;
}

static int usable_y(const pdp_panel* p, double v)
{
    return isfinite(v) && (p->yscale != PDP_SCALE_LOG || v > 0);
}

static void data_x_range(const pdp_figure* f, double* lo, double* hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < f->npanel; i++)
        for (int j = 0; j < f->p[i]->nseries; j++) {
            const series* s = &f->p[i]->s[j];
            for (int k = 0; k < s->n; k++)
                if (isfinite(s->x[k])) {
                    a = fmin(a, s->x[k]);
                    b = fmax(b, s->x[k]);
                }
        }
    *lo = a > b ? NAN : a;
    *hi = a > b ? NAN : b;
}

static void data_y_range(pdp_panel* p, double* lo, double* hi)
{
    double a = INFINITY, b = -INFINITY;
    p->zeros = p->negatives = 0;
    for (int j = 0; j < p->nseries; j++) {
        const series* s = &p->s[j];
        if (!s->y) continue;
        for (int k = 0; k < s->n; k++) {
            double v = s->y[k];
            if (usable_y(p, v)) {
                a = fmin(a, v);
                b = fmax(b, v);
            } else if (p->yscale == PDP_SCALE_LOG && isfinite(v)) {
                if (v == 0) p->zeros++;
                else p->negatives++;
            }
        }
    }
    *lo = a > b ? NAN : a;
    *hi = a > b ? NAN : b;
}

static void make_autonote(pdp_figure* f, pdp_panel* p)
{
    char* s = p->autonote;
    size_t n = sizeof p->autonote, len = 0;
    s[0] = 0;
    int entries = 0;
    // Once the box is known (later layout passes): say when a legend of many
    // entries cannot fit rather than leave it out silently.
    if (p->box[2] > 0 && p->legend != PDP_LEGEND_NONE && !pdp__legend_fits(f, p, &entries) &&
        entries)
        len += (size_t)snprintf(s + len, n - len, "legend of %d entries left out: no room", entries);
    if (p->nonfinite && len < n)
        len += (size_t)snprintf(s + len, n - len, "%s%ld non-finite value%s omitted", len ? "; " : "",
                                p->nonfinite, p->nonfinite == 1 ? "" : "s");
    if (p->zeros && len < n)
        len += (size_t)snprintf(s + len, n - len, "%s%ld zero value%s omitted", len ? "; " : "",
                                p->zeros, p->zeros == 1 ? "" : "s");
    if (p->negatives && len < n)
        snprintf(s + len, n - len, "%s%ld negative value%s omitted", len ? "; " : "",
                 p->negatives, p->negatives == 1 ? "" : "s");
}

void pdp__note_text(const pdp_panel* p, char* buf, size_t n)
{
    snprintf(buf, n, "%s%s%s", p->note ? p->note : "",
             p->note && p->autonote[0] ? "; " : "", p->autonote);
}

static void fixed_ticks(pdp_panel* p, double lo, double hi)
{
    pdp_ticks* t = &p->yt;
    memset(t, 0, sizeof(*t));
    t->scale = p->yscale;
    t->lo = lo;
    t->hi = hi;
    for (int i = 0; i < p->nyt && t->n < PDP_MAX_TICKS; i++) {
        t->v[t->n] = p->ytv[i];
        snprintf(t->label[t->n], PDP_LABEL_MAX, "%s", p->ytl[i]);
        t->n++;
    }
}

static void y_ticks(pdp_panel* p, double lo, double hi, int max_ticks)
{
    if (p->nyt) {
        fixed_ticks(p, lo, hi);
        return;
    }
    if (pdp_ticks_make(lo, hi, p->yscale, max_ticks, &p->yt) < 0) {
        // A range below double resolution: show it as one value.
        double c = 0.5 * (lo + hi), a, b;
        pdp_view_limits(c, c, p->yscale, &a, &b);
        if (pdp_ticks_make(a, b, p->yscale, max_ticks, &p->yt) < 0) {
            memset(&p->yt, 0, sizeof(p->yt));
            p->yt.lo = lo;
            p->yt.hi = hi;
        }
    }
    p->yt.lo = lo;
    p->yt.hi = hi;
}

static double max_label_width(pdp_figure* f, const pdp_ticks* t)
{
    double w = 0;
    for (int i = 0; i < t->n; i++) w = fmax(w, pdp__measure(f, t->label[i], f->font).w);
    return w;
}

/* Fewer ticks until neighbouring x labels keep a font's width apart. */
static void x_ticks(pdp_figure* f, double length)
{
    int max = pdp_max_ticks(length, f->font, 1);
    for (;; max--) {
        if (pdp_ticks_make(f->xlo, f->xhi, PDP_SCALE_LINEAR, max, &f->xt) < 0) {
            double c = 0.5 * (f->xlo + f->xhi);
            pdp_view_limits(c, c, PDP_SCALE_LINEAR, &f->xlo, &f->xhi);
            pdp_ticks_make(f->xlo, f->xhi, PDP_SCALE_LINEAR, max, &f->xt);
        }
        if (max <= 2 || f->xt.n < 2) return;
        double gap = (f->xt.v[1] - f->xt.v[0]) / (f->xhi - f->xlo) * length;
        if (gap >= max_label_width(f, &f->xt) + f->font) return;
    }
}

void pdp__layout(pdp_figure* f)
{
    const pdp_figure_settings* s = &f->s;
    f->pt = s->dpi / 72.0;
    f->font = s->font_pt * f->pt;
    f->tfont = s->title_pt * f->pt;
    f->nfont = NOTE_SCALE * f->font;
    f->pad = PAD * f->font;
    f->tick = TICK_LEN * f->font;
    f->tickpad = TICK_PAD * f->font;
    f->lab_h = pdp__measure(f, "0123456789", f->font).h;

    double y = f->pad;
    if (s->title) y += pdp__measure(f, s->title, f->tfont).h + 0.5 * f->pad;
    if (s->alert) y += pdp__measure(f, s->alert, f->font).h + f->pad;
    f->header = y;

    if (!f->fixed_x) {
        double a, b;
        data_x_range(f, &a, &b);
        pdp_view_limits(a, b, PDP_SCALE_LINEAR, &f->xlo, &f->xhi);
        // Images fill their axes, as matplotlib's imshow.
        for (int i = 0; i < f->npanel && a < b; i++)
            if (pdp__panel_has_image(f->p[i])) {
                f->xlo = a;
                f->xhi = b;
            }
    }
    // Every layout starts from the same state, so drawing a figure twice
    // gives the same picture.
    memset(&f->xt, 0, sizeof(f->xt));
    double* ylo = malloc(sizeof(double) * (size_t)(f->npanel + 1));
    double* yhi = malloc(sizeof(double) * (size_t)(f->npanel + 1));
    if (!ylo || !yhi) {
        free(ylo);
        free(yhi);
        pdp__fail(f, -ENOMEM);
        return;
    }
    double ylabel_w = 0;
    for (int i = 0; i < f->npanel; i++) {
        pdp_panel* p = f->p[i];
        double a, b;
        data_y_range(p, &a, &b);
        if (p->fixed_y) {
            ylo[i] = p->ylo;
            yhi[i] = p->yhi;
        } else {
            pdp_view_limits(a, b, p->yscale, &ylo[i], &yhi[i]);
            if (pdp__panel_has_image(p) && a < b) {
                ylo[i] = a;
                yhi[i] = b;
            }
        }
        memset(p->box, 0, sizeof p->box);
        make_autonote(f, p);
        p->above = p->row2 = 0;
        ylabel_w = fmax(ylabel_w, pdp__measure(f, p->ylabel, f->font).h);
    }
    int n = f->npanel;
    double gap = f->tick + f->pad;  // between panels: room for the upper one's ticks
    double right = f->pad + f->font, left = f->pad;
    for (int iter = 0; iter < 3; iter++) {
        // Vertical: header, per-panel title areas, equal axes, x labels.
        double bottom = f->tick + f->tickpad + f->lab_h + f->pad;
        double xlab_h = fmax(pdp__measure(f, s->xlabel, f->font).h,
                             pdp__measure(f, f->xt.corner, f->font).h);
        if (xlab_h > 0) bottom += xlab_h + 0.5 * f->pad;
        double above = 0;
        for (int i = 0; i < n; i++) above += f->p[i]->above;
        double ah = (s->height - f->header - bottom - above - (n - 1) * gap) / (n > 0 ? n : 1);
        if (ah < 1) ah = 1;
        double wmax = 0;
        for (int i = 0; i < n; i++) {
            pdp_panel* p = f->p[i];
            y_ticks(p, ylo[i], yhi[i], pdp_max_ticks(ah, f->font, 0));
            wmax = fmax(wmax, max_label_width(f, &p->yt));
        }
        double cbar = pdp__colorbar_reserve(f, ah);
        right = f->pad + f->font + cbar;
        left = f->pad + (ylabel_w > 0 ? ylabel_w + f->pad : 0) + wmax + f->tickpad + f->tick;
        double aw = s->width - left - right;
        if (aw < 1) aw = 1;
        x_ticks(f, aw);
        if (f->xt.n > 0) {
            double first = pdp__measure(f, f->xt.label[0], f->font).w / 2;
            double last = pdp__measure(f, f->xt.label[f->xt.n - 1], f->font).w / 2;
            // Labels centred on ticks near the box ends overhang it.
            double x0 = (f->xt.v[0] - f->xlo) / (f->xhi - f->xlo) * aw;
            double x1 = (f->xhi - f->xt.v[f->xt.n - 1]) / (f->xhi - f->xlo) * aw;
            left = fmax(left, f->pad + first - x0);
            right = f->pad + fmax(0, last - x1) + cbar;
            aw = fmax(1, s->width - left - right);
        }
        // Title areas now that the boxes' widths are known.
        double top = f->header;
        for (int i = 0; i < n; i++) {
            pdp_panel* p = f->p[i];
            if (iter > 0) make_autonote(f, p);
            char note[512];
            pdp__note_text(p, note, sizeof note);
            pdr_text_box tb = pdp__measure(f, p->title, f->tfont);
            pdr_text_box cb = pdp__measure(f, p->yt.corner, f->font);
            pdr_text_box nb = pdp__measure(f, note, f->nfont);
            double side = fmax(cb.h, nb.h);
            double half = aw / 2 - tb.w / 2 - f->pad;  // free width beside a centred title
            p->row2 = (tb.h > 0 && (cb.w > half || nb.w > half)) ? side : 0;
            double rows = p->row2 > 0 ? tb.h + p->row2 : fmax(tb.h, side);
            p->above = rows > 0 ? rows + 0.5 * f->pad : 0;
            top += p->above;
            p->box[0] = left;
            p->box[1] = top;
            p->box[2] = aw;
            p->box[3] = ah;
            top += ah + gap;
        }
    }
    free(ylo);
    free(yhi);
    f->laid_out = 1;
}
