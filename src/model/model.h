/* model — the chain of N links in nonminimal cartesian coordinates.
 *
 * q = (x_1, y_1, ..., x_N, y_N): link i's end point relative to the end of
 * link i-1.  Mass m_i sits at that end point with inertia m_i l_i^2/3 about
 * it; gravity, friction on each link's relative velocity, a spring torque
 * k*asin(h_i/(l_i l_{i+1})) between consecutive links (h_i = x_i y_{i+1} -
 * y_i x_{i+1}), constraints x_i^2 + y_i^2 - l_i^2 = 0.
 * The DAE unknowns are y = (q, u, lam, nu) (ny = 2nq + 2nc) and the
 * stabilized index-1 residual (Hiller & Anantharaman) is
 *     F = [q' - u - W nu';  M u' - h + W lam';  W^T u;  g(q)],  W = dg/dq^T.
 * F ignores t, lam and nu.  A pd_model is immutable after pd_model_init();
 * every function here is pure and thread-safe.  The asin argument is clamped
 * to [-1, 1], so no NaN can appear off the manifold.
 */
#ifndef PD_MODEL_H
#define PD_MODEL_H

typedef struct pd_model {
    int     nlink;      // links N
    int     njoint;     // spring joints between consecutive links, N-1
    int     nq;         // coordinates, 2N
    int     nc;         // constraints, N
    int     ny;         // DAE unknowns, 2nq + 2nc
    int     iq, iu;     // offsets of q and u in y (nq each)
    int     ilam, inu;  // offsets of lam and nu in y (nc each); also the rows of W^T u and g in F
    double* mass;       // kg (nlink)
    double* length;     // m (nlink)
    double* inertia;    // m_i l_i^2 / 3 (nlink)
    double* mtail;      // sum of masses from link i to the tip (nlink)
    double* jointlen;   // l_i l_{i+1}, the h_i of a right angle (njoint)
    double  gravity;    // m/s^2
    double  friction;   // N s/m
    double  spring;     // N m/rad
} pd_model;

enum { PD_E_KINETIC, PD_E_POTENTIAL, PD_E_SPRING, PD_E_TOTAL, PD_NENERGY };

int  pd_model_init(pd_model* m, int nlink, const double* mass, const double* length,
                   double gravity, double friction, double spring);
void pd_model_free(pd_model* m);

/* F(y, y') (ny). */
void pd_residual(const pd_model* m, const double* y, const double* yp, double* F);
/* The forces h at (q, u) (nq): gravity, friction, the spring torques and the
 * rotational velocity term, so that M u' = h - W lam' on the constraints. */
void pd_forces(const pd_model* m, const double* q, const double* u, double* h);
/* dF/dy + cj dF/dy', dense column-major with leading dimension ny. */
void pd_iteration_matrix(const pd_model* m, const double* y, const double* yp, double cj,
                         double* J);
/* kinetic, potential, spring, total (PD_NENERGY) at y. */
void pd_energies(const pd_model* m, const double* y, double* e);
/* Power dissipated by friction at velocities u (nq), W (>= 0):
 * dE/dt = -pd_friction_power. */
double pd_friction_power(const pd_model* m, const double* u);
/* g_i(q) = x_i^2 + y_i^2 - l_i^2 (nc). */
void pd_constraints(const pd_model* m, const double* q, double* g);
/* h_i = x_i y_{i+1} - y_i x_{i+1} (njoint): its sign is the spring torque's direction. */
void pd_joint_hz(const pd_model* m, const double* q, double* h);
/* r_i . r_{i+1} (njoint): negative once the relative angle passes 90 degrees,
 * where asin(h/(l_i l_{i+1})) stops being the relative angle. */
void pd_joint_dot(const pd_model* m, const double* q, double* d);

#endif
