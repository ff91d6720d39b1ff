/* plot_layout — where everything of a figure goes, from measured text.
 *
 * The metrics (px) follow from dpi and the font sizes.  The x range is the
 * data's with margins (an image's exactly) unless fixed; each panel's y range
 * likewise, on its own scale.  Margins follow from the widest tick labels,
 * the axis labels and colorbars; the panels share equally the height left by
 * the header, their title areas and the x labels; x ticks thin out until
 * their labels keep apart.  Each panel's note says what was left out
 * (non-finite, zero or negative values, a legend without room).  Widths,
 * ticks and title areas depend on each other, so pdp__layout iterates three
 * times, always from the same start: a figure laid out twice gets the same
 * boxes.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot_priv.h"

/* Proportions of the layout, in units of the base font size (matplotlib's
 * defaults where it has one). */
#define PAD          0.5    // general gap
#define TICK_LEN     0.35   // major tick length
#define TICK_PAD     0.35   // tick to tick label
#define NOTE_SCALE   0.85   // notes relative to the base font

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
