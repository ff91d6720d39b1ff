#include "study/study.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <json-c/json.h>

#include "model/formulation.h"
#include "pd_error.h"
#include "pipeline/pipeline.h"

/* The entries of both studies: every formulation with every method it can
 * use. */
static const struct { int form, method; } entries[] = {
    { PD_FORM_HA_INDEX1, PD_METHOD_BDF },      { PD_FORM_GGL, PD_METHOD_BDF },
    { PD_FORM_INDEX1, PD_METHOD_BDF },         { PD_FORM_INDEX3, PD_METHOD_BDF },
    { PD_FORM_ODE_PROJECTION, PD_METHOD_BDF }, { PD_FORM_ODE_PROJECTION, PD_METHOD_ERK },
    { PD_FORM_MINIMAL, PD_METHOD_BDF },        { PD_FORM_MINIMAL, PD_METHOD_ADAMS },
    { PD_FORM_MINIMAL, PD_METHOD_ERK },
};
#define NENTRY ((int)(sizeof entries / sizeof entries[0]))

static void entry_name(int i, char* buf, size_t n)
{
    if (pd_formulation_is_ode(entries[i].form))
        snprintf(buf, n, "%s (%s)", pd_formulation_names[entries[i].form], pd_method_names[entries[i].method]);
    else
        snprintf(buf, n, "%s", pd_formulation_names[entries[i].form]);
}

/* The scenario's own [solver] values, to put back afterwards. */
typedef struct saved {
    char form[32], method[16], rtol[40], atol[40], max_steps[32];
} saved;

static int set_kv(pd_scenario* sc, const char* key, const char* val, char* err, size_t errlen)
{
    char a[128];
    snprintf(a, sizeof a, "solver.%s=%s", key, val);
    return pd_scenario_set(sc, a, err, errlen);
}

static int configure(pd_scenario* sc, int form, int method, const char* rtol, const char* atol, char* err,
                     size_t errlen)
{
    int rc = set_kv(sc, "formulation", pd_formulation_names[form], err, errlen);
    if (!rc) rc = set_kv(sc, "method", pd_method_names[method], err, errlen);
    if (!rc) rc = set_kv(sc, "rtol", rtol, err, errlen);
    if (!rc) rc = set_kv(sc, "atol", atol, err, errlen);
    if (!rc) rc = pd_scenario_finish(sc, err, errlen);
    return rc;
}

static void save(const pd_scenario* sc, saved* s)
{
    snprintf(s->form, sizeof s->form, "%s", pd_formulation_names[sc->solver.formulation]);
    snprintf(s->method, sizeof s->method, "%s", pd_method_names[sc->solver.method]);
    snprintf(s->rtol, sizeof s->rtol, "%.17g", sc->solver.rtol);
    snprintf(s->atol, sizeof s->atol, "%.17g", sc->solver.atol);
    snprintf(s->max_steps, sizeof s->max_steps, "%ld", sc->solver.max_steps);
}

static void restore(pd_scenario* sc, const saved* s)
{
    char e[256];
    int form = pd_formulation_from_name(s->form), method = pd_method_from_name(s->method);
    set_kv(sc, "max_steps", s->max_steps, e, sizeof e);
    configure(sc, form, method, s->rtol, s->atol, e, sizeof e);
}

/* The study's step budget per output interval: PD_STUDY_MAX_STEPS, or the
 * scenario's if smaller.  It keeps a formulation that crawls (index3 at loose
 * tolerances takes millions of steps) from holding up the comparison. */
static int budget(pd_scenario* sc, const saved* s, char* err, size_t errlen)
{
    char v[32];
    long own = atol(s->max_steps);
    snprintf(v, sizeof v, "%ld", own < PD_STUDY_MAX_STEPS ? own : (long)PD_STUDY_MAX_STEPS);
    return set_kv(sc, "max_steps", v, err, errlen);
}

