/* The run's bounds (issue #14): output times IDA cannot reach are refused,
 * not waited for; the total-steps bound stops with the outputs so far and
 * says which key to change; progress is reported during a long interval;
 * parallel links (h = 0 exactly, links >= 17) give no "root at and very
 * near" failure; frame times never land after tf at large t. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pipeline/animate.h"
#include "model/model.h"
#include "pd_error.h"
#include "solver/run.h"
#include "model/start.h"
#include "tap.h"

typedef struct counts { int n[2]; double last; } counts;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)k; (void)y; (void)yp;
    counts* c = user;
    c->n[stream]++;
    c->last = t;
}

static void on_progress(void* user, double t, long steps)
{
    long* calls = user;
    (void)t;
    (void)steps;
    (*calls)++;
}

/* An N-link chain at the scenario's default start (all links parallel). */
static void chain(pd_model* m, int n, double* y0, double* yp0)
{
    double mass[64], len[64], pos[128], vel[128];
    for (int i = 0; i < n; i++) {
        mass[i] = 1;
        len[i] = 2;
        pos[2 * i] = pos[2 * i + 1] = 2 * M_SQRT1_2;
        vel[2 * i] = 1;
        vel[2 * i + 1] = -1;
    }
    pd_model_init(m, n, mass, len, 9.81, 0.0, 17.5);
    pd_start_report rep;
    char err[256];
    pd_start(m, pos, vel, y0, yp0, &rep, err, sizeof err);
}

int main(void)
{
    pd_model m;
    double y0[512], yp0[512];
    chain(&m, 2, y0, yp0);
    pd_run_settings s;
    pd_run_default_settings(&s);
    pd_run_data rd;
    counts c;

    // A stream time after tf: refused at once (it used to spin for ever).
    double bad[3] = { 0, 5, 10.5 };
    pd_run_stream st = { bad, 3 };
    memset(&c, 0, sizeof c);
    int rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_INPUT && c.n[0] == 0 && strstr(rd.message, "outside [t0, tf]"),
       "a time after tf: PD_ERR_INPUT, nothing integrated (%s)", rd.message);
    pd_run_data_free(&rd);
    double nan_t[2] = { 0, NAN };
    st = (pd_run_stream){ nan_t, 2 };
    rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_INPUT, "a NaN time: PD_ERR_INPUT");
    pd_run_data_free(&rd);
    double down[3] = { 0, 6, 5 };
    st = (pd_run_stream){ down, 3 };
    rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_INPUT, "decreasing times: PD_ERR_INPUT");
    pd_run_data_free(&rd);

    // The total-steps bound, with two output times: the first is delivered.
    double two[3] = { 0, 0.5, 10 };
    st = (pd_run_stream){ two, 3 };
    memset(&c, 0, sizeof c);
    long calls = 0;
    s.max_total_steps = 3000;
    s.progress = on_progress;
    s.progress_user = &calls;
    rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_SOLVER && c.n[0] == 2 && rd.stats.steps == 3000 && strstr(rd.message, "max_total_steps = 3000"),
       "max_total_steps = 3000: stops at 3000 steps after 2 of 3 outputs (%ld steps, %d outputs: %s)",
       rd.stats.steps, c.n[0], rd.message);
    ok(strcmp(rd.reason, "the run took [solver] max_total_steps = 3000 steps in all") == 0,
       "the caption's reason is the short part (%s)", rd.reason);
    ok(calls >= 5, "progress reported within the long interval (%ld calls)", calls);
    pd_run_data_free(&rd);
    s.max_total_steps = 0;
    s.progress = NULL;

    // The per-interval bound still says max_steps.
    s.max_steps = 50;
    rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_SOLVER && strstr(rd.message, "raise [solver] max_steps"), "max_steps = 50: %s", rd.message);
    pd_run_data_free(&rd);
    pd_model_free(&m);

    // 17 parallel links: h_j = 0 exactly at the start and in rounding noise after.
    chain(&m, 17, y0, yp0);
    pd_run_default_settings(&s);
    s.tf = 0.5;
    double ends[2] = { 0, 0.5 };
    st = (pd_run_stream){ ends, 2 };
    memset(&c, 0, sizeof c);
    rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == 0 && c.last == 0.5, "17 parallel links: reaches tf (%s)", rd.message);
    pd_run_data_free(&rd);
    pd_model_free(&m);

    // Frame times at large t stay within [t0, tf].
    static const double starts[] = { 1e8, -5e9, 123456789.125, 1e10 };
    for (size_t i = 0; i < sizeof starts / sizeof starts[0]; i++) {
        double t0 = starts[i], tf = t0 + 10, *t = NULL;
        int n = 0;
        rc = pd_frame_times(t0, tf, 15, &t, &n);
        int inside = rc == 0;
        for (int k = 0; inside && k < n; k++) inside = t[k] >= t0 && t[k] <= tf && (k == 0 || t[k] > t[k - 1]);
        ok(inside && n >= 150 && n <= 152 && t[n - 1] == tf,
           "frame times from t0 = %.17g: %d frames, all in [t0, tf], increasing, last = tf", t0, n);
        free(t);
    }
    return tap_done();
}
