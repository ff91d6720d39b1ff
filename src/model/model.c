#include "model/model.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int pd_model_init(pd_model* m, int nlink, const double* mass, const double* length,
                  double gravity, double friction, double spring)
{
    memset(m, 0, sizeof(*m));
    if (nlink < 1) return -EINVAL;
    m->nlink = nlink;
    m->njoint = nlink - 1;
    m->nq = 2 * nlink;
    m->nc = nlink;
    m->ny = 2 * m->nq + 2 * m->nc;
    m->iq = 0;
    m->iu = m->nq;
    m->ilam = 2 * m->nq;
    m->inu = 2 * m->nq + m->nc;
    m->mass = malloc(sizeof(double) * (size_t)nlink);
    m->length = malloc(sizeof(double) * (size_t)nlink);
    m->inertia = malloc(sizeof(double) * (size_t)nlink);
    m->mtail = malloc(sizeof(double) * (size_t)nlink);
    m->jointlen = malloc(sizeof(double) * (size_t)(m->njoint ? m->njoint : 1));
    if (!m->mass || !m->length || !m->inertia || !m->mtail || !m->jointlen) {
        pd_model_free(m);
        return -ENOMEM;
    }
    double tail = 0;
    for (int i = nlink - 1; i >= 0; i--) {
        m->mass[i] = mass[i];
        m->length[i] = length[i];
        m->inertia[i] = mass[i] * length[i] * length[i] / 3.0;
        tail += mass[i];
        m->mtail[i] = tail;
    }
    for (int j = 0; j < m->njoint; j++) m->jointlen[j] = length[j] * length[j + 1];
    m->gravity = gravity;
    m->friction = friction;
    m->spring = spring;
    return 0;
}

void pd_model_free(pd_model* m)
{
    free(m->mass);
    free(m->length);
    free(m->inertia);
    free(m->mtail);
    free(m->jointlen);
    memset(m, 0, sizeof(*m));
}

/* Relative angle of joint j as the example measures it, asin(h_j/(l_j l_{j+1})),
 * and its derivative with respect to h_j.  Clamping keeps it finite when
 * drift or rounding pushes |h| past l_j l_{j+1}; the derivative is then 0,
 * as for the clamped function. */
static double joint_angle(const pd_model* m, const double* q, int j, double* dang_dh)
{
    const double* a = q + 2 * j;
    const double* b = a + 2;
    double L = m->jointlen[j];
    double s = (a[0] * b[1] - a[1] * b[0]) / L;
    if (s >= 1.0 || s <= -1.0) {
        if (dang_dh) *dang_dh = 0.0;
        return s > 0 ? M_PI_2 : -M_PI_2;
    }
    if (dang_dh) *dang_dh = 1.0 / (L * sqrt(1.0 - s * s));
    return asin(s);
}

static double joint_torque(const pd_model* m, const double* q, int j, double* dtau_dh)
{
    double ang = joint_angle(m, q, j, dtau_dh);
    if (dtau_dh) *dtau_dh *= m->spring;
    return m->spring * ang;
}

/* Net spring torque on body j: +tau_j from the joint to its tip side,
 * -tau_{j-1} from the joint to its root side. */
static double net_torque(const pd_model* m, const double* q, int j)
{
    double t = 0;
    if (j < m->njoint) t += joint_torque(m, q, j, NULL);
    if (j > 0) t -= joint_torque(m, q, j - 1, NULL);
    return t;
}

/* Per-link geometry: a = grad(phi) = (-y, x)/rho, H = Hess(phi), and the
 * quadratic velocity term c = w^T H w of the angular acceleration. */
typedef struct link_geom {
    double rho;
    double a[2];
    double H[2][2];
} link_geom;

static void geom(const double* r, link_geom* G)
{
    double x = r[0], y = r[1];
    double rho = x * x + y * y;
    double r2 = 1.0 / (rho * rho);
    G->rho = rho;
    G->a[0] = -y / rho;
    G->a[1] = x / rho;
    G->H[0][0] = 2 * x * y * r2;
    G->H[0][1] = G->H[1][0] = (y * y - x * x) * r2;
    G->H[1][1] = -2 * x * y * r2;
}

