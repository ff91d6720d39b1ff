/* run_ida — pd_run() for the IDA family (ha-index1, ha-index2, index3),
 * with IDAS: same contract as pd_run() (run.h), which calls it for those
 * formulations.  Private to src/solver.
 */
#ifndef PD_RUN_IDA_H
#define PD_RUN_IDA_H

#include "solver/run.h"

int pd_run_ida(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
               int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
               pd_run_data* rd);

#endif
