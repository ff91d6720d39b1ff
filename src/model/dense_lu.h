/* dense_lu — the small saddle-point solves of the consistent start
 * (start.c) and of the initial sensitivities (model_sens.c): Gaussian
 * elimination with partial pivoting, A column-major n x n (overwritten),
 * b -> x.  The matrices are 3N and well conditioned for l > 0.  Header
 * only, pure. */
#ifndef PD_DENSE_LU_H
#define PD_DENSE_LU_H

#include <math.h>

/* 0, or -1 on a zero pivot (A singular). */
static inline int pd_dense_solve(double* A, double* b, int n)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[k * n + i]) > fabs(A[k * n + p])) p = i;
        if (A[k * n + p] == 0.0) return -1;
        if (p != k) {
            for (int j = 0; j < n; j++) {
                double t = A[j * n + k];
                A[j * n + k] = A[j * n + p];
                A[j * n + p] = t;
            }
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = A[k * n + i] / A[k * n + k];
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

#endif
