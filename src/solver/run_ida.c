/* run_ida — pd_run() for the IDA family (ha-index1, ha-index2, index3).
 *
 * Same contract as pd_run() (run.h), which dispatches here: a consistent
 * start in ha-index1's layout in, states at every requested time out in that
 * layout, torque-switch, right-angle and flip events, the friction work as an
 * IDAS quadrature, partial data and where/why on failure.  IDA runs in
 * chunks of steps so the cancel flag, the step bounds and progress are looked
 * at between them.
 */
#include "solver/run_ida.h"

#include <float.h>
#include <idas/idas.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>

#include "solver/linsol_chain.h"
#include <sunmatrix/sunmatrix_dense.h>

#include "model/formulation.h"
#include "model/model_dae.h"
#include "pd_error.h"
#include "solver/run_events.h"
#include "solver/tangent.h"

/* Steps per IDASolve call at most: between calls the driver looks at the
 * cancel flag, the step bounds and reports progress. */
enum { RUN_CHUNK_STEPS = 500 };

#ifndef PD_ALG_ATOL
#define PD_ALG_ATOL 1e30
#endif

typedef struct run_ctx {
    const pd_model* m;
    pd_run_data*    rd;
    int             has_spring;
    int             flips;       // the link directions' roots follow the joints'
    int             form;     // enum pd_formulation of the IDA family
    const pd_run_settings* s; // the section's root function and hit callback
    int             nbase;    // root functions before the section's
    double*         work;     // model_dae scratch (ny)
    double*         yo;       // an output state in ha-index1's layout (2 ny)
    /* Sensitivities: the settings' parameters, then (lyapunov) the 2N
     * tangent vectors theta_i, omega_i that get renormalised. */
    int             nsv;      // all sensitivity vectors
    int             nuser;    // the settings' (first nuser of sp)
    pd_sens_param*  sp;       // (nsv)
    double*         fy;       // dF/dy (ny * ny)
    double*         fyp;      // dF/dy' (ny * ny)
    double*         dfdp;     // (ny)
    double**        vp;       // the tangent vectors' and their derivatives' arrays (2 * 2N)
} run_ctx;

static int res_fn(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user)
{
    (void)t;
    const run_ctx* c = user;
    pd_dae_residual(c->form, c->m, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp),
                    N_VGetArrayPointer(rr), c->work);
    return 0;
}

/* The friction's dissipated power, integrated by IDAS as a quadrature under
 * its own error control: W_diss(t), so that E + W_diss stays constant. */
static int quad_fn(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rq, void* user)
{
    (void)t; (void)yp;
    const run_ctx* c = user;
    N_VGetArrayPointer(rq)[0] = pd_friction_power(c->m, N_VGetArrayPointer(yy) + c->m->iu);
    return 0;
}

/* The sensitivity residuals F_y s_i + F_y' s_i' + F_p_i from the analytic
 * iteration matrix: F is linear in y', so two evaluations (cj = 1, 2) give
 * F_y' and F_y exactly (up to rounding); F_p is analytic (model_sens.h). */
static int sens_res_fn(int Ns, sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, N_Vector* yS,
                       N_Vector* ypS, N_Vector* rS, void* user, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t; (void)rr; (void)t1; (void)t2; (void)t3;
    run_ctx* c = user;
    const int ny = c->m->ny;
    const double* y = N_VGetArrayPointer(yy);
    const double* ypv = N_VGetArrayPointer(yp);
    pd_dae_jacobian(c->form, c->m, y, ypv, 1.0, c->fy, c->work);
    pd_dae_jacobian(c->form, c->m, y, ypv, 2.0, c->fyp, c->work);
    for (size_t k = 0; k < (size_t)ny * (size_t)ny; k++) {
        c->fyp[k] -= c->fy[k];
        c->fy[k] -= c->fyp[k];
    }
    for (int i = 0; i < Ns; i++) {
        const double* si = N_VGetArrayPointer(yS[i]);
        const double* spi = N_VGetArrayPointer(ypS[i]);
        double* r = N_VGetArrayPointer(rS[i]);
        pd_sens_dfdp(c->form, c->m, &c->sp[i], y, ypv, r, c->dfdp);
        for (int col = 0; col < ny; col++) {
            const double* a = c->fy + (size_t)col * (size_t)ny;
            const double* b = c->fyp + (size_t)col * (size_t)ny;
            double x = si[col], xp = spi[col];
            if (x == 0.0 && xp == 0.0) continue;
            for (int row = 0; row < ny; row++) r[row] += a[row] * x + b[row] * xp;
        }
    }
    return 0;
}

