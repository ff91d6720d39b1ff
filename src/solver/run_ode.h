/* run_ode — pd_run() for the ODE family (ode-projection, minimal).
 *
 * Same contract as pd_run() (run.h): consistent start in ha-index1's layout
 * in, states at every requested time out in that layout (NaN where the
 * formulation has nothing), torque-switch and right-angle events, partial
 * data and where/why on failure.  ode-projection integrates z = (q, u),
 * minimal (theta, omega); method bdf is CVODE BDF (Newton, dense difference
 * Jacobian; for ode-projection with CVodeSetProjFn), adams CVODE Adams
 * (fixed-point iteration; minimal only), erk ARKODE's explicit
 * Dormand-Prince 5(4) (for ode-projection projected after every accepted
 * step through the post-step hook).  With friction the work done against
 * it is one more component of z, under the same error control.
 */
#ifndef PD_RUN_CVODE_H
#define PD_RUN_CVODE_H

#include "solver/run.h"

int pd_run_cvode(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
                 int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
                 pd_run_data* rd);

#endif
