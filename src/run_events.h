/* run_events — what both integrator families (run.c: IDA; run_cvode.c:
 * CVODE/ARKODE) watch and record: the root functions (torque direction per
 * joint, right angles with a spring, link flips on request) and the run's
 * event list.
 *
 * Root functions are laid out as [h_j (njoint)] [r_j . r_{j+1} (njoint, with
 * a spring)] [x_i (nlink, with flips)].  Values within a noise band of zero,
 * relative to each function's scale, count as positive: a root function that
 * sits at zero up to rounding (links parallel or folded back) otherwise makes
 * the root finders refuse the run ("root found at and very near") or search
 * for ever.  A real crossing is then found once, where the function leaves
 * the band on the negative side, a time offset of band / |slope|.
 */
#ifndef PD_RUN_EVENTS_H
#define PD_RUN_EVENTS_H

#include "model.h"
#include "run.h"

/* Number of root functions for this model and choice. */
int  pd_run_nroots(const pd_model* m, int has_spring, int flips);
/* The root functions at link vectors q (nq) into g (pd_run_nroots). */
void pd_run_roots(const pd_model* m, int has_spring, int flips, const double* q, double* g);
/* Appends an event.  0 or PD_ERR_NOMEM. */
int  pd_run_add_event(pd_run_data* rd, double t, int joint, int kind, int dir);

#endif
