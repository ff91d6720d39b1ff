/* TEMPORARY stand-in for overlay.c (plots branch), for local testing only;
 * built with -Doverlay_stub=true, removed before the media branch merges. */
#include "overlay.h"

#include <cairo.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

struct pdr_overlay {
    pdr_overlay_settings s;
    int bx, by, bw, bh;
    cairo_surface_t* layer;   // ARGB32 premultiplied
};

int pdr_overlay_create(pdr_overlay** ov, const pdr_overlay_settings* s)
{
    pdr_overlay* o = calloc(1, sizeof(*o));
    if (!o) return -ENOMEM;
    o->s = *s;
    int ml = s->width / 12, mt = s->height / 24, mb = s->height / 16;
    int side = s->width - ml - ml / 4 < s->height - mt - mb ? s->width - ml - ml / 4
                                                           : s->height - mt - mb;
    o->bx = ml;
    o->by = mt;
    o->bw = side;
    o->bh = side;
    o->layer = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, s->width, s->height);
    *ov = o;
    return 0;
}

void pdr_overlay_box(const pdr_overlay* o, int* x, int* y, int* w, int* h)
{
    *x = o->bx;
    *y = o->by;
    *w = o->bw;
    *h = o->bh;
}

int pdr_overlay_draw(pdr_overlay* o, uint8_t* rgba, int stride, const char* title)
{
    cairo_surface_t* L = o->layer;
    cairo_t* cr = cairo_create(L);
    cairo_set_operator(cr, CAIRO_OPERATOR_CLEAR);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, o->bx + 0.5, o->by + 0.5, o->bw - 1, o->bh - 1);
    cairo_stroke(cr);
    for (int i = -4; i <= 4; i++) {
        double fx = (i - o->s.xmin) / (o->s.xmax - o->s.xmin);
        double px = o->bx + fx * o->bw;
        cairo_move_to(cr, px, o->by + o->bh);
        cairo_line_to(cr, px, o->by + o->bh + 5);
        double py = o->by + (1 - (i - o->s.ymin) / (o->s.ymax - o->s.ymin)) * o->bh;
        cairo_move_to(cr, o->bx, py);
        cairo_line_to(cr, o->bx - 5, py);
    }
    cairo_stroke(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, o->s.height / 44.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, title, &ext);
    cairo_move_to(cr, o->bx + o->bw / 2.0 - ext.width / 2, o->by - o->s.height / 100.0);
    cairo_show_text(cr, title);
    cairo_destroy(cr);
    cairo_surface_flush(L);
    const uint8_t* src = cairo_image_surface_get_data(L);
    int ss = cairo_image_surface_get_stride(L);
    for (int y = 0; y < o->s.height; y++) {
        const uint32_t* sp = (const uint32_t*)(src + (size_t)y * ss);
        uint8_t* d = rgba + (size_t)y * stride;
        for (int x = 0; x < o->s.width; x++, d += 4) {
            uint32_t p = sp[x];
            unsigned a = p >> 24;
            if (!a) continue;
            unsigned r = (p >> 16) & 255, g = (p >> 8) & 255, b = p & 255;
            d[0] = (uint8_t)(r + (d[0] * (255 - a) + 127) / 255);
            d[1] = (uint8_t)(g + (d[1] * (255 - a) + 127) / 255);
            d[2] = (uint8_t)(b + (d[2] * (255 - a) + 127) / 255);
        }
    }
    return 0;
}

void pdr_overlay_destroy(pdr_overlay* o)
{
    if (!o) return;
    cairo_surface_destroy(o->layer);
    free(o);
}
