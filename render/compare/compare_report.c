/* The comparison result as JSON (json-c) and as a self-contained HTML page
 * whose images are relative links into the report directory. */
#include "compare/compare.h"
#include "compare/compare_align.h"
#include "io/afile.h"
#include "compare/compare_data_report.h"
#include "compare/compare_env.h"

#include <errno.h>
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- JSON ---------------------------------------------------------------- */

/* Numbers with 12 significant digits (json-c's default prints 17); null for
 * +inf, which JSON cannot spell (PSNR of identical images). */
static json_object* jnum(double v)
{
    if (!isfinite(v)) return NULL;
    char b[40];
    snprintf(b, sizeof b, "%.12g", v);
    return json_object_new_double_s(v, b);
}

/* Strings as valid UTF-8 whatever bytes the file names hold (JSON must be). */
static json_object* jstr_or_null(const char* s)
{
    if (!s) return NULL;
    char* c = pdc_utf8_clean(s);
    json_object* o = c ? json_object_new_string(c) : NULL;
    free(c);
    return o;
}

static const char* kind_name(pdc_kind k)
{
    return k == PDC_VIDEO ? "video" : k == PDC_VECTOR ? "vector" : k == PDC_DATA ? "data" : "image";
}

static json_object* metrics_json(const pdc_metrics* m)
{
    json_object* o = json_object_new_object();
    json_object_object_add(o, "width", json_object_new_int(m->width));
    json_object_object_add(o, "height", json_object_new_int(m->height));
    json_object_object_add(o, "channels", json_object_new_int(m->channels));
    json_object_object_add(o, "rms", jnum(m->rms));
    json_object_object_add(o, "psnr", jnum(m->psnr));
    json_object_object_add(o, "max_diff", json_object_new_int(m->max_diff));
    json_object_object_add(o, "diff_pixels", json_object_new_int64(m->diff_pixels));
    json_object_object_add(o, "diff_fraction", jnum(m->diff_fraction));
    json_object_object_add(o, "max_alpha_diff", json_object_new_int(m->max_alpha_diff));
    json_object_object_add(o, "alpha_pixels", json_object_new_int64(m->alpha_pixels));
    json_object_object_add(o, "opacity_mismatch", json_object_new_boolean(m->opacity_mismatch));
    json_object_object_add(o, "depth", json_object_new_int(m->depth));
    json_object_object_add(o, "masked_pixels", json_object_new_int64(m->masked_pixels));
    json_object_object_add(o, "aa_pixels", json_object_new_int64(m->aa_pixels));
    json_object* bb = NULL;
    if (m->bbox[0] >= 0) {
        bb = json_object_new_array();
        for (int i = 0; i < 4; i++) json_object_array_add(bb, json_object_new_int(m->bbox[i]));
    }
    json_object_object_add(o, "bbox", bb);
    json_object_object_add(o, "ssim", jnum(m->ssim));
    json_object_object_add(o, "regions", json_object_new_int(m->regions));
    json_object_object_add(o, "region_area", json_object_new_int64(m->region_area));
    json_object* rb = NULL;
    if (m->region_box[0] >= 0) {
        rb = json_object_new_array();
        for (int i = 0; i < 4; i++) json_object_array_add(rb, json_object_new_int(m->region_box[i]));
    }
    json_object_object_add(o, "region_box", rb);
    return o;
}

