/* The static layer (frame line, ticks, labels) is drawn once into a
 * transparent premultiplied ARGB surface and reduced to the runs of pixels it
 * covers; a frame then only blends those runs plus the title strip, a few
 * thousand pixels instead of the whole frame.  The box keeps the data
 * window's aspect ratio (equal scales on x and y), centred in the room left
 * by the labels, and lies on whole pixels so GL can draw into exactly it;
 * the frame line sits just outside it. */
#include "frames/overlay.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot/text.h"
#include "plot/ticks.h"

/* Layout proportions in units of the base font (as in plot_layout.c). */
#define PAD        0.5
#define TICK_LEN   0.35
#define TICK_PAD   0.35
#define TITLE_SIZE 1.2
#define LABEL_SIZE 1.2
/* Font size from the frame height: 10 pt on a 7 inch tall figure. */
#define FONT_PER_HEIGHT (10.0 / 504.0)

typedef struct run {
    int y, x0, x1;  // pixels [x0, x1) of row y
} run;

struct pdr_overlay {
    int              width, height;   // frame, px
    int              box[4];          // axes box x, y, w, h
    pdr_text*        text;
    double           font, tfont;     // px
    cairo_surface_t* layer;           // static part, ARGB32 (width x height)
    int              nrun;
    run*             runs;            // non-transparent spans of layer (nrun)
    cairo_surface_t* strip;           // title strip, ARGB32 (width x strip_h)
    cairo_t*         strip_cr;
    int              strip_y, strip_h;  // its rows in the frame
};

static void ticks_for(pdr_text* t, double lo, double hi, double len, double font, int horiz,
                      pdp_ticks* tk)
{
    for (int max = pdp_max_ticks(len, font, horiz);; max--) {
        if (pdp_ticks_make(lo, hi, PDP_SCALE_LINEAR, max, tk) < 0) {
            memset(tk, 0, sizeof(*tk));
            return;
        }
        if (!horiz || max <= 2 || tk->n < 2) return;
        double w = 0;
        for (int i = 0; i < tk->n; i++) {
            pdr_text_box b;
            pdr_text_measure(t, tk->label[i], font, &b);
            w = fmax(w, b.w);
        }
        if ((tk->v[1] - tk->v[0]) / (hi - lo) * len >= w + font) return;
    }
}

static double widest(pdr_text* t, const pdp_ticks* tk, double font)
{
    double w = 0;
    for (int i = 0; i < tk->n; i++) {
        pdr_text_box b;
        pdr_text_measure(t, tk->label[i], font, &b);
        w = fmax(w, b.w);
    }
    return w;
}

/* Pixel centre nearest the data value, so 1 px lines stay sharp. */
static double snap(double v) { return floor(v) + 0.5; }

static int build_runs(pdr_overlay* ov)
{
    cairo_surface_flush(ov->layer);
    const uint8_t* d = cairo_image_surface_get_data(ov->layer);
    int stride = cairo_image_surface_get_stride(ov->layer);
    int cap = 256;
    ov->runs = malloc(sizeof(run) * (size_t)cap);
    if (!ov->runs) return -ENOMEM;
    for (int y = 0; y < ov->height; y++) {
        const uint32_t* row = (const uint32_t*)(d + (size_t)y * (size_t)stride);
        for (int x = 0; x < ov->width;) {
            if (!(row[x] >> 24)) {
                x++;
                continue;
            }
            int x0 = x;
            while (x < ov->width && (row[x] >> 24)) x++;
            if (ov->nrun == cap) {
                cap *= 2;
                run* r = realloc(ov->runs, sizeof(run) * (size_t)cap);
                if (!r) return -ENOMEM;
                ov->runs = r;
            }
            ov->runs[ov->nrun++] = (run){ y, x0, x };
        }
    }
    return 0;
}

