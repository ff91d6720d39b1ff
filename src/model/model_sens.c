#include "model/model_sens.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/dense_lu.h"
#include "model/formulation.h"

static const char* const kind_names[] = { "theta", "omega", "mass", "length", "gravity", "friction",
                                          "spring" };

static int per_link(int kind) { return kind <= PD_SENS_LENGTH; }

const char* pd_sens_name(const pd_sens_param* p, char* buf, size_t size)
{
    if (per_link(p->kind)) snprintf(buf, size, "%s%d", kind_names[p->kind], p->link + 1);
    else snprintf(buf, size, "%s", kind_names[p->kind]);
    return buf;
}

/* Canonical position of a parameter: theta_i, omega_i link by link, then
 * mass_i, length_i link by link, then gravity, friction, spring. */
static int rank(const pd_sens_param* p, int nlink)
{
    if (p->kind <= PD_SENS_OMEGA) return 2 * p->link + p->kind;
    if (p->kind <= PD_SENS_LENGTH) return 2 * nlink + 2 * p->link + (p->kind - PD_SENS_MASS);
    return 4 * nlink + (p->kind - PD_SENS_GRAVITY);
}

int pd_sens_parse(const char* list, int nlink, pd_sens_param* out, char* why, size_t size)
{
    int nall = PD_SENS_MAX(nlink);
    unsigned char want[PD_SENS_MAX(64)];
    pd_sens_param all[PD_SENS_MAX(64)];
    if (nlink < 1 || nlink > 64) {
        snprintf(why, size, "links must be 1..64");
        return -1;
    }
    for (int i = 0; i < nlink; i++)
        for (int k = 0; k <= PD_SENS_LENGTH; k++) {
            pd_sens_param p = { k, i };
            all[rank(&p, nlink)] = p;
        }
    for (int k = PD_SENS_GRAVITY; k <= PD_SENS_SPRING; k++) {
        pd_sens_param p = { k, 0 };
        all[rank(&p, nlink)] = p;
    }
    memset(want, 0, sizeof want);
    const char* s = list ? list : "";
    const char* t = s;
    while (*t == ' ' || *t == '\t') t++;
    if (!*t) return 0;  // an empty list: no sensitivities
    if (strncmp(t, "none", 4) == 0) {
        const char* e = t + 4;
        while (*e == ' ' || *e == '\t') e++;
        if (!*e) return 0;
    }
    for (;;) {
        while (*s == ' ' || *s == '\t') s++;
        const char* e = s;
        while (*e && *e != ',') e++;
        const char* b = e;
        while (b > s && (b[-1] == ' ' || b[-1] == '\t')) b--;
        size_t n = (size_t)(b - s);
        if (n == 0) {
            snprintf(why, size, "an empty entry in the list");
            return -1;
        }
        int hit = 0;
        if (n == 7 && strncmp(s, "initial", 7) == 0) {
            for (int r = 0; r < 2 * nlink; r++) want[r] = 1;
            hit = 1;
        } else if (n == 5 && strncmp(s, "model", 5) == 0) {
            for (int r = 2 * nlink; r < nall; r++) want[r] = 1;
            hit = 1;
        } else {
            char name[32];
            for (int r = 0; r < nall && !hit; r++) {
                pd_sens_name(&all[r], name, sizeof name);
                if (strlen(name) == n && strncmp(name, s, n) == 0) want[r] = hit = 1;
            }
        }
        if (!hit) {
            snprintf(why, size, "'%.*s' is not a parameter: initial, model, theta<i>, omega<i>, "
                     "mass<i>, length<i> (i = 1..%d), gravity, friction or spring",
                     (int)(n > 40 ? 40 : n), s, nlink);
            return -1;
        }
        if (!*e) break;
        s = e + 1;
    }
    int k = 0;
    for (int r = 0; r < nall; r++)
        if (want[r]) out[k++] = all[r];
    return k;
}