/* One run without files, samples kept. */
static int run_one(pd_scenario* sc, int form, int method, const char* rtol, const char* atol,
                   const volatile sig_atomic_t* cancel, pd_pipeline_result* res, char* err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    int rc = configure(sc, form, method, rtol, atol, err, errlen);
    if (rc < 0) return rc;
    pd_pipeline_settings ps;
    pd_pipeline_default_settings(&ps);
    ps.data = ps.figures = ps.animation = 0;
    ps.keep_traj = 1;
    ps.cancel = cancel;
    return pd_pipeline_run(sc, &ps, res, err, errlen);
}

static double max_pos_diff_row(const pd_traj* a, const pd_traj* b, int r, int nq)
{
    double d = 0;
    for (int i = 0; i < nq; i++) d = fmax(d, fabs(a->col[a->c_q + i][r] - b->col[b->c_q + i][r]));
    return d;
}

static int reference(pd_scenario* sc, const volatile sig_atomic_t* cancel, pd_pipeline_result* ref,
                     char* desc, size_t desclen, char* err, size_t errlen)
{
    char tol[40];
    snprintf(tol, sizeof tol, "%.17g", PD_STUDY_REF_TOL);
    int rc = run_one(sc, PD_FORM_MINIMAL, PD_METHOD_ADAMS, tol, tol, cancel, ref, err, errlen);
    snprintf(desc, desclen, "minimal coordinates, CVODE Adams, rtol = atol = %.0e (in process)", PD_STUDY_REF_TOL);
    if (rc == PD_ERR_SOLVER) {
        char why[512];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errlen, "the reference run (%s) failed: %.400s", desc, why);
    }
    return rc;
}

void pd_study_free(pd_study* st)
{
    for (int i = 0; i < st->nentry; i++) {
        free(st->entry[i].g);
        free(st->entry[i].wu);
        free(st->entry[i].energy);
        free(st->entry[i].dpos);
    }
    free(st->entry);
    free(st->t);
    memset(st, 0, sizeof *st);
}

/* The per-sample measures of one run against the reference. */
static int measure(pd_study_entry* e, const pd_pipeline_result* res, const pd_traj* ref, double friction)
{
    const pd_traj* tr = &res->traj;
    const pd_model* m = &res->model;
    int n = tr->nrow;
    e->n = n;
    size_t sz = sizeof(double) * (size_t)(n > 0 ? n : 1);
    e->g = malloc(sz);
    e->wu = malloc(sz);
    e->energy = malloc(sz);
    e->dpos = malloc(sz);
    if (!e->g || !e->wu || !e->energy || !e->dpos) return PD_ERR_NOMEM;
    // The balance E + W with the work W the run integrated under error
    // control (IDAS quadrature, or a state of CVODE/ARKODE).
    const double* E = tr->col[tr->c_energy + PD_E_TOTAL];
    const double* W = tr->col[tr->c_dissipated];
    for (int r = 0; r < n; r++) {
        double g = 0, wu = 0;
        for (int i = 0; i < m->nlink; i++) {
            double x = tr->col[tr->c_q + 2 * i][r], y = tr->col[tr->c_q + 2 * i + 1][r];
            double ux = tr->col[tr->c_u + 2 * i][r], uy = tr->col[tr->c_u + 2 * i + 1][r];
            g = fmax(g, fabs(tr->col[tr->c_constraint + i][r]));
            wu = fmax(wu, fabs(2 * (x * ux + y * uy)));
        }
        e->g[r] = g;
        e->wu[r] = wu;
        e->energy[r] = fabs(E[r] + (friction > 0 ? W[r] : 0.0) - E[0]);
        e->dpos[r] = r < ref->nrow ? max_pos_diff_row(tr, ref, r, m->nq) : NAN;
    }
    e->max_g = e->max_wu = e->energy_err = e->pos_err = 0;
    // Every formulation starts from the same state: no difference at t0 to show.
    if (n > 0) e->dpos[0] = NAN;
    for (int r = 0; r < n; r++) {
        e->max_g = fmax(e->max_g, e->g[r]);
        e->max_wu = fmax(e->max_wu, e->wu[r]);
        e->energy_err = fmax(e->energy_err, e->energy[r]);
        if (isfinite(e->dpos[r])) e->pos_err = fmax(e->pos_err, e->dpos[r]);
    }
    return 0;
}