static json_object* pair_json(const pdc_pair* p)
{
    json_object* o = json_object_new_object();
    json_object_object_add(o, "name", jstr_or_null(p->name));
    json_object_object_add(o, "kind", json_object_new_string(kind_name(p->kind)));
    if (p->page) json_object_object_add(o, "page", json_object_new_int(p->page));
    json_object_object_add(o, "status", json_object_new_string(pdc_status_name(p->status)));
    json_object_object_add(o, "message", jstr_or_null(p->message));
    json_object_object_add(o, "expected", jstr_or_null(p->expected));
    json_object_object_add(o, "actual", jstr_or_null(p->actual));
    json_object_object_add(o, "metrics", p->has_metrics ? metrics_json(&p->m) : NULL);
    json_object* ru = json_object_new_object();
    json_object_object_add(ru, "tolerance", p->tolerance >= 0 ? jnum(p->tolerance) : NULL);
    json_object_object_add(ru, "max_pixels", p->max_pixels >= 0 ? json_object_new_int64(p->max_pixels) : NULL);
    json_object_object_add(ru, "max_pixels_percent", p->max_pixels_pct >= 0 ? jnum(p->max_pixels_pct) : NULL);
    json_object_object_add(ru, "threshold", json_object_new_int(p->threshold));
    json_object_object_add(ru, "manifest_line", p->rule_line ? json_object_new_int(p->rule_line) : NULL);
    json_object_object_add(ru, "reason", jstr_or_null(p->reason));
    if (p->warning[0]) json_object_object_add(o, "warning", jstr_or_null(p->warning));
    json_object_object_add(o, "rules", ru);
    if (p->hash[0]) {
        static const char* const hs[] = { NULL, "match", "differ", "absent" };
        json_object_object_add(o, "hash", json_object_new_string(p->hash));
        json_object_object_add(o, "hash_library", hs[p->hash_state] ? json_object_new_string(hs[p->hash_state]) : NULL);
    }
    if (p->updated) json_object_object_add(o, "updated", json_object_new_boolean(1));
    if (p->generated) json_object_object_add(o, "generated", json_object_new_boolean(1));
    if (p->kind == PDC_VIDEO) {
        json_object* v = json_object_new_object();
        json_object_object_add(v, "frames_expected", json_object_new_int(p->frames_e));
        json_object_object_add(v, "frames_actual", json_object_new_int(p->frames_a));
        json_object_object_add(v, "frames_compared", json_object_new_int(p->frames_compared));
        json_object_object_add(v, "frames_changed", json_object_new_int(p->frames_changed));
        json_object_object_add(v, "fps_expected", jnum(p->fps_e));
        json_object_object_add(v, "fps_actual", jnum(p->fps_a));
        json_object_object_add(v, "worst_frame", p->worst_frame >= 0 ? json_object_new_int(p->worst_frame) : NULL);
        json_object_object_add(v, "rms_all", jnum(p->rms_all));
        json_object* ff = json_object_new_array();
        for (int i = 0; i < p->nfail_frame; i++) {
            const pdc_frame* f = &p->fail_frame[i];
            json_object* fo = json_object_new_object();
            json_object_object_add(fo, "index", json_object_new_int(f->index));
            json_object_object_add(fo, "index_actual", json_object_new_int(f->index_a));
            json_object_object_add(fo, "rms", jnum(f->m.rms));
            json_object_object_add(fo, "max_diff", json_object_new_int(f->m.max_diff));
            json_object_object_add(fo, "diff_pixels", json_object_new_int64(f->m.diff_pixels));
            json_object_array_add(ff, fo);
        }
        json_object_object_add(v, "failed_frames", ff);
        // Frames realigned: the edits found (compare_align.h), null when in step.
        json_object* al = NULL;
        if (p->nevent > 0) {
            static const char* const kind[] = { "lead_drop", "lead_extra", "drop", "duplicate",
                                                "insert", "tail_drop", "tail_extra" };
            al = json_object_new_object();
            json_object* evs = json_object_new_array();
            for (int i = 0; i < p->nevent; i++) {
                const pdc_event* ev = &p->event[i];
                json_object* eo = json_object_new_object();
                json_object_object_add(eo, "kind", json_object_new_string(kind[ev->kind]));
                json_object_object_add(eo, "expected", json_object_new_int(ev->e));
                json_object_object_add(eo, "actual", json_object_new_int(ev->a));
                json_object_object_add(eo, "count", json_object_new_int(ev->count));
                json_object_array_add(evs, eo);
            }
            json_object_object_add(al, "events", evs);
            json_object_object_add(al, "sentence", jstr_or_null(p->alignment));
        }
        json_object_object_add(v, "alignment", al);
        // ffmpeg's ssim and psnr filters frame by frame (null: +inf, identical).
        json_object* qs = json_object_new_array();
        json_object* qp = json_object_new_array();
        for (int i = 0; i < p->nq; i++) {
            json_object_array_add(qs, jnum(p->q_ssim[i]));
            json_object_array_add(qp, jnum(p->q_psnr[i]));
        }
        json_object_object_add(v, "frames_ssim", qs);
        json_object_object_add(v, "frames_psnr", qp);
        json_object_object_add(v, "ssim_min", p->ssim_min_frame >= 0 ? jnum(p->ssim_min) : NULL);
        json_object_object_add(v, "ssim_min_frame", p->ssim_min_frame >= 0 ? json_object_new_int(p->ssim_min_frame) : NULL);
        json_object_object_add(o, "video", v);
    }
    json_object* shots = json_object_new_array();
    for (int i = 0; i < p->nshot; i++) {
        const pdc_shot* sh = &p->shot[i];
        json_object* so = json_object_new_object();
        json_object_object_add(so, "frame", sh->frame >= 0 ? json_object_new_int(sh->frame) : NULL);
        json_object_object_add(so, "expected", jstr_or_null(sh->expected));
        json_object_object_add(so, "actual", jstr_or_null(sh->actual));
        json_object_object_add(so, "diff", jstr_or_null(sh->diff));
        json_object_array_add(shots, so);
    }
    json_object_object_add(o, "images", shots);
    if (p->data) json_object_object_add(o, "data", pdc_data_json(p->data));
    return o;
}

