#include "compare.h"
#include "afile.h"
#include "video_read.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

// Deeper trees than this are a symlink loop, not a set of outputs.
enum { WALK_MAX_DEPTH = 64 };

void pdc_default_settings(pdc_settings* s)
{
    memset(s, 0, sizeof *s);
    s->tolerance = 0;
    s->threshold = 0;
    s->max_pixels = -1;
    s->max_pixels_pct = -1;
    s->report_frames = 3;
    s->threads = 0;
}

const char* pdc_status_name(pdc_status st)
{
    switch (st) {
    case PDC_PASS:    return "pass";
    case PDC_DIFFER:  return "differ";
    case PDC_MISSING: return "missing";
    case PDC_EXTRA:   return "extra";
    case PDC_ERROR:   return "error";
    }
    return "?";
}

static int ends_with_ci(const char* s, const char* suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcasecmp(s + n - m, suffix) == 0;
}

int pdc_is_video_name(const char* name)
{
    static const char* const ext[] = { ".mp4", ".mkv", ".webm", ".avi", ".mov" };
    for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++)
        if (ends_with_ci(name, ext[i])) return 1;
    return 0;
}

int pdc_is_png_name(const char* name)
{
    return ends_with_ci(name, ".png");
}

/* ---- metrics and diff image ------------------------------------------- */

static void metrics_empty(pdc_metrics* m, int width, int height)
{
    memset(m, 0, sizeof *m);
    m->width = width;
    m->height = height;
    m->channels = 3;
    m->psnr = INFINITY;
    for (int i = 0; i < 4; i++) m->bbox[i] = -1;
}

static void metrics_finish(pdc_metrics* m)
{
    double n = (double)m->width * m->height * m->channels;
    double mse = n > 0 ? m->sse / n : 0;
    m->rms = sqrt(mse);
    m->psnr = mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
    double px = (double)m->width * m->height;
    m->diff_fraction = px > 0 ? (double)m->diff_pixels / px : 0;
}

/* Sums over one row; branch-free so the compiler can vectorize it. */
typedef struct row_sums {
    uint64_t sse_rgb, sse_a;   // squared differences
    uint32_t and_e, and_a;     // AND of all pixels: alpha byte 0xff iff all opaque
    int      max_diff, max_ad; // largest channel / alpha difference
    int      ndiff, nalpha;    // pixels over the threshold / with an alpha change
    int      x0, x1;           // first and last pixel over the threshold (w, -1 if none)
} row_sums;

static int px_maxdiff(const uint8_t* e, const uint8_t* a)
{
    int m = 0;
    for (int c = 0; c < 4; c++) {
        int d = abs(e[c] - a[c]);
        m = d > m ? d : m;
    }
    return m;
}

static void row_measure(const uint8_t* pe, const uint8_t* pa, int w, int threshold, row_sums* s)
{
    uint64_t sse_rgb = 0, sse_a = 0;
    uint32_t and_e = 0xffffffffu, and_a = 0xffffffffu;
    int max_diff = 0, max_ad = 0, ndiff = 0, nalpha = 0, x0 = w, x1 = -1;
    for (int x = 0; x < w; x++) {
        const uint8_t* e = pe + 4 * x;
        const uint8_t* a = pa + 4 * x;
        int dr = abs(e[0] - a[0]), dg = abs(e[1] - a[1]);
        int db = abs(e[2] - a[2]), da = abs(e[3] - a[3]);
        sse_rgb += (uint32_t)(dr * dr + dg * dg + db * db);
        sse_a += (uint32_t)(da * da);
        and_e &= (uint32_t)e[3];
        and_a &= (uint32_t)a[3];
        int md = dr > dg ? dr : dg;
        md = md > db ? md : db;
        md = md > da ? md : da;
        max_diff = md > max_diff ? md : max_diff;
        max_ad = da > max_ad ? da : max_ad;
        nalpha += da != 0;
        ndiff += md > threshold;
    }
    // Found apart from the sums: tracking them inside stops the vectorizer.
    for (int x = 0; ndiff && x < w && x0 == w; x++)
        if (px_maxdiff(pe + 4 * x, pa + 4 * x) > threshold) x0 = x;
    for (int x = w - 1; ndiff && x >= 0 && x1 < 0; x--)
        if (px_maxdiff(pe + 4 * x, pa + 4 * x) > threshold) x1 = x;
    s->sse_rgb = sse_rgb;
    s->sse_a = sse_a;
    s->and_e = and_e;
    s->and_a = and_a;
    s->max_diff = max_diff;
    s->max_ad = max_ad;
    s->ndiff = ndiff;
    s->nalpha = nalpha;
    s->x0 = x0;
    s->x1 = x1;
}

