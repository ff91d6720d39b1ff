/* compare — image, video and directory comparison for visual regression.
 *
 * Two paths are compared: two PNG files, two videos (frame by frame), or two
 * directories (every .png and video file, paired by relative path, recursing,
 * in sorted order; a file on one side only fails; other files are listed as
 * ignored).  Each pair gets metrics, a pass/fail verdict, and on request a
 * diff image and an HTML + JSON report.
 *
 * Metrics (pdc_image_metrics), on the RGBA8 pixels pngio.h or the video
 * reader produce:
 *   RMS  = sqrt(sum of squared channel differences / (width*height*C)), 0..255,
 *          where C = 3 (R, G, B) when both images are fully opaque and C = 4
 *          (R, G, B, A) otherwise.  This is matplotlib's compare_images()
 *          (calculate_rms on PIL's arrays, which keep alpha only for RGBA
 *          images that are not fully opaque) for RGB and RGBA PNGs.  Where
 *          exactly one image is fully opaque matplotlib fails with a shape
 *          mismatch; here that is `opacity_mismatch`, which always fails,
 *          whatever the tolerance.  So any alpha change is caught: by the RMS
 *          when both have transparency, by the opacity rule otherwise; alpha
 *          differences are also counted on their own (max_alpha_diff,
 *          alpha_pixels).  Grey and palette PNGs are expanded to RGBA first
 *          (matplotlib would compare them as RGB, dropping their alpha).
 *   max_diff     largest |difference| over the four channels;
 *   diff_pixels  pixels whose largest channel difference exceeds `threshold`;
 *   PSNR = 10 log10(255^2 / MSE) dB, +inf when identical.
 * A pair passes when RMS <= tolerance (if tolerance >= 0), there is no
 * opacity mismatch, and diff_pixels <= max_pixels / max_pixels_pct (if set).
 * Different sizes always fail, with a message.
 *
 * Videos are decoded by video_read.h.  Frames whose decoded planes are
 * byte-identical are identical without converting them; other frames are
 * converted to RGBA and measured as images.  A video passes when every frame
 * passes; its metrics are those of the worst frame (highest RMS), with RMS
 * over all frames beside them.  A different frame size, frame count or
 * frame rate fails, with a message.
 *
 * Files written (diff, report) go through afile.h.  Functions return 0 or a
 * negative code with a one-line message in err.
 */
#ifndef PDC_COMPARE_H
#define PDC_COMPARE_H

#include <stddef.h>
#include "pngio.h"

typedef struct pdc_settings {
    double      tolerance;      // RMS allowed, 0..255 channel units; 0 exact; < 0 no RMS rule
    int         threshold;      // a pixel differs when its largest channel difference > this
    long        max_pixels;     // differing pixels allowed per image/frame; < 0 no such rule
    double      max_pixels_pct; // the same as a percentage of the pixels; < 0 no such rule
    int         report_frames;  // differing video frames written to the report (first ones)
    int         threads;        // video decoder threads; 0 = libavcodec's choice
    const char* diff_path;      // single pair: write the diff image here (NULL: none)
    const char* report_dir;     // write index.html, report.json and images here (NULL: none)
} pdc_settings;

typedef struct pdc_metrics {
    int    width;            // px (of expected; equal to actual's when measured)
    int    height;           // px
    int    channels;         // 3 or 4: the channels the RMS is taken over (see above)
    double sse;              // sum of squared differences over those channels
    double rms;              // 0..255
    double psnr;             // dB; INFINITY when identical
    int    max_diff;         // 0..255, over R, G, B, A
    long   diff_pixels;      // pixels with largest channel difference > threshold
    double diff_fraction;    // diff_pixels / (width*height)
    int    max_alpha_diff;   // 0..255
    long   alpha_pixels;     // pixels whose alpha differs
    int    opacity_mismatch; // one image fully opaque, the other not
    int    bbox[4];          // x0, y0, x1, y1 (inclusive) of the differing pixels; -1 if none
} pdc_metrics;

typedef enum pdc_kind { PDC_IMAGE, PDC_VIDEO } pdc_kind;

typedef enum pdc_status {
    PDC_PASS,      // within the rules
    PDC_DIFFER,    // beyond the rules, or size / frame count / frame rate mismatch
    PDC_MISSING,   // in EXPECTED only
    PDC_EXTRA,     // in ACTUAL only
    PDC_ERROR,     // a file could not be read (not a PNG, truncated, not a video)
} pdc_status;

