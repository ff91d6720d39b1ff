/* preflight — what a run will need, checked before its first write.
 *
 * Memory: pd_preflight_memory() estimates the bytes a run holds at once --
 * the samples (samples x (10 links + 4) columns of doubles, plus their
 * times), the frame states and the frame ring, the figures' copies of the
 * series and their surfaces, the solver's dense matrices -- and refuses a
 * run above the budget [output] max_memory with a message naming the keys
 * that drive the estimate.  The default budget, max_memory = auto, is half
 * the memory this process may use: the smallest of physical memory,
 * RLIMIT_AS, RLIMIT_DATA and the cgroup's memory.max.
 *
 * Scales: pd_preflight_start() refuses a consistent start whose rates are
 * not representable in IDA's weighted norm (e.g. gravity = 1e300), naming
 * the model keys, instead of letting IDA fail on its first step.
 *
 * Both return 0 or PD_ERR_INPUT with one line in err.
 */
#ifndef PD_PREFLIGHT_H
#define PD_PREFLIGHT_H

#include <stddef.h>

#include "model/model.h"
#include "scenario/scenario.h"

typedef struct pd_preflight_need {
    double traj;      // bytes: samples
    double frames;    // bytes: frame states and the frame ring
    double figures;   // bytes: series copies and surfaces
    double solver;    // bytes: IDA's vectors and matrices
    double total;
} pd_preflight_need;

/* Bytes auto stands for, and the memory it was derived from (in *from). */
double pd_preflight_auto_budget(double* from);
void   pd_preflight_estimate(const pd_scenario* sc, int figures, int animation, pd_preflight_need* need);
int    pd_preflight_memory(const pd_scenario* sc, int figures, int animation, char* err, size_t errlen);
/* Under an address-space limit (RLIMIT_AS), whether what is left of it
 * holds the animation (GL, encoder, frame ring): PD_ERR_NOMEM with the
 * numbers in err before Mesa is entered (it does not survive its own
 * allocations failing), 0 otherwise or without a limit. */
int    pd_preflight_address_space(const pd_scenario* sc, char* err, size_t errlen);
int    pd_preflight_start(const pd_model* m, const pd_scenario* sc, const double* y0, const double* yp0,
                          char* err, size_t errlen);

#endif
