/* compare_manifest — per-file rules of a golden directory (EXPECTED/tolerances).
 *
 * One rule a line; '#' at the start of a line makes it a comment, blank lines
 * are skipped:
 *
 *     PATTERN  RMS  [PIXELS]  [threshold=T] [aa=0|1] [mask=X,Y,W,H]...  [REASON...]
 *
 * and the peers' keys (issue 20): color=T|off (pixelmatch's colour
 * distance), metric=oklab|yiq, composite=0|1|COLOR, trns=apply|matplotlib,
 * ssim=S (lowest SSIM), region=N (largest region of differing pixels).
 *
 * PATTERN is a shell glob matched against the relative path (fnmatch
 * without flags: `*` also matches `/`); the first matching line wins.  RMS is
 * the tolerance (0..255) or `-` for no RMS rule; PIXELS is a pixel budget, N
 * or P%, or `-` (none, the default).  Options follow as key=value: the
 * per-pixel threshold, anti-aliasing tolerance, and up to PDC_MAX_RECTS mask
 * rectangles.  Everything after is the reason, shown in reports.  A bad line
 * fails the whole comparison (exit 2) naming the file, line and value.
 * Lines whose second token is columns=, keys=, abs=, rel=, ignore= or key=
 * are rules for data files (CSV, NPZ, JSON), kept apart in drule and
 * matched per file and column (compare_manifest_data.c).
 */
#ifndef PDC_COMPARE_MANIFEST_H
#define PDC_COMPARE_MANIFEST_H

#include "compare/compare.h"
#include "compare/compare_data.h"

typedef struct pdc_rule {
    char*    pattern;        // glob (owned)
    int      line;           // 1-based line in the file
    double   tolerance;      // < 0: no RMS rule
    long     max_pixels;     // < 0: none
    double   max_pixels_pct; // < 0: none
    int      threshold;      // < 0: the command line's
    int      ignore_aa;      // < 0: the command line's
    int      nrect;
    pdc_rect rect[PDC_MAX_RECTS];
    char*    reason;         // (owned, NULL if none)
    // issue 20's keys; each "unset" takes the command line's
    double   color_threshold; // color=T (0..1); < -1.5 unset, -1 color=off
    int      color_metric;   // metric=oklab|yiq; < 0 unset
    int      composite;      // composite=0|1|COLOR; < 0 unset
    unsigned char composite_bg[3]; // its colour when composite=COLOR
    int      png_trns;       // trns=apply|matplotlib; < 0 unset
    double   min_ssim;       // ssim=S (0..1); < -1.5 unset
    long     max_region;     // region=N; < -1 unset
} pdc_rule;

/* "white", "black", "#RRGGBB" or "RRGGBB" into rgb; -1 if it is none of them. */
int  pdc_parse_color(const char* s, unsigned char rgb[3]);

typedef struct pdc_manifest {
    char*     path;          // file read (owned)
    int       nrule;
    pdc_rule* rule;          // in file order (nrule)
    int       ndrule;        // data lines (compare_data.h: columns=, keys=, abs=, rel=...)
    pdc_drule* drule;        // in file order (ndrule)
} pdc_manifest;

/* Reads path; -ENOENT (nothing in err) if it does not exist. */
int  pdc_manifest_load(const char* path, pdc_manifest* m, char* err, size_t errlen);
/* The first rule whose pattern matches name, or NULL. */
const pdc_rule* pdc_manifest_match(const pdc_manifest* m, const char* name);
/* s with r's rules in place of its own (s->rect points into r). */
void pdc_manifest_apply(const pdc_rule* r, pdc_settings* s);
void pdc_manifest_free(pdc_manifest* m);
/* compare_manifest_data.c: a data line appended to m->drule; frees them all. */
int  pdc_manifest_add_drule(pdc_manifest* m, char* s, const char* path, int line, char* err,
                            size_t errlen);
void pdc_manifest_free_drules(pdc_manifest* m);

#endif
