/* Formulations (issue #9): every formulation on the example's run against
 * the high-accuracy reference; minimal coordinates as the independent
 * cross-check of the DAE model for 1, 2 and 4 links with friction and
 * springs; which output slots each formulation fills; index-3 ends cleanly
 * whether or not IDA can integrate it; Adams with projection is refused. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "model/formulation.h"
#include "model/model.h"
#include "model/model_ode.h"
#include "pd_error.h"
#include "solver/run.h"
#include "model/start.h"
#include "tap.h"
#include "data/trajectory.h"

typedef struct collect {
    const pd_model* m;
    int             n, cap;
    double*         y;      // (cap x ny)
    double*         yp;     // (cap x ny)
} collect;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t;
    collect* c = user;
    if (k >= c->cap) return;
    memcpy(c->y + (size_t)k * c->m->ny, y, sizeof(double) * c->m->ny);
    memcpy(c->yp + (size_t)k * c->m->ny, yp, sizeof(double) * c->m->ny);
    c->n = k + 1;
}

static void collect_init(collect* c, const pd_model* m, int cap)
{
    c->m = m;
    c->n = 0;
    c->cap = cap;
    c->y = calloc((size_t)cap * m->ny, sizeof(double));
    c->yp = calloc((size_t)cap * m->ny, sizeof(double));
}

static void collect_free(collect* c)
{
    free(c->y);
    free(c->yp);
}

/* One run of formulation form; returns pd_run's code. */
static int run_form(const pd_model* m, const double* pos, const double* vel, int form, int method,
                    double tol, double tf, const double* t, int n, collect* c, pd_run_data* rd)
{
    double* y0 = malloc(sizeof(double) * m->ny);
    double* yp0 = malloc(sizeof(double) * m->ny);
    pd_start_report rep;
    char err[256];
    pd_start(m, pos, vel, y0, yp0, &rep, err, sizeof err);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.formulation = form;
    s.method = method;
    s.rtol = s.atol = tol;
    s.tf = tf;
    s.max_steps = 20000;
    pd_run_stream st = { t, n };
    c->n = 0;
    int rc = pd_run(m, &s, y0, yp0, 1, &st, on_output, c, rd);
    free(y0);
    free(yp0);
    return rc;
}

static double max_pos_diff(const pd_model* m, const collect* a, const collect* b)
{
    double e = 0;
    int n = a->n < b->n ? a->n : b->n;
    for (int k = 0; k < n; k++)
        for (int i = 0; i < m->nq; i++)
            e = fmax(e, fabs(a->y[(size_t)k * m->ny + m->iq + i] - b->y[(size_t)k * m->ny + m->iq + i]));
    return e;
}

static int finite_slot(const pd_model* m, const collect* c, int k, int off, int prime)
{
    const double* v = (prime ? c->yp : c->y) + (size_t)k * m->ny + off;
    int n = 0;
    for (int i = 0; i < m->nc; i++) n += isfinite(v[i]) ? 1 : 0;
    return n == m->nc ? 1 : n == 0 ? 0 : -1;
}

static double max_constraint(const pd_model* m, const collect* c, int vel)
{
    double e = 0;
    for (int k = 0; k < c->n; k++) {
        const double* y = c->y + (size_t)k * m->ny;
        for (int j = 0; j < m->nlink; j++) {
            const double* r = y + m->iq + 2 * j;
            const double* w = y + m->iu + 2 * j;
            double v = vel ? 2 * (r[0] * w[0] + r[1] * w[1])
                           : r[0] * r[0] + r[1] * r[1] - m->length[j] * m->length[j];
            e = fmax(e, fabs(v));
        }
    }
    return e;
}

/* The example's run, every formulation at the scenario's default tolerance
 * (rtol = atol = 1e-10) against the reference. */
