#include "model/model_ode.h"

#include "model/cholesky.h"

#include <math.h>
#include <string.h>

int pd_ode_work_size(const pd_model* m)
{
    return m->nlink * m->nlink + m->nlink + 3 * m->nq;
}

/* T v for T_jk = mtail[max(j,k)] (each block of 2): the translational part
 * of M, mtail[j] sum_{k<=j} v_k + sum_{k>j} mtail[k] v_k, by running sums. */
static void tail_product(const pd_model* m, const double* v, double* Tv)
{
    double head[2] = { 0, 0 }, tail[2] = { 0, 0 };
    for (int k = 0; k < m->nlink; k++) {
        head[0] += v[2 * k];
        head[1] += v[2 * k + 1];
    }
    for (int j = m->nlink - 1; j >= 0; j--) {
        Tv[2 * j] = m->mtail[j] * head[0] + tail[0];
        Tv[2 * j + 1] = m->mtail[j] * head[1] + tail[1];
        head[0] -= v[2 * j];
        head[1] -= v[2 * j + 1];
        tail[0] += m->mtail[j] * v[2 * j];
        tail[1] += m->mtail[j] * v[2 * j + 1];
    }
}

/* The saddle-point system in the constraints' null space.  Each constraint
 * touches one link, so every u' with W^T u' = -(W^T)' u is
 * u'_j = alpha_j p_j + c_j, p_j = (-y_j, x_j) tangent (W_j^T p_j = 0) and
 * c_j = -(|u_j|^2 / rho_j) r_j normal (W_j^T c_j = -2 |u_j|^2).  M u' - h in
 * the range of W is P^T (M u' - h) = 0: the N x N SPD system
 *     (P^T M P) alpha = P^T (h - T c),
 * (P^T M P)_jk = mtail[max(j,k)] r_j . r_k + delta_jk I_j (a_j . p_j = 1,
 * a_j . c_j = 0).  It holds off the manifold too, so this is the vector field
 * of the full (nq + nc) saddle-point solve, with an N x N factorisation
 * instead of 2N x 2N plus N x N, and O(N) products. */
int pd_ode_accel(const pd_model* m, const double* q, const double* u, double* ud, double* lam,
                 double* work)
{
    const int N = m->nlink, nq = m->nq;
    double* S = work;          // P^T M P, lower triangle (N x N)
    double* al = S + N * N;    // right-hand side, then alpha (N)
    double* h = al + N;        // forces (nq)
    double* c = h + nq;        // normal accelerations (nq)
    double* Tv = c + nq;       // T c, then T u' (nq)
    pd_forces(m, q, u, h);
    for (int j = 0; j < N; j++) {
        const double* r = q + 2 * j;
        const double* w = u + 2 * j;
        double f = -(w[0] * w[0] + w[1] * w[1]) / (r[0] * r[0] + r[1] * r[1]);
        c[2 * j] = f * r[0];
        c[2 * j + 1] = f * r[1];
    }
    tail_product(m, c, Tv);
    for (int j = 0; j < N; j++) {
        const double* rj = q + 2 * j;
        for (int k = 0; k <= j; k++) {
            const double* rk = q + 2 * k;
            S[j * N + k] = m->mtail[j] * (rj[0] * rk[0] + rj[1] * rk[1]);
        }
        S[j * N + j] += m->inertia[j];
        al[j] = -rj[1] * (h[2 * j] - Tv[2 * j]) + rj[0] * (h[2 * j + 1] - Tv[2 * j + 1]);
    }
    if (pd_cholesky(S, N) < 0) return -1;
    pd_cholesky_solve(S, N, al);
    for (int j = 0; j < N; j++) {
        const double* r = q + 2 * j;
        ud[2 * j] = c[2 * j] - al[j] * r[1];
        ud[2 * j + 1] = c[2 * j + 1] + al[j] * r[0];
    }
    if (lam) {
        // W lam = h - M u', and M u' - T u' (rotational) is normal to r_j.
        tail_product(m, ud, Tv);
        for (int j = 0; j < N; j++) {
            const double* r = q + 2 * j;
            lam[j] = (r[0] * (h[2 * j] - Tv[2 * j]) + r[1] * (h[2 * j + 1] - Tv[2 * j + 1]))
                     / (2 * (r[0] * r[0] + r[1] * r[1]));
        }
    }
    return 0;
}

void pd_ode_project(const pd_model* m, const double* z, double* corr)
{
    const double* q = z;
    const double* u = z + m->nq;
    for (int j = 0; j < m->nlink; j++) {
        const double* r = q + 2 * j;
        const double* w = u + 2 * j;
        double len = hypot(r[0], r[1]), f = m->length[j] / len;
        double p[2] = { r[0] * f, r[1] * f };
        double rw = (p[0] * w[0] + p[1] * w[1]) / (m->length[j] * m->length[j]);
        corr[2 * j] = p[0] - r[0];
        corr[2 * j + 1] = p[1] - r[1];
        corr[m->nq + 2 * j] = -rw * p[0];
        corr[m->nq + 2 * j + 1] = -rw * p[1];
    }
}

void pd_ode_project_tangent(const pd_model* m, const double* z, double* e)
{
    const double* q = z;
    const double* u = z + m->nq;
    for (int j = 0; j < m->nlink; j++) {
        const double* r = q + 2 * j;
        const double* w = u + 2 * j;
        double* dr = e + 2 * j;
        double* dw = e + m->nq + 2 * j;
        double rho = r[0] * r[0] + r[1] * r[1];
        // Linearised constraints: r . dr = 0 and w . dr + r . dw = 0.
        double s = (r[0] * dr[0] + r[1] * dr[1]) / rho;
        dr[0] -= s * r[0];
        dr[1] -= s * r[1];
        double t = (w[0] * dr[0] + w[1] * dr[1] + r[0] * dw[0] + r[1] * dw[1]) / rho;
        dw[0] -= t * r[0];
        dw[1] -= t * r[1];
    }
}
