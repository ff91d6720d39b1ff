/* figtest — helpers shared by the plot, overlay and figures tests: scratch
 * directories, whole-file reads, PDF page counts, SVG parsing (libxml2),
 * PNG RMS against a golden image, and the end-of-program font teardown.
 * Header-only (static functions) like tap.h. */
#ifndef PD_FIGTEST_H
#define PD_FIGTEST_H

#include <cairo.h>
#include <dirent.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "files_util.h"
#include "io/pngio.h"

#ifdef PD_HAVE_LIBXML2
#include <libxml/parser.h>
#include <libxml/tree.h>
#endif

/* A fresh directory under $TMPDIR (or /tmp); path in buf. */
static inline int ft_tmpdir(char* buf, size_t n, const char* tag)
{
    const char* base = getenv("TMPDIR");
    snprintf(buf, n, "%s/pd-%s.XXXXXX", base && *base ? base : "/tmp", tag);
    return mkdtemp(buf) ? 0 : -1;
}

/* Removes a directory tree made by a test (two levels are enough here). */
static inline void ft_rmtree(const char* dir)
{
    DIR* d = opendir(dir);
    if (!d) return;
    struct dirent* e;
    char p[8192];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (strlen(dir) + strlen(e->d_name) + 2 > sizeof p) continue;
        strcpy(p, dir);
        strcat(p, "/");
        strcat(p, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode)) ft_rmtree(p);
        else unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

static inline char* ft_read(const char* path, size_t* len) { return read_whole_file(path, len); }

static inline int ft_exists(const char* path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

/* 1 if both files exist and hold the same bytes. */
static inline int ft_same(const char* a, const char* b)
{
    size_t na = 0, nb = 0;
    char* x = ft_read(a, &na);
    char* y = ft_read(b, &nb);
    int same = x && y && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

/* Pages of a PDF: "/Type /Page" objects, not "/Type /Pages". */
static inline int ft_pdf_pages(const char* path)
{
    size_t n;
    char* b = ft_read(path, &n);
    if (!b) return -1;
    int pages = 0;
    static const char key[] = "/Type /Page";
    for (size_t i = 0; i + sizeof key - 1 < n; i++) {
        if (memcmp(b + i, key, sizeof key - 1) != 0) continue;
        char c = b[i + sizeof key - 1];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))) pages++;
    }
    free(b);
    return pages;
}

/* 1: well-formed XML whose root is <svg>; 0: not; -1: built without libxml2. */
static inline int ft_svg_ok(const char* path)
{
#ifdef PD_HAVE_LIBXML2
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!doc) return 0;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    int good = root && strcmp((const char*)root->name, "svg") == 0;
    xmlFreeDoc(doc);
    return good;
#else
    (void)path;
    return -1;
#endif
}

static inline void ft_xml_cleanup(void)
{
#ifdef PD_HAVE_LIBXML2
    xmlCleanupParser();
#endif
}

/* PNG size, or -1. */
static inline int ft_png_size(const char* path, int* w, int* h)
{
    pdr_image img;
    char err[256];
    if (pdr_png_read(path, &img, err, sizeof err) < 0) return -1;
    *w = img.width;
    *h = img.height;
    pdr_image_free(&img);
    return 0;
}

/* Root-mean-square difference over the R, G and B channels (0..255) of two
 * PNGs of equal size; -1 if either is unreadable or the sizes differ. */
static inline double ft_png_rms(const char* a, const char* b)
{
    pdr_image x, y;
    char err[256];
    if (pdr_png_read(a, &x, err, sizeof err) < 0) return -1;
    if (pdr_png_read(b, &y, err, sizeof err) < 0) {
        pdr_image_free(&x);
        return -1;
    }
    double s = -1;
    if (x.width == y.width && x.height == y.height) {
        double acc = 0;
        for (int r = 0; r < x.height; r++) {
            const uint8_t* p = x.data + (size_t)r * (size_t)x.stride;
            const uint8_t* q = y.data + (size_t)r * (size_t)y.stride;
            for (int c = 0; c < 4 * x.width; c++) {
                if (c % 4 == 3) continue;
                double d = (double)p[c] - (double)q[c];
                acc += d * d;
            }
        }
        s = sqrt(acc / (3.0 * x.width * x.height));
    }
    pdr_image_free(&x);
    pdr_image_free(&y);
    return s;
}

/* What every program using Pango must do last, or fontconfig leaks. */
static inline void ft_font_teardown(void)
{
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
}

#endif