static void seed_runs(void)
{
    char path[512];
    csv_table ref;
    if (!ok(csv_read(test_data_path("seed_scenario_reference.csv", path, sizeof path), &ref) == 0, "read reference"))
        return;
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 17.5);
    double s2 = 1.4142135623730951, pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 };
    double* tref = malloc(sizeof(double) * ref.nrow);
    for (int r = 0; r < ref.nrow; r++) tref[r] = csv_at(&ref, r, 0);
    collect c;
    collect_init(&c, &m, ref.nrow);
    double gmax[PD_NFORM];
    for (int f = 0; f < PD_NFORM; f++) {
        pd_run_data rd;
        // Each formulation with its default method (method = auto) at the
        // default tolerance.
        const int meth = pd_formulation_default_method(f);
        int rc = run_form(&m, pos, vel, f, meth, 1e-10, 10.0, tref, ref.nrow, &c, &rd);
        double perr = 0;
        for (int k = 0; k < c.n; k++)
            for (int i = 0; i < 4; i++) perr = fmax(perr, fabs(c.y[(size_t)k * m.ny + i] - csv_at(&ref, k, 1 + i)));
        gmax[f] = max_constraint(&m, &c, 0);
        printf("# %s: rc %d, %d rows, steps %ld, max |dq| %.3g, max |g| %.3g, max |W^T u| %.3g: %s\n",
               pd_formulation_names[f], rc, c.n, rd.stats.steps, perr, gmax[f], max_constraint(&m, &c, 1),
               rd.message);
        if (f == PD_FORM_INDEX3 && rc != 0) {
            // A result, not a crash: the partial data and where/why.
            ok(rc == PD_ERR_SOLVER && c.n >= 1 && c.n < ref.nrow && rd.t < 10.0 && strstr(rd.message, "IDA stopped at t ="),
               "index3: IDA cannot integrate it; it stops with partial data (%d rows) and says where and why", c.n);
        } else {
            ok(rc == 0 && c.n == ref.nrow, "%s reaches tf with every output", pd_formulation_names[f]);
            ok(perr <= 1e-6, "%s (%s): max position error %.3g <= 1e-6 at rtol = atol = 1e-10",
               pd_formulation_names[f], pd_method_names[meth], perr);
            if (pd_formulation_is_ode(f))
                ok(perr <= 1e-8, "%s with its default method (%s): max position error %.3g <= 1e-8 at "
                   "rtol = atol = 1e-10", pd_formulation_names[f], pd_method_names[meth], perr);
        }
        // Slots: what each formulation has is finite, what it has not is NaN.
        int k = c.n > 1 ? c.n - 1 : 0;
        ok(finite_slot(&m, &c, k, m.ilam, 0) == pd_formulation_has_lam(f)
               && finite_slot(&m, &c, k, m.inu, 0) == pd_formulation_has_nu(f)
               && finite_slot(&m, &c, k, m.ilam, 1) == pd_formulation_has_lamd(f)
               && finite_slot(&m, &c, k, m.inu, 1) == pd_formulation_has_nud(f),
           "%s fills exactly its lam, nu, lam', nu' slots", pd_formulation_names[f]);
        pd_run_data_free(&rd);
    }
    ok(gmax[PD_FORM_INDEX1] > 100 * gmax[PD_FORM_HA_INDEX1] && gmax[PD_FORM_INDEX1] > 1e-12,
       "index1 drifts off g = 0 (max |g| %.3g against ha-index1's %.3g)", gmax[PD_FORM_INDEX1], gmax[PD_FORM_HA_INDEX1]);
    ok(gmax[PD_FORM_GGL] <= 1e-9 && gmax[PD_FORM_ODE_PROJECTION] <= 1e-8 && gmax[PD_FORM_MINIMAL] <= 1e-12,
       "ggl, ode-projection and minimal stay on g = 0 (%.3g, %.3g, %.3g)", gmax[PD_FORM_GGL],
       gmax[PD_FORM_ODE_PROJECTION], gmax[PD_FORM_MINIMAL]);
    // The ODE formulations: the explicit Runge-Kutta route at the default
    // tolerance, the multistep methods at a tighter one.
    for (int f = PD_FORM_ODE_PROJECTION; f <= PD_FORM_MINIMAL; f++)
        for (int meth = 0; meth < PD_NMETHOD; meth++) {
            if (!pd_formulation_allows_method(f, meth)) continue;
            const double tol = meth == PD_METHOD_ERK ? 1e-10 : 1e-12;
            pd_run_data rd;
            int rc = run_form(&m, pos, vel, f, meth, tol, 10.0, tref, ref.nrow, &c, &rd);
            double perr = 0;
            for (int k = 0; k < c.n; k++)
                for (int i = 0; i < 4; i++) perr = fmax(perr, fabs(c.y[(size_t)k * m.ny + i] - csv_at(&ref, k, 1 + i)));
            ok(rc == 0 && perr <= 1e-8, "%s (%s) at rtol = atol = %g: max position error %.3g <= 1e-8 (%ld steps)",
               pd_formulation_names[f], pd_method_names[meth], tol, perr, rd.stats.steps);
            if (f == PD_FORM_ODE_PROJECTION)
                ok(max_constraint(&m, &c, 0) <= 1e-8 && max_constraint(&m, &c, 1) <= 1e-7,
                   "ode-projection (%s) stays on g = 0 and W^T u = 0 at the (interpolated) outputs (%.3g <= 1e-8, %.3g <= 1e-7)", pd_method_names[meth],
                   max_constraint(&m, &c, 0), max_constraint(&m, &c, 1));
            pd_run_data_free(&rd);
        }
    collect_free(&c);
    free(tref);
    csv_free(&ref);
    pd_model_free(&m);
}

