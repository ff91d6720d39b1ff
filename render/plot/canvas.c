#include "plot/canvas.h"
#include "io/afile.h"
#include "io/pngio.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Largest page side, px: far beyond any figure, well inside cairo's limits. */
#define MAX_SIDE 32767.0

typedef struct membuf {
    char*  data;  // (cap)
    size_t len, cap;
    int    failed;
} membuf;

struct pdr_canvas {
    pdr_format       fmt;
    pdr_afile        file;   // temporary file, renamed on close
    cairo_surface_t* surf;
    cairo_t*         cr;
    double           scale;  // points per px for vector pages, else 1
    double           width, height;  // px, current page
    membuf           svg;    // SVG text, rewritten before it is stored
    int              write_failed;  // -errno of the first failed write (EIO if unknown), else 0
    double           dpi;    // px per inch (PNG pHYs)
    char             software[128];  // PNG Software / PDF Creator, "" = none
};

const char* pdr_format_ext(pdr_format fmt)
{
    switch (fmt) {
    case PDR_FORMAT_PNG: return "png";
    case PDR_FORMAT_SVG: return "svg";
    case PDR_FORMAT_PDF: return "pdf";
    }
    return "?";
}

static cairo_status_t write_file(void* closure, const unsigned char* data, unsigned int n)
{
    pdr_canvas* c = closure;
    errno = 0;
    if (fwrite(data, 1, n, c->file.fp) != n) {
        // the cause (ENOSPC, EFBIG), not Cairo's bare "error while writing"
        if (!c->write_failed) c->write_failed = errno ? -errno : -EIO;
        return CAIRO_STATUS_WRITE_ERROR;
    }
    return CAIRO_STATUS_SUCCESS;
}

static cairo_status_t write_mem(void* closure, const unsigned char* data, unsigned int n)
{
    membuf* m = &((pdr_canvas*)closure)->svg;
    if (m->len + n > m->cap) {
        size_t cap = m->cap ? m->cap : 1 << 16;
        while (cap < m->len + n) cap *= 2;
        char* p = realloc(m->data, cap);
        if (!p) {
            m->failed = 1;
            return CAIRO_STATUS_NO_MEMORY;
        }
        m->data = p;
        m->cap = cap;
    }
    memcpy(m->data + m->len, data, n);
    m->len += n;
    return CAIRO_STATUS_SUCCESS;
}

static void begin_page(pdr_canvas* c)
{
    cairo_identity_matrix(c->cr);
    cairo_scale(c->cr, c->scale, c->scale);
    cairo_set_source_rgb(c->cr, 1, 1, 1);
    cairo_rectangle(c->cr, 0, 0, c->width, c->height);
    cairo_fill(c->cr);
    cairo_set_source_rgb(c->cr, 0, 0, 0);
}

static int valid_size(double w, double h)
{
    return w >= 1 && h >= 1 && w <= MAX_SIDE && h <= MAX_SIDE;
}

int pdr_canvas_open(pdr_canvas** out, const char* path, pdr_format fmt, double width,
                    double height, double dpi, char* err, size_t errlen)
{
    *out = NULL;
    if (!valid_size(width, height) || !(dpi >= 1 && dpi <= 10000)) {
        if (err) snprintf(err, errlen, "%s: size %gx%g px at %g dpi is out of range",
                          path, width, height, dpi);
        return -EINVAL;
    }
    pdr_canvas* c = calloc(1, sizeof(*c));
    if (!c) {
        if (err) snprintf(err, errlen, "%s: out of memory", path);
        return -ENOMEM;
    }
    c->fmt = fmt;
    c->width = width;
    c->height = height;
    int r = pdr_afile_open(&c->file, path);
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
        free(c);
        return r;
    }
    c->scale = 72.0 / dpi;
    c->dpi = dpi;
    switch (fmt) {
    case PDR_FORMAT_PNG:
        c->scale = 1;
        c->surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)ceil(width),
                                             (int)ceil(height));
        break;
    case PDR_FORMAT_SVG:
        c->surf = cairo_svg_surface_create_for_stream(write_mem, c, width * c->scale,
                                                      height * c->scale);
        break;
    case PDR_FORMAT_PDF:
        c->surf = cairo_pdf_surface_create_for_stream(write_file, c, width * c->scale,
                                                      height * c->scale);
        // An empty date leaves /CreationDate out, so reruns give equal bytes.
        cairo_pdf_surface_set_metadata(c->surf, CAIRO_PDF_METADATA_CREATE_DATE, "");
        break;
    }
    c->cr = cairo_create(c->surf);
    if (cairo_status(c->cr) != CAIRO_STATUS_SUCCESS) {
        if (err) snprintf(err, errlen, "%s: cannot create a %s surface: %s", path,
                          pdr_format_ext(fmt), cairo_status_to_string(cairo_status(c->cr)));
        pdr_canvas_abort(c);
        return -ENOMEM;
    }
    begin_page(c);
    *out = c;
    return 0;
}

cairo_t* pdr_canvas_cairo(pdr_canvas* c) { return c->cr; }

