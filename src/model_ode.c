#include "model_ode.h"

#include <math.h>
#include <string.h>

int pd_ode_work_size(const pd_model* m)
{
    const int nq = m->nq, nc = m->nc;
    return nq * nq + nq * (nc + 1) + nc * nc + nc + 3 * m->ny;
}

/* In-place Cholesky A = L L^T of the SPD n x n matrix (row-major, lower
 * triangle).  -1 if A is not positive definite. */
static int cholesky(double* A, int n)
{
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        double inv = 1.0 / d;
        for (int i = j + 1; i < n; i++) {
            double v = A[i * n + j];
            for (int k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = v * inv;
        }
    }
    return 0;
}

/* x <- (L L^T)^-1 x. */
static void cholesky_solve(const double* L, int n, double* x)
{
    for (int i = 0; i < n; i++) {
        double v = x[i];
        for (int k = 0; k < i; k++) v -= L[i * n + k] * x[k];
        x[i] = v / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = x[i];
        for (int k = i + 1; k < n; k++) v -= L[k * n + i] * x[k];
        x[i] = v / L[i * n + i];
    }
}

/* The saddle-point system by its Schur complement: M is SPD and each
 * constraint touches one link, so with X = M^-1 [h, W] the multipliers solve
 * (W^T M^-1 W) lam = W^T M^-1 h - b (nc x nc, SPD) and u' = M^-1 h - M^-1 W lam.
 * Two small Cholesky factorisations instead of an LU of the (nq + nc) matrix. */
int pd_ode_accel(const pd_model* m, const double* q, const double* u, double* ud, double* lam,
                 double* work)
{
    const int nq = m->nq, nc = m->nc, N = m->nlink;
    double* M = work;                 // (nq x nq)
    double* X = M + nq * nq;          // columns M^-1 h, M^-1 W_j ((nc + 1) x nq)
    double* S = X + nq * (nc + 1);    // W^T M^-1 W (nc x nc)
    double* r = S + nc * nc;          // (nc)
    double* y = r + nc;               // (q, u, 0, 0) (ny)
    double* yp = y + m->ny;           // zeros (ny)
    double* F = yp + m->ny;           // residual (ny)
    // h from the residual at zero accelerations and multipliers: F_u = -h.
    memset(y, 0, sizeof(double) * 2 * (size_t)m->ny);
    memcpy(y + m->iq, q, sizeof(double) * (size_t)nq);
    memcpy(y + m->iu, u, sizeof(double) * (size_t)nq);
    pd_residual(m, y, yp, F);
    // M: translational coupling mtail[max(j,k)] plus I a a^T on the diagonal
    // blocks (lower triangle only).
    memset(M, 0, sizeof(double) * (size_t)nq * (size_t)nq);
    memset(X, 0, sizeof(double) * (size_t)nq * (size_t)(nc + 1));
    for (int j = 0; j < N; j++) {
        const double* rj = q + 2 * j;
        double rho = rj[0] * rj[0] + rj[1] * rj[1];
        double a[2] = { -rj[1] / rho, rj[0] / rho };
        for (int k = 0; k <= j; k++) {
            M[(2 * j) * nq + 2 * k] = m->mtail[j];
            M[(2 * j + 1) * nq + 2 * k + 1] = m->mtail[j];
        }
        for (int d = 0; d < 2; d++)
            for (int e = 0; e <= d; e++) M[(2 * j + d) * nq + 2 * j + e] += m->inertia[j] * a[d] * a[e];
        X[2 * j] = -F[m->iu + 2 * j];
        X[2 * j + 1] = -F[m->iu + 2 * j + 1];
        X[(1 + j) * nq + 2 * j] = 2 * rj[0];
        X[(1 + j) * nq + 2 * j + 1] = 2 * rj[1];
    }
    if (cholesky(M, nq) < 0) return -1;
    for (int c = 0; c <= nc; c++) cholesky_solve(M, nq, X + c * nq);
    // S_jk = W_j^T X_k and r_j = W_j^T X_h - b_j, with b_j = -2 |u_j|^2.
    for (int j = 0; j < nc; j++) {
        const double* rj = q + 2 * j;
        for (int k = 0; k <= j; k++) {
            const double* xk = X + (1 + k) * nq + 2 * j;
            S[j * nc + k] = 2 * (rj[0] * xk[0] + rj[1] * xk[1]);
        }
        const double* xh = X + 2 * j;
        r[j] = 2 * (rj[0] * xh[0] + rj[1] * xh[1]) + 2 * (u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1]);
    }
    if (cholesky(S, nc) < 0) return -1;
    cholesky_solve(S, nc, r);
    for (int i = 0; i < nq; i++) {
        double v = X[i];
        for (int k = 0; k < nc; k++) v -= X[(1 + k) * nq + i] * r[k];
        ud[i] = v;
    }
    if (lam) memcpy(lam, r, sizeof(double) * (size_t)nc);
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