/* minimal coordinates against the DAE model: 1, 2 and 4 links with
 * friction and springs, every formulation and method against minimal (BDF,
 * rtol = atol = 1e-13) at rtol = atol = 1e-12. */
static void chains(void)
{
    for (int N = 1; N <= 4; N *= 2) {
        double mass[4] = { 1.0, 0.7, 1.3, 0.5 }, len[4] = { 1.5, 1.0, 0.8, 1.2 };
        double ang[4] = { -0.4, 0.3, 0.9, 0.5 }, rate[4] = { 0.5, -1.0, 0.8, 0.3 };
        pd_model m;
        pd_model_init(&m, N, mass, len, 9.81, 0.3, 6.0);
        double pos[8], vel[8];
        for (int i = 0; i < N; i++) {
            pos[2 * i] = len[i] * cos(ang[i]);
            pos[2 * i + 1] = len[i] * sin(ang[i]);
            vel[2 * i] = -len[i] * sin(ang[i]) * rate[i];
            vel[2 * i + 1] = len[i] * cos(ang[i]) * rate[i];
        }
        const int n = 201;
        const double tf = 2.0;
        double t[201];
        for (int k = 0; k < n; k++) t[k] = tf * k / (n - 1);
        collect ref, c;
        collect_init(&ref, &m, n);
        collect_init(&c, &m, n);
        pd_run_data rd;
        int rc = run_form(&m, pos, vel, PD_FORM_MINIMAL, PD_METHOD_BDF, 1e-13, tf, t, n, &ref, &rd);
        pd_run_data_free(&rd);
        ok(rc == 0 && ref.n == n, "N = %d: minimal reference run", N);
        for (int f = 0; f < PD_NFORM; f++)
            for (int meth = 0; meth < PD_NMETHOD; meth++) {
                if (!pd_formulation_allows_method(f, meth) || (f == PD_FORM_MINIMAL && meth == PD_METHOD_BDF)) continue;
                const double tol = 1e-12;
                rc = run_form(&m, pos, vel, f, meth, tol, tf, t, n, &c, &rd);
                double d = max_pos_diff(&m, &c, &ref);
                if (f == PD_FORM_INDEX3 && rc != 0)
                    ok(rc == PD_ERR_SOLVER && rd.message[0], "N = %d: index3 stops cleanly (%d rows): %.80s", N, c.n, rd.message);
                else
                    ok(rc == 0 && c.n == n && d <= 1e-9, "N = %d: %s (%s) at rtol = atol = %g agrees with minimal to %.3g (<= 1e-9)",
                       N, pd_formulation_names[f], pd_method_names[meth], tol, d);
                pd_run_data_free(&rd);
            }
        collect_free(&ref);
        collect_free(&c);
        pd_model_free(&m);
    }
}

/* CVODE's projection is BDF only: Adams with ode-projection is refused. */
static void adams_projection(void)
{
    double mass[1] = { 1 }, len[1] = { 1 };
    pd_model m;
    pd_model_init(&m, 1, mass, len, 9.81, 0.0, 0.0);
    double pos[2] = { 1, 0 }, vel[2] = { 0, 0 }, t[2] = { 0, 1 };
    collect c;
    collect_init(&c, &m, 2);
    pd_run_data rd;
    int rc = run_form(&m, pos, vel, PD_FORM_ODE_PROJECTION, PD_METHOD_ADAMS, 1e-8, 1.0, t, 2, &c, &rd);
    ok(rc == PD_ERR_SOLVER && c.n == 0 && strstr(rd.message, "BDF"), "Adams with projection refused: %s", rd.message);
    pd_run_data_free(&rd);
    collect_free(&c);
    pd_model_free(&m);
}

