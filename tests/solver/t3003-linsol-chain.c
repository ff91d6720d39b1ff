/* The chain solver (linsol_chain.h) against SUNDIALS' dense LU: on random
 * states, off the manifold, for every DAE formulation and chains of 1 to 64
 * links with and without spring and friction, its solutions have a residual
 * at rounding level and agree with the dense LU's; its band does not grow
 * with the chain; a matrix that is not banded after the transformation is
 * refused; and IDA runs with it agree with the dense runs, while short
 * chains keep the dense LU bit for bit. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "model/formulation.h"
#include "solver/linsol_chain.h"
#include "model/model_dae.h"
#include "solver/run.h"
#include "model/start.h"
#include "tap.h"

static double urand(unsigned* s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return (double)*s / 4294967296.0;
}

static void random_chain(pd_model* m, int N, int spring, int friction, unsigned* s)
{
    double* mass = malloc(sizeof(double) * (size_t)N);
    double* len = malloc(sizeof(double) * (size_t)N);
    for (int i = 0; i < N; i++) {
        mass[i] = 0.3 + 2.0 * urand(s);
        len[i] = 0.4 + 1.5 * urand(s);
    }
    pd_model_init(m, N, mass, len, 9.81, friction ? 0.7 : 0.0, spring ? 12.0 : 0.0);
    free(mass);
    free(len);
}

/* A random state off the manifold: |r_i| within 10 % of l_i, everything else O(1). */
static void random_state(const pd_model* m, double* y, double* yp, unsigned* s)
{
    for (int i = 0; i < m->ny; i++) {
        y[i] = 2.0 * urand(s) - 1.0;
        yp[i] = 4.0 * urand(s) - 2.0;
    }
    for (int j = 0; j < m->nlink; j++) {
        double th = 6.2831853 * urand(s), sc = 0.9 + 0.2 * urand(s);
        y[m->iq + 2 * j] = sc * m->length[j] * cos(th);
        y[m->iq + 2 * j + 1] = sc * m->length[j] * sin(th);
    }
}

static double norm_inf(const double* v, int n)
{
    double x = 0;
    for (int i = 0; i < n; i++) x = fmax(x, fabs(v[i]));
    return x;
}

/* Every formulation, lengths 1 .. 64: residual and agreement with dense LU. */
static void solves(SUNContext ctx)
{
    static const int lengths[] = { 1, 2, 3, 5, 8, 13, 21, 64 };
    unsigned s = 99991u;
    for (size_t li = 0; li < sizeof lengths / sizeof lengths[0]; li++)
        for (int form = PD_FORM_HA_INDEX1; form <= PD_FORM_INDEX3; form++) {
            const int N = lengths[li];
            pd_model m;
            random_chain(&m, N, (int)(li + form) % 2, (int)li % 3 != 0, &s);
            const int n = m.ny;
            N_Vector x = N_VNew_Serial(n, ctx), x2 = N_VNew_Serial(n, ctx), b = N_VNew_Serial(n, ctx);
            SUNMatrix A = SUNDenseMatrix(n, n, ctx), A2 = SUNDenseMatrix(n, n, ctx);
            SUNLinearSolver LS = pd_linsol_chain(&m, form, x, ctx);
            SUNLinearSolver LD = SUNLinSol_Dense(x, A2, ctx);
            double* y = malloc(sizeof(double) * 3 * (size_t)n);
            double *yp = y + n, *work = y + 2 * n;
            double* Ax = malloc(sizeof(double) * (size_t)n);
            double worst_res = 0, worst_diff = 0;
            int fails = 0;
            SUNLinSolInitialize(LS);
            SUNLinSolInitialize(LD);
            for (int trial = 0; trial < 5; trial++) {
                random_state(&m, y, yp, &s);
                double cj = pow(10.0, 4.0 * urand(&s));  // 1 .. 1e4, as IDA's steps go
                pd_dae_jacobian(form, &m, y, yp, cj, SUNDenseMatrix_Data(A), work);
                SUNMatCopy(A, A2);
                double* bv = N_VGetArrayPointer(b);
                for (int i = 0; i < n; i++) bv[i] = 2.0 * urand(&s) - 1.0;
                int r1 = SUNLinSolSetup(LS, A), r2 = SUNLinSolSetup(LD, A2);
                if (r1 == 0) r1 = SUNLinSolSolve(LS, A, x, b, 0.0);
                if (r2 == 0) r2 = SUNLinSolSolve(LD, A2, x2, b, 0.0);
                if (r1 != 0 || r2 != 0) {
                    fails++;
                    continue;
                }
                // |A x - b| against |A| |x| + |b|, A from pd_dae_jacobian (A2 holds the LU).
                const double* J = SUNDenseMatrix_Data(A);
                const double* xv = N_VGetArrayPointer(x);
                double anorm = 0;
                for (int r = 0; r < n; r++) {
                    double acc = 0, rowsum = 0;
                    for (int c = 0; c < n; c++) {
                        acc += J[(size_t)c * n + r] * xv[c];
                        rowsum += fabs(J[(size_t)c * n + r]);
                    }
                    Ax[r] = acc - bv[r];
                    anorm = fmax(anorm, rowsum);
                }
                double res = norm_inf(Ax, n) / (anorm * norm_inf(xv, n) + norm_inf(bv, n));
                const double* x2v = N_VGetArrayPointer(x2);
                double d = 0;
                for (int i = 0; i < n; i++) d = fmax(d, fabs(xv[i] - x2v[i]));
                worst_res = fmax(worst_res, res);
                worst_diff = fmax(worst_diff, d / norm_inf(x2v, n));
            }
            ok(fails == 0 && worst_res <= 1e-14 && worst_diff <= 1e-8,
               "%s, %d links: chain solver residual %.2e (relative), against dense LU %.2e (%d failures)",
               pd_formulation_names[form], N, worst_res, worst_diff, fails);
            free(y);
            free(Ax);
            SUNLinSolFree(LS);
            SUNLinSolFree(LD);
            SUNMatDestroy(A);
            SUNMatDestroy(A2);
            N_VDestroy(x);
            N_VDestroy(x2);
            N_VDestroy(b);
            pd_model_free(&m);
        }
}

