/* tangent — the largest Lyapunov exponent and the finite-time Lyapunov
 * exponent from the chain's tangent dynamics.
 *
 * The integrator carries k = 2N tangent vectors (sensitivities to the
 * initial angles and rates, model_sens.h), whose images in minimal
 * coordinates (dtheta_i, domega_i; pd_sens_to_angles) start as the identity.
 * The metric is Euclidean in (theta [rad], omega [rad/s]), at every time:
 * the angles and rates parametrise the constraint manifold, so a tangent
 * vector off it does not exist and the cartesian units (m, m/s) do not mix.
 * When the vectors grow past PD_TANGENT_RENORM the driver renormalises them
 * (Gram-Schmidt in that metric, S <- S R^-1) and the factors R are kept as
 * a product P = R_k...R_1 with its scale as a logarithm, so
 *   Phi(t) = Y(t) P,  Y = the current vectors in minimal coordinates,
 * the state-transition matrix on the manifold, never overflows.  The FTLE
 * is ln sigma_max(Phi(t)) / (t - t0); the largest Lyapunov exponent is
 * Benettin's: one vector v0 = (1, ..., 1)/sqrt(k), renormalised with the
 * same factors, lambda(t) = ln |Phi(t) v0| / (t - t0).  Over long runs both
 * converge to the same number; for short ones the FTLE is the larger.
 */
#ifndef PD_TANGENT_H
#define PD_TANGENT_H

#include "model/model.h"

/* Renormalise when a tangent vector's norm passes this. */
#define PD_TANGENT_RENORM 1e6
/* Simulated seconds between the ODE driver's looks at the growth, at most:
 * up to exponents of 100/s the vectors stay far below overflow. */
#define PD_TANGENT_CHECK_S 1.0

typedef struct pd_tangent {
    int     k;          // tangent vectors, 2 nlink
    double  t0;         // s
    double* P;          // accumulated factors, scaled (k * k, column-major)
    double  logscale;   // ln of P's scale
    double* w;          // Benettin's vector in the current basis, unit length (k)
    double  lsum;       // sum of the logarithms of its growth at renormalisations
    double* Y;          // scratch (k * k)
    double* Z;          // scratch (k * k)
    int     nrenorm;    // renormalisations so far
} pd_tangent;

int  pd_tangent_init(pd_tangent* tg, const pd_model* m, double t0);
void pd_tangent_free(pd_tangent* tg);
/* The vectors S[j] (ny each, the q and u slots used) at state y: the
 * largest norm of their images in minimal coordinates. */
double pd_tangent_norm(pd_tangent* tg, const pd_model* m, const double* y, const double* const* S);
/* Benettin's exponent and the FTLE at time t (1/s); NaN at t0. */
void pd_tangent_measure(pd_tangent* tg, const pd_model* m, const double* y, const double* const* S,
                        double t, double* lyap, double* ftle);
/* Renormalises S[j] and Sp[j] (ny each, every slot) at state y. */
void pd_tangent_renorm(pd_tangent* tg, const pd_model* m, const double* y, double* const* S,
                       double* const* Sp, int ny);
/* The same for vectors given in minimal coordinates already: Y (k x k,
 * column-major, column j = vector j), renormalised in place. */
double pd_tangent_norm_minimal(pd_tangent* tg, const double* Y);
void pd_tangent_measure_minimal(pd_tangent* tg, const double* Y, double t, double* lyap, double* ftle);
void pd_tangent_renorm_minimal(pd_tangent* tg, double* Y);

#endif
