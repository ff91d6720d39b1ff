/* The IDA run: the example's run against the high-accuracy reference,
 * switch times, friction, the small-amplitude period of one link, three
 * links, solver failure with the partial result kept, multiple streams. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "model/model.h"
#include "pd_error.h"
#include "solver/run.h"
#include "model/start.h"
#include "data/summary.h"
#include "tap.h"
#include "data/trajectory.h"

typedef struct collect {
    const pd_model* m;
    pd_traj         tr[2];   // one table per stream
} collect;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)k;
    collect* c = user;
    pd_traj_append(&c->tr[stream], c->m, t, y, yp);
}

static double* linspace(double a, double b, int n)
{
    double* t = malloc(sizeof(double) * n);
    for (int k = 0; k < n; k++) t[k] = a + (b - a) * k / (n - 1);
    t[n - 1] = b;
    return t;
}

static void seed_run(void)
{
    char path[512];
    csv_table ref;
    if (!ok(csv_read(test_data_path("seed_scenario_reference.csv", path, sizeof path), &ref) == 0, "read reference"))
        return;
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 17.5);
    double s2 = 1.4142135623730951, pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 };
    double y0[12], yp0[12];
    pd_start_report rep;
    char err[512] = "";
    pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);

    double* tref = malloc(sizeof(double) * ref.nrow);
    for (int r = 0; r < ref.nrow; r++) tref[r] = csv_at(&ref, r, 0);
    double* ts = linspace(0, 10, 500);
    pd_run_stream streams[2] = { { ts, 500 }, { tref, ref.nrow } };
    collect c = { .m = &m };
    pd_traj_init(&c.tr[0], 2, 500);
    pd_traj_init(&c.tr[1], 2, ref.nrow);
    pd_run_settings s;
    pd_run_default_settings(&s);
    pd_run_data rd;
    int rc = pd_run(&m, &s, y0, yp0, 2, streams, on_output, &c, &rd);
    ok(rc == 0 && rd.success, "seed run succeeds: %s", rd.message);
    ok(c.tr[0].nrow == 500 && c.tr[1].nrow == ref.nrow, "every requested time delivered (%d, %d)",
       c.tr[0].nrow, c.tr[1].nrow);
    double perr = 0, cmax = 0, emin = INFINITY, emax = -INFINITY;
    for (int r = 0; r < c.tr[1].nrow; r++) {
        for (int i = 0; i < 4; i++)
            perr = fmax(perr, fabs(c.tr[1].col[c.tr[1].c_q + i][r] - csv_at(&ref, r, 1 + i)));
        for (int i = 0; i < 2; i++) cmax = fmax(cmax, fabs(c.tr[1].col[c.tr[1].c_constraint + i][r]));
        emin = fmin(emin, c.tr[1].col[c.tr[1].c_energy + 3][r]);
        emax = fmax(emax, c.tr[1].col[c.tr[1].c_energy + 3][r]);
    }
    ok(perr <= 1e-6, "positions within 1e-6 of the reference everywhere (%.3g)", perr);
    ok(emax - emin <= 1e-6, "total energy deviation <= 1e-6 (%.3g)", emax - emin);
    ok(cmax <= 1e-9, "|constraint| <= 1e-9 (%.3g)", cmax);
    ok(fabs(c.tr[1].col[c.tr[1].c_energy + 3][0] - 47.286971807306855) < 1e-12, "initial total energy");
    printf("# steps %ld, residual evals %ld, jac evals %ld, error test fails %ld\n", rd.stats.steps,
           rd.stats.residual_evals, rd.stats.jacobian_evals, rd.stats.error_test_failures);

    // The same interpolant serves both streams: equal times give equal states.
    double same = 0;
    for (int r = 0; r < 500; r++) {
        double t = ts[r];
        int k = (int)lround(t / 0.01);
        if (fabs(tref[k] - t) == 0)
            for (int i = 0; i < 4; i++)
                same = fmax(same, fabs(c.tr[0].col[c.tr[0].c_q + i][r] - c.tr[1].col[c.tr[1].c_q + i][k]));
    }
    ok(same == 0, "coinciding times of two streams give identical states (%.3g)", same);

    static const double sw[11] = { 1.0219669244982577, 1.533222268288777, 1.9388639854267806,
                                   3.7692967058549036, 4.244436817703104, 4.710524264566244,
                                   6.058204637902579,  6.533691628524173, 7.352352314371491,
                                   7.857968710032607,  8.31628134680543 };
    int nsw = 0;
    double swerr = 0;
    int dir_ok = 1;
    for (int e = 0; e < rd.nevent; e++) {
        if (rd.event[e].kind != PD_EVENT_TORQUE_SWITCH) continue;
        if (nsw < 11) swerr = fmax(swerr, fabs(rd.event[e].t - sw[nsw]));
        dir_ok &= rd.event[e].dir == (nsw % 2 == 0 ? -1 : 1);
        nsw++;
    }
    ok(nsw == 11, "11 torque switches (%d)", nsw);
    ok(swerr <= 1e-6, "switch times within 1e-6 of the reference (%.3g)", swerr);
    ok(dir_ok, "first switch + to -, then alternating");
    int right = 0;
    for (int e = 0; e < rd.nevent; e++) right += rd.event[e].kind == PD_EVENT_RIGHT_ANGLE;
    ok(right == 0, "relative angle stays below 90 degrees (max 54.6 in the reference)");
    pd_run_data_free(&rd);

    // A step limit far too small: IDA fails, the samples so far stand.
    s.max_steps = 20;
    pd_traj_free(&c.tr[0]);
    pd_traj_free(&c.tr[1]);
    pd_traj_init(&c.tr[0], 2, 500);
    pd_traj_init(&c.tr[1], 2, ref.nrow);
    ts[1] = 2.0;  // one long interval needs far more than 20 steps
    for (int k = 2; k < 500; k++) ts[k] = 2.0 + 8.0 * (k - 1) / 498;
    rc = pd_run(&m, &s, y0, yp0, 1, streams, on_output, &c, &rd);
    ok(rc == PD_ERR_SOLVER && !rd.success, "step limit: solver failure reported (%d)", rc);
    ok(rd.t < 2.0 && c.tr[0].nrow == 1, "partial result kept: t = %g, %d rows", rd.t, c.tr[0].nrow);
    ok(strstr(rd.message, "max_steps") && strstr(rd.message, "t = "), "says where and why: %s", rd.message);
    pd_run_data_free(&rd);

    pd_traj_free(&c.tr[0]);
    pd_traj_free(&c.tr[1]);
    free(ts);
    free(tref);
    pd_model_free(&m);
    csv_free(&ref);
}

static void friction_run(void)
{
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.4, 17.5);
    double s2 = 1.4142135623730951, pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 };
    double y0[12], yp0[12];
    pd_start_report rep;
    char err[512] = "";
    pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
    double* ts = linspace(0, 10, 2001);
    pd_run_stream st = { ts, 2001 };
    collect c = { .m = &m };
    pd_traj_init(&c.tr[0], 2, 2001);
    pd_run_settings s;
    pd_run_default_settings(&s);
    pd_run_data rd;
    pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    const double* E = c.tr[0].col[c.tr[0].c_energy + 3];
    double rise = 0;
    for (int r = 1; r < c.tr[0].nrow; r++) rise = fmax(rise, E[r] - E[r - 1]);
    ok(rd.success && rise <= 1e-9 * fabs(E[0]), "friction 0.4: total energy never increases (max rise %.3g)", rise);
    ok(E[c.tr[0].nrow - 1] < E[0] - 1.0, "and it decreases (%.4f -> %.4f)", E[0], E[c.tr[0].nrow - 1]);
    pd_run_data_free(&rd);
    pd_traj_free(&c.tr[0]);
    free(ts);
    pd_model_free(&m);
}

/* Upward zero crossings of x1, refined by cubic Hermite on (x, x'). */
static void period_run(void)
{
    double mass[1] = { 1.3 }, len[1] = { 2 }, g = 9.81, th = 1e-3;
    pd_model m;
    pd_model_init(&m, 1, mass, len, g, 0.0, 17.5);
    double pos[2] = { len[0] * sin(th), -len[0] * cos(th) }, vel[2] = { 0, 0 };
    double y0[6], yp0[6];
    pd_start_report rep;
    char err[512] = "";
    ok(pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err) == 0, "N = 1 start");
    double T = 2 * M_PI * sqrt(4 * len[0] / (3 * g));
    int n = 4001;
    double* ts = linspace(0, 4.2 * T, n);
    pd_run_stream st = { ts, n };
    collect c = { .m = &m };
    pd_traj_init(&c.tr[0], 1, n);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.tf = ts[n - 1];
    s.rtol = 1e-12;
    s.atol = 1e-14;
    pd_run_data rd;
    pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    const double* x = c.tr[0].col[c.tr[0].c_q];
    const double* xd = c.tr[0].col[c.tr[0].c_u];
    double cross[16];
    int nc = 0;
    for (int r = 1; r < c.tr[0].nrow && nc < 16; r++) {
        if (!(x[r - 1] < 0 && x[r] >= 0)) continue;
        double h = ts[r] - ts[r - 1], a = 0, b = 1;
        for (int it = 0; it < 60; it++) {  // bisection on the Hermite cubic
            double u = 0.5 * (a + b), h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u,
                   h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
            double v = h00 * x[r - 1] + h10 * h * xd[r - 1] + h01 * x[r] + h11 * h * xd[r];
            if (v < 0) a = u; else b = u;
        }
        cross[nc++] = ts[r - 1] + 0.5 * (a + b) * h;
    }
    double Tm = nc >= 2 ? (cross[nc - 1] - cross[0]) / (nc - 1) : 0;
    ok(nc >= 4 && fabs(Tm - T) / T <= 1e-6, "N = 1, amplitude 1e-3 rad: period %.10f vs 2 pi sqrt(4l/3g) = %.10f (rel %.2g)",
       Tm, T, fabs(Tm - T) / T);
    pd_run_data_free(&rd);
    pd_traj_free(&c.tr[0]);
    free(ts);
    pd_model_free(&m);
}