/* The band does not grow with the chain; a matrix with an entry outside it is refused. */
static void band(SUNContext ctx)
{
    unsigned s = 4242u;
    int w[2][2];
    for (int k = 0; k < 2; k++) {
        pd_model m;
        random_chain(&m, k ? 64 : 21, 1, 1, &s);
        N_Vector x = N_VNew_Serial(m.ny, ctx);
        SUNLinearSolver LS = pd_linsol_chain(&m, PD_FORM_HA_INDEX1, x, ctx);
        pd_linsol_chain_widths(LS, &w[k][0], &w[k][1]);
        if (k == 1) {
            SUNMatrix A = SUNDenseMatrix(m.ny, m.ny, ctx);
            double* y = malloc(sizeof(double) * 3 * (size_t)m.ny);
            random_state(&m, y, y + m.ny, &s);
            pd_dae_jacobian(PD_FORM_HA_INDEX1, &m, y, y + m.ny, 10.0, SUNDenseMatrix_Data(A), y + 2 * m.ny);
            SUNLinSolInitialize(LS);
            int good = SUNLinSolSetup(LS, A);
            // g_0 depending on the last link's x: far outside any band.
            SUNDenseMatrix_Data(A)[(size_t)(m.iq + 2 * (m.nlink - 1)) * m.ny + m.inu] = 1e-3;
            int bad = SUNLinSolSetup(LS, A);
            ok(good == 0 && bad < 0, "a matrix that is banded is factored (%d); one entry outside the band "
               "is refused as unrecoverable (%d)", good, bad);
            free(y);
            SUNMatDestroy(A);
        }
        SUNLinSolFree(LS);
        N_VDestroy(x);
        pd_model_free(&m);
    }
    ok(w[0][0] == w[1][0] && w[0][1] == w[1][1] && w[1][0] + w[1][1] <= 36,
       "band widths do not grow with the chain: lower %d, upper %d at 21 links; %d, %d at 64 (of %d unknowns)",
       w[0][0], w[0][1], w[1][0], w[1][1], 6 * 64);
}

typedef struct store {
    const pd_model* m;
    double*         q;    // (n x nq)
    int             n;
} store;

static void on_store(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t; (void)yp;
    store* s = user;
    memcpy(s->q + (size_t)k * s->m->nq, y + s->m->iq, sizeof(double) * (size_t)s->m->nq);
    s->n = k + 1;
}

