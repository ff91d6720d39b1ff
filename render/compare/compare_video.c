/* compare_video.c — one pair of videos, frame by frame, through the decoder
 * table (compare_codecs.h).  Frames with byte-identical planes are equal
 * without conversion; the others are measured as images.  The report keeps
 * the worst failing frames (highest RMS), at most report_frames of them.
 * Frame size and the decoded pixels in all are bounded by the settings.
 *
 * The first pass compares frame k with frame k and signs every frame
 * (compare_align.h).  When that pass finds a difference or the counts
 * differ, the signatures are aligned; if the alignment is a few edits
 * (a drop, a duplicate, an insert, an offset) the pass's results are
 * dropped and a second pass decodes both again and compares the aligned
 * pairs, each pass bounded by max_video_pixels on its own. */
#include "compare/compare.h"
#include "compare/compare_align.h"
#include "compare/compare_metrics.h"
#include "compare/compare_priv.h"
#include "compare/compare_peers.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int push_fail_frame(pdc_pair* p, int index, int index_a, const pdc_metrics* m)
{
    pdc_frame* v = realloc(p->fail_frame, sizeof *v * (size_t)(p->nfail_frame + 1));
    if (!v) return -ENOMEM;
    p->fail_frame = v;
    v[p->nfail_frame].index = index;
    v[p->nfail_frame].index_a = index_a;
    v[p->nfail_frame].m = *m;
    p->nfail_frame++;
    return 0;
}

/* Wraps the reader's current RGBA frame as an image (no copy). */
static int frame_image(const pdc_codecs* cd, pdv_reader* rd, pdr_image* img)
{
    const uint8_t* px;
    memset(img, 0, sizeof *img);
    int r = cd->video_rgba(rd, &px, &img->stride, &img->width, &img->height);
    img->data = (uint8_t*)px;
    img->depth = 8;
    return r;
}

static double shot_rms(const pdc_pair* p, const pdc_shot* sh)
{
    for (int q = 0; q < p->nfail_frame; q++)
        if (p->fail_frame[q].index == sh->frame) return p->fail_frame[q].m.rms;
    return 0;
}

static void unlink_shot(const pdc_ctx* c, pdc_shot* sh)
{
    char* files[] = { sh->expected, sh->actual, sh->diff };
    for (int i = 0; i < 3; i++) {
        if (!files[i]) continue;
        char* full = pdc_path_join(c->s->report_dir, files[i]);
        if (full) unlink(full);
        free(full);
        free(files[i]);
    }
    memset(sh, 0, sizeof *sh);
}

/* The report's slot for a failing frame with this RMS: a new one while there
 * are fewer than report_frames, else the least bad one if this is worse. */
static pdc_shot* worst_slot(pdc_ctx* c, pdc_pair* p, int k, double rms)
{
    if (p->nshot < c->s->report_frames) return pdc_add_shot(p, k);
    int low = -1;
    double low_rms = INFINITY;
    for (int i = 0; i < p->nshot; i++) {
        double v = shot_rms(p, &p->shot[i]);
        if (v < low_rms) low_rms = v, low = i;
    }
    if (low < 0 || !(rms > low_rms)) return NULL;
    unlink_shot(c, &p->shot[low]);
    p->shot[low].frame = k;
    return &p->shot[low];
}

static int cmp_shot_frame(const void* a, const void* b)
{
    return ((const pdc_shot*)a)->frame - ((const pdc_shot*)b)->frame;
}

/* The SSIM and PSNR of compared pair n (EXPECTED's frame k) into the pair's
 * per-frame lists; the lowest SSIM is named by EXPECTED's frame. */
