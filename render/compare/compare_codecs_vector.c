/* compare_codecs_vector.c — the SVG (librsvg) and PDF (poppler-glib)
 * decoders, rendered with Cairo.  Linked into the full module's table
 * (compare_codecs.c) and, alone, into pendulum-vector.so: the light
 * `pendulum` binary loads that small module for an SVG or PDF pair instead
 * of the full one and its ~160 libraries. */
#include "compare/compare_codecs.h"

#include <cairo.h>
#include <errno.h>
#include <glib.h>
#include <librsvg/rsvg.h>
#include <math.h>
#include <poppler.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct pdc_vector {
    RsvgHandle*      svg;   // an SVG document, or
    PopplerDocument* pdf;   // a PDF document
    char*            path;  // for messages (owned)
};

int pdc_vector_open(const char* path, pdc_vector** out, int* npage, char* err, size_t errlen)
{
    *out = NULL;
    *npage = 0;
    pdc_vector* v = calloc(1, sizeof *v);
    if (!v || !(v->path = strdup(path))) {
        free(v);
        snprintf(err, errlen, "%s: out of memory", path);
        return -ENOMEM;
    }
    GError* ge = NULL;
    size_t n = strlen(path);
    int pdf = n >= 4 && strcasecmp(path + n - 4, ".pdf") == 0;
    if (pdf) {
        char* abs = g_canonicalize_filename(path, NULL);
        char* uri = abs ? g_filename_to_uri(abs, NULL, &ge) : NULL;
        if (uri) v->pdf = poppler_document_new_from_file(uri, NULL, &ge);
        g_free(uri);
        g_free(abs);
        if (v->pdf) *npage = poppler_document_get_n_pages(v->pdf);
    } else {
        v->svg = rsvg_handle_new_from_file(path, &ge);
        // CSS's 96 px to the inch (librsvg's default is 90); --dpi scales from there.
        if (v->svg) rsvg_handle_set_dpi(v->svg, 96);
        if (v->svg) *npage = 1;
    }
    if (!v->svg && !v->pdf) {
        snprintf(err, errlen, "%s: cannot read as %s: %s", path, pdf ? "PDF" : "SVG",
                 ge ? ge->message : "unknown error");
        if (ge) g_error_free(ge);
        free(v->path);
        free(v);
        return -EINVAL;
    }
    *out = v;
    return 0;
}

/* An absolute SVG length in px (CSS's 96 to the inch); -1 for em, ex, percent. */
static double svg_abs_px(const RsvgLength* l)
{
    switch (l->unit) {
    case RSVG_UNIT_PX: return l->length;
    case RSVG_UNIT_IN: return l->length * 96;
    case RSVG_UNIT_CM: return l->length * 96 / 2.54;
    case RSVG_UNIT_MM: return l->length * 96 / 25.4;
    case RSVG_UNIT_PT: return l->length * 96 / 72;
    case RSVG_UNIT_PC: return l->length * 96 / 6;
    default:           return -1;
    }
}

/* The document's size in px, as rsvg-convert takes it (librsvg's legacy
 * document size): width and height when both are absolute; with a percent
 * width or height (every file of the W3C SVG 1.1 suite has width="100%")
 * the viewBox gives the size -- both percent: the viewBox's size, whatever
 * the percentages; one percent: the other length and the viewBox's aspect
 * ratio; percent and no viewBox: the extents of what is drawn. */
static int svg_size(pdc_vector* v, double* w, double* h, char* err, size_t errlen)
{
    if (rsvg_handle_get_intrinsic_size_in_pixels(v->svg, w, h)) return 0;
    gboolean has_w = FALSE, has_h = FALSE, has_vb = FALSE;
    RsvgLength lw = { 100, RSVG_UNIT_PERCENT }, lh = { 100, RSVG_UNIT_PERCENT };
    RsvgRectangle vb = { 0, 0, 0, 0 };
    rsvg_handle_get_intrinsic_dimensions(v->svg, &has_w, &lw, &has_h, &lh, &has_vb, &vb);
    int pw = !has_w || lw.unit == RSVG_UNIT_PERCENT, ph = !has_h || lh.unit == RSVG_UNIT_PERCENT;
    if (has_vb) {
        if (vb.width == 0 || vb.height == 0) {
            *w = *h = 0;
            return 0;
        }
        double aw = svg_abs_px(&lw), ah = svg_abs_px(&lh);
        if (pw && ph) {
            *w = vb.width;
            *h = vb.height;
            return 0;
        }
        if (ph && aw >= 0) {
            *w = aw;
            *h = aw * vb.height / vb.width;
            return 0;
        }
        if (pw && ah >= 0) {
            *w = ah * vb.width / vb.height;
            *h = ah;
            return 0;
        }
        snprintf(err, errlen, "%s: SVG width or height in em/ex beside a percentage: size unknown",
                 v->path);
        return -EINVAL;
    }
    RsvgRectangle unit = { 0, 0, 1, 1 }, ink, logical;
    GError* ge = NULL;
    if (!rsvg_handle_get_geometry_for_layer(v->svg, NULL, &unit, &ink, &logical, &ge)) {
        snprintf(err, errlen, "%s: SVG without an absolute size or a viewBox, and its extents "
                 "cannot be measured: %s", v->path, ge ? ge->message : "unknown error");
        if (ge) g_error_free(ge);
        return -EINVAL;
    }
    *w = ink.width;
    *h = ink.height;
    return 0;
}