int pdr_overlay_create(pdr_overlay** out, const pdr_overlay_settings* s)
{
    *out = NULL;
    if (s->width < 16 || s->height < 16 || s->width > 16384 || s->height > 16384 ||
        !(s->xmax > s->xmin) || !(s->ymax > s->ymin) || !isfinite(s->xmax - s->xmin) ||
        !isfinite(s->ymax - s->ymin))
        return -EINVAL;
    pdr_overlay* ov = calloc(1, sizeof(*ov));
    if (!ov) return -ENOMEM;
    ov->width = s->width;
    ov->height = s->height;
    int r = pdr_text_create(&ov->text, s->font_file, NULL, 0);
    if (r < 0) goto fail;
    r = -ENOMEM;
    double font = s->font_px > 0 ? s->font_px : s->height * FONT_PER_HEIGHT;
    ov->font = font;
    ov->tfont = TITLE_SIZE * font;
    double lfont = LABEL_SIZE * font, pad = PAD * font, tick = TICK_LEN * font;
    double tickpad = TICK_PAD * font;
    pdr_text_box tb, lb, xb, yb;
    pdr_text_measure(ov->text, "Running time: 0123456789 sec", ov->tfont, &tb);
    pdr_text_measure(ov->text, "0123456789", font, &lb);
    pdr_text_measure(ov->text, s->xlabel, lfont, &xb);
    pdr_text_measure(ov->text, s->ylabel, lfont, &yb);

    double top = pad + tb.h + 0.5 * pad;
    double bottom = tick + tickpad + lb.h + pad + (xb.h > 0 ? xb.h + 0.5 * pad : 0);
    double left0 = pad + (yb.h > 0 ? yb.h + 0.5 * pad : 0) + tickpad + tick;
    double aspect = (s->xmax - s->xmin) / (s->ymax - s->ymin);
    pdp_ticks xt, yt;
    memset(&xt, 0, sizeof xt);
    memset(&yt, 0, sizeof yt);
    double bw = 0, bh = 0, bx = 0, by = 0;
    double aw = s->width - left0 - pad, ah = s->height - top - bottom;
    for (int iter = 0; iter < 3; iter++) {
        ticks_for(ov->text, s->ymin, s->ymax, fmax(ah, 1), font, 0, &yt);
        double left = left0 + widest(ov->text, &yt, font);
        double right = pad + (xt.n ? widest(ov->text, &xt, font) / 2 : font);
        aw = s->width - left - right;
        bw = fmin(aw, ah * aspect);
        bh = bw / aspect;
        bw = floor(bw);
        bh = floor(bh);
        if (bw < 2 || bh < 2) {
            r = -EINVAL;  // no room for a box with these labels
            goto fail;
        }
        bx = floor(left + (aw - bw) / 2);
        by = floor(top + (ah - bh) / 2);
        ticks_for(ov->text, s->xmin, s->xmax, bw, font, 1, &xt);
        ah = s->height - top - bottom;
    }
    ov->box[0] = (int)bx;
    ov->box[1] = (int)by;
    ov->box[2] = (int)bw;
    ov->box[3] = (int)bh;

    ov->layer = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, s->width, s->height);
    cairo_t* cr = cairo_create(ov->layer);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        goto fail;
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    // The frame line covers the pixel row/column just outside the box.
    cairo_rectangle(cr, bx - 0.5, by - 0.5, bw + 1, bh + 1);
    cairo_stroke(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    for (int i = 0; i < xt.n; i++) {
        double x = snap(bx + (xt.v[i] - s->xmin) / (s->xmax - s->xmin) * bw);
        cairo_move_to(cr, x, by + bh + 1);
        cairo_line_to(cr, x, by + bh + 1 + tick);
        pdr_text_draw(ov->text, cr, xt.label[i], font, x, by + bh + 1 + tick + tickpad, 0.5, 0, 0);
    }
    for (int i = 0; i < yt.n; i++) {
        double y = snap(by + bh - (yt.v[i] - s->ymin) / (s->ymax - s->ymin) * bh);
        cairo_move_to(cr, bx - 1, y);
        cairo_line_to(cr, bx - 1 - tick, y);
        pdr_text_draw(ov->text, cr, yt.label[i], font, bx - 1 - tick - tickpad, y, 1, 0.5, 0);
    }
    cairo_stroke(cr);
    double xl_y = by + bh + 1 + tick + tickpad + lb.h + 0.5 * pad;
    pdr_text_draw(ov->text, cr, s->xlabel, lfont, bx + bw / 2, xl_y, 0.5, 0, 0);
    double yl_x = bx - 1 - tick - tickpad - widest(ov->text, &yt, font) - 0.5 * pad - yb.h / 2;
    pdr_text_draw(ov->text, cr, s->ylabel, lfont, yl_x, by + bh / 2, 0.5, 0.5, -M_PI / 2);
    int bad = cairo_status(cr) != CAIRO_STATUS_SUCCESS;
    cairo_destroy(cr);
    if (bad || build_runs(ov) < 0) goto fail;

    ov->strip_y = (int)floor(pad * 0.5);
    ov->strip_h = (int)ceil(tb.h + pad);
    if (ov->strip_y + ov->strip_h > by) ov->strip_h = (int)by - ov->strip_y;
    if (ov->strip_h < 1) ov->strip_h = 1;
    ov->strip = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, s->width, ov->strip_h);
    ov->strip_cr = cairo_create(ov->strip);
    if (cairo_status(ov->strip_cr) != CAIRO_STATUS_SUCCESS) goto fail;
    *out = ov;
    return 0;
