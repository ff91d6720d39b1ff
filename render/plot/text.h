/* text — one font, loaded by file, measured and drawn through Pango.
 *
 * A pdr_text owns a private fontconfig configuration that knows exactly one
 * font file, a Pango font map over it and a Pango context with fixed font
 * options (no hinting, no hinted metrics, grayscale antialiasing, unrounded
 * glyph positions).  So text looks and measures the same on every machine,
 * at every scale and on every surface type, whatever fonts are installed.
 * Strings are Pango markup (<sub>, <sup>, <i>, <b>, <span ...>); markup that
 * does not parse is drawn as plain text and counted (pdr_text_bad_markup()).
 * Sizes and coordinates are in the cairo_t's user units (the plot layer uses
 * pixels).  A pdr_text is not thread-safe: make one per thread.
 */
#ifndef PDR_TEXT_H
#define PDR_TEXT_H

#include <cairo.h>
#include <stddef.h>

typedef struct pdr_text pdr_text;

/* Logical extents of a laid-out string. */
typedef struct pdr_text_box {
    double w, h;       // width and height of the logical rectangle
    double baseline;   // from the top of the rectangle to the first baseline
} pdr_text_box;

/* font_file: the font's file (the caller chooses it; render/ knows no
 * default).  Returns 0, -EINVAL (NULL), -ENOENT (file not loadable as a
 * font), -ENOMEM or -EIO; err names the file. */
int  pdr_text_create(pdr_text** t, const char* font_file, char* err, size_t errlen);
void pdr_text_destroy(pdr_text* t);
/* The font file to create texts with: file itself when
 * it loads, else the file of fontconfig's match for family among the
 * system's fonts — which makes output depend on the machine.  Returns 0
 * (file loads), 1 (fallback used) or -ENOENT (neither); used and
 * used_family (may be NULL) receive the file and its family name. */
int  pdr_text_font_resolve(const char* file, const char* family, char* used, size_t usedlen,
                           char* used_family, size_t famlen);
/* Releases fontconfig's, Pango's and Cairo's process-wide caches so a leak
 * checker sees a clean exit.  Call once, at exit, after every pdr_text (and
 * everything drawn with one) is destroyed. */
void pdr_text_release_globals(void);
/* The family name read from the font file, e.g. "DejaVu Sans". */
const char* pdr_text_family(const pdr_text* t);

int  pdr_text_measure(pdr_text* t, const char* markup, double size, pdr_text_box* box);
/* Draws with cr's current source so that the point (ax, ay) of the logical
 * rectangle (fractions: 0 left/top, 0.5 centre, 1 right/bottom) lands on
 * (x, y), the text turned by angle radians about that point (negative =
 * counter-clockwise on screen).  Lines of multi-line text are aligned like
 * the anchor: left, centred or right. */
int  pdr_text_draw(pdr_text* t, cairo_t* cr, const char* markup, double size,
                   double x, double y, double ax, double ay, double angle);
/* Wrapped to lines of at most `width` (at word, else character boundaries),
 * left-aligned, drawn from the top-left corner (x, y).  *height (may be NULL)
 * receives the height taken. */
int  pdr_text_measure_wrap(pdr_text* t, const char* markup, double size, double width,
                           pdr_text_box* box);
int  pdr_text_draw_wrap(pdr_text* t, cairo_t* cr, const char* markup, double size,
                        double x, double y, double width, double* height);
/* Strings that were drawn as plain text because their markup did not parse. */
int  pdr_text_bad_markup(const pdr_text* t);

/* s with <, >, & and quotes escaped for markup; free() it.  NULL on ENOMEM. */
char* pdr_text_escape(const char* s);

#endif
