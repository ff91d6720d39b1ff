/* compare.c — the driver: paths to pairs, images and pages to verdicts,
 * the result's bookkeeping, report images.  Metrics are in
 * compare_metrics.c, videos in compare_video.c, the walk in compare_walk.c,
 * rules per file in compare_manifest.c, hashes and baselines in
 * compare_hash.c, the HTML / JSON / JUnit outputs in compare_report.c and
 * compare_junit.c. */
#include "compare.h"
#include "afile.h"
#include "compare_metrics.h"
#include "compare_priv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

void pdc_default_settings(pdc_settings* s)
{
    memset(s, 0, sizeof *s);
    s->tolerance = 0;
    s->threshold = 0;
    s->max_pixels = -1;
    s->max_pixels_pct = -1;
    s->dpi = 96;
    s->max_image_pixels = PDR_PNG_MAX_PIXELS;
    // 2^32 pixels: 8700 frames of 700 x 700, a minute of decoding.
    s->max_video_pixels = 4294967296.0;
    s->report_frames = 3;
    s->threads = 0;
}

const char* pdc_status_name(pdc_status st)
{
    switch (st) {
    case PDC_PASS:    return "pass";
    case PDC_DIFFER:  return "differ";
    case PDC_MISSING: return "missing";
    case PDC_NEW:     return "new";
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

int pdc_is_vector_name(const char* name)
{
    return ends_with_ci(name, ".svg") || ends_with_ci(name, ".pdf");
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
    pdc_metrics_empty(&p->m, 0, 0);
    p->name = strdup(name);
    p->expected = strdup(e ? e : "");
    p->actual = strdup(a ? a : "");
    res->npair++;
    if (!p->name || !p->expected || !p->actual) return NULL;
    return p;
}

void pdc_pair_message(pdc_pair* p, const char* fmt, ...)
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
    free(p->reason);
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
    int fail = 0;
    for (int i = 0; i < res->npair; i++) {
        const pdc_pair* p = &res->pair[i];
        if (p->status == PDC_ERROR) return 2;
        if (p->updated) continue;
        if (p->status == PDC_DIFFER || p->status == PDC_MISSING
            || (p->status == PDC_NEW && res->strict))
            fail = 1;
    }
    return fail;
}

static void count_pair(pdc_result* res, const pdc_pair* p)
{
    switch (p->status) {
    case PDC_PASS:    res->npass++; break;
    case PDC_DIFFER:  res->ndiffer++; break;
    case PDC_MISSING: res->nmissing++; break;
    case PDC_NEW:     res->nnew++; break;
    case PDC_ERROR:   res->nerror++; break;
    }
}

static int add_ignored(pdc_result* res, const char* name)
{
    char** v = realloc(res->ignored, sizeof(char*) * (size_t)(res->nignored + 1));
    if (!v) return -ENOMEM;
    res->ignored = v;
    if (!(v[res->nignored] = strdup(name))) return -ENOMEM;
    res->nignored++;
    return 0;
}

/* The pair's rules: the command line's, or its manifest line's. */
static int pair_rules(pdc_ctx* c, pdc_pair* p, const char* file_name)
{
    c->eff = *c->s;
    const pdc_rule* r = pdc_manifest_match(&c->manifest, file_name);
    if (r) {
        pdc_manifest_apply(r, &c->eff);
        p->rule_line = r->line;
        if (r->reason && !(p->reason = strdup(r->reason))) return -ENOMEM;
    }
    p->tolerance = c->eff.tolerance;
    p->max_pixels = c->eff.max_pixels;
    p->max_pixels_pct = c->eff.max_pixels_pct;
    p->threshold = c->eff.threshold;
    return 0;
}

/* ---- report images ----------------------------------------------------- */

int pdc_fatal(pdc_ctx* c, int code, const char* msg)
{
    if (!c->fatal) snprintf(c->err, c->errlen, "%s", msg);
    c->fatal = code < 0 ? code : -EIO;
    return c->fatal;
}

static char* shot_name(const pdc_ctx* c, const pdc_pair* p, int frame, const char* which)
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

pdc_shot* pdc_add_shot(pdc_pair* p, int frame)
{
    pdc_shot* v = realloc(p->shot, sizeof *v * (size_t)(p->nshot + 1));
    if (!v) return NULL;
    p->shot = v;
    pdc_shot* sh = &v[p->nshot++];
    memset(sh, 0, sizeof *sh);
    sh->frame = frame;
    return sh;
}

static int write_png8(const char* path, const pdr_image* img, char* msg, size_t len)
{
    pdr_image v;
    int own;
    int r = pdc_image_to8(img, &v, &own);
    if (r < 0) {
        snprintf(msg, len, "out of memory");
        return r;
    }
    r = pdr_png_write(path, v.data, v.width, v.height, v.stride, 1, msg, len);
    if (own) pdr_image_free(&v);
    return r;
}

int pdc_report_image(pdc_ctx* c, pdc_pair* p, int frame, const char* which,
                     const char* src_path, const pdr_image* img, char** rel)
{
    char msg[512];
    *rel = shot_name(c, p, frame, which);
    char* full = *rel ? pdc_path_join(c->s->report_dir, *rel) : NULL;
    if (!full) return pdc_fatal(c, -ENOMEM, "out of memory");
    int r = src_path ? pdc_copy_file(src_path, full, msg, sizeof msg)
                     : write_png8(full, img, msg, sizeof msg);
    free(full);
    if (r < 0) return pdc_fatal(c, r, msg);
    return 0;
}

int pdc_write_diff(pdc_ctx* c, const char* path, const pdr_image* e, const pdr_image* a)
{
    pdr_image d, e8, a8;
    int own_e = 0, own_a = 0;
    char msg[512];
    int r = pdc_image_to8(e, &e8, &own_e);
    if (r == 0) r = pdc_image_to8(a, &a8, &own_a);
    if (r == 0) r = pdc_diff_image(&e8, &a8, c->eff.threshold, &d);
    if (own_e) pdr_image_free(&e8);
    if (own_a) pdr_image_free(&a8);
    if (r < 0) return pdc_fatal(c, r, "out of memory");
    // Level 1 + Sub: a third of the default's time; a diff is not kept for long.
    r = pdr_png_write(path, d.data, d.width, d.height, d.stride, 1, msg, sizeof msg);
    pdr_image_free(&d);
    if (r < 0) return pdc_fatal(c, r, msg);
    return 0;
}

int pdc_report_diff(pdc_ctx* c, pdc_pair* p, int frame, const pdr_image* e,
                    const pdr_image* a, char** rel)
{
    *rel = shot_name(c, p, frame, "diff");
    char* full = *rel ? pdc_path_join(c->s->report_dir, *rel) : NULL;
    if (!full) return pdc_fatal(c, -ENOMEM, "out of memory");
    int r = pdc_write_diff(c, full, e, a);
    free(full);
    return r;
}

const pdc_codecs* pdc_ctx_codecs(pdc_ctx* c, pdc_pair* p)
{
    if (!c->codecs) {
        char msg[512] = "";
        c->codecs = pdc_codecs_get(msg, sizeof msg);
        if (!c->codecs) {
            p->status = PDC_ERROR;
            pdc_pair_message(p, "%s: %s", p->name, msg);
            return NULL;
        }
        // Our messages name the file and the cause; libav's lines would repeat them.
        c->codecs->log_quiet(!c->s->verbose);
    }
    return c->codecs;
}

/* ---- loading images ---------------------------------------------------- */

typedef struct load_job {
    const char*    path;      // file to read
    long           max_px;    // pixel budget
    pdr_image      img;       // its pixels
    int            r;         // the reader's result
    char           msg[512];  // and message
} load_job;

static void* load_job_run(void* arg)
{
    load_job* j = arg;
    pdr_png_read_settings rs = { j->max_px, 1 };
    j->r = pdr_png_read_ex(j->path, &rs, &j->img, j->msg, sizeof j->msg);
    return NULL;
}

/* Decoding dominates an image comparison: the two files are read at once. */
static void read_png_pair(load_job* je, load_job* ja)
{
    pthread_t t;
    int threaded = pthread_create(&t, NULL, load_job_run, je) == 0;
    if (!threaded) load_job_run(je);
    load_job_run(ja);
    if (threaded) pthread_join(t, NULL);
}

/* Header checks before any decoding: readable, within the budget. */
static int probe_png(const char* path, long max_px, pdr_png_header* h, char* msg, size_t len)
{
    int r = pdr_png_probe(path, h, msg, len);
    if (r < 0) return r;
    if (h->width <= 0 || h->height <= 0) {
        snprintf(msg, len, "%s: corrupt PNG: size %ldx%ld", path, h->width, h->height);
        return -EINVAL;
    }
    if ((double)h->width * (double)h->height > (double)max_px) {
        snprintf(msg, len, "%s: %ldx%ld pixels is more than the limit of %ld pixels (--max-image-pixels)",
                 path, h->width, h->height, max_px);
        return -EFBIG;
    }
    return 0;
}

/* ---- one pair of images (PNG files or vector pages) -------------------- */

/* Compares decoded e and a (either may be NULL: missing side), writes the
 * diff / report images, hashes ACTUAL. */
static void judge_images(pdc_ctx* c, pdc_pair* p, const pdr_image* e, const pdr_image* a,
                         int single, int copy_files)
{
    const pdc_settings* s = &c->eff;
    if (a && (c->lib || c->out_lib)) {
        pdc_image_hash(a, p->hash);
        if (c->out_lib && pdc_hashlib_set(c->out_lib, p->name, p->hash) < 0) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            return;
        }
    }
    if (c->lib && a) {
        const char* want = pdc_hashlib_get(c->lib, p->name);
        p->hash_state = !want ? 3 : strcmp(want, p->hash) == 0 ? 1 : 2;
        if (p->hash_state == 1) {
            p->status = PDC_PASS;
            return;
        }
        if (!e) {
            p->status = p->hash_state == 3 ? PDC_NEW : PDC_DIFFER;
            if (p->hash_state == 3) pdc_pair_message(p, "not in the hash library %s", c->s->hashes);
            else pdc_pair_message(p, "hash %.12s… differs from the library's %.12s…, and there is "
                                  "no baseline image", p->hash, want);
            return;
        }
    }
    if (!e || !a) return;
    if (e->width != a->width || e->height != a->height) {
        p->status = PDC_DIFFER;
        pdc_pair_message(p, "size differs: expected %dx%d, actual %dx%d", e->width, e->height,
                         a->width, a->height);
        p->m.width = e->width;
        p->m.height = e->height;
        goto report;
    }
    const pdr_image* mask = c->mask.data ? &c->mask : NULL;
    int r = pdc_measure(e, a, s, mask, &p->m);
    if (r == -EDOM) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "--mask %s is %dx%d, the images %dx%d", c->s->mask_path,
                         c->mask.width, c->mask.height, e->width, e->height);
        return;
    }
    if (r < 0) {
        pdc_fatal(c, r, "out of memory");
        return;
    }
    p->has_metrics = 1;
    p->status = pdc_metrics_pass(&p->m, s, p->message, sizeof p->message) ? PDC_PASS : PDC_DIFFER;
    if (p->hash_state == 2 || p->hash_state == 3) {
        char m2[sizeof p->message + 64];
        snprintf(m2, sizeof m2, "%s%s%.400s", p->hash_state == 2 ? "hash differs from the library"
                                                             : "not in the hash library",
                 p->message[0] ? "; " : ", the baseline image matches", p->message);
        m2[sizeof p->message - 1] = 0;
        memcpy(p->message, m2, sizeof p->message);
    }
    if (single && c->s->diff_path && pdc_write_diff(c, c->s->diff_path, e, a) < 0) return;
