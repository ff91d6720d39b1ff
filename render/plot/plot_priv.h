/* plot_priv — the plot layer's internals shared by its files: plot.c (the
 * builder), plot_layout.c (ranges, ticks, boxes), plot_draw.c (mapping and
 * drawing), plot_legend.c (legends) and plot_image.c (heatmaps, coloured
 * lines, colorbars).  Not part of the contract: nothing outside
 * render/plot*.c includes it. */
#ifndef PDP_PLOT_PRIV_H
#define PDP_PLOT_PRIV_H

#include "plot/plot.h"
#include "plot/plot_image.h"

typedef enum kind { K_LINE, K_STEP, K_VLINES, K_IMAGE, K_CLINE, K_POINTS } kind;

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

/* plot.c: the builder */
void    pdp__fail(pdp_figure* f, int r);  // records the first error (sticky status)
series* pdp__add_series(pdp_panel* p, kind k, const double* x, const double* y, int n,
                        const char* label, const pdp_style* st);

/* plot_layout.c: sizes, ranges, ticks and boxes from measured text */
pdr_text_box pdp__measure(pdp_figure* f, const char* m, double size);
/* The panel's note line: the caller's notes, then the layout's own. */
void    pdp__note_text(const pdp_panel* p, char* buf, size_t n);
/* Fills the metrics, x range and ticks, and every panel's box and ticks. */
void    pdp__layout(pdp_figure* f);

/* plot_draw.c: data to px and the strokes and text of a laid-out figure */
double  pdp__map_x(const pdp_figure* f, const pdp_panel* p, double v);
double  pdp__map_y(const pdp_panel* p, double v);
/* Liang-Barsky: clips the segment to r (x0, y0, x1, y1); returns 0 when
 * nothing is left, else the parameters of the kept part in *ta, *tb. */
int     pdp__clip_segment(const double r[4], double x0, double y0, double x1, double y1,
                          double* ta, double* tb);
/* The vertices a series is drawn through, in px (*nv of them, *X and *Y
 * malloc'd); 0 or -ENOMEM. */
int     pdp__series_vertices(const pdp_figure* f, const pdp_panel* p, const series* s,
                             double** X, double** Y, int* nv);
void    pdp__text(pdp_figure* f, cairo_t* cr, const char* m, double size, double x, double y,
                  double ax, double ay, double angle);
void    pdp__set_color(cairo_t* cr, uint32_t c, double alpha);
void    pdp__stroke_style(pdp_figure* f, cairo_t* cr, const pdp_style* st);

/* plot_legend.c: the legend inside a panel's axes box */
/* Whether the panel's legend fits its box; *entries = its entry count. */
int     pdp__legend_fits(pdp_figure* f, const pdp_panel* p, int* entries);
/* Draws it where it hides the least data and records legend_box. */
void    pdp__draw_legend(pdp_figure* f, cairo_t* cr, pdp_panel* p);

/* plot_image.c: heatmaps, coloured lines and colorbars */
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
