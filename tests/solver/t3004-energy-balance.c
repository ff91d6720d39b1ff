/* Energy balance and the absolute data columns: with friction the work
 * integrated under error control (IDAS's quadrature; one more state of CVODE
 * and ARKODE for the ODE formulations) balances the lost energy (E + W_diss
 * constant) and agrees with an independent integral of the friction power
 * over the samples; without friction nothing is dissipated.  X_i, Y_i,
 * theta_i, omega_i agree with the link vectors and with each other. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pd_error.h"
#include "pipeline/pipeline.h"
#include "tap.h"

static int run(const char* const* set, int nset, pd_scenario* sc, pd_pipeline_result* res)
{
    char err[512];
    if (pd_scenario_default(sc) < 0) return -1;
    for (int i = 0; i < nset; i++)
        if (pd_scenario_set(sc, set[i], err, sizeof err) < 0) return -1;
    if (pd_scenario_finish(sc, err, sizeof err) < 0) return -1;
    pd_pipeline_settings ps;
    pd_pipeline_default_settings(&ps);
    ps.data = ps.figures = ps.animation = 0;
    ps.keep_traj = 1;
    return pd_pipeline_run(sc, &ps, res, err, sizeof err);
}

static double col_range(const double* v, int n)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
    }
    return hi - lo;
}

static void check_friction(double friction, int links, const char* form, const char* method)
{
    char fr[64], ln[64], fo[64], me[64];
    snprintf(fr, sizeof fr, "model.friction=%g", friction);
    snprintf(ln, sizeof ln, "model.links=%d", links);
    snprintf(fo, sizeof fo, "solver.formulation=%s", form);
    snprintf(me, sizeof me, "solver.method=%s", method);
    const char* set[] = { fr, fo, me, "solver.samples=4001", ln, "model.mass=0.5,1,2" };
    pd_scenario sc;
    pd_pipeline_result res;
    int nset = links == 3 ? 6 : 4;
    int rc = run(set, nset, &sc, &res);
    ok(rc == 0, "%s (%s), friction %g, %d links: run succeeds (%d)", form, method, friction, links, rc);
    const pd_traj* tr = &res.traj;
    const pd_model* m = &res.model;
    int n = tr->nrow;
    const double* t = tr->col[tr->c_t];
    const double* E = tr->col[tr->c_energy + 3];
    const double* W = tr->col[tr->c_dissipated];
    ok(n == 4001 && W[0] == 0.0, "dissipated starts at 0 (%g)", n ? W[0] : NAN);
    int mono = 1;
    for (int k = 1; k < n; k++) mono &= W[k] >= W[k - 1] - 1e-12;
    ok(mono, "dissipated never decreases");
    double* bal = malloc(sizeof(double) * (size_t)n);
    for (int k = 0; k < n; k++) bal[k] = E[k] + W[k];
    double dev = col_range(E, n), berr = col_range(bal, n);
    if (friction > 0) {
        ok(dev > 1.0, "friction %g: the total energy changes by %.3g J", friction, dev);
        ok(berr < 1e-5 * dev, "E + W_diss is constant: %.3g J against a loss of %.3g J", berr, dev);
        ok(fabs(res.digest.balance_error - berr) <= 1e-12 * dev && res.digest.friction,
           "the digest states the same balance error (%.3g J)", res.digest.balance_error);
        // Independent: Simpson's rule on the friction power at the samples.
        double* y = calloc((size_t)m->ny, sizeof(double));
        double* p = malloc(sizeof(double) * (size_t)n);
        for (int k = 0; k < n; k++) {
            for (int i = 0; i < m->nq; i++) y[m->iu + i] = tr->col[tr->c_u + i][k];
            p[k] = pd_friction_power(m, y + m->iu);
        }
        double h = t[1] - t[0], S = p[0] + p[n - 1];
        for (int k = 1; k < n - 1; k++) S += (k % 2 ? 4 : 2) * p[k];
        S *= h / 3;
        ok(fabs(S - W[n - 1]) < 1e-5 * W[n - 1], "quadrature %.9g J = Simpson %.9g J of the friction power",
           W[n - 1], S);
        free(y);
        free(p);
    } else {
        int zero = 1;
        for (int k = 0; k < n; k++) zero &= W[k] == 0.0;
        ok(zero, "no friction: nothing dissipated");
        ok(!res.digest.friction, "digest: no friction balance");
    }
    free(bal);

    // Absolute positions and angles.
    double emax = 0, wmax = 0, wref = 0;
    for (int k = 0; k < n; k++) {
        double X = 0, Y = 0;
        for (int i = 0; i < m->nlink; i++) {
            double x = tr->col[tr->c_q + 2 * i][k], yy = tr->col[tr->c_q + 2 * i + 1][k];
            X += x;
            Y += yy;
            double th = tr->col[tr->c_theta + i][k] * M_PI / 180;
            emax = fmax(emax, fabs(tr->col[tr->c_abs + 2 * i][k] - X) + fabs(tr->col[tr->c_abs + 2 * i + 1][k] - Y));
            emax = fmax(emax, fabs(x - m->length[i] * sin(th)) + fabs(yy + m->length[i] * cos(th)));
            if (k > 0 && k < n - 1) {
                // omega against the central difference of theta (continuous in time)
                double d = (tr->col[tr->c_theta + i][k + 1] - tr->col[tr->c_theta + i][k - 1]) / (t[k + 1] - t[k - 1]);
                wmax = fmax(wmax, fabs(d - tr->col[tr->c_omega + i][k]));
                wref = fmax(wref, fabs(tr->col[tr->c_omega + i][k]));
            }
        }
    }
    ok(emax < 1e-8, "X_i, Y_i are the sums of the link vectors; x_i = l sin theta, y_i = -l cos theta (%.2g)", emax);
    ok(wmax < 2e-3 * wref, "omega_i is the rate of theta_i in deg/s (max difference %.3g of %.3g)", wmax, wref);
    pd_pipeline_result_free(&res);
    pd_scenario_free(&sc);
}

int main(void)
{
    check_friction(0.5, 2, "ha-index1", "bdf");
    check_friction(0.0, 2, "ha-index1", "bdf");
    check_friction(2.0, 3, "ha-index1", "bdf");
    static const char* const odes[][2] = { { "ode-projection", "bdf" }, { "ode-projection", "erk" },
                                           { "minimal", "bdf" }, { "minimal", "adams" }, { "minimal", "erk" } };
    for (size_t i = 0; i < sizeof odes / sizeof odes[0]; i++) {
        check_friction(0.5, 2, odes[i][0], odes[i][1]);
        check_friction(2.0, 3, odes[i][0], odes[i][1]);
    }
    check_friction(0.0, 2, "minimal", "erk");
    // theta at t0 of the default start: bars at 45 degrees up and to the right,
    // i.e. 135 degrees counter-clockwise from hanging down.
    pd_scenario sc;
    pd_pipeline_result res;
    const char* set[] = { "solver.samples=11" };
    run(set, 1, &sc, &res);
    ok(fabs(res.traj.col[res.traj.c_theta][0] - 135.0) < 1e-9 && fabs(res.traj.col[res.traj.c_theta + 1][0] - 135.0) < 1e-9,
       "default start: theta_1 = theta_2 = 135 degrees (%.12g)", res.traj.col[res.traj.c_theta][0]);
    // omega at t0: u = (1, -1) on r = (l, l)/sqrt2: (x yd - y xd)/l^2 = -sqrt2/l rad/s.
    double w = -M_SQRT2 / 2.0 * 180 / M_PI;
    ok(fabs(res.traj.col[res.traj.c_omega][0] - w) < 1e-9, "default start: omega_1 = %.9g deg/s (%.9g)", w,
       res.traj.col[res.traj.c_omega][0]);
    pd_pipeline_result_free(&res);
    pd_scenario_free(&sc);
    return tap_done();
}
