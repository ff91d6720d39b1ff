/* compare — image, vector, video and directory comparison for visual regression.
 *
 * Two paths are compared: two images (PNG, or SVG / PDF rasterized at
 * `dpi`, one pair per PDF page), two videos (frame by frame), or two
 * directories.  Directories pair every such file by relative path
 * (recursing in sorted order, each directory once: symlink loops are cut by
 * device and inode).  A file in EXPECTED only is `missing` and fails; a file
 * in ACTUAL only is `new` and fails only with `strict`; other files are
 * `ignored`.  EXPECTED/tolerances (compare_manifest.h), when present, gives
 * per-file rules.  Each pair gets metrics, a verdict, and on request a diff
 * image, an HTML + JSON report, a JUnit XML file, and baseline updates.
 *
 * Metrics (pdc_image_metrics) on RGBA pixels, 8 or 16 bits a channel:
 *   RMS  = sqrt(sum of squared channel differences / (width*height*C)), on the
 *          0..255 scale (16-bit differences divided by 257), where C = 3
 *          (R, G, B) when both images are fully opaque and C = 4 otherwise.
 *          This is matplotlib's compare_images() for 8-bit RGB and RGBA PNGs.
 *          Where exactly one image is fully opaque matplotlib fails on the
 *          shapes; here that is `opacity_mismatch`, which always fails.  Grey
 *          and palette PNGs are expanded to RGBA first.  Two cases differ
 *          from matplotlib on purpose (README, compare --help): grey+alpha
 *          keeps its alpha (matplotlib drops it), and 16-bit files are
 *          compared at 16 bits (matplotlib reads 16-bit RGB as its high bytes
 *          and clips 16-bit grey at 255).
 *   max_diff     largest |difference| over the four channels (0..255, rounded up);
 *   diff_pixels  pixels whose largest channel difference exceeds `threshold`;
 *   PSNR = 10 log10(255^2 / MSE) dB, +inf when identical.
 * Masked pixels (a mask image's non-black opaque pixels, manifest
 * rectangles) and, with `ignore_aa`, pixels that pixelmatch's anti-aliasing
 * test classes as edge antialiasing in either image count as equal.
 * A pair passes when RMS <= tolerance (if tolerance >= 0), there is no
 * opacity mismatch, and diff_pixels <= max_pixels / max_pixels_pct (if set).
 * Different sizes always fail; the sizes come from the headers, before
 * decoding.  Images and video frames over `max_image_pixels`, and videos
 * over `max_video_pixels` decoded in all, are unreadable (exit 2).
 *
 * Videos (MP4, WebM, MKV, AVI, MOV, GIF, APNG: .apng or a PNG with an acTL
 * chunk) are decoded frame by frame; a video passes when every frame
 * passes; its metrics are those of the worst frame.  A different frame size,
 * frame count or frame rate fails.  When frames differ or the counts do, the
 * frames are aligned (compare_align.h): a dropped, duplicated, inserted or
 * offset frame is named in the message and the aligned frames are compared
 * (a second decoding); lengths that no few such edits explain are one line.
 * Every compared frame pair gets its SSIM and PSNR.  CSV, NPZ and JSON files
 * are compared as numbers, column by column (compare_data.h).  Video, SVG and
 * PDF decoding go through
 * compare_codecs.h (a loadable module in the light `pendulum` binary).
 *
 * Files written (diff, report, junit, hashes, baselines) go through afile.h.
 * Before anything is written, the outputs are checked against the inputs
 * (compare_paths.c): an output that is EXPECTED, ACTUAL, the mask or the
 * manifest, or lies inside EXPECTED or ACTUAL, is refused (-EINVAL), and
 * update / generate refuse a destination that a symbolic link takes out of
 * EXPECTED (or the generate directory).  Functions
 * return 0 or a negative code with a one-line message in err.
 */
#ifndef PDC_COMPARE_H
#define PDC_COMPARE_H

#include <stddef.h>
#include "io/pngio.h"

typedef struct pdc_rect {
    int x, y, w, h;                 // px: a region excluded from the comparison
} pdc_rect;

enum { PDC_MAX_RECTS = 16 };        // mask rectangles of one manifest line