static const char* result_mode(const pdc_result* res)
{
    if (res->directories) return "directory";
    if (res->npair > 0 && res->pair[0].kind == PDC_VIDEO) return "video";
    if (res->npair > 0 && res->pair[0].kind == PDC_VECTOR) return "vector";
    return "image";
}

char* pdc_result_json(const pdc_result* res, const pdc_settings* s)
{
    json_object* o = json_object_new_object();
    if (!o) return NULL;
    json_object_object_add(o, "expected", jstr_or_null(res->expected));
    json_object_object_add(o, "actual", jstr_or_null(res->actual));
    json_object_object_add(o, "mode", json_object_new_string(result_mode(res)));
    int code = pdc_result_exit_code(res);
    json_object_object_add(o, "passed", json_object_new_boolean(code == 0));
    json_object_object_add(o, "exit_code", json_object_new_int(code));
    json_object* st = json_object_new_object();
    json_object_object_add(st, "tolerance", s->tolerance >= 0 ? jnum(s->tolerance) : NULL);
    json_object_object_add(st, "threshold", json_object_new_int(s->threshold));
    json_object_object_add(st, "max_pixels", s->max_pixels >= 0 ? json_object_new_int64(s->max_pixels) : NULL);
    json_object_object_add(st, "max_pixels_percent", s->max_pixels_pct >= 0 ? jnum(s->max_pixels_pct) : NULL);
    json_object_object_add(st, "strict", json_object_new_boolean(s->strict));
    json_object_object_add(st, "ignore_aa", json_object_new_boolean(s->ignore_aa));
    json_object_object_add(st, "mask", jstr_or_null(s->mask_path));
    json_object_object_add(st, "color_threshold", s->color_threshold >= 0 ? jnum(s->color_threshold) : NULL);
    json_object_object_add(st, "color_metric", json_object_new_string(s->color_metric == PDC_COLOR_YIQ ? "yiq" : "oklab"));
    char bg[8] = "";
    if (s->composite)
        snprintf(bg, sizeof bg, "#%02x%02x%02x", s->composite_bg[0], s->composite_bg[1], s->composite_bg[2]);
    json_object_object_add(st, "composite", s->composite ? json_object_new_string(bg) : NULL);
    json_object_object_add(st, "png_trns", json_object_new_string(s->png_trns == PDC_TRNS_MATPLOTLIB ? "matplotlib" : "apply"));
    json_object_object_add(st, "min_ssim", s->min_ssim >= 0 ? jnum(s->min_ssim) : NULL);
    json_object_object_add(st, "max_region", s->max_region >= 0 ? json_object_new_int64(s->max_region) : NULL);
    json_object_object_add(o, "settings", st);
    json_object* cnt = json_object_new_object();
    json_object_object_add(cnt, "pairs", json_object_new_int(res->npair));
    json_object_object_add(cnt, "pass", json_object_new_int(res->npass));
    json_object_object_add(cnt, "differ", json_object_new_int(res->ndiffer));
    json_object_object_add(cnt, "missing", json_object_new_int(res->nmissing));
    json_object_object_add(cnt, "new", json_object_new_int(res->nnew));
    json_object_object_add(cnt, "unreadable", json_object_new_int(res->nerror));
    json_object_object_add(cnt, "updated", json_object_new_int(res->nupdated));
    json_object_object_add(cnt, "ignored", json_object_new_int(res->nignored));
    json_object_object_add(o, "counts", cnt);
    json_object* pairs = json_object_new_array();
    for (int i = 0; i < res->npair; i++) json_object_array_add(pairs, pair_json(&res->pair[i]));
    json_object_object_add(o, "pairs", pairs);
    json_object* ign = json_object_new_array();
    for (int i = 0; i < res->nignored; i++)
        json_object_array_add(ign, jstr_or_null(res->ignored[i]));
    json_object_object_add(o, "ignored", ign);
    pdc_env_json_add(o, res, s);
    const char* txt = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY
                                                        | JSON_C_TO_STRING_SPACED
                                                        | JSON_C_TO_STRING_NOSLASHESCAPE);
    char* out = txt ? strdup(txt) : NULL;
    json_object_put(o);
    return out;
}

