#include "solver/run_ode.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <float.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "model/formulation.h"
#include "model/model_minimal.h"
#include "model/model_ode.h"
#include "pd_error.h"
#include "solver/run_events.h"
#include "solver/tangent.h"

typedef struct cv_ctx {
    const pd_model* m;
    pd_run_data*    rd;
    int             form;        // PD_FORM_ODE_PROJECTION or PD_FORM_MINIMAL
    int             has_spring;
    int             flips;       // each link's x component is a root too
    int             accel_fail;  // the saddle-point or mass matrix was singular
    int             iw;          // index of the friction work in z, or -1 (no friction)
    const pd_run_settings* s;    // the section's root function and hit callback
    int             nbase;       // root functions before the section's
    double*         work;        // model scratch
    double*         y;           // a cartesian state (ny)
    double*         yp;          // its derivative (ny)
    int             it;          // offset of the tangent matrix in z (k x k, column-major), or -1
    double*         tw;          // tangent scratch: 4 N + 2 N x 2 N doubles
    int             central;     // central differences in tangent_rhs (else forward)
} cv_ctx;

/* The variational equations of the minimal formulation (settings.lyapunov):
 * d/dt (dtheta, domega) = (domega, J (dtheta, domega)) with J = d alpha /
 * d(theta, omega), its columns by differences of the acceleration: central
 * (step 1e-6 in rad and rad/s: truncation and rounding both near 1e-10
 * relative) when rtol < 1e-8, else forward from the acceleration at z
 * (step 1.5e-8 (1 + |z_d|): near 1e-8 relative, half the evaluations —
 * what the FTLE map at rtol 1e-6 needs), applied to the 2N tangent vectors
 * carried in z under the same error control as the state.  alpha: the
 * acceleration at z.  Returns 0 or -1 (a singular mass matrix). */
static int tangent_rhs(cv_ctx* c, const double* z, const double* alpha, double* zd)
{
    const pd_model* m = c->m;
    const int N = m->nlink, k = 2 * N;
    double* zp = c->tw;          // a perturbed (theta, omega) (2N)
    double* ap = zp + k;         // alpha there (N)
    double* am = ap + N;         // (N)
    double* J = am + N;          // N x 2N, column-major
    for (int d = 0; d < k; d++) {
        memcpy(zp, z, sizeof(double) * (size_t)k);
        if (c->central) {
            const double eps = 1e-6;
            zp[d] = z[d] + eps;
            if (pd_minimal_accel(m, zp, zp + N, ap, c->work) < 0) return -1;
            zp[d] = z[d] - eps;
            if (pd_minimal_accel(m, zp, zp + N, am, c->work) < 0) return -1;
            for (int i = 0; i < N; i++) J[d * N + i] = (ap[i] - am[i]) / (2 * eps);
        } else {
            volatile double zz = z[d] + 1.5e-8 * (1.0 + fabs(z[d]));
            double eps = zz - z[d];  // the step as represented
            zp[d] = zz;
            if (pd_minimal_accel(m, zp, zp + N, ap, c->work) < 0) return -1;
            for (int i = 0; i < N; i++) J[d * N + i] = (ap[i] - alpha[i]) / eps;
        }
    }
    const double* T = z + c->it;
    double* Td = zd + c->it;
    for (int j = 0; j < k; j++) {
        const double* tj = T + (size_t)j * (size_t)k;
        double* dj = Td + (size_t)j * (size_t)k;
        for (int i = 0; i < N; i++) {
            dj[i] = tj[N + i];
            double s = 0;
            for (int d = 0; d < k; d++) s += J[d * N + i] * tj[d];
            dj[N + i] = s;
        }
    }
    return 0;
}

/* q of state z (nq), in c->y for minimal. */
static const double* state_q(cv_ctx* c, const double* z)
{
    if (c->form != PD_FORM_MINIMAL) return z;
    const pd_model* m = c->m;
    for (int i = 0; i < m->nlink; i++) {
        c->y[m->iq + 2 * i] = m->length[i] * cos(z[i]);
        c->y[m->iq + 2 * i + 1] = m->length[i] * sin(z[i]);
    }
    return c->y + m->iq;
}

