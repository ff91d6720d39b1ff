/* plot_image — heatmaps, colour-mapped lines and colorbars on plot panels.
 *
 * A panel has one colour scale (pdp_colorscale): a colour map, a linear or
 * log norm and a range, by default the finite range of the values of the
 * panel's images and coloured lines.  Values outside the range take the end
 * colours; NaN (and, on a log norm, non-positive) values take nan_color.
 *
 * An image is a grid of nx x ny cells of equal size covering the extents
 * [x0, x1] x [y0, y1] (row 0 at y0); a panel with an image has tight axes
 * (its extents, no margins) unless limits are set.  Cells are drawn
 * nearest-neighbour when they are larger than a pixel and box-filtered when
 * smaller.  When some cells are NaN, a swatch of nan_color with the image's
 * nan_label ("NaN" by default) is a legend entry: under the colorbar when
 * the panel has one, else in the ordinary legend.  Images are for linear
 * axes (a log y axis would stretch rows unevenly).
 *
 * A coloured line is a polyline whose segments take the colour of the mean
 * of their end values (an x-y path coloured by time).  Its legend handle is
 * the map's middle colour.
 *
 * A colorbar sits right of the axes box with ticks, labels and a rotated
 * "label [units]"; the space comes out of the shared axes width.  Drawing
 * is deterministic: same data, same bytes.
 */
#ifndef PDP_PLOT_IMAGE_H
#define PDP_PLOT_IMAGE_H

#include <stdint.h>

#include "plot/colormap.h"
#include "plot/plot.h"

typedef struct pdp_colorscale {
    pdp_colormap cmap;       // colour map
    pdp_scale    scale;      // linear or log norm
    double       lo, hi;     // value range; NaN = the data's
    uint32_t     nan_color;  // 0xRRGGBB of NaN / left-out values
} pdp_colorscale;

/* viridis, linear, the data's range, NaN in light grey (#c8c8c8). */
void pdp_colorscale_default(pdp_colorscale* c);
/* Replaces the panel's colour scale (lo < hi when both given, lo > 0 on log). */
void pdp_panel_set_colorscale(pdp_panel* p, const pdp_colorscale* c);

/* z: ny rows of nx values (z[j * nx + i] is cell i of row j), copied;
 * ext = { x0, x1, y0, y1 } finite with x0 != x1, y0 != y1.  nan_label
 * (markup) names the NaN cells in the legend, NULL = "NaN". */
void pdp_panel_image(pdp_panel* p, const double* z, int nx, int ny, const double ext[4],
                     const char* nan_label);
/* x, y, c: n points and their colour values, copied.  label/st as
 * pdp_panel_line (st's colour is ignored). */
void pdp_panel_cline(pdp_panel* p, const double* x, const double* y, const double* c, int n,
                     const char* label, const pdp_style* st);
/* A colorbar of the panel's colour scale; label and units are markup, either
 * may be NULL ("label [units]"). */
void pdp_panel_colorbar(pdp_panel* p, const char* label, const char* units);

/* After drawing: 1 with the bar's box (px) and ticks of panel i, 0 when the
 * panel has no colorbar, -EINVAL before drawing. */
int  pdp_figure_colorbar(const pdp_figure* f, int i, double box[4], pdp_ticks* ct);
/* The colour panel i gives value v after drawing (its scale and range). */
uint32_t pdp_panel_value_color(const pdp_figure* f, int i, double v);

#endif