static int jac_fn(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector rr,
                  SUNMatrix J, void* user, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t; (void)rr; (void)t1; (void)t2; (void)t3;
    const run_ctx* c = user;
    pd_dae_jacobian(c->form, c->m, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), cj,
                    SUNDenseMatrix_Data(J), c->work);
    return 0;
}

/* Roots: h_j (torque direction) for each joint, and with a spring r_j . r_{j+1}
 * (zero at a right angle between consecutive links). */
static int root_fn(sunrealtype t, N_Vector yy, N_Vector yp, sunrealtype* g, void* user)
{
    (void)t; (void)yp;
    const run_ctx* c = user;
    const double* y = N_VGetArrayPointer(yy);
    pd_run_roots(c->m, c->has_spring, c->flips, y + c->m->iq, g);
    // Every IDA formulation keeps q and u at the model's offsets.
    if (c->s->section_g) g[c->nbase] = c->s->section_g(c->s->section_user, y + c->m->iq, y + c->m->iu);
    return 0;
}

static void err_fn(int code, const char* module, const char* function, char* msg, void* user)
{
    (void)module;
    pd_run_note_error(((run_ctx*)user)->rd, code, function, msg);
}

static const char* flag_reason(int flag)
{
    switch (flag) {
    // Each says what to change.
    case IDA_TOO_MUCH_WORK: return "too many steps for one output interval: raise [solver] max_steps "
                                   "or samples, or loosen rtol/atol";
    case IDA_TOO_MUCH_ACC:  return "the requested accuracy is below what double precision can give: "
                                   "raise [solver] rtol/atol";
    case IDA_ERR_FAIL:      return "the error test failed repeatedly (step size underflow): loosen "
                                   "[solver] rtol/atol or soften the model (spring, friction, gravity, "
                                   "mass and length ratios)";
    case IDA_CONV_FAIL:     return "the Newton iteration failed to converge repeatedly: loosen "
                                   "[solver] rtol/atol or soften the model (spring, friction, gravity)";
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:   return "the linear solver failed (singular iteration matrix): check "
                                   "[model] length and mass and the [initial] positions";
    case IDA_RES_FAIL:      return "the residual could not be evaluated: soften the model or "
                                   "tighten [solver] rtol/atol";
    default:                return "the integrator stopped: check [solver] t0, tf, rtol, atol and "
                                   "the [model] scales";
    }
}

/* One convergence record of the Lyapunov exponents at t (state y in
 * ha-index1's layout; the tangent vectors are the last 2N of yS). */
static int lyap_record(run_ctx* c, pd_tangent* tg, double t, const double* y, N_Vector* yS)
{
    pd_run_data* rd = c->rd;
    double** S = c->vp;
    for (int j = 0; j < tg->k; j++) S[j] = N_VGetArrayPointer(yS[c->nuser + j]);
    double ly, ft;
    pd_tangent_measure(tg, c->m, y, (const double* const*)S, t, &ly, &ft);
    if (t > tg->t0) {
        rd->lyap_max = ly;
        rd->ftle = ft;
    }
    if (rd->nlyap == rd->cap_lyap) {
        int cap = rd->cap_lyap ? 2 * rd->cap_lyap : 256;
        double* h = realloc(rd->lyap_hist, sizeof(double) * 3 * (size_t)cap);
        if (!h) return PD_ERR_NOMEM;
        rd->lyap_hist = h;
        rd->cap_lyap = cap;
    }
    double* h = rd->lyap_hist + 3 * (size_t)rd->nlyap++;
    h[0] = t;
    h[1] = ly;
    h[2] = ft;
    return 0;
}

