/* plot_priv — the plot layer's internals shared by plot.c (panels, lines,
 * layout) and plot_image.c (heatmaps, coloured lines, colorbars).  Not
 * part of the contract: nothing outside render/plot*.c includes it. */
#ifndef PDP_PLOT_PRIV_H
#define PDP_PLOT_PRIV_H

#include "plot.h"
#include "plot_image.h"

typedef enum kind { K_LINE, K_STEP, K_VLINES, K_IMAGE, K_CLINE } kind;

typedef struct series {
    kind      kind;
    pdp_step  where;
    int       n;       // samples
    double*   x;       // (n)
    double*   y;       // (n); NULL for vertical lines
    char*     label;   // markup, or NULL
    pdp_style st;      // colour resolved
    /* K_IMAGE: x, y hold the extents (n = 2); K_CLINE: c the values */
    double*   z;       // cell values, row-major, row 0 at y[0] (nx * ny)
    int       nx, ny;  // cells
    long      nnan;    // non-finite cells
    double*   c;       // colour values of a K_CLINE (n)
} series;

struct pdp_panel {
    pdp_figure* fig;
    char*       title;         // markup or NULL
    char*       ylabel;        // markup or NULL
    char*       note;          // caller's notes joined, or NULL
    pdp_scale   yscale;
    int         fixed_y;       // ylo/yhi given
    double      ylo, yhi;
    int         nyt;           // fixed ticks
    double*     ytv;           // (nyt)
    char**      ytl;           // (nyt)
    pdp_legend  legend;
    int         nseries, cap;
    series*     s;             // (nseries)
    int         ncolor;        // automatic colours handed out
    long        nonfinite;     // samples left out for NaN/Inf
    /* layout */
    double      box[4];        // axes box x, y, w, h
    double      above;         // height of the title area over the box
    double      row2;          // height of the corner/note row under the title, 0 = shared
    double      legend_box[4]; // x, y, w, h of the drawn legend; w = 0 when none
    pdp_ticks   yt;
    long        zeros, negatives;  // left out on a log axis
    char        autonote[160];
    pdp_colorscale cs;          // colour mapping of images and coloured lines
    int         cbar;           // a colorbar is drawn right of the box
    char*       cbar_label;     // markup or NULL
    double      clo, chi;       // colour range in use (layout)
    pdp_ticks   ct;             // colorbar ticks (layout)
    double      cbar_box[4];    // x, y, w, h of the bar (layout)
};

struct pdp_figure {
    pdr_text*           text;      // borrowed
    pdp_figure_settings s;         // strings owned
    int                 status;    // first error
    long                nonfinite;
    int                 npanel, cap;
    pdp_panel**         p;         // (npanel)
    int                 fixed_x;
    double              xlo, xhi;
    pdp_ticks           xt;
    int                 laid_out;
    /* metrics, px */
    double pt, font, tfont, nfont, pad, tick, tickpad, lab_h;
    double header;                 // title and alert height
};

/* plot.c helpers for plot_image.c */
void    pdp__fail(pdp_figure* f, int r);
series* pdp__add_series(pdp_panel* p, kind k, const double* x, const double* y, int n,
                        const char* label, const pdp_style* st);
double  pdp__map_x(const pdp_figure* f, const pdp_panel* p, double v);
double  pdp__map_y(const pdp_panel* p, double v);
pdr_text_box pdp__measure(pdp_figure* f, const char* m, double size);
void    pdp__text(pdp_figure* f, cairo_t* cr, const char* m, double size, double x, double y,
                  double ax, double ay, double angle);
void    pdp__set_color(cairo_t* cr, uint32_t c, double alpha);
void    pdp__stroke_style(pdp_figure* f, cairo_t* cr, const pdp_style* st);

/* plot_image.c hooks called by plot.c */
void    pdp__panel_init_colors(pdp_panel* p);
void    pdp__series_free(series* s);
void    pdp__panel_free_colors(pdp_panel* p);
int     pdp__panel_has_image(const pdp_panel* p);
/* Colour ranges and colorbar ticks for axes of height ah; returns the width
 * the widest colorbar column needs right of the boxes (0 when none). */
double  pdp__colorbar_reserve(pdp_figure* f, double ah);
/* Whether a series is an entry of the panel's ordinary legend. */
int     pdp__in_legend(const pdp_panel* p, const series* s);
void    pdp__draw_image(pdp_figure* f, cairo_t* cr, const pdp_panel* p, const series* s);
void    pdp__draw_cline(pdp_figure* f, cairo_t* cr, const pdp_panel* p, const series* s);
/* A legend handle of an image entry: a swatch of the NaN colour. */
void    pdp__draw_swatch(pdp_figure* f, cairo_t* cr, const pdp_panel* p, double x, double y,
                         double w, double h);
void    pdp__draw_colorbar(pdp_figure* f, cairo_t* cr, pdp_panel* p);

#endif