/* AND of the alpha bytes of a row (0xff iff the row is opaque). */
static uint32_t row_alpha_and(const uint8_t* p, int w)
{
    uint32_t acc = 0xffu;
    for (int x = 0; x < w; x++) acc &= p[4 * x + 3];
    return acc;
}

int pdc_image_metrics(const pdr_image* e, const pdr_image* a, int threshold, pdc_metrics* m)
{
    metrics_empty(m, e->width, e->height);
    if (e->width != a->width || e->height != a->height) return -EINVAL;
    const int w = e->width;
    const size_t rowbytes = (size_t)w * 4;
    double sse_rgb = 0, sse_a = 0;
    uint32_t alpha_e = 0xffu, alpha_a = 0xffu;
    int max_diff = 0, max_ad = 0;
    long ndiff = 0, nalpha = 0;
    int x0 = w, y0 = e->height, x1 = -1, y1 = -1;
    for (int y = 0; y < e->height; y++) {
        const uint8_t* pe = e->data + (size_t)y * (size_t)e->stride;
        const uint8_t* pa = a->data + (size_t)y * (size_t)a->stride;
        // Regressions usually touch a few rows: equal rows cost a memcmp.
        if (memcmp(pe, pa, rowbytes) == 0) {
            uint32_t al = row_alpha_and(pe, w);
            alpha_e &= al;
            alpha_a &= al;
            continue;
        }
        row_sums s;
        row_measure(pe, pa, w, threshold, &s);
        sse_rgb += (double)s.sse_rgb;
        sse_a += (double)s.sse_a;
        alpha_e &= s.and_e;
        alpha_a &= s.and_a;
        if (s.max_diff > max_diff) max_diff = s.max_diff;
        if (s.max_ad > max_ad) max_ad = s.max_ad;
        nalpha += s.nalpha;
        if (s.ndiff) {
            ndiff += s.ndiff;
            if (s.x0 < x0) x0 = s.x0;
            if (s.x1 > x1) x1 = s.x1;
            if (y < y0) y0 = y;
            y1 = y;
        }
    }
    int opaque_e = (alpha_e & 0xffu) == 0xffu, opaque_a = (alpha_a & 0xffu) == 0xffu;
    // matplotlib keeps alpha only for images with some transparency.
    m->channels = opaque_e && opaque_a ? 3 : 4;
    m->sse = sse_rgb + (m->channels == 4 ? sse_a : 0);
    m->max_diff = max_diff;
    m->max_alpha_diff = max_ad;
    m->alpha_pixels = nalpha;
    m->diff_pixels = ndiff;
    m->opacity_mismatch = opaque_e != opaque_a;
    if (ndiff) {
        m->bbox[0] = x0;
        m->bbox[1] = y0;
        m->bbox[2] = x1;
        m->bbox[3] = y1;
    }
    metrics_finish(m);
    return 0;
}

static const char* px_differ(long n)
{
    return n == 1 ? "pixel differs" : "pixels differ";
}

int pdc_metrics_pass(const pdc_metrics* m, const pdc_settings* s, char* why, size_t whylen)
{
    char dummy[8];
    if (!why) {
        why = dummy;
        whylen = sizeof dummy;
    }
    why[0] = 0;
    if (m->opacity_mismatch) {
        // matplotlib compares an RGB array with an RGBA one and fails on the shapes.
        snprintf(why, whylen, "one image is fully opaque, the other has transparent pixels "
                 "(%ld %s in alpha, by up to %d)", m->alpha_pixels, px_differ(m->alpha_pixels),
                 m->max_alpha_diff);
        return 0;
    }
    if (s->tolerance >= 0 && !(m->rms <= s->tolerance)) {
        snprintf(why, whylen, "RMS %.4f > tolerance %g (%ld %s, max channel difference %d)",
                 m->rms, s->tolerance, m->diff_pixels, px_differ(m->diff_pixels), m->max_diff);
        return 0;
    }
    if (s->max_pixels >= 0 && m->diff_pixels > s->max_pixels) {
        snprintf(why, whylen, "%ld %s by more than %d, over --max-pixels %ld",
                 m->diff_pixels, px_differ(m->diff_pixels), s->threshold, s->max_pixels);
        return 0;
    }
    if (s->max_pixels_pct >= 0 && m->diff_fraction * 100 > s->max_pixels_pct) {
        snprintf(why, whylen, "%.4g%% of the pixels differ by more than %d, over --max-pixels %g%%",
                 m->diff_fraction * 100, s->threshold, s->max_pixels_pct);
        return 0;
    }
    return 1;
}