/* ---- HTML ---------------------------------------------------------------- */

static void html_text(FILE* f, const char* s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&':  fputs("&amp;", f); break;
        case '<':  fputs("&lt;", f); break;
        case '>':  fputs("&gt;", f); break;
        case '"':  fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default:   fputc(*s, f);
        }
    }
}

static void html_num(FILE* f, double v, const char* fmt)
{
    if (isfinite(v)) fprintf(f, fmt, v);
    else fputs(v > 0 ? "∞" : "−∞", f);
}

static const char* const html_head =
    "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    "<meta name=\"viewport\" content=\"width=device-width\">\n"
    "<style>\n"
    "body{font:14px/1.45 'DejaVu Sans',sans-serif;margin:16px 20px;color:#222;background:#fff}\n"
    "h1{font-size:20px;margin:0 0 6px}h2{font-size:16px;margin:22px 0 4px}\n"
    "code{font-size:13px;background:#f2f2f2;padding:0 3px}\n"
    "table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #ccc;padding:2px 7px;"
    "text-align:left;vertical-align:top}th{background:#f4f4f4}td.n{text-align:right}\n"
    ".pass{color:#070}.differ,.missing,.extra{color:#b00;font-weight:bold}"
    ".error{color:#a50;font-weight:bold}\n"
    ".row{display:flex;gap:14px;align-items:flex-start;flex-wrap:wrap;margin:6px 0 12px}\n"
    "figure{margin:0}figcaption{font-size:12px;color:#555}\n"
    "a.pic{position:relative;display:inline-block;line-height:0;border:1px solid #888}\n"
    ".box{position:absolute;box-sizing:border-box;min-width:8px;min-height:8px;"
    "border:2px solid #0a0;outline:1px solid #fff;pointer-events:none}\n"
    "div.none{width:200px;height:60px;border:1px dashed #aaa;color:#888;text-align:center;line-height:60px}\n"
    "img{display:block;max-width:370px;max-height:370px;image-rendering:pixelated;"
    "background:repeating-conic-gradient(#ddd 0 25%,#fff 0 50%) 0 0/16px 16px}\n"
    "img.broken{width:200px;height:60px;border:2px dashed #b00}\n"
    ".legend span{display:inline-block;width:10px;height:10px;margin:0 3px 0 10px;border:1px solid #888}\n"
    "</style>\n";

