#include "solver/linsol_chain.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "model/model_dae.h"

typedef struct chain_ls {
    const pd_model* m;
    int             n;       // unknowns, ny
    int             ml, mu;  // band widths in the link-by-link order
    int*            perm;    // perm[new] = old index (n)
    double*         W;       // the transformed matrix, old order, column-major (n x n)
    double*         b;       // a right-hand side being transformed (n)
    SUNMatrix       B;       // the band, new order
    SUNLinearSolver band;    // SUNDIALS' band LU on B
    N_Vector        rhs, z;  // the band system's right-hand side and solution (n)
    sunindextype    last;    // last flag, as SUNDIALS' solvers report it
} chain_ls;

#define CONTENT(S) ((chain_ls*)(S)->content)

/* Link j's unknowns side by side: x_j, y_j, u_j (two), then the j-th
 * entries of the a and b slots; the rows of F in the same order. */
static void link_order(const pd_model* m, int* perm)
{
    for (int j = 0; j < m->nlink; j++) {
        int* p = perm + 6 * j;
        p[0] = m->iq + 2 * j;
        p[1] = m->iq + 2 * j + 1;
        p[2] = m->iu + 2 * j;
        p[3] = m->iu + 2 * j + 1;
        p[4] = m->ilam + j;
        p[5] = m->inu + j;
    }
}

/* W = L J R in the old order: u rows j -= u rows j+1, then u columns
 * j -= u columns j+1 (ascending j, so each uses the untouched next one). */
static void transform(const pd_model* m, const double* J, double* W)
{
    const int n = m->ny, N = m->nlink;
    memcpy(W, J, sizeof(double) * (size_t)n * (size_t)n);
    for (int j = 0; j + 1 < N; j++)
        for (int d = 0; d < 2; d++) {
            const int r = m->iu + 2 * j + d, r1 = r + 2;
            for (int c = 0; c < n; c++) W[(size_t)c * n + r] -= W[(size_t)c * n + r1];
        }
    for (int j = 0; j + 1 < N; j++)
        for (int d = 0; d < 2; d++) {
            double* c0 = W + (size_t)(m->iu + 2 * j + d) * n;
            const double* c1 = c0 + 2 * (size_t)n;
            for (int r = 0; r < n; r++) c0[r] -= c1[r];
        }
}

/* The widths of the nonzeros of W in the new order. */
static void widths(const chain_ls* c, const double* W, int* ml, int* mu)
{
    *ml = *mu = 0;
    for (int cn = 0; cn < c->n; cn++)
        for (int rn = 0; rn < c->n; rn++)
            if (W[(size_t)c->perm[cn] * c->n + c->perm[rn]] != 0.0) {
                if (rn - cn > *ml) *ml = rn - cn;
                if (cn - rn > *mu) *mu = cn - rn;
            }
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_DIRECT; }
static SUNLinearSolver_ID ls_id(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_CUSTOM; }
static sunindextype ls_lastflag(SUNLinearSolver S) { return CONTENT(S)->last; }

static int ls_initialize(SUNLinearSolver S)
{
    chain_ls* c = CONTENT(S);
    c->last = SUNLinSolInitialize(c->band);
    return (int)c->last;
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    chain_ls* c = CONTENT(S);
    const int n = c->n;
    transform(c->m, SUNDenseMatrix_Data(A), c->W);
    SUNMatZero(c->B);
    for (int cn = 0; cn < n; cn++) {
        const double* col = c->W + (size_t)c->perm[cn] * n;
        double* bc = SUNBandMatrix_Column(c->B, cn);
        for (int rn = 0; rn < n; rn++) {
            double v = col[c->perm[rn]];
            if (rn - cn > c->ml || cn - rn > c->mu) {
                if (v != 0.0) return (int)(c->last = SUNLS_PACKAGE_FAIL_UNREC);  // not banded
                continue;
            }
            bc[rn - cn] = v;
        }
    }
    c->last = SUNLinSolSetup(c->band, c->B);
    return (int)c->last;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector bv, realtype tol)
{
    (void)A;
    chain_ls* c = CONTENT(S);
    const pd_model* m = c->m;
    const int n = c->n, N = m->nlink;
    memcpy(c->b, N_VGetArrayPointer(bv), sizeof(double) * (size_t)n);
    for (int j = 0; j + 1 < N; j++)
        for (int d = 0; d < 2; d++) c->b[m->iu + 2 * j + d] -= c->b[m->iu + 2 * j + 2 + d];
    double* rhs = N_VGetArrayPointer(c->rhs);
    for (int i = 0; i < n; i++) rhs[i] = c->b[c->perm[i]];
    c->last = SUNLinSolSolve(c->band, c->B, c->z, c->rhs, tol);
    if (c->last != 0) return (int)c->last;
    double* xv = N_VGetArrayPointer(x);
    const double* z = N_VGetArrayPointer(c->z);
    for (int i = 0; i < n; i++) xv[c->perm[i]] = z[i];
    // u = A^-1 V: u_k = V_k - V_{k-1} (descending, so V_{k-1} is untouched).
    for (int k = N - 1; k > 0; k--)
        for (int d = 0; d < 2; d++) xv[m->iu + 2 * k + d] -= xv[m->iu + 2 * (k - 1) + d];
    return 0;
}

