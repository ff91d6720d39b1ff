#include "figures/report_page.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/formulation.h"
#include "pd_error.h"

#define NSECTION 4
static const char* const section_title[NSECTION] = { "Model", "Initial state", "Solver", "Results" };

static int line(pd_report_page* p, const char* key, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int line(pd_report_page* p, const char* key, const char* fmt, ...)
{
    if (p->nline == p->cap) {
        int cap = p->cap ? 2 * p->cap : 32;
        char** k = realloc(p->key, sizeof(char*) * (size_t)cap);
        if (k) p->key = k;
        char** v = realloc(p->value, sizeof(char*) * (size_t)cap);
        if (v) p->value = v;
        if (!k || !v) return PD_ERR_NOMEM;
        p->cap = cap;
    }
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    p->key[p->nline] = strdup(key);
    p->value[p->nline] = strdup(buf);
    if (!p->key[p->nline] || !p->value[p->nline]) {
        free(p->key[p->nline]);
        free(p->value[p->nline]);
        return PD_ERR_NOMEM;
    }
    p->nline++;
    return 0;
}

/* "a, b, c" of n values in fmt, into buf. */
static void join(char* buf, size_t size, const double* v, int n, const char* fmt)
{
    size_t o = 0;
    buf[0] = 0;
    for (int i = 0; i < n && o < size; i++) {
        if (i) o += (size_t)snprintf(buf + o, size - o, ", ");
        if (o < size) o += (size_t)snprintf(buf + o, size - o, fmt, v[i]);
    }
}

void pd_report_page_free(pd_report_page* p)
{
    for (int i = 0; i < p->nline; i++) {
        free(p->key[i]);
        free(p->value[i]);
    }
    free(p->key);
    free(p->value);
    free(p->first);
    free(p->section);
    memset(p, 0, sizeof(*p));
}

int pd_report_page_build(pd_report_page* p, const pd_summary_input* in)
{
    const pd_scenario* s = in->scenario;
    const pd_run_data* rd = in->run;
    const pd_digest* d = in->digest;
    const pd_start_report* st = in->start;
    char buf[512];
    int r = 0;
    memset(p, 0, sizeof(*p));
    p->first = calloc(NSECTION, sizeof(int));
    p->section = calloc(NSECTION, sizeof(pd_report_section));
    if (!p->first || !p->section) goto fail;

    p->first[0] = p->nline;
    r |= line(p, "links", "%d", s->model.links);
    join(buf, sizeof buf, s->model.mass, s->model.links, "%g");
    r |= line(p, "mass", "%s kg", buf);
    join(buf, sizeof buf, s->model.length, s->model.links, "%g");
    r |= line(p, "length", "%s m", buf);
    r |= line(p, "gravity", "%g m/s²", s->model.gravity);
    r |= line(p, "friction", "%g N s/m", s->model.friction);
    r |= line(p, "spring", "%g N m/rad", s->model.spring);

    p->first[1] = p->nline;
    for (int i = 0; i < s->model.links; i++) {
        char key[64];
        snprintf(key, sizeof key, "x%d, y%d", i + 1, i + 1);
        r |= line(p, key, "%.10g, %.10g m", s->initial.pos[2 * i], s->initial.pos[2 * i + 1]);
        snprintf(key, sizeof key, "x%dd, y%dd", i + 1, i + 1);
        r |= line(p, key, "%.10g, %.10g m/s", s->initial.vel[2 * i], s->initial.vel[2 * i + 1]);
    }
    r |= line(p, "projection", st->projected ? "applied (position offset %.3g, velocity offset %.3g)"
                                             : "none needed (offsets %.3g, %.3g)",
              st->pos_offset, st->vel_offset);
    r |= line(p, "initial |F|, |Wᵀq'|, |d/dt Wᵀu|", "%.3g, %.3g, %.3g", st->res_F, st->res_Wq, st->res_Wu_dot);

    p->first[2] = p->nline;
    r |= line(p, "time span", "[%g, %g] s, %d samples", s->solver.t0, s->solver.tf, s->solver.samples);
    // One line for both: the page holds the summary of a run with several
    // warnings, and every line counts.
    r |= line(p, "tolerances, formulation", "rtol %g, atol %g; %s (%s)", s->solver.rtol, s->solver.atol,
              pd_formulation_names[s->solver.formulation], pd_method_names[s->solver.method]);
    r |= line(p, "result", "%s", rd->success ? "reached tf" : rd->message);
    r |= line(p, "steps", "%ld", rd->stats.steps);
    r |= line(p, "residual / jacobian evaluations", "%ld / %ld", rd->stats.residual_evals,
              rd->stats.jacobian_evals);
    r |= line(p, "linear setups, Newton iterations", "%ld, %ld", rd->stats.linear_setups,
              rd->stats.nonlinear_iterations);
    r |= line(p, "error test / convergence failures", "%ld / %ld", rd->stats.error_test_failures,
              rd->stats.nonlinear_convergence_failures);

    p->first[3] = p->nline;
    r |= line(p, "energy deviation (max − min)", "%.6g J", d->energy_deviation);
    join(buf, sizeof buf, d->max_abs_constraint, d->nc, "%.3g");
    r |= line(p, "max |constraint| per link", "%s m²", buf);
    for (int j = 0; j < d->njoint; j++) {
        char key[64];
        snprintf(key, sizeof key, "joint %d torque switches", j + 1);
        r |= line(p, key, "%d", d->nswitch[j]);
        // Four times a line keeps the page readable for many switches.
        for (int k = 0; k < d->nswitch[j]; k += 4) {
            int n = d->nswitch[j] - k < 4 ? d->nswitch[j] - k : 4;
            join(buf, sizeof buf, d->switch_t[j] + k, n, "%.9f");
            r |= line(p, k ? "" : "  at t [s]", "%s", buf);
        }
    }
    r |= line(p, "validity warnings", "%d", d->nwarning);
    // A warning is "what happened. Why it matters": when every warning
    // gives the same why, the page lists what happened and explains once.
    const char* why = d->nwarning ? strstr(d->warning[0], ". ") : NULL;
    for (int i = 1; why && i < d->nwarning; i++) {
        const char* w = strstr(d->warning[i], ". ");
        if (!w || strcmp(w, why) != 0) why = NULL;
    }
    for (int i = 0; i < d->nwarning; i++) {
        int n = why ? (int)(strstr(d->warning[i], ". ") - d->warning[i]) : (int)strlen(d->warning[i]);
        r |= line(p, "", "%.*s%s", n, d->warning[i], why ? "." : "");
    }
    if (why) r |= line(p, "", "%s.", why + 2);
    if (r) goto fail;

    p->nsection = NSECTION;
    for (int k = 0; k < NSECTION; k++) {
        int end = k + 1 < NSECTION ? p->first[k + 1] : p->nline;
        p->section[k] = (pd_report_section){ section_title[k], end - p->first[k],
                                             (const char* const*)p->key + p->first[k],
                                             (const char* const*)p->value + p->first[k] };
    }
    return 0;
fail:
    pd_report_page_free(p);
    return PD_ERR_NOMEM;
}