/* u of state z (nq), in c->y for minimal. */
static const double* state_u(cv_ctx* c, const double* z)
{
    const pd_model* m = c->m;
    if (c->form != PD_FORM_MINIMAL) return z + m->nq;
    const double* th = z;
    const double* om = z + m->nlink;
    for (int i = 0; i < m->nlink; i++) {
        double lw = m->length[i] * om[i];
        c->y[m->iu + 2 * i] = -lw * sin(th[i]);
        c->y[m->iu + 2 * i + 1] = lw * cos(th[i]);
    }
    return c->y + m->iu;
}

static int rhs_fn(sunrealtype t, N_Vector zv, N_Vector zdv, void* user)
{
    (void)t;
    cv_ctx* c = user;
    const pd_model* m = c->m;
    const double* z = N_VGetArrayPointer(zv);
    double* zd = N_VGetArrayPointer(zdv);
    int n = c->form == PD_FORM_MINIMAL ? m->nlink : m->nq;
    memcpy(zd, z + n, sizeof(double) * (size_t)n);  // q' = u, theta' = omega
    int r = c->form == PD_FORM_MINIMAL ? pd_minimal_accel(m, z, z + n, zd + n, c->work)
                                       : pd_ode_accel(m, z, z + n, zd + n, NULL, c->work);
    if (r < 0) {
        c->accel_fail = 1;
        return 1;  // recoverable: CVODE retries with a smaller step
    }
    if (c->iw >= 0) zd[c->iw] = pd_friction_power(m, state_u(c, z));
    if (c->it >= 0 && tangent_rhs(c, z, zd + n, zd) < 0) {
        c->accel_fail = 1;
        return 1;
    }
    return 0;
}

static int proj_fn(sunrealtype t, N_Vector zv, N_Vector corr, sunrealtype eps, N_Vector err, void* user)
{
    (void)t; (void)eps;
    const cv_ctx* c = user;
    const double* z = N_VGetArrayPointer(zv);
    pd_ode_project(c->m, z, N_VGetArrayPointer(corr));
    if (c->iw >= 0) N_VGetArrayPointer(corr)[c->iw] = 0.0;  // the work is not constrained
    if (err) pd_ode_project_tangent(c->m, z, N_VGetArrayPointer(err));
    return 0;
}

/* After each explicit Runge-Kutta step (ARKODE's post-process hook): the
 * same projection as CVODE's, applied to the accepted solution. */
static int erk_project(sunrealtype t, N_Vector zv, void* user)
{
    (void)t;
    cv_ctx* c = user;
    double* z = N_VGetArrayPointer(zv);
    const int n = 2 * c->m->nq;
    pd_ode_project(c->m, z, c->yp);  // yp as scratch (ny >= 2 nq)
    for (int i = 0; i < n; i++) z[i] += c->yp[i];
    return 0;
}

static int root_fn(sunrealtype t, N_Vector zv, sunrealtype* g, void* user)
{
    (void)t;
    cv_ctx* c = user;
    const double* z = N_VGetArrayPointer(zv);
    pd_run_roots(c->m, c->has_spring, c->flips, state_q(c, z), g);
    if (c->s->section_g) {
        const double* q = state_q(c, z);
        g[c->nbase] = c->s->section_g(c->s->section_user, q, state_u(c, z));
    }
    return 0;
}

static void err_fn(int code, const char* module, const char* function, char* msg, void* user)
{
    (void)module;
    pd_run_note_error(((cv_ctx*)user)->rd, code, function, msg);
}


static const char* flag_reason(int flag, const cv_ctx* c)
{
    switch (flag) {
    case CV_TOO_MUCH_WORK:  return "too many steps for one output interval ([solver] max_steps)";
    case CV_TOO_MUCH_ACC:   return "the requested accuracy is below what double precision can give";
    case CV_ERR_FAILURE:    return "the error test failed repeatedly (step size underflow)";
    case CV_CONV_FAILURE:   return "the nonlinear iteration failed to converge repeatedly";
    case CV_LSETUP_FAIL:    return "the linear solver setup failed (singular iteration matrix)";
    case CV_LSOLVE_FAIL:    return "the linear solve failed";
    case CV_PROJFUNC_FAIL:
    case CV_REPTD_PROJFUNC_ERR: return "the projection onto the constraints failed";
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
    case CV_RHSFUNC_FAIL:
        return c->accel_fail ? "the acceleration system became singular" : "the right-hand side failed";
    default:                return "the integrator stopped";
    }
}

