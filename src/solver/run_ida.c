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
                    s->formulation, s, 0, NULL, NULL };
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
    if (IDAInit(mem, res_fn, s->t0, yy, yp) != IDA_SUCCESS) goto fail;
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
    if (IDASetLinearSolver(mem, LS, A) != IDA_SUCCESS) goto fail;
    if (s->analytic_jac) IDASetJacFn(mem, jac_fn);
    N_VGetArrayPointer(yq)[0] = 0.0;
    if (IDAQuadInit(mem, quad_fn, yq) != IDA_SUCCESS) goto fail;
    IDASetQuadErrCon(mem, SUNTRUE);
    // The work is a sum of positive terms: relative control, with an
    // absolute floor in joules at the state's atol.
    IDAQuadSStolerances(mem, s->rtol, s->atol);
    int njroot = m->njoint * (ctx.has_spring ? 2 : 1);
    ctx.nbase = pd_run_nroots(m, ctx.has_spring, ctx.flips);
    int nroot = ctx.nbase + (s->section_g != NULL);
    int* rootsfound = NULL;
    char total_why[160];
    if (nroot > 0) {
        IDARootInit(mem, nroot, root_fn);
        rootsfound = malloc(sizeof(int) * (size_t)nroot);
        if (!rootsfound) { rc = PD_ERR_NOMEM; goto fail; }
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
        for (int k = 0; k < nstream; k++)
            while (next[k] < streams[k].n && streams[k].t[next[k]] <= tout) {
                fn(user, k, next[k], streams[k].t[next[k]], yv, ypv);
                next[k]++;
            }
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