report:
    if (c->s->report_dir && p->status != PDC_PASS) {
        pdc_shot* sh = pdc_add_shot(p, -1);
        if (!sh) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            return;
        }
        // PNG files are copied byte for byte; pages are their rasterization.
        if (pdc_report_image(c, p, -1, "expected", copy_files ? p->expected : NULL, e,
                             &sh->expected) < 0
            || pdc_report_image(c, p, -1, "actual", copy_files ? p->actual : NULL, a,
                                &sh->actual) < 0)
            return;
        if (p->has_metrics && p->status != PDC_PASS) pdc_report_diff(c, p, -1, e, a, &sh->diff);
    }
}

static void compare_png_pair(pdc_ctx* c, pdc_pair* p, int have_e, int have_a, int single)
{
    long max_px = c->s->max_image_pixels;
    load_job je = { .path = p->expected, .max_px = max_px }, ja = { .path = p->actual, .max_px = max_px };
    pdr_png_header he, ha;
    char msg[512];
    // Both headers first: a broken or huge file, or a size mismatch, costs no decoding.
    if ((have_e && probe_png(p->expected, max_px, &he, msg, sizeof msg) < 0)
        || (have_a && probe_png(p->actual, max_px, &ha, msg, sizeof msg) < 0)) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", msg);
        return;
    }
    int need_a = have_a && (!have_e ? (c->lib || c->out_lib) : 1);
    if (have_e && have_a && !c->lib && !c->out_lib && (he.width != ha.width || he.height != ha.height)) {
        p->status = PDC_DIFFER;
        pdc_pair_message(p, "size differs: expected %ldx%ld, actual %ldx%ld", he.width, he.height,
                         ha.width, ha.height);
        p->m.width = (int)he.width;
        p->m.height = (int)he.height;
        if (c->s->report_dir) {
            pdc_shot* sh = pdc_add_shot(p, -1);
            if (!sh) pdc_fatal(c, -ENOMEM, "out of memory");
            else if (pdc_report_image(c, p, -1, "expected", p->expected, NULL, &sh->expected) == 0)
                pdc_report_image(c, p, -1, "actual", p->actual, NULL, &sh->actual);
        }
        return;
    }
    if (have_e && need_a) read_png_pair(&je, &ja);
    else if (need_a) load_job_run(&ja);
    if ((have_e && need_a && je.r < 0) || (need_a && ja.r < 0)) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", have_e && je.r < 0 ? je.msg : ja.msg);
    } else if (need_a) {
        // With a hash match the expected file is not needed, but both were read at once.
        judge_images(c, p, have_e ? &je.img : NULL, &ja.img, single, 1);
    }
    pdr_image_free(&je.img);
    pdr_image_free(&ja.img);
}

