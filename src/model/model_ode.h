/* model_ode — the chain's index-1 ODE in nonminimal coordinates, and the
 * projection that keeps it on the constraint manifold.
 *
 * The state is z = (q, u) (2nq).  The multipliers are eliminated through
 * the saddle-point system of the acceleration-level constraint
 *     [M  W] [u' ]   [h          ]
 *     [W^T 0] [lam] = [-(W^T)' u  ],
 * so q' = u, u' = u'(q, u): an ODE whose solutions keep g and W^T u
 * constant, but not at zero: rounding and truncation make them drift, which
 * the projection removes (each link's r_i scaled to length l_i, the radial
 * part of u_i removed).  lam here is ha-index1's lam' (the same sign
 * convention).  work holds pd_ode_work_size(m) doubles; all functions are
 * pure and thread-safe.
 */
#ifndef PD_MODEL_ODE_H
#define PD_MODEL_ODE_H

#include "model/model.h"

int pd_ode_work_size(const pd_model* m);
/* u' (nq) and, if lam is not NULL, the multipliers (nc) at (q, u).
 * Returns 0, or -1 if the saddle-point matrix is singular. */
int pd_ode_accel(const pd_model* m, const double* q, const double* u, double* ud, double* lam,
                 double* work);
/* The closest state on g = 0, W^T u = 0 to z, as the correction corr = P(z) - z (2nq). */
void pd_ode_project(const pd_model* m, const double* z, double* corr);
/* Projects an error (or any perturbation) e of z onto the tangent space of the
 * manifold at z, in place (2nq). */
void pd_ode_project_tangent(const pd_model* m, const double* z, double* e);

#endif
