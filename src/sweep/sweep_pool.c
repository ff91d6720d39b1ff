/* sweep_pool — runs a list of sweep runs on worker threads.
 *
 * Workers take the next run from a shared counter, build its scenario,
 * call pd_pipeline_run() (no files unless [sweep] keep asks for them) and
 * append the run's CSV row to the journal under one lock, flushed, so a
 * killed process leaves whole rows behind (a torn last line is dropped on
 * resume).  Memory is the workers' runs, never the run count.  The cancel
 * flag is checked between runs: runs in flight finish and keep their rows.
 */
#include "sweep/sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pd_error.h"
#include "pipeline/pipeline.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A growing line buffer. */
typedef struct line {
    char*  s;
    size_t n, cap;
    int    oom;
} line;

static void put(line* l, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(line* l, const char* fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(l->s + l->n, l->cap - l->n, fmt, ap);
        va_end(ap);
        if (k < 0) {
            l->oom = 1;
            return;
        }
        if ((size_t)k < l->cap - l->n) {
            l->n += (size_t)k;
            return;
        }
        size_t cap = 2 * l->cap + (size_t)k + 64;
        char* s = realloc(l->s, cap);
        if (!s) {
            l->oom = 1;
            return;
        }
        l->s = s;
        l->cap = cap;
    }
}

static void put_num(line* l, double v)
{
    if (isfinite(v)) put(l, ",%.12g", v);
    else put(l, ",");
}

/* A CSV field: quoted when it holds a comma, quote or line break; line
 * breaks become spaces (one row per line). */
static void put_text(line* l, const char* s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        put(l, ",%s", s);
        return;
    }
    put(l, ",\"");
    for (; *s; s++) {
        if (*s == '"') put(l, "\"\"");
        else put(l, "%c", *s == '\n' || *s == '\r' ? ' ' : *s);
    }
    put(l, "\"");
}

int pd_sweep_csv_header(const pd_sweep_def* d, char** out)
{
    line l = { NULL, 0, 0, 0 };
    put(&l, "run");
    for (int k = 0; k < d->nkey; k++) put_text(&l, d->key[k].name);
    put(&l, ",success,message,t_end,steps,energy_deviation,max_abs_constraint,torque_switches,"
            "first_switch_t,first_flip_t");
    for (int i = 0; i < d->max_links; i++) put(&l, ",flip%d_t", i + 1);
    for (int i = 0; i < d->max_links; i++) put(&l, ",theta%d_end", i + 1);
    put(&l, "\n");
    if (l.oom) {
        free(l.s);
        return PD_ERR_NOMEM;
    }
    *out = l.s;
    return 0;
}

/* The row of run i from its pipeline result (rc, res) or its error. */
static int format_row(line* l, const pd_sweep_def* d, long i, int rc, const pd_pipeline_result* res,
                       const char* err)
{
    char buf[64];
    l->n = 0;
    put(l, "%ld", i);
    for (int k = 0; k < d->nkey; k++) put_text(l, pd_sweep_value_text(d, i, k, buf, sizeof buf));
    const pd_run_data* rd = &res->run;
    int ran = rd->message[0] != 0;
    int ok = rc == 0 && rd->success;
    put(l, ",%s", ok ? "true" : "false");
    put_text(l, ran ? rd->message : err[0] ? err : "failed");
    if (!ran) {
        for (int c = 0; c < 7 + 2 * d->max_links; c++) put(l, ",");
        put(l, "\n");
        return 0;
    }
    const pd_digest* g = &res->digest;
    double maxg = NAN, first_sw = INFINITY, first_flip = INFINITY;
    for (int c = 0; c < g->nc; c++) maxg = c == 0 ? g->max_abs_constraint[c] : fmax(maxg, g->max_abs_constraint[c]);
    long nsw = 0;
    for (int j = 0; j < g->njoint; j++) {
        nsw += g->nswitch[j];
        if (g->nswitch[j] > 0) first_sw = fmin(first_sw, g->switch_t[j][0]);
    }
    int nl = res->model.nlink;
    double flip[PD_MAX_LINKS];
    for (int k = 0; k < PD_MAX_LINKS; k++) flip[k] = NAN;
    for (int e = 0; e < rd->nevent; e++) {
        const pd_run_event* ev = &rd->event[e];
        if (ev->kind == PD_EVENT_FLIP && ev->joint < nl && isnan(flip[ev->joint])) {
            flip[ev->joint] = ev->t;
            first_flip = fmin(first_flip, ev->t);
        }
    }
    put_num(l, rd->t);
    put(l, ",%ld", rd->stats.steps);
    put_num(l, g->energy_deviation);
    put_num(l, maxg);
    put(l, ",%ld", nsw);
    put_num(l, first_sw);
    put_num(l, first_flip);
    for (int k = 0; k < d->max_links; k++) put_num(l, k < nl ? flip[k] : NAN);
    const double* y = rd->y_end;
    for (int k = 0; k < d->max_links; k++) {
        double th = NAN;
        if (y && k < nl) th = atan2(y[res->model.iq + 2 * k], -y[res->model.iq + 2 * k + 1]) * 180 / M_PI;
        put_num(l, th);
    }
    put(l, "\n");
    return ok;
}

