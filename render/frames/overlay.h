/* overlay — Cairo/Pango annotations composited over an animation frame.
 *
 * An overlay is made once per animation for a fixed data window: it lays out
 * an axes box (ticks, tick labels, axis labels) with the plot layer's font
 * and tick rules, and tells the GL scene which pixel rectangle that box
 * covers so the chain is drawn in the same data coordinates.  Per frame,
 * pdr_overlay_draw() composites the static axes plus a title line over an
 * RGBA8 frame (rows top-down).  One overlay must not be used by two threads
 * at once; make one per worker.
 */
#ifndef PDR_OVERLAY_H
#define PDR_OVERLAY_H

#include <stdint.h>

typedef struct pdr_overlay pdr_overlay;

typedef struct pdr_overlay_settings {
    int         width, height;          // frame size, px
    double      xmin, xmax, ymin, ymax; // data window of the axes box
    const char* xlabel;                 // Pango markup, may be NULL
    const char* ylabel;                 // Pango markup, may be NULL
    double      font_px;                // base font size, px (0 = from height)
    const char* font_file;              // the font's file (required)
} pdr_overlay_settings;

int  pdr_overlay_create(pdr_overlay** ov, const pdr_overlay_settings* s);
/* The axes box in frame pixels, origin top-left: x, y, width, height. */
void pdr_overlay_box(const pdr_overlay* ov, int* x, int* y, int* w, int* h);
/* Composites axes and title (Pango markup) over rgba (straight alpha, opaque frame). */
int  pdr_overlay_draw(pdr_overlay* ov, uint8_t* rgba, int stride, const char* title);
void pdr_overlay_destroy(pdr_overlay* ov);

#endif
