/* compare_video.c — one pair of videos, frame by frame, through the decoder
 * table (compare_codecs.h).  Frames with byte-identical planes are equal
 * without conversion; the others are measured as images.  The report keeps
 * the worst failing frames (highest RMS), at most report_frames of them.
 * Frame size and the decoded pixels in all are bounded by the settings. */
#include "compare/compare.h"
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

static int drain(const pdc_codecs* cd, pdv_reader* rd)
{
    int r;
    while ((r = cd->video_next(rd)) > 0) {}
    return r;
}

/* The frame's SSIM and PSNR into the pair's per-frame lists. */
static int push_quality(pdc_pair* p, int k, double ssim, double psnr)
{
    if (k >= p->nq) {
        double* a = realloc(p->q_ssim, sizeof *a * (size_t)(k + 1));
        if (!a) return -ENOMEM;
        p->q_ssim = a;
        double* b = realloc(p->q_psnr, sizeof *b * (size_t)(k + 1));
        if (!b) return -ENOMEM;
        p->q_psnr = b;
        p->nq = k + 1;
    }
    p->q_ssim[k] = ssim;
    p->q_psnr[k] = psnr;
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

void pdc_compare_video_pair(pdc_ctx* c, pdc_pair* p, int single)
{
    const pdc_settings* s = &c->eff;
    const pdc_codecs* cd = pdc_ctx_codecs(c, p);
    if (!cd) return;
    pdv_reader_settings rs;
    memset(&rs, 0, sizeof rs);
    rs.threads = s->threads;
    rs.max_pixels = s->max_image_pixels;
    pdv_reader* re = NULL;
    pdv_reader* ra = NULL;
    char msg[512];
    if (cd->video_open(&re, p->expected, &rs, msg, sizeof msg) < 0
        || cd->video_open(&ra, p->actual, &rs, msg, sizeof msg) < 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", msg);
        goto done;
    }
    const pdv_read_info* ie = cd->video_info(re);
    const pdv_read_info* ia = cd->video_info(ra);
    p->fps_e = ie->fps;
    p->fps_a = ia->fps;
    p->m.width = ie->width;
    p->m.height = ie->height;
    if (ie->width != ia->width || ie->height != ia->height) {
        p->status = PDC_DIFFER;
        pdc_pair_message(p, "frame size differs: expected %dx%d, actual %dx%d",
                         ie->width, ie->height, ia->width, ia->height);
        goto done;
    }
    int rate_differs = (long long)ie->fps_num * ia->fps_den != (long long)ia->fps_num * ie->fps_den;
    double sse_all = 0, n_all = 0, decoded = 0;
    int diff_written = 0;
    int size_mismatch = 0;
    int re_next = 0, ra_next = 0;
    for (;;) {
        re_next = cd->video_next(re);
        ra_next = cd->video_next(ra);
        if (re_next < 0 || ra_next < 0) break;
        if (re_next > 0) p->frames_e++;
        if (ra_next > 0) p->frames_a++;
        if (re_next == 0 || ra_next == 0) break;
        int k = p->frames_compared++;
        pdv_planes pe, pa;
        cd->video_planes(re, &pe);
        cd->video_planes(ra, &pa);
        decoded += (double)pe.width * pe.height + (double)pa.width * pa.height;
        if (too_big(s, pe.width, pe.height) || too_big(s, pa.width, pa.height)
            || decoded > s->max_video_pixels) {
            p->status = PDC_ERROR;
            pdc_pair_message(p, "frame %d: more pixels than the limits (%ld a frame, %.4g in all "
                             "for a pair of videos)", k, s->max_image_pixels, s->max_video_pixels);
            goto done;
        }
        int identical = cd->planes_equal(&pe, &pa);
        // Identical planes give identical RGBA: only changed frames (and the
        // first, when a diff file is asked for) are converted.
        int want_diff = single && c->s->diff_path && !diff_written;
        if (identical && !(want_diff && k == 0)) {
            n_all += (double)ie->width * ie->height * 3;
            if (push_quality(p, k, 1, INFINITY) < 0) {
                pdc_fatal(c, -ENOMEM, "out of memory");
                goto done;
            }
            continue;
        }
        pdr_image fe, fa;
        if (frame_image(cd, re, &fe) < 0 || frame_image(cd, ra, &fa) < 0) break;
        pdc_metrics m;
        const pdr_image* mask = c->mask.data ? &c->mask : NULL;
        int mr = pdc_measure(&fe, &fa, s, mask, &m);
        if (mr == -EDOM) {
            p->status = PDC_ERROR;
            pdc_pair_message(p, "--mask %s is %dx%d, the frames %dx%d", c->s->mask_path,
                             c->mask.width, c->mask.height, fe.width, fe.height);
            goto done;
        }
        if (mr == -ENOMEM) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            goto done;
        }
        if (mr < 0) {
            size_mismatch = 1;
            pdc_pair_message(p, "frame %d: size differs: expected %dx%d, actual %dx%d",
                             k, fe.width, fe.height, fa.width, fa.height);
            break;
        }
        double q_ssim, q_psnr;
        if (plane_quality(&pe, &pa, ie->pix_fmt, ia->pix_fmt, &q_ssim, &q_psnr) == 0) {
            m.ssim = q_ssim;
            m.psnr = q_psnr;
        }
        if (push_quality(p, k, m.ssim, m.psnr) < 0) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            goto done;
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
                pdc_fatal(c, -ENOMEM, "out of memory");
                goto done;
            }
            if (p->nfail_frame == 1) pdc_pair_message(p, "frame %d: %s", k, why);
        }
        if (want_diff && (!pass || k == 0)) {
            if (pdc_write_diff(c, c->s->diff_path, &fe, &fa) < 0) goto done;
            diff_written = !pass;
        }
        pdc_shot* sh = !pass && c->s->report_dir ? worst_slot(c, p, k, m.rms) : NULL;
        if (!pass && c->s->report_dir && p->nshot < c->s->report_frames && !sh) {
            pdc_fatal(c, -ENOMEM, "out of memory");
            goto done;
        }
        if (sh && (pdc_report_image(c, p, k, "expected", NULL, &fe, &sh->expected) < 0
                   || pdc_report_image(c, p, k, "actual", NULL, &fa, &sh->actual) < 0
                   || pdc_report_diff(c, p, k, &fe, &fa, &sh->diff) < 0))
            goto done;
    }
    if (p->nshot > 1) qsort(p->shot, (size_t)p->nshot, sizeof *p->shot, cmp_shot_frame);
    // Count what is left of the longer one, so the message gives both counts.
    if (re_next > 0 && ra_next == 0) {
        re_next = drain(cd, re);
        p->frames_e = cd->video_index(re) + 1;
    } else if (ra_next > 0 && re_next == 0) {
        ra_next = drain(cd, ra);
        p->frames_a = cd->video_index(ra) + 1;
    }
    // Decoding and conversion errors are sticky in the readers.
    if (cd->video_status(re) < 0 || cd->video_status(ra) < 0) {
        p->status = PDC_ERROR;
        pdc_pair_message(p, "%s", cd->video_status(re) < 0 ? cd->video_error(re) : cd->video_error(ra));
        goto done;
    }
    p->rms_all = n_all > 0 ? sqrt(sse_all / n_all) : 0;
    if (!p->has_metrics) {
        pdc_metrics_empty(&p->m, ie->width, ie->height);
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
        snprintf(why, sizeof why, "%d of %d frames differ; worst frame %d (RMS %.4f); first %s",
                 p->nfail_frame, p->frames_compared, p->worst_frame, p->m.rms, p->message);
    } else if (p->frames_compared == 0) {
        snprintf(why, sizeof why, "no frames decoded");
    }
    pdc_pair_message(p, "%s", why);
    p->status = why[0] ? PDC_DIFFER : PDC_PASS;
done:
    if (re) cd->video_close(re);
    if (ra) cd->video_close(ra);
}