static int push_quality(pdc_pair* p, int n, int k, double ssim, double psnr)
{
    if (n >= p->nq) {
        double* a = realloc(p->q_ssim, sizeof *a * (size_t)(n + 1));
        if (!a) return -ENOMEM;
        p->q_ssim = a;
        double* b = realloc(p->q_psnr, sizeof *b * (size_t)(n + 1));
        if (!b) return -ENOMEM;
        p->q_psnr = b;
        p->nq = n + 1;
    }
    p->q_ssim[n] = ssim;
    p->q_psnr[n] = psnr;
    if (p->ssim_min_frame < 0 || ssim < p->ssim_min || (isnan(ssim) && !isnan(p->ssim_min))) {
        p->ssim_min = ssim;
        p->ssim_min_frame = k;
    }
    return 0;
}

/* ffmpeg's ssim and psnr filters on the decoded planes, as they see an
 * 8-bit Y'CbCr video: SSIM of the Y plane, PSNR of the MSE over all planes
 * weighted by their sizes (its psnr_avg).  -1 when the frames are not
 * such planes (then the RGBA frames' luma and RGB PSNR stand). */
static int plane_quality(const pdv_planes* e, const pdv_planes* a, const char* fmt_e,
                         const char* fmt_a, double* ssim, double* psnr)
{
    if (strncmp(fmt_e, "yuv", 3) != 0 || strcmp(fmt_e, fmt_a) != 0 || e->nplane < 3
        || e->nplane != a->nplane || e->format != a->format || e->width != a->width
        || e->height != a->height || e->rowbytes[0] != e->width || e->rows[0] != e->height)
        return -1;
    for (int i = 0; i < e->nplane; i++)
        if (e->rowbytes[i] != a->rowbytes[i] || e->rows[i] != a->rows[i]) return -1;
    double sse = 0, n = 0;
    int r0 = e->rows[0], r1 = -1;
    for (int i = 0; i < e->nplane; i++) {
        for (int y = 0; y < e->rows[i]; y++) {
            const uint8_t* pe = e->data[i] + (ptrdiff_t)y * e->linesize[i];
            const uint8_t* pa = a->data[i] + (ptrdiff_t)y * a->linesize[i];
            if (memcmp(pe, pa, (size_t)e->rowbytes[i]) == 0) continue;
            uint64_t row = 0;
            for (int x = 0; x < e->rowbytes[i]; x++) {
                int d = pe[x] - pa[x];
                row += (uint64_t)(d * d);
            }
            sse += (double)row;
            if (i == 0) {
                if (r1 < 0) r0 = y;
                r1 = y;
            }
        }
        n += (double)e->rowbytes[i] * e->rows[i];
    }
    double mse = sse / n;
    *psnr = mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
    *ssim = pdc_ssim_plane(e->data[0], e->linesize[0], a->data[0], a->linesize[0], e->width,
                           e->height, r0, r1);
    return 0;
}

static int too_big(const pdc_settings* s, int w, int h)
{
    return (double)w * (double)h > (double)s->max_image_pixels;
}

/* Signatures of one side's frames; collecting stops past PDC_ALIGN_MAX_FRAMES. */
typedef struct sig_list {
    pdc_sig* v;      // (n)
    int      n;
    int      cap;
    int      over;   // more frames than are aligned: none kept
} sig_list;

static int sig_push(sig_list* l, const pdc_sig* s)
{
    if (l->over) return 0;
    if (l->n >= PDC_ALIGN_MAX_FRAMES) {
        l->over = 1;
        return 0;
    }
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        pdc_sig* v = realloc(l->v, sizeof *v * (size_t)cap);
        if (!v) return -ENOMEM;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n++] = *s;
    return 0;
}

/* The signature of the reader's current frame: the hash of its planes
 * (format, size and colour tags too) when they are byte-comparable -- 2.7
 * times fewer bytes than RGBA for yuv420p -- else of its RGBA; the
 * thumbnail from RGBA. */
