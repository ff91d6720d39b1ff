#include "pipeline/pipeline.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <unistd.h>
#include <string.h>
#include <time.h>

#include "io/afile.h"
#include "pipeline/animate.h"
#include "figures/figures.h"
#include "analysis/analysis.h"
#include "pd_config.h"
#include "pipeline/environment.h"
#include "pipeline/outdir.h"
#include "data/npz.h"
#include "pd_error.h"
#include "pipeline/preflight.h"
#include "figures/report_page.h"
#include "figures/figure_tangent.h"
#include "plot/text.h"

void pd_pipeline_default_settings(pd_pipeline_settings* s)
{
    memset(s, 0, sizeof *s);
    s->data = 1;
    s->figures = 1;
    s->animation = 1;
    s->jobs = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cancelled(const pd_pipeline_settings* ps)
{
    return ps->cancel && *ps->cancel;
}

/* Collects the run's outputs: samples go to the trajectory, frame times to
 * the frame states. */
typedef struct sink {
    const pd_model* m;
    pd_traj*        traj;
    double*         frame_q;     // (nframe * nq)
    int             nframe_got;
    const pd_run_data* rd;       // the run's dissipated work at the output being delivered
    int             spec_stream; // stream index of the spectrum's samples, -1 = none
    double*         spec_theta;  // rad, unwrapped, (nspec x nlink)
    int             nspec_got;
    pd_sens_table*  sens;        // sensitivities at the samples (NULL if none)
} sink;

static void on_sens(void* user, int k, double t, const double* s)
{
    (void)k;
    sink* sk = user;
    pd_sens_table_append(sk->sens, sk->m, t, s);
}

static void on_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    sink* s = user;
    if (stream == 0) {
        pd_traj_append_w(s->traj, s->m, t, y, yp, s->rd->dissipated);
    } else if (stream == s->spec_stream) {
        // Each link's absolute angle, continued across +-pi from the sample
        // before (64 samples a second: a link would need 32 turns a second
        // to alias).
        const int N = s->m->nlink;
        double* row = s->spec_theta + (size_t)k * (size_t)N;
        for (int i = 0; i < N; i++) {
            double a = atan2(y[s->m->iq + 2 * i], -y[s->m->iq + 2 * i + 1]);
            if (k > 0) {
                double prev = row[i - N];
                a += 2 * M_PI * round((prev - a) / (2 * M_PI));
            }
            row[i] = a;
        }
        s->nspec_got = k + 1;
    } else {
        memcpy(s->frame_q + (size_t)k * (size_t)s->m->nq, y + s->m->iq, sizeof(double) * (size_t)s->m->nq);
        s->nframe_got = k + 1;
    }
}

/* The ensemble animation's runs (issue 19): chain k = 1 .. K-1 starts with
 * link 1 turned by k * spread (its velocity turned with it, so the rate and
 * the velocity constraint stay as they were) and delivers its link vectors
 * at the frame times; each job writes only its own chain. */
typedef struct ensemble {
    const pd_model*        m;
    const pd_scenario*     sc;
    const pd_run_settings* rs;       // the run's settings, without its section
    const double*          t;        // frame times (nframe)
    int                    nframe;
    double**               q;        // (K) link vectors per chain (nframe * nq); q[0] the run's
    int*                   got;      // frames each chain delivered (K)
    int*                   rc;       // each chain's pd_start/pd_run code (K)
} ensemble;

typedef struct ens_sink { const pd_model* m; double* q; int* got; } ens_sink;

static void on_ens_output(void* user, int stream, int k, double t, const double* y, const double* yp)
{
    (void)stream; (void)t; (void)yp;
    ens_sink* s = user;
    memcpy(s->q + (size_t)k * (size_t)s->m->nq, y + s->m->iq, sizeof(double) * (size_t)s->m->nq);
    *s->got = k + 1;
}

/* Chain c's start: each [animation] ensemble_spread key moved by c times
 * its value — theta_i by turning link i's vector and its rate together
 * (the link's angular rate unchanged), omega_i by adding the rate times
 * the link vector turned a quarter; both keep the constraints.  pos, vel
 * (nq) hold the run's start and are changed in place. */
static void perturb_start(const pd_scenario_animation* an, long c, double* pos, double* vel)
{
    for (int k = 0; k < an->nspread; k++) {
        const pd_section_term* t = &an->spread[k];
        double* p = pos + 2 * t->link;
        double* v = vel + 2 * t->link;
        double d = (double)c * t->value;
        if (t->var == PD_VAR_THETA) {
            double ca = cos(d), sa = sin(d), x = p[0], y = p[1], xd = v[0], yd = v[1];
            p[0] = ca * x - sa * y;
            p[1] = sa * x + ca * y;
            v[0] = ca * xd - sa * yd;
            v[1] = sa * xd + ca * yd;
        } else {
            v[0] -= d * p[1];
            v[1] += d * p[0];
        }
    }
}

