/* run_events — what both integrator families (run_ida.c: IDA; run_ode.c:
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
 * The drivers also share the checks and bookkeeping of their output loop.
 */
#ifndef PD_RUN_EVENTS_H
#define PD_RUN_EVENTS_H

#include "model/model.h"
#include "solver/run.h"

/* Number of root functions for this model and choice. */
int  pd_run_nroots(const pd_model* m, int has_spring, int flips);
/* The root functions at link vectors q (nq) into g (pd_run_nroots). */
void pd_run_roots(const pd_model* m, int has_spring, int flips, const double* q, double* g);
/* Appends an event.  0 or PD_ERR_NOMEM. */
int  pd_run_add_event(pd_run_data* rd, double t, int joint, int kind, int dir);
/* Every stream time within [t0, tf] and in order: a time the integrator
 * cannot reach would never be delivered, and the output loop would wait for
 * it for ever.  0, or PD_ERR_INPUT with rd->message set. */
int  pd_run_check_streams(const pd_run_settings* s, int nstream, const pd_run_stream* streams,
                          pd_run_data* rd);
/* Root finding only sees crossings: joints already past 90 degrees at the
 * start (y0, ny) are recorded at t0.  0 or PD_ERR_NOMEM. */
int  pd_run_start_events(const pd_model* m, double t0, const double* y0, pd_run_data* rd);
/* The next requested time over all streams (next: per stream, the first
 * not yet delivered), at most tf; INFINITY when all are delivered. */
double pd_run_next_time(const pd_run_settings* s, int nstream, const pd_run_stream* streams,
                        const int* next);
/* Records a stop by the cancel flag at time t; returns PD_ERR_INTERRUPTED. */
int  pd_run_interrupted(pd_run_data* rd, double t);
/* A SUNDIALS error handler's report, kept as the run's message: errors
 * (code < 0) replace it, warnings only fill an empty one. */
void pd_run_note_error(pd_run_data* rd, int code, const char* function, const char* msg);

#endif