static int run_with(const pd_model* m, int form, int chain, double tf, int nout, store* st, pd_run_data* rd)
{
    double* pos = malloc(sizeof(double) * (size_t)m->nq);
    double* vel = malloc(sizeof(double) * (size_t)m->nq);
    double* y0 = malloc(sizeof(double) * (size_t)m->ny);
    double* yp0 = malloc(sizeof(double) * (size_t)m->ny);
    double* t = malloc(sizeof(double) * (size_t)nout);
    for (int j = 0; j < m->nlink; j++) {
        double th = 0.4 + 0.25 * j;
        pos[2 * j] = m->length[j] * cos(th);
        pos[2 * j + 1] = m->length[j] * sin(th);
        vel[2 * j] = -0.5 * sin(th);
        vel[2 * j + 1] = 0.5 * cos(th);
    }
    for (int k = 0; k < nout; k++) t[k] = tf * k / (nout - 1);
    pd_start_report rep;
    char err[256];
    int rc = pd_start(m, pos, vel, y0, yp0, &rep, err, sizeof err);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.tf = tf;
    s.formulation = form;
    s.chain_solver = chain;
    pd_run_stream stream = { t, nout };
    st->n = 0;
    if (rc == 0) rc = pd_run(m, &s, y0, yp0, 1, &stream, on_store, st, rd);
    else memset(rd, 0, sizeof *rd);
    free(pos); free(vel); free(y0); free(yp0); free(t);
    return rc;
}

static double max_diff(const store* a, const store* b, int nq)
{
    double d = 0;
    for (int i = 0; i < a->n * nq; i++) d = fmax(d, fabs(a->q[i] - b->q[i]));
    return d;
}

/* The default (chain_solver = -1) for N links is the dense LU (chain 0) or
 * the chain solver (1), bit for bit. */
static void default_is(int N, int chain, unsigned* s)
{
    pd_model m;
    random_chain(&m, N, 1, 1, s);
    const int nout = 51;
    store a = { &m, malloc(sizeof(double) * (size_t)nout * m.nq), 0 };
    store b = { &m, malloc(sizeof(double) * (size_t)nout * m.nq), 0 };
    pd_run_data ra, rb;
    int r1 = run_with(&m, PD_FORM_HA_INDEX1, -1, 0.5, nout, &a, &ra);
    int r2 = run_with(&m, PD_FORM_HA_INDEX1, chain, 0.5, nout, &b, &rb);
    ok(r1 == 0 && r2 == 0 && a.n == nout && ra.stats.steps == rb.stats.steps
           && memcmp(a.q, b.q, sizeof(double) * (size_t)nout * m.nq) == 0,
       "%d links: the default solver is the %s, bit for bit (%ld steps)", N, chain ? "chain solver" : "dense LU",
       ra.stats.steps);
    pd_run_data_free(&ra);
    pd_run_data_free(&rb);
    free(a.q);
    free(b.q);
    pd_model_free(&m);
}

/* Runs: long chains agree with the dense LU; short ones keep it exactly. */
static void runs(void)
{
    unsigned s = 777u;
    static const int forms[] = { PD_FORM_HA_INDEX1, PD_FORM_GGL, PD_FORM_INDEX1 };
    for (size_t f = 0; f < sizeof forms / sizeof forms[0]; f++) {
        pd_model m;
        random_chain(&m, 10, 1, 1, &s);
        const int nout = 101;
        store a = { &m, malloc(sizeof(double) * (size_t)nout * m.nq), 0 };
        store b = { &m, malloc(sizeof(double) * (size_t)nout * m.nq), 0 };
        pd_run_data ra, rb;
        int r1 = run_with(&m, forms[f], 1, 1.0, nout, &a, &ra);
        int r2 = run_with(&m, forms[f], 0, 1.0, nout, &b, &rb);
        double d = max_diff(&a, &b, m.nq);
        ok(r1 == 0 && r2 == 0 && a.n == nout && b.n == nout && d <= 1e-7,
           "%s, 10 links, 1 s: chain solver and dense LU agree to %.2e m (%ld and %ld steps)",
           pd_formulation_names[forms[f]], d, ra.stats.steps, rb.stats.steps);
        pd_run_data_free(&ra);
        pd_run_data_free(&rb);
        free(a.q);
        free(b.q);
        pd_model_free(&m);
    }
    default_is(PD_CHAIN_LS_MIN_LINKS - 1, 0, &s);
    default_is(PD_CHAIN_LS_MIN_LINKS, 1, &s);
}

int main(void)
{
    SUNContext ctx;
    if (SUNContext_Create(NULL, &ctx) != 0) {
        ok(0, "SUNContext_Create");
        return tap_done();
    }
    solves(ctx);
    band(ctx);
    runs();
    SUNContext_Free(&ctx);
    return tap_done();
}
