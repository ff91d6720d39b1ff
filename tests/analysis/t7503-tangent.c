/* The tangent dynamics' pieces (issue 19): parameter names and lists
 * (model_sens.h), the analytic dF/dp of every parameter against central
 * differences of the residual for 1-4 links and the three DAE formulations,
 * and the renormalisation of the tangent vectors (IDAS restarts, the
 * minimal formulation's in-place Gram-Schmidt): the same FTLE and Benettin
 * exponent with the vectors renormalised every factor 10 as without. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/formulation.h"
#include "model/model.h"
#include "model/model_dae.h"
#include "model/model_sens.h"
#include "model/start.h"
#include "solver/run.h"
#include "tap.h"

static void names(void)
{
    pd_sens_param p[PD_SENS_MAX(3)];
    char why[256], buf[32];
    int n = pd_sens_parse("initial, model", 3, p, why, sizeof why);
    ok(n == PD_SENS_MAX(3), "initial,model on 3 links: %d parameters", n);
    ok(n > 0 && strcmp(pd_sens_name(&p[0], buf, sizeof buf), "theta1") == 0
           && strcmp(pd_sens_name(&p[1], buf, sizeof buf), "omega1") == 0
           && strcmp(pd_sens_name(&p[6], buf, sizeof buf), "mass1") == 0
           && strcmp(pd_sens_name(&p[n - 1], buf, sizeof buf), "spring") == 0,
       "canonical order: theta1, omega1, ..., mass1, length1, ..., gravity, friction, spring");
    n = pd_sens_parse("spring,theta2,spring", 2, p, why, sizeof why);
    ok(n == 2 && p[0].kind == PD_SENS_THETA && p[0].link == 1 && p[1].kind == PD_SENS_SPRING,
       "a list in any order, each parameter once: %d", n);
    ok(pd_sens_parse("", 2, p, why, sizeof why) == 0 && pd_sens_parse("  ", 2, p, why, sizeof why) == 0
           && pd_sens_parse("none", 2, p, why, sizeof why) == 0,
       "none or an empty list: no sensitivities");
    ok(pd_sens_parse("mass3", 2, p, why, sizeof why) < 0 && strstr(why, "'mass3' is not a parameter"),
       "mass3 on 2 links: %s", why);
    ok(pd_sens_parse("theta1,,g", 2, p, why, sizeof why) < 0 && strstr(why, "empty"), "an empty entry: %s", why);
    ok(pd_sens_parse("damping", 2, p, why, sizeof why) < 0, "an unknown name: %s", why);
}

/* A model with parameter p moved by d. */
static void moved(pd_model* out, const pd_model* m, const pd_sens_param* p, double d)
{
    double mass[8], len[8], g = m->gravity, c = m->friction, k = m->spring;
    memcpy(mass, m->mass, sizeof(double) * (size_t)m->nlink);
    memcpy(len, m->length, sizeof(double) * (size_t)m->nlink);
    if (p->kind == PD_SENS_MASS) mass[p->link] += d;
    if (p->kind == PD_SENS_LENGTH) len[p->link] += d;
    if (p->kind == PD_SENS_GRAVITY) g += d;
    if (p->kind == PD_SENS_FRICTION) c += d;
    if (p->kind == PD_SENS_SPRING) k += d;
    pd_model_init(out, m->nlink, mass, len, g, c, k);
}