static void ensemble_job(void* user, long i)
{
    const ensemble* e = user;
    const pd_model* m = e->m;
    long c = i + 1;
    double* pos = malloc(sizeof(double) * (size_t)m->nq);
    double* vel = malloc(sizeof(double) * (size_t)m->nq);
    double* y0 = malloc(sizeof(double) * (size_t)m->ny);
    double* yp0 = malloc(sizeof(double) * (size_t)m->ny);
    e->rc[c] = PD_ERR_NOMEM;
    if (pos && vel && y0 && yp0) {
        memcpy(pos, e->sc->initial.pos, sizeof(double) * (size_t)m->nq);
        memcpy(vel, e->sc->initial.vel, sizeof(double) * (size_t)m->nq);
        perturb_start(&e->sc->animation, c, pos, vel);
        pd_start_report sr;
        char err[256];
        e->rc[c] = pd_start(m, pos, vel, y0, yp0, &sr, err, sizeof err);
        if (e->rc[c] == 0) {
            pd_run_stream st = { e->t, e->nframe };
            ens_sink sk = { m, e->q[c], &e->got[c] };
            pd_run_data rd;
            e->rc[c] = pd_run(m, e->rs, y0, yp0, 1, &st, on_ens_output, &sk, &rd);
            pd_run_data_free(&rd);
        }
    }
    free(pos);
    free(vel);
    free(y0);
    free(yp0);
}

/* The K - 1 further chains' frames (K = [animation] ensemble) into e->q,
 * on the caller's pool; a chain that stopped early holds its last state
 * (none at all: its start).  0, PD_ERR_NOMEM or PD_ERR_INTERRUPTED. */
static int ensemble_runs(ensemble* e, const pd_pipeline_settings* ps, int K, FILE* errlog)
{
    int r = ps->parallel ? ps->parallel(ps->jobs, K - 1, ensemble_job, e) : 0;
    if (!ps->parallel)
        for (long i = 0; i < K - 1; i++) ensemble_job(e, i);
    if (r < 0) return r;
    if (cancelled(ps)) return PD_ERR_INTERRUPTED;
    const int nq = e->m->nq;
    int short_runs = 0;
    for (int c = 1; c < K; c++) {
        if (e->rc[c] == PD_ERR_NOMEM) return PD_ERR_NOMEM;
        if (e->rc[c] == PD_ERR_INTERRUPTED) return PD_ERR_INTERRUPTED;
        int g = e->got[c];
        if (g < e->nframe) short_runs++;
        if (g == 0) {  // not even its start: the perturbed start itself
            double* vel = malloc(sizeof(double) * (size_t)nq);
            if (!vel) return PD_ERR_NOMEM;
            memcpy(e->q[c], e->sc->initial.pos, sizeof(double) * (size_t)nq);
            memcpy(vel, e->sc->initial.vel, sizeof(double) * (size_t)nq);
            perturb_start(&e->sc->animation, c, e->q[c], vel);
            free(vel);
            g = 1;
        }
        for (int k = g; k < e->nframe; k++)
            memcpy(e->q[c] + (size_t)k * (size_t)nq, e->q[c] + (size_t)(g - 1) * (size_t)nq, sizeof(double) * (size_t)nq);
    }
    if (short_runs && errlog)
        fprintf(errlog, "pendulum: animation: %d of the ensemble's %d chains stopped early and are held"
                " where they stopped\n", short_runs, K);
    return 0;
}

/* Writes <dir>/<name> through a temporary file; fn produces the content. */
static int write_output(const char* dir, const char* name, int (*fn)(const void*, FILE*),
                        const void* arg, char* err, size_t errlen)
{
    char path[4096];
    pdr_afile f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int r = pdr_afile_open(&f, path);
    if (r == 0) {
        errno = 0;
        if ((r = fn(arg, f.fp)) < 0) {
            pdr_afile_abort(&f);
        } else {
            r = pdr_afile_commit(&f);
        }
    }
    if (r < 0) {
        snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(-r));
        pd_outdir_unstage(err);
    }
    return r;
}

static int csv_writer(const void* tr, FILE* fp) { return pd_traj_write_csv(tr, fp); }
/* trajectory.npz: the trajectory's columns, then the sensitivities' (their
 * t is the trajectory's). */