int pdc_diff_image(const pdr_image* e, const pdr_image* a, int threshold, pdr_image* out)
{
    if (e->width != a->width || e->height != a->height) {
        memset(out, 0, sizeof *out);
        return -EINVAL;
    }
    int r = pdr_image_alloc(out, e->width, e->height);
    if (r < 0) return r;
    for (int y = 0; y < e->height; y++) {
        const uint8_t* pe = e->data + (size_t)y * (size_t)e->stride;
        const uint8_t* pa = a->data + (size_t)y * (size_t)a->stride;
        uint8_t* po = out->data + (size_t)y * (size_t)out->stride;
        for (int x = 0; x < e->width; x++, pe += 4, pa += 4, po += 4) {
            int md = 0;
            for (int c = 0; c < 4; c++) {
                int d = abs(pe[c] - pa[c]);
                if (d > md) md = d;
            }
            if (md > threshold) {
                po[0] = 255, po[1] = 0, po[2] = 255;        // magenta: beyond the threshold
            } else if (md > 0) {
                po[0] = 255, po[1] = 165, po[2] = 0;        // orange: within the threshold
            } else {
                // Expected over white, to grey, at 30 % contrast: the picture
                // stays recognisable but no colour in it competes with the marks.
                int al = pe[3];
                int c3[3];
                for (int c = 0; c < 3; c++) c3[c] = (pe[c] * al + 255 * (255 - al) + 127) / 255;
                int lum = (54 * c3[0] + 183 * c3[1] + 19 * c3[2] + 128) >> 8;
                int v = 255 - ((255 - lum) * 3 + 5) / 10;
                po[0] = po[1] = po[2] = (uint8_t)v;
            }
            po[3] = 255;
        }
    }
    return 0;
}

/* ---- small helpers ----------------------------------------------------- */

typedef struct strlist {
    char** v;     // strings (n, owned)
    int    n;
    int    cap;
} strlist;

static int strlist_push(strlist* l, const char* s)
{
    if (l->n == l->cap) {
        int cap = l->cap ? l->cap * 2 : 16;
        char** v = realloc(l->v, sizeof(char*) * (size_t)cap);
        if (!v) return -ENOMEM;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n] = strdup(s);
    if (!l->v[l->n]) return -ENOMEM;
    l->n++;
    return 0;
}

static void strlist_free(strlist* l)
{
    for (int i = 0; i < l->n; i++) free(l->v[i]);
    free(l->v);
    memset(l, 0, sizeof *l);
}

static int cmp_str(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

static char* path_join(const char* a, const char* b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char* p = malloc(n);
    if (!p) return NULL;
    if (!*a) snprintf(p, n, "%s", b);
    else if (a[strlen(a) - 1] == '/') snprintf(p, n, "%s%s", a, b);
    else snprintf(p, n, "%s/%s", a, b);
    return p;
}

static int copy_file(const char* src, const char* dst, char* err, size_t errlen)
{
    FILE* in = fopen(src, "rb");
    if (!in) {
        int e = errno;
        snprintf(err, errlen, "%s: cannot open: %s", src, strerror(e));
        return -e;
    }
    pdr_afile f;
    int r = pdr_afile_open(&f, dst);
    if (r < 0) {
        fclose(in);
        snprintf(err, errlen, "%s: cannot create: %s", dst, strerror(-r));
        return r;
    }
    char buf[1 << 16];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, f.fp) != n) break;
    int bad = ferror(in);
    fclose(in);
    if (bad) {
        pdr_afile_abort(&f);
        snprintf(err, errlen, "%s: read error", src);
        return -EIO;
    }
    r = pdr_afile_commit(&f);
    if (r < 0) snprintf(err, errlen, "%s: write failed: %s", dst, strerror(-r));
    return r;
}

/* ---- directory walk ---------------------------------------------------- */

/* Relative paths of the regular files under root/rel; hidden entries skipped
 * (they are temporaries of atomic writes, editor files, VCS data). */