static int sign_frame(const pdc_codecs* cd, pdv_reader* rd, pdc_sig* sg)
{
    pdr_image img;
    int r = frame_image(cd, rd, &img);
    if (r < 0) return r;
    pdv_planes pl;
    cd->video_planes(rd, &pl);
    if (pl.nplane == 0) {
        pdc_frame_sig(img.data, img.stride, img.width, img.height, sg);
        return 0;
    }
    int32_t tag[5] = { pl.format, pl.width, pl.height, pl.colorspace, pl.color_range };
    uint64_t h = pdc_hash_bytes(0x5EEDull, (const uint8_t*)tag, sizeof tag);
    for (int i = 0; i < pl.nplane; i++)
        for (int y = 0; y < pl.rows[i]; y++)
            h = pdc_hash_bytes(h, pl.data[i] + (ptrdiff_t)y * pl.linesize[i], (size_t)pl.rowbytes[i]);
    sg->hash = h;
    pdc_frame_thumb(img.data, img.stride, img.width, img.height, sg->thumb);
    return 0;
}

/* One pass over the frames of both readers. */
typedef struct vpass {
    pdc_ctx*          c;
    pdc_pair*         p;
    const pdc_codecs* cd;
    pdv_reader*       re;
    pdv_reader*       ra;
    int               single;
    double            sse_all, n_all, decoded;  // channel units; decoded pixels
    int               diff_written;
    int               size_mismatch;
    int               npair;                    // pairs looked at (the first gets the diff file)
    sig_list*         se;                       // signatures to collect (NULL: none)
    sig_list*         sa;
    const char*       fmt_e;                    // decoded pixel formats (pdv_read_info.pix_fmt)
    const char*       fmt_a;
} vpass;

/* Counts a decoded frame against the budgets; 0, or -1 with the pair an error. */
static int budget(vpass* v, int k, const pdv_planes* pl)
{
    const pdc_settings* s = &v->c->eff;
    v->decoded += (double)pl->width * pl->height;
    if (too_big(s, pl->width, pl->height) || v->decoded > s->max_video_pixels) {
        v->p->status = PDC_ERROR;
        pdc_pair_message(v->p, "frame %d: more pixels than the limits (%ld a frame, %.4g in all "
                         "for a pair of videos)", k, s->max_image_pixels, s->max_video_pixels);
        return -1;
    }
    return 0;
}

/* Measures EXPECTED's current frame k against ACTUAL's current frame ka:
 * 0 go on, 1 stop (sizes differ), -1 stop (error or fatal, the pair says). */