typedef struct pdc_settings {
    double      tolerance;      // RMS allowed, 0..255 channel units; 0 exact; < 0 no RMS rule
    int         threshold;      // a pixel differs when its largest channel difference > this
    long        max_pixels;     // differing pixels allowed per image/frame; < 0 no such rule
    double      max_pixels_pct; // the same as a percentage of the pixels; < 0 no such rule
    int         ignore_aa;      // 1: antialiased edge pixels (pixelmatch's test) count as equal
    int         nrect;          // mask rectangles (rect)
    const pdc_rect* rect;       // excluded regions (nrect), not owned
    const char* mask_path;      // mask PNG: its non-black opaque pixels are excluded (NULL: none)
    int         strict;         // 1: files only in ACTUAL (new) fail too
    double      dpi;            // rasterization of SVG and PDF (96: SVG's px is 1 pixel)
    long        max_image_pixels;  // per image / frame / page
    double      max_video_pixels;  // decoded pixels per video, all frames
    int         report_frames;  // differing video frames written to the report (worst ones)
    int         threads;        // video decoder threads; 0 = libavcodec's choice
    int         jobs;           // directories: PNG pairs decoded at once (-j); <= 1 one at a time
    int         verbose;        // 1: the decoders' own warnings too (else our messages only)
    const char* diff_path;      // single pair: write the diff image here (NULL: none)
    const char* report_dir;     // write index.html, report.json and images here (NULL: none)
    const char* manifest;       // tolerances file; NULL: EXPECTED/tolerances if any; "": none
    const char* junit_path;     // JUnit XML file (NULL: none)
    int         update;         // 1: copy new and failing ACTUAL files into EXPECTED
    const char* generate_dir;   // copy every ACTUAL file of a pair here (NULL: none)
    const char* hashes;         // hash library to check against (NULL: none)
    const char* write_hashes;   // hash library to write from ACTUAL (NULL: none)
    // the peers' measures (issue 20; compare_peers.h)
    double      color_threshold; // pixelmatch's threshold 0..1: a pixel differs when its colour
                                 //   distance exceeds it (replaces `threshold`); < 0: off
    int         color_metric;    // PDC_COLOR_OKLAB (pixelmatch 8) or PDC_COLOR_YIQ (<= 7.2)
    int         composite;       // 1: RGBA composited over composite_bg before measuring
    unsigned char composite_bg[3]; // that background, R G B (default white)
    int         png_trns;        // PDC_TRNS_APPLY (PNG spec, default) or PDC_TRNS_MATPLOTLIB (ignored)
    double      min_ssim;        // a pair fails when its SSIM is below this; < 0: no such rule
    long        max_region;      // largest 8-connected region of differing pixels allowed; < 0: none
    // numbers (CSV, NPZ, JSON; compare_data.h), where no manifest data line applies
    double      abs_tol;        // |actual - expected| allowed (default 0)
    double      rel_tol;        // |actual - expected| / |expected| allowed (default 0)
    const char* key;            // key column(s) pairing rows (NULL: t, else run, else the row index)
    int         interpolate;    // 1: different sample grids are compared on the union of the times
    // accepting one change (compare_env.h)
    int         nonly;          // globs of --only (only)
    const char* const* only;    // update / generate copy only the pairs these match (not owned)
    int         accept_argc;    // the command that reruns this comparison (accept_argv)
    const char* const* accept_argv;  // for the accepting command in reports (NULL: none; not owned)
} pdc_settings;

enum { PDC_COLOR_OKLAB = 0, PDC_COLOR_YIQ = 1 };
enum { PDC_TRNS_APPLY = 0, PDC_TRNS_MATPLOTLIB = 1 };

