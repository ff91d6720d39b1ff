/* compare.c — the driver: paths to pairs, images and pages to verdicts,
 * the result's bookkeeping, report images.  Metrics are in
 * compare_metrics.c, videos in compare_video.c, the walk in compare_walk.c,
 * rules per file in compare_manifest.c, hashes and baselines in
 * compare_hash.c, the HTML / JSON / JUnit outputs in compare_report.c and
 * compare_junit.c, pairs of images in compare_image.c, the result's
 * bookkeeping in compare_result.c. */
#include "compare/compare.h"
#include "io/afile.h"
#include "compare/compare_metrics.h"
#include "compare/compare_priv.h"
#include "compare/compare_data.h"
#include "compare/compare_env.h"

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
    s->color_threshold = -1;
    s->color_metric = PDC_COLOR_OKLAB;
    memset(s->composite_bg, 255, sizeof s->composite_bg);
    s->png_trns = PDC_TRNS_APPLY;
    s->min_ssim = -1;
    s->max_region = -1;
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
    static const char* const ext[] = { ".mp4", ".mkv", ".webm", ".avi", ".mov", ".gif", ".apng" };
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
    if (png) return pdc_is_apng_file(path) ? PDC_VIDEO : PDC_IMAGE;
    if (pdc_is_video_name(path)) return PDC_VIDEO;
    if (pdc_is_vector_name(path)) return PDC_VECTOR;
    if (pdc_is_data_name(path)) return PDC_DATA;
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
    else if (pdc_is_data_name(name)) *k = PDC_DATA;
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
        return pdc_add_ignored(res, name) < 0 ? pdc_fatal(c, -ENOMEM, "out of memory") : 0;
    char* pe = de ? pdc_path_join(de, name) : NULL;
    char* pa = pdc_path_join(da, name);
    if ((de && !pe) || !pa) {
        free(pe);
        free(pa);
        return pdc_fatal(c, -ENOMEM, "out of memory");
    }
    int r = 0;
    // An animated PNG on either side: both are compared frame by frame.
    if (kind == PDC_IMAGE && de && d == 0 && (pdc_is_apng_file(pe) || pdc_is_apng_file(pa)))
        kind = PDC_VIDEO;
    if (kind == PDC_VECTOR && d == 0) {
        r = pdc_compare_vector_files(c, res, name, pe, pa, 0);
        goto done;
    }
    pdc_pair* p = pdc_result_add(res, name, pe, pa, kind);
    if (!p || pdc_pair_rules(c, p, name) < 0) {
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
        if (kind == PDC_IMAGE && (c->lib || c->out_lib)) pdc_compare_png_pair(c, p, 0, 1, 0);
        // Show the one side there is, so a reviewer can adopt or reject it.
        if (c->s->report_dir && !c->fatal && kind == PDC_IMAGE && p->nshot == 0) {
            pdc_shot* sh = pdc_add_shot(p, -1);
            if (!sh) pdc_fatal(c, -ENOMEM, "out of memory");
            else pdc_report_image(c, p, -1, "actual", p->actual, NULL, &sh->actual);
        }
    } else if (kind == PDC_VIDEO) {
        pdc_compare_video_pair(c, p, 0);
    } else if (kind == PDC_DATA) {
        pdc_compare_data_pair(c, p);
    } else {
        pdc_compare_png_pair(c, p, de != NULL, 1, 0);
    }
    pdc_count_pair(res, p);
    r = c->fatal;
done:
    free(pe);
    free(pa);
    return r;
}