/* Images of one compared frame in the report, paths relative to report_dir. */
typedef struct pdc_shot {
    int   frame;             // video frame index; -1 for a still image
    char* expected;          // copy or frame of EXPECTED (owned, NULL if none)
    char* actual;            // copy or frame of ACTUAL (owned, NULL if none)
    char* diff;              // diff image (owned, NULL if none, e.g. sizes differ)
} pdc_shot;

/* A video frame that failed the rules. */
typedef struct pdc_frame {
    int         index;       // 0-based
    pdc_metrics m;
} pdc_frame;

typedef struct pdc_pair {
    char*       name;            // relative path; a single pair's ACTUAL file name (owned)
    char*       expected;        // path (owned)
    char*       actual;          // path (owned)
    pdc_kind    kind;
    pdc_status  status;
    char        message[512];    // why it is not PDC_PASS ("" when it passes)
    int         has_metrics;     // m holds measured values
    pdc_metrics m;               // the image's metrics; a video's worst frame
    // videos only
    int         frames_e;        // frames decoded from expected
    int         frames_a;        // frames decoded from actual
    int         frames_compared; // pairs of frames measured
    int         frames_changed;  // frames with any difference
    double      fps_e, fps_a;    // frame rates
    int         worst_frame;     // index of the frame m describes; -1 if none
    double      rms_all;         // RMS over all compared frames
    int         nfail_frame;     // frames that failed the rules
    pdc_frame*  fail_frame;      // those frames, in order (nfail_frame)
    // report images (nshot)
    int         nshot;
    pdc_shot*   shot;
} pdc_pair;

typedef struct pdc_result {
    char*      expected;      // the two paths compared (owned)
    char*      actual;
    int        directories;   // 1 when two directories were walked
    int        npair;
    pdc_pair*  pair;          // in sorted order of name (npair)
    int        nignored;
    char**     ignored;       // relative paths neither PNG nor video (nignored, owned)
    int        npass, ndiffer, nerror;  // PASS / DIFFER+MISSING+EXTRA / ERROR pairs
} pdc_result;

void pdc_default_settings(pdc_settings* s);

/* Metrics of two images of one size; -EINVAL (m->width/height = expected's) if sizes differ. */
int  pdc_image_metrics(const pdr_image* expected, const pdr_image* actual, int threshold,
                       pdc_metrics* m);
/* 1 if m passes the rules of s, else 0 with the first failed rule in why. */
int  pdc_metrics_pass(const pdc_metrics* m, const pdc_settings* s, char* why, size_t whylen);
/* Opaque image of expected's size: pixels differing by more than threshold in
 * magenta, the rest a faded grey copy of expected (30 % of its contrast, over white). */
int  pdc_diff_image(const pdr_image* expected, const pdr_image* actual, int threshold,
                    pdr_image* out);

/* Compares two paths (both PNG, both video or both directories; the kind of a
 * file is its PNG signature or its video extension).  Returns 0 when the
 * comparison ran (verdicts in res, even if pairs differ or are unreadable), or
 * a negative code for a missing path, mismatched kinds or an unwritable
 * report.  res must be freed with pdc_result_free() either way. */
int  pdc_compare(const char* expected, const char* actual, const pdc_settings* s,
                 pdc_result* res, char* err, size_t errlen);
/* 0 all pass, 1 some pair differs or is missing, 2 some file unreadable. */
int  pdc_result_exit_code(const pdc_result* res);
/* The result as JSON text (malloc'd, free() it); NULL when out of memory. */
char* pdc_result_json(const pdc_result* res, const pdc_settings* s);
/* index.html and report.json in s->report_dir (pdc_compare calls this). */
int  pdc_write_report(const pdc_result* res, const pdc_settings* s, char* err, size_t errlen);
void pdc_result_free(pdc_result* res);

const char* pdc_status_name(pdc_status st);   // "pass", "differ", "missing", "extra", "error"
/* 1 if the name ends in .mp4, .mkv, .webm, .avi, .mov (any case). */
int  pdc_is_video_name(const char* name);
int  pdc_is_png_name(const char* name);

#endif