/* ---- vector files: one pair per page ---------------------------------- */

static void vector_fail(pdc_pair* p, const char* msg)
{
    p->status = PDC_ERROR;
    pdc_pair_message(p, "%s", msg);
}

static int compare_vector_files(pdc_ctx* c, pdc_result* res, const char* name, const char* pe,
                                const char* pa, int single)
{
    pdc_vector* ve = NULL;
    pdc_vector* va = NULL;
    int ne = 0, na = 0, r = 0;
    char msg[512] = "";
    pdc_pair* p = result_add(res, name, pe, pa, PDC_VECTOR);
    if (!p) return pdc_fatal(c, -ENOMEM, "out of memory");
    c->index = res->npair - 1;
    const pdc_codecs* cd = pdc_ctx_codecs(c, p);
    if (!cd) goto single_pair;
    if (cd->vector_open(pe, &ve, &ne, msg, sizeof msg) < 0
        || cd->vector_open(pa, &va, &na, msg, sizeof msg) < 0) {
        vector_fail(p, msg);
        goto single_pair;
    }
    int npage = ne > na ? ne : na;
    int pdf = ends_with_ci(name, ".pdf");
    for (int k = 0; k < npage && r == 0; k++) {
        if (k > 0 || pdf) {
            if (k > 0) {
                p = result_add(res, name, pe, pa, PDC_VECTOR);
                if (!p) return pdc_fatal(c, -ENOMEM, "out of memory");
                c->index = res->npair - 1;
            }
            char nm[64];
            snprintf(nm, sizeof nm, "#page=%d", k + 1);
            char* full = malloc(strlen(name) + sizeof nm);
            if (!full) return pdc_fatal(c, -ENOMEM, "out of memory");
            strcpy(full, name);
            strcat(full, nm);
            free(p->name);
            p->name = full;
        }
        p->page = pdf ? k + 1 : 0;
        if (pair_rules(c, p, name) < 0) return pdc_fatal(c, -ENOMEM, "out of memory");
        if (k >= na) {
            p->status = PDC_MISSING;
            pdc_pair_message(p, "page %d missing in ACTUAL (%d pages, expected %d)", k + 1, na, ne);
        } else if (k >= ne) {
            p->status = PDC_NEW;
            pdc_pair_message(p, "page %d not in EXPECTED (%d pages, actual %d)", k + 1, ne, na);
        } else {
            pdr_image ie, ia;
            char m2[512];
            if (cd->vector_page(ve, k, c->s->dpi, c->s->max_image_pixels, &ie, msg, sizeof msg) < 0) {
                vector_fail(p, msg);
            } else if (cd->vector_page(va, k, c->s->dpi, c->s->max_image_pixels, &ia, m2, sizeof m2) < 0) {
                vector_fail(p, m2);
                pdr_image_free(&ie);
            } else {
                judge_images(c, p, &ie, &ia, single, 0);
                pdr_image_free(&ie);
                pdr_image_free(&ia);
            }
        }
        count_pair(res, p);
        r = c->fatal;
    }
    if (npage == 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s: no pages", pe);
        count_pair(res, p);
    }
    cd->vector_close(ve);
    cd->vector_close(va);
    return r;
single_pair:
    if (cd) {
        cd->vector_close(ve);
        cd->vector_close(va);
    }
    count_pair(res, p);
    return c->fatal;
}