/* Skipped in a walk: the manifest and a hash library inside the tree. */
static int is_own_file(const pdc_ctx* c, const char* root, const char* name)
{
    if (strcmp(name, "tolerances") == 0 || strcmp(name, PDC_ENV_FILE) == 0) return 1;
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
    if (de && c->s->jobs > 1) {
        // -j N: the PNG files on both sides, decoded ahead in this order.
        for (int i = 0, j = 0; r == 0 && i < le.n && j < la.n;) {
            int d = strcmp(le.v[i], la.v[j]);
            if (d == 0 && pdc_is_png_name(le.v[i]) && !is_own_file(c, de, le.v[i])) {
                char* pe = pdc_path_join(de, le.v[i]);
                char* pa = pdc_path_join(da, la.v[j]);
                r = pe && pa ? pdc_prefetch_add(&c->pre, pe, pa, c->s->max_image_pixels,
                                                       c->s->png_trns == PDC_TRNS_MATPLOTLIB) : -ENOMEM;
                free(pe);
                free(pa);
            }
            i += d <= 0;
            j += d >= 0;
        }
        if (r == 0) r = pdc_prefetch_start(c->pre, c->s->jobs);
        if (r < 0) {
            r = pdc_fatal(c, r, "out of memory");
            goto done;
        }
    }
    int i = 0, j = 0;
    while (r == 0 && (i < le.n || j < la.n)) {
        int d = i >= le.n ? 1 : j >= la.n ? -1 : strcmp(le.v[i], la.v[j]);
        const char* name = d <= 0 ? le.v[i] : la.v[j];
        if (!is_own_file(c, d <= 0 && de ? de : da, name)) {
            if (!de && d < 0) {
                pdc_kind kind;
                pdc_pair* p = name_kind(name, &kind) ? pdc_result_add(res, name, NULL, NULL, kind) : NULL;
                if (!p) r = pdc_fatal(c, -ENOMEM, "out of memory");
                else {
                    p->status = PDC_MISSING;
                    pdc_pair_message(p, "in the hash library %s, missing in ACTUAL (%s)", c->s->hashes, da);
                    pdc_count_pair(res, p);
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
        if (pdc_add_ignored(res, cut.v[k]) < 0) r = pdc_fatal(c, -ENOMEM, "out of memory");
done:
    pdc_prefetch_free(c->pre);
    c->pre = NULL;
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
        pdr_png_read_settings rs = { .max_pixels = s->max_image_pixels, .keep16 = 1 };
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
    if ((r = pdc_check_outputs(s, expected, actual, c->err, c->errlen)) < 0) return r;
    if ((r = prepare(c, expected, dir_e)) < 0) return r;
    if (dir_e) {
        res->directories = 1;
        r = compare_dirs(c, res, expected, actual);
    } else {
        pdc_kind ka = file_kind(actual);
        pdc_kind ke = expected ? file_kind(expected) : ka;
        // An APNG beside a still PNG: both frame by frame (the still is one frame);
        // against a hash library an APNG is its first frame, as before.
        if (expected && ke != ka && (ke == PDC_IMAGE || ka == PDC_IMAGE)
            && pdc_is_apng_file(ke == PDC_VIDEO ? expected : actual))
            ke = ka = PDC_VIDEO;
        if (!expected && ka == PDC_VIDEO && pdc_is_apng_file(actual)) ke = ka = PDC_IMAGE;
        if (ke != ka) {
            static const char* const what[] = { "an image", "a video", "an SVG/PDF file",
                                                "a data file (CSV, NPZ, JSON)" };
            snprintf(c->err, c->errlen, "%s is %s but %s is %s", expected, what[ke], actual, what[ka]);
            return -EINVAL;
        }
        const char* name = base_name(actual);
        if (!expected && ke != PDC_IMAGE) {
            snprintf(c->err, c->errlen, "%s: a hash library holds PNG files only; give EXPECTED", actual);
            return -EINVAL;
        }
        if (ke == PDC_VECTOR) return pdc_compare_vector_files(c, res, name, expected, actual, 1);
        pdc_pair* p = pdc_result_add(res, name, expected, actual, ke);
        if (!p || pdc_pair_rules(c, p, name) < 0) return pdc_fatal(c, -ENOMEM, "out of memory");
        if (ke == PDC_VIDEO) pdc_compare_video_pair(c, p, 1);
        else if (ke == PDC_DATA) pdc_compare_data_pair(c, p);
        else pdc_compare_png_pair(c, p, expected != NULL, 1, 1);
        pdc_count_pair(res, p);
        r = c->fatal;
    }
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
    if (r == 0) r = pdc_env_attach(s, res, err, errlen);
    if (r == 0 && (s->update || s->generate_dir)) r = pdc_update_baselines(&c, res);
    if (r == 0 && (s->update || s->generate_dir)) r = pdc_env_store(s, res, err, errlen);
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
