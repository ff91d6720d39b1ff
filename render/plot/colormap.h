/* colormap — perceptually uniform colour maps for heatmaps and colorbars.
 *
 * The maps are matplotlib's 256-entry tables (viridis, magma, inferno,
 * plasma by Smith & van der Walt, cividis by Nuñez et al., all CC0),
 * rounded to 8 bits.  A value t in [0, 1] picks entry floor(256 t), clamped
 * to the table, as matplotlib does: no interpolation, so a colour is a pure
 * function of t and figures stay byte-identical.
 */
#ifndef PDP_COLORMAP_H
#define PDP_COLORMAP_H

#include <stdint.h>

typedef enum pdp_colormap {
    PDP_CMAP_VIRIDIS,
    PDP_CMAP_MAGMA,
    PDP_CMAP_INFERNO,
    PDP_CMAP_PLASMA,
    PDP_CMAP_CIVIDIS,
    PDP_CMAP_COUNT,
} pdp_colormap;

#define PDP_CMAP_SIZE 256  // entries of each table

/* 0xRRGGBB of t in [0, 1] (clamped); NaN gives the middle colour. */
uint32_t    pdp_colormap_color(pdp_colormap m, double t);
/* Entry i of the table, 0 <= i < PDP_CMAP_SIZE (clamped). */
uint32_t    pdp_colormap_entry(pdp_colormap m, int i);
/* The table index of t, as pdp_colormap_color() uses it. */
int         pdp_colormap_index(double t);
/* "viridis", ... */
const char* pdp_colormap_name(pdp_colormap m);
/* The map of that name, or -1. */
int         pdp_colormap_by_name(const char* name);

#endif
