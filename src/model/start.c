#include "model/start.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/dense_lu.h"
#include "pd_error.h"

static double max_abs(const double* v, int n)
{
    double r = 0;
    for (int i = 0; i < n; i++) r = fmax(r, fabs(v[i]));
    return r;
}

int pd_start(const pd_model* m, const double* pos, const double* vel, double* y, double* yp,
             pd_start_report* rep, char* err, size_t errlen)
{
    const int ny = m->ny, nq = m->nq, nc = m->nc, na = nq + nc;
    int rc = PD_ERR_NOMEM;
    double* J0 = malloc(sizeof(double) * (size_t)ny * ny);   // dF/dy
    double* J1 = malloc(sizeof(double) * (size_t)ny * ny);   // dF/dy + dF/dy'
    double* F = malloc(sizeof(double) * (size_t)ny);
    double* A = malloc(sizeof(double) * (size_t)na * na);
    double* b = malloc(sizeof(double) * (size_t)na);
    if (!J0 || !J1 || !F || !A || !b) goto fail;
    memset(rep, 0, sizeof(*rep));

    // Positions: each constraint involves only its own link, so G G^T is
    // diagonal (4 rho_i) and the minimum-norm Newton step is per link.
    for (int i = 0; i < m->nlink; i++) {
        double r[2] = { pos[2 * i], pos[2 * i + 1] };
        double l = m->length[i], len = hypot(r[0], r[1]);
        double off = fabs(len - l) / l;
        rep->pos_offset = fmax(rep->pos_offset, off);
        if (!(off <= PD_START_MAX_OFFSET)) {
            snprintf(err, errlen,
                     "initial position of link %d (x%d, y%d) = (%.17g, %.17g) has length %.17g, "
                     "but the link length is %.17g: %.3g%% off (more than %.3g%%; fix the "
                     "scenario rather than have it projected)",
                     i + 1, i + 1, i + 1, r[0], r[1], len, l, 100 * off, 100 * PD_START_MAX_OFFSET);
            rc = PD_ERR_INPUT;
            goto fail;
        }
        for (int it = 0; it < 20; it++) {
            double rho = r[0] * r[0] + r[1] * r[1], g = rho - l * l;
            if (fabs(g) <= 4 * 2.220446049250313e-16 * l * l) break;
            double f = g / (2 * rho);
            r[0] -= f * r[0];
            r[1] -= f * r[1];
        }
        if (r[0] != pos[2 * i] || r[1] != pos[2 * i + 1]) rep->projected = 1;
        y[m->iq + 2 * i] = r[0];
        y[m->iq + 2 * i + 1] = r[1];
        // Velocities: remove the component along the link.
        const double* w = vel + 2 * i;
        double rho = r[0] * r[0] + r[1] * r[1], rw = r[0] * w[0] + r[1] * w[1];
        double wn = hypot(w[0], w[1]);
        if (wn > 0) rep->vel_offset = fmax(rep->vel_offset, fabs(rw) / (sqrt(rho) * wn));
        y[m->iu + 2 * i] = w[0] - rw / rho * r[0];
        y[m->iu + 2 * i + 1] = w[1] - rw / rho * r[1];
        if (y[m->iu + 2 * i] != w[0] || y[m->iu + 2 * i + 1] != w[1]) rep->projected = 1;
    }
    for (int i = 0; i < nc; i++) y[m->ilam + i] = y[m->inu + i] = 0.0;

    // q' = u, nu' = 0; u' and lam' from the acceleration-level system.
    memset(yp, 0, sizeof(double) * (size_t)ny);
    memcpy(yp + m->iq, y + m->iu, sizeof(double) * (size_t)nq);
    pd_residual(m, y, yp, F);                     // rows iu..: -h (u' = lam' = 0)
    pd_iteration_matrix(m, y, yp, 0.0, J0);
    pd_iteration_matrix(m, y, yp, 1.0, J1);
#define J0E(r, c) J0[(size_t)(c) * ny + (r)]
#define BE(r, c) (J1[(size_t)(c) * ny + (r)] - J0E(r, c))   /* dF/dy' */
    // Unknowns z = (u', lam'): rows 0..nq-1 the Lagrange equations, rows
    // nq.. the derivative of the velocity constraint d/dt(W^T u) = 0.
    for (int c = 0; c < na; c++) {
        int col = c < nq ? m->iu + c : m->ilam + (c - nq);
        for (int r = 0; r < nq; r++) A[c * na + r] = BE(m->iu + r, col);
        for (int r = 0; r < nc; r++) A[c * na + nq + r] = c < nq ? J0E(m->ilam + r, m->iu + c) : 0.0;
    }
    for (int r = 0; r < nq; r++) b[r] = -F[m->iu + r];
    for (int r = 0; r < nc; r++) {
        double s = 0;
        for (int k = 0; k < nq; k++) s += J0E(m->ilam + r, m->iq + k) * yp[m->iq + k];
        b[nq + r] = -s;
    }
    if (pd_dense_solve(A, b, na) != 0) {
        snprintf(err, errlen, "initial state: the acceleration-level system is singular");
        rc = PD_ERR_INPUT;
        goto fail;
    }
    memcpy(yp + m->iu, b, sizeof(double) * (size_t)nq);
    memcpy(yp + m->ilam, b + nq, sizeof(double) * (size_t)nc);

    // What the start achieves, for the summary.
    pd_residual(m, y, yp, F);
    rep->res_F = max_abs(F, ny);
    for (int r = 0; r < nc; r++) {
        double gq = 0, wu = 0;
        for (int k = 0; k < nq; k++) {
            gq += J0E(m->inu + r, m->iq + k) * yp[m->iq + k];
            wu += J0E(m->ilam + r, m->iq + k) * yp[m->iq + k] + J0E(m->ilam + r, m->iu + k) * yp[m->iu + k];
        }
        rep->res_Wq = fmax(rep->res_Wq, fabs(gq));
        rep->res_Wu_dot = fmax(rep->res_Wu_dot, fabs(wu));
    }
#undef J0E
#undef BE
    rc = PD_OK;
fail:
    free(J0);
    free(J1);
    free(F);
    free(A);
    free(b);
    return rc;
}
