/* t8080-svg-rsvg — compare's SVG rasterization (compare_codecs.h, the table
 * the light binary loads from the module) against rsvg-convert itself, run
 * here: every file of the W3C SVG 1.1 suite in tests/peers/svg1.1 (all sized
 * width="100%" with a viewBox) gives the same size and the same RGBA bytes;
 * so do generated files with a non-integer size (at 96 dpi, and at 192 dpi
 * against rsvg-convert --zoom 2: drawn at the dpi, not stretched), a percent
 * height beside an absolute width, and percent sizes without a viewBox.
 * How many also equal librsvg's own -ref.png renderings is printed, not
 * asserted (they were made by another librsvg with other fonts).
 * Without rsvg-convert: a visible SKIP, a failure under CI=true. */
#include "compare/compare_codecs.h"
#include "compare_util.h"
#include "tap.h"

#include <dirent.h>

static int cmp_str(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

/* pendulum's rasterization of svg at dpi; 0 or negative with the message in err. */
static int raster(const char* svg, double dpi, pdr_image* out, char* err, size_t errlen)
{
    const pdc_codecs* cd = pdc_codecs_builtin();
    pdc_vector* v = NULL;
    int npage = 0;
    int r = cd->vector_open(svg, &v, &npage, err, errlen);
    if (r < 0) return r;
    r = cd->vector_page(v, 0, dpi, PDR_PNG_MAX_PIXELS, out, err, errlen);
    cd->vector_close(v);
    return r;
}

/* Pixels of a and b equal: same size, every RGBA byte; *ndiff counts differing pixels. */
static int same_pixels(const pdr_image* a, const pdr_image* b, long* ndiff)
{
    *ndiff = -1;
    if (a->width != b->width || a->height != b->height || a->depth != 8 || b->depth != 8) return 0;
    long n = 0;
    for (int y = 0; y < a->height; y++)
        for (int x = 0; x < a->width; x++)
            if (memcmp(a->data + (size_t)y * (size_t)a->stride + 4 * (size_t)x,
                       b->data + (size_t)y * (size_t)b->stride + 4 * (size_t)x, 4))
                n++;
    *ndiff = n;
    return n == 0;
}

/* rsvg-convert [opts] svg -o png, then both rasterizations compared. */
static int against_rsvg(const char* svg, const char* opts, double dpi, const char* png, int quiet,
                        char* why, size_t whylen)
{
    char cmd[4000];
    snprintf(cmd, sizeof cmd, "rsvg-convert %s '%s' -o '%s' 2>/dev/null", opts, svg, png);
    if (system(cmd) != 0) {
        snprintf(why, whylen, "rsvg-convert failed");
        return 0;
    }
    pdr_image ref = { 0 }, mine = { 0 };
    char err[512];
    int same = 0;
    if (pdr_png_read(png, &ref, err, sizeof err) < 0) {
        snprintf(why, whylen, "%s", err);
    } else if (raster(svg, dpi, &mine, err, sizeof err) < 0) {
        snprintf(why, whylen, "%s", err);
    } else {
        long nd;
        same = same_pixels(&mine, &ref, &nd);
        snprintf(why, whylen, "%dx%d vs rsvg-convert %dx%d, %ld pixels differ", mine.width,
                 mine.height, ref.width, ref.height, nd);
    }
    (void)quiet;
    pdr_image_free(&ref);
    pdr_image_free(&mine);
    return same;
}

static void suite(const char* dir, const char* tmp)
{
    DIR* d = opendir(dir);
    ok(d != NULL, "the W3C SVG 1.1 suite is at %s", dir);
    if (!d) return;
    char** names = NULL;
    int n = 0;
    struct dirent* e;
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (l > 4 && strcmp(e->d_name + l - 4, ".svg") == 0) {
            names = realloc(names, sizeof *names * (size_t)(n + 1));
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_str);
    ok(n >= 100, "%d SVG files in the suite", n);
    int nsame = 0, nref = 0, nref_have = 0, nref_size = 0;
    for (int i = 0; i < n; i++) {
        char svg[1200], png[1200], why[600];
        snprintf(svg, sizeof svg, "%s/%s", dir, names[i]);
        snprintf(png, sizeof png, "%s/rsvg.png", tmp);
        int same = against_rsvg(svg, "", 96, png, 0, why, sizeof why);
        nsame += same;
        ok(same, "%s: pendulum equals rsvg-convert (%s)", names[i], why);
        // librsvg's own rendering beside the file: counted, not asserted.
        char refp[1200];
        snprintf(refp, sizeof refp, "%s/%.*s-ref.png", dir, (int)strlen(names[i]) - 4, names[i]);
        pdr_image ref = { 0 }, mine = { 0 };
        char err[512];
        if (pdr_png_read(refp, &ref, err, sizeof err) == 0 && raster(svg, 96, &mine, err, sizeof err) == 0) {
            long nd;
            nref_have++;
            nref_size += ref.width == mine.width && ref.height == mine.height;
            nref += same_pixels(&mine, &ref, &nd);
        }
        pdr_image_free(&ref);
        pdr_image_free(&mine);
        free(names[i]);
    }
    free(names);
    ok(nsame == n, "%d of %d files equal rsvg-convert's pixels", nsame, n);
    printf("# librsvg's own -ref.png renderings: %d of %d equal pendulum's pixels, %d of %d the same size\n",
           nref, nref_have, nref_size, nref_have);
}

static void generated(const char* tmp)
{
    static const struct { const char* name; const char* svg; const char* opts; double dpi; int w, h; } c[] = {
        { "frac.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='100.5' height='50.25'>"
          "<rect x='0' y='0' width='100.5' height='50.25' fill='#08f'/>"
          "<circle cx='50' cy='25' r='20' fill='red'/></svg>", "", 96, 101, 51 },
        { "frac192.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='100.5' height='50.25'>"
          "<rect x='0' y='0' width='100.5' height='50.25' fill='#08f'/>"
          "<circle cx='50' cy='25' r='20' fill='red'/></svg>", "--zoom 2", 192, 201, 101 },
        { "pct-h.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='200' height='100%' viewBox='0 0 100 50'>"
          "<circle cx='50' cy='25' r='20' fill='green'/></svg>", "", 96, 200, 100 },
        { "pct-w.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='50%' height='1in' viewBox='0 0 30 10'>"
          "<circle cx='15' cy='5' r='4' fill='green'/></svg>", "", 96, 288, 96 },
        { "pct-50.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='50%' height='30%' viewBox='0 0 33.3 20.7'>"
          "<rect x='3' y='3' width='20' height='10' fill='blue'/></svg>", "", 96, 34, 21 },
        { "pct-novb.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='100%' height='100%'>"
          "<rect x='10' y='20' width='30.5' height='40' fill='blue'/></svg>", "", 96, 31, 40 },
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char svg[1200], png[1200], why[600];
        snprintf(svg, sizeof svg, "%s/%s", tmp, c[i].name);
        snprintf(png, sizeof png, "%s/gen.png", tmp);
        cu_write_text(svg, c[i].svg);
        int same = against_rsvg(svg, c[i].opts, c[i].dpi, png, 0, why, sizeof why);
        pdr_image mine = { 0 };
        char err[512];
        int sz = raster(svg, c[i].dpi, &mine, err, sizeof err) == 0 && mine.width == c[i].w
                 && mine.height == c[i].h;
        ok(same && sz, "%s at %g dpi: %dx%d expected, equals rsvg-convert %s(%s)", c[i].name, c[i].dpi,
           c[i].w, c[i].h, c[i].opts, why);
        pdr_image_free(&mine);
    }
}

int main(void)
{
    const char* src = getenv("PD_SOURCE_ROOT");
    const char* ci = getenv("CI");
    if (system("rsvg-convert --version >/dev/null 2>&1") != 0) {
        if (ci && strcmp(ci, "true") == 0) {
            ok(0, "rsvg-convert (Debian librsvg2-bin) is needed under CI=true");
            return tap_done();
        }
        printf("1..0 # SKIP rsvg-convert not installed (Debian librsvg2-bin)\n");
        return 0;
    }
    char dir[1024], tmp[512];
    snprintf(dir, sizeof dir, "%s/tests/peers/svg1.1", src ? src : ".");
    if (cu_tmpdir(tmp, sizeof tmp, "svgrsvg") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    generated(tmp);
    suite(dir, tmp);
    cu_rmtree(tmp);
    return tap_done();
}
