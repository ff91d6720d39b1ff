#include "model_ode.h"

#include <math.h>
#include <string.h>

int pd_ode_work_size(const pd_model* m)
{
    int n = m->nq + m->nc;
    return n * n + n + 3 * m->ny;
}

/* Gaussian elimination with partial pivoting, A column-major n x n,
 * overwritten; b -> x.  The saddle-point matrix is small (3N). */
static int solve(double* A, double* b, int n)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[k * n + i]) > fabs(A[k * n + p])) p = i;
        if (A[k * n + p] == 0.0) return -1;
        if (p != k) {
            for (int j = k; j < n; j++) {
                double t = A[j * n + k];
                A[j * n + k] = A[j * n + p];
                A[j * n + p] = t;
            }
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        double inv = 1.0 / A[k * n + k];
        for (int i = k + 1; i < n; i++) {
            double f = A[k * n + i] * inv;
            if (f == 0.0) continue;
            for (int j = k + 1; j < n; j++) A[j * n + i] -= f * A[j * n + k];
            b[i] -= f * b[k];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (int j = k + 1; j < n; j++) s -= A[j * n + k] * b[j];
        b[k] = s / A[k * n + k];
    }
    return 0;
}

int pd_ode_accel(const pd_model* m, const double* q, const double* u, double* ud, double* lam,
                 double* work)
{
    const int nq = m->nq, nc = m->nc, n = nq + nc, N = m->nlink;
    double* A = work;            // saddle-point matrix (n x n)
    double* b = A + n * n;       // right-hand side, then (u', lam) (n)
    double* y = b + n;           // (q, u, 0, 0) (ny)
    double* yp = y + m->ny;      // zeros (ny)
    double* F = yp + m->ny;      // residual (ny)
    // h from the residual at zero accelerations and multipliers: F_u = -h.
    memset(y, 0, sizeof(double) * (size_t)m->ny);
    memcpy(y + m->iq, q, sizeof(double) * (size_t)nq);
    memcpy(y + m->iu, u, sizeof(double) * (size_t)nq);
    memset(yp, 0, sizeof(double) * (size_t)m->ny);
    memset(A, 0, sizeof(double) * (size_t)n * (size_t)n);
    // M: translational coupling mtail[max(j,k)] plus I a a^T on the diagonal blocks.
    for (int j = 0; j < N; j++) {
        const double* r = q + 2 * j;
        double rho = r[0] * r[0] + r[1] * r[1];
        double a[2] = { -r[1] / rho, r[0] / rho };
        for (int k = 0; k < N; k++) {
            double mt = m->mtail[j > k ? j : k];
            A[(2 * k) * n + 2 * j] = mt;
            A[(2 * k + 1) * n + 2 * j + 1] = mt;
        }
        for (int d = 0; d < 2; d++)
            for (int e = 0; e < 2; e++) A[(2 * j + e) * n + 2 * j + d] += m->inertia[j] * a[d] * a[e];
        // W (column nq + j) and W^T (row nq + j).
        for (int d = 0; d < 2; d++) {
            A[(nq + j) * n + 2 * j + d] = 2 * r[d];
            A[(2 * j + d) * n + nq + j] = 2 * r[d];
        }
        b[nq + j] = -2 * (u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1]);
    }
    pd_residual(m, y, yp, F);
    for (int i = 0; i < nq; i++) b[i] = -F[m->iu + i];
    if (solve(A, b, n) != 0) return -1;
    memcpy(ud, b, sizeof(double) * (size_t)nq);
    if (lam) memcpy(lam, b + nq, sizeof(double) * (size_t)nc);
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
