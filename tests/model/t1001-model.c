/* The model against the example's sympy-generated vectors: residual,
 * energies, and the analytic iteration matrix against central differences. */
#include <math.h>

#include "csv.h"
#include "model/model.h"
#include "tap.h"

#define NY 12  /* the reference vectors are for two links */

static double rel(double a, double b) { return fabs(a - b) / fmax(1.0, fabs(b)); }

/* The model of row r (parameters m, l, g, reibung, k_spring from column c_m
 * on, equal links) and its v, vp (vp may be NULL). */
static void row_model(const csv_table* t, int r, int c_m, int c_v, int c_vp, pd_model* m, double* y,
                      double* yp)
{
    double mass[2], len[2];
    mass[0] = mass[1] = csv_at(t, r, c_m);
    len[0] = len[1] = csv_at(t, r, c_m + 1);
    pd_model_init(m, 2, mass, len, csv_at(t, r, c_m + 2), csv_at(t, r, c_m + 3), csv_at(t, r, c_m + 4));
    for (int i = 0; i < NY; i++) {
        y[i] = csv_at(t, r, c_v + i);
        if (yp) yp[i] = csv_at(t, r, c_vp + i);
    }
}

static void test_residuals(void)
{
    char path[512];
    csv_table t;
    if (!ok(csv_read(test_data_path("residual_vectors.csv", path, sizeof path), &t) == 0,
            "read %s", path)) return;
    int c_m = csv_col(&t, "m"), c_v = csv_col(&t, "v0"), c_vp = csv_col(&t, "vp0"),
        c_F = csv_col(&t, "F0");
    double worst = 0;
    int worst_row = -1, nan_seen = 0;
    for (int r = 0; r < t.nrow; r++) {
        double y[NY], yp[NY], F[NY];
        pd_model m;
        row_model(&t, r, c_m, c_v, c_vp, &m, y, yp);
        pd_residual(&m, y, yp, F);
        for (int i = 0; i < NY; i++) {
            if (!isfinite(F[i])) nan_seen++;
            double e = rel(F[i], csv_at(&t, r, c_F + i));
            if (e > worst) { worst = e; worst_row = r; }
        }
        pd_model_free(&m);
    }
    ok(t.nrow == 200, "200 residual vectors (%d)", t.nrow);
    ok(nan_seen == 0, "residual finite everywhere");
    ok(worst <= 1e-12, "residual |dF| <= 1e-12 max(1,|F|): worst %.3g at row %d", worst, worst_row);
    csv_free(&t);
}

static void test_energies(void)
{
    char path[512];
    csv_table t;
    if (!ok(csv_read(test_data_path("energy_vectors.csv", path, sizeof path), &t) == 0,
            "read %s", path)) return;
    int c_m = csv_col(&t, "m"), c_v = csv_col(&t, "v0"), c_k = csv_col(&t, "kinetic");
    double worst[3] = { 0, 0, 0 };
    for (int r = 0; r < t.nrow; r++) {
        double y[NY], e[PD_NENERGY];
        pd_model m;
        row_model(&t, r, c_m, c_v, 0, &m, y, NULL);
        pd_energies(&m, y, e);
        for (int k = 0; k < 3; k++) worst[k] = fmax(worst[k], rel(e[k], csv_at(&t, r, c_k + k)));
        if (e[PD_E_TOTAL] != e[0] + e[1] + e[2]) worst[0] = INFINITY;  // total must be the sum
        pd_model_free(&m);
    }
    ok(worst[0] <= 1e-13, "kinetic within 1e-13: %.3g", worst[0]);
    ok(worst[1] <= 1e-13, "potential within 1e-13: %.3g", worst[1]);
    ok(worst[2] <= 1e-13, "spring within 1e-13: %.3g", worst[2]);
    csv_free(&t);
}