typedef struct pool {
    const pd_sweep_def*           d;
    const long*                   idx;
    long                          n;
    FILE*                         journal;
    const pd_sweep_pool_settings* ps;
    atomic_long                   next;
    pthread_mutex_t               lock;
    pd_sweep_pool_stats           st;
    double                        t_begin, last_progress;
    int                           rc;          // first fatal error
} pool;

static void* worker(void* arg)
{
    pool* P = arg;
    const pd_sweep_def* d = P->d;
    line l = { NULL, 0, 0, 0 };
    char err[1024], outdir[4096];
    for (;;) {
        if (P->ps->cancel && *P->ps->cancel) break;
        long pos = atomic_fetch_add(&P->next, 1);
        if (pos >= P->n) break;
        long i = P->idx[pos];
        double t0 = now_s();
        const char* od = NULL;
        if (d->keep != PD_KEEP_SUMMARY) {
            snprintf(outdir, sizeof outdir, "%s/%06ld", P->ps->rundir, i);
            od = outdir;
        }
        pd_scenario sc;
        pd_pipeline_result res;
        memset(&res, 0, sizeof res);
        err[0] = 0;
        int rc = pd_sweep_scenario(d, i, od, &sc, err, sizeof err);
        if (rc == 0) {
            pd_pipeline_settings ps;
            pd_pipeline_default_settings(&ps);
            ps.data = d->keep != PD_KEEP_SUMMARY;
            ps.figures = d->keep == PD_KEEP_ALL;
            ps.animation = d->keep == PD_KEEP_ALL;
            ps.flips = 1;
            ps.stop_at_flip = d->stop_at_flip;
            ps.font_file = P->ps->font_file;
            rc = pd_pipeline_run(&sc, &ps, &res, err, sizeof err);
        }
        pd_scenario_free(&sc);
        int ok = format_row(&l, d, i, rc, &res, err);
        double integ = res.timing[PD_T_INTEGRATION] > 0 ? res.timing[PD_T_INTEGRATION] : 0;
        pd_pipeline_result_free(&res);
        double t1 = now_s();
        pthread_mutex_lock(&P->lock);
        if (l.oom) {
            P->rc = PD_ERR_NOMEM;
        } else {
            fputs(l.s, P->journal);
            fflush(P->journal);
        }
        P->st.done++;
        P->st.failed += !ok;
        P->st.integration += integ;
        P->st.total += t1 - t0;
        if (P->ps->progress && t1 - P->last_progress > 1) {
            P->last_progress = t1;
            char msg[160];
            snprintf(msg, sizeof msg, "pendulum sweep: %ld of %ld runs (%.0f runs/s)", P->st.done, P->n,
                     P->st.done / (t1 - P->t_begin));
            P->ps->progress(P->ps->progress_user, msg, 0);
        }
        int stop = P->rc != 0;
        pthread_mutex_unlock(&P->lock);
        if (stop) break;
    }
    free(l.s);
    return NULL;
}

/* Threads of pd_sweep_parallel: the same shared counter as the sweep's
 * workers. */
typedef struct par {
    long        n;
    atomic_long next;
    void (*job)(void*, long);
    void*       user;
} par;

static void* par_worker(void* arg)
{
    par* P = arg;
    for (;;) {
        long i = atomic_fetch_add(&P->next, 1);
        if (i >= P->n) break;
        P->job(P->user, i);
    }
    return NULL;
}

/* Starts up to jobs threads running fn(arg) and joins them; with none to
 * be had, fn runs here.  0 or PD_ERR_NOMEM. */
static int run_threads(int jobs, long n, void* (*fn)(void*), void* arg)
{
    if (jobs < 1) jobs = 1;
    if (jobs > n) jobs = n > 0 ? (int)n : 1;
    pthread_t* th = calloc((size_t)jobs, sizeof(pthread_t));
    if (!th) return PD_ERR_NOMEM;
    int started = 0;
    for (; started < jobs; started++)
        if (pthread_create(&th[started], NULL, fn, arg) != 0) break;
    if (started == 0) fn(arg);  // no thread to be had: run here
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
    free(th);
    return 0;
}

int pd_sweep_parallel(int jobs, long n, void (*job)(void* user, long i), void* user)
{
    par P = { .n = n, .job = job, .user = user };
    atomic_init(&P.next, 0);
    return run_threads(jobs, n, par_worker, &P);
}

int pd_sweep_pool_run(const pd_sweep_def* d, const long* idx, long n, FILE* journal,
                      const pd_sweep_pool_settings* ps, pd_sweep_pool_stats* st)
{
    pool P;
    memset(&P, 0, sizeof P);
    P.d = d;
    P.idx = idx;
    P.n = n;
    P.journal = journal;
    P.ps = ps;
    atomic_init(&P.next, 0);
    pthread_mutex_init(&P.lock, NULL);
    P.t_begin = P.last_progress = now_s();
    if (run_threads(ps->jobs, n, worker, &P) < 0) {
        pthread_mutex_destroy(&P.lock);
        return PD_ERR_NOMEM;
    }
    pthread_mutex_destroy(&P.lock);
    P.st.wall = now_s() - P.t_begin;
    if (ps->progress) ps->progress(ps->progress_user, NULL, 1);
    *st = P.st;
    if (P.rc) return P.rc;
    if (P.st.done < n && ps->cancel && *ps->cancel) return PD_ERR_INTERRUPTED;
    return 0;
}