static int ls_free(SUNLinearSolver S)
{
    if (!S) return 0;
    chain_ls* c = CONTENT(S);
    if (c) {
        SUNLinSolFree(c->band);
        SUNMatDestroy(c->B);
        N_VDestroy(c->rhs);
        N_VDestroy(c->z);
        free(c->perm);
        free(c->W);
        free(c->b);
        free(c);
    }
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

/* A state where no entry of the Jacobian vanishes by accident: links at
 * scattered angles, every other unknown and derivative nonzero. */
static void generic_state(const pd_model* m, double* y, double* yp)
{
    unsigned s = 2463534242u;  // xorshift32: fixed, so the widths are too
    for (int i = 0; i < m->ny; i++) {
        s ^= s << 13; s ^= s >> 17; s ^= s << 5;
        y[i] = 0.25 + 0.5 * (double)s / 4294967296.0;
        s ^= s << 13; s ^= s >> 17; s ^= s << 5;
        yp[i] = -0.75 + 0.5 * (double)s / 4294967296.0;
    }
    for (int j = 0; j < m->nlink; j++) {
        double th = 0.7 + 1.3 * j;
        y[m->iq + 2 * j] = m->length[j] * cos(th);
        y[m->iq + 2 * j + 1] = m->length[j] * sin(th);
    }
}

SUNLinearSolver pd_linsol_chain(const pd_model* m, int form, N_Vector y, SUNContext ctx)
{
    const int n = m->ny;
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    chain_ls* c = calloc(1, sizeof *c);
    double* J = malloc(sizeof(double) * (size_t)n * (size_t)n);
    double* ys = malloc(sizeof(double) * 3 * (size_t)n);
    if (!S || !c || !J || !ys) goto fail;
    S->content = c;
    S->ops->gettype = ls_type;
    S->ops->getid = ls_id;
    S->ops->initialize = ls_initialize;
    S->ops->setup = ls_setup;
    S->ops->solve = ls_solve;
    S->ops->lastflag = ls_lastflag;
    S->ops->free = ls_free;
    c->m = m;
    c->n = n;
    c->perm = malloc(sizeof(int) * (size_t)n);
    c->W = malloc(sizeof(double) * (size_t)n * (size_t)n);
    c->b = malloc(sizeof(double) * (size_t)n);
    if (!c->perm || !c->W || !c->b) goto fail;
    link_order(m, c->perm);
    generic_state(m, ys, ys + n);
    pd_dae_jacobian(form, m, ys, ys + n, 1.7, J, ys + 2 * n);
    transform(m, J, c->W);
    widths(c, c->W, &c->ml, &c->mu);
    c->B = SUNBandMatrix(n, c->mu, c->ml, ctx);
    c->rhs = N_VClone(y);
    c->z = N_VClone(y);
    if (!c->B || !c->rhs || !c->z) goto fail;
    c->band = SUNLinSol_Band(c->z, c->B, ctx);
    if (!c->band) goto fail;
    free(J);
    free(ys);
    return S;
fail:
    free(J);
    free(ys);
    if (S && !S->content) {
        free(c);
        SUNLinSolFreeEmpty(S);
    } else if (S) {
        ls_free(S);
    } else {
        free(c);
    }
    return NULL;
}

void pd_linsol_chain_widths(SUNLinearSolver S, int* ml, int* mu)
{
    *ml = CONTENT(S)->ml;
    *mu = CONTENT(S)->mu;
}