/* Central differences of F in y and y' give dF/dy + cj dF/dy'. */
static double jacobian_error(const pd_model* m, const double* y0, const double* yp0, double cj)
{
    int ny = m->ny;
    double* J = malloc(sizeof(double) * ny * ny);
    double* Fp = malloc(sizeof(double) * ny);
    double* Fm = malloc(sizeof(double) * ny);
    double* y = malloc(sizeof(double) * ny);
    double* yp = malloc(sizeof(double) * ny);
    pd_iteration_matrix(m, y0, yp0, cj, J);
    double worst = 0;
    for (int c = 0; c < ny; c++) {
        double fd[64] = { 0 };
        for (int pass = 0; pass < 2; pass++) {
            memcpy(y, y0, sizeof(double) * ny);
            memcpy(yp, yp0, sizeof(double) * ny);
            double* v = pass ? yp : y;
            double h = 1e-6 * fmax(1.0, fabs(v[c]));
            v[c] += h;
            pd_residual(m, y, yp, Fp);
            v[c] -= 2 * h;
            pd_residual(m, y, yp, Fm);
            for (int r = 0; r < ny; r++) fd[r] += (pass ? cj : 1.0) * (Fp[r] - Fm[r]) / (2 * h);
        }
        for (int r = 0; r < ny; r++) worst = fmax(worst, fabs(J[c * ny + r] - fd[r]) / fmax(1.0, fabs(fd[r])));
    }
    free(J); free(Fp); free(Fm); free(y); free(yp);
    return worst;
}

static void test_jacobian(void)
{
    char path[512];
    csv_table t;
    if (!ok(csv_read(test_data_path("residual_vectors.csv", path, sizeof path), &t) == 0,
            "read %s", path)) return;
    int c_m = csv_col(&t, "m"), c_v = csv_col(&t, "v0"), c_vp = csv_col(&t, "vp0");
    double worst = 0;
    for (int r = 0; r < t.nrow; r++) {
        double y[NY], yp[NY];
        pd_model m;
        row_model(&t, r, c_m, c_v, c_vp, &m, y, yp);
        worst = fmax(worst, jacobian_error(&m, y, yp, 1.0 / 0.0137));
        pd_model_free(&m);
    }
    ok(worst <= 1e-6, "iteration matrix = central differences on 200 vectors: worst rel %.3g", worst);
    csv_free(&t);

    // A chain of 4 unequal links, friction and spring, random state: every
    // coupling term of the general-N code is exercised.
    double mass[4] = { 0.7, 1.3, 0.4, 2.0 }, len[4] = { 1.1, 0.6, 1.7, 0.9 };
    pd_model m;
    pd_model_init(&m, 4, mass, len, 9.81, 0.35, 4.5);
    double y[24], yp[24];
    unsigned s = 12345;
    for (int i = 0; i < m.ny; i++) {
        s = s * 1103515245u + 12345u;
        y[i] = ((s >> 8) % 20000) / 10000.0 - 1.0;
        s = s * 1103515245u + 12345u;
        yp[i] = ((s >> 8) % 20000) / 5000.0 - 2.0;
    }
    ok(jacobian_error(&m, y, yp, 57.0) <= 1e-6, "iteration matrix, 4 unequal links: %.3g",
       jacobian_error(&m, y, yp, 57.0));
    // On the manifold, rest position: residual of gravity is balanced by lam'.
    pd_model_free(&m);
}

static void test_clamp(void)
{
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0, 17.5);
    // Off the manifold with |h_z| > l^2: the example's asin would be NaN.
    double y[NY] = { 2.2, 0, 0, 2.3, 0.1, 0.2, 0.3, 0.4, 0, 0, 0, 0 }, yp[NY] = { 0 }, F[NY], e[4];
    pd_residual(&m, y, yp, F);
    pd_energies(&m, y, e);
    int finite = 1;
    for (int i = 0; i < NY; i++) finite &= isfinite(F[i]);
    ok(finite && isfinite(e[PD_E_SPRING]), "|h_z| > l^2 gives finite residual and energy");
    ok(fabs(e[PD_E_SPRING] - 0.5 * 17.5 * M_PI_2 * M_PI_2) < 1e-12, "clamped spring energy = k/2 (pi/2)^2");
    pd_model_free(&m);
    pd_model_init(&m, 2, mass, len, 9.81, 0, 0.0);
    pd_energies(&m, y, e);
    ok(e[PD_E_SPRING] == 0.0, "k = 0 gives exactly zero spring energy off the manifold");
    pd_model_free(&m);
}

int main(void)
{
    test_residuals();
    test_energies();
    test_jacobian();
    test_clamp();
    return tap_done();
}