/* Marks images that did not load (a moved report shows what is missing) and
 * records each one's natural width, which headless checks read from the DOM. */
static const char* const html_script =
    "<script>\n"
    "window.addEventListener('load',function(){\n"
    "  var im=document.images,bad=0;\n"
    "  for(var i=0;i<im.length;i++){\n"
    "    im[i].setAttribute('data-natural-width',im[i].naturalWidth);\n"
    "    if(!im[i].complete||im[i].naturalWidth===0){im[i].className+=' broken';bad++;}\n"
    "  }\n"
    "  document.body.setAttribute('data-images',im.length);\n"
    "  document.body.setAttribute('data-images-broken',bad);\n"
    "});\n"
    "// The summary table sorts by RMS (worst first, then best first) on a click.\n"
    "(function(){var t=document.getElementById('sum'),h=t&&t.querySelector('th.sort'),d=1;\n"
    "  if(!h)return;h.style.cursor='pointer';h.addEventListener('click',function(){\n"
    "    var rows=Array.prototype.slice.call(t.rows,1);\n"
    "    rows.sort(function(a,b){return d*(parseFloat(b.cells[4].dataset.rms)-parseFloat(a.cells[4].dataset.rms));});\n"
    "    rows.forEach(function(r){t.tBodies[0].appendChild(r);});d=-d;});})();\n"
    "</script>\n";

/* One image with its caption; `box` outlines the differing pixels (x0, y0,
 * x1, y1 of a w x h image) so a few changed pixels are found at a glance
 * even when the browser shrinks the picture. */
static void html_figure(FILE* f, const char* src, const char* caption, const int* box,
                        int w, int h)
{
    fputs("<figure>", f);
    if (src) {
        fputs("<a class=\"pic\" href=\"", f);
        html_text(f, src);
        fputs("\"><img src=\"", f);
        html_text(f, src);
        fprintf(f, "\" alt=\"%s\">", caption);
        if (box && box[0] >= 0 && w > 0 && h > 0)
            // 3 px outside the changed pixels, so the outline does not hide them.
            fprintf(f, "<span class=\"box\" style=\"left:calc(%.3f%% - 3px);top:calc(%.3f%% - 3px);"
                       "width:calc(%.3f%% + 6px);height:calc(%.3f%% + 6px)\"></span>",
                    100.0 * box[0] / w, 100.0 * box[1] / h,
                    100.0 * (box[2] - box[0] + 1) / w, 100.0 * (box[3] - box[1] + 1) / h);
        fputs("</a>", f);
    } else {
        fputs("<div class=\"none\">none</div>", f);
    }
    fprintf(f, "<figcaption>%s</figcaption></figure>\n", caption);
}