static double quad(const link_geom* G, const double* w)
{
    return G->H[0][0] * w[0] * w[0] + 2 * G->H[0][1] * w[0] * w[1] + G->H[1][1] * w[1] * w[1];
}

void pd_forces(const pd_model* m, const double* q, const double* u, double* h)
{
    double tail_vel[2] = { 0, 0 };  // sum_{k>=j} u_k, for friction
    for (int j = m->nlink - 1; j >= 0; j--) {
        const double* w = u + 2 * j;
        link_geom G;
        geom(q + 2 * j, &G);
        tail_vel[0] += w[0];
        tail_vel[1] += w[1];
        double s = net_torque(m, q, j) - m->inertia[j] * quad(&G, w);
        h[2 * j] = -m->friction * tail_vel[0] + s * G.a[0];
        h[2 * j + 1] = -m->gravity * m->mtail[j] - m->friction * tail_vel[1] + s * G.a[1];
    }
}

void pd_residual(const pd_model* m, const double* y, const double* yp, double* F)
{
    const int N = m->nlink;
    const double* q = y + m->iq;
    const double* u = y + m->iu;
    const double* qd = yp + m->iq;
    const double* ud = yp + m->iu;
    const double* lamd = yp + m->ilam;
    const double* nud = yp + m->inu;
    double* Fq = F + m->iq;
    double* Fu = F + m->iu;

    pd_forces(m, q, u, Fu);  // h, then M u' - h + W lam' in place
    // Translational inertia: row block j of M u' is
    // mtail[j] * sum_{k<=j} u'_k + sum_{k>j} mtail[k] u'_k.
    double tail_acc[2] = { 0, 0 };  // sum_{k>j} mtail[k] u'_k
    double head_acc[2] = { 0, 0 };  // sum_{k<=j} u'_k
    for (int k = 0; k < N; k++) {
        head_acc[0] += ud[2 * k];
        head_acc[1] += ud[2 * k + 1];
    }
    for (int j = N - 1; j >= 0; j--) {
        const double* r = q + 2 * j;
        const double* w = u + 2 * j;
        const double* wd = ud + 2 * j;
        double rho = r[0] * r[0] + r[1] * r[1];
        // I a a^T u' with a = (-y, x) / rho.
        double a[2] = { -r[1] / rho, r[0] / rho };
        double aw = a[0] * wd[0] + a[1] * wd[1], I = m->inertia[j];
        double Mu0 = m->mtail[j] * head_acc[0] + tail_acc[0] + I * a[0] * aw;
        double Mu1 = m->mtail[j] * head_acc[1] + tail_acc[1] + I * a[1] * aw;
        Fu[2 * j] = Mu0 - Fu[2 * j] + 2 * r[0] * lamd[j];
        Fu[2 * j + 1] = Mu1 - Fu[2 * j + 1] + 2 * r[1] * lamd[j];
        Fq[2 * j] = qd[2 * j] - w[0] - 2 * r[0] * nud[j];
        Fq[2 * j + 1] = qd[2 * j + 1] - w[1] - 2 * r[1] * nud[j];
        F[m->ilam + j] = 2 * (r[0] * w[0] + r[1] * w[1]);
        F[m->inu + j] = rho - m->length[j] * m->length[j];
        head_acc[0] -= wd[0];
        head_acc[1] -= wd[1];
        tail_acc[0] += m->mtail[j] * wd[0];
        tail_acc[1] += m->mtail[j] * wd[1];
    }
}

