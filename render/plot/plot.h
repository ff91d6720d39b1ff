/* plot — figures of stacked panels sharing one x axis, over Cairo + Pango.
 *
 * A figure holds panels top to bottom; each panel is one axes box with its
 * own y axis (linear or log) and series: lines, step lines and vertical
 * marker lines.  The x axis is shared: its tick labels and label appear
 * under the bottom panel only.  Data are copied when added; lines of more
 * than 16384 samples with ordered x are thinned to the samples that shape
 * them (min/max per bucket, some 10^4 points), step series to their corners,
 * so figures of millions of samples stay small and fast.  Text is Pango
 * markup drawn with the figure's pdr_text (one font, loaded by file).
 *
 * Everything is laid out from measured text: margins from tick-label
 * widths, gaps from line heights, panel heights from what is left.  Sizes of
 * text and lines are in points (font_pt, line_pt) and the figure is `width`
 * x `height` px at `dpi`, so a figure looks the same at any resolution.
 *
 * Bad data do not stop a figure: NaN/Inf samples leave a gap in their line,
 * non-positive values on a log axis are left out, and each panel says so in
 * a small note ("3 non-finite values left out"); pdp_figure_nonfinite()
 * counts them for the caller's warnings.  Builder calls record the first
 * error in a sticky status (Cairo style), reported by pdp_figure_status()
 * and by drawing.
 *
 * Heatmaps, lines coloured by a value and colorbars: render/plot/plot_image.h.
 */
#ifndef PDP_PLOT_H
#define PDP_PLOT_H

#include <cairo.h>
#include <stddef.h>
#include <stdint.h>

#include "plot/canvas.h"
#include "plot/text.h"
#include "plot/ticks.h"

typedef struct pdp_figure pdp_figure;
typedef struct pdp_panel  pdp_panel;

typedef struct pdp_figure_settings {
    double      width, height;  // px
    double      dpi;            // px per inch
    double      font_pt;        // tick labels, axis labels, legends
    double      title_pt;       // figure and panel titles
    double      line_pt;        // default width of series lines
    const char* title;          // above all panels (markup), may be NULL
    const char* alert;          // red line under the title (markup), may be NULL
    const char* xlabel;         // under the bottom panel (markup), may be NULL
    const char* software;       // PNG Software / PDF Creator of written files, may be NULL
} pdp_figure_settings;

/* 800 x 600 px at 100 dpi, 10 pt text, 12 pt titles, 1.5 pt lines. */
void pdp_figure_default_settings(pdp_figure_settings* s);

#define PDP_COLOR_AUTO 0xFFFFFFFFu  // the panel's next colour of the cycle

typedef struct pdp_style {
    uint32_t color;     // 0xRRGGBB or PDP_COLOR_AUTO
    double   width_pt;  // line width, pt; 0 = the figure's line_pt
    double   alpha;     // opacity, 0..1
    int      dashed;    // 0 solid, 1 dashed
} pdp_style;

/* Automatic colour, default width, opaque, solid. */
void     pdp_style_default(pdp_style* st);
/* The colour cycle (matplotlib's tab10): #1f77b4, #ff7f0e, #2ca02c, ... */
uint32_t pdp_cycle_color(int i);

typedef enum pdp_step {
    PDP_STEP_PRE,   // y[i] holds on (x[i-1], x[i]]
    PDP_STEP_POST,  // y[i] holds on [x[i], x[i+1])
    PDP_STEP_MID,   // changes halfway between samples
} pdp_step;

typedef enum pdp_legend {
    PDP_LEGEND_BEST,  // the corner (or edge middle) covering the least data
    PDP_LEGEND_NONE,
} pdp_legend;

/* text is borrowed and must outlive the figure.  Returns 0, -EINVAL or -ENOMEM. */
int  pdp_figure_create(pdp_figure** f, pdr_text* text, const pdp_figure_settings* s);
void pdp_figure_destroy(pdp_figure* f);
/* 0, or the first error of a builder call (-EINVAL, -ENOMEM). */
int  pdp_figure_status(const pdp_figure* f);
/* Non-finite samples left out of all series so far. */
long pdp_figure_nonfinite(const pdp_figure* f);
/* Fixes the shared x range (default: the data's, with margins). */
void pdp_figure_set_xlimits(pdp_figure* f, double lo, double hi);

/* The new bottom panel; NULL on failure (status set). Owned by the figure. */
pdp_panel* pdp_figure_add_panel(pdp_figure* f);
void pdp_panel_set_title(pdp_panel* p, const char* markup);
void pdp_panel_set_ylabel(pdp_panel* p, const char* markup);
void pdp_panel_set_yscale(pdp_panel* p, pdp_scale scale);
void pdp_panel_set_ylimits(pdp_panel* p, double lo, double hi);
/* Fixed y ticks instead of automatic ones; labels are markup. */
void pdp_panel_set_yticks(pdp_panel* p, int n, const double* v, const char* const* labels);
void pdp_panel_set_legend(pdp_panel* p, pdp_legend where);
/* A small note right-aligned above the axes (markup); notes accumulate. */
void pdp_panel_add_note(pdp_panel* p, const char* markup);

/* Series; label (markup) NULL keeps a series out of the legend; st NULL =
 * pdp_style_default().  n may be 0. */
void pdp_panel_line(pdp_panel* p, const double* x, const double* y, int n,
                    const char* label, const pdp_style* st);
void pdp_panel_step(pdp_panel* p, const double* x, const double* y, int n, pdp_step where,
                    const char* label, const pdp_style* st);
/* Unconnected dots at (x[i], y[i]), st's width their diameter (a scatter,
 * e.g. a Poincare section); never thinned. */
void pdp_panel_points(pdp_panel* p, const double* x, const double* y, int n,
                      const char* label, const pdp_style* st);
/* Vertical lines across the panel at x[0..n). */
void pdp_panel_vlines(pdp_panel* p, const double* x, int n, const char* label,
                      const pdp_style* st);

/* Lays out and draws the figure with its top-left corner at the user-space
 * origin of cr, one user unit per px.  Returns the sticky status, or for a
 * cr in an error state afterwards -EIO (a write error) or -ENOMEM. */
int  pdp_figure_draw(pdp_figure* f, cairo_t* cr);
/* Draws into a new file (render/plot/canvas.h).  Returns 0 or a negative code with err set. */
int  pdp_figure_write(pdp_figure* f, const char* path, pdr_format fmt, char* err, size_t errlen);
/* Size and resolution, for placing the figure on a page. */
void pdp_figure_size(const pdp_figure* f, double* width, double* height, double* dpi);

/* After drawing: the axes box of panel i (px: x, y, w, h) and its ticks. */
int  pdp_figure_axes(const pdp_figure* f, int i, double box[4], pdp_ticks* xt, pdp_ticks* yt);
/* After drawing: 1 and the legend box of panel i (px), or 0 when it has none. */
int  pdp_figure_legend(const pdp_figure* f, int i, double box[4]);

#endif
