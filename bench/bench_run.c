/* Benchmark of the default run's integration (consistent start + IDA) at
 * several tolerances: steps, evaluations, median wall time over repeats and
 * the max position error against the high-accuracy reference; IDA's error
 * test choices and IDASetNonlinConvCoef on more scenarios.  Also the
 * residual and iteration-matrix cost per call.  Prints a table; asserts
 * nothing about speed.  Then every formulation and method
 * (bench_formulations.c).  Usage: bench_run [repeats] [formulations [table]]
 * ("formulations": only that part). */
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
#include "model/start.h"

/* The scenarios below have at most this many links; a chain of N has 6N DAE unknowns. */
#define MAX_LINKS 3
#define PD_NY(n) (6 * (n))

typedef struct sink {
    const pd_model* m;
    const csv_table* ref;
    double perr;
} sink;

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t; (void)yp;
    sink* s = user;
    for (int i = 0; i < s->m->nq; i++) s->perr = fmax(s->perr, fabs(y[i] - csv_at(s->ref, k, 1 + i)));
}

/* Stores the positions (ref != NULL: compares them with ref instead). */
typedef struct store {
    const pd_model* m;
    double*         q;     // (n x nq) to fill, or NULL
    const double*   ref;   // (n x nq) to compare with, or NULL
    double          err;   // max |q - ref|
} store;

static void on_store(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t; (void)yp;
    store* s = user;
    const int nq = s->m->nq;
    for (int i = 0; i < nq; i++) {
        if (s->q) s->q[(size_t)k * nq + i] = y[s->m->iq + i];
        if (s->ref) s->err = fmax(s->err, fabs(y[s->m->iq + i] - s->ref[(size_t)k * nq + i]));
    }
}

static void on_nothing(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)user; (void)stream; (void)k; (void)t; (void)y; (void)yp;
}

