/* sensitivity — a run's forward sensitivities as a table of named columns:
 * sensitivity.csv and the d<state>/d<param> entries of trajectory.npz.
 *
 * Columns: t, then for each parameter p (in the scenario's canonical order,
 * model_sens.h) and each state component — x<i>, y<i> (m), x<i>d, y<i>d
 * (m/s), as in trajectory.csv — the derivative d<state>/d<p>, e.g.
 * dx2/dtheta1 (m/rad).  One row per sample, the same times as
 * trajectory.csv.  Column data are contiguous (one array per column).
 */
#ifndef PD_SENSITIVITY_H
#define PD_SENSITIVITY_H

#include <stdio.h>

#include "model/model.h"
#include "model/model_sens.h"

typedef struct pd_sens_table {
    int      nparam;        // parameters
    int      nstate;        // state components per parameter, 2 nq
    int      ncol;          // 1 + nparam * nstate
    int      nrow, cap;     // rows filled, allocated
    char**   name;          // column names (ncol)
    double** col;           // column data (ncol) x (cap)
    pd_sens_param* param;   // (nparam)
} pd_sens_table;

/* 0 or -ENOMEM. */
int  pd_sens_table_init(pd_sens_table* st, const pd_model* m, int nparam, const pd_sens_param* param,
                        int cap);
void pd_sens_table_free(pd_sens_table* st);
/* One row: s holds nparam vectors of ny (the q and u slots read). */
int  pd_sens_table_append(pd_sens_table* st, const pd_model* m, double t, const double* s);
/* Header and rows, "%.17g". */
int  pd_sens_table_write_csv(const pd_sens_table* st, FILE* fp);
/* |dq/dp| (the positions' part, Euclidean over every x<i>, y<i>) of
 * parameter j at row r. */
double pd_sens_table_qnorm(const pd_sens_table* st, int j, int r);

#endif