/* Geometry of link j at y: a = (-y, x)/rho and the quadratic velocity term
 * c = w^T Hess(phi) w of the angular acceleration (as model.c has them). */
static void link_terms(const double* r, const double* w, double* a, double* c)
{
    double x = r[0], yy = r[1], rho = x * x + yy * yy, r2 = 1.0 / (rho * rho);
    a[0] = -yy / rho;
    a[1] = x / rho;
    *c = (2 * x * yy * (w[0] * w[0] - w[1] * w[1]) + 2 * (yy * yy - x * x) * w[0] * w[1]) * r2;
}

/* asin(h_j/L_j) and its derivative with respect to L_j (0 where clamped,
 * as model.c clamps). */
static double joint_angle_dL(const pd_model* m, const double* q, int j, double* dL)
{
    const double* a = q + 2 * j;
    const double* b = a + 2;
    double L = m->jointlen[j], s = (a[0] * b[1] - a[1] * b[0]) / L;
    if (s >= 1.0 || s <= -1.0) {
        *dL = 0.0;
        return s > 0 ? M_PI_2 : -M_PI_2;
    }
    *dL = -s / (L * sqrt(1.0 - s * s));
    return asin(s);
}

/* d(M u' - h)/dp for the u rows (nq) at (q, u, u'); gl: the constraint rows'
 * d(-l_i^2)/dp into *gl (link *gi), or none. */
static void du_rows(const pd_model* m, const pd_sens_param* p, const double* q, const double* u,
                    const double* ud, double* Fu, double* gl, int* gi)
{
    const int N = m->nlink;
    memset(Fu, 0, sizeof(double) * (size_t)m->nq);
    *gi = -1;
    *gl = 0.0;
    switch (p->kind) {
    case PD_SENS_GRAVITY:
        for (int j = 0; j < N; j++) Fu[2 * j + 1] = m->mtail[j];
        break;
    case PD_SENS_FRICTION: {
        double tail[2] = { 0, 0 };
        for (int j = N - 1; j >= 0; j--) {
            tail[0] += u[2 * j];
            tail[1] += u[2 * j + 1];
            Fu[2 * j] = tail[0];
            Fu[2 * j + 1] = tail[1];
        }
        break;
    }
    case PD_SENS_SPRING:
        for (int j = 0; j < N; j++) {
            double a[2], c, dL, net = 0;
            link_terms(q + 2 * j, u + 2 * j, a, &c);
            if (j < m->njoint) net += joint_angle_dL(m, q, j, &dL);
            if (j > 0) net -= joint_angle_dL(m, q, j - 1, &dL);
            Fu[2 * j] = -net * a[0];
            Fu[2 * j + 1] = -net * a[1];
        }
        break;
    case PD_SENS_MASS: {
        int i = p->link;
        double acc[2] = { 0, 0 };  // P_i'' = sum_{k<=i} u'_k
        for (int k = 0; k <= i; k++) {
            acc[0] += ud[2 * k];
            acc[1] += ud[2 * k + 1];
        }
        for (int j = 0; j <= i; j++) {
            Fu[2 * j] = acc[0];
            Fu[2 * j + 1] = acc[1] + m->gravity;
        }
        double a[2], c, l = m->length[i];
        link_terms(q + 2 * i, u + 2 * i, a, &c);
        double f = l * l / 3.0 * (a[0] * ud[2 * i] + a[1] * ud[2 * i + 1] + c);
        Fu[2 * i] += f * a[0];
        Fu[2 * i + 1] += f * a[1];
        break;
    }
    case PD_SENS_LENGTH: {
        int i = p->link;
        double a[2], c, l = m->length[i];
        link_terms(q + 2 * i, u + 2 * i, a, &c);
        double f = 2.0 * m->mass[i] * l / 3.0 * (a[0] * ud[2 * i] + a[1] * ud[2 * i + 1] + c);
        Fu[2 * i] += f * a[0];
        Fu[2 * i + 1] += f * a[1];
        // The spring torques of the joints at both ends of link i: tau_j
        // enters link j with +a_j and link j+1 with -a_{j+1}.
        for (int j = i - 1; j <= i; j++) {
            if (j < 0 || j >= m->njoint) continue;
            double dL;
            joint_angle_dL(m, q, j, &dL);
            double dtau = m->spring * dL * (j == i ? m->length[i + 1] : m->length[i - 1]);
            double aj[2], aj1[2], cc;
            link_terms(q + 2 * j, u + 2 * j, aj, &cc);
            link_terms(q + 2 * j + 2, u + 2 * j + 2, aj1, &cc);
            Fu[2 * j] -= dtau * aj[0];
            Fu[2 * j + 1] -= dtau * aj[1];
            Fu[2 * j + 2] += dtau * aj1[0];
            Fu[2 * j + 3] += dtau * aj1[1];
        }
        *gi = i;
        *gl = -2.0 * l;
        break;
    }
    default:  // initial values: F does not depend on them
        break;
    }
}

