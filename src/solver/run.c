/* run — pd_run(): the settings' defaults, the run data, and the dispatch on
 * the formulation to its driver: the IDA family in run_ida.c, the ODE family
 * (CVODE, ARKODE) in run_ode.c.  Both drivers keep pd_run()'s contract
 * (run.h); what they share (streams, events, messages) is in run_events.c.
 */
#include "solver/run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sundials/sundials_version.h>

#include "model/formulation.h"
#include "pd_error.h"
#include "solver/run_ida.h"
#include "solver/run_ode.h"

void pd_run_sundials_version(char* buf, int len)
{
    if (len <= 0) return;
    if (SUNDIALSGetVersion(buf, len) != 0) buf[0] = 0;
}

void pd_run_default_settings(pd_run_settings* s)
{
    memset(s, 0, sizeof(*s));
    s->t0 = 0.0;
    s->tf = 10.0;
    s->rtol = 1e-10;
    s->atol = 1e-10;
    s->max_steps = 100000;
    s->errtest_lam = 0;
    s->errtest_nu = 0;
    s->analytic_jac = 1;
    // IDA's own 0.33.  0.01 gives 30-48 % fewer steps on the five bench
    // scenarios, but errors up to 4x larger, and at rtol 1e-12 / atol 1e-14
    // Newton cannot reach 0.01 x the tolerance in double precision and IDA
    // fails (bench_run, README): not the default.
    s->nonlin_conv_coef = 0.0;
    s->formulation = PD_FORM_HA_INDEX1;
    s->method = PD_METHOD_BDF;
    s->chain_solver = -1;
}

void pd_run_data_free(pd_run_data* rd)
{
    free(rd->event);
    free(rd->y_end);
    free(rd->lyap_hist);
    memset(rd, 0, sizeof(*rd));
}

int pd_run(const pd_model* m, const pd_run_settings* s, const double* y0, const double* yp0,
           int nstream, const pd_run_stream* streams, pd_run_output_fn fn, void* user,
           pd_run_data* rd)
{
    if (pd_formulation_is_ode(s->formulation)) {
        // The ODE family: Lyapunov exponents in minimal coordinates only
        // (run_ode.c's variational equations); sensitivities are IDAS's.
        if (s->nsens > 0 || (s->lyapunov && s->formulation != PD_FORM_MINIMAL)) {
            memset(rd, 0, sizeof *rd);
            snprintf(rd->message, sizeof rd->message, "%s need an IDA formulation (ha-index1, ggl, "
                     "index1)%s, not %s", s->nsens > 0 ? "sensitivities" : "Lyapunov exponents",
                     s->nsens > 0 ? "" : " or minimal", pd_formulation_names[s->formulation]);
            return PD_ERR_INPUT;
        }
        return pd_run_cvode(m, s, y0, yp0, nstream, streams, fn, user, rd);
    }
    return pd_run_ida(m, s, y0, yp0, nstream, streams, fn, user, rd);
}