void pd_iteration_matrix(const pd_model* m, const double* y, const double* yp, double cj,
                         double* J)
{
    const int N = m->nlink, ny = m->ny;
    const double* q = y + m->iq;
    const double* u = y + m->iu;
    const double* ud = yp + m->iu;
    const double* lamd = yp + m->ilam;
    const double* nud = yp + m->inu;
    memset(J, 0, sizeof(double) * (size_t)ny * (size_t)ny);
#define JE(row, col) J[(size_t)(col) * (size_t)ny + (size_t)(row)]

    for (int j = 0; j < N; j++) {
        const double* r = q + 2 * j;
        const double* w = u + 2 * j;
        const double* wd = ud + 2 * j;
        const int rq = m->iq + 2 * j, ru = m->iu + 2 * j;
        const int cq = m->iq + 2 * j, cu = m->iu + 2 * j;
        link_geom G;
        geom(r, &G);
        double I = m->inertia[j];
        double x = r[0], yy = r[1], rho = G.rho;

        // q' - u - W nu'
        for (int d = 0; d < 2; d++) {
            JE(rq + d, cq + d) = -2 * nud[j];
            JE(rq + d, cu + d) = -1.0;
            JE(rq + d, m->inu + j) = -cj * 2 * r[d];
        }
        // cj * M in the u' columns: translational coupling with every link,
        // rotational inertia on the own block.
        for (int k = 0; k < N; k++) {
            double mt = m->mtail[j > k ? j : k];
            JE(ru, m->iu + 2 * k) += cj * mt;
            JE(ru + 1, m->iu + 2 * k + 1) += cj * mt;
        }
        for (int d = 0; d < 2; d++)
            for (int e = 0; e < 2; e++) JE(ru + d, cu + e) += cj * I * G.a[d] * G.a[e];
        // Friction: -dh/du = +friction for every link from j to the tip.
        for (int k = j; k < N; k++) {
            JE(ru, m->iu + 2 * k) += m->friction;
            JE(ru + 1, m->iu + 2 * k + 1) += m->friction;
        }
        // Rotational velocity term: h contains -I c a, dc/dw = 2 H w.
        double Hw[2] = { G.H[0][0] * w[0] + G.H[0][1] * w[1], G.H[1][0] * w[0] + G.H[1][1] * w[1] };
        for (int d = 0; d < 2; d++)
            for (int e = 0; e < 2; e++) JE(ru + d, cu + e) += I * G.a[d] * 2 * Hw[e];
        // + W lam'
        for (int d = 0; d < 2; d++) JE(ru + d, m->ilam + j) = cj * 2 * r[d];

        // Own-link q derivatives of M u' - h + W lam'.
        double c = quad(&G, w);
        double s = net_torque(m, q, j) - I * c;
        double aw = G.a[0] * wd[0] + G.a[1] * wd[1];
        double Hwd[2] = { G.H[0][0] * wd[0] + G.H[0][1] * wd[1],
                          G.H[1][0] * wd[0] + G.H[1][1] * wd[1] };
        double nn = 2 * x * yy * (w[0] * w[0] - w[1] * w[1]) + 2 * (yy * yy - x * x) * w[0] * w[1];
        double rho2 = rho * rho, rho3 = rho2 * rho;
        double dc[2] = {
            (2 * yy * (w[0] * w[0] - w[1] * w[1]) - 4 * x * w[0] * w[1]) / rho2 - 4 * x * nn / rho3,
            (2 * x * (w[0] * w[0] - w[1] * w[1]) + 4 * yy * w[0] * w[1]) / rho2 - 4 * yy * nn / rho3,
        };
        // d tau_net / d r_j from both adjacent joints.
        double dtn[2] = { 0, 0 };
        if (j < m->njoint) {
            double dt;
            joint_torque(m, q, j, &dt);
            const double* b = r + 2;
            dtn[0] += dt * b[1];
            dtn[1] -= dt * b[0];
        }
        if (j > 0) {
            double dt;
            joint_torque(m, q, j - 1, &dt);
            const double* p = r - 2;
            dtn[0] -= dt * -p[1];
            dtn[1] -= dt * p[0];
        }
        for (int d = 0; d < 2; d++)
            for (int e = 0; e < 2; e++) {
                double dR = I * (G.H[d][e] * aw + G.a[d] * Hwd[e]);
                double dh = (dtn[e] - I * dc[e]) * G.a[d] + s * G.H[d][e];
                JE(ru + d, cq + e) = dR - dh + (d == e ? 2 * lamd[j] : 0.0);
            }
        // Neighbour-link q derivatives come only through the spring torques.
        if (j < m->njoint) {  // tau_j depends on r_{j+1}: dh_j/d(x,y)_{j+1} = (-y_j, x_j)
            double dt;
            joint_torque(m, q, j, &dt);
            double dk[2] = { dt * -yy, dt * x };
            for (int d = 0; d < 2; d++)
                for (int e = 0; e < 2; e++) JE(ru + d, cq + 2 + e) = -dk[e] * G.a[d];
        }
        if (j > 0) {  // -tau_{j-1} depends on r_{j-1}: dh_{j-1}/d(x,y)_{j-1} = (y_j, -x_j)
            double dt;
            joint_torque(m, q, j - 1, &dt);
            double dk[2] = { -dt * yy, dt * x };
            for (int d = 0; d < 2; d++)
                for (int e = 0; e < 2; e++) JE(ru + d, cq - 2 + e) = -dk[e] * G.a[d];
        }

        // W^T u and g rows.
        for (int e = 0; e < 2; e++) {
            JE(m->ilam + j, cq + e) = 2 * w[e];
            JE(m->ilam + j, cu + e) = 2 * r[e];
            JE(m->inu + j, cq + e) = 2 * r[e];
        }
        // q' column of the kinematic rows.
        for (int d = 0; d < 2; d++) JE(rq + d, m->iq + 2 * j + d) += cj;
    }
#undef JE
}