typedef struct pdc_metrics {
    int    width;            // px (of expected; equal to actual's when measured)
    int    height;           // px
    int    depth;            // 8 or 16: the finer depth of the two images
    int    channels;         // 3 or 4: the channels the RMS is taken over (see above)
    double sse;              // sum of squared differences over those channels (0..255 units)
    double rms;              // 0..255
    double psnr;             // dB; INFINITY when identical
    int    max_diff;         // 0..255, over R, G, B, A
    long   diff_pixels;      // pixels with largest channel difference > threshold
    double diff_fraction;    // diff_pixels / (width*height)
    int    max_alpha_diff;   // 0..255
    long   alpha_pixels;     // pixels whose alpha differs
    long   masked_pixels;    // pixels excluded by the mask
    long   aa_pixels;        // differing pixels taken as antialiasing (ignore_aa)
    int    opacity_mismatch; // one image fully opaque, the other not
    int    bbox[4];          // x0, y0, x1, y1 (inclusive) of the differing pixels; -1 if none
    double ssim;             // ffmpeg's ssim filter on luma (compare_peers.h); 1 identical; NAN < 8x8
    int    regions;          // 8-connected regions of differing pixels
    long   region_area;      // pixels of the largest region (0 if none)
    int    region_box[4];    // x0, y0, x1, y1 (inclusive) of the largest region; -1 if none
} pdc_metrics;

typedef enum pdc_kind { PDC_IMAGE, PDC_VIDEO, PDC_VECTOR, PDC_DATA } pdc_kind;  // DATA: CSV, NPZ, JSON (compare_data.h)

typedef enum pdc_status {
    PDC_PASS,      // within the rules
    PDC_DIFFER,    // beyond the rules, or size / frame count / frame rate mismatch
    PDC_MISSING,   // in EXPECTED only: fails
    PDC_NEW,       // in ACTUAL only: fails only with strict
    PDC_ERROR,     // a file could not be read (not a PNG, truncated, too big, not a video)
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
    int         index;       // 0-based, EXPECTED's
    int         index_a;     // ACTUAL's frame paired with it (index unless realigned)
    pdc_metrics m;
} pdc_frame;

typedef struct pdc_pair {
    char*       name;            // relative path ("x.pdf#page=2" for a page); a single pair's ACTUAL name
    char*       expected;        // path (owned)
    char*       actual;          // path (owned)
    pdc_kind    kind;
    int         page;            // PDF page (1-based); 0 otherwise
    pdc_status  status;
    char        message[512];    // why it is not PDC_PASS ("" when it passes)
    int         has_metrics;     // m holds measured values
    pdc_metrics m;               // the image's metrics; a video's worst frame
    // the rules this pair was judged by (settings, or its manifest line)
    double      tolerance;       // < 0: no RMS rule
    long        max_pixels;      // < 0: none
    double      max_pixels_pct;  // < 0: none
    int         threshold;
    int         rule_line;       // manifest line (1-based); 0: the command line's rules
    char*       reason;          // the manifest line's reason (owned, NULL if none)
    int         hash_state;      // 0 no hash library; 1 hash matched; 2 mismatched; 3 not in the library
    char        hash[65];        // SHA-256 of ACTUAL's decoded pixels, hex ("" if none)
    int         generated;       // 1: copied into the --generate directory (the verdict stands)
    int         updated;         // 1: copied into EXPECTED (update) 
    char        warning[256];    // a file read despite a defect (no IEND), "" if none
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
    char*       alignment;       // frames realigned: what happened, in words (owned; NULL in step)
    int         nevent;          // the alignment's events (compare_align.h)
    struct pdc_event* event;     // (nevent, owned)
    int         nq;              // frames with SSIM / PSNR (frames_compared)
    double*     q_ssim;          // SSIM per compared frame (nq; owned)
    double*     q_psnr;          // PSNR per compared frame, dB (nq; owned; INFINITY identical)
    double      ssim_min;        // lowest frame SSIM (1 when none)
    int         ssim_min_frame;  // its index; -1 if none
    // report images (nshot)
    int         nshot;
    pdc_shot*   shot;
    // data files only (CSV, NPZ, JSON)
    struct pdc_data_result* data;  // per-column verdicts (owned, NULL for images and on error)
} pdc_pair;

/* A component of the environment fingerprint that differs (compare_env.h). */
typedef struct pdc_env_change {
    char* component;          // "FreeType" (owned)
    char* expected;           // EXPECTED's version (owned; NULL: absent there)
    char* actual;             // ACTUAL's (owned; NULL: absent there)
} pdc_env_change;

