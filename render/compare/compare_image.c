/* compare_image.c — one pair of images: PNG files (headers first, then both
 * decoded at once) or the pages of two SVG / PDF files, measured, judged,
 * hashed, and shown in the report. */
#include "compare/compare.h"
#include "io/afile.h"
#include "compare/compare_metrics.h"
#include "compare/compare_priv.h"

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

/* ---- loading images ---------------------------------------------------- */

typedef struct load_job {
    const char*    path;      // file to read
    long           max_px;    // pixel budget
    int            ignore_trns; // matplotlib's reading: tRNS ignored (--png-trns matplotlib)
    pdr_image      img;       // its pixels
    int            r;         // the reader's result
    char           msg[512];  // and message
    char           warning[256]; // a defect read past ("" if none)
} load_job;

static void* load_job_run(void* arg)
{
    load_job* j = arg;
    pdr_png_read_settings rs = { .max_pixels = j->max_px, .keep16 = 1, .ignore_trns = j->ignore_trns,
                                   .warning = j->warning, .warning_len = sizeof j->warning };
    j->r = pdr_png_read_ex(j->path, &rs, &j->img, j->msg, sizeof j->msg);
    return NULL;
}

static void read_png_pair(load_job* je, load_job* ja);

/* ---- -j N: PNG pairs of a directory decoded ahead ---------------------- */

/* One pair to decode ahead of the walk. */
typedef struct pf_job {
    char*    pe;      // EXPECTED's path (owned)
    char*    pa;      // ACTUAL's path (owned)
    load_job je, ja;  // the decoded files, when state is 2
    int      state;   // 0 waiting, 1 being decoded, 2 done
} pf_job;

struct pdc_prefetch {
    pthread_mutex_t mu;
    pthread_cond_t  cv;        // a job finished, the consumer moved on, or stop
    pf_job*         job;       // in the walk's order (njob)
    int             njob, cap;
    int             next;      // first job no worker has taken
    int             cursor;    // first job the walk has not consumed
    int             window;    // jobs decoded ahead of the cursor, at most
    int             stop;
    pthread_t*      th;        // workers (nth)
    int             nth;
};

static void* prefetch_worker(void* arg)
{
    pdc_prefetch* f = arg;
    pthread_mutex_lock(&f->mu);
    for (;;) {
        // Jobs the walk passed or decoded itself are not for the workers.
        while (f->next < f->njob && (f->next < f->cursor || f->job[f->next].state != 0)) f->next++;
        if (f->stop || f->next >= f->njob) break;
        if (f->next >= f->cursor + f->window) {
            pthread_cond_wait(&f->cv, &f->mu);
            continue;
        }
        pf_job* j = &f->job[f->next++];
        j->state = 1;
        pthread_mutex_unlock(&f->mu);
        load_job_run(&j->je);
        load_job_run(&j->ja);
        pthread_mutex_lock(&f->mu);
        j->state = 2;
        pthread_cond_broadcast(&f->cv);
    }
    pthread_mutex_unlock(&f->mu);
    return NULL;
}

int pdc_prefetch_add(pdc_prefetch** fp, const char* pe, const char* pa, long max_px, int ignore_trns)
{
    if (!*fp) {
        *fp = calloc(1, sizeof **fp);
        if (!*fp) return -ENOMEM;
    }
    pdc_prefetch* f = *fp;
    if (f->njob == f->cap) {
        int cap = f->cap ? 2 * f->cap : 64;
        pf_job* v = realloc(f->job, sizeof *v * (size_t)cap);
        if (!v) return -ENOMEM;
        f->job = v;
        f->cap = cap;
    }
    pf_job* j = &f->job[f->njob];
    memset(j, 0, sizeof *j);
    j->pe = strdup(pe);
    j->pa = strdup(pa);
    if (!j->pe || !j->pa) {
        free(j->pe);
        free(j->pa);
        return -ENOMEM;
    }
    j->je.path = j->pe;
    j->je.max_px = max_px;
    j->ja.path = j->pa;
    j->ja.max_px = max_px;
    j->je.ignore_trns = j->ja.ignore_trns = ignore_trns;
    f->njob++;
    return 0;
}

int pdc_prefetch_start(pdc_prefetch* f, int threads)
{
    if (!f || threads < 1) return 0;
    pthread_mutex_init(&f->mu, NULL);
    pthread_cond_init(&f->cv, NULL);
    f->window = 2 * threads;   // two pairs a thread: memory for 4N images, not the tree
    f->th = calloc((size_t)threads, sizeof *f->th);
    if (!f->th) return -ENOMEM;
    for (int i = 0; i < threads; i++) {
        if (pthread_create(&f->th[i], NULL, prefetch_worker, f) != 0) break;
        f->nth++;
    }
    return 0;
}