static int measure_current(vpass* v, int k, int ka)
{
    pdc_ctx* c = v->c;
    pdc_pair* p = v->p;
    const pdc_codecs* cd = v->cd;
    const pdc_settings* s = &c->eff;
    pdv_planes pe, pa;
    cd->video_planes(v->re, &pe);
    cd->video_planes(v->ra, &pa);
    int n = p->frames_compared++;   // this pair's place in the SSIM / PSNR lists
    int first = v->npair++ == 0;
    int identical = cd->planes_equal(&pe, &pa);
    if (v->se) {
        pdc_sig ge, ga;
        if (sign_frame(cd, v->re, &ge) < 0) return 1;
        if (!identical && sign_frame(cd, v->ra, &ga) < 0) return 1;
        if (sig_push(v->se, &ge) < 0 || sig_push(v->sa, identical ? &ge : &ga) < 0) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            return -1;
        }
    }
    // Identical planes give identical RGBA: only changed frames (and the
    // first, when a diff file is asked for) are converted.
    int want_diff = v->single && c->s->diff_path && !v->diff_written;
    if (identical && !(want_diff && first)) {
        v->n_all += (double)pe.width * pe.height * 3;
        if (push_quality(p, n, k, 1, INFINITY) < 0) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            return -1;
        }
        return 0;
    }
    pdr_image fe, fa;
    if (frame_image(cd, v->re, &fe) < 0 || frame_image(cd, v->ra, &fa) < 0) return 1;
    pdc_metrics m;
    const pdr_image* mask = c->mask.data ? &c->mask : NULL;
    int mr = pdc_measure(&fe, &fa, s, mask, &m);
    if (mr == -EDOM) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "--mask %s is %dx%d, the frames %dx%d", c->s->mask_path,
                         c->mask.width, c->mask.height, fe.width, fe.height);
        return -1;
    }
    if (mr == -ENOMEM) {
        pdc_fatal(c, -ENOMEM, "out of memory");
        return -1;
    }
    char at[48] = "";
    if (ka != k) snprintf(at, sizeof at, " (ACTUAL's %d)", ka);
    if (mr < 0) {
        v->size_mismatch = 1;
        pdc_pair_message(p, "frame %d%s: size differs: expected %dx%d, actual %dx%d",
                         k, at, fe.width, fe.height, fa.width, fa.height);
        return 1;
    }
    double q_ssim, q_psnr;
    if (plane_quality(&pe, &pa, v->fmt_e, v->fmt_a, &q_ssim, &q_psnr) == 0) {
        m.ssim = q_ssim;
        m.psnr = q_psnr;
    }
    if (push_quality(p, n, k, m.ssim, m.psnr) < 0) {
        pdc_fatal(c, -ENOMEM, "out of memory");
        return -1;
    }
    v->sse_all += m.sse;
    v->n_all += (double)m.width * m.height * m.channels;
    if (m.sse > 0 || m.max_diff > 0) p->frames_changed++;
    if (!p->has_metrics || m.rms > p->m.rms) {
        p->m = m;
        p->has_metrics = 1;
        p->worst_frame = k;
    }
    char why[256];
    int pass = pdc_metrics_pass(&m, s, why, sizeof why);
    if (!pass) {
        if (push_fail_frame(p, k, ka, &m) < 0) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            return -1;
        }
        if (p->nfail_frame == 1) pdc_pair_message(p, "frame %d%s: %s", k, at, why);
    }
    if (want_diff && (!pass || first)) {
        if (pdc_write_diff(c, c->s->diff_path, &fe, &fa) < 0) return -1;
        v->diff_written = !pass;
    }
    pdc_shot* sh = !pass && c->s->report_dir ? worst_slot(c, p, k, m.rms) : NULL;
    if (!pass && c->s->report_dir && p->nshot < c->s->report_frames && !sh) {
        pdc_fatal(c, -ENOMEM, "out of memory");
        return -1;
    }
    if (sh && (pdc_report_image(c, p, k, "expected", NULL, &fe, &sh->expected) < 0
               || pdc_report_image(c, p, k, "actual", NULL, &fa, &sh->actual) < 0
               || pdc_report_diff(c, p, k, &fe, &fa, &sh->diff) < 0))
        return -1;
    return 0;
}

/* The rest of one reader after the other ended, from its current frame
 * (counted already): signed, counted, bounded. */
static int drain(vpass* v, pdv_reader* rd, sig_list* sl, int* nframes)
{
    for (int cur = 1;; cur = 0) {
        if (!cur) {
            int r = v->cd->video_next(rd);
            if (r <= 0) return 0;
            (*nframes)++;
        }
        pdv_planes pl;
        v->cd->video_planes(rd, &pl);
        if (budget(v, *nframes - 1, &pl) < 0) return -1;
        if (sl) {
            pdc_sig g;
            if (sign_frame(v->cd, rd, &g) < 0) return 0;  // the reader's sticky status says why
            if (sig_push(sl, &g) < 0) {
                pdc_fatal(v->c, -ENOMEM, "out of memory");
                return -1;
            }
        }
    }
}