int pd_study_formulations(pd_scenario* sc, const volatile sig_atomic_t* cancel, pd_study* st, char* err,
                          size_t errlen)
{
    memset(st, 0, sizeof *st);
    saved sv;
    save(sc, &sv);
    int rc = budget(sc, &sv, err, errlen);
    if (rc < 0) return rc;
    st->rtol = sc->solver.rtol;
    st->atol = sc->solver.atol;
    st->friction = sc->model.friction;
    pd_pipeline_result ref, res;
    rc = reference(sc, cancel, &ref, st->reference, sizeof st->reference, err, errlen);
    if (rc < 0) goto done;
    rc = PD_ERR_NOMEM;
    st->nsample = ref.traj.nrow;
    st->t = malloc(sizeof(double) * (size_t)st->nsample);
    st->entry = calloc(NENTRY, sizeof *st->entry);
    if (!st->t || !st->entry) goto done;
    memcpy(st->t, ref.traj.col[ref.traj.c_t], sizeof(double) * (size_t)st->nsample);
    // Past a right angle the example's spring law k asin(h/l^2) is no longer
    // the derivative of its energy: no formulation can close the balance.
    for (int i = 0; i < ref.run.nevent; i++)
        if (ref.run.event[i].kind == PD_EVENT_RIGHT_ANGLE) {
            snprintf(st->energy_note, sizeof st->energy_note,
                     "joint %d reaches 90\xc2\xb0 at t = %.3g s: beyond it the spring law is not conservative",
                     ref.run.event[i].joint + 1, ref.run.event[i].t);
            break;
        }
    for (int i = 0; i < NENTRY; i++) {
        pd_study_entry* e = &st->entry[i];
        st->nentry = i + 1;
        e->formulation = entries[i].form;
        e->method = entries[i].method;
        entry_name(i, e->name, sizeof e->name);
        char e_err[1024] = "";
        int r = run_one(sc, e->formulation, e->method, sv.rtol, sv.atol, cancel, &res, e_err, sizeof e_err);
        if (r == PD_ERR_INTERRUPTED || r == PD_ERR_NOMEM || r == PD_ERR_INPUT) {
            snprintf(err, errlen, "%s: %s", e->name, e_err);
            pd_pipeline_result_free(&res);
            rc = r;
            goto done;
        }
        e->rc = r;
        e->success = res.run.success;
        snprintf(e->message, sizeof e->message, "%.*s", (int)sizeof e->message - 1, res.run.message);
        snprintf(e->reason, sizeof e->reason, "%s", res.run.reason);
        e->t_reached = res.run.t;
        e->stats = res.run.stats;
        e->time_s = res.timing[PD_T_INTEGRATION];
        r = measure(e, &res, &ref.traj, sc->model.friction);
        pd_pipeline_result_free(&res);
        if (r < 0) goto done;
    }
    rc = 0;
done:
    pd_pipeline_result_free(&ref);
    restore(sc, &sv);
    if (rc < 0 && rc != PD_ERR_SOLVER && rc != PD_ERR_INPUT && !err[0]) snprintf(err, errlen, "out of memory");
    return rc;
}

static int finish_file(FILE* fp)
{
    return ferror(fp) || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
}

