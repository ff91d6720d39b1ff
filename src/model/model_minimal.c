#include "model/model_minimal.h"

#include "model/cholesky.h"

#include <math.h>

int pd_minimal_work_size(const pd_model* m)
{
    return m->nlink * m->nlink + 2 * m->nlink;
}

/* The example's relative angle asin(sin(d)), clamped like the DAE model's. */
static double spring_torque(const pd_model* m, double d)
{
    double s = sin(d);
    if (s > 1.0) s = 1.0;
    if (s < -1.0) s = -1.0;
    return m->spring * asin(s);
}

int pd_minimal_accel(const pd_model* m, const double* theta, const double* omega, double* alpha,
                     double* work)
{
    const int N = m->nlink;
    double* M = work;           // (N x N), row-major lower triangle used
    double* c = M + N * N;      // cos theta (N)
    double* s = c + N;          // sin theta (N)
    for (int j = 0; j < N; j++) {
        c[j] = cos(theta[j]);
        s[j] = sin(theta[j]);
    }
    for (int j = 0; j < N; j++) {
        const double lj = m->length[j];
        double f = -m->gravity * m->mtail[j] * lj * c[j];
        if (j < m->njoint) f += spring_torque(m, theta[j + 1] - theta[j]);
        if (j > 0) f -= spring_torque(m, theta[j] - theta[j - 1]);
        for (int k = 0; k < N; k++) {
            // cos/sin of theta_j - theta_k from the per-link values.
            double cjk = c[j] * c[k] + s[j] * s[k];
            double sjk = s[j] * c[k] - c[j] * s[k];
            double a = m->mtail[j > k ? j : k] * lj * m->length[k];
            M[j * N + k] = a * cjk + (j == k ? m->inertia[j] : 0.0);
            f -= a * sjk * omega[k] * omega[k];
            if (k >= j) f -= m->friction * lj * m->length[k] * omega[k] * cjk;
        }
        alpha[j] = f;
    }
    if (pd_cholesky(M, N) < 0) return -1;
    pd_cholesky_solve(M, N, alpha);
    return 0;
}

void pd_minimal_from_cartesian(const pd_model* m, const double* y, double* theta, double* omega)
{
    for (int i = 0; i < m->nlink; i++) {
        const double* r = y + m->iq + 2 * i;
        const double* w = y + m->iu + 2 * i;
        theta[i] = atan2(r[1], r[0]);
        omega[i] = (r[0] * w[1] - r[1] * w[0]) / (r[0] * r[0] + r[1] * r[1]);
    }
}

void pd_minimal_to_cartesian(const pd_model* m, const double* theta, const double* omega,
                             const double* alpha, double* y, double* yp)
{
    for (int i = 0; i < m->nlink; i++) {
        double l = m->length[i], c = cos(theta[i]), s = sin(theta[i]), w = omega[i];
        y[m->iq + 2 * i] = l * c;
        y[m->iq + 2 * i + 1] = l * s;
        y[m->iu + 2 * i] = -l * s * w;
        y[m->iu + 2 * i + 1] = l * c * w;
        yp[m->iq + 2 * i] = -l * s * w;
        yp[m->iq + 2 * i + 1] = l * c * w;
        double a = alpha ? alpha[i] : NAN;
        yp[m->iu + 2 * i] = l * (-s * a - c * w * w);
        yp[m->iu + 2 * i + 1] = l * (c * a - s * w * w);
    }
    for (int i = 0; i < m->nc; i++) {
        y[m->ilam + i] = y[m->inu + i] = NAN;
        yp[m->ilam + i] = yp[m->inu + i] = NAN;
    }
}
