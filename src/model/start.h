/* start — consistent initial conditions for the stabilized index-1 DAE.
 *
 * Positions are projected onto g(q) = 0 by Newton steps of minimum norm and
 * velocities onto W^T u = 0 (orthogonally).  Then q' = u, nu' = 0 and
 * (u', lam') solve the acceleration-level system
 *     [M W; W^T 0] [u'; lam'] = [h; -d/dt(W^T) u],
 * so the hidden constraints W^T q' = 0 and d/dt(W^T u) = 0 hold as well as
 * F = 0 (F alone leaves y' undetermined: dF/dy' has rank nq + nc).  M, W and
 * h are read off the model's residual and iteration matrix, so this works for
 * any model the residual describes.  A position more than PD_START_MAX_OFFSET
 * (relative) off its link length is an input error, not projected silently.
 */
#ifndef PD_START_H
#define PD_START_H

#include <stddef.h>
#include "model/model.h"

#define PD_START_MAX_OFFSET 1e-3

typedef struct pd_start_report {
    double pos_offset;   // max | |r_i| - l_i | / l_i of the given positions
    double vel_offset;   // max |r_i . u_i| / (|r_i| |u_i|) of the given velocities
    int    projected;    // 1 if the projection changed the given state
    double res_F;        // max |F(t0, y0, y0')|
    double res_Wq;       // max |W^T q'|
    double res_Wu_dot;   // max |d/dt (W^T u)|
} pd_start_report;

/* pos, vel: (nq) as given; y, yp: (ny) out.  Returns 0, PD_ERR_INPUT (with a
 * message naming the link) or PD_ERR_NOMEM. */
int pd_start(const pd_model* m, const double* pos, const double* vel, double* y, double* yp,
             pd_start_report* rep, char* err, size_t errlen);

#endif