void pd_sens_dfdp(int form, const pd_model* m, const pd_sens_param* p, const double* y,
                  const double* yp, double* dF, double* work)
{
    (void)work;
    double gl;
    int gi;
    memset(dF, 0, sizeof(double) * (size_t)m->ny);
    // u' is the same unknown in every DAE formulation; lam' enters F_u only
    // through W, which no parameter changes.
    du_rows(m, p, y + m->iq, y + m->iu, yp + m->iu, dF + m->iu, &gl, &gi);
    if (gi < 0) return;
    // Which row holds g_i = |r_i|^2 - l_i^2 (model_dae.h).
    if (form == PD_FORM_HA_INDEX1 || form == PD_FORM_GGL) dF[m->inu + gi] = gl;
    else if (form == PD_FORM_INDEX3) dF[m->ilam + gi] = gl;
}

int pd_sens_derivative(const pd_model* m, const pd_sens_param* p, const double* y0, const double* yp0,
                       const double* s, double* sp)
{
    const int ny = m->ny, nq = m->nq, nc = m->nc, na = nq + nc;
    int rc = -1;
    double* J0 = malloc(sizeof(double) * (size_t)ny * (size_t)ny);  // dF/dy
    double* J1 = malloc(sizeof(double) * (size_t)ny * (size_t)ny);  // dF/dy + dF/dy'
    double* A = malloc(sizeof(double) * (size_t)na * (size_t)na);
    double* b = malloc(sizeof(double) * (size_t)(na + ny));
    if (!J0 || !J1 || !A || !b) goto fail;
    double* dF = b + na;
    memset(sp, 0, sizeof(double) * (size_t)ny);
    // s'(0): s_q' = s_u and s_nu' = 0 (the linearised q rows with nu' = 0;
    // the linearised W^T q' = 0 holds then), and (s_u', s_lam') from the
    // linearised Lagrange equations and hidden constraint:
    //   M s_u' + W s_lam' = -(F_y s + F_p)_u
    //   W^T s_u'         = -2 (s_r . u' + 2 u . s_u)   per link
    memcpy(sp + m->iq, s + m->iu, sizeof(double) * (size_t)nq);
    pd_iteration_matrix(m, y0, yp0, 0.0, J0);
    pd_iteration_matrix(m, y0, yp0, 1.0, J1);
    pd_sens_dfdp(PD_FORM_HA_INDEX1, m, p, y0, yp0, dF, NULL);
#define JE(J, r, c) (J)[(size_t)(c) * (size_t)ny + (size_t)(r)]
    for (int c = 0; c < na; c++) {
        int col = c < nq ? m->iu + c : m->ilam + (c - nq);
        for (int r = 0; r < nq; r++) A[c * na + r] = JE(J1, m->iu + r, col) - JE(J0, m->iu + r, col);
        for (int r = 0; r < nc; r++) A[c * na + nq + r] = c < nq && c / 2 == r ? 2 * y0[m->iq + c] : 0.0;
    }
    for (int r = 0; r < nq; r++) {
        double v = dF[m->iu + r];
        // F_y s, and F_y' s' for the q' columns (zero in the u rows) —
        // only q and u columns of F_y are nonzero (F ignores lam, nu).
        for (int k = 0; k < 2 * nq; k++) v += JE(J0, m->iu + r, k) * s[k];
        b[r] = -v;
    }
#undef JE
    for (int i = 0; i < nc; i++) {
        const double* sr = s + m->iq + 2 * i;
        const double* su = s + m->iu + 2 * i;
        const double* w = y0 + m->iu + 2 * i;
        const double* wd = yp0 + m->iu + 2 * i;
        b[nq + i] = -2.0 * (sr[0] * wd[0] + sr[1] * wd[1] + 2.0 * (w[0] * su[0] + w[1] * su[1]));
    }
    if (pd_dense_solve(A, b, na) < 0) goto fail;
    memcpy(sp + m->iu, b, sizeof(double) * (size_t)nq);
    memcpy(sp + m->ilam, b + nq, sizeof(double) * (size_t)nc);
    rc = 0;
fail:
    free(J0);
    free(J1);
    free(A);
    free(b);
    return rc;
}