static void html_metrics(FILE* f, const pdc_pair* p)
{
    const pdc_metrics* m = &p->m;
    fputs("<table class=\"m\">\n", f);
    if (p->kind == PDC_VIDEO) {
        fprintf(f, "<tr><th>frames</th><td>expected %d, actual %d, compared %d, changed %d, "
                   "failing %d</td></tr>\n",
                p->frames_e, p->frames_a, p->frames_compared, p->frames_changed, p->nfail_frame);
        fprintf(f, "<tr><th>frame rate</th><td>expected %.6g fps, actual %.6g fps</td></tr>\n",
                p->fps_e, p->fps_a);
        if (p->alignment) {
            fputs("<tr><th>alignment</th><td>", f);
            html_text(f, p->alignment);
            fputs("</td></tr>\n", f);
        }
        if (p->worst_frame >= 0)
            fprintf(f, "<tr><th>worst frame</th><td>%d (its metrics below); RMS over all frames "
                       "%.4f</td></tr>\n", p->worst_frame, p->rms_all);
    }
    if (p->has_metrics) {
        fprintf(f, "<tr><th>size</th><td>%d × %d</td></tr>\n", m->width, m->height);
        fprintf(f, "<tr><th>RMS</th><td>%.4f (over %s)</td></tr>\n", m->rms,
                m->channels == 4 ? "R, G, B, A" : "R, G, B");
        fputs("<tr><th>PSNR</th><td>", f);
        html_num(f, m->psnr, "%.2f");
        fputs(" dB</td></tr>\n", f);
        fputs("<tr><th>SSIM</th><td>", f);
        html_num(f, m->ssim, "%.6f");
        if (p->kind == PDC_VIDEO && p->ssim_min_frame >= 0) {
            fputs(" (lowest: ", f);
            html_num(f, p->ssim_min, "%.6f");
            fprintf(f, " in frame %d)", p->ssim_min_frame);
        }
        fputs("</td></tr>\n", f);
        if (m->regions)
            fprintf(f, "<tr><th>regions</th><td>%d (8-connected); largest %ld px in x %d–%d, y %d–%d</td></tr>\n",
                    m->regions, m->region_area, m->region_box[0], m->region_box[2], m->region_box[1],
                    m->region_box[3]);
        fprintf(f, "<tr><th>max channel difference</th><td>%d</td></tr>\n", m->max_diff);
        fprintf(f, "<tr><th>differing pixels</th><td>%ld (%.4g %%)", m->diff_pixels,
                m->diff_fraction * 100);
        if (m->bbox[0] >= 0)
            fprintf(f, " in x %d–%d, y %d–%d", m->bbox[0], m->bbox[2], m->bbox[1], m->bbox[3]);
        fputs("</td></tr>\n", f);
        if (m->alpha_pixels || m->opacity_mismatch)
            fprintf(f, "<tr><th>alpha</th><td>%ld pixels differ, by up to %d%s</td></tr>\n",
                    m->alpha_pixels, m->max_alpha_diff,
                    m->opacity_mismatch ? "; one image opaque, the other not" : "");
    }
    fputs("</table>\n", f);
}

static void html_pair_row(FILE* f, int i, const pdc_pair* p)
{
    fprintf(f, "<tr><td class=\"n\">%d</td><td><a href=\"#p%d\">", i, i);
    html_text(f, p->name);
    fputs("</a>", f);
    fprintf(f, "</td><td>%s</td><td class=\"%s\">%s</td><td class=\"n\" data-rms=\"%.9g\">",
            p->kind == PDC_VIDEO ? "video" : p->kind == PDC_VECTOR ? "page" : p->kind == PDC_DATA ? "data" : "image",
            pdc_status_name(p->status), pdc_status_name(p->status),
            p->has_metrics ? p->m.rms : -1.0);
    if (p->has_metrics) fprintf(f, "%.4f", p->m.rms);
    fputs("</td><td class=\"n\">", f);
    if (p->has_metrics) fprintf(f, "%d", p->m.max_diff);
    fputs("</td><td class=\"n\">", f);
    if (p->has_metrics) fprintf(f, "%ld", p->m.diff_pixels);
    fputs("</td><td>", f);
    html_text(f, p->message);
    fputs("</td></tr>\n", f);
}

/* Failing pairs first, worst RMS first; then the passing ones in name order. */
typedef struct order_ctx {
    const pdc_result* res;
} order_ctx;

static int pair_rank(const pdc_pair* p)
{
    return p->status == PDC_PASS ? 2 : p->status == PDC_NEW ? 1 : 0;
}