/* trajectory.csv: a value a formulation does not have is an empty field. */
static void csv_empty_fields(void)
{
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 17.5);
    double s2 = 1.4142135623730951, pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 }, t[3] = { 0, 0.5, 1 };
    for (int f = PD_FORM_GGL; f < PD_NFORM; f += PD_FORM_MINIMAL - PD_FORM_GGL) {
        collect c;
        collect_init(&c, &m, 3);
        pd_run_data rd;
        run_form(&m, pos, vel, f, PD_METHOD_BDF, 1e-8, 1.0, t, 3, &c, &rd);
        pd_run_data_free(&rd);
        pd_traj tr;
        pd_traj_init(&tr, 2, 3);
        for (int k = 0; k < c.n; k++) pd_traj_append(&tr, &m, t[k], c.y + k * m.ny, c.yp + k * m.ny);
        char* buf = NULL;
        size_t len_buf = 0;
        FILE* fp = open_memstream(&buf, &len_buf);
        int rc = pd_traj_write_csv(&tr, fp);
        fclose(fp);
        // Row 2, fields after the 8 state columns: lam1,lam2,nu1,nu2,lam1d,lam2d,nu1d,nu2d.
        const char* row = buf ? strchr(buf, '\n') : NULL;
        row = row ? strchr(row + 1, '\n') : NULL;
        int field = 0, empty = 0, nonempty = 0;
        for (const char* p = row ? row + 1 : ""; *p && *p != '\n'; p++) {
            if (*p != ',') continue;
            field++;
            if (field >= 9 && field <= 16) (p[1] == ',' ? empty++ : nonempty++);
        }
        int want_empty = f == PD_FORM_MINIMAL ? 8 : 4;
        ok(rc == 0 && buf && !strstr(buf, "nan") && empty == want_empty && nonempty == 8 - want_empty,
           "%s: trajectory.csv leaves its %d absent multiplier columns empty (%d empty)", pd_formulation_names[f],
           want_empty, empty);
        free(buf);
        pd_traj_free(&tr);
        collect_free(&c);
    }
    pd_model_free(&m);
}

/* The ODE family honours the run settings the IDA run has: flips with
 * stop_at_flip (the same flip time as ha-index1), the total step bound,
 * the state where the run ended. */
static void run_settings(void)
{
    double mass[2] = { 1, 1 }, len[2] = { 1, 1 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 0.0);
    double a1 = 100 * M_PI / 180, a2 = 170 * M_PI / 180;
    double pos[4] = { cos(a1), sin(a1), cos(a2), sin(a2) }, vel[4] = { 0, 0, 0, 0 }, t[2] = { 0, 10 };
    double* y0 = malloc(sizeof(double) * m.ny);
    double* yp0 = malloc(sizeof(double) * m.ny);
    pd_start_report rep;
    char err[256];
    pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
    double tflip[PD_NFORM][PD_NMETHOD];
    for (int f = 0; f < PD_NFORM; f++)
        for (int meth = 0; meth < PD_NMETHOD; meth++) {
            tflip[f][meth] = NAN;
            if (f == PD_FORM_INDEX3 || !pd_formulation_allows_method(f, meth)) continue;
            pd_run_settings s;
            pd_run_default_settings(&s);
            s.formulation = f;
            s.method = meth;
            s.rtol = s.atol = 1e-10;
            s.tf = 10;
            s.stop_at_flip = 1;
            pd_run_stream st = { t, 2 };
            collect c;
            collect_init(&c, &m, 2);
            pd_run_data rd;
            int rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
            if (rc == 0 && rd.stopped_at_flip && rd.y_end) {
                tflip[f][meth] = rd.t;
                // At a flip a link points up with x = 0.
                int up = 0;
                for (int i = 0; i < 2; i++) up |= fabs(rd.y_end[m.iq + 2 * i]) < 1e-8 && rd.y_end[m.iq + 2 * i + 1] > 0;
                ok(up, "%s (%s): stopped at the first flip, t = %.9f, a link upright in y_end", pd_formulation_names[f],
                   pd_method_names[meth], rd.t);
            } else {
                ok(0, "%s (%s): stop at the first flip: rc %d, %s", pd_formulation_names[f], pd_method_names[meth], rc,
                   rd.message);
            }
            pd_run_data_free(&rd);
            collect_free(&c);
        }
    double d = 0;
    for (int f = 0; f < PD_NFORM; f++)
        for (int meth = 0; meth < PD_NMETHOD; meth++)
            if (isfinite(tflip[f][meth])) d = fmax(d, fabs(tflip[f][meth] - tflip[0][0]));
    ok(d <= 1e-6, "every formulation finds the same first flip time (max difference %.3g s)", d);
    // The total step bound.
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.formulation = PD_FORM_MINIMAL;
    s.max_total_steps = 50;
    pd_run_stream st = { t, 2 };
    collect c;
    collect_init(&c, &m, 2);
    pd_run_data rd;
    int rc = pd_run(&m, &s, y0, yp0, 1, &st, on_output, &c, &rd);
    ok(rc == PD_ERR_SOLVER && strstr(rd.message, "max_total_steps") && rd.stats.steps <= 50,
       "minimal stops at max_total_steps = 50 (%ld steps): %.100s", rd.stats.steps, rd.message);
    pd_run_data_free(&rd);
    collect_free(&c);
    free(y0);
    free(yp0);
    pd_model_free(&m);
}