/* ---- driving ----------------------------------------------------------- */

/* What a top-level file is: a PNG by signature, else by extension. */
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
    if (pdc_is_video_name(path)) return PDC_VIDEO;
    if (pdc_is_vector_name(path)) return PDC_VECTOR;
    return PDC_IMAGE;
}

static const char* base_name(const char* path)
{
    const char* s = strrchr(path, '/');
    return s && s[1] ? s + 1 : path;
}

static int name_kind(const char* name, pdc_kind* k)
{
    if (pdc_is_video_name(name)) *k = PDC_VIDEO;
    else if (pdc_is_png_name(name)) *k = PDC_IMAGE;
    else if (pdc_is_vector_name(name)) *k = PDC_VECTOR;
    else return 0;
    return 1;
}

/* One relative name: on both sides (d == 0), EXPECTED only (d < 0), ACTUAL only (d > 0). */
static int compare_name(pdc_ctx* c, pdc_result* res, const char* de, const char* da,
                        const char* name, int d)
{
    pdc_kind kind;
    // A hash library holds PNG files only: without EXPECTED the rest is not compared.
    if (!name_kind(name, &kind) || (!de && kind != PDC_IMAGE))
        return add_ignored(res, name) < 0 ? pdc_fatal(c, -ENOMEM, "out of memory") : 0;
    char* pe = de ? pdc_path_join(de, name) : NULL;
    char* pa = pdc_path_join(da, name);
    if ((de && !pe) || !pa) {
        free(pe);
        free(pa);
        return pdc_fatal(c, -ENOMEM, "out of memory");
    }
    int r = 0;
    if (kind == PDC_VECTOR && d == 0) {
        r = compare_vector_files(c, res, name, pe, pa, 0);
        goto done;
    }
    pdc_pair* p = result_add(res, name, pe, pa, kind);
    if (!p || pair_rules(c, p, name) < 0) {
        r = pdc_fatal(c, -ENOMEM, "out of memory");
        goto done;
    }
    c->index = res->npair - 1;
    if (d < 0) {
        p->status = PDC_MISSING;
        pdc_pair_message(p, "missing in ACTUAL (%s)", da);
        if (c->s->report_dir && kind == PDC_IMAGE) {
            pdc_shot* sh = pdc_add_shot(p, -1);
            if (!sh) pdc_fatal(c, -ENOMEM, "out of memory");
            else pdc_report_image(c, p, -1, "expected", p->expected, NULL, &sh->expected);
        }
    } else if (d > 0) {
        p->status = PDC_NEW;
        pdc_pair_message(p, "new: not in EXPECTED (%s)%s", de ? de : "the hash library",
                         res->strict ? "" : "; passes unless --strict");
        if (kind == PDC_IMAGE && (c->lib || c->out_lib)) compare_png_pair(c, p, 0, 1, 0);
        // Show the one side there is, so a reviewer can adopt or reject it.
        if (c->s->report_dir && !c->fatal && kind == PDC_IMAGE && p->nshot == 0) {
            pdc_shot* sh = pdc_add_shot(p, -1);
            if (!sh) pdc_fatal(c, -ENOMEM, "out of memory");
            else pdc_report_image(c, p, -1, "actual", p->actual, NULL, &sh->actual);
        }
    } else if (kind == PDC_VIDEO) {
        pdc_compare_video_pair(c, p, 0);
    } else {
        compare_png_pair(c, p, de != NULL, 1, 0);
    }
    count_pair(res, p);
    r = c->fatal;
done:
    free(pe);
    free(pa);
    return r;
}