typedef struct npz_arg {
    const pd_traj*       tr;
    const pd_sens_table* sens;
} npz_arg;
static int npz_writer(const void* arg, FILE* fp)
{
    const npz_arg* a = arg;
    const pd_traj* tr = a->tr;
    int ns = a->sens->ncol > 1 ? a->sens->ncol - 1 : 0, n = tr->ncol + ns;
    const char** name = malloc(sizeof(char*) * (size_t)n);
    const double** col = malloc(sizeof(double*) * (size_t)n);
    int r = -ENOMEM;
    if (name && col) {
        for (int c = 0; c < tr->ncol; c++) name[c] = tr->name[c], col[c] = tr->col[c];
        for (int c = 0; c < ns; c++) name[tr->ncol + c] = a->sens->name[1 + c], col[tr->ncol + c] = a->sens->col[1 + c];
        r = pd_npz_write(fp, n, name, col, tr->nrow);
    }
    free(name);
    free(col);
    return r;
}
static int sens_writer(const void* st, FILE* fp) { return pd_sens_table_write_csv(st, fp); }
static int summary_writer(const void* in, FILE* fp) { return pd_summary_write(in, fp); }
static int section_writer(const void* in, FILE* fp) { return pd_section_write_csv(in, fp); }

/* switches.csv: one row per torque switch found by root finding, in time
 * order: joint (1-based), time (s), direction (the sign of h_z after it). */
static int switches_writer(const void* arg, FILE* fp)
{
    const pd_run_data* rd = arg;
    fputs("joint,time,direction\n", fp);
    for (int k = 0; k < rd->nevent; k++) {
        const pd_run_event* e = &rd->event[k];
        if (e->kind == PD_EVENT_TORQUE_SWITCH) fprintf(fp, "%d,%.17g,%d\n", e->joint + 1, e->t, e->dir > 0 ? 1 : -1);
    }
    return ferror(fp) || fflush(fp) != 0 ? (errno ? -errno : -EIO) : 0;
}

/* failed: the figures' or the animation's message when that stage failed
 * (the run then is no success, whatever the solver did), else NULL. */
static void print_summary(FILE* log, const pd_pipeline_result* res, const char* dir, int wrote,
                          const char* failed)
{
    const pd_run_data* rd = &res->run;
    const pd_digest* d = &res->digest;
    const double* timing = res->timing;
    if (failed && rd->success)
        fprintf(log, "pendulum: FAILED (%s; the integration %s)\n", failed, rd->message);
    else
        fprintf(log, "pendulum: %s (%s)\n", rd->success ? "success" : "FAILED", rd->message);
    fprintf(log, "  steps %ld  (residual evals %ld, jacobian evals %ld, error test failures %ld)\n",
            rd->stats.steps, rd->stats.residual_evals, rd->stats.jacobian_evals,
            rd->stats.error_test_failures);
    fprintf(log, "  max |constraint|");
    for (int i = 0; i < d->nc; i++) fprintf(log, " %.3g", d->max_abs_constraint[i]);
    fprintf(log, " m^2\n  total energy deviation %.3g J\n", d->energy_deviation);
    if (d->friction)
        fprintf(log, "  dissipated by friction %.6g J; energy balance error (max - min of E + W_diss) %.3g J\n",
                d->dissipated, d->balance_error);
    for (int j = 0; j < d->njoint; j++) fprintf(log, "  joint %d: %d torque switches\n", j + 1, d->nswitch[j]);
    for (int i = 0; i < d->nwarning; i++) fprintf(log, "  warning: %s\n", d->warning[i]);
    fprintf(log, "  wall time %.3f s (start %.4f, integration %.4f, output %.4f", timing[PD_T_TOTAL],
            timing[PD_T_START], timing[PD_T_INTEGRATION], timing[PD_T_OUTPUT]);
    if (timing[PD_T_FIGURES] >= 0) fprintf(log, ", figures %.3f", timing[PD_T_FIGURES]);
    if (timing[PD_T_ANIMATION] >= 0) fprintf(log, ", animation %.3f", timing[PD_T_ANIMATION]);
    fprintf(log, ")\n");
    if (wrote) fprintf(log, "  output in %s/\n", dir);
}

void pd_pipeline_result_free(pd_pipeline_result* res)
{
    pd_digest_free(&res->digest);
    pd_run_data_free(&res->run);
    pd_traj_free(&res->traj);
    pd_sens_table_free(&res->sens);
    pd_model_free(&res->model);
    free(res->y_end);
    memset(res, 0, sizeof *res);
}

