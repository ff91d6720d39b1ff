/* formulation — names of the ways the one chain model can be integrated.
 *
 * The same N-link model, loads and outputs, six formulations in two
 * families: DAEs integrated by IDA (ha-index1, ggl, index1, index3) and
 * ODEs integrated by CVODE or ARKODE (ode-projection, minimal).  pd_run()
 * dispatches on pd_run_settings.formulation; every formulation delivers states in the
 * ha-index1 layout y = (q, u, lam, nu), with NaN in the slots it does not
 * have (pd_formulation_has_* say which).  [solver] method picks the
 * integrator of the ODE family: bdf (CVODE), adams (CVODE, minimal only) or
 * erk (ARKODE explicit Dormand-Prince 5(4)); `auto` (the scenario's default)
 * is pd_formulation_auto_method().  Header only: the scenario parser
 * uses the names without linking the solvers.
 */
#ifndef PD_FORMULATION_H
#define PD_FORMULATION_H

#include <string.h>

enum pd_formulation {
    PD_FORM_HA_INDEX1,       // Hiller & Anantharaman stabilized index-1 (default)
    PD_FORM_GGL,             // Gear-Gupta-Leimkuhler stabilized index-2
    PD_FORM_INDEX1,          // acceleration-level constraint only (drifts)
    PD_FORM_INDEX3,          // position-level constraint only
    PD_FORM_ODE_PROJECTION,  // index-1 ODE, CVODE BDF with projection onto g = 0, W^T u = 0
    PD_FORM_MINIMAL,         // absolute link angles, CVODE
    PD_NFORM
};

enum pd_method {
    PD_METHOD_BDF,           // IDA, or CVODE BDF with Newton
    PD_METHOD_ADAMS,         // CVODE Adams-Moulton with fixed-point iteration (minimal only)
    PD_METHOD_ERK,           // ARKODE explicit Dormand-Prince 5(4) (ode-projection: projected after each step)
    PD_NMETHOD
};

static const char* const pd_formulation_names[PD_NFORM] = {
    "ha-index1", "ggl", "index1", "index3", "ode-projection", "minimal",
};

static const char* const pd_method_names[PD_NMETHOD] = { "bdf", "adams", "erk" };

/* Index of name in pd_formulation_names, or -1. */
static inline int pd_formulation_from_name(const char* name)
{
    for (int i = 0; i < PD_NFORM; i++)
        if (strcmp(name, pd_formulation_names[i]) == 0) return i;
    return -1;
}

static inline int pd_method_from_name(const char* name)
{
    for (int i = 0; i < PD_NMETHOD; i++)
        if (strcmp(name, pd_method_names[i]) == 0) return i;
    return -1;
}

/* Integrated by CVODE (else IDA). */
static inline int pd_formulation_is_ode(int f) { return f == PD_FORM_ODE_PROJECTION || f == PD_FORM_MINIMAL; }

/* Which output slots carry values (the rest are NaN):
 * lam (y[ilam], the integral of the multiplier) and nu only in ha-index1;
 * lam' (y'[ilam], the multiplier) in every DAE and in ode-projection;
 * nu' (y'[inu]) in ha-index1 and ggl (ggl's mu, with ha-index1's sign). */
static inline int pd_formulation_has_lam(int f) { return f == PD_FORM_HA_INDEX1; }
static inline int pd_formulation_has_nu(int f) { return f == PD_FORM_HA_INDEX1; }
static inline int pd_formulation_has_lamd(int f) { return f != PD_FORM_MINIMAL; }
static inline int pd_formulation_has_nud(int f) { return f == PD_FORM_HA_INDEX1 || f == PD_FORM_GGL; }

/* A method the formulation can use: IDA is BDF only; CVODE's projection
 * (CVodeSetProjFn) is BDF only, so Adams is for `minimal` alone; the explicit
 * Runge-Kutta method (projection through ARKODE's post-step hook) serves
 * both ODE formulations. */
static inline int pd_formulation_allows_method(int f, int method)
{
    if (method == PD_METHOD_BDF) return 1;
    if (method == PD_METHOD_ADAMS) return f == PD_FORM_MINIMAL;
    return pd_formulation_is_ode(f);
}

/* What [solver] method = auto means for a chain that is not stiff: BDF for
 * the IDA family (all IDA has); for the ODE family the explicit Runge-Kutta
 * method, which on the example's run needs the least time at equal error
 * below 1e-6 and is the one of the three that reaches 1e-8 at
 * rtol = atol = 1e-10 (BDF and Adams need 1e-12; bench_run). */
static inline int pd_formulation_default_method(int f)
{
    return pd_formulation_is_ode(f) ? PD_METHOD_ERK : PD_METHOD_BDF;
}

/* method = auto for a given chain: strong friction makes it stiff, and an
 * explicit method's steps are then set by stability, not accuracy.  The
 * fastest decay of relative velocities is at most friction * 2N / m_min
 * (1/s); Dormand-Prince's stability interval on the negative real axis is
 * about 3.3, so stability alone asks for span * rate / 3.3 steps.  Above
 * 1e5 of them auto takes BDF (on the example's chain that is friction above
 * about 4e3 N s/m over 10 s; at 1e5 N s/m ERK takes 205,578 steps, BDF 384).
 * Springs do not count: their oscillation is physics that either method
 * must resolve to meet the tolerance. */
static inline int pd_formulation_auto_method(int f, int nlink, const double* mass, double friction,
                                             double span)
{
    if (!pd_formulation_is_ode(f)) return PD_METHOD_BDF;
    double mmin = mass[0];
    for (int i = 1; i < nlink; i++) mmin = mass[i] < mmin ? mass[i] : mmin;
    double rate = friction * 2.0 * nlink / mmin;
    return span * rate / 3.3 > 1e5 ? PD_METHOD_BDF : PD_METHOD_ERK;
}

#endif