typedef struct pdc_result {
    char*      expected;      // the two paths compared (owned)
    char*      actual;
    int        directories;   // 1 when two directories were walked
    int        strict;        // new files fail
    int        npair;
    pdc_pair*  pair;          // in sorted order of name (npair)
    int        nignored;
    char**     ignored;       // relative paths neither image nor video, and cut loops (owned)
    int        npass, ndiffer, nmissing, nnew, nerror;  // pairs by status
    int        nupdated;      // files copied by update / generate
    double     seconds;       // wall time of the comparison
    // the environment fingerprints (compare_env.h), directories only
    char*      env_expected;  // the file EXPECTED's came from (owned; NULL: none found)
    char*      env_actual;    // ACTUAL's (owned; NULL: none found)
    int        nenv_change;   // components that differ between the two (env_change)
    pdc_env_change* env_change;  // (owned)
    char*      env_stored;    // the environment file update / generate wrote (owned; NULL: none)
} pdc_result;

void pdc_default_settings(pdc_settings* s);

/* Metrics of two RGBA8 images of one size; -EINVAL (m->width/height = expected's) if sizes differ. */
int  pdc_image_metrics(const pdr_image* expected, const pdr_image* actual, int threshold,
                       pdc_metrics* m);
/* The same under all of s's pixel rules (threshold, depth 8/16, mask, ignore_aa);
 * mask is an image of the same size or NULL. */
int  pdc_measure(const pdr_image* expected, const pdr_image* actual, const pdc_settings* s,
                 const pdr_image* mask, pdc_metrics* m);
/* 1 if m passes the rules of s, else 0 with the first failed rule in why. */
int  pdc_metrics_pass(const pdc_metrics* m, const pdc_settings* s, char* why, size_t whylen);
/* Opaque RGBA8 image of expected's size: pixels differing by more than threshold in
 * magenta, the rest a faded grey copy of expected (30 % of its contrast, over white). */
int  pdc_diff_image(const pdr_image* expected, const pdr_image* actual, int threshold,
                    pdr_image* out);

/* Compares two paths (both images, both videos or both directories; a file's
 * kind is its PNG signature, else its extension).  expected may be NULL with
 * s->hashes set: ACTUAL is checked against the hash library alone.  Returns 0
 * when the comparison ran (verdicts in res, even if pairs differ or are
 * unreadable), or a negative code for a missing path, mismatched kinds, a bad
 * manifest or an unwritable output.  res must be freed with
 * pdc_result_free() either way. */
int  pdc_compare(const char* expected, const char* actual, const pdc_settings* s,
                 pdc_result* res, char* err, size_t errlen);
/* 0 all pass, 1 some pair differs or is missing (or new, if strict), 2 some file unreadable. */
int  pdc_result_exit_code(const pdc_result* res);
/* The result as JSON text, valid UTF-8 (malloc'd, free() it); NULL when out of memory. */
char* pdc_result_json(const pdc_result* res, const pdc_settings* s);
/* index.html and report.json in s->report_dir (pdc_compare calls this). */
int  pdc_write_report(const pdc_result* res, const pdc_settings* s, char* err, size_t errlen);
/* JUnit XML of the result at path (pdc_compare calls this for s->junit_path). */
int  pdc_write_junit(const pdc_result* res, const pdc_settings* s, const char* path,
                     char* err, size_t errlen);
void pdc_result_free(pdc_result* res);

const char* pdc_status_name(pdc_status st);   // "pass", "differ", "missing", "new", "error"
/* 1 if the name ends in .mp4, .mkv, .webm, .avi, .mov, .gif, .apng (any case). */
int  pdc_is_video_name(const char* name);
/* 1 if path is a PNG file with an acTL chunk before its image data (an APNG). */
int  pdc_is_apng_file(const char* path);
int  pdc_is_png_name(const char* name);
/* 1 if the name ends in .svg or .pdf (any case). */
int  pdc_is_vector_name(const char* name);

/* s as valid UTF-8: each byte of an invalid sequence becomes U+FFFD (malloc'd). */
char* pdc_utf8_clean(const char* s);

#endif