/* After the first write no failure may say "bad input" (exit 2 means
 * nothing was written): an unwritable place or a full disk found by a
 * stage is an output error. */
static int output_code(int r)
{
    return r == PD_ERR_INPUT ? PD_ERR_OUTPUT : r;
}

/* The integration's progress line, for the caller's printer. */
typedef struct progress_line {
    const pd_pipeline_settings* ps;
    double                      t0, tf;  // s
} progress_line;

static void on_progress(void* user, double t, long steps)
{
    progress_line* p = user;
    char line[160];
    snprintf(line, sizeof line, "integrating: t = %.6g of %.6g s (%.0f %%), %ld steps", t, p->tf,
             100.0 * (t - p->t0) / (p->tf - p->t0), steps);
    p->ps->progress(p->ps->progress_user, line, 0);
}

/* The figures stage: both figures and report.pdf.  Returns the stage's code. */
static int figures_stage(const pd_scenario* sc, const pd_pipeline_settings* ps, pd_pipeline_result* res,
                         const pd_section_points* pts, const pd_spectrum* spec, const char* out,
                         char* err, size_t errlen)
{
    pd_figures_input fi = { .traj = &res->traj, .friction = sc->model.friction, .njoint = res->model.njoint,
                            .nswitch = res->digest.nswitch,
                            .switch_t = (const double* const*)res->digest.switch_t,
                            .stopped_early = res->run.success ? NULL : res->run.reason };
    pd_summary_input si = { sc, &res->start, &res->run, &res->digest, { 0 }, 0, NULL, NULL, 0, NULL, NULL,
                            -1, NULL, NULL, -1 };
    pd_report_page page;
    if (pd_report_page_build(&page, &si) < 0) {
        snprintf(err, errlen, "out of memory building the report page");
        return PD_ERR_NOMEM;
    }
    fi.nsection = page.nsection;
    fi.section = page.section;
    char msg[1024] = "";
    fi.font_file = res->font_used;
    fi.analysis = sc->figures.analysis;
    fi.surface = &sc->analysis.section;
    fi.section_points = pts;
    fi.spectrum = spec;
    int r = pd_figures_write(&fi, &sc->figures, sc->output.formats, out, msg, sizeof msg);
    pd_report_page_free(&page);
    pd_outdir_unstage(msg);
    if (r < 0) {
        snprintf(err, errlen, "figures: %s", msg);
        if (ps->errlog) fprintf(ps->errlog, "pendulum: figures: %s\n", msg);
    } else if (msg[0] && ps->errlog) {
        fprintf(ps->errlog, "pendulum: figures: %s\n", msg);  // e.g. non-finite samples left out
    }
    return r;
}