/* Frame k with frame k, counting the frames of both; -1 when the pair is decided. */
static int lockstep_pass(vpass* v)
{
    pdc_pair* p = v->p;
    const pdc_codecs* cd = v->cd;
    int re_next = 0, ra_next = 0;
    for (;;) {
        re_next = cd->video_next(v->re);
        ra_next = cd->video_next(v->ra);
        if (re_next < 0 || ra_next < 0) return 0;
        if (re_next > 0) p->frames_e++;
        if (ra_next > 0) p->frames_a++;
        if (re_next == 0 || ra_next == 0) break;
        int k = p->frames_compared;
        pdv_planes pe, pa;
        cd->video_planes(v->re, &pe);
        cd->video_planes(v->ra, &pa);
        if (budget(v, k, &pe) < 0 || budget(v, k, &pa) < 0) return -1;
        int r = measure_current(v, k, k);
        if (r < 0) return -1;
        if (r > 0) return 0;
    }
    // Count what is left of the longer one, so the message gives both counts.
    if (re_next > 0 && ra_next == 0) return drain(v, v->re, v->se, &p->frames_e);
    if (ra_next > 0 && re_next == 0) return drain(v, v->ra, v->sa, &p->frames_a);
    return 0;
}

/* Advances rd until its current frame is `index`; 0, or -1 at an early end or error. */
static int seek_frame(vpass* v, pdv_reader* rd, int index)
{
    while (v->cd->video_index(rd) < index) {
        if (v->cd->video_next(rd) <= 0) return -1;
        pdv_planes pl;
        v->cd->video_planes(rd, &pl);
        if (budget(v, v->cd->video_index(rd), &pl) < 0) return -2;
    }
    return 0;
}

/* The aligned pairs of al, EXPECTED's index naming each. */
static int aligned_pass(vpass* v, const pdc_alignment* al)
{
    for (int q = 0; q < al->npair; q++) {
        int r = seek_frame(v, v->re, al->pe[q]);
        if (r == 0) r = seek_frame(v, v->ra, al->pa[q]);
        if (r == -2) return -1;
        if (r < 0) {
            // The files changed under us or decode differently the second time.
            if (!v->cd->video_status(v->re) && !v->cd->video_status(v->ra)) {
                v->p->status = PDC_ERROR;
                pdc_pair_message(v->p, "the second decoding ended before frame %d", al->pe[q]);
                return -1;
            }
            return 0;
        }
        r = measure_current(v, al->pe[q], al->pa[q]);
        if (r < 0) return -1;
        if (r > 0) return 0;
    }
    return 0;
}

/* Forgets the first pass's frame results, report images and SSIM / PSNR lists included. */
static void reset_frames(pdc_ctx* c, pdc_pair* p)
{
    for (int i = 0; i < p->nshot; i++) unlink_shot(c, &p->shot[i]);
    free(p->shot);
    p->shot = NULL;
    p->nshot = 0;
    free(p->fail_frame);
    p->fail_frame = NULL;
    p->nfail_frame = 0;
    p->has_metrics = 0;
    p->frames_compared = 0;
    p->frames_changed = 0;
    p->worst_frame = -1;
    free(p->q_ssim);
    free(p->q_psnr);
    p->q_ssim = p->q_psnr = NULL;
    p->nq = 0;
    p->ssim_min = 1;
    p->ssim_min_frame = -1;
    p->message[0] = 0;
    int w = p->m.width, h = p->m.height;
    memset(&p->m, 0, sizeof p->m);
    p->m.width = w;
    p->m.height = h;
}

static int open_pair(pdc_ctx* c, pdc_pair* p, const pdc_codecs* cd, pdv_reader** re, pdv_reader** ra)
{
    pdv_reader_settings rs;
    memset(&rs, 0, sizeof rs);
    rs.threads = c->eff.threads;
    rs.max_pixels = c->eff.max_image_pixels;
    char msg[512];
    if (cd->video_open(re, p->expected, &rs, msg, sizeof msg) < 0
        || cd->video_open(ra, p->actual, &rs, msg, sizeof msg) < 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", msg);
        return -1;
    }
    return 0;
}

/* "20 frames (1.333 s)" */
static void length_words(char* buf, size_t len, int n, const pdv_read_info* in)
{
    if (in->fps > 0) snprintf(buf, len, "%d frames (%.4g s)", n, n / in->fps);
    else snprintf(buf, len, "%d frames", n);
}