/* Cairo's premultiplied native-endian ARGB32 to straight RGBA8, in place. */
static void argb_to_rgba(uint8_t* px, int w, int h, int stride)
{
    for (int y = 0; y < h; y++) {
        uint8_t* p = px + (size_t)y * (size_t)stride;
        for (int x = 0; x < w; x++, p += 4) {
            uint32_t v;
            memcpy(&v, p, 4);
            unsigned a = v >> 24, r = (v >> 16) & 255, g = (v >> 8) & 255, b = v & 255;
            p[0] = (uint8_t)(a ? (r * 255 + a / 2) / a : 0);
            p[1] = (uint8_t)(a ? (g * 255 + a / 2) / a : 0);
            p[2] = (uint8_t)(a ? (b * 255 + a / 2) / a : 0);
            p[3] = (uint8_t)a;
        }
    }
}

int pdc_vector_page(pdc_vector* v, int page, double dpi, long max_pixels, pdr_image* out,
                       char* err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    double wpt = 0, hpt = 0;   // size in the document's units: SVG px (1/96 in), PDF pt (1/72 in)
    double unit = 96;
    PopplerPage* pg = NULL;
    if (v->svg) {
        int r = svg_size(v, &wpt, &hpt, err, errlen);
        if (r < 0) return r;
    } else {
        pg = poppler_document_get_page(v->pdf, page);
        if (!pg) {
            snprintf(err, errlen, "%s: cannot read page %d", v->path, page + 1);
            return -EINVAL;
        }
        poppler_page_get_size(pg, &wpt, &hpt);
        unit = 72;
    }
    // A part pixel is kept, as rsvg-convert does (ceil), and drawn at the
    // requested dpi: the document is scaled by k, never stretched to the
    // rounded size.  At k = 1 the size is the document's exactly.
    double k = dpi / unit;
    double wd = k == 1 ? ceil(wpt) : ceil(wpt * k - 1e-9), hd = k == 1 ? ceil(hpt) : ceil(hpt * k - 1e-9);
    int r = 0;
    if (!(wd >= 1 && hd >= 1 && wd <= 32767 && hd <= 32767 && wd * hd <= (double)max_pixels)) {
        snprintf(err, errlen, "%s: page %d at %g dpi is %.0fx%.0f pixels, outside 1..32767 a side "
                 "or over the limit of %ld pixels", v->path, page + 1, dpi, wd, hd, max_pixels);
        r = -EFBIG;
        goto done;
    }
    int w = (int)wd, h = (int)hd;
    cairo_surface_t* sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_t* cr = cairo_create(sf);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        cairo_surface_destroy(sf);
        snprintf(err, errlen, "%s: out of memory for %dx%d pixels", v->path, w, h);
        r = -ENOMEM;
        goto done;
    }
    GError* ge = NULL;
    if (v->svg) {
        RsvgRectangle vp = { 0, 0, wpt, hpt };
        cairo_scale(cr, k, k);
        if (!rsvg_handle_render_document(v->svg, cr, &vp, &ge)) {
            snprintf(err, errlen, "%s: SVG rendering failed: %s", v->path, ge ? ge->message : "?");
            if (ge) g_error_free(ge);
            r = -EINVAL;
        }
    } else {
        // A PDF page is paper: white under the drawing, as a viewer shows it.
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        cairo_scale(cr, k, k);
        poppler_page_render(pg, cr);
    }
    cairo_destroy(cr);
    cairo_surface_flush(sf);
    if (r == 0) {
        int st = cairo_image_surface_get_stride(sf);
        r = pdr_image_alloc(out, w, h);
        if (r == 0) {
            const uint8_t* src = cairo_image_surface_get_data(sf);
            for (int y = 0; y < h; y++)
                memcpy(out->data + (size_t)y * (size_t)out->stride, src + (size_t)y * (size_t)st,
                       (size_t)w * 4);
            argb_to_rgba(out->data, w, h, out->stride);
        } else {
            snprintf(err, errlen, "%s: out of memory", v->path);
        }
    }
    cairo_surface_destroy(sf);
done:
    if (pg) g_object_unref(pg);
    return r;
}

void pdc_vector_close(pdc_vector* v)
{
    if (!v) return;
    if (v->svg) g_object_unref(v->svg);
    if (v->pdf) g_object_unref(v->pdf);
    free(v->path);
    free(v);
}

static void no_log(int quiet)
{
    (void)quiet;   // no libav here to quieten
}

static const pdc_codecs vector_only = {
    .log_quiet = no_log,
    .vector_open = pdc_vector_open,
    .vector_page = pdc_vector_page,
    .vector_close = pdc_vector_close,
};

const pdc_codecs* pdc_codecs_vector_builtin(void)
{
    return &vector_only;
}