static int walk(const char* root, const char* rel, int depth, strlist* out, char* err, size_t errlen)
{
    if (depth > WALK_MAX_DEPTH) {
        snprintf(err, errlen, "%s/%s: directories nested deeper than %d (a symlink loop?)",
                 root, rel, WALK_MAX_DEPTH);
        return -ELOOP;
    }
    char* dir = path_join(root, rel);
    if (!dir) return -ENOMEM;
    DIR* d = opendir(dir);
    if (!d) {
        int e = errno;
        snprintf(err, errlen, "%s: cannot read directory: %s", dir, strerror(e));
        free(dir);
        return -e;
    }
    strlist names = { 0 };
    int r = 0;
    struct dirent* de;
    while ((de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') continue;
        if ((r = strlist_push(&names, de->d_name)) < 0) break;
    }
    closedir(d);
    if (r == 0) qsort(names.v, (size_t)names.n, sizeof(char*), cmp_str);
    for (int i = 0; r == 0 && i < names.n; i++) {
        char* full = path_join(dir, names.v[i]);
        char* sub = path_join(rel, names.v[i]);
        struct stat st;
        if (!full || !sub) r = -ENOMEM;
        else if (stat(full, &st) != 0) {
            // A dangling symlink is reported as a file so the pair errors visibly.
            r = strlist_push(out, sub);
        } else if (S_ISDIR(st.st_mode)) {
            r = walk(root, sub, depth + 1, out, err, errlen);
        } else if (S_ISREG(st.st_mode)) {
            r = strlist_push(out, sub);
        }
        free(full);
        free(sub);
    }
    strlist_free(&names);
    free(dir);
    if (r == -ENOMEM) snprintf(err, errlen, "out of memory");
    return r;
}

/* ---- result building --------------------------------------------------- */

static pdc_pair* result_add(pdc_result* res, const char* name, const char* e, const char* a,
                            pdc_kind kind)
{
    pdc_pair* v = realloc(res->pair, sizeof *v * (size_t)(res->npair + 1));
    if (!v) return NULL;
    res->pair = v;
    pdc_pair* p = &v[res->npair];
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->worst_frame = -1;
    metrics_empty(&p->m, 0, 0);
    p->name = strdup(name);
    p->expected = strdup(e);
    p->actual = strdup(a);
    res->npair++;
    if (!p->name || !p->expected || !p->actual) return NULL;
    return p;
}

static void pair_message(pdc_pair* p, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static void pair_message(pdc_pair* p, const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(p->message, sizeof p->message, fmt, ap);
    va_end(ap);
}

static void pair_free(pdc_pair* p)
{
    free(p->name);
    free(p->expected);
    free(p->actual);
    free(p->fail_frame);
    for (int i = 0; i < p->nshot; i++) {
        free(p->shot[i].expected);
        free(p->shot[i].actual);
        free(p->shot[i].diff);
    }
    free(p->shot);
}

void pdc_result_free(pdc_result* res)
{
    for (int i = 0; i < res->npair; i++) pair_free(&res->pair[i]);
    free(res->pair);
    for (int i = 0; i < res->nignored; i++) free(res->ignored[i]);
    free(res->ignored);
    free(res->expected);
    free(res->actual);
    memset(res, 0, sizeof *res);
}

int pdc_result_exit_code(const pdc_result* res)
{
    if (res->nerror) return 2;
    if (res->ndiffer) return 1;
    return 0;
}

/* ---- report images ----------------------------------------------------- */

typedef struct cmp_ctx {
    const pdc_settings* s;      // rules and output paths
    int                 index;  // of the pair in the result (names its report files)
    char*               err;    // where a fatal (output) error goes
    size_t              errlen;
    int                 fatal;  // an output could not be written: stop
} cmp_ctx;

/* "img/007-dir__name.png-f00012-expected.png" */
static char* shot_name(const cmp_ctx* c, const pdc_pair* p, int frame, const char* which)
{
    size_t n = strlen(p->name) + 64;
    char* s = malloc(n);
    if (!s) return NULL;
    int k = snprintf(s, n, "img/%03d-", c->index);
    for (const char* q = p->name; *q && (size_t)k < n - 40; q++) {
        unsigned char ch = (unsigned char)*q;
        if (ch == '/') {
            s[k++] = '_';
            s[k++] = '_';
        } else {
            s[k++] = isalnum(ch) || ch == '.' || ch == '-' || ch == '_' ? (char)ch : '_';
        }
    }
    if (frame >= 0) k += snprintf(s + k, n - (size_t)k, "-f%05d", frame);
    snprintf(s + k, n - (size_t)k, "-%s.png", which);
    return s;
}

static pdc_shot* add_shot(pdc_pair* p, int frame)
{
    pdc_shot* v = realloc(p->shot, sizeof *v * (size_t)(p->nshot + 1));
    if (!v) return NULL;
    p->shot = v;
    pdc_shot* sh = &v[p->nshot++];
    memset(sh, 0, sizeof *sh);
    sh->frame = frame;
    return sh;
}

static int fatal(cmp_ctx* c, int code, const char* msg)
{
    if (!c->fatal) snprintf(c->err, c->errlen, "%s", msg);
    c->fatal = code < 0 ? code : -EIO;
    return c->fatal;
}

/* Writes one image of the report: `which` of pair p's frame.  src_path is
 * copied byte for byte when given (a PNG on disk), else img is encoded. */
static int report_image(cmp_ctx* c, pdc_pair* p, int frame, const char* which,
                        const char* src_path, const pdr_image* img, char** rel)
{
    char msg[512];
    *rel = shot_name(c, p, frame, which);
    char* full = *rel ? path_join(c->s->report_dir, *rel) : NULL;
    if (!full) return fatal(c, -ENOMEM, "out of memory");
    int r = src_path ? copy_file(src_path, full, msg, sizeof msg)
                     : pdr_png_write(full, img->data, img->width, img->height, img->stride, 1,
                                     msg, sizeof msg);
    free(full);
    if (r < 0) return fatal(c, r, msg);
    return 0;
}

static int write_diff(cmp_ctx* c, const char* path, const pdr_image* e, const pdr_image* a)
{
    pdr_image d;
    char msg[512];
    int r = pdc_diff_image(e, a, c->s->threshold, &d);
    if (r < 0) return fatal(c, r, "out of memory");
    // Level 1 + Sub: a third of the default's time; a diff is not kept for long.
    r = pdr_png_write(path, d.data, d.width, d.height, d.stride, 1, msg, sizeof msg);
    pdr_image_free(&d);
    if (r < 0) return fatal(c, r, msg);
    return 0;
}

static int report_diff(cmp_ctx* c, pdc_pair* p, int frame, const pdr_image* e,
                       const pdr_image* a, char** rel)
{
    *rel = shot_name(c, p, frame, "diff");
    char* full = *rel ? path_join(c->s->report_dir, *rel) : NULL;
    if (!full) return fatal(c, -ENOMEM, "out of memory");
    int r = write_diff(c, full, e, a);
    free(full);
    return r;
}

/* ---- one pair of images ------------------------------------------------ */

typedef struct png_job {
    const char* path;      // file to read
    pdr_image   img;       // its pixels
    int         r;         // pdr_png_read's result
    char        msg[512];  // and message
} png_job;

static void* png_job_run(void* arg)
{
    png_job* j = arg;
    j->r = pdr_png_read(j->path, &j->img, j->msg, sizeof j->msg);
    return NULL;
}

/* Decoding dominates an image comparison: the two files are read at once. */
static void read_png_pair(png_job* je, png_job* ja)
{
    pthread_t t;
    int threaded = pthread_create(&t, NULL, png_job_run, je) == 0;
    if (!threaded) png_job_run(je);
    png_job_run(ja);
    if (threaded) pthread_join(t, NULL);
}

static void compare_image_pair(cmp_ctx* c, pdc_pair* p, int single)
{
    const pdc_settings* s = c->s;
    png_job je = { .path = p->expected }, ja = { .path = p->actual };
    read_png_pair(&je, &ja);
    pdr_image e = je.img, a = ja.img;
    if (je.r < 0 || ja.r < 0) {
        p->status = PDC_ERROR;
        pair_message(p, "%s", je.r < 0 ? je.msg : ja.msg);
        goto done;
    }
    if (pdc_image_metrics(&e, &a, s->threshold, &p->m) < 0) {
        p->status = PDC_DIFFER;
        pair_message(p, "size differs: expected %dx%d, actual %dx%d", e.width, e.height,
                     a.width, a.height);
    } else {
        p->has_metrics = 1;
        p->status = pdc_metrics_pass(&p->m, s, p->message, sizeof p->message) ? PDC_PASS : PDC_DIFFER;
        if (single && s->diff_path && write_diff(c, s->diff_path, &e, &a) < 0) goto done;
    }
    if (s->report_dir && p->status != PDC_PASS) {
        pdc_shot* sh = add_shot(p, -1);
        if (!sh) {
            fatal(c, -ENOMEM, "out of memory");
            goto done;
        }
        if (report_image(c, p, -1, "expected", p->expected, NULL, &sh->expected) < 0) goto done;
        if (report_image(c, p, -1, "actual", p->actual, NULL, &sh->actual) < 0) goto done;
        if (p->has_metrics) report_diff(c, p, -1, &e, &a, &sh->diff);
    }
done:
    pdr_image_free(&e);
    pdr_image_free(&a);
}

/* ---- one pair of videos ------------------------------------------------ */

static int push_fail_frame(pdc_pair* p, int index, const pdc_metrics* m)
{
    pdc_frame* v = realloc(p->fail_frame, sizeof *v * (size_t)(p->nfail_frame + 1));
    if (!v) return -ENOMEM;
    p->fail_frame = v;
    v[p->nfail_frame].index = index;
    v[p->nfail_frame].m = *m;
    p->nfail_frame++;
    return 0;
}

/* Wraps the reader's current RGBA frame as an image (no copy). */
static int frame_image(pdv_reader* rd, pdr_image* img)
{
    const uint8_t* px;
    int r = pdv_reader_rgba(rd, &px, &img->stride, &img->width, &img->height);
    img->data = (uint8_t*)px;
    return r;
}

static int drain_count(pdv_reader* rd)
{
    int r;
    while ((r = pdv_reader_next(rd)) > 0) {}
    return r;
}

static void compare_video_pair(cmp_ctx* c, pdc_pair* p, int single)
{
    const pdc_settings* s = c->s;
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    rs.threads = s->threads;
    pdv_reader* re = NULL;
    pdv_reader* ra = NULL;
    char msg[512];
    if (pdv_reader_open(&re, p->expected, &rs, msg, sizeof msg) < 0
        || pdv_reader_open(&ra, p->actual, &rs, msg, sizeof msg) < 0) {
        p->status = PDC_ERROR;
        pair_message(p, "%s", msg);
        goto done;
    }
    const pdv_read_info* ie = pdv_reader_info(re);
    const pdv_read_info* ia = pdv_reader_info(ra);
    p->fps_e = ie->fps;
    p->fps_a = ia->fps;
    p->m.width = ie->width;
    p->m.height = ie->height;
    if (ie->width != ia->width || ie->height != ia->height) {
        p->status = PDC_DIFFER;
        pair_message(p, "frame size differs: expected %dx%d, actual %dx%d",
                     ie->width, ie->height, ia->width, ia->height);
        goto done;
    }
    int rate_differs = (long long)ie->fps_num * ia->fps_den != (long long)ia->fps_num * ie->fps_den;
    double sse_all = 0, n_all = 0;
    int diff_written = 0;
    int size_mismatch = 0;
    int re_next = 0, ra_next = 0;
    for (;;) {
        re_next = pdv_reader_next(re);
        ra_next = pdv_reader_next(ra);
        if (re_next < 0 || ra_next < 0) break;
        if (re_next > 0) p->frames_e++;
        if (ra_next > 0) p->frames_a++;
        if (re_next == 0 || ra_next == 0) break;
        int k = p->frames_compared++;
        pdv_planes pe, pa;
        pdv_reader_planes(re, &pe);
        pdv_reader_planes(ra, &pa);
        int identical = pdv_planes_equal(&pe, &pa);
        // Identical planes give identical RGBA: only changed frames (and the
        // first, when a diff file is asked for) are converted.
        int want_diff = single && s->diff_path && !diff_written;
        if (identical && !(want_diff && k == 0)) {
            n_all += (double)ie->width * ie->height * 3;
            continue;
        }
        pdr_image fe, fa;
        if (frame_image(re, &fe) < 0 || frame_image(ra, &fa) < 0) break;
        pdc_metrics m;
        if (pdc_image_metrics(&fe, &fa, s->threshold, &m) < 0) {
            size_mismatch = 1;
            pair_message(p, "frame %d: size differs: expected %dx%d, actual %dx%d",
                         k, fe.width, fe.height, fa.width, fa.height);
            break;
        }
        sse_all += m.sse;
        n_all += (double)m.width * m.height * m.channels;
        if (m.sse > 0 || m.max_diff > 0) p->frames_changed++;
        if (!p->has_metrics || m.rms > p->m.rms) {
            p->m = m;
            p->has_metrics = 1;
            p->worst_frame = k;
        }
        char why[256];
        int pass = pdc_metrics_pass(&m, s, why, sizeof why);
        if (!pass) {
            if (push_fail_frame(p, k, &m) < 0) {
                fatal(c, -ENOMEM, "out of memory");
                goto done;
            }
            if (p->nfail_frame == 1) pair_message(p, "frame %d: %s", k, why);
        }
        if (want_diff && (!pass || k == 0)) {
            if (write_diff(c, s->diff_path, &fe, &fa) < 0) goto done;
            diff_written = !pass;
        }
        if (!pass && s->report_dir && p->nshot < s->report_frames) {
            pdc_shot* sh = add_shot(p, k);
            if (!sh) {
                fatal(c, -ENOMEM, "out of memory");
                goto done;
            }
            if (report_image(c, p, k, "expected", NULL, &fe, &sh->expected) < 0
                || report_image(c, p, k, "actual", NULL, &fa, &sh->actual) < 0
                || report_diff(c, p, k, &fe, &fa, &sh->diff) < 0)
                goto done;
        }
    }
    // Count what is left of the longer one, so the message gives both counts.
    if (re_next > 0 && ra_next == 0) {
        re_next = drain_count(re);
        p->frames_e = pdv_reader_index(re) + 1;
    } else if (ra_next > 0 && re_next == 0) {
        ra_next = drain_count(ra);
        p->frames_a = pdv_reader_index(ra) + 1;
    }
    // Decoding and conversion errors are sticky in the readers.
    if (pdv_reader_status(re) < 0 || pdv_reader_status(ra) < 0) {
        p->status = PDC_ERROR;
        pair_message(p, "%s", pdv_reader_status(re) < 0 ? pdv_reader_error(re) : pdv_reader_error(ra));
        goto done;
    }
    p->rms_all = n_all > 0 ? sqrt(sse_all / n_all) : 0;
    if (!p->has_metrics) {
        metrics_empty(&p->m, ie->width, ie->height);
        p->has_metrics = p->frames_compared > 0;
    }
    char why[1024] = "";
    if (size_mismatch) {
        snprintf(why, sizeof why, "%s", p->message);
    } else if (p->frames_e != p->frames_a) {
        snprintf(why, sizeof why, "frame count differs: expected %d, actual %d%s%s",
                 p->frames_e, p->frames_a, p->nfail_frame ? "; " : "",
                 p->nfail_frame ? p->message : "");
    } else if (rate_differs) {
        snprintf(why, sizeof why, "frame rate differs: expected %d/%d (%.4g fps), actual %d/%d (%.4g fps)%s%s",
                 ie->fps_num, ie->fps_den, ie->fps, ia->fps_num, ia->fps_den, ia->fps,
                 p->nfail_frame ? "; " : "", p->nfail_frame ? p->message : "");
    } else if (p->nfail_frame) {
        snprintf(why, sizeof why, "%d of %d frames differ; first %s", p->nfail_frame,
                 p->frames_compared, p->message);
    } else if (p->frames_compared == 0) {
        snprintf(why, sizeof why, "no frames decoded");
    }
    pair_message(p, "%s", why);
    p->status = why[0] ? PDC_DIFFER : PDC_PASS;
done:
    pdv_reader_close(re);
    pdv_reader_close(ra);
}

/* ---- driving ----------------------------------------------------------- */

static void count_pair(pdc_result* res, const pdc_pair* p)
{
    if (p->status == PDC_PASS) res->npass++;
    else if (p->status == PDC_ERROR) res->nerror++;
    else res->ndiffer++;
}

/* What a top-level file is: a PNG by signature, else a video by name. */
static pdc_kind file_kind(const char* path)
{
    static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    unsigned char b[8];
    FILE* f = fopen(path, "rb");
    int png = 0;
    if (f) {
        png = fread(b, 1, 8, f) == 8 && memcmp(b, sig, 8) == 0;
        fclose(f);
    }
    if (png) return PDC_IMAGE;
    return pdc_is_video_name(path) ? PDC_VIDEO : PDC_IMAGE;
}

static const char* base_name(const char* path)
{
    const char* s = strrchr(path, '/');
    return s && s[1] ? s + 1 : path;
}

static int compare_dirs(cmp_ctx* c, pdc_result* res, const char* de, const char* da)
{
    strlist le = { 0 }, la = { 0 };
    int r = walk(de, "", 0, &le, c->err, c->errlen);
    if (r == 0) r = walk(da, "", 0, &la, c->err, c->errlen);
    if (r < 0) goto done;
    qsort(le.v, (size_t)le.n, sizeof(char*), cmp_str);
    qsort(la.v, (size_t)la.n, sizeof(char*), cmp_str);
    int i = 0, j = 0;
    while (r == 0 && (i < le.n || j < la.n)) {
        int d = i >= le.n ? 1 : j >= la.n ? -1 : strcmp(le.v[i], la.v[j]);
        const char* name = d <= 0 ? le.v[i] : la.v[j];
        int video = pdc_is_video_name(name);
        if (!video && !pdc_is_png_name(name)) {
            char** v = realloc(res->ignored, sizeof(char*) * (size_t)(res->nignored + 1));
            if (!v || !(v[res->nignored] = strdup(name))) {
                if (v) res->ignored = v;
                r = fatal(c, -ENOMEM, "out of memory");
                break;
            }
            res->ignored = v;
            res->nignored++;
        } else {
            char* pe = path_join(de, name);
            char* pa = path_join(da, name);
            pdc_pair* p = pe && pa ? result_add(res, name, pe, pa, video ? PDC_VIDEO : PDC_IMAGE) : NULL;
            free(pe);
            free(pa);
            if (!p) {
                r = fatal(c, -ENOMEM, "out of memory");
                break;
            }
            c->index = res->npair - 1;
            if (d < 0) {
                p->status = PDC_MISSING;
                pair_message(p, "missing in ACTUAL (%s)", da);
            } else if (d > 0) {
                p->status = PDC_EXTRA;
                pair_message(p, "not in EXPECTED (%s): a new file without a reference", de);
            } else if (video) {
                compare_video_pair(c, p, 0);
            } else {
                compare_image_pair(c, p, 0);
            }
            // Show the one side there is, so a reviewer can adopt or reject it.
            if (c->s->report_dir && !c->fatal && !video && (d != 0)) {
                pdc_shot* sh = add_shot(p, -1);
                if (!sh) r = fatal(c, -ENOMEM, "out of memory");
                else if (d < 0) report_image(c, p, -1, "expected", p->expected, NULL, &sh->expected);
                else report_image(c, p, -1, "actual", p->actual, NULL, &sh->actual);
            }
            count_pair(res, p);
            if (c->fatal) r = c->fatal;
        }
        if (d <= 0) i++;
        if (d >= 0) j++;
    }
done:
    strlist_free(&le);
    strlist_free(&la);
    return r;
}

int pdc_compare(const char* expected, const char* actual, const pdc_settings* s,
                pdc_result* res, char* err, size_t errlen)
{
    char dummy[8];
    if (!err) {
        err = dummy;
        errlen = sizeof dummy;
    }
    err[0] = 0;
    memset(res, 0, sizeof *res);
    cmp_ctx c = { s, 0, err, errlen, 0 };
    res->expected = strdup(expected);
    res->actual = strdup(actual);
    if (!res->expected || !res->actual) return fatal(&c, -ENOMEM, "out of memory");
    struct stat se, sa;
    if (stat(expected, &se) != 0) {
        int e = errno;
        snprintf(err, errlen, "EXPECTED %s: %s", expected, strerror(e));
        return -e;
    }
    if (stat(actual, &sa) != 0) {
        int e = errno;
        snprintf(err, errlen, "ACTUAL %s: %s", actual, strerror(e));
        return -e;
    }
    int dir_e = S_ISDIR(se.st_mode), dir_a = S_ISDIR(sa.st_mode);
    if (dir_e != dir_a) {
        snprintf(err, errlen, "%s is a %s but %s is a %s: compare two files or two directories",
                 expected, dir_e ? "directory" : "file", actual, dir_a ? "directory" : "file");
        return -EINVAL;
    }
    if (s->report_dir) {
        char* img = path_join(s->report_dir, "img");
        int r = img ? pdr_mkdirs(img) : -ENOMEM;
        free(img);
        if (r < 0) {
            snprintf(err, errlen, "--report %s: cannot create: %s", s->report_dir, strerror(-r));
            return r;
        }
    }
    int r = 0;
    if (dir_e) {
        res->directories = 1;
        r = compare_dirs(&c, res, expected, actual);
    } else {
        pdc_kind ke = file_kind(expected), ka = file_kind(actual);
        if (ke != ka) {
            snprintf(err, errlen, "%s is %s but %s is %s", expected,
                     ke == PDC_VIDEO ? "a video" : "not a video", actual,
                     ka == PDC_VIDEO ? "a video" : "not a video");
            return -EINVAL;
        }
        pdc_pair* p = result_add(res, base_name(actual), expected, actual, ke);
        if (!p) return fatal(&c, -ENOMEM, "out of memory");
        if (ke == PDC_VIDEO) compare_video_pair(&c, p, 1);
        else compare_image_pair(&c, p, 1);
        count_pair(res, p);
        r = c.fatal;
    }
    if (r < 0) return r;
    if (s->report_dir) r = pdc_write_report(res, s, err, errlen);
    return r;
}