static void three_links(void)
{
    double mass[3] = { 1, 0.8, 0.6 }, len[3] = { 1.5, 1.2, 1.0 };
    pd_model m;
    pd_model_init(&m, 3, mass, len, 9.81, 0.0, 6.0);
    double pos[6], vel[6] = { 0.5, -0.5, 0, 0, -0.4, 0.3 };
    double ang[3] = { 0.3, 0.7, 1.1 };
    for (int i = 0; i < 3; i++) {
        pos[2 * i] = len[i] * cos(ang[i]);
        pos[2 * i + 1] = len[i] * sin(ang[i]);
    }
    double y0[18], yp0[18];
    pd_start_report rep;
    char err[512] = "";
    ok(pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err) == 0, "N = 3 start: %s", err);
    double* ts = linspace(0, 5, 501);
    pd_run_stream st = { ts, 501 };
    collect c = { .m = &m };
    pd_traj_init(&c.tr[0], 3, 501);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.tf = 5;
    pd_run_data rd;
    int rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    const double* E = c.tr[0].col[c.tr[0].c_energy + 3];
    double emin = INFINITY, emax = -INFINITY, cmax = 0;
    for (int r = 0; r < c.tr[0].nrow; r++) {
        emin = fmin(emin, E[r]);
        emax = fmax(emax, E[r]);
        for (int i = 0; i < 3; i++) cmax = fmax(cmax, fabs(c.tr[0].col[c.tr[0].c_constraint + i][r]));
    }
    ok(rc == 0 && c.tr[0].nrow == 501, "N = 3 runs to tf (%s)", rd.message);
    ok(emax - emin <= 1e-6 * fabs(E[0]) + 1e-7, "N = 3 conserves energy without friction (spread %.3g of %.4f)",
       emax - emin, E[0]);
    ok(cmax <= 1e-9, "N = 3 constraints hold (%.3g)", cmax);
    printf("# N=3: %ld steps\n", rd.stats.steps);
    pd_run_data_free(&rd);
    pd_traj_free(&c.tr[0]);
    free(ts);
    pd_model_free(&m);
}