/* Benettin's renormalisation: when the tangent vectors have grown past
 * PD_TANGENT_RENORM, IDAS restarts from the state with the vectors
 * orthonormalised (IDAReInit, IDASensReInit; the quadrature carried over),
 * the factors kept in tg.  Only from a state at one of IDAS's own steps
 * (its interpolant at the step's end tn is the step's solution): a restart
 * from an interpolated one (a root, an output) can be too far off the
 * constraints for the first step.  When IDAS is past *tp, the restart
 * happens at tn if no output is due before (tnext >= tn; *tp, yy, yp become
 * tn's), else at a later look. */
static int renorm_check(run_ctx* c, void* mem, pd_tangent* tg, const pd_run_settings* s, double* tp,
                        double tnext, N_Vector yy, N_Vector yp, N_Vector yq, N_Vector* yS, N_Vector* ypS)
{
    const pd_model* m = c->m;
    double ts, t = *tp;
    if (IDAGetSens(mem, &ts, yS) != IDA_SUCCESS || IDAGetSensDky(mem, ts, 1, ypS) != IDA_SUCCESS)
        return PD_OK;  // nothing to renormalise yet
    const double* yv = N_VGetArrayPointer(yy);
    if (c->form != PD_FORM_HA_INDEX1) {
        pd_dae_output(c->form, m, yv, N_VGetArrayPointer(yp), c->yo, c->yo + m->ny);
        yv = c->yo;
    }
    double** S = c->vp;
    double** Sp = c->vp + tg->k;
    for (int j = 0; j < tg->k; j++) {
        S[j] = N_VGetArrayPointer(yS[c->nuser + j]);
        Sp[j] = N_VGetArrayPointer(ypS[c->nuser + j]);
    }
    double lim = s->lyap_renorm > 0 ? s->lyap_renorm : PD_TANGENT_RENORM;
    if (pd_tangent_norm(tg, m, yv, (const double* const*)S) < lim) return PD_OK;
    double tn = t;
    IDAGetCurrentTime(mem, &tn);
    if (tn > t) {
        if (tnext < tn) return PD_OK;
        if (IDAGetDky(mem, tn, 0, yy) != IDA_SUCCESS || IDAGetDky(mem, tn, 1, yp) != IDA_SUCCESS
            || IDAGetSensDky(mem, tn, 0, yS) != IDA_SUCCESS || IDAGetSensDky(mem, tn, 1, ypS) != IDA_SUCCESS)
            return PD_OK;
        t = *tp = tn;
        yv = N_VGetArrayPointer(yy);
        if (c->form != PD_FORM_HA_INDEX1) {
            pd_dae_output(c->form, m, yv, N_VGetArrayPointer(yp), c->yo, c->yo + m->ny);
            yv = c->yo;
        }
    }
    pd_tangent_renorm(tg, m, yv, S, Sp, m->ny);
    // Gram-Schmidt of vectors that all grew along one direction cancels
    // most of their digits: put each back on the tangent space of the
    // constraints (r . dr = 0, r . du + u . dr = 0 per link) that the
    // initial-value tangents satisfy exactly.
    for (int j = 0; j < tg->k; j++)
        for (int i = 0; i < m->nlink; i++) {
            const double* r = yv + m->iq + 2 * i;
            const double* w = yv + m->iu + 2 * i;
            double* dr = S[j] + m->iq + 2 * i;
            double* du = S[j] + m->iu + 2 * i;
            double rho = r[0] * r[0] + r[1] * r[1];
            double a = (r[0] * dr[0] + r[1] * dr[1]) / rho;
            dr[0] -= a * r[0];
            dr[1] -= a * r[1];
            double b = (r[0] * du[0] + r[1] * du[1] + w[0] * dr[0] + w[1] * dr[1]) / rho;
            du[0] -= b * r[0];
            du[1] -= b * r[1];
        }
    // ha-index1: the vectors' derivatives afresh from the linearised
    // equations at the state, not the interpolant's (consistent, as at t0).
    // (ha-index1's lam and nu enter F only through their derivatives: their
    // sensitivities' values restart at 0, as at t0, so that they cannot
    // grow without bound out of the error test.)
    if (c->form == PD_FORM_HA_INDEX1)
        for (int j = 0; j < tg->k; j++)
            for (int i = 0; i < m->nc; i++) S[j][m->ilam + i] = S[j][m->inu + i] = 0.0;
    if (c->form == PD_FORM_HA_INDEX1)
        for (int j = 0; j < tg->k; j++)
            if (pd_sens_derivative(m, &c->sp[c->nuser + j], yv, N_VGetArrayPointer(yp), S[j], Sp[j]) < 0)
                return PD_ERR_NOMEM;
    c->rd->nrenorm = tg->nrenorm;
    IDAGetQuadDky(mem, t, 0, yq);
    if (IDAReInit(mem, t, yy, yp) != IDA_SUCCESS || IDASensReInit(mem, IDA_STAGGERED, yS, ypS) != IDA_SUCCESS
        || IDAQuadReInit(mem, yq) != IDA_SUCCESS || IDASetStopTime(mem, s->tf) != IDA_SUCCESS) {
        snprintf(c->rd->message, sizeof c->rd->message, "IDAS could not restart at t = %.17g after "
                 "renormalising the tangent vectors", t);
        return PD_ERR_SOLVER;
    }
    return PD_OK;
}

