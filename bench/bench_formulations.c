/* Work-precision of every formulation and method (issue #9) on the embedded
 * default scenario: output at the reference's times, rtol = atol in quarter
 * decades from 1e-3 to 1e-12, steps, right-hand side / residual
 * evaluations, the median wall time of pd_run() over repeats (integration
 * only, as the peer table in work_precision.md measures it: the consistent
 * start is computed once, outside the clock) and the max position error
 * against the high-accuracy reference.
 *
 * From those curves: the time each formulation needs to reach a max position
 * error (the cheapest run on the grid that reaches it), ode-projection
 * against minimal at matched accuracy 1e-4, 1e-6, 1e-8 (same method, and
 * each one's best method), and the fastest nonminimal formulation to 1e-7.
 * Prints tables; asserts nothing about speed.  Part of bench_run
 * (`bench_run [repeats] formulations [table]` runs only this; "table" prints
 * the whole grid too). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "csv.h"
#include "bench_formulations.h"
#include "model/formulation.h"
#include "model/model.h"
#include "solver/run.h"
#include "scenario/scenario.h"
#include "model/start.h"

#define NTOL 37  // 1e-3 .. 1e-12 in quarter decades

typedef struct sink {
    const pd_model*  m;
    const csv_table* ref;
    double           perr;  // max |q - q_ref|
} sink;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t; (void)yp;
    sink* s = user;
    for (int i = 0; i < s->m->nq; i++)
        s->perr = fmax(s->perr, fabs(y[s->m->iq + i] - csv_at(s->ref, k, 1 + i)));
}

typedef struct point {
    double tol, ms, err;  // rtol = atol, median ms, max position error
    long   steps, evals;
    int    ok;
} point;

typedef struct curve {
    int   form, method;
    point p[NTOL];
} curve;

/* The cheapest run of c that reaches max error <= e: its ms (INFINITY if none), *at its point. */
static double time_to(const curve* c, double e, const point** at)
{
    double best = INFINITY;
    *at = NULL;
    for (int k = 0; k < NTOL; k++)
        if (c->p[k].ok && c->p[k].err <= e && c->p[k].ms < best) {
            best = c->p[k].ms;
            *at = &c->p[k];
        }
    return best;
}

/* The fastest method of formulation f to max error <= e. */
static double best_of(const curve* cs, int nc, int f, double e, const curve** which, const point** at)
{
    double best = INFINITY;
    *which = NULL;
    *at = NULL;
    for (int i = 0; i < nc; i++) {
        const point* p = NULL;
        double t = cs[i].form == f ? time_to(&cs[i], e, &p) : INFINITY;
        if (t < best) {
            best = t;
            *which = &cs[i];
            *at = p;
        }
    }
    return best;
}

static const char* name(const curve* c, char* buf, size_t n)
{
    snprintf(buf, n, "%s (%s)", pd_formulation_names[c->form], pd_method_names[c->method]);
    return buf;
}

