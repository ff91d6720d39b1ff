#include "data/summary.h"

#include <errno.h>
#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "data/build_id.h"
#include "pd_config.h"
#include "pd_error.h"

void pd_digest_free(pd_digest* d)
{
    for (int j = 0; j < d->njoint; j++) free(d->switch_t ? d->switch_t[j] : NULL);
    for (int i = 0; i < d->nwarning; i++) free(d->warning[i]);
    free(d->max_abs_constraint);
    free(d->nswitch);
    free(d->switch_t);
    free(d->warning);
    memset(d, 0, sizeof(*d));
}

int pd_digest_make(pd_digest* d, const pd_model* m, const pd_traj* tr, const pd_run_data* rd)
{
    memset(d, 0, sizeof(*d));
    d->nc = m->nc;
    d->njoint = m->njoint;
    d->max_abs_constraint = calloc((size_t)m->nc, sizeof(double));
    d->nswitch = calloc((size_t)(m->njoint + 1), sizeof(int));
    d->switch_t = calloc((size_t)(m->njoint + 1), sizeof(double*));
    d->warning = calloc((size_t)(rd->nevent + 1), sizeof(char*));
    if (!d->max_abs_constraint || !d->nswitch || !d->switch_t || !d->warning) goto fail;
    for (int i = 0; i < m->nc; i++)
        for (int r = 0; r < tr->nrow; r++)
            d->max_abs_constraint[i] = fmax(d->max_abs_constraint[i], fabs(tr->col[tr->c_constraint + i][r]));
    double emin = INFINITY, emax = -INFINITY;
    for (int r = 0; r < tr->nrow; r++) {
        double e = tr->col[tr->c_energy + 3][r];
        emin = fmin(emin, e);
        emax = fmax(emax, e);
    }
    // A run that stopped between samples (at a flip, or where IDA gave up)
    // is measured up to where it stopped: its end state counts too, else a
    // run stopped at its first flip would read "no deviation" from one sample.
    int nmeas = tr->nrow;
    if (rd->y_end && (tr->nrow == 0 || rd->t > tr->col[tr->c_t][tr->nrow - 1])) {
        pd_traj end;
        double* zero = calloc((size_t)m->ny, sizeof(double));
        if (!zero || pd_traj_init(&end, m->nlink, 1) < 0) {
            free(zero);
            goto fail;
        }
        if (pd_traj_append(&end, m, rd->t, rd->y_end, zero) == 0) {
            for (int i = 0; i < m->nc; i++)
                d->max_abs_constraint[i] = fmax(d->max_abs_constraint[i], fabs(end.col[end.c_constraint + i][0]));
            double e = end.col[end.c_energy + 3][0];
            emin = fmin(emin, e);
            emax = fmax(emax, e);
            nmeas++;
        }
        pd_traj_free(&end);
        free(zero);
    }
    // One state measured is no deviation measured: unknown (NaN), not 0.
    d->energy_deviation = nmeas >= 2 ? emax - emin : NAN;
    for (int i = 0; nmeas == 0 && i < m->nc; i++) d->max_abs_constraint[i] = NAN;
    // Friction should remove energy: what stays constant is E + W_diss.
    d->friction = m->friction > 0;
    double bmin = INFINITY, bmax = -INFINITY;
    for (int r = 0; r < tr->nrow; r++) {
        double b = tr->col[tr->c_energy + 3][r] + tr->col[tr->c_dissipated][r];
        bmin = fmin(bmin, b);
        bmax = fmax(bmax, b);
    }
    d->dissipated = tr->nrow ? tr->col[tr->c_dissipated][tr->nrow - 1] : 0.0;
    d->balance_error = tr->nrow && bmin <= bmax ? bmax - bmin : NAN;
    for (int j = 0; j < m->njoint; j++) {
        d->switch_t[j] = malloc(sizeof(double) * (size_t)(rd->nevent + 1));
        if (!d->switch_t[j]) goto fail;
    }
    for (int k = 0; k < rd->nevent; k++) {
        const pd_run_event* e = &rd->event[k];
        if (e->kind == PD_EVENT_TORQUE_SWITCH) {
            d->switch_t[e->joint][d->nswitch[e->joint]++] = e->t;
        } else if (e->dir < 0) {  // r_j . r_{j+1} turning negative: angle past 90 degrees
            char buf[512];
            int j = e->joint + 1;
            // What happened, then one explanation shared by all such
            // warnings (the report page prints it once).
            snprintf(buf, sizeof buf,
                     "t = %.6f s: joint %d (links %d and %d) passed a relative angle of 90 degrees."
                     " The spring torque between two links, k*asin(h/(l_a*l_b)) with h the cross"
                     " product of their vectors, is k times their relative angle only up to 90"
                     " degrees: beyond, asin takes 90+a degrees for 90-a, so the torque shrinks"
                     " instead of growing, unlike a linear torsion spring",
                     e->t, j, j, j + 1);
            if (!(d->warning[d->nwarning] = strdup(buf))) goto fail;
            d->nwarning++;
        }
    }
    return 0;
fail:
    pd_digest_free(d);
    return PD_ERR_NOMEM;
}