int pd_run_ida(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
               int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
               pd_run_data* rd)
{
    const int ny = m->ny;
    int rc = PD_ERR_NOMEM, flag;
    SUNContext sunctx = NULL;
    N_Vector yy = NULL, yp = NULL, id = NULL, atolv = NULL, yq = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    void* mem = NULL;
    int* next = NULL;
    memset(rd, 0, sizeof(*rd));
    run_ctx ctx = { m, rd, m->spring != 0.0 && m->njoint > 0, s->flips || s->stop_at_flip,
                    s->formulation, s, 0, NULL, NULL, 0, 0, NULL, NULL, NULL, NULL, NULL };
    rd->t = s->t0;

    next = calloc((size_t)(nstream > 0 ? nstream : 1), sizeof(int));
    ctx.work = malloc(sizeof(double) * (size_t)ny);
    ctx.yo = malloc(sizeof(double) * 2 * (size_t)ny);
    if (!next || !ctx.work || !ctx.yo || SUNContext_Create(NULL, &sunctx) != 0) goto fail;
    yy = N_VNew_Serial(ny, sunctx);
    yp = N_VNew_Serial(ny, sunctx);
    id = N_VNew_Serial(ny, sunctx);
    atolv = N_VNew_Serial(ny, sunctx);
    yq = N_VNew_Serial(1, sunctx);
    A = SUNDenseMatrix(ny, ny, sunctx);
    if (!yy || !yp || !id || !atolv || !yq || !A) goto fail;
    N_VEnableFusedOps_Serial(yy, SUNTRUE);
    N_VEnableFusedOps_Serial(yp, SUNTRUE);
    // Long chains: the structured solver (O(N) instead of the dense LU's
    // O(N^3)); it needs the analytic iteration matrix's exact zeros.
    int chain = s->chain_solver > 0
                || (s->chain_solver < 0 && s->analytic_jac && m->nlink >= PD_CHAIN_LS_MIN_LINKS);
    LS = chain && s->analytic_jac ? pd_linsol_chain(m, ctx.form, yy, sunctx) : SUNLinSol_Dense(yy, A, sunctx);
    mem = IDACreate(sunctx);
    if (!LS || !mem) goto fail;
    pd_dae_initial(ctx.form, m, y0, yp0, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp));
    // lam and nu enter F only through their derivatives; in IDA's error test
    // they make tight tolerances break down (almost every step fails the
    // test), so by default they are marked algebraic and left out of it.
    // The other formulations' multipliers are algebraic anyway.
    pd_dae_id(ctx.form, m, s->errtest_lam, s->errtest_nu, N_VGetArrayPointer(id));

    rc = PD_ERR_SOLVER;
    // IDAInit clones yy for its history arrays: under an address-space
    // limit that is where memory runs out, and it is memory, not the solver.
    int f = IDAInit(mem, res_fn, s->t0, yy, yp);
    if (f != IDA_SUCCESS) {
        rc = f == IDA_MEM_FAIL ? PD_ERR_NOMEM : PD_ERR_SOLVER;
        snprintf(rd->message, sizeof rd->message, "%s in IDAInit (%s%d)",
                 f == IDA_MEM_FAIL ? "out of memory" : "IDA setup failed", "flag " , f);
        goto fail;
    }
    IDASetErrHandlerFn(mem, err_fn, &ctx);
    IDASetUserData(mem, &ctx);
    if (ctx.form == PD_FORM_HA_INDEX1) {
        IDASStolerances(mem, s->rtol, s->atol);
    } else {
        // The multipliers' weights enter only Newton's convergence test
        // (they are out of the error test); at index 2 and 3 their
        // corrections are O(1/h) larger than the states', so they are not
        // allowed to decide it.
        const double* idv = N_VGetArrayPointer(id);
        double* av = N_VGetArrayPointer(atolv);
        for (int i = 0; i < ny; i++) av[i] = idv[i] != 0.0 ? s->atol : PD_ALG_ATOL;
        IDASVtolerances(mem, s->rtol, atolv);
    }
    IDASetId(mem, id);
    IDASetSuppressAlg(mem, (!s->errtest_lam || !s->errtest_nu || ctx.form != PD_FORM_HA_INDEX1)
                               ? SUNTRUE : SUNFALSE);
    IDASetMaxNumSteps(mem, s->max_steps);
    if (s->nonlin_conv_coef > 0) IDASetNonlinConvCoef(mem, s->nonlin_conv_coef);
    IDASetStopTime(mem, s->tf);
    if ((f = IDASetLinearSolver(mem, LS, A)) != IDA_SUCCESS) {
        rc = f == IDALS_MEM_FAIL ? PD_ERR_NOMEM : PD_ERR_SOLVER;
        snprintf(rd->message, sizeof rd->message, "%s in IDASetLinearSolver (%s%d)",
                 f == IDALS_MEM_FAIL ? "out of memory" : "IDA setup failed", "flag ", f);
        goto fail;
    }
    if (s->analytic_jac) IDASetJacFn(mem, jac_fn);
    N_VGetArrayPointer(yq)[0] = 0.0;
    if ((f = IDAQuadInit(mem, quad_fn, yq)) != IDA_SUCCESS) {
        rc = f == IDA_MEM_FAIL ? PD_ERR_NOMEM : PD_ERR_SOLVER;
        snprintf(rd->message, sizeof rd->message, "%s in IDAQuadInit (%s%d)",
                 f == IDA_MEM_FAIL ? "out of memory" : "IDA setup failed", "flag " , f);
        goto fail;
    }
    IDASetQuadErrCon(mem, SUNTRUE);
    // The work is a sum of positive terms: relative control, with an
    // absolute floor in joules at the state's atol.
    IDAQuadSStolerances(mem, s->rtol, s->atol);
    N_Vector *yS = NULL, *ypS = NULL;
    double *pbar = NULL, *sout = NULL, *s0 = NULL;
    pd_tangent tg;
    memset(&tg, 0, sizeof tg);
    rd->lyap_max = rd->ftle = NAN;
    ctx.nuser = s->nsens > 0 ? s->nsens : 0;
    ctx.nsv = ctx.nuser + (s->lyapunov ? 2 * m->nlink : 0);
    if (ctx.nsv > 0) {
        rc = PD_ERR_NOMEM;
        ctx.sp = malloc(sizeof(pd_sens_param) * (size_t)ctx.nsv);
        ctx.fy = malloc(sizeof(double) * (size_t)ny * (size_t)ny);
        ctx.fyp = malloc(sizeof(double) * (size_t)ny * (size_t)ny);
        ctx.dfdp = malloc(sizeof(double) * (size_t)ny);
        ctx.vp = malloc(sizeof(double*) * 4 * (size_t)m->nlink);
        pbar = malloc(sizeof(double) * (size_t)ctx.nsv);
        sout = malloc(sizeof(double) * (size_t)(ctx.nuser > 0 ? ctx.nuser : 1) * (size_t)ny);
        s0 = malloc(sizeof(double) * 4 * (size_t)ny);
        yS = N_VCloneVectorArray(ctx.nsv, yy);
        ypS = N_VCloneVectorArray(ctx.nsv, yy);
        if (!ctx.sp || !ctx.fy || !ctx.fyp || !ctx.dfdp || !ctx.vp || !pbar || !sout || !s0 || !yS || !ypS) goto sfail;
        if (s->lyapunov && pd_tangent_init(&tg, m, s->t0) < 0) goto sfail;
        for (int i = 0; i < ctx.nuser; i++) ctx.sp[i] = s->sens[i];
        for (int i = 0; i < ctx.nsv - ctx.nuser; i++)
            ctx.sp[ctx.nuser + i] = (pd_sens_param){ i < m->nlink ? PD_SENS_THETA : PD_SENS_OMEGA, i % m->nlink };
        for (int i = 0; i < ctx.nsv; i++) {
            const pd_sens_param* p = &ctx.sp[i];
            if (pd_sens_initial(m, p, y0, yp0, s0, s0 + ny) < 0) {
                rc = PD_ERR_SOLVER;
                snprintf(rd->message, sizeof rd->message, "the initial sensitivities' acceleration-level "
                         "system is singular: check [model] length and mass");
                goto sfail;
            }
            pd_dae_initial(ctx.form, m, s0, s0 + ny, N_VGetArrayPointer(yS[i]), N_VGetArrayPointer(ypS[i]));
            // The parameter's own scale: the error test weighs p * ds/dp
            // like the state (IDASensEEtolerances).
            double v = 1.0;
            if (p->kind == PD_SENS_MASS) v = m->mass[p->link];
            else if (p->kind == PD_SENS_LENGTH) v = m->length[p->link];
            else if (p->kind == PD_SENS_GRAVITY) v = m->gravity;
            else if (p->kind == PD_SENS_FRICTION) v = m->friction;
            else if (p->kind == PD_SENS_SPRING) v = m->spring;
            pbar[i] = v != 0.0 ? fabs(v) : 1.0;
        }
        rc = PD_ERR_SOLVER;
        if (IDASensInit(mem, ctx.nsv, IDA_STAGGERED, sens_res_fn, yS, ypS) != IDA_SUCCESS
            || IDASetSensParams(mem, NULL, pbar, NULL) != IDA_SUCCESS
            || IDASensEEtolerances(mem) != IDA_SUCCESS || IDASetSensErrCon(mem, SUNTRUE) != IDA_SUCCESS)
            goto sfail;
    }
    int njroot = m->njoint * (ctx.has_spring ? 2 : 1);
    ctx.nbase = pd_run_nroots(m, ctx.has_spring, ctx.flips);
    int nroot = ctx.nbase + (s->section_g != NULL);
    int* rootsfound = NULL;
    char total_why[160];
    if (nroot > 0) {
        rootsfound = malloc(sizeof(int) * (size_t)nroot);
        if (!rootsfound || (f = IDARootInit(mem, nroot, root_fn)) != IDA_SUCCESS) {
            rc = !rootsfound || f == IDA_MEM_FAIL ? PD_ERR_NOMEM : PD_ERR_SOLVER;
            snprintf(rd->message, sizeof rd->message, "out of memory for IDA's %d root functions", nroot);
            free(rootsfound);
            goto sfail;
        }
    }

    double t = s->t0;
    if ((rc = pd_run_check_streams(s, nstream, streams, rd)) < 0) goto done;
    long nst_interval = 0;  // steps when the current output interval began
    rc = PD_OK;
    if (ctx.has_spring && (rc = pd_run_start_events(m, s->t0, y0, rd)) < 0) goto done;
    for (;;) {
        double tout = pd_run_next_time(s, nstream, streams, next);
        if (tout == INFINITY) break;
        if (s->cancel && *s->cancel) {
            rc = pd_run_interrupted(rd, t);
            break;
        }
        if (tout > t) {
            // Bounded chunks of steps: progress, SIGINT and the total bound
            // are looked at between them.
            long nst = 0, limit = RUN_CHUNK_STEPS;
            IDAGetNumSteps(mem, &nst);
            if (s->max_steps - (nst - nst_interval) < limit) limit = s->max_steps - (nst - nst_interval);
            if (s->max_total_steps > 0 && s->max_total_steps - nst < limit) limit = s->max_total_steps - nst;
            IDASetMaxNumSteps(mem, limit > 0 ? limit : 1);
            flag = IDASolve(mem, tout, &t, yy, yp, IDA_NORMAL);
            const char* why = NULL;
            if (flag == IDA_TOO_MUCH_WORK) {
                IDAGetNumSteps(mem, &nst);
                if (s->max_total_steps > 0 && nst >= s->max_total_steps) {
                    snprintf(total_why, sizeof total_why, "the run took [solver] max_total_steps = %ld "
                             "steps in all: raise it, shorten tf - t0, or loosen rtol/atol",
                             s->max_total_steps);
                    why = total_why;
                } else if (nst - nst_interval < s->max_steps) {
                    if (s->progress) s->progress(s->progress_user, t, nst);
                    if (s->lyapunov && (rc = renorm_check(&ctx, mem, &tg, s, &t, tout, yy, yp, yq, yS, ypS)) < 0)
                        goto done;
                    continue;  // a chunk ended, not the interval's allowance
                }
            }
            if (flag == IDA_ROOT_RETURN) {
                IDAGetRootInfo(mem, rootsfound);
                int flipped = 0;
                for (int r = 0; r < nroot; r++) {
                    if (!rootsfound[r]) continue;
                    if (r == ctx.nbase) {  // the surface of section: the state at the root
                        const double* yv = N_VGetArrayPointer(yy);
                        const double* ypv = N_VGetArrayPointer(yp);
                        if (ctx.form != PD_FORM_HA_INDEX1) {
                            pd_dae_output(ctx.form, m, yv, ypv, ctx.yo, ctx.yo + ny);
                            yv = ctx.yo;
                            ypv = ctx.yo + ny;
                        }
                        if (s->section_hit) s->section_hit(s->section_user, t, yv, ypv, rootsfound[r]);
                        continue;
                    }
                    int kind = r < m->njoint ? PD_EVENT_TORQUE_SWITCH : PD_EVENT_RIGHT_ANGLE;
                    int joint = r < njroot ? r % m->njoint : r - njroot;
                    if (r >= njroot) {
                        // x = 0 at the bottom too: only the top is a flip.
                        if (!(N_VGetArrayPointer(yy)[m->iq + 2 * joint + 1] > 0)) continue;
                        kind = PD_EVENT_FLIP;
                        flipped = 1;
                    }
                    if (pd_run_add_event(rd, t, joint, kind, rootsfound[r]) < 0) { rc = PD_ERR_NOMEM; goto done; }
                }
                if (flipped && s->stop_at_flip) {
                    rd->stopped_at_flip = 1;
                    rd->t = t;
                    break;
                }
                if (s->progress) {
                    IDAGetNumSteps(mem, &nst);
                    s->progress(s->progress_user, t, nst);
                }
                // Roots may come more often than chunks end: look here too.
                if (s->lyapunov && (rc = renorm_check(&ctx, mem, &tg, s, &t, tout, yy, yp, yq, yS, ypS)) < 0)
                    goto done;
                continue;  // resume towards the same tout
            }
            if (flag < 0) {
                rd->flag = flag;
                double tcur = t;
                IDAGetCurrentTime(mem, &tcur);
                char detail[sizeof rd->message];
                snprintf(detail, sizeof detail, "%s", rd->message);
                char* name = IDAGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
                if (!why) why = flag_reason(flag);
                snprintf(rd->message, sizeof rd->message,
                         "IDA stopped at t = %.17g (last output t = %.17g): %s [%s]%s%.300s", tcur, t,
                         why, name ? name : "?", detail[0] ? "; " : "", detail);
                free(name);
                // The caption's few words: the reason without the advice.
                snprintf(rd->reason, sizeof rd->reason, "%.*s", (int)strcspn(why, ":"), why);
                const char* note = pd_dae_failure_note(ctx.form);
                if (note) {
                    snprintf(detail, sizeof detail, "%s", rd->message);
                    snprintf(rd->message, sizeof rd->message, "%s: %.200s", note, detail);
                    snprintf(rd->reason, sizeof rd->reason, "index-3: IDA cannot integrate it");
                }
                rd->t = t;
                rc = PD_ERR_SOLVER;
                break;
            }
        }
        // The interpolated state at tout (or the initial state at t0).
        const double* yv = N_VGetArrayPointer(yy);
        const double* ypv = N_VGetArrayPointer(yp);
        if (tout > s->t0) {
            double tq;
            if (IDAGetQuad(mem, &tq, yq) == IDA_SUCCESS) rd->dissipated = N_VGetArrayPointer(yq)[0];
        }
        if (ctx.form != PD_FORM_HA_INDEX1) {
            pd_dae_output(ctx.form, m, yv, ypv, ctx.yo, ctx.yo + ny);
            yv = ctx.yo;
            ypv = ctx.yo + ny;
        }
        int out0 = nstream > 0 && next[0] < streams[0].n && streams[0].t[next[0]] <= tout;
        if (ctx.nsv > 0 && out0) {
            double ts;
            if (tout > s->t0 && IDAGetSens(mem, &ts, yS) != IDA_SUCCESS) {
                rc = PD_ERR_SOLVER;
                snprintf(rd->message, sizeof rd->message, "IDAGetSens failed at t = %.17g", t);
                break;
            }
            for (int i = 0; i < ctx.nuser; i++)
                memcpy(sout + (size_t)i * (size_t)ny, N_VGetArrayPointer(yS[i]), sizeof(double) * (size_t)ny);
            if (s->lyapunov && (rc = lyap_record(&ctx, &tg, t, yv, yS)) < 0) goto done;
        }
        for (int k = 0; k < nstream; k++)
            while (next[k] < streams[k].n && streams[k].t[next[k]] <= tout) {
                fn(user, k, next[k], streams[k].t[next[k]], yv, ypv);
                if (k == 0 && ctx.nuser > 0 && s->sens_out) s->sens_out(s->sens_user, next[k], streams[k].t[next[k]], sout);
                next[k]++;
            }
        if (s->lyapunov && tout > s->t0 && (rc = renorm_check(&ctx, mem, &tg, s, &t, pd_run_next_time(s, nstream, streams, next), yy, yp, yq, yS, ypS)) < 0)
            goto done;
        rd->t = t;
        IDAGetNumSteps(mem, &nst_interval);
        if (s->progress) s->progress(s->progress_user, t, nst_interval);
    }