int pdr_canvas_set_software(pdr_canvas* c, const char* software)
{
    snprintf(c->software, sizeof c->software, "%s", software ? software : "");
    if (c->fmt == PDR_FORMAT_PDF && c->software[0])
        cairo_pdf_surface_set_metadata(c->surf, CAIRO_PDF_METADATA_CREATOR, c->software);
    return 0;
}

int pdr_canvas_new_page(pdr_canvas* c, double width, double height)
{
    if (c->fmt != PDR_FORMAT_PDF) return -ENOTSUP;
    if (!valid_size(width, height)) return -EINVAL;
    cairo_show_page(c->cr);
    cairo_pdf_surface_set_size(c->surf, width * c->scale, height * c->scale);
    c->width = width;
    c->height = height;
    begin_page(c);
    return 0;
}

static void release(pdr_canvas* c)
{
    if (c->cr) cairo_destroy(c->cr);
    if (c->surf) cairo_surface_destroy(c->surf);
    free(c->svg.data);
    free(c);
}

void pdr_canvas_abort(pdr_canvas* c)
{
    if (!c) return;
    if (c->surf) cairo_surface_finish(c->surf);
    pdr_afile_abort(&c->file);
    release(c);
}

/* Writes the SVG with every "surface<N>" (and "image<N>") renamed
 * "surface<k>", k counting distinct N in order of first appearance from 1.
 * Cairo takes N from a process-wide surface counter, which would make the
 * bytes depend on what else the process (or another thread) drew before. */
static int store_svg(pdr_canvas* c)
{
    static const char* const keys[2] = { "surface", "image" };
    long seen[2][64];
    int nseen[2] = { 0, 0 };
    const char* s = c->svg.data;
    size_t n = c->svg.len, done = 0;
    for (size_t i = 0; i + 5 < n; i++) {
        // Only ids and references to them: id="surface3", href="#surface3".
        if (i == 0 || (s[i - 1] != '"' && s[i - 1] != '#')) continue;
        int q = 0;
        size_t klen = 0;
        for (; q < 2; q++) {
            klen = strlen(keys[q]);
            if (i + klen < n && memcmp(s + i, keys[q], klen) == 0 && s[i + klen] >= '0' &&
                s[i + klen] <= '9')
                break;
        }
        if (q == 2) continue;
        size_t j = i + klen;
        long id = 0;
        while (j < n && s[j] >= '0' && s[j] <= '9' && id < 100000000) id = id * 10 + (s[j++] - '0');
        int k = 0;
        while (k < nseen[q] && seen[q][k] != id) k++;
        if (k == nseen[q] && nseen[q] < 64) seen[q][nseen[q]++] = id;
        fwrite(s + done, 1, i + klen - done, c->file.fp);
        fprintf(c->file.fp, "%d", k + 1);
        done = j;
        i = j - 1;
    }
    errno = 0;
    size_t last = fwrite(s + done, 1, n - done, c->file.fp);
    if (last == n - done && !ferror(c->file.fp)) return 0;
    return errno ? -errno : -EIO;
}

int pdr_canvas_close(pdr_canvas* c, char* err, size_t errlen)
{
    int r = 0;
    const char* what = NULL;
    cairo_status_t st = cairo_status(c->cr);
    if (c->fmt == PDR_FORMAT_PNG && st == CAIRO_STATUS_SUCCESS) {
        int wr;
        cairo_surface_flush(c->surf);
        // libpng directly: cairo's own writer uses zlib's default level,
        // which made PNG figures the slowest output by far.
        pdr_png_meta meta = { c->software[0] ? c->software : NULL, c->dpi };
        if ((wr = pdr_png_write_stream_meta(c->file.fp, c->file.path, cairo_image_surface_get_data(c->surf),
                                      cairo_image_surface_get_width(c->surf),
                                      cairo_image_surface_get_height(c->surf),
                                      cairo_image_surface_get_stride(c->surf),
                                      PDR_PNG_FAST | PDR_PNG_CAIRO, &meta, err, errlen)) < 0) {
            c->write_failed = wr;
            st = CAIRO_STATUS_WRITE_ERROR;
        }
    }
    cairo_destroy(c->cr);
    c->cr = NULL;
    cairo_surface_finish(c->surf);
    if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(c->surf);
    if (st != CAIRO_STATUS_SUCCESS) {
        r = c->write_failed ? c->write_failed : -ENOMEM;
        what = c->write_failed ? strerror(-c->write_failed) : cairo_status_to_string(st);
    } else if (c->fmt == PDR_FORMAT_SVG) {
        if (c->svg.failed) {
            r = -ENOMEM;
            what = strerror(ENOMEM);
        } else if ((r = store_svg(c)) < 0) {
            what = strerror(-r);
        }
    }
    if (r < 0) {
        if (err) snprintf(err, errlen, "%s: write failed: %s", c->file.path, what);
        pdr_afile_abort(&c->file);
    } else {
        char path[4096];
        snprintf(path, sizeof path, "%s", c->file.path);
        r = pdr_afile_commit(&c->file);
        if (r < 0 && err) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    }
    release(c);
    return r;
}