void pdc_prefetch_free(pdc_prefetch* f)
{
    if (!f) return;
    if (f->th) {
        pthread_mutex_lock(&f->mu);
        f->stop = 1;
        pthread_cond_broadcast(&f->cv);
        pthread_mutex_unlock(&f->mu);
        for (int i = 0; i < f->nth; i++) pthread_join(f->th[i], NULL);
        pthread_mutex_destroy(&f->mu);
        pthread_cond_destroy(&f->cv);
    }
    for (int i = 0; i < f->njob; i++) {
        pdr_image_free(&f->job[i].je.img);
        pdr_image_free(&f->job[i].ja.img);
        free(f->job[i].pe);
        free(f->job[i].pa);
    }
    free(f->job);
    free(f->th);
    free(f);
}

/* The decoded pair (pe, pa) if it is queued: 1 with je, ja moved out (the
 * reader's own results, so the verdict is -j 1's), else 0.  Jobs before it
 * that the walk did not need (a size mismatch, a hash match) are dropped. */
static int prefetch_take(pdc_prefetch* f, const char* pe, const char* pa, load_job* je, load_job* ja)
{
    if (!f || !f->nth) return 0;
    pthread_mutex_lock(&f->mu);
    int k = f->cursor;
    while (k < f->njob && (strcmp(f->job[k].pe, pe) != 0 || strcmp(f->job[k].pa, pa) != 0)) k++;
    // A manifest line that reads tRNS otherwise than the command line: decoded here.
    if (k < f->njob && f->job[k].je.ignore_trns != je->ignore_trns) k = f->njob;
    if (k == f->njob) {
        pthread_mutex_unlock(&f->mu);
        return 0;
    }
    for (int i = f->cursor; i < k; i++) {
        // Skipped: its images are freed once decoded (by pdc_prefetch_free if still running).
        if (f->job[i].state == 2) {
            pdr_image_free(&f->job[i].je.img);
            pdr_image_free(&f->job[i].ja.img);
        }
    }
    f->cursor = k + 1;
    pthread_cond_broadcast(&f->cv);
    pf_job* j = &f->job[k];
    if (j->state == 0) {
        // No worker got to it yet: decode it here, as -j 1 does.
        j->state = 1;
        pthread_mutex_unlock(&f->mu);
        read_png_pair(&j->je, &j->ja);
        pthread_mutex_lock(&f->mu);
        j->state = 2;
    }
    while (j->state != 2) pthread_cond_wait(&f->cv, &f->mu);
    *je = j->je;
    *ja = j->ja;
    je->path = pe;
    ja->path = pa;
    memset(&j->je.img, 0, sizeof j->je.img);
    memset(&j->ja.img, 0, sizeof j->ja.img);
    pthread_mutex_unlock(&f->mu);
    return 1;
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

void pdc_compare_png_pair(pdc_ctx* c, pdc_pair* p, int have_e, int have_a, int single)
{
    long max_px = c->s->max_image_pixels;
    int tp = c->eff.png_trns == PDC_TRNS_MATPLOTLIB;
    load_job je = { .path = p->expected, .max_px = max_px, .ignore_trns = tp },
             ja = { .path = p->actual, .max_px = max_px, .ignore_trns = tp };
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
    if (have_e && need_a) {
        // -j N: decoded ahead by a worker, else here, both at once.
        if (!prefetch_take(c->pre, p->expected, p->actual, &je, &ja)) read_png_pair(&je, &ja);
    } else if (need_a) {
        load_job_run(&ja);
    }
    // A file read past a defect still compares; the pair carries the warning.
    snprintf(p->warning, sizeof p->warning, "%s", je.warning[0] ? je.warning : ja.warning);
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

int pdc_compare_vector_files(pdc_ctx* c, pdc_result* res, const char* name, const char* pe,
                                const char* pa, int single)
{
    pdc_vector* ve = NULL;
    pdc_vector* va = NULL;
    int ne = 0, na = 0, r = 0;
    char msg[512] = "";
    pdc_pair* p = pdc_result_add(res, name, pe, pa, PDC_VECTOR);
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
    size_t nl = strlen(name);
    int pdf = nl >= 4 && strcasecmp(name + nl - 4, ".pdf") == 0;
    for (int k = 0; k < npage && r == 0; k++) {
        if (k > 0 || pdf) {
            if (k > 0) {
                p = pdc_result_add(res, name, pe, pa, PDC_VECTOR);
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
        if (pdc_pair_rules(c, p, name) < 0) return pdc_fatal(c, -ENOMEM, "out of memory");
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
        pdc_count_pair(res, p);
        r = c->fatal;
    }
    if (npage == 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s: no pages", pe);
        pdc_count_pair(res, p);
    }
    cd->vector_close(ve);
    cd->vector_close(va);
    return r;
single_pair:
    if (cd) {
        cd->vector_close(ve);
        cd->vector_close(va);
    }
    pdc_count_pair(res, p);
    return c->fatal;
}