static void dfdp(void)
{
    srand(19);
    static const int forms[3] = { PD_FORM_HA_INDEX1, PD_FORM_GGL, PD_FORM_INDEX1 };
    for (int N = 1; N <= 4; N++) {
        double mass[4] = { 1.0, 0.7, 1.3, 0.5 }, len[4] = { 1.2, 0.9, 0.6, 1.1 };
        pd_model m;
        pd_model_init(&m, N, mass, len, 9.81, 0.3, 4.0);
        double y[64], yp[64], F1[64], F2[64], dF[64], work[64];
        for (int i = 0; i < m.ny; i++) {
            y[i] = (double)rand() / RAND_MAX - 0.5;
            yp[i] = 2.0 * rand() / RAND_MAX - 1.0;
        }
        for (int i = 0; i < N; i++) {  // near the links' lengths, relative angles < 60 deg
            double a = -1.2 + 0.4 * i + 0.1 * rand() / RAND_MAX;
            y[m.iq + 2 * i] = 1.01 * len[i] * sin(a);
            y[m.iq + 2 * i + 1] = -0.99 * len[i] * cos(a);
        }
        pd_sens_param p[PD_SENS_MAX(4)];
        char why[128];
        int np = pd_sens_parse("initial,model", N, p, why, sizeof why);
        for (int f = 0; f < 3; f++) {
            double worst = 0;
            for (int k = 0; k < np; k++) {
                pd_sens_dfdp(forms[f], &m, &p[k], y, yp, dF, work);
                if (p[k].kind <= PD_SENS_OMEGA) {
                    for (int i = 0; i < m.ny; i++) worst = fmax(worst, fabs(dF[i]));
                    continue;
                }
                double h = 1e-6;
                pd_model a, b;
                moved(&a, &m, &p[k], h);
                moved(&b, &m, &p[k], -h);
                pd_dae_residual(forms[f], &a, y, yp, F1, work);
                pd_dae_residual(forms[f], &b, y, yp, F2, work);
                for (int i = 0; i < m.ny; i++) {
                    double fd = (F1[i] - F2[i]) / (2 * h);
                    worst = fmax(worst, fabs(fd - dF[i]) / fmax(1.0, fabs(fd)));
                }
                pd_model_free(&a);
                pd_model_free(&b);
            }
            ok(worst < 1e-7, "%d link%s, %s: analytic dF/dp of %d parameters against central differences: %.2g",
               N, N > 1 ? "s" : "", pd_formulation_names[forms[f]], np, worst);
        }
        pd_model_free(&m);
    }
}

static void nothing(void* u, int k, int i, double t, const double* y, const double* yp)
{
    (void)u; (void)k; (void)i; (void)t; (void)y; (void)yp;
}

static int lyap_run(int form, double renorm, double* ly, double* ft, int* nren)
{
    double mass[2] = { 1, 1 }, len[2] = { 1, 1 };
    pd_model m;
    pd_model_init(&m, 2, mass, len, 9.81, 0.0, 0.0);
    double pos[4], vel[4] = { 0, 0, 0, 0 }, y0[12], yp0[12];
    double a1 = 120 * M_PI / 180, a2 = 60 * M_PI / 180;
    pos[0] = sin(a1), pos[1] = -cos(a1), pos[2] = sin(a2), pos[3] = -cos(a2);
    pd_start_report rep;
    char err[256];
    pd_start(&m, pos, vel, y0, yp0, &rep, err, sizeof err);
    pd_run_settings s;
    pd_run_default_settings(&s);
    s.tf = 10;
    s.rtol = s.atol = 1e-10;
    s.formulation = form;
    s.method = form == PD_FORM_MINIMAL ? PD_METHOD_ERK : PD_METHOD_BDF;
    s.lyapunov = 1;
    s.lyap_renorm = renorm;
    double ts[2] = { 0, 10 };
    pd_run_stream st = { ts, 2 };
    pd_run_data rd;
    int rc = pd_run(&m, &s, y0, yp0, 1, &st, nothing, NULL, &rd);
    *ly = rd.lyap_max;
    *ft = rd.ftle;
    *nren = rd.nrenorm;
    pd_run_data_free(&rd);
    pd_model_free(&m);
    return rc;
}

static void renorm(void)
{
    for (int f = 0; f < 2; f++) {
        int form = f ? PD_FORM_MINIMAL : PD_FORM_HA_INDEX1;
        double l0, f0, l1, f1;
        int n0, n1;
        int r0 = lyap_run(form, 0, &l0, &f0, &n0);
        int r1 = lyap_run(form, 10, &l1, &f1, &n1);
        ok(r0 == 0 && r1 == 0 && n0 == 0 && n1 >= 2, "%s: renormalisations %d (default) and %d (past 10)",
           pd_formulation_names[form], n0, n1);
        ok(fabs(f1 - f0) <= 1e-5 * fabs(f0) && fabs(l1 - l0) <= 1e-5 * fabs(l0),
           "%s: FTLE %.10g / %.10g, Benettin %.10g / %.10g without / with renormalisation",
           pd_formulation_names[form], f0, f1, l0, l1);
    }
}

int main(void)
{
    names();
    dfdp();
    renorm();
    return tap_done();
}