int bench_formulations(int repeats, int full)
{
    if (repeats < 1) repeats = 1;
    char path[512], err[512];
    csv_table ref;
    if (csv_read(test_data_path("seed_scenario_reference.csv", path, sizeof path), &ref) != 0) {
        fprintf(stderr, "bench_run (formulations): cannot read %s\n", path);
        return 1;
    }
    pd_scenario sc;
    if (pd_scenario_default(&sc) < 0 || pd_scenario_finish(&sc, err, sizeof err) < 0) {
        fprintf(stderr, "bench_run (formulations): default scenario: %s\n", err);
        return 1;
    }
    pd_model m;
    pd_model_init(&m, sc.model.links, sc.model.mass, sc.model.length, sc.model.gravity, sc.model.friction, sc.model.spring);
    double* y0 = malloc(sizeof(double) * (size_t)m.ny);
    double* yp0 = malloc(sizeof(double) * (size_t)m.ny);
    double* tref = malloc(sizeof(double) * (size_t)ref.nrow);
    double* tm = malloc(sizeof(double) * (size_t)repeats);
    pd_start_report rep;
    if (pd_start(&m, sc.initial.pos, sc.initial.vel, y0, yp0, &rep, err, sizeof err) < 0) {
        fprintf(stderr, "bench_run (formulations): start: %s\n", err);
        return 1;
    }
    for (int r = 0; r < ref.nrow; r++) tref[r] = csv_at(&ref, r, 0);

    curve cs[PD_NFORM * PD_NMETHOD];
    int nc = 0;
    for (int f = 0; f < PD_NFORM; f++)
        for (int meth = 0; meth < PD_NMETHOD; meth++) {
            if (!pd_formulation_allows_method(f, meth)) continue;
            curve* c = &cs[nc++];
            c->form = f;
            c->method = meth;
            for (int k = 0; k < NTOL; k++) {
                point* p = &c->p[k];
                p->tol = pow(10.0, -3.0 - 0.25 * k);
                pd_run_settings s;
                pd_run_default_settings(&s);
                s.formulation = f;
                s.method = meth;
                s.t0 = sc.solver.t0;
                s.tf = sc.solver.tf;
                s.rtol = s.atol = p->tol;
                // index3 is tried for what it is (IDA cannot integrate it): a bounded attempt.
                s.max_steps = f == PD_FORM_INDEX3 ? 5000 : 500000;
                int nrep = f == PD_FORM_INDEX3 ? 1 : repeats;
                pd_run_data rd;
                sink sk = { &m, &ref, 0 };
                for (int r = 0; r < nrep; r++) {
                    sk.perr = 0;
                    pd_run_stream st = { tref, ref.nrow };
                    double t0 = bench_now();
                    pd_run(&m, &s, y0, yp0, 1, &st, on_output, &sk, &rd);
                    tm[r] = bench_now() - t0;
                    if (r + 1 < nrep) pd_run_data_free(&rd);
                }
                qsort(tm, (size_t)nrep, sizeof(double), bench_cmp_double);
                p->ms = 1e3 * tm[nrep / 2];
                p->err = sk.perr;
                p->steps = rd.stats.steps;
                p->evals = rd.stats.residual_evals;
                p->ok = rd.success;
                pd_run_data_free(&rd);
            }
        }

    char nb[48], nb2[48];
    printf("# default scenario, %d outputs, median of %d runs of pd_run (integration only)\n", ref.nrow, repeats);
    static const double show[] = { 1e-4, 1e-6, 1e-8, 1e-9, 1e-10, 1e-12 };
    printf("%-22s %-7s %8s %8s %9s %10s\n", "formulation (method)", "rtol", "steps", "evals", "median ms", "max |dq|");
    for (int i = 0; i < nc; i++)
        for (int k = 0; k < NTOL; k++) {
            int shown = full;
            for (size_t j = 0; j < sizeof show / sizeof show[0]; j++) shown |= fabs(cs[i].p[k].tol / show[j] - 1) < 1e-9;
            if (!shown) continue;
            const point* p = &cs[i].p[k];
            printf("%-22s %-7.1e %8ld %8ld %9.3f %10.2e%s\n", name(&cs[i], nb, sizeof nb), p->tol, p->steps, p->evals,
                   p->ms, p->err, p->ok ? "" : "  (failed)");
            if (cs[i].form == PD_FORM_INDEX3) break;
        }

    static const double errs[] = { 1e-4, 1e-6, 1e-7, 1e-8 };
    printf("\n# time to reach a max position error (ms; the cheapest rtol of the grid that reaches it)\n");
    printf("%-22s", "formulation (method)");
    for (size_t j = 0; j < sizeof errs / sizeof errs[0]; j++) printf("   <= %-14.0e", errs[j]);
    printf("\n");
    for (int i = 0; i < nc; i++) {
        printf("%-22s", name(&cs[i], nb, sizeof nb));
        for (size_t j = 0; j < sizeof errs / sizeof errs[0]; j++) {
            const point* p;
            double t = time_to(&cs[i], errs[j], &p);
            char cell[40];
            if (p) snprintf(cell, sizeof cell, "%.3f (%.1e)", t, p->tol);
            else snprintf(cell, sizeof cell, "-");
            printf("   %-17s", cell);
        }
        printf("\n");
    }

    printf("\n# ode-projection / minimal at matched accuracy (time ratio; target <= 2)\n");
    static const double match[] = { 1e-4, 1e-6, 1e-8 };
    for (int meth = 0; meth < PD_NMETHOD + 1; meth++) {
        const curve *a = NULL, *b = NULL;
        if (meth < PD_NMETHOD) {
            for (int i = 0; i < nc; i++) {
                if (cs[i].method != meth) continue;
                if (cs[i].form == PD_FORM_ODE_PROJECTION) a = &cs[i];
                if (cs[i].form == PD_FORM_MINIMAL) b = &cs[i];
            }
            if (!a || !b) continue;
            printf("%-24s", pd_method_names[meth]);
        } else {
            printf("%-24s", "each one's best method");
        }
        for (size_t j = 0; j < sizeof match / sizeof match[0]; j++) {
            const point *pa, *pb;
            double ta, tb;
            const curve *ca = a, *cb = b;
            if (meth < PD_NMETHOD) {
                ta = time_to(a, match[j], &pa);
                tb = time_to(b, match[j], &pb);
            } else {
                ta = best_of(cs, nc, PD_FORM_ODE_PROJECTION, match[j], &ca, &pa);
                tb = best_of(cs, nc, PD_FORM_MINIMAL, match[j], &cb, &pb);
            }
            printf("  %.0e: %.3f / %.3f ms = %.2fx", match[j], ta, tb, ta / tb);
            if (meth == PD_NMETHOD && ca && cb)
                printf(" [%s, %s]", pd_method_names[ca->method], pd_method_names[cb->method]);
        }
        printf("\n");
    }

    const curve* fast = NULL;
    const point* fp = NULL;
    double tbest = INFINITY;
    for (int i = 0; i < nc; i++) {
        if (cs[i].form == PD_FORM_MINIMAL) continue;
        const point* p;
        double t = time_to(&cs[i], 1e-7, &p);
        if (t < tbest) {
            tbest = t;
            fast = &cs[i];
            fp = p;
        }
    }
    if (fast)
        printf("\n# fastest nonminimal formulation to max position error <= 1e-7: %s at rtol %.1e, "
               "%ld steps, %.3f ms, error %.2e (target <= 4 ms)\n",
               name(fast, nb2, sizeof nb2), fp->tol, fp->steps, fp->ms, fp->err);
    free(y0);
    free(yp0);
    free(tref);
    free(tm);
    pd_model_free(&m);
    pd_scenario_free(&sc);
    csv_free(&ref);
    return 0;
}
