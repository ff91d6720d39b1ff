/* figure_path — the masses' paths in the plane: figures/path.{png,svg,pdf}
 * of one run, and the overlay of several runs for `pendulum plot`.
 *
 * Every mass's absolute path (X_i, Y_i) in m, equal aspect (one metre is as
 * long across as up), the pivot marked.  One run: each path coloured by
 * time (viridis) with a colorbar "time [s]", the outer mass drawn widest.
 * Several runs: one colour per run (the tab10 cycle) with its label in the
 * legend, the inner masses lighter.  Paths of more than MAX_PATH_POINTS
 * samples are drawn from every k-th sample (the last one kept).
 */
#ifndef PD_FIGURE_PATH_H
#define PD_FIGURE_PATH_H

#include "plot/plot.h"

typedef struct pd_path_run {
    const char*          label;  // legend text (plain, escaped here); NULL for a single run
    int                  n;      // samples
    int                  nlink;  // masses
    const double*        t;      // s (n)
    const double* const* X;      // m, (nlink) columns of n
    const double* const* Y;      // m, (nlink) columns of n
} pd_path_run;

/* Builds the figure (settings give size, dpi, alert; title and labels are
 * set here) and fixes its limits for equal aspect.  0 or a negative code. */
int pd_path_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs,
                   const pd_path_run* runs, int nrun);

#endif
