/* cholesky — the small SPD solves of the ODE formulations (model_ode.c,
 * model_minimal.c): A = L L^T in place, row-major n x n, lower triangle
 * read and written, then L L^T x = b.  Header only, pure. */
#ifndef PD_CHOLESKY_H
#define PD_CHOLESKY_H

#include <math.h>

/* 0, or -1 if A is not positive definite. */
static inline int pd_cholesky(double* A, int n)
{
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double v = A[i * n + j];
            for (int k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = v / d;
        }
    }
    return 0;
}

/* x <- (L L^T)^-1 x. */
static inline void pd_cholesky_solve(const double* L, int n, double* x)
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

#endif
