/* run — integrating the model: IDAS for the DAE family (run_ida.c), CVODE
 * and ARKODE for the ODE family (run_ode.c).
 *
 * Integrates the model's DAE from a consistent (y0, y0') with SUNDIALS IDA
 * (dense LU, the analytic iteration matrix) and delivers states at any number
 * of requested time lists ("streams": the samples, the animation's frame
 * times, ...).  Every delivered state comes from the integrator's own
 * interpolant at that time, in one pass.  Root finding gives the times each
 * joint's h changes sign (the spring torque's direction) and, with a spring,
 * the times a relative angle reaches 90 degrees (where the example's asin
 * formula stops being the angle).  On request (flips) it also finds the
 * times each link passes through the upward vertical (root of the link's x
 * component while its y component is positive), and may stop at the first
 * such flip (stop_at_flip: a successful run that ends there).  If IDA fails, the states delivered so far
 * stand, and the run data say where and why it stopped.
 * settings.formulation picks how the chain is integrated (formulation.h):
 * the IDA family here, the CVODE family in run_ode.c; states reach the
 * output callback in ha-index1's layout whatever the formulation, with NaN
 * in the slots it does not have.
 * The work done by friction is integrated under error control: by IDAS as a
 * quadrature (IDA family), as one more state component by CVODE and ARKODE
 * (ODE family); its value at the time being delivered is rd->dissipated
 * while the output callback runs.
 */
#ifndef PD_RUN_H
#define PD_RUN_H

#include <signal.h>
#include "model/model.h"
#include "model/model_sens.h"

typedef struct pd_run_settings {
    double t0, tf;          // s
    double rtol, atol;
    long   max_steps;       // IDA steps allowed per output interval
    long   max_total_steps; // IDA steps allowed for the whole run (default 0 = no limit)
    int    errtest_lam;     // keep lam in IDA's error test (default 0)
    int    errtest_nu;      // keep nu in IDA's error test (default 0)
    int    analytic_jac;    // analytic iteration matrix (default 1) or IDA's differences
    int    flips;           // find each link's passages through the upward vertical (default 0)
    int    stop_at_flip;    // end the run at the first flip of any link (default 0; implies flips)
    int    formulation;     // enum pd_formulation (formulation.h), default ha-index1
    int    method;          // enum pd_method: bdf (default), adams or erk (ODE family)
    double nonlin_conv_coef;  // IDA's Newton convergence coefficient; 0 = IDA's default (0.33)
    int    chain_solver;    // IDA's linear solver: -1 auto (default: the chain solver from
                            // PD_CHAIN_LS_MIN_LINKS links with the analytic Jacobian), 0 dense LU,
                            // 1 the chain solver (linsol_chain.h; needs analytic_jac)
    /* Forward sensitivities (IDA family only; model_sens.h): IDAS integrates
     * ds/dt with the state under error control (IDASetSensErrCon), and
     * sens_out gets them at each output of stream 0. */
    int    nsens;           // parameters (0 = none, the default)
    const pd_sens_param* sens;  // (nsens)
    /* s: (nsens * ny), parameter-major; the q and u slots of each hold
     * dq/dp and du/dp (ha-index1's layout), the rest is unspecified. */
    void (*sens_out)(void* user, int k, double t, const double* s);
    void*  sens_user;
    int    lyapunov;        // tangent dynamics: rd->lyap_max, rd->ftle (tangent.h; IDA family, minimal)
    double lyap_renorm;     // renormalise the tangent vectors past this norm; 0 = PD_TANGENT_RENORM
    /* A surface of section (when section_g is set): one more root function
     * g(q, u) of the cartesian coordinates and velocities (nq each); at each
     * of its roots section_hit gets the root's time, the integrator's state
     * there in ha-index1's layout (y, yp: ny) and the crossing's direction
     * (+1 rising, -1 falling).  Crossings are not run events. */
    double (*section_g)(void* user, const double* q, const double* u);
    void   (*section_hit)(void* user, double t, const double* y, const double* yp, int dir);
    void*  section_user;
    const volatile sig_atomic_t* cancel;  // stop cleanly when it becomes non-zero (may be NULL)
    /* Called every few hundred steps and at each output with the time
     * reached and the steps so far (may be NULL). */
    void (*progress)(void* user, double t, long steps);
    void*  progress_user;
} pd_run_settings;

void pd_run_default_settings(pd_run_settings* s);
/* SUNDIALS' release as the loaded library reports it (SUNDIALSGetVersion),
 * "6.4.1", for the run's environment fingerprint. */
void pd_run_sundials_version(char* buf, int len);

/* A list of output times, nondecreasing, within [t0, tf]. */
typedef struct pd_run_stream {
    const double* t;        // times (n)
    int           n;
} pd_run_stream;

/* Called in time order for each requested time of each stream; y, yp (ny). */
typedef void (*pd_run_output_fn)(void* user, int stream, int k, double t, const double* y,
                                  const double* yp);

enum pd_run_event_kind {
    PD_EVENT_TORQUE_SWITCH,  // h_j changed sign
    PD_EVENT_RIGHT_ANGLE,    // |relative angle| of joint j reached 90 degrees
    PD_EVENT_FLIP,           // link `joint` passed through the upward vertical (dir: +1 clockwise)
};

typedef struct pd_run_event {
    double t;               // s
    int    joint;           // 0-based
    int    kind;            // enum pd_run_event_kind
    int    dir;             // +1 rising, -1 falling
} pd_run_event;

typedef struct pd_run_stats {
    long steps, residual_evals, jacobian_evals, linear_setups;
    long error_test_failures, nonlinear_iterations, nonlinear_convergence_failures;
} pd_run_stats;

typedef struct pd_run_data {
    int           success;      // 1 if tf was reached
    int           flag;         // last IDA return flag (0 on success)
    int           interrupted;  // stopped by the cancel flag
    double        t;            // time reached, s
    double        dissipated;   // work done against friction from t0 to the output being delivered, J
    char          message[1024]; // where and why the run stopped and what to change, or "reached tf"
    char          reason[160];  // why, in a few words (for figure captions)
    pd_run_stats  stats;
    int           nevent;       // events found
    int           cap_event;    // events allocated
    pd_run_event* event;        // (nevent), in time order
    int           stopped_at_flip;  // ended at the first flip (stop_at_flip)
    double*       y_end;        // state at t, where the run ended (ny); NULL if not reached
    /* settings.lyapunov (tangent.h): the exponents over [t0, t], 1/s, NaN
     * otherwise; their convergence at each output of stream 0. */
    double        lyap_max;     // Benettin's largest Lyapunov exponent
    double        ftle;         // finite-time Lyapunov exponent (state-transition matrix)
    int           nrenorm;      // renormalisations of the tangent vectors
    int           nlyap;        // records
    int           cap_lyap;
    double*       lyap_hist;    // (nlyap x 3): t (s), lyap_max, ftle (1/s) so far
} pd_run_data;

/* Returns 0 if tf was reached, PD_ERR_SOLVER if IDA failed or a step limit
 * was hit (rd says where, why and what to change; outputs up to rd->t were
 * delivered), PD_ERR_INTERRUPTED (checked between outputs and every few
 * hundred steps), PD_ERR_INPUT (a stream time outside [t0, tf], not finite
 * or decreasing: nothing is integrated), or PD_ERR_NOMEM. */
int  pd_run(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
            int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
            pd_run_data* rd);
void pd_run_data_free(pd_run_data* rd);

#endif