int pd_sens_initial(const pd_model* m, const pd_sens_param* p, const double* y0, const double* yp0,
                    double* s, double* sp)
{
    const int ny = m->ny;
    int rc = -1;
    memset(s, 0, sizeof(double) * (size_t)ny);
    memset(sp, 0, sizeof(double) * (size_t)ny);
    // s(0): the start's dependence on p at fixed angles and rates.
    if (p->kind == PD_SENS_THETA || p->kind == PD_SENS_OMEGA || p->kind == PD_SENS_LENGTH) {
        int i = p->link;
        const double* r = y0 + m->iq + 2 * i;
        const double* w = y0 + m->iu + 2 * i;
        double rho = r[0] * r[0] + r[1] * r[1], om = (r[0] * w[1] - r[1] * w[0]) / rho;
        double* sq = s + m->iq + 2 * i;
        double* su = s + m->iu + 2 * i;
        if (p->kind == PD_SENS_THETA) {  // r and u = omega (-y, x) turn together
            sq[0] = -r[1];
            sq[1] = r[0];
            su[0] = -om * r[0];
            su[1] = -om * r[1];
        } else if (p->kind == PD_SENS_OMEGA) {
            su[0] = -r[1];
            su[1] = r[0];
        } else {  // r and u scale with the length
            double l = m->length[i];
            sq[0] = r[0] / l;
            sq[1] = r[1] / l;
            su[0] = w[0] / l;
            su[1] = w[1] / l;
        }
    }
    if (pd_sens_derivative(m, p, y0, yp0, s, sp) < 0) goto fail;
    rc = 0;
fail:
    return rc;
}

void pd_sens_to_angles(const pd_model* m, const double* y, const double* s, double* out)
{
    for (int i = 0; i < m->nlink; i++) {
        const double* r = y + m->iq + 2 * i;
        const double* w = y + m->iu + 2 * i;
        const double* dr = s + m->iq + 2 * i;
        const double* dw = s + m->iu + 2 * i;
        double rho = r[0] * r[0] + r[1] * r[1];
        double om = (r[0] * w[1] - r[1] * w[0]) / rho;
        out[i] = (r[0] * dr[1] - r[1] * dr[0]) / rho;
        out[m->nlink + i] = (dr[0] * w[1] + r[0] * dw[1] - dr[1] * w[0] - r[1] * dw[0]) / rho
                            - om * 2.0 * (r[0] * dr[0] + r[1] * dr[1]) / rho;
    }
}