static const char* flag_reason_erk(int flag, const cv_ctx* c)
{
    switch (flag) {
    case ARK_TOO_MUCH_WORK: return "too many steps for one output interval ([solver] max_steps); "
                                   "a stiff chain (a stiff spring) wants [solver] method = bdf";
    case ARK_TOO_MUCH_ACC:  return "the requested accuracy is below what double precision can give";
    case ARK_ERR_FAILURE:   return "the error test failed repeatedly (step size underflow)";
    case ARK_POSTPROCESS_STEP_FAIL: return "the projection onto the constraints failed";
    case ARK_RHSFUNC_FAIL:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_UNREC_RHSFUNC_ERR:
        return c->accel_fail ? "the acceleration system became singular" : "the right-hand side failed";
    default:                return "the integrator stopped";
    }
}

static long steps_taken(void* mem, int erk)
{
    long n = 0;
    if (erk) ERKStepGetNumSteps(mem, &n);
    else CVodeGetNumSteps(mem, &n);
    return n;
}

/* The state at z in ha-index1's layout, into c->y, c->yp. */
static void to_output(cv_ctx* c, const double* z)
{
    const pd_model* m = c->m;
    if (c->form == PD_FORM_MINIMAL) {
        const int N = m->nlink;
        double alpha[64];
        double* a = N <= 64 ? alpha : NULL;
        if (a && pd_minimal_accel(m, z, z + N, a, c->work) < 0) a = NULL;
        pd_minimal_to_cartesian(m, z, z + N, a, c->y, c->yp);
        return;
    }
    const int nq = m->nq;
    memcpy(c->y + m->iq, z, sizeof(double) * (size_t)nq);
    memcpy(c->y + m->iu, z + nq, sizeof(double) * (size_t)nq);
    memcpy(c->yp + m->iq, z + nq, sizeof(double) * (size_t)nq);
    for (int i = 0; i < m->nc; i++) c->y[m->ilam + i] = c->y[m->inu + i] = c->yp[m->inu + i] = NAN;
    if (pd_ode_accel(m, z, z + nq, c->yp + m->iu, c->yp + m->ilam, c->work) < 0)
        for (int i = 0; i < nq + m->nc; i++) c->yp[i < nq ? m->iu + i : m->ilam + i - nq] = NAN;
}

/* Renormalises the tangent vectors in z when they have grown past the
 * limit, and restarts the integrator from there (ERKStepReset keeps the
 * step size; CVodeReInit starts BDF/Adams afresh).  0 or PD_ERR_SOLVER. */
static int tangent_check(pd_tangent* tg, const pd_run_settings* s, void* mem, int erk, double t,
                         N_Vector z, int nbase, pd_run_data* rd)
{
    double* T = N_VGetArrayPointer(z) + nbase;
    if (pd_tangent_norm_minimal(tg, T) < (s->lyap_renorm > 0 ? s->lyap_renorm : PD_TANGENT_RENORM))
        return PD_OK;
    pd_tangent_renorm_minimal(tg, T);
    rd->nrenorm = tg->nrenorm;
    if ((erk ? ERKStepReset(mem, t, z) : CVodeReInit(mem, t, z)) != 0) {
        snprintf(rd->message, sizeof rd->message, "could not restart at t = %.17g after "
                 "renormalising the tangent vectors", t);
        return PD_ERR_SOLVER;
    }
    return PD_OK;
}

