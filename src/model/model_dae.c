#include "model/model_dae.h"

#include <math.h>
#include <string.h>

#include "model/formulation.h"

#define JE(J, ny, row, col) (J)[(size_t)(col) * (size_t)(ny) + (size_t)(row)]

/* The ha-index1 residual is linear in (lam', nu'), and no other variant has
 * terms in those slots' derivatives, so every variant is evaluated through
 * it with the slots' values put where ha-index1 has their derivatives. */
static void substitute(int form, const pd_model* m, const double* y, const double* yp, double* ys)
{
    memcpy(ys, yp, sizeof(double) * (size_t)m->ny);
    for (int i = 0; i < m->nc; i++) {
        ys[m->ilam + i] = y[m->ilam + i];
        ys[m->inu + i] = form == PD_FORM_GGL ? y[m->inu + i] : 0.0;
    }
}

void pd_dae_residual(int form, const pd_model* m, const double* y, const double* yp, double* F,
                     double* work)
{
    if (form == PD_FORM_HA_INDEX1) {
        pd_residual(m, y, yp, F);
        return;
    }
    substitute(form, m, y, yp, work);
    pd_residual(m, y, work, F);
    if (form == PD_FORM_GGL) return;
    for (int j = 0; j < m->nc; j++) {
        const double* r = y + m->iq + 2 * j;
        const double* w = y + m->iu + 2 * j;
        const double* wd = yp + m->iu + 2 * j;
        if (form == PD_FORM_INDEX1)
            F[m->ilam + j] = 2 * (r[0] * wd[0] + r[1] * wd[1]) + 2 * (w[0] * w[0] + w[1] * w[1]);
        else
            F[m->ilam + j] = r[0] * r[0] + r[1] * r[1] - m->length[j] * m->length[j];
        F[m->inu + j] = y[m->inu + j];
    }
}

void pd_dae_jacobian(int form, const pd_model* m, const double* y, const double* yp, double cj,
                     double* J, double* work)
{
    const int ny = m->ny, nc = m->nc;
    if (form == PD_FORM_HA_INDEX1) {
        pd_iteration_matrix(m, y, yp, cj, J);
        return;
    }
    substitute(form, m, y, yp, work);
    pd_iteration_matrix(m, y, work, cj, J);
    // Columns of the undifferentiated slots: dF/da = (cj dF/da') / cj.
    for (int i = 0; i < nc; i++)
        for (int r = 0; r < ny; r++) {
            JE(J, ny, r, m->ilam + i) /= cj;
            if (form == PD_FORM_GGL) JE(J, ny, r, m->inu + i) /= cj;
            else JE(J, ny, r, m->inu + i) = 0.0;
        }
    if (form == PD_FORM_GGL) return;
    for (int j = 0; j < nc; j++) {
        const int ra = m->ilam + j, rb = m->inu + j;
        for (int c = 0; c < ny; c++) JE(J, ny, ra, c) = JE(J, ny, rb, c) = 0.0;
        const double* r = y + m->iq + 2 * j;
        const double* w = y + m->iu + 2 * j;
        const double* wd = yp + m->iu + 2 * j;
        for (int e = 0; e < 2; e++) {
            if (form == PD_FORM_INDEX1) {
                JE(J, ny, ra, m->iq + 2 * j + e) = 2 * wd[e];
                JE(J, ny, ra, m->iu + 2 * j + e) = 4 * w[e] + cj * 2 * r[e];
            } else {
                JE(J, ny, ra, m->iq + 2 * j + e) = 2 * r[e];
            }
        }
        JE(J, ny, rb, rb) = 1.0;
    }
}

void pd_dae_id(int form, const pd_model* m, int errtest_lam, int errtest_nu, double* id)
{
    for (int i = 0; i < m->ny; i++) id[i] = 1.0;
    int lam_in = form == PD_FORM_HA_INDEX1 && errtest_lam;
    int nu_in = form == PD_FORM_HA_INDEX1 && errtest_nu;
    for (int i = 0; i < m->nc; i++) {
        if (!lam_in) id[m->ilam + i] = 0.0;
        if (!nu_in) id[m->inu + i] = 0.0;
    }
}

void pd_dae_initial(int form, const pd_model* m, const double* y0, const double* yp0, double* y,
                    double* yp)
{
    memcpy(y, y0, sizeof(double) * (size_t)m->ny);
    memcpy(yp, yp0, sizeof(double) * (size_t)m->ny);
    if (form == PD_FORM_HA_INDEX1) return;
    // The multipliers themselves: ha-index1's lam' (and nu' for ggl's mu).
    for (int i = 0; i < m->nc; i++) {
        y[m->ilam + i] = yp0[m->ilam + i];
        y[m->inu + i] = form == PD_FORM_GGL ? yp0[m->inu + i] : 0.0;
        yp[m->ilam + i] = yp[m->inu + i] = 0.0;
    }
}

void pd_dae_output(int form, const pd_model* m, const double* y, const double* yp, double* yo,
                   double* ypo)
{
    memcpy(yo, y, sizeof(double) * (size_t)m->ny);
    memcpy(ypo, yp, sizeof(double) * (size_t)m->ny);
    if (form == PD_FORM_HA_INDEX1) return;
    for (int i = 0; i < m->nc; i++) {
        yo[m->ilam + i] = yo[m->inu + i] = NAN;
        ypo[m->ilam + i] = y[m->ilam + i];
        ypo[m->inu + i] = form == PD_FORM_GGL ? y[m->inu + i] : NAN;
    }
}

const char* pd_dae_failure_note(int form)
{
    if (form != PD_FORM_INDEX3) return NULL;
    return "index-3 DAE (g = 0 only): IDA's BDF cannot integrate it, its Newton and error tests "
           "break down as the step size collapses; that is the result, not a bug "
           "(ggl and ha-index1 stabilise the same constraints)";
}