static void html_order(const pdc_result* res, int* ord)
{
    for (int i = 0; i < res->npair; i++) ord[i] = i;
    // Insertion sort: stable, and a report has a few hundred pairs at most.
    for (int i = 1; i < res->npair; i++) {
        int k = ord[i], j = i - 1;
        const pdc_pair* pk = &res->pair[k];
        while (j >= 0) {
            const pdc_pair* pj = &res->pair[ord[j]];
            int rk = pair_rank(pk), rj = pair_rank(pj);
            double mk = pk->has_metrics ? pk->m.rms : -1, mj = pj->has_metrics ? pj->m.rms : -1;
            if (!(rk < rj || (rk == rj && rk < 2 && mk > mj))) break;
            ord[j + 1] = ord[j];
            j--;
        }
        ord[j + 1] = k;
    }
}

static int write_html(const pdc_result* res, const pdc_settings* s, const char* path,
                      char* err, size_t errlen)
{
    pdr_afile af;
    int r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
        return r;
    }
    FILE* f = af.fp;
    int code = pdc_result_exit_code(res);
    const char* verdict = code == 0 ? "PASS" : code == 1 ? "DIFFER" : "ERROR";
    fputs(html_head, f);
    fprintf(f, "<title>pendulum compare: %s (%d of %d pairs pass)</title>\n</head>\n<body>\n",
            verdict, res->npass, res->npair);
    fprintf(f, "<h1>pendulum compare: <span class=\"%s\">%s</span></h1>\n",
            code == 0 ? "pass" : code == 1 ? "differ" : "error", verdict);
    fputs("<p>EXPECTED <code>", f);
    html_text(f, res->expected ? res->expected : "");
    fputs("</code> ACTUAL <code>", f);
    html_text(f, res->actual ? res->actual : "");
    fputs("</code><br>rules: ", f);
    if (s->tolerance >= 0) fprintf(f, "RMS ≤ %g", s->tolerance);
    else fputs("no RMS rule", f);
    if (s->max_pixels >= 0) fprintf(f, "; differing pixels ≤ %ld", s->max_pixels);
    if (s->max_pixels_pct >= 0) fprintf(f, "; differing pixels ≤ %g %%", s->max_pixels_pct);
    fprintf(f, "; a pixel differs when a channel changes by more than %d</p>\n", s->threshold);
    fprintf(f, "<p class=\"counts\">%d pair%s: <span class=\"pass\">%d pass</span>, %d differ, "
               "%d missing, %d new%s, %d unreadable; %d file%s ignored%s.</p>\n",
            res->npair, res->npair == 1 ? "" : "s", res->npass, res->ndiffer, res->nmissing,
            res->nnew, res->strict ? " (failing: --strict)" : "", res->nerror,
            res->nignored, res->nignored == 1 ? "" : "s", res->nupdated ? "; baselines updated" : "");
    pdc_env_html(f, res);
    fputs("<table class=\"sum\" id=\"sum\">\n<tr><th>#</th><th>file</th><th>kind</th><th>status</th>"
          "<th class=\"sort\" title=\"sort by RMS\">RMS ⇅</th><th>max diff</th><th>differing px</th><th>note</th></tr>\n", f);
    int* ord = malloc(sizeof(int) * (size_t)(res->npair ? res->npair : 1));
    if (!ord) {
        pdr_afile_abort(&af);
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    html_order(res, ord);
    for (int k = 0; k < res->npair; k++) html_pair_row(f, ord[k], &res->pair[ord[k]]);
    fputs("</table>\n", f);
    fputs("<p class=\"legend\">diff images: <span style=\"background:#f0f\"></span>beyond the "
          "threshold <span style=\"background:#ffa500\"></span>within it "
          "<span style=\"background:#ddd\"></span>unchanged (expected, faded) "
          "<span style=\"border:2px solid #0a0\"></span>box around the changes</p>\n", f);
    for (int k = 0; k < res->npair; k++) {
        int i = ord[k];
        const pdc_pair* p = &res->pair[i];
        // Every pair has its section; passing ones start collapsed.
        fprintf(f, "<details id=\"p%d\"%s>\n<summary><h2>%d. ", i,
                p->status == PDC_PASS ? "" : " open", i);
        html_text(f, p->name);
        fprintf(f, " — <span class=\"%s\">%s</span></h2></summary>\n<p>", pdc_status_name(p->status),
                pdc_status_name(p->status));
        html_text(f, p->message);
        fputs("</p>\n<p class=\"rule\">rule: ", f);
        if (p->tolerance >= 0) fprintf(f, "RMS ≤ %g", p->tolerance);
        else fputs("no RMS rule", f);
        if (p->max_pixels >= 0) fprintf(f, "; differing pixels ≤ %ld", p->max_pixels);
        if (p->max_pixels_pct >= 0) fprintf(f, "; differing pixels ≤ %g %%", p->max_pixels_pct);
        if (p->rule_line) fprintf(f, " (manifest line %d%s", p->rule_line, p->reason ? ": " : "");
        if (p->reason) html_text(f, p->reason);
        if (p->rule_line) fputs(")", f);
        fputs("</p>\n", f);
        pdc_accept_html(f, s, res, p);
        html_metrics(f, p);
        if (p->data) pdc_data_html(f, p->data);
        for (int q2 = 0; q2 < p->nshot; q2++) {
            const pdc_shot* sh = &p->shot[q2];
            if (sh->frame >= 0) fprintf(f, "<h3>frame %d</h3>\n", sh->frame);
            fputs("<div class=\"row\">\n", f);
            // A video shot's box is its own frame's, found in fail_frame.
            const int* box = p->m.bbox;
            for (int q = 0; sh->frame >= 0 && q < p->nfail_frame; q++)
                if (p->fail_frame[q].index == sh->frame) box = p->fail_frame[q].m.bbox;
            html_figure(f, sh->expected, "expected", box, p->m.width, p->m.height);
            html_figure(f, sh->actual, "actual", box, p->m.width, p->m.height);
            html_figure(f, sh->diff, "diff", box, p->m.width, p->m.height);
            fputs("</div>\n", f);
        }
        if (p->kind == PDC_VIDEO && p->nfail_frame > p->nshot)
            fprintf(f, "<p>%d more failing frames are listed in report.json.</p>\n",
                    p->nfail_frame - p->nshot);
        fputs("</details>\n", f);
    }
    if (res->nignored) {
        fputs("<h2>Ignored (not an image, video, SVG, PDF, CSV, NPZ or JSON file)</h2>\n<ul>\n", f);
        for (int i = 0; i < res->nignored; i++) {
            fputs("<li>", f);
            html_text(f, res->ignored[i]);
            fputs("</li>\n", f);
        }
        fputs("</ul>\n", f);
    }
    free(ord);
    fputs(html_script, f);
    fputs("</body>\n</html>\n", f);
    r = pdr_afile_commit(&af);
    if (r < 0) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    return r;
}

static int write_text(const char* path, const char* text, char* err, size_t errlen)
{
    pdr_afile af;
    int r = pdr_afile_open(&af, path);
    if (r < 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(-r));
        return r;
    }
    fputs(text, af.fp);
    fputc('\n', af.fp);
    r = pdr_afile_commit(&af);
    if (r < 0) snprintf(err, errlen, "%s: write failed: %s", path, strerror(-r));
    return r;
}

int pdc_write_report(const pdc_result* res, const pdc_settings* s, char* err, size_t errlen)
{
    char dummy[8];
    if (!err) {
        err = dummy;
        errlen = sizeof dummy;
    }
    if (!s->report_dir) return 0;
    size_t n = strlen(s->report_dir) + 16;
    char* path = malloc(n);
    char* json = pdc_result_json(res, s);
    int r = -ENOMEM;
    if (!path || !json) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    snprintf(path, n, "%s/report.json", s->report_dir);
    r = write_text(path, json, err, errlen);
    if (r < 0) goto done;
    snprintf(path, n, "%s/index.html", s->report_dir);
    r = write_html(res, s, path, err, errlen);
done:
    free(path);
    free(json);
    return r;
}