int main(int argc, char** argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 15;
    if (argc > 2 && strcmp(argv[2], "formulations") == 0)
        return bench_formulations(repeats, argc > 3 && strcmp(argv[3], "table") == 0);
    char path[512];
    csv_table ref;
    if (csv_read(test_data_path("seed_scenario_reference.csv", path, sizeof path), &ref) != 0) {
        fprintf(stderr, "bench_run: cannot read %s\n", path);
        return 1;
    }
    double* tref = malloc(sizeof(double) * ref.nrow);
    for (int r = 0; r < ref.nrow; r++) tref[r] = csv_at(&ref, r, 0);
    double mass[2] = { 1, 1 }, len[2] = { 2, 2 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 17.5);
    double s2 = 1.4142135623730951, pos[4] = { s2, s2, s2, s2 }, vel[4] = { 1, -1, 1, -1 };
    double* y0 = calloc((size_t)m.ny, sizeof(double));
    double* yp0 = calloc((size_t)m.ny, sizeof(double));
    double tm[64];
    pd_start_report rep;
    char err[256];
    static const double rtols[] = { 1e-3, 1e-6, 1e-8, 1e-10 };
    static const char* const modes[] = { "lam,nu excluded", "nu excluded", "all in error test" };
    printf("# default scenario, output at the reference's %d times, median of %d runs\n", ref.nrow, repeats);
    printf("%-18s %-8s %8s %8s %7s %7s %10s %12s %10s\n", "error test", "rtol", "steps", "res", "jac",
           "etf", "median ms", "us/step", "max |dq|");
    for (int mode = 0; mode < (3); mode++) {
        for (size_t k = 0; k < sizeof rtols / sizeof rtols[0]; k++) {
            pd_run_settings s;
            pd_run_default_settings(&s);
            s.rtol = s.atol = rtols[k];
            s.errtest_lam = mode >= 1;
            s.errtest_nu = mode >= 2;
            s.max_steps = 500000;
            pd_run_data rd;
            sink sk = { &m, &ref, 0 };
            int nrep = mode == 2 && rtols[k] < 1e-9 ? 1 : repeats;
            for (int r = 0; r < nrep; r++) {
                sk.perr = 0;
                double t0 = bench_now();
                pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
                pd_run_stream st = { tref, ref.nrow };
                pd_run(&m, &s, y0, yp0, 1, &st, on_output, &sk, &rd);
                tm[r] = bench_now() - t0;
                if (r + 1 < nrep) pd_run_data_free(&rd);
            }
            qsort(tm, (size_t)nrep, sizeof(double), bench_cmp_double);
            double med = tm[nrep / 2];
            printf("%-18s %-8.0e %8ld %8ld %7ld %7ld %10.2f %12.2f %10.2e%s\n", modes[mode], rtols[k],
                   rd.stats.steps, rd.stats.residual_evals, rd.stats.jacobian_evals,
                   rd.stats.error_test_failures, 1e3 * med, 1e6 * med / (double)rd.stats.steps, sk.perr,
                   rd.success ? "" : "  (failed)");
            pd_run_data_free(&rd);
        }
    }
    // The default run exactly as `pendulum run` does it: 500 samples and the
    // 151 frame times as two streams of the one integration.
    {
        double ts[500], tfr[151];
        for (int k = 0; k < 500; k++) ts[k] = 10.0 * k / 499;
        for (int k = 0; k < 151; k++) tfr[k] = k / 15.0;
        tfr[150] = 10.0;
        pd_run_stream st[2] = { { ts, 500 }, { tfr, 151 } };
        pd_run_settings s;
        pd_run_default_settings(&s);
        pd_run_data rd;
        for (int r = 0; r < repeats; r++) {
            double t0 = bench_now();
            pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
            pd_run(&m, &s, y0, yp0, 2, st, on_nothing, NULL, &rd);
            tm[r] = bench_now() - t0;
            if (r + 1 < repeats) pd_run_data_free(&rd);
        }
        qsort(tm, (size_t)repeats, sizeof(double), bench_cmp_double);
        printf("# default run (start + IDA, 500 samples + 151 frame times, root finding): "
               "median %.2f ms, best %.2f ms, %ld steps, %.2f us/step\n",
               1e3 * tm[repeats / 2], 1e3 * tm[0], rd.stats.steps, 1e6 * tm[repeats / 2] / (double)rd.stats.steps);
        pd_run_data_free(&rd);
    }
    // Whether lam and nu belong in IDA's error test, on more scenarios.
    {
        typedef struct { const char* name; int n; double m, l, g, c, k, ang[MAX_LINKS]; } case_t;
        static const case_t cases[] = {
            { "seed, friction 0.3", 2, 1.0, 2.0, 9.81, 0.3, 17.5, { M_PI / 4, M_PI / 4, 0 } },
            { "stiff spring 60", 2, 2.5, 0.75, 3.71, 0.05, 60.0, { 0.3, 1.2, 0 } },
            { "no spring", 2, 1.0, 1.0, 9.81, 0.0, 0.0, { 0.0, 1.0, 0 } },
            { "three links", 3, 1.0, 1.0, 9.81, 0.0, 6.0, { 0.3, 0.7, 1.1 } },
        };
        static const char* const mode_name[] = { "lam,nu excluded", "nu excluded", "all" };
        printf("# error test choice at rtol = atol = 1e-10, tf = 10 (steps, error test failures, ms)\n");
        printf("%-20s", "scenario");
        for (int mode = 0; mode < 3; mode++) printf(" %26s", mode_name[mode]);
        printf("\n");
        for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
            const case_t* c = &cases[ci];
            double ms[MAX_LINKS], ls[MAX_LINKS];
            for (int i = 0; i < MAX_LINKS; i++) { ms[i] = c->m; ls[i] = c->l; }
            pd_model mc;
            pd_model_init(&mc, c->n, ms, ls, c->g, c->c, c->k);
            double p[2 * MAX_LINKS], v[2 * MAX_LINKS], yc[PD_NY(MAX_LINKS)], ypc[PD_NY(MAX_LINKS)];
            for (int i = 0; i < c->n; i++) {
                p[2 * i] = c->l * cos(c->ang[i]);
                p[2 * i + 1] = c->l * sin(c->ang[i]);
                v[2 * i] = -sin(c->ang[i]);
                v[2 * i + 1] = cos(c->ang[i]);
            }
            printf("%-20s", c->name);
            for (int mode = 0; mode < 3; mode++) {
                pd_run_settings s;
                pd_run_default_settings(&s);
                s.errtest_lam = mode >= 1;
                s.errtest_nu = mode >= 2;
                s.max_steps = 1000000;
                double ts[2] = { 0, 10 };
                pd_run_stream st = { ts, 2 };
                pd_run_data rd;
                double t0 = bench_now();
                pd_start(&mc, p, v, yc, ypc, &rep, err, sizeof err);
                pd_run(&mc, &s, yc, ypc, 1, &st, on_nothing, NULL, &rd);
                double dt = bench_now() - t0;
                char cell[64];
                snprintf(cell, sizeof cell, "%ld, %ld, %.1f%s", rd.stats.steps, rd.stats.error_test_failures,
                         1e3 * dt, rd.success ? "" : " FAILED");
                printf(" %26s", cell);
                pd_run_data_free(&rd);
            }
            printf("\n");
            pd_model_free(&mc);
        }
    }
    // Every formulation and method: bench_formulations.c.
    // IDASetNonlinConvCoef: IDA's default 0.33 against 0.01, ha-index1 on the
    // default scenario and four more, error against minimal coordinates
    // (CVODE Adams, rtol = atol = 1e-13) at 1001 outputs over [0, 10].
    {
        typedef struct { const char* name; int n; double m, l, g, c, k, ang[MAX_LINKS]; } case_t;
        static const case_t cases[] = {
            { "default (seed)", 2, 1.0, 2.0, 9.81, 0.0, 17.5, { M_PI / 4, M_PI / 4, 0 } },
            { "seed, friction 0.3", 2, 1.0, 2.0, 9.81, 0.3, 17.5, { M_PI / 4, M_PI / 4, 0 } },
            { "stiff spring 60", 2, 2.5, 0.75, 3.71, 0.05, 60.0, { 0.3, 1.2, 0 } },
            { "no spring", 2, 1.0, 1.0, 9.81, 0.0, 0.0, { 0.0, 1.0, 0 } },
            { "three links", 3, 1.0, 1.0, 9.81, 0.0, 6.0, { 0.3, 0.7, 1.1 } },
        };
        static const double ctols[] = { 1e-6, 1e-8, 1e-10 };
        static const double coefs[] = { 0.0, 0.01 };
        printf("# IDASetNonlinConvCoef: 0.33 (IDA's default) vs 0.01, ha-index1 (steps, Newton conv. fails, max |dq|, median ms of %d)\n", repeats);
        printf("%-20s %-7s %34s %34s %7s\n", "scenario", "rtol", "coef 0.33", "coef 0.01", "steps");
        for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
            const case_t* c = &cases[ci];
            double ms[MAX_LINKS], ls[MAX_LINKS];
            for (int i = 0; i < MAX_LINKS; i++) { ms[i] = c->m; ls[i] = c->l; }
            pd_model mc;
            pd_model_init(&mc, c->n, ms, ls, c->g, c->c, c->k);
            double p[2 * MAX_LINKS], v[2 * MAX_LINKS], yc[PD_NY(MAX_LINKS)], ypc[PD_NY(MAX_LINKS)];
            for (int i = 0; i < c->n; i++) {
                p[2 * i] = c->l * cos(c->ang[i]);
                p[2 * i + 1] = c->l * sin(c->ang[i]);
                v[2 * i] = ci == 0 ? (i == 0 ? 1.0 : 1.0) : -sin(c->ang[i]);
                v[2 * i + 1] = ci == 0 ? -1.0 : cos(c->ang[i]);
            }
            if (ci <= 1) for (int i = 0; i < 4; i++) { p[i] = 1.4142135623730951; v[i] = i % 2 ? -1.0 : 1.0; }
            // The reference: minimal coordinates, Adams, tight.
            double* refq = malloc(sizeof(double) * (size_t)ref.nrow * (size_t)mc.nq);
            store st_ref = { &mc, refq, NULL, 0 };
            pd_run_settings s;
            pd_run_default_settings(&s);
            s.formulation = PD_FORM_MINIMAL;
            s.method = PD_METHOD_ADAMS;
            s.rtol = s.atol = 1e-13;
            s.max_steps = 1000000;
            pd_run_stream stream = { tref, ref.nrow };
            pd_run_data rd;
            pd_start(&mc, p, v, yc, ypc, &rep, err, sizeof err);
            pd_run(&mc, &s, yc, ypc, 1, &stream, on_store, &st_ref, &rd);
            pd_run_data_free(&rd);
            for (size_t k = 0; k < sizeof ctols / sizeof ctols[0]; k++) {
                long steps[2] = { 0, 0 };
                printf("%-20s %-7.0e", c->name, ctols[k]);
                for (int ic = 0; ic < 2; ic++) {
                    pd_run_default_settings(&s);
                    s.rtol = s.atol = ctols[k];
                    s.nonlin_conv_coef = coefs[ic];
                    s.max_steps = 1000000;
                    store sk = { &mc, NULL, refq, 0 };
                    for (int r = 0; r < repeats; r++) {
                        sk.err = 0;
                        double t0 = bench_now();
                        pd_start(&mc, p, v, yc, ypc, &rep, err, sizeof err);
                        pd_run(&mc, &s, yc, ypc, 1, &stream, on_store, &sk, &rd);
                        tm[r] = bench_now() - t0;
                        if (r + 1 < repeats) pd_run_data_free(&rd);
                    }
                    qsort(tm, (size_t)repeats, sizeof(double), bench_cmp_double);
                    char cell[64];
                    snprintf(cell, sizeof cell, "%ld, %ld, %.2e, %.2f%s", rd.stats.steps,
                             rd.stats.nonlinear_convergence_failures, sk.err, 1e3 * tm[repeats / 2],
                             rd.success ? "" : " FAILED");
                    printf(" %34s", cell);
                    steps[ic] = rd.stats.steps;
                    pd_run_data_free(&rd);
                }
                printf(" %+6.0f%%\n", 100.0 * (double)(steps[1] - steps[0]) / (double)steps[0]);
            }
            free(refq);
            pd_model_free(&mc);
        }
    }
    // Long chains: IDA's dense LU against the chain solver (linsol_chain.h),
    // ha-index1, the links at 45 degrees moving as in the example, t in [0, 2].
    {
        static const int lengths[] = { 4, 8, 16, 32, 64 };
        printf("# long chains, ha-index1, t in [0, 2], rtol = atol = 1e-10: dense LU against the chain solver\n");
        printf("%-6s %22s %22s %8s\n", "links", "dense: steps, ms", "chain: steps, ms", "speedup");
        for (size_t li = 0; li < sizeof lengths / sizeof lengths[0]; li++) {
            const int N = lengths[li];
            double* ms = malloc(sizeof(double) * (size_t)N);
            double* ls = malloc(sizeof(double) * (size_t)N);
            double* p = malloc(sizeof(double) * 2 * (size_t)N);
            double* v = malloc(sizeof(double) * 2 * (size_t)N);
            for (int i = 0; i < N; i++) {
                ms[i] = 1.0;
                ls[i] = 2.0;
                p[2 * i] = p[2 * i + 1] = 1.4142135623730951;
                v[2 * i] = i % 2 ? -1.0 : 1.0;
                v[2 * i + 1] = i % 2 ? 1.0 : -1.0;
            }
            pd_model mc;
            pd_model_init(&mc, N, ms, ls, 9.81, 0.0, 17.5);
            double* yc = malloc(sizeof(double) * 2 * (size_t)mc.ny);
            pd_start(&mc, p, v, yc, yc + mc.ny, &rep, err, sizeof err);
            double ts[2] = { 0, 2 };
            pd_run_stream st = { ts, 2 };
            double tdense = 0, tchain = 0;
            long sdense = 0, schain = 0;
            for (int chain = 0; chain < 2; chain++) {
                int nrep = N >= 32 && !chain ? 1 : 3;
                for (int r = 0; r < nrep; r++) {
                    pd_run_settings s;
                    pd_run_default_settings(&s);
                    s.tf = 2.0;
                    s.chain_solver = chain;
                    pd_run_data rd;
                    double t0 = bench_now();
                    pd_run(&mc, &s, yc, yc + mc.ny, 1, &st, on_nothing, NULL, &rd);
                    tm[r] = bench_now() - t0;
                    if (chain) schain = rd.stats.steps;
                    else sdense = rd.stats.steps;
                    pd_run_data_free(&rd);
                }
                qsort(tm, (size_t)nrep, sizeof(double), bench_cmp_double);
                if (chain) tchain = tm[nrep / 2];
                else tdense = tm[nrep / 2];
            }
            printf("%-6d %13ld, %8.1f %13ld, %8.1f %7.1fx\n", N, sdense, 1e3 * tdense, schain, 1e3 * tchain,
                   tdense / tchain);
            free(ms); free(ls); free(p); free(v); free(yc);
            pd_model_free(&mc);
        }
    }
    // Cost of one residual and one iteration matrix.
    double* J = malloc(sizeof(double) * (size_t)m.ny * (size_t)m.ny);
    double* F = malloc(sizeof(double) * (size_t)m.ny);
    int n = 2000000;
    double t0 = bench_now(), acc = 0;
    for (int i = 0; i < n; i++) {
        y0[0] += 1e-12;
        pd_residual(&m, y0, yp0, F);
        acc += F[3];
    }
    double tres = (bench_now() - t0) / n;
    t0 = bench_now();
    for (int i = 0; i < n / 10; i++) {
        y0[0] += 1e-12;
        pd_iteration_matrix(&m, y0, yp0, 100.0, J);
        acc += J[7];
    }
    double tjac = (bench_now() - t0) / (n / 10);
    printf("# residual %.1f ns/call, iteration matrix %.1f ns/call (checksum %g)\n", 1e9 * tres, 1e9 * tjac, acc);
    free(J);
    free(F);
    int rc = bench_formulations(repeats, 0);
    free(y0);
    free(yp0);
    free(tref);
    csv_free(&ref);
    pd_model_free(&m);
    return rc;
}