void pdc_compare_video_pair(pdc_ctx* c, pdc_pair* p, int single)
{
    const pdc_codecs* cd = pdc_ctx_codecs(c, p);
    if (!cd) return;
    pdv_reader* re = NULL;
    pdv_reader* ra = NULL;
    sig_list se = { 0 }, sa = { 0 };
    pdc_alignment al = { 0 };
    if (open_pair(c, p, cd, &re, &ra) < 0) goto done;
    // Copies: the second pass reopens the readers, which own theirs.
    const pdv_read_info info_e = *cd->video_info(re), info_a = *cd->video_info(ra);
    const pdv_read_info* ie = &info_e;
    const pdv_read_info* ia = &info_a;
    p->fps_e = ie->fps;
    p->fps_a = ia->fps;
    p->m.width = ie->width;
    p->m.height = ie->height;
    p->worst_frame = -1;
    if (ie->width != ia->width || ie->height != ia->height) {
        p->status = PDC_DIFFER;
        pdc_pair_message(p, "frame size differs: expected %dx%d, actual %dx%d",
                         ie->width, ie->height, ia->width, ia->height);
        goto done;
    }
    int rate_differs = (long long)ie->fps_num * ia->fps_den != (long long)ia->fps_num * ie->fps_den;
    // Frames at another rate do not pair one to one: no signatures then.
    vpass v = { .c = c, .p = p, .cd = cd, .re = re, .ra = ra, .single = single,
                .se = rate_differs ? NULL : &se, .sa = rate_differs ? NULL : &sa,
                .fmt_e = ie->pix_fmt, .fmt_a = ia->pix_fmt };
    if (lockstep_pass(&v) < 0) goto done;
    // Decoding and conversion errors are sticky in the readers.
    if (cd->video_status(re) < 0 || cd->video_status(ra) < 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", cd->video_status(re) < 0 ? cd->video_error(re) : cd->video_error(ra));
        goto done;
    }
    char events[400] = "";
    int unexplained = 0;   // lengths differ and no few edits say why
    if (!rate_differs && !v.size_mismatch && (p->frames_e != p->frames_a || p->nfail_frame > 0)) {
        int r = se.over || sa.over || se.n != p->frames_e || sa.n != p->frames_a
                    ? -E2BIG : pdc_align(se.v, se.n, sa.v, sa.n, &al);
        if (r == -ENOMEM) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            goto done;
        }
        if (r == 0 && al.nevent > PDC_ALIGN_MAX_EVENTS) r = -E2BIG;
        if (r < 0) {
            unexplained = p->frames_e != p->frames_a;
        } else if (al.nevent > 0) {
            pdc_align_sentence(&al, 3, events, sizeof events);
            p->alignment = strdup(events);
            p->event = malloc(sizeof *p->event * (size_t)al.nevent);
            if (!p->alignment || !p->event) {
                pdc_fatal(c, -ENOMEM, "out of memory");
                goto done;
            }
            memcpy(p->event, al.event, sizeof *p->event * (size_t)al.nevent);
            p->nevent = al.nevent;
        }
        int in_step = 1;   // frame k with frame k: the first pass compared just these
        for (int q = 0; q < al.npair && in_step; q++) in_step = al.pe[q] == al.pa[q];
        if (r == 0 && al.nevent > 0 && !in_step) {
            // Second pass: both decoded again, the aligned pairs compared.
            reset_frames(c, p);
            cd->video_close(re);
            cd->video_close(ra);
            re = ra = NULL;
            if (open_pair(c, p, cd, &re, &ra) < 0) goto done;
            vpass v2 = { .c = c, .p = p, .cd = cd, .re = re, .ra = ra, .single = single,
                          .fmt_e = ie->pix_fmt, .fmt_a = ia->pix_fmt };
            if (aligned_pass(&v2, &al) < 0) goto done;
            if (cd->video_status(re) < 0 || cd->video_status(ra) < 0) {
                p->status = PDC_ERROR;
                pdc_pair_message(p, "%s", cd->video_status(re) < 0 ? cd->video_error(re)
                                                                   : cd->video_error(ra));
                goto done;
            }
            v = v2;
        }
    }
    p->rms_all = v.n_all > 0 ? sqrt(v.sse_all / v.n_all) : 0;
    if (!p->has_metrics) {
        pdc_metrics_empty(&p->m, ie->width, ie->height);
        p->has_metrics = p->frames_compared > 0;
    }
    char why[1024] = "";
    if (v.size_mismatch) {
        snprintf(why, sizeof why, "%s", p->message);
    } else if (unexplained) {
        char le[64], la[64];
        length_words(le, sizeof le, p->frames_e, ie);
        length_words(la, sizeof la, p->frames_a, ia);
        snprintf(why, sizeof why, "length differs: expected %s, actual %s", le, la);
    } else if (events[0]) {
        const char* head = p->frames_e != p->frames_a ? "frame count differs" : "frames out of step";
        char cnt[64] = "";
        if (p->frames_e != p->frames_a)
            snprintf(cnt, sizeof cnt, ": expected %d, actual %d", p->frames_e, p->frames_a);
        if (p->nfail_frame)
            snprintf(why, sizeof why, "%s%s: %s; %d of %d aligned frames differ; worst frame %d "
                     "(RMS %.4f); first %s", head, cnt, events, p->nfail_frame, p->frames_compared,
                     p->worst_frame, p->m.rms, p->message);
        else
            snprintf(why, sizeof why, "%s%s: %s; the %d aligned frames pass", head, cnt, events,
                     p->frames_compared);
    } else if (p->frames_e != p->frames_a) {
        snprintf(why, sizeof why, "frame count differs: expected %d, actual %d%s%s",
                 p->frames_e, p->frames_a, p->nfail_frame ? "; " : "",
                 p->nfail_frame ? p->message : "");
    } else if (rate_differs) {
        snprintf(why, sizeof why, "frame rate differs: expected %d/%d (%.4g fps), actual %d/%d (%.4g fps)%s%s",
                 ie->fps_num, ie->fps_den, ie->fps, ia->fps_num, ia->fps_den, ia->fps,
                 p->nfail_frame ? "; " : "", p->nfail_frame ? p->message : "");
    } else if (p->nfail_frame) {
        snprintf(why, sizeof why, "%d of %d frames differ; worst frame %d (RMS %.4f); first %s",
                 p->nfail_frame, p->frames_compared, p->worst_frame, p->m.rms, p->message);
    } else if (p->frames_compared == 0) {
        snprintf(why, sizeof why, "no frames decoded");
    }
    pdc_pair_message(p, "%s", why);
    p->status = why[0] ? PDC_DIFFER : PDC_PASS;
done:
    if (p->nshot > 1) qsort(p->shot, (size_t)p->nshot, sizeof *p->shot, cmp_shot_frame);
    pdc_alignment_free(&al);
    free(se.v);
    free(sa.v);
    if (re) cd->video_close(re);
    if (ra) cd->video_close(ra);
}

int pdc_is_apng_file(const char* path)
{
    static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    FILE* f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char b[8];
    int apng = 0;
    if (fread(b, 1, 8, f) == 8 && memcmp(b, sig, 8) == 0) {
        // acTL must come before the first IDAT; a few chunks are enough to know.
        for (int k = 0; k < 64 && fread(b, 1, 8, f) == 8; k++) {
            unsigned long len = (unsigned long)b[0] << 24 | (unsigned long)b[1] << 16
                                | (unsigned long)b[2] << 8 | b[3];
            if (memcmp(b + 4, "acTL", 4) == 0) {
                apng = 1;
                break;
            }
            if (memcmp(b + 4, "IDAT", 4) == 0 || len > 0x7fffffffUL
                || fseek(f, (long)len + 4, SEEK_CUR) != 0)
                break;
        }
    }
    fclose(f);
    return apng;
}