fail:
    pdr_overlay_destroy(ov);
    return r;
}

void pdr_overlay_box(const pdr_overlay* ov, int* x, int* y, int* w, int* h)
{
    if (x) *x = ov->box[0];
    if (y) *y = ov->box[1];
    if (w) *w = ov->box[2];
    if (h) *h = ov->box[3];
}

/* dst (RGBA8, opaque) = src (premultiplied ARGB32 word) over dst. */
static inline void blend(uint8_t* d, uint32_t p)
{
    uint32_t a = p >> 24;
    if (a == 0) return;
    uint32_t r = (p >> 16) & 255, g = (p >> 8) & 255, b = p & 255;
    if (a == 255) {
        d[0] = (uint8_t)r;
        d[1] = (uint8_t)g;
        d[2] = (uint8_t)b;
        d[3] = 255;
        return;
    }
    uint32_t k = 255 - a;
    // x/255 rounded, exact for x <= 255*255: (x + 128 + ((x + 128) >> 8)) >> 8
    uint32_t t;
    t = d[0] * k + 128;
    d[0] = (uint8_t)(r + ((t + (t >> 8)) >> 8));
    t = d[1] * k + 128;
    d[1] = (uint8_t)(g + ((t + (t >> 8)) >> 8));
    t = d[2] * k + 128;
    d[2] = (uint8_t)(b + ((t + (t >> 8)) >> 8));
    t = d[3] * k + 128;
    d[3] = (uint8_t)(a + ((t + (t >> 8)) >> 8));
}

int pdr_overlay_draw(pdr_overlay* ov, uint8_t* rgba, int stride, const char* title)
{
    if (!rgba || stride < 4 * ov->width) return -EINVAL;
    const uint8_t* ld = cairo_image_surface_get_data(ov->layer);
    int ls = cairo_image_surface_get_stride(ov->layer);
    for (int i = 0; i < ov->nrun; i++) {
        const run* rn = &ov->runs[i];
        const uint32_t* src = (const uint32_t*)(ld + (size_t)rn->y * (size_t)ls);
        uint8_t* dst = rgba + (size_t)rn->y * (size_t)stride;
        for (int x = rn->x0; x < rn->x1; x++) blend(dst + 4 * x, src[x]);
    }
    if (!title || !*title) return 0;
    cairo_t* cr = ov->strip_cr;
    cairo_save(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_CLEAR);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    int r = pdr_text_draw(ov->text, cr, title, ov->tfont, ov->box[0] + ov->box[2] / 2.0,
                          ov->strip_h / 2.0, 0.5, 0.5, 0);
    if (r < 0) return r;
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) return -ENOMEM;
    cairo_surface_flush(ov->strip);
    const uint8_t* sd = cairo_image_surface_get_data(ov->strip);
    int ss = cairo_image_surface_get_stride(ov->strip);
    for (int y = 0; y < ov->strip_h; y++) {
        const uint32_t* src = (const uint32_t*)(sd + (size_t)y * (size_t)ss);
        uint8_t* dst = rgba + (size_t)(ov->strip_y + y) * (size_t)stride;
        for (int x = 0; x < ov->width; x++)
            if (src[x] >> 24) blend(dst + 4 * x, src[x]);
    }
    return 0;
}

void pdr_overlay_destroy(pdr_overlay* ov)
{
    if (!ov) return;
    if (ov->strip_cr) cairo_destroy(ov->strip_cr);
    if (ov->strip) cairo_surface_destroy(ov->strip);
    if (ov->layer) cairo_surface_destroy(ov->layer);
    free(ov->runs);
    pdr_text_destroy(ov->text);
    free(ov);
}