int pd_run_cvode(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
                 int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
                 pd_run_data* rd)
{
    (void)yp0;
    const int form = s->formulation;
    // The state, and with friction the work done against it as one more
    // component under the same error control (CVODE and ARKODE have no
    // quadratures; IDAS's is the same integral).
    const int nstate = form == PD_FORM_MINIMAL ? 2 * m->nlink : 2 * m->nq;
    const int nbase = nstate + (m->friction != 0.0);
    // With lyapunov (minimal only) the 2N tangent vectors follow the state.
    const int ktan = s->lyapunov && form == PD_FORM_MINIMAL ? 2 * m->nlink : 0;
    const int n = nbase + ktan * ktan;
    const int adams = s->method == PD_METHOD_ADAMS;
    const int erk = s->method == PD_METHOD_ERK;
    int rc = PD_ERR_NOMEM, flag;
    SUNContext sunctx = NULL;
    N_Vector z = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    SUNNonlinearSolver NLS = NULL;
    void* mem = NULL;
    int* next = NULL;
    int* rootsfound = NULL;
    memset(rd, 0, sizeof(*rd));
    cv_ctx ctx = { m, rd, form, m->spring != 0.0 && m->njoint > 0, s->flips || s->stop_at_flip, 0,
                   nbase > nstate ? nstate : -1, s, 0, NULL, NULL, NULL, ktan ? nbase : -1, NULL,
                   s->rtol < 1e-8 };
    pd_tangent tg;
    memset(&tg, 0, sizeof tg);
    rd->lyap_max = rd->ftle = NAN;
    if ((s->lyapunov && form != PD_FORM_MINIMAL) || s->nsens > 0) {
        snprintf(rd->message, sizeof rd->message, "%s: %s need an IDA formulation (ha-index1, ggl, index1)%s",
                 pd_formulation_names[form], s->nsens > 0 ? "sensitivities" : "Lyapunov exponents",
                 s->nsens > 0 ? "" : " or minimal");
        return PD_ERR_INPUT;
    }
    rd->t = s->t0;
    rd->dissipated = 0.0;
    if (form == PD_FORM_MINIMAL && m->nlink > 64) {
        snprintf(rd->message, sizeof rd->message, "minimal coordinates: at most 64 links");
        snprintf(rd->reason, sizeof rd->reason, "too many links");
        return PD_ERR_SOLVER;
    }
    if (s->method == PD_METHOD_ADAMS && form != PD_FORM_MINIMAL) {
        // CVodeSetProjFn refuses Adams (CV_ILL_INPUT); the scenario check
        // stops this earlier, this is for direct callers.
        snprintf(rd->message, sizeof rd->message,
                 "%s: CVODE's projection is BDF only; use [solver] method = bdf",
                 pd_formulation_names[form]);
        snprintf(rd->reason, sizeof rd->reason, "Adams with projection is not supported");
        return PD_ERR_SOLVER;
    }

    int nwork = form == PD_FORM_MINIMAL ? pd_minimal_work_size(m) : pd_ode_work_size(m);
    ctx.work = malloc(sizeof(double) * (size_t)nwork);
    ctx.y = malloc(sizeof(double) * (size_t)m->ny);
    ctx.yp = malloc(sizeof(double) * (size_t)m->ny);
    next = calloc((size_t)(nstream > 0 ? nstream : 1), sizeof(int));
    if (ktan) {
        ctx.tw = malloc(sizeof(double) * (size_t)(4 * m->nlink + ktan * m->nlink));
        if (!ctx.tw || pd_tangent_init(&tg, m, s->t0) < 0) goto fail;
    }
    if (!ctx.work || !ctx.y || !ctx.yp || !next || SUNContext_Create(NULL, &sunctx) != 0) goto fail;
    z = N_VNew_Serial(n, sunctx);
    if (!z) goto fail;
    // Fused vector operations: ARKODE's stage sums become one loop each
    // instead of a chain of N_VLinearSum calls (about 10 % of an ERK run).
    N_VEnableFusedOps_Serial(z, SUNTRUE);
    double* zv = N_VGetArrayPointer(z);
    if (form == PD_FORM_MINIMAL) {
        pd_minimal_from_cartesian(m, y0, zv, zv + m->nlink);
    } else {
        memcpy(zv, y0 + m->iq, sizeof(double) * (size_t)m->nq);
        memcpy(zv + m->nq, y0 + m->iu, sizeof(double) * (size_t)m->nq);
    }
    if (ctx.iw >= 0) zv[ctx.iw] = 0.0;
    for (int j = 0; j < ktan * ktan; j++) zv[nbase + j] = j % (ktan + 1) == 0 ? 1.0 : 0.0;  // identity
    if (erk) {
        // Explicit Dormand-Prince 5(4) (ARKODE); for ode-projection the
        // accepted solution is projected after every step.
        rc = PD_ERR_SOLVER;
        mem = ERKStepCreate(rhs_fn, s->t0, z, sunctx);
        if (!mem) goto fail;
        ERKStepSetErrHandlerFn(mem, err_fn, &ctx);
        if (ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5) != ARK_SUCCESS) goto fail;
        ERKStepSetUserData(mem, &ctx);
        ERKStepSStolerances(mem, s->rtol, s->atol);
        ERKStepSetMaxNumSteps(mem, s->max_steps);
        ERKStepSetStopTime(mem, s->tf);
        if (form == PD_FORM_ODE_PROJECTION && ERKStepSetPostprocessStepFn(mem, erk_project) != ARK_SUCCESS) goto fail;
    } else {
        mem = CVodeCreate(adams ? CV_ADAMS : CV_BDF, sunctx);
        if (!mem) goto fail;
        if (adams) {
            NLS = SUNNonlinSol_FixedPoint(z, 0, sunctx);
            if (!NLS) goto fail;
        } else {
            A = SUNDenseMatrix(n, n, sunctx);
            if (!A) goto fail;
            LS = SUNLinSol_Dense(z, A, sunctx);
            if (!LS) goto fail;
        }
        rc = PD_ERR_SOLVER;
        // CVodeInit clones z for its history: memory, not the solver, when it fails so.
        if ((flag = CVodeInit(mem, rhs_fn, s->t0, z)) != CV_SUCCESS) {
            rc = flag == CV_MEM_FAIL ? PD_ERR_NOMEM : PD_ERR_SOLVER;
            snprintf(rd->message, sizeof rd->message, "%s in CVodeInit (%s%d)",
                     flag == CV_MEM_FAIL ? "out of memory" : "CVODE setup failed", "flag ", flag);
            goto fail;
        }
        CVodeSetErrHandlerFn(mem, err_fn, &ctx);
        CVodeSetUserData(mem, &ctx);
        CVodeSStolerances(mem, s->rtol, s->atol);
        CVodeSetMaxNumSteps(mem, s->max_steps);
        CVodeSetStopTime(mem, s->tf);
        if (adams) {
            if (CVodeSetNonlinearSolver(mem, NLS) != CV_SUCCESS) goto fail;
        } else if (CVodeSetLinearSolver(mem, LS, A) != CV_SUCCESS) {
            goto fail;
        }
        if (form == PD_FORM_ODE_PROJECTION && CVodeSetProjFn(mem, proj_fn) != CV_SUCCESS) goto fail;
    }
    int njroot = m->njoint * (ctx.has_spring ? 2 : 1);
    ctx.nbase = pd_run_nroots(m, ctx.has_spring, ctx.flips);
    int nroot = ctx.nbase + (s->section_g != NULL);
    if (nroot > 0) {
        rc = PD_ERR_NOMEM;
        rootsfound = malloc(sizeof(int) * (size_t)nroot);
        if (!rootsfound) goto fail;
        rc = PD_ERR_SOLVER;
        if ((erk ? ERKStepRootInit(mem, nroot, root_fn) : CVodeRootInit(mem, nroot, root_fn)) != 0) goto fail;
    }

    double t = s->t0;
    if ((rc = pd_run_check_streams(s, nstream, streams, rd)) < 0) goto done;
    rc = PD_OK;
    if (ctx.has_spring && (rc = pd_run_start_events(m, s->t0, y0, rd)) < 0) goto done;
    to_output(&ctx, zv);  // the start, for outputs at t0
    for (;;) {
        double tout = pd_run_next_time(s, nstream, streams, next);
        if (tout == INFINITY) break;
        if (s->cancel && *s->cancel) {
            rc = pd_run_interrupted(rd, t);
            break;
        }
        // With tangents: stop at least every PD_TANGENT_CHECK_S (or (tf - t0)/1000)
        // to look at their growth; every stop costs ARKODE's interpolant a
        // few right-hand sides, so not more often.
        double tgoal = tout, dcheck = fmax((s->tf - s->t0) / 1000, PD_TANGENT_CHECK_S);
        if (ktan && tout > t + dcheck) tout = t + dcheck;
        if (tout > t) {
            // The per-interval allowance, within what the total bound leaves.
            long nst = steps_taken(mem, erk), limit = s->max_steps;
            if (s->max_total_steps > 0 && s->max_total_steps - nst < limit) limit = s->max_total_steps - nst;
            if (erk) ERKStepSetMaxNumSteps(mem, limit > 0 ? limit : 1);
            else CVodeSetMaxNumSteps(mem, limit > 0 ? limit : 1);
            flag = erk ? ERKStepEvolve(mem, tout, z, &t, ARK_NORMAL) : CVode(mem, tout, z, &t, CV_NORMAL);
            if (flag == (erk ? ARK_ROOT_RETURN : CV_ROOT_RETURN)) {
                if (erk) ERKStepGetRootInfo(mem, rootsfound);
                else CVodeGetRootInfo(mem, rootsfound);
                int flipped = 0;
                for (int r = 0; r < nroot; r++) {
                    if (!rootsfound[r]) continue;
                    if (r == ctx.nbase) {  // the surface of section: the state at the root
                        to_output(&ctx, N_VGetArrayPointer(z));
                        if (s->section_hit) s->section_hit(s->section_user, t, ctx.y, ctx.yp, rootsfound[r]);
                        continue;
                    }
                    int kind = r < m->njoint ? PD_EVENT_TORQUE_SWITCH : PD_EVENT_RIGHT_ANGLE;
                    int joint = r < njroot ? r % m->njoint : r - njroot;
                    if (r >= njroot) {
                        // x = 0 at the bottom too: only the top is a flip.
                        if (!(state_q(&ctx, N_VGetArrayPointer(z))[2 * joint + 1] > 0)) continue;
                        kind = PD_EVENT_FLIP;
                        flipped = 1;
                    }
                    if (pd_run_add_event(rd, t, joint, kind, rootsfound[r]) < 0) { rc = PD_ERR_NOMEM; goto done; }
                }
                if (flipped && s->stop_at_flip) {
                    rd->stopped_at_flip = 1;
                    if (ctx.iw >= 0) rd->dissipated = N_VGetArrayPointer(z)[ctx.iw];
                    rd->t = t;
                    break;
                }
                // Roots may come more often than the checks: look here too.
                if (ktan && (rc = tangent_check(&tg, s, mem, erk, t, z, nbase, rd)) < 0) break;
                continue;
            }
            if (flag < 0) {
                rd->flag = flag;
                double tcur = t;
                if (erk) ERKStepGetCurrentTime(mem, &tcur);
                else CVodeGetCurrentTime(mem, &tcur);
                char detail[sizeof rd->message];
                snprintf(detail, sizeof detail, "%s", rd->message);
                char* name = erk ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
                const char* why = erk ? flag_reason_erk(flag, &ctx) : flag_reason(flag, &ctx);
                char total_why[160];
                if (flag == CV_TOO_MUCH_WORK && s->max_total_steps > 0 && steps_taken(mem, erk) >= s->max_total_steps) {
                    snprintf(total_why, sizeof total_why, "the run took [solver] max_total_steps = %ld "
                             "steps in all: raise it, shorten tf - t0, or loosen rtol/atol", s->max_total_steps);
                    why = total_why;
                }
                snprintf(rd->message, sizeof rd->message,
                         "%s (%s) stopped at t = %.17g (last output t = %.17g): %s [%s]%s%.300s",
                         erk ? "ARKODE ERKStep" : "CVODE", pd_formulation_names[form], tcur, t, why,
                         name ? name : "?", detail[0] ? "; " : "", detail);
                free(name);
                snprintf(rd->reason, sizeof rd->reason, "%.*s", (int)strcspn(why, ":"), why);
                rd->t = t;
                rc = PD_ERR_SOLVER;
                break;
            }
            to_output(&ctx, N_VGetArrayPointer(z));
            if (ctx.iw >= 0) rd->dissipated = N_VGetArrayPointer(z)[ctx.iw];
        }
        if (ktan && tout < tgoal) {  // a renormalisation check, not an output
            if ((rc = tangent_check(&tg, s, mem, erk, t, z, nbase, rd)) < 0) break;
            rd->t = t;
            continue;
        }
        if (ktan && nstream > 0 && next[0] < streams[0].n && streams[0].t[next[0]] <= tout) {
            double ly, ft;
            pd_tangent_measure_minimal(&tg, N_VGetArrayPointer(z) + nbase, t, &ly, &ft);
            if (t > s->t0) {
                rd->lyap_max = ly;
                rd->ftle = ft;
            }
            if (rd->nlyap == rd->cap_lyap) {
                int cap = rd->cap_lyap ? 2 * rd->cap_lyap : 256;
                double* h = realloc(rd->lyap_hist, sizeof(double) * 3 * (size_t)cap);
                if (!h) { rc = PD_ERR_NOMEM; goto done; }
                rd->lyap_hist = h;
                rd->cap_lyap = cap;
            }
            double* h = rd->lyap_hist + 3 * (size_t)rd->nlyap++;
            h[0] = t;
            h[1] = ly;
            h[2] = ft;
        }
        for (int k = 0; k < nstream; k++)
            while (next[k] < streams[k].n && streams[k].t[next[k]] <= tout) {
                fn(user, k, next[k], streams[k].t[next[k]], ctx.y, ctx.yp);
                next[k]++;
            }
        rd->t = t;
        if (s->progress) s->progress(s->progress_user, t, steps_taken(mem, erk));
    }
