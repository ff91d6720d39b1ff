/* compare_result.c — the result's bookkeeping (pairs, counts, exit code,
 * rules per pair), report images, and UTF-8 cleaning for the outputs. */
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

/* ---- result building --------------------------------------------------- */

pdc_pair* pdc_result_add(pdc_result* res, const char* name, const char* e, const char* a,
                            pdc_kind kind)
{
    pdc_pair* v = realloc(res->pair, sizeof *v * (size_t)(res->npair + 1));
    if (!v) return NULL;
    res->pair = v;
    pdc_pair* p = &v[res->npair];
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->worst_frame = -1;
    p->ssim_min = 1;
    p->ssim_min_frame = -1;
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
    free(p->alignment);
    free(p->event);
    free(p->q_ssim);
    free(p->q_psnr);
    for (int i = 0; i < p->nshot; i++) {
        free(p->shot[i].expected);
        free(p->shot[i].actual);
        free(p->shot[i].diff);
    }
    free(p->shot);
    pdc_data_result_free(p->data);
    free(p->data);
}

void pdc_result_free(pdc_result* res)
{
    for (int i = 0; i < res->npair; i++) pair_free(&res->pair[i]);
    free(res->pair);
    for (int i = 0; i < res->nignored; i++) free(res->ignored[i]);
    free(res->ignored);
    free(res->expected);
    free(res->actual);
    pdc_env_result_free(res);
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

void pdc_count_pair(pdc_result* res, const pdc_pair* p)
{
    switch (p->status) {
    case PDC_PASS:    res->npass++; break;
    case PDC_DIFFER:  res->ndiffer++; break;
    case PDC_MISSING: res->nmissing++; break;
    case PDC_NEW:     res->nnew++; break;
    case PDC_ERROR:   res->nerror++; break;
    }
}

int pdc_add_ignored(pdc_result* res, const char* name)
{
    char** v = realloc(res->ignored, sizeof(char*) * (size_t)(res->nignored + 1));
    if (!v) return -ENOMEM;
    res->ignored = v;
    if (!(v[res->nignored] = strdup(name))) return -ENOMEM;
    res->nignored++;
    return 0;
}

/* The pair's rules: the command line's, or its manifest line's. */
int pdc_pair_rules(pdc_ctx* c, pdc_pair* p, const char* file_name)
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

typedef struct diff_rows {
    const pdr_image* e;          // RGBA8
    const pdr_image* a;
    int              threshold;
} diff_rows;

static void diff_rows_fill(void* ctx, int y, uint8_t* rgba)
{
    const diff_rows* d = ctx;
    pdc_diff_row(d->e->data + (size_t)y * (size_t)d->e->stride,
                 d->a->data + (size_t)y * (size_t)d->a->stride, rgba, d->e->width, d->threshold);
}

int pdc_write_diff(pdc_ctx* c, const char* path, const pdr_image* e, const pdr_image* a)
{
    pdr_image e8, a8;
    int own_e = 0, own_a = 0;
    char msg[512];
    int r = pdc_image_to8(e, &e8, &own_e);
    if (r == 0) r = pdc_image_to8(a, &a8, &own_a);
    if (r == 0 && (e8.width != a8.width || e8.height != a8.height)) r = -EINVAL;
    if (r < 0) {
        if (own_e) pdr_image_free(&e8);
        if (own_a) pdr_image_free(&a8);
        return pdc_fatal(c, r, r == -EINVAL ? "diff image: sizes differ" : "out of memory");
    }
    // Made row by row into the run-length deflater (pdc_diff_image's
    // pixels): no image-sized buffer for the diff or its compressed bytes.
    diff_rows d = { &e8, &a8, c->eff.threshold };
    r = pdr_png_write_rows(path, e8.width, e8.height, diff_rows_fill, &d, msg, sizeof msg);
    if (own_e) pdr_image_free(&e8);
    if (own_a) pdr_image_free(&a8);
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
    if (p->kind == PDC_VECTOR && !c->codecs) {
        // SVG and PDF need only librsvg and poppler: a tenth of the libraries.
        if (!c->vcodecs) {
            char msg[512] = "";
            c->vcodecs = pdc_codecs_get_vector(msg, sizeof msg);
            if (!c->vcodecs) {
                p->status = PDC_ERROR;
                pdc_pair_message(p, "%s: %s", p->name, msg);
                return NULL;
            }
            c->vcodecs->log_quiet(!c->s->verbose);
        }
        return c->vcodecs;
    }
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