done:
    if (rc == PD_OK) {
        rd->success = 1;
        if (rd->stopped_at_flip)
            snprintf(rd->message, sizeof rd->message, "stopped at the first flip, t = %.17g", rd->t);
        else
            snprintf(rd->message, sizeof rd->message, "reached tf = %.17g", rd->t);
    }
    // The state where the run ended (IDA's own at a stop, root or failure).
    if ((rd->y_end = malloc(sizeof(double) * (size_t)ny))) {
        memcpy(rd->y_end, N_VGetArrayPointer(yy), sizeof(double) * (size_t)ny);
        if (ctx.form != PD_FORM_HA_INDEX1) {  // in ha-index1's layout, like the outputs
            pd_dae_output(ctx.form, m, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), ctx.yo, ctx.yo + ny);
            memcpy(rd->y_end, ctx.yo, sizeof(double) * (size_t)ny);
        }
    }
    {
        long v;
        IDAGetNumSteps(mem, &v); rd->stats.steps = v;
        IDAGetNumResEvals(mem, &v); rd->stats.residual_evals = v;
        IDAGetNumJacEvals(mem, &v); rd->stats.jacobian_evals = v;
        IDAGetNumLinSolvSetups(mem, &v); rd->stats.linear_setups = v;
        IDAGetNumErrTestFails(mem, &v); rd->stats.error_test_failures = v;
        IDAGetNumNonlinSolvIters(mem, &v); rd->stats.nonlinear_iterations = v;
        IDAGetNumNonlinSolvConvFails(mem, &v); rd->stats.nonlinear_convergence_failures = v;
    }
    free(rootsfound);
sfail:
    if (yS) N_VDestroyVectorArray(yS, ctx.nsv);
    if (ypS) N_VDestroyVectorArray(ypS, ctx.nsv);
    pd_tangent_free(&tg);
    free(pbar);
    free(sout);
    free(s0);
    free(ctx.sp);
    free(ctx.fy);
    free(ctx.fyp);
    free(ctx.dfdp);
    free(ctx.vp);
fail:
    if (rc == PD_ERR_SOLVER && !rd->message[0])
        snprintf(rd->message, sizeof rd->message, "IDA setup failed");
    IDAFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(id);
    N_VDestroy(atolv);
    N_VDestroy(yq);
    N_VDestroy(yp);
    N_VDestroy(yy);
    SUNContext_Free(&sunctx);
    free(next);
    free(ctx.work);
    free(ctx.yo);
    return rc;
}