/* A number, or null for one not measured (JSON has no NaN). */
static json_object* jnum_or_null(double v) { return isfinite(v) ? json_object_new_double(v) : NULL; }

static json_object* darray(const double* v, int n)
{
    json_object* a = json_object_new_array();
    for (int i = 0; i < n; i++) json_object_array_add(a, jnum_or_null(v[i]));
    return a;
}

int pd_summary_write(const pd_summary_input* in, FILE* fp)
{
    const pd_run_data* rd = in->run;
    const pd_digest* d = in->digest;
    json_object* o = json_object_new_object();
    json_object_object_add(o, "software", json_object_new_string("pendulum " PD_VERSION));
    json_object_object_add(o, "build", json_object_new_string(pd_build_id()));
    if (in->nenv > 0) {
        json_object* env = json_object_new_object();
        for (int i = 0; i < in->nenv; i++)
            json_object_object_add(env, in->env_key[i], json_object_new_string(in->env_value[i]));
        json_object_object_add(o, "environment", env);
    }
    json_object_object_add(o, "success", json_object_new_boolean(rd->success));
    json_object_object_add(o, "message", json_object_new_string(rd->message));
    json_object_object_add(o, "t_end", json_object_new_double(rd->t));
    json_object_object_add(o, "interrupted", json_object_new_boolean(in->interrupted || rd->interrupted));

    json_object* st = json_object_new_object();
    json_object_object_add(st, "steps", json_object_new_int64(rd->stats.steps));
    json_object_object_add(st, "residual_evals", json_object_new_int64(rd->stats.residual_evals));
    json_object_object_add(st, "jacobian_evals", json_object_new_int64(rd->stats.jacobian_evals));
    json_object_object_add(st, "linear_setups", json_object_new_int64(rd->stats.linear_setups));
    json_object_object_add(st, "error_test_failures", json_object_new_int64(rd->stats.error_test_failures));
    json_object_object_add(st, "nonlinear_iterations", json_object_new_int64(rd->stats.nonlinear_iterations));
    json_object_object_add(st, "nonlinear_convergence_failures",
                           json_object_new_int64(rd->stats.nonlinear_convergence_failures));
    json_object_object_add(o, "stats", st);

    json_object_object_add(o, "max_abs_constraint", darray(d->max_abs_constraint, d->nc));
    json_object_object_add(o, "energy_deviation", jnum_or_null(d->energy_deviation));
    json_object* eb = json_object_new_object();
    json_object_object_add(eb, "friction", json_object_new_boolean(d->friction));
    json_object_object_add(eb, "dissipated_J", json_object_new_double(d->dissipated));
    json_object_object_add(eb, "total_energy_deviation_J", jnum_or_null(d->energy_deviation));
    // E + W_diss: with friction the conserved quantity; NaN would not be JSON.
    if (isfinite(d->balance_error))
        json_object_object_add(eb, "balance_error_J", json_object_new_double(d->balance_error));
    else
        json_object_object_add(eb, "balance_error_J", NULL);
    json_object_object_add(o, "energy_balance", eb);
    json_object* sw = json_object_new_array();
    for (int j = 0; j < d->njoint; j++) json_object_array_add(sw, darray(d->switch_t[j], d->nswitch[j]));
    json_object_object_add(o, "torque_switch_times", sw);
    json_object* w = json_object_new_array();
    for (int i = 0; i < d->nwarning; i++) json_object_array_add(w, json_object_new_string(d->warning[i]));
    json_object_object_add(o, "validity_warnings", w);

    json_object* ir = json_object_new_object();
    json_object_object_add(ir, "F", json_object_new_double(in->start->res_F));
    json_object_object_add(ir, "WT_qdot", json_object_new_double(in->start->res_Wq));
    json_object_object_add(ir, "d_dt_WT_u", json_object_new_double(in->start->res_Wu_dot));
    json_object_object_add(ir, "position_offset", json_object_new_double(in->start->pos_offset));
    json_object_object_add(ir, "velocity_offset", json_object_new_double(in->start->vel_offset));
    json_object_object_add(ir, "projected", json_object_new_boolean(in->start->projected));
    json_object_object_add(o, "initial_residuals", ir);

    static const char* const tname[PD_NTIMING] = { "initial_conditions", "integration", "output",
                                                   "figures", "animation", "total" };
    json_object* tm = json_object_new_object();
    for (int k = 0; k < PD_NTIMING; k++)
        if (in->timing[k] >= 0) json_object_object_add(tm, tname[k], json_object_new_double(in->timing[k]));
    json_object_object_add(o, "timings_s", tm);

    if (in->font_requested && in->font_used) {
        json_object* ff = json_object_new_object();
        json_object_object_add(ff, "requested", json_object_new_string(in->font_requested));
        json_object_object_add(ff, "used", json_object_new_string(in->font_used));
        json_object_object_add(ff, "byte_reproducible", json_object_new_boolean(0));
        json_object_object_add(ff, "note", json_object_new_string(
            "the configured font file could not be loaded; figures and frames were drawn with"
            " fontconfig's match for DejaVu Sans, so they depend on this machine's fonts"));
        json_object_object_add(o, "font_fallback", ff);
    }
    if (in->nfrequency >= 0 || in->section_points >= 0) {
        json_object* an = json_object_new_object();
        if (in->nfrequency >= 0) {
            json_object_object_add(an, "frequencies_hz", darray(in->frequency_hz, in->nfrequency));
            json_object_object_add(an, "frequency_power_rel", darray(in->frequency_rel, in->nfrequency));
        }
        if (in->section_points >= 0)
            json_object_object_add(an, "poincare_points", json_object_new_int(in->section_points));
        json_object_object_add(o, "analysis", an);
    }
    // The tangent dynamics (issue 19): only when asked, so other runs'
    // summaries stay as they were.
    if (in->scenario->tangent.lyapunov) {
        json_object* an = NULL;
        if (!json_object_object_get_ex(o, "analysis", &an)) {
            an = json_object_new_object();
            json_object_object_add(o, "analysis", an);
        }
        json_object_object_add(an, "lyapunov_max", isfinite(rd->lyap_max) ? json_object_new_double(rd->lyap_max) : NULL);
        json_object_object_add(an, "ftle", isfinite(rd->ftle) ? json_object_new_double(rd->ftle) : NULL);
        json_object_object_add(an, "lyapunov_interval_s", json_object_new_double(rd->t - in->scenario->solver.t0));
        json_object_object_add(an, "lyapunov_renormalisations", json_object_new_int(rd->nrenorm));
        json_object_object_add(an, "lyapunov_metric", json_object_new_string(
            "Euclidean in the minimal coordinates (theta_i [rad], omega_i [rad/s]) of the constraint"
            " manifold; lyapunov_max: Benettin's renormalised tangent vector v0 = (1,...,1)/sqrt(2N);"
            " ftle: ln of the largest singular value of the state-transition matrix over [t0, t_end],"
            " divided by t_end - t0"));
    }
    // Units of everything above and of the data files' columns.
    static const char* const units[][2] = {
        { "t", "s" }, { "t_end", "s" }, { "x_i, y_i", "m (link i's end relative to the end of link i-1)" },
        { "x_id, y_id", "m/s" }, { "X_i, Y_i", "m (mass i, pivot at the origin, y up)" },
        { "theta_i", "deg (link i from the downward vertical, counter-clockwise positive, continuous)" },
        { "omega_i", "deg/s" }, { "lam_i, nu_i", "integrated multipliers (see README)" },
        { "constraint_i", "m^2" }, { "kinetic, potential, spring, total, dissipated", "J" },
        { "max_abs_constraint", "m^2" }, { "energy_deviation", "J" }, { "torque_switch_times", "s" },
        { "timings_s", "s" }, { "analysis.lyapunov_max, analysis.ftle", "1/s" },
        { "d<state>/d<param>", "state unit per parameter unit (rad, rad/s, kg, m, m/s^2, N s/m, N m/rad)" },
    };
    json_object* un = json_object_new_object();
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        json_object_object_add(un, units[i][0], json_object_new_string(units[i][1]));
    json_object_object_add(o, "units", un);

    json_object* sc = json_object_new_object();
    pd_scenario_to_json(in->scenario, sc);
    json_object_object_add(o, "scenario", sc);

    const char* txt = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
    int r = fputs(txt, fp) < 0 || fputc('\n', fp) < 0 || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
    json_object_put(o);
    return r;
}