int pd_pipeline_run(const pd_scenario* sc, const pd_pipeline_settings* ps, pd_pipeline_result* res,
                    char* err, size_t errlen)
{
    int rc = PD_ERR_NOMEM;
    double t_begin = now_s();
    double *y0 = NULL, *yp0 = NULL, *ts = NULL, *tf_frames = NULL, *frame_q = NULL;
    double *ts_spec = NULL, *spec_theta = NULL;  // the spectrum's sample times and angles
    double** ens_q = NULL;                       // the ensemble's chains' frames
    int *ens_got = NULL, *ens_rc = NULL;
    pd_section_points pts;                       // Poincare crossings
    pd_spectrum spec;
    int have_spec = 0;
    memset(&pts, 0, sizeof pts);
    memset(&spec, 0, sizeof spec);
    memset(res, 0, sizeof *res);
    for (int k = 0; k < PD_NTIMING; k++) res->timing[k] = -1;
    if (errlen) err[0] = 0;
    pd_model* m = &res->model;
    pd_traj* tr = &res->traj;
    const pd_scenario_model* mo = &sc->model;
    const pd_scenario_solver* sv = &sc->solver;
    int want_anim = ps->animation && (sc->output.frames || sc->output.video);
    int want_figs = ps->figures && sc->output.formats;
    int writes = ps->data || want_figs || want_anim;
    pd_outdir od = { .lock_fd = -1 };
    const char* out = sc->output.dir;  // where the stages write: the output directory's stage

    if ((rc = pd_preflight_memory(sc, want_figs, want_anim, err, errlen)) < 0) goto fail;
    rc = PD_ERR_NOMEM;

    if (pd_model_init(m, mo->links, mo->mass, mo->length, mo->gravity, mo->friction, mo->spring) < 0) goto fail;
    y0 = malloc(sizeof(double) * (size_t)m->ny);
    yp0 = malloc(sizeof(double) * (size_t)m->ny);
    res->y_end = malloc(sizeof(double) * (size_t)m->ny);
    if (!y0 || !yp0 || !res->y_end) goto fail;
    double t0 = now_s();
    rc = pd_start(m, sc->initial.pos, sc->initial.vel, y0, yp0, &res->start, err, errlen);
    if (rc < 0) goto fail;
    res->timing[PD_T_START] = now_s() - t0;
    if (ps->log && res->start.projected)
        fprintf(ps->log, "pendulum: initial state projected onto the constraints (position offset %.3g, "
                "velocity offset %.3g)\n", res->start.pos_offset, res->start.vel_offset);
    if (want_figs || want_anim) {
        // One font for figures and frames, chosen before anything is written.
        char warn[1200];
        rc = pd_figures_font(ps->font_file, res->font_used, sizeof res->font_used, &res->font_fallback,
                             warn, sizeof warn, err, errlen);
        if (rc < 0) goto fail;
        if (warn[0] && ps->errlog) fprintf(ps->errlog, "pendulum: %s\n", warn);
    }
    if ((rc = pd_preflight_start(m, sc, y0, yp0, err, errlen)) < 0) goto fail;
    if (writes) {
        const char* planned[16];
        int np = 0;
        if (ps->data) {
            if (sc->output.data_files & PD_DATA_CSV) planned[np++] = "trajectory.csv";
            if (sc->output.data_files & PD_DATA_NPZ) planned[np++] = "trajectory.npz";
            if (sc->tangent.nsens > 0) planned[np++] = "sensitivity.csv";
            planned[np++] = "switches.csv";
            planned[np++] = "summary.json";
            if (sc->figures.analysis & PD_AFIG_POINCARE) planned[np++] = "poincare.csv";
        }
        if (want_figs) planned[np++] = "figures/", planned[np++] = "report.pdf";
        if (want_anim && sc->output.frames) planned[np++] = "frames/";
        if (want_anim && sc->output.video) {
            unsigned af = sc->animation.formats ? sc->animation.formats : PD_ANIM_MP4;
            if (af & PD_ANIM_MP4) planned[np++] = "animation.mp4";
            if (af & PD_ANIM_WEBM) planned[np++] = "animation.webm";
            if (af & PD_ANIM_GIF) planned[np++] = "animation.gif";
            if (af & PD_ANIM_APNG) planned[np++] = "animation.apng";
        }
        planned[np] = NULL;
        if ((rc = pd_outdir_open(&od, sc->output.dir, planned, err, errlen)) < 0) goto fail;
        out = od.stage;
    }

    // Output times: the samples, and the animation's frame times, both from
    // the one integration.
    rc = PD_ERR_NOMEM;
    ts = malloc(sizeof(double) * (size_t)sv->samples);
    if (!ts || pd_traj_init(tr, m->nlink, sv->samples) < 0) goto fail;
    for (int k = 0; k < sv->samples; k++) ts[k] = sv->t0 + (sv->tf - sv->t0) * k / (sv->samples - 1);
    ts[sv->samples - 1] = sv->tf;
    pd_run_stream streams[3] = { { ts, sv->samples }, { NULL, 0 }, { NULL, 0 } };
    int nstream = 1;
    if (want_anim) {
        int nframe = 0;
        const pd_scenario_animation* an = &sc->animation;
        if ((rc = pd_frame_times_speed(an->t_start, an->t_end, an->fps, an->speed, &tf_frames, &nframe)) < 0) {
            if (rc == PD_ERR_INPUT)
                snprintf(err, errlen, "frame times: t_start = %.17g, t_end = %.17g at fps = %d, speed = %g"
                         " give no usable frames (at most %d)", an->t_start, an->t_end, an->fps, an->speed,
                         PD_MAX_FRAMES);
            goto fail;
        }
        rc = PD_ERR_NOMEM;
        frame_q = malloc(sizeof(double) * (size_t)nframe * (size_t)m->nq);
        if (!frame_q) goto fail;
        streams[1] = (pd_run_stream){ tf_frames, nframe };
        nstream = 2;
    }
    // The dynamics figures' inputs (issue 19): the spectrum's uniform
    // samples as one more stream, the section's crossings by root finding.
    unsigned afig = want_figs || ps->data ? sc->figures.analysis : 0;
    int nspec = 0;
    if (afig & PD_AFIG_SPECTRUM) {
        rc = PD_ERR_NOMEM;
        nspec = pd_spectrum_nsamples(sv->t0, sv->tf);
        ts_spec = malloc(sizeof(double) * (size_t)nspec);
        spec_theta = malloc(sizeof(double) * (size_t)nspec * (size_t)m->nlink);
        if (!ts_spec || !spec_theta) goto fail;
        for (int k = 0; k < nspec; k++) ts_spec[k] = sv->t0 + (sv->tf - sv->t0) * k / (nspec - 1);
        ts_spec[nspec - 1] = sv->tf;
        streams[nstream] = (pd_run_stream){ ts_spec, nspec };
        nstream++;
    }
    sink sk = { m, tr, frame_q, 0, &res->run, afig & PD_AFIG_SPECTRUM ? nstream - 1 : -1, spec_theta, 0, NULL };
    if (sc->tangent.nsens > 0) {
        if (pd_sens_table_init(&res->sens, m, sc->tangent.nsens, sc->tangent.sens, sv->samples) < 0) goto fail;
        sk.sens = &res->sens;
    }
    pd_run_settings rs;
    pd_run_default_settings(&rs);
    rs.t0 = sv->t0;
    rs.tf = sv->tf;
    rs.rtol = sv->rtol;
    rs.atol = sv->atol;
    rs.max_steps = sv->max_steps;
    rs.formulation = sv->formulation;
    rs.method = sv->method;
    rs.cancel = ps->cancel;
    rs.flips = ps->flips;
    rs.stop_at_flip = ps->stop_at_flip;
    rs.max_total_steps = sv->max_total_steps;
    rs.nsens = sc->tangent.nsens;
    rs.sens = sc->tangent.sens;
    rs.sens_out = on_sens;
    rs.sens_user = &sk;
    rs.lyapunov = sc->tangent.lyapunov;
    pd_section_ctx sctx = { m, &sc->analysis.section, &pts };
    if (afig & PD_AFIG_POINCARE) {
        if ((rc = pd_section_points_init(&pts, m->nlink)) < 0) goto fail;
        rs.section_g = pd_section_g;
        rs.section_hit = pd_section_hit;
        rs.section_user = &sctx;
    }
    progress_line pl = { ps, sv->t0, sv->tf };
    if (ps->progress) {
        rs.progress = on_progress;
        rs.progress_user = &pl;
    }
    t0 = now_s();
    int run_rc = pd_run(m, &rs, y0, yp0, nstream, streams, on_output, &sk, &res->run);
    res->timing[PD_T_INTEGRATION] = now_s() - t0;
    if (ps->progress) ps->progress(ps->progress_user, NULL, 1);
    if (run_rc == PD_ERR_INPUT || (run_rc == PD_ERR_NOMEM && res->run.message[0]))
        snprintf(err, errlen, "%s", res->run.message);
    if (run_rc == PD_ERR_NOMEM || run_rc == PD_ERR_INPUT) { rc = run_rc; goto fail; }
    if (pts.nomem) { rc = PD_ERR_NOMEM; goto fail; }
    if ((afig & PD_AFIG_POINCARE) && pts.n == 0 && run_rc == 0) {
        // Found only now, but before anything is written: bad input.
        snprintf(err, errlen, "%s: [analysis] section = '%.200s': the run never crosses the surface (with its"
                 " conditions) on [t0, tf] = [%.17g, %.17g]%s; nothing written", sc->source,
                 sc->analysis.section_text, sv->t0, sv->tf,
                 pts.rejected ? " (it reaches the surface, but the conditions turn every crossing down)" : "");
        rc = PD_ERR_INPUT;
        goto fail;
    }
    if ((afig & PD_AFIG_SPECTRUM) && sk.nspec_got >= 16) {
        double dt = (sv->tf - sv->t0) / (nspec - 1);
        if ((rc = pd_spectrum_compute(&spec, m->nlink, sk.nspec_got, dt, spec_theta)) < 0) goto fail;
        have_spec = 1;
    }
    if (ps->errlog) {
        if (run_rc == PD_ERR_SOLVER) fprintf(ps->errlog, "pendulum: solver failure: %s\n", res->run.message);
        if (run_rc == PD_ERR_INTERRUPTED) fprintf(ps->errlog, "pendulum: %s\n", res->run.message);
    }
    if (tr->nrow > 0) {
        // The last sample's state, for callers that tabulate final values.
        res->t_end = tr->col[tr->c_t][tr->nrow - 1];
        for (int i = 0; i < m->nq; i++) res->y_end[m->iq + i] = tr->col[tr->c_q + i][tr->nrow - 1];
        for (int i = 0; i < m->nq; i++) res->y_end[m->iu + i] = tr->col[tr->c_u + i][tr->nrow - 1];
        for (int i = 0; i < m->nc; i++) res->y_end[m->ilam + i] = tr->col[tr->c_lam + i][tr->nrow - 1];
        for (int i = 0; i < m->nc; i++) res->y_end[m->inu + i] = tr->col[tr->c_nu + i][tr->nrow - 1];
    } else {
        free(res->y_end);
        res->y_end = NULL;
    }

    t0 = now_s();
    rc = pd_digest_make(&res->digest, m, tr, &res->run);
    if (rc < 0) goto fail;
    if (ps->data) {
        if (sc->output.data_files & PD_DATA_CSV) {
            rc = write_output(out, "trajectory.csv", csv_writer, tr, err, errlen);
            if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        }
        if (sc->output.data_files & PD_DATA_NPZ) {
            npz_arg na = { tr, &res->sens };
            rc = write_output(out, "trajectory.npz", npz_writer, &na, err, errlen);
            if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        }
        if (sc->tangent.nsens > 0) {
            rc = write_output(out, "sensitivity.csv", sens_writer, &res->sens, err, errlen);
            if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        }
        rc = write_output(out, "switches.csv", switches_writer, &res->run, err, errlen);
        if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        if (afig & PD_AFIG_POINCARE) {
            rc = write_output(out, "poincare.csv", section_writer, &pts, err, errlen);
            if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        }
        res->timing[PD_T_OUTPUT] = now_s() - t0;
    }
    int stage_rc = 0;
    int stopped = run_rc == PD_ERR_INTERRUPTED || cancelled(ps);
    pd_anim_stats as;   // its GL context goes into the environment
    memset(&as, 0, sizeof as);
    if (want_figs && !stopped) {
        t0 = now_s();
        stage_rc = output_code(figures_stage(sc, ps, res, afig & PD_AFIG_POINCARE ? &pts : NULL,
                                             have_spec ? &spec : NULL, out, err, errlen));
        if (stage_rc == 0 && (sc->tangent.nsens > 0 || sc->tangent.lyapunov)) {
            char msg[1024] = "";
            pd_tangent_figures_input ti = { &res->sens, &res->run, sc->tangent.lyapunov, res->font_used };
            stage_rc = output_code(pd_tangent_figures_write(&ti, &sc->figures, sc->output.formats, out, msg, sizeof msg));
            pd_outdir_unstage(msg);
            if (stage_rc < 0) {
                snprintf(err, errlen, "figures: %s", msg);
                if (ps->errlog) fprintf(ps->errlog, "pendulum: figures: %s\n", msg);
            }
        }
        res->timing[PD_T_FIGURES] = now_s() - t0;
    }
    if (want_anim && sk.nframe_got > 0 && !stopped && !cancelled(ps)) {
        pd_anim_input ai = { .nlink = m->nlink, .length = m->length, .nframe = sk.nframe_got, .t = tf_frames,
                             .q = frame_q, .mass = m->mass, .cancel = ps->cancel, .font_file = res->font_used,
                             .progress = ps->progress, .progress_user = ps->progress_user };
        char msg[1024] = "";
        t0 = now_s();
        int K = sc->animation.ensemble;
        int r = pd_preflight_address_space(sc, msg, sizeof msg);
        if (r == 0 && K > 1) {
            // Every chain from its own run's interpolant at the frame times.
            rc = PD_ERR_NOMEM;
            ens_q = calloc((size_t)K, sizeof(double*));
            ens_got = calloc((size_t)K, sizeof(int));
            ens_rc = calloc((size_t)K, sizeof(int));
            if (!ens_q || !ens_got || !ens_rc) goto fail;
            ens_q[0] = frame_q;
            for (int c = 1; c < K; c++)
                if (!(ens_q[c] = malloc(sizeof(double) * (size_t)sk.nframe_got * (size_t)m->nq))) goto fail;
            pd_run_settings ers = rs;
            ers.section_g = NULL;
            ers.section_hit = NULL;
            ers.progress = NULL;
            ers.flips = ers.stop_at_flip = 0;
            ers.tf = tf_frames[sk.nframe_got - 1];
            if (ers.tf <= ers.t0) ers.tf = sv->tf;
            ensemble e = { m, sc, &ers, tf_frames, sk.nframe_got, ens_q, ens_got, ens_rc };
            r = ensemble_runs(&e, ps, K, ps->errlog);
            if (r == PD_ERR_NOMEM) { rc = r; goto fail; }
            ai.nchain = K;
            ai.chain_q = (const double* const*)ens_q;
            ai.spread = sc->animation.ensemble_spread;
            ai.spread_text = pd_scenario_value(sc, "animation", "ensemble_spread");
            if (r < 0) snprintf(msg, sizeof msg, "interrupted during the ensemble's runs");
        }
        if (r == 0) r = output_code(pd_animate(&ai, &sc->animation, sc->output.frames, sc->output.video, out, !ps->progress,
                                       &as, msg, sizeof msg));
        res->timing[PD_T_ANIMATION] = now_s() - t0;
        pd_outdir_unstage(msg);
        if (r < 0) {
            if (ps->errlog) fprintf(ps->errlog, "pendulum: animation: %s\n", msg);
            if (!stage_rc || r == PD_ERR_INTERRUPTED) {
                stage_rc = r;
                snprintf(err, errlen, "animation: %s", msg);
            }
        } else if (as.note[0] && ps->log) {
            fprintf(ps->log, "pendulum: animation: %s\n", as.note);
        }
    }
    res->timing[PD_T_TOTAL] = now_s() - t_begin;
    if (ps->data) {
        pd_summary_input si = { sc, &res->start, &res->run, &res->digest, { 0 }, cancelled(ps),
                                NULL, NULL, 0, NULL, NULL, have_spec ? spec.npeak : -1, spec.peak_hz,
                                spec.peak_rel, afig & PD_AFIG_POINCARE ? pts.n : -1 };
        memcpy(si.timing, res->timing, sizeof si.timing);
        if (res->font_fallback) {
            si.font_requested = ps->font_file;
            si.font_used = res->font_used;
        }
        // The stack that made these numbers and pixels, in summary.json and the manifest.
        const char* ek[PDR_ENV_MAX];
        const char* ev[PDR_ENV_MAX];
        char note[PDR_ENV_MAX][PDR_ENV_KEY + PDR_ENV_VALUE + 8];
        const char* notes[PDR_ENV_MAX];
        pd_environment(&res->env, want_figs || want_anim ? res->font_used : NULL, as.gl_backend,
                       as.gl_renderer, as.gl_version);
        for (int i = 0; i < res->env.n; i++) {
            ek[i] = res->env.key[i];
            ev[i] = res->env.value[i];
            snprintf(note[i], sizeof note[i], "env %s = %s", ek[i], ev[i]);
            notes[i] = note[i];
        }
        si.nenv = res->env.n;
        si.env_key = ek;
        si.env_value = ev;
        rc = write_output(out, "summary.json", summary_writer, &si, err, errlen);
        if (rc < 0) { rc = PD_ERR_OUTPUT; goto fail; }
        if (od.stage && (rc = pd_outdir_set_notes(&od, notes, res->env.n)) < 0) goto fail;
    }
    if (od.stage && (rc = pd_outdir_commit(&od, err, errlen)) < 0) goto fail;
    if (ps->log) print_summary(ps->log, res, sc->output.dir, writes, stage_rc < 0 ? err : NULL);
    rc = run_rc ? run_rc : cancelled(ps) ? PD_ERR_INTERRUPTED : stage_rc;
    if (rc == PD_ERR_INTERRUPTED && ps->errlog) fprintf(ps->errlog, "pendulum: interrupted; complete files kept\n");
    if (rc == PD_ERR_SOLVER || rc == PD_ERR_INTERRUPTED) snprintf(err, errlen, "%s", res->run.message);
    goto done;
fail:
    // What is complete stays, as after a solver stop; bad input wrote nothing.
    if (od.stage && rc != PD_ERR_INPUT) {
        char cerr[512] = "";
        if (pd_outdir_commit(&od, cerr, sizeof cerr) < 0 && ps->errlog) fprintf(ps->errlog, "pendulum: %s\n", cerr);
    }
    if (rc == PD_ERR_NOMEM && errlen && !err[0]) snprintf(err, errlen, "out of memory");
    // Stage failures were logged where they happened; this is for the rest.
    if (ps->errlog && errlen && err[0]) fprintf(ps->errlog, "pendulum: %s\n", err);
done:
    pd_outdir_close(&od);
    if (!ps->keep_traj) pd_traj_free(tr);
    free(y0);
    free(yp0);
    free(ts);
    free(tf_frames);
    free(frame_q);
    free(ts_spec);
    free(spec_theta);
    if (ens_q)
        for (int c = 1; c < sc->animation.ensemble; c++) free(ens_q[c]);
    free(ens_q);
    free(ens_got);
    free(ens_rc);
    pd_section_points_free(&pts);
    pd_spectrum_free(&spec);
    res->rc = rc;
    return rc;
}