/* A CSV field with its quotes doubled. */
static void csv_text(FILE* fp, const char* s)
{
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

int pd_study_write_csv(const pd_study* st, FILE* fp)
{
    fprintf(fp, "formulation,method,success,t_reached,steps,residual_evals,jacobian_evals,error_test_failures,"
                "integration_s,max_g,max_wtu,energy_error,position_error,message\n");
    for (int i = 0; i < st->nentry; i++) {
        const pd_study_entry* e = &st->entry[i];
        fprintf(fp, "%s,%s,%d,%.17g,%ld,%ld,%ld,%ld,%.6g,%.6g,%.6g,%.6g,%.6g,", pd_formulation_names[e->formulation],
                pd_method_names[e->method], e->success, e->t_reached, e->stats.steps, e->stats.residual_evals,
                e->stats.jacobian_evals, e->stats.error_test_failures, e->time_s, e->max_g, e->max_wu,
                e->energy_err, e->pos_err);
        csv_text(fp, e->message);
        fputc('\n', fp);
    }
    return finish_file(fp);
}

static struct json_object* jd(double v)
{
    return isfinite(v) ? json_object_new_double(v) : NULL;
}

int pd_study_write_json(const pd_study* st, const pd_scenario* sc, FILE* fp)
{
    struct json_object* o = json_object_new_object();
    struct json_object* sce = json_object_new_object();
    struct json_object* a = json_object_new_array();
    if (!o || !sce || !a) {
        json_object_put(o);
        json_object_put(sce);
        json_object_put(a);
        return -ENOMEM;
    }
    pd_scenario_to_json(sc, sce);
    json_object_object_add(o, "scenario", sce);
    json_object_object_add(o, "rtol", jd(st->rtol));
    json_object_object_add(o, "atol", jd(st->atol));
    json_object_object_add(o, "reference", json_object_new_string(st->reference));
    if (st->energy_note[0]) json_object_object_add(o, "energy_note", json_object_new_string(st->energy_note));
    json_object_object_add(o, "energy_error",
                           json_object_new_string("max |E(t) + W(t) - E(0)|, W = friction work so far "
                                                  "(Simpson's rule on the samples)"));
    for (int i = 0; i < st->nentry; i++) {
        const pd_study_entry* e = &st->entry[i];
        struct json_object* x = json_object_new_object();
        if (!x) continue;
        json_object_object_add(x, "formulation", json_object_new_string(pd_formulation_names[e->formulation]));
        json_object_object_add(x, "method", json_object_new_string(pd_method_names[e->method]));
        json_object_object_add(x, "success", json_object_new_boolean(e->success));
        json_object_object_add(x, "message", json_object_new_string(e->message));
        json_object_object_add(x, "t_reached", jd(e->t_reached));
        json_object_object_add(x, "steps", json_object_new_int64(e->stats.steps));
        json_object_object_add(x, "residual_evals", json_object_new_int64(e->stats.residual_evals));
        json_object_object_add(x, "jacobian_evals", json_object_new_int64(e->stats.jacobian_evals));
        json_object_object_add(x, "error_test_failures", json_object_new_int64(e->stats.error_test_failures));
        json_object_object_add(x, "integration_s", jd(e->time_s));
        json_object_object_add(x, "max_g", jd(e->max_g));
        json_object_object_add(x, "max_wtu", jd(e->max_wu));
        json_object_object_add(x, "energy_error", jd(e->energy_err));
        json_object_object_add(x, "position_error", jd(e->pos_err));
        json_object_array_add(a, x);
    }
    json_object_object_add(o, "formulations", a);
    const char* s = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
    fputs(s ? s : "{}", fp);
    fputc('\n', fp);
    json_object_put(o);
    return finish_file(fp);
}

/* ------------------------------------------------------------ tolerances -- */

void pd_study_wp_free(pd_study_wp* wp)
{
    free(wp->name);
    free(wp->success);
    free(wp->steps);
    free(wp->time_s);
    free(wp->pos_err);
    memset(wp, 0, sizeof *wp);
}

static int cmp_double(const void* a, const void* b)
{
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

int pd_study_tolerances(pd_scenario* sc, const double* rtol, int ntol, int repeats,
                        const volatile sig_atomic_t* cancel, pd_study_wp* wp, char* err, size_t errlen)
{
    memset(wp, 0, sizeof *wp);
    if (ntol < 1 || ntol > PD_STUDY_MAX_TOLS || repeats < 1) return PD_ERR_INPUT;
    saved sv;
    save(sc, &sv);
    int rc = budget(sc, &sv, err, errlen);
    if (rc < 0) return rc;
    pd_pipeline_result ref, res;
    rc = reference(sc, cancel, &ref, wp->reference, sizeof wp->reference, err, errlen);
    if (rc < 0) goto done;
    rc = PD_ERR_NOMEM;
    size_t n = (size_t)NENTRY * (size_t)ntol;
    wp->nentry = NENTRY;
    wp->ntol = ntol;
    wp->repeats = repeats;
    memcpy(wp->rtol, rtol, sizeof(double) * (size_t)ntol);
    wp->name = calloc(NENTRY, sizeof *wp->name);
    wp->success = calloc(n, sizeof *wp->success);
    wp->steps = calloc(n, sizeof *wp->steps);
    wp->time_s = calloc(n, sizeof *wp->time_s);
    wp->pos_err = calloc(n, sizeof *wp->pos_err);
    double* tm = calloc((size_t)repeats, sizeof *tm);
    if (!wp->name || !wp->success || !wp->steps || !wp->time_s || !wp->pos_err || !tm) {
        free(tm);
        goto done;
    }
    for (int i = 0; i < NENTRY; i++) {
        entry_name(i, wp->name[i], sizeof wp->name[i]);
        for (int k = 0; k < ntol; k++) {
            char tol[40];
            snprintf(tol, sizeof tol, "%.17g", rtol[k]);
            size_t at = (size_t)i * (size_t)ntol + (size_t)k;
            int nrep = 0;
            for (int r = 0; r < repeats; r++) {
                char e_err[1024] = "";
                int x = run_one(sc, entries[i].form, entries[i].method, tol, tol, cancel, &res, e_err, sizeof e_err);
                if (x == PD_ERR_INTERRUPTED || x == PD_ERR_NOMEM || x == PD_ERR_INPUT) {
                    snprintf(err, errlen, "%s at rtol %s: %s", wp->name[i], tol, e_err);
                    pd_pipeline_result_free(&res);
                    free(tm);
                    rc = x;
                    goto done;
                }
                tm[nrep++] = res.timing[PD_T_INTEGRATION];
                if (r == 0) {
                    wp->success[at] = res.run.success;
                    wp->steps[at] = res.run.stats.steps;
                    double e = 0;
                    for (int row = 0; row < res.traj.nrow && row < ref.traj.nrow; row++)
                        e = fmax(e, max_pos_diff_row(&res.traj, &ref.traj, row, res.model.nq));
                    wp->pos_err[at] = e;
                }
                int failed = !res.run.success;
                pd_pipeline_result_free(&res);
                // A failure, or a run of seconds, is not worth timing again.
                if (failed || tm[nrep - 1] > 1.0) break;
            }
            qsort(tm, (size_t)nrep, sizeof *tm, cmp_double);
            wp->time_s[at] = tm[nrep / 2];
        }
    }
    free(tm);
    rc = 0;
done:
    pd_pipeline_result_free(&ref);
    restore(sc, &sv);
    return rc;
}

int pd_study_wp_write_csv(const pd_study_wp* wp, FILE* fp)
{
    fprintf(fp, "formulation,rtol,success,steps,position_error,time_ms\n");
    for (int i = 0; i < wp->nentry; i++)
        for (int k = 0; k < wp->ntol; k++) {
            size_t at = (size_t)i * (size_t)wp->ntol + (size_t)k;
            fprintf(fp, "%s,%.3g,%d,%ld,%.6g,%.4f\n", wp->name[i], wp->rtol[k], wp->success[at], wp->steps[at],
                    wp->pos_err[at], 1e3 * wp->time_s[at]);
        }
    return finish_file(fp);
}
