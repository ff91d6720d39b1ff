/* model_minimal — the chain in minimal coordinates: absolute link angles.
 *
 * theta_i is link i's angle against x (x_i = l_i cos theta_i, y_i = l_i
 * sin theta_i, relative to the end of link i-1), omega_i = theta_i'.  The
 * same Lagrangian as the DAE model gives M(theta) theta'' = f(theta, omega):
 *   M_jk = mtail[max(j,k)] l_j l_k cos(theta_j - theta_k) + delta_jk I_j
 *   f_j  = -sum_k mtail[max(j,k)] l_j l_k sin(theta_j - theta_k) omega_k^2
 *          - g mtail[j] l_j cos theta_j + tau_j - tau_{j-1}
 *          - c l_j sum_{i>=j} l_i omega_i cos(theta_i - theta_j),
 * with the spring torque tau_j = k asin(h_j / (l_j l_{j+1})) applied as in
 * the DAE (+ on link j, - on link j+1; h_j = l_j l_{j+1} sin(theta_{j+1} -
 * theta_j), the argument clamped to [-1, 1]) and the friction force
 * -c (x_i', y_i') at P_i projected on the angles.  Pure functions; work
 * holds pd_minimal_work_size(m) doubles.
 */
#ifndef PD_MODEL_MINIMAL_H
#define PD_MODEL_MINIMAL_H

#include "model/model.h"

int  pd_minimal_work_size(const pd_model* m);
/* alpha = theta'' (nlink).  Returns 0, or -1 if M is not positive definite. */
int  pd_minimal_accel(const pd_model* m, const double* theta, const double* omega, double* alpha,
                      double* work);
/* Angles and rates (nlink each) of a cartesian state y (ny, ha-index1 layout). */
void pd_minimal_from_cartesian(const pd_model* m, const double* y, double* theta, double* omega);
/* The cartesian state in ha-index1's layout: y = (q, u, NaN, NaN),
 * y' = (u, u', NaN, NaN); alpha may be NULL (then u' is NaN). */
void pd_minimal_to_cartesian(const pd_model* m, const double* theta, const double* omega,
                             const double* alpha, double* y, double* yp);

#endif