done:
    if (rc == PD_OK) {
        rd->success = 1;
        if (rd->stopped_at_flip)
            snprintf(rd->message, sizeof rd->message, "stopped at the first flip, t = %.17g", rd->t);
        else
            snprintf(rd->message, sizeof rd->message, "reached tf = %.17g", rd->t);
    }
    // The state where the run ended, in ha-index1's layout.
    to_output(&ctx, N_VGetArrayPointer(z));
    if ((rd->y_end = malloc(sizeof(double) * (size_t)m->ny)))
        memcpy(rd->y_end, ctx.y, sizeof(double) * (size_t)m->ny);
    if (erk) {
        long v = 0, v2 = 0;
        ERKStepGetNumSteps(mem, &v); rd->stats.steps = v;
        ERKStepGetNumRhsEvals(mem, &v); rd->stats.residual_evals = v;
        ERKStepGetNumErrTestFails(mem, &v2); rd->stats.error_test_failures = v2;
    } else {
        long v = 0;
        CVodeGetNumSteps(mem, &v); rd->stats.steps = v;
        CVodeGetNumRhsEvals(mem, &v); rd->stats.residual_evals = v;
        v = 0;
        if (!adams) CVodeGetNumJacEvals(mem, &v);
        rd->stats.jacobian_evals = v;
        CVodeGetNumLinSolvSetups(mem, &v); rd->stats.linear_setups = v;
        CVodeGetNumErrTestFails(mem, &v); rd->stats.error_test_failures = v;
        CVodeGetNumNonlinSolvIters(mem, &v); rd->stats.nonlinear_iterations = v;
        CVodeGetNumNonlinSolvConvFails(mem, &v); rd->stats.nonlinear_convergence_failures = v;
    }
fail:
    if (rc == PD_ERR_SOLVER && !rd->message[0])
        snprintf(rd->message, sizeof rd->message, "CVODE setup failed");
    if (rc == PD_ERR_SOLVER && !rd->reason[0]) snprintf(rd->reason, sizeof rd->reason, "CVODE setup failed");
    if (erk) ERKStepFree(&mem);
    else CVodeFree(&mem);
    SUNNonlinSolFree(NLS);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(z);
    SUNContext_Free(&sunctx);
    free(rootsfound);
    free(next);
    free(ctx.work);
    free(ctx.y);
    free(ctx.yp);
    free(ctx.tw);
    pd_tangent_free(&tg);
    return rc;
}
