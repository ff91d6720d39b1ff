/* trajectory — the run's samples as a table of named columns.
 *
 * Columns, for N links (index i = 1..N, joint j = 1..N-1):
 *   t, x_i y_i, x_id y_id, lam_i, nu_i, lam_id, nu_id, constraint_i,
 *   kinetic potential spring total dissipated, torque_dir_j,
 *   X_i Y_i, theta_i, omega_i
 * x_i, y_i are link i's end relative to the end of link i-1 (m); X_i, Y_i
 * the absolute position of mass i, the pivot at (0, 0) (m).  theta_i is link
 * i's absolute angle from the downward vertical, counter-clockwise positive,
 * in degrees, continuous over time (it starts in (-180, 180] and is not
 * wrapped back); omega_i its rate, deg/s.  dissipated is the work done
 * against friction since t0 (J, integrated by the run under error control), so
 * total + dissipated is constant up to the integration error.
 * A NaN is a value the run's formulation does not have (formulation.h):
 * lam_i, nu_i for all but ha-index1; nu_id for index1, index3 and
 * ode-projection; lam_id, nu_id for minimal.  The CSV writes it as an
 * empty field.
 * Column data are contiguous arrays (one per column) so plots take them
 * directly.  Rows are appended in time order; `nrow` may stay below `cap`
 * when the solver stopped early.
 */
#ifndef PD_TRAJECTORY_H
#define PD_TRAJECTORY_H

#include <stdio.h>

#include "model/model.h"

typedef struct pd_traj {
    int      nrow;          // rows filled
    int      cap;           // rows allocated
    int      ncol;          // columns
    char**   name;          // column names (ncol)
    double** col;           // column data (ncol) x (cap)
    int      nlink;         // N
    int      njoint;        // N - 1
    /* first column of each group */
    int      c_t, c_q, c_u, c_lam, c_nu, c_lamd, c_nud;
    int      c_constraint;  // N columns
    int      c_energy;      // 4 columns: kinetic, potential, spring, total
    int      c_dissipated;  // 1 column: work done by friction since t0, J
    int      c_torque;      // njoint columns: sign of h_z (+1 / -1)
    int      c_abs;         // 2N columns: X_1 Y_1 ... absolute mass positions, m
    int      c_theta;       // N columns: absolute link angles, degrees
    int      c_omega;       // N columns: their rates, deg/s
    double*  scratch;       // one row's constraints or h values (nlink)
} pd_traj;

int  pd_traj_init(pd_traj* tr, int nlink, int cap);
void pd_traj_free(pd_traj* tr);
/* Index of the column called name, or -1. */
int  pd_traj_find(const pd_traj* tr, const char* name);
/* Appends the row for state (y, y') at time t: the derived columns
 * (constraints, energies, torque direction) are computed here.  Returns
 * -ENOSPC when the table is full. */
int  pd_traj_append(pd_traj* tr, const pd_model* m, double t, const double* y, const double* yp);
/* The same, with the dissipated work (J) the run integrated up to t;
 * pd_traj_append() leaves that column NaN (unknown). */
int  pd_traj_append_w(pd_traj* tr, const pd_model* m, double t, const double* y, const double* yp,
                      double dissipated);
/* Header line and one row per sample, "%.17g" (src/data/fmt17.h); NaN as an empty field. */
int  pd_traj_write_csv(const pd_traj* tr, FILE* fp);

#endif