/* Skipped in a walk: the manifest and a hash library inside the tree. */
static int is_own_file(const pdc_ctx* c, const char* root, const char* name)
{
    if (strcmp(name, "tolerances") == 0) return 1;
    const char* paths[] = { c->s->hashes, c->s->write_hashes, c->manifest.path };
    for (size_t i = 0; i < sizeof paths / sizeof paths[0]; i++) {
        if (!paths[i]) continue;
        char* full = pdc_path_join(root, name);
        int same = full && strcmp(full, paths[i]) == 0;
        free(full);
        if (same) return 1;
    }
    return 0;
}

static int compare_dirs(pdc_ctx* c, pdc_result* res, const char* de, const char* da)
{
    pdc_strlist le = { 0 }, la = { 0 }, cut = { 0 };
    int r = de ? pdc_walk(de, &le, &cut, c->err, c->errlen) : 0;
    if (r == 0) r = pdc_walk(da, &la, &cut, c->err, c->errlen);
    if (r < 0) goto done;
    // In hash mode without EXPECTED, the library's names play its part.
    if (!de && c->lib && (r = pdc_hashlib_names(c->lib, &le)) < 0) goto done;
    int i = 0, j = 0;
    while (r == 0 && (i < le.n || j < la.n)) {
        int d = i >= le.n ? 1 : j >= la.n ? -1 : strcmp(le.v[i], la.v[j]);
        const char* name = d <= 0 ? le.v[i] : la.v[j];
        if (!is_own_file(c, d <= 0 && de ? de : da, name)) {
            if (!de && d < 0) {
                pdc_kind kind;
                pdc_pair* p = name_kind(name, &kind) ? result_add(res, name, NULL, NULL, kind) : NULL;
                if (!p) r = pdc_fatal(c, -ENOMEM, "out of memory");
                else {
                    p->status = PDC_MISSING;
                    pdc_pair_message(p, "in the hash library %s, missing in ACTUAL (%s)", c->s->hashes, da);
                    count_pair(res, p);
                }
            } else if (!de && d == 0) {
                r = compare_name(c, res, NULL, da, name, 0);
            } else {
                r = compare_name(c, res, de, da, name, d);
            }
        }
        if (d <= 0) i++;
        if (d >= 0) j++;
    }
    for (int k = 0; r == 0 && k < cut.n; k++)
        if (add_ignored(res, cut.v[k]) < 0) r = pdc_fatal(c, -ENOMEM, "out of memory");
done:
    pdc_strlist_free(&le);
    pdc_strlist_free(&la);
    pdc_strlist_free(&cut);
    return r;
}