void pd_energies(const pd_model* m, const double* y, double* e)
{
    const double* q = y + m->iq;
    const double* u = y + m->iu;
    double kin = 0, pot = 0, spr = 0;
    double V[2] = { 0, 0 }, Y = 0;
    for (int i = 0; i < m->nlink; i++) {
        const double* r = q + 2 * i;
        const double* w = u + 2 * i;
        V[0] += w[0];
        V[1] += w[1];
        Y += r[1];
        double omega = (r[0] * w[1] - r[1] * w[0]) / (r[0] * r[0] + r[1] * r[1]);
        kin += 0.5 * m->mass[i] * (V[0] * V[0] + V[1] * V[1]) + 0.5 * m->inertia[i] * omega * omega;
        pot += m->mass[i] * m->gravity * Y;
    }
    for (int j = 0; j < m->njoint; j++) {
        double ang = joint_angle(m, q, j, NULL);
        spr += 0.5 * m->spring * ang * ang;
    }
    e[PD_E_KINETIC] = kin;
    e[PD_E_POTENTIAL] = pot;
    e[PD_E_SPRING] = spr;
    e[PD_E_TOTAL] = kin + pot + spr;
}

double pd_friction_power(const pd_model* m, const double* u)
{
    // The friction force on u_j is -friction * sum_{k>=j} u_k (see pd_residual),
    // so the power is friction * sum_j u_j . sum_{k>=j} u_k.
    double tail[2] = { 0, 0 }, p = 0;
    for (int j = m->nlink - 1; j >= 0; j--) {
        tail[0] += u[2 * j];
        tail[1] += u[2 * j + 1];
        p += u[2 * j] * tail[0] + u[2 * j + 1] * tail[1];
    }
    return m->friction * p;
}

void pd_constraints(const pd_model* m, const double* q, double* g)
{
    for (int i = 0; i < m->nlink; i++)
        g[i] = q[2 * i] * q[2 * i] + q[2 * i + 1] * q[2 * i + 1] - m->length[i] * m->length[i];
}

void pd_joint_hz(const pd_model* m, const double* q, double* h)
{
    for (int j = 0; j < m->njoint; j++)
        h[j] = q[2 * j] * q[2 * j + 3] - q[2 * j + 1] * q[2 * j + 2];
}

void pd_joint_dot(const pd_model* m, const double* q, double* d)
{
    for (int j = 0; j < m->njoint; j++)
        d[j] = q[2 * j] * q[2 * j + 2] + q[2 * j + 1] * q[2 * j + 3];
}
