/* model_sens — the parameters of forward sensitivities and their equations.
 *
 * A sensitivity parameter is an initial angle theta_i or rate omega_i of
 * link i (absolute, from the downward vertical, counter-clockwise, in rad
 * and rad/s: a derivative is per radian), a link's mass_i (kg) or
 * length_i (m), or the chain's gravity (m/s^2), friction (N s/m) or spring
 * (N m/rad).  Derivatives are taken at fixed initial angles and rates: a
 * longer link starts at the same angle.  Names are the interface of
 * `[analysis] sensitivities` and of the d<state>/d<param> columns.
 *
 * For a DAE formulation F(y, y', p) = 0 the sensitivity s = dy/dp obeys
 * F_y s + F_y' s' + F_p = 0 (F_p from pd_sens_dfdp, analytic); its start
 * pd_sens_initial() satisfies the linearised position, velocity and hidden
 * (acceleration-level) constraints, as pd_start()'s state does.  The
 * initial-value parameters have F_p = 0: their sensitivities are the
 * tangent vectors of the Lyapunov exponents.
 * Every function is pure and thread-safe.
 */
#ifndef PD_MODEL_SENS_H
#define PD_MODEL_SENS_H

#include <stddef.h>

#include "model/model.h"

enum pd_sens_kind {
    PD_SENS_THETA,     // initial absolute angle of link `link`, rad
    PD_SENS_OMEGA,     // initial angular rate of link `link`, rad/s
    PD_SENS_MASS,      // mass of link `link`, kg
    PD_SENS_LENGTH,    // length of link `link`, m
    PD_SENS_GRAVITY,   // m/s^2
    PD_SENS_FRICTION,  // N s/m
    PD_SENS_SPRING,    // N m/rad
};

typedef struct pd_sens_param {
    int kind;          // enum pd_sens_kind
    int link;          // 0-based link of theta, omega, mass, length; else 0
} pd_sens_param;

/* Most parameters a chain of nlink links has: 4 per link plus 3. */
#define PD_SENS_MAX(nlink) (4 * (nlink) + 3)

/* "theta1", "mass2", "gravity", ... into buf. */
const char* pd_sens_name(const pd_sens_param* p, char* buf, size_t size);
/* A comma list of parameter names and the groups `initial` (every theta_i
 * and omega_i) and `model` (every mass_i, length_i, gravity, friction,
 * spring), blanks around entries allowed, for a chain of nlink links (none
 * or an empty list: no parameters): the
 * parameters in canonical order (initial ones first, link by link), each
 * once, into out (PD_SENS_MAX(nlink)).  Returns their count (0 for an
 * empty list), or -1 with why naming the entry that is not a parameter. */
int pd_sens_parse(const char* list, int nlink, pd_sens_param* out, char* why, size_t size);

/* dF/dp of formulation form (formulation.h, DAE family) at (y, y') (ny);
 * work holds ny doubles. */
void pd_sens_dfdp(int form, const pd_model* m, const pd_sens_param* p, const double* y,
                  const double* yp, double* dF, double* work);

/* The consistent start of the sensitivity to p in ha-index1's layout, from
 * the consistent state (y0, yp0) of pd_start(): s (ny), sp (ny).  Returns
 * 0, or -1 if the acceleration-level system is singular or memory ran out. */
int pd_sens_initial(const pd_model* m, const pd_sens_param* p, const double* y0, const double* yp0,
                    double* s, double* sp);

/* The consistent derivative sp (ny) of a sensitivity to p whose q and u
 * parts s holds, at the consistent state (y, yp), in ha-index1's layout:
 * s_q' = s_u, s_nu' = 0, (s_u', s_lam') from the linearised Lagrange
 * equations and hidden constraint.  0, or -1 (singular, out of memory). */
int pd_sens_derivative(const pd_model* m, const pd_sens_param* p, const double* y, const double* yp,
                       const double* s, double* sp);

/* The tangent (ds_q, ds_u) (2 nq, in y's q and u slots of s) in minimal
 * coordinates at state y: (dtheta_i, domega_i) (2 nlink: the angles first),
 * rad and rad/s.  The Lyapunov exponents' metric is Euclidean in these. */
void pd_sens_to_angles(const pd_model* m, const double* y, const double* s, double* out);

#endif