static int stat_path(const char* role, const char* path, struct stat* st, char* err, size_t errlen)
{
    if (stat(path, st) == 0) return 0;
    int e = errno;
    snprintf(err, errlen, "%s %s: %s", role, path, strerror(e));
    return -e;
}

/* Everything that can refuse the command line before any output: the
 * manifest, the mask, the hash library, the report directory. */
static int prepare(pdc_ctx* c, const char* expected, int dirs)
{
    const pdc_settings* s = c->s;
    int r;
    if (s->manifest && s->manifest[0]) {
        r = pdc_manifest_load(s->manifest, &c->manifest, c->err, c->errlen);
        if (r == -ENOENT) snprintf(c->err, c->errlen, "--manifest %s: %s", s->manifest, strerror(ENOENT));
        if (r < 0) return r;
    } else if (!s->manifest && dirs && expected) {
        char* path = pdc_path_join(expected, "tolerances");
        if (!path) return -ENOMEM;
        r = pdc_manifest_load(path, &c->manifest, c->err, c->errlen);
        free(path);
        if (r < 0 && r != -ENOENT) return r;
    }
    if (s->mask_path) {
        pdr_png_read_settings rs = { s->max_image_pixels, 1 };
        char msg[512];
        r = pdr_png_read_ex(s->mask_path, &rs, &c->mask, msg, sizeof msg);
        if (r < 0) {
            snprintf(c->err, c->errlen, "--mask %s", msg);
            return r;
        }
    }
    if (s->hashes && (r = pdc_hashlib_read(s->hashes, &c->lib, c->err, c->errlen)) < 0) return r;
    if (s->write_hashes && !(c->out_lib = pdc_hashlib_new())) return -ENOMEM;
    if (s->report_dir) {
        char* img = pdc_path_join(s->report_dir, "img");
        r = img ? pdr_mkdirs(img) : -ENOMEM;
        free(img);
        if (r < 0) {
            snprintf(c->err, c->errlen, "--report %s: cannot create: %s", s->report_dir, strerror(-r));
            return r;
        }
    }
    return 0;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int run_compare(pdc_ctx* c, const char* expected, const char* actual, pdc_result* res)
{
    const pdc_settings* s = c->s;
    struct stat se, sa;
    int r;
    if (expected && (r = stat_path("EXPECTED", expected, &se, c->err, c->errlen)) < 0) return r;
    if ((r = stat_path("ACTUAL", actual, &sa, c->err, c->errlen)) < 0) return r;
    int dir_a = S_ISDIR(sa.st_mode);
    int dir_e = expected ? S_ISDIR(se.st_mode) : dir_a;
    if (dir_e != dir_a) {
        snprintf(c->err, c->errlen, "%s is a %s but %s is a %s: compare two files or two directories",
                 expected, dir_e ? "directory" : "file", actual, dir_a ? "directory" : "file");
        return -EINVAL;
    }
    if ((r = prepare(c, expected, dir_e)) < 0) return r;
    if (dir_e) {
        res->directories = 1;
        r = compare_dirs(c, res, expected, actual);
    } else {
        pdc_kind ka = file_kind(actual);
        pdc_kind ke = expected ? file_kind(expected) : ka;
        if (ke != ka) {
            static const char* const what[] = { "an image", "a video", "an SVG/PDF file" };
            snprintf(c->err, c->errlen, "%s is %s but %s is %s", expected, what[ke], actual, what[ka]);
            return -EINVAL;
        }
        const char* name = base_name(actual);
        if (!expected && ke != PDC_IMAGE) {
            snprintf(c->err, c->errlen, "%s: a hash library holds PNG files only; give EXPECTED", actual);
            return -EINVAL;
        }
        if (ke == PDC_VECTOR) return compare_vector_files(c, res, name, expected, actual, 1);
        pdc_pair* p = result_add(res, name, expected, actual, ke);
        if (!p || pair_rules(c, p, name) < 0) return pdc_fatal(c, -ENOMEM, "out of memory");
        if (ke == PDC_VIDEO) pdc_compare_video_pair(c, p, 1);
        else compare_png_pair(c, p, expected != NULL, 1, 1);
        count_pair(res, p);
        r = c->fatal;
    }
    (void)s;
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
    double t0 = now_s();
    pdc_ctx c;
    memset(&c, 0, sizeof c);
    c.s = s;
    c.eff = *s;
    c.err = err;
    c.errlen = errlen;
    res->strict = s->strict;
    res->expected = expected ? strdup(expected) : NULL;
    res->actual = strdup(actual);
    int r;
    if ((expected && !res->expected) || !res->actual) {
        r = pdc_fatal(&c, -ENOMEM, "out of memory");
        goto done;
    }
    r = run_compare(&c, expected, actual, res);
    if (r == -ENOMEM && !err[0]) snprintf(err, errlen, "out of memory");
    if (r == 0 && (s->update || s->generate_dir)) r = pdc_update_baselines(&c, res);
    res->seconds = now_s() - t0;
    if (r == 0 && s->write_hashes) r = pdc_hashlib_write(c.out_lib, s->write_hashes, err, errlen);
    if (r == 0 && s->report_dir) r = pdc_write_report(res, s, err, errlen);
    if (r == 0 && s->junit_path) r = pdc_write_junit(res, s, s->junit_path, err, errlen);
done:
    pdc_manifest_free(&c.manifest);
    pdr_image_free(&c.mask);
    pdc_hashlib_free(c.lib);
    pdc_hashlib_free(c.out_lib);
    return r;
}

/* ---- UTF-8 ---------------------------------------------------------------- */

/* Length of the valid UTF-8 sequence at s, or 0. */
static int utf8_len(const unsigned char* s)
{
    unsigned c = s[0];
    if (c < 0x80) return 1;
    int n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (!n) return 0;
    for (int i = 1; i < n; i++)
        if ((s[i] & 0xc0) != 0x80) return 0;
    // Overlong forms, surrogates and code points past U+10FFFF.
    if (n == 3 && c == 0xe0 && s[1] < 0xa0) return 0;
    if (n == 3 && c == 0xed && s[1] >= 0xa0) return 0;
    if (n == 4 && c == 0xf0 && s[1] < 0x90) return 0;
    if (n == 4 && c == 0xf4 && s[1] >= 0x90) return 0;
    return n;
}

char* pdc_utf8_clean(const char* s)
{
    if (!s) return NULL;
    size_t n = strlen(s);
    char* out = malloc(3 * n + 1);
    if (!out) return NULL;
    size_t k = 0;
    const unsigned char* p = (const unsigned char*)s;
    while (*p) {
        int len = utf8_len(p);
        if (len) {
            memcpy(out + k, p, (size_t)len);
            k += (size_t)len;
            p += len;
        } else {
            memcpy(out + k, "\xef\xbf\xbd", 3);  // U+FFFD
            k += 3;
            p++;
        }
    }
    out[k] = 0;
    return out;
}