/* A relative angle driven past 90 degrees: the run warns with the time. */
static void right_angle(void)
{
    double mass[2] = { 1, 1 }, len[2] = { 1, 1 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 0.5);
    double a2 = -M_PI / 2 + 80 * M_PI / 180;  // link 2 at +80 degrees from link 1
    double pos[4] = { 0, -1, cos(a2), sin(a2) }, vel[4] = { 0, 0, -3 * sin(a2), 3 * cos(a2) };
    double y0[12], yp0[12];
    pd_start_report rep;
    char err[512] = "";
    pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
    double* ts = linspace(0, 0.5, 11);
    pd_run_stream st = { ts, 11 };
    collect c = { .m = &m };
    pd_traj_init(&c.tr[0], 2, 11);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.tf = 0.5;
    pd_run_data rd;
    pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    double t90 = -1;
    for (int e = 0; e < rd.nevent; e++)
        if (rd.event[e].kind == PD_EVENT_RIGHT_ANGLE && rd.event[e].dir < 0 && t90 < 0) t90 = rd.event[e].t;
    // 10 degrees at a relative rate of about 3 rad/s: after roughly 0.06 s.
    ok(t90 > 0.02 && t90 < 0.15, "right angle reached at t = %.4f", t90);
    pd_digest d;
    pd_digest_make(&d, &m, &c.tr[0], &rd);
    ok(d.nwarning >= 1 && strstr(d.warning[0], "joint 1") && strstr(d.warning[0], "90"),
       "validity warning: %s", d.nwarning ? d.warning[0] : "(none)");
    // The spring law in the tool's own terms: the formula it uses, what
    // goes wrong past 90 degrees, no reference to someone else's example.
    ok(d.nwarning >= 1 && strstr(d.warning[0], "k*asin(h/(l_a*l_b))")
       && strstr(d.warning[0], "90+a degrees for 90-a") && !strstr(d.warning[0], "example"),
       "validity warning explains the spring law");
    pd_digest_free(&d);
    pd_run_data_free(&rd);
    // Started beyond 90 degrees: warned at t0.
    double a3 = -M_PI / 2 + 100 * M_PI / 180;
    double pos3[4] = { 0, -1, cos(a3), sin(a3) }, vel3[4] = { 0, 0, 0, 0 };
    pd_start(&m, pos3, vel3, y0, yp0, &rep, err, sizeof err);
    pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rd.nevent >= 1 && rd.event[0].kind == PD_EVENT_RIGHT_ANGLE && rd.event[0].t == 0.0,
       "start beyond 90 degrees: warned at t0");
    pd_run_data_free(&rd);
    pd_traj_free(&c.tr[0]);
    free(ts);
    pd_model_free(&m);
}

int main(void)
{
    right_angle();
    seed_run();
    friction_run();
    period_run();
    three_links();
    return tap_done();
}