/* pd_ode_accel against the saddle-point system it stands for, on random
 * chains and states off the manifold (|r_i| != l_i, W^T u != 0):
 * M u' - h + W lam = 0 (pd_residual's u rows with y' = (u, u', lam, 0)) and
 * W^T u' + (W^T)' u = 0, relative to the size of the terms. */
static void ode_vector_field(void)
{
    unsigned seed = 12345;
    for (int trial = 0; trial < 40; trial++) {
        int N = 1 + trial % 7;
        double mass[7], len[7];
        for (int i = 0; i < N; i++) {
            mass[i] = 0.2 + 3.0 * rand_r(&seed) / RAND_MAX;
            len[i] = 0.3 + 2.0 * rand_r(&seed) / RAND_MAX;
        }
        pd_model m;
        pd_model_init(&m, N, mass, len, 9.81, trial % 3 ? 0.4 : 0.0, trial % 2 ? 17.5 : 0.0);
        double* y = calloc((size_t)m.ny, sizeof(double));
        double* yp = calloc((size_t)m.ny, sizeof(double));
        double* F = calloc((size_t)m.ny, sizeof(double));
        double* h = calloc((size_t)m.nq, sizeof(double));
        double* work = calloc((size_t)pd_ode_work_size(&m), sizeof(double));
        for (int i = 0; i < N; i++) {
            double th = 6.283 * rand_r(&seed) / RAND_MAX, sc = 0.9 + 0.2 * rand_r(&seed) / RAND_MAX;
            y[m.iq + 2 * i] = sc * len[i] * cos(th);
            y[m.iq + 2 * i + 1] = sc * len[i] * sin(th);
            y[m.iu + 2 * i] = 4.0 * rand_r(&seed) / RAND_MAX - 2.0;
            y[m.iu + 2 * i + 1] = 4.0 * rand_r(&seed) / RAND_MAX - 2.0;
        }
        memcpy(yp + m.iq, y + m.iu, sizeof(double) * (size_t)m.nq);
        int r = pd_ode_accel(&m, y + m.iq, y + m.iu, yp + m.iu, yp + m.ilam, work);
        pd_residual(&m, y, yp, F);
        pd_forces(&m, y + m.iq, y + m.iu, h);
        double scale = 0, res = 0, cres = 0;
        for (int i = 0; i < m.nq; i++) {
            scale = fmax(scale, fabs(h[i]));
            res = fmax(res, fabs(F[m.iu + i]));
        }
        for (int i = 0; i < N; i++) {
            const double* q = y + m.iq + 2 * i;
            const double* u = y + m.iu + 2 * i;
            const double* a = yp + m.iu + 2 * i;
            double uu = u[0] * u[0] + u[1] * u[1];
            cres = fmax(cres, fabs(q[0] * a[0] + q[1] * a[1] + uu) / (1.0 + uu));
        }
        ok(r == 0 && res <= 1e-12 * scale * N && cres <= 1e-13,
           "ode accel, %d links, off the manifold: |M u' - h + W lam| = %.2e (|h| %.2e), "
           "|W^T u' + (W^T)' u| = %.2e", N, res, scale, cres);
        free(y); free(yp); free(F); free(h); free(work);
        pd_model_free(&m);
    }
}

int main(void)
{
    ode_vector_field();
    run_settings();
    csv_empty_fields();
    seed_runs();
    chains();
    adams_projection();
    return tap_done();
}
