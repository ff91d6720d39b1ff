/* figure_tangent — the figures of the tangent dynamics (issue 19):
 * figures/sensitivity.{png,svg,pdf}: |dq/dp| (the Euclidean norm over every
 * position component x<i>, y<i>) against time, log scale, one line per
 * parameter of [analysis] sensitivities; figures/lyapunov.{png,svg,pdf}:
 * the largest Lyapunov exponent (Benettin) and the FTLE over [t0, t] as
 * they converge with t.  Each is written only when its data exist.
 */
#ifndef PD_FIGURE_TANGENT_H
#define PD_FIGURE_TANGENT_H

#include <stddef.h>

#include "data/sensitivity.h"
#include "scenario/scenario.h"
#include "solver/run.h"

typedef struct pd_tangent_figures_input {
    const pd_sens_table* sens;      // sensitivities (nparam 0: no sensitivity figure)
    const pd_run_data*   run;       // lyap_hist when lyapunov
    int                  lyapunov;  // draw figures/lyapunov
    const char*          font_file;
} pd_tangent_figures_input;

/* Into <outdir>/figures/ (which exists), in formats (enum pd_format bits).
 * 0, PD_ERR_INPUT, PD_ERR_OUTPUT, PD_ERR_NOMEM or PD_ERR_RENDER with err set. */
int pd_tangent_figures_write(const pd_tangent_figures_input* in, const pd_scenario_figures* fig,
                             unsigned formats, const char* outdir, char* err, size_t errlen);

#endif
