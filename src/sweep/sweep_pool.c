/* sweep_pool — runs a list of sweep runs on worker threads.
 *
 * Workers take the next run not yet done from a shared cursor (no list of
 * runs: a sweep of 10^8 runs holds one byte a run), build its scenario,
 * call pd_pipeline_run() (no files unless [sweep] keep asks for them) and
 * append the run's CSV row to the journal under one lock with one write(2),
 * so a killed process leaves whole rows behind (a torn last line is dropped
 * on resume).  A write that fails is cut back off the journal, so rows are
 * never spliced.  An output error (disk full, quota, file too large) or
 * memory running out is the sweep's failure, not the run's: that run gets
 * no row (a resume runs it again) and the pool stops.  The cancel flag is
 * checked between runs: runs in flight finish and keep their rows.
 */
#include "sweep/sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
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
        int k = vsnprintf(l->s ? l->s + l->n : NULL, l->cap - l->n, fmt, ap);  // NULL + 0 is UB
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
    put(&l, ",ftle,lyapunov_max");  // [analysis] lyapunov (issue 19); empty otherwise
    put(&l, "\n");
    if (l.oom) {
        free(l.s);
        return PD_ERR_NOMEM;
    }
    *out = l.s;
    return 0;
}

int pd_sweep_row_prefix(const pd_sweep_def* d, long i, char** out, size_t* len)
{
    line l = { NULL, 0, 0, 0 };
    char buf[64];
    put(&l, "%ld", i);
    for (int k = 0; k < d->nkey; k++) put_text(&l, pd_sweep_value_text(d, i, k, buf, sizeof buf));
    if (l.oom) {
        free(l.s);
        return PD_ERR_NOMEM;
    }
    *out = l.s;
    *len = l.n;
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
        for (int c = 0; c < 7 + 2 * d->max_links + 2; c++) put(l, ",");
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
    put_num(l, rd->ftle);
    put_num(l, rd->lyap_max);
    put(l, "\n");
    return ok;
}

typedef struct pool {
    const pd_sweep_def*           d;
    const unsigned char*          done;        // runs finished before (count)
    int                           shard, nshard;
    long                          n;           // runs to do
    long                          cursor;      // next run index to consider (under lock)
    int                           journal;     // fd, O_APPEND
    const pd_sweep_pool_settings* ps;
    pthread_mutex_t               lock;
    pd_sweep_pool_stats           st;
    double                        t_begin, last_progress;
    int                           rc;          // first fatal error
    char                          err[1024];   // its words
} pool;

/* The next run to do, or -1 (under the lock). */
static long next_run(pool* P)
{
    const pd_sweep_def* d = P->d;
    long step = P->nshard > 0 ? P->nshard : 1;
    while (P->cursor < d->count && P->done && P->done[P->cursor]) P->cursor += step;
    if (P->cursor >= d->count) return -1;
    long i = P->cursor;
    P->cursor += step;
    return i;
}

/* One row appended whole or not at all (under the lock). */
static int append_row(pool* P, long i, const char* s, size_t n)
{
    off_t at = lseek(P->journal, 0, SEEK_END);
    size_t o = 0;
    while (o < n) {
        ssize_t k = write(P->journal, s + o, n - o);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) {
            int e = k < 0 ? errno : ENOSPC;
            // Cut the torn part off, so the next row does not continue it.
            if (at >= 0 && ftruncate(P->journal, at) != 0) { /* a resume drops the torn line */ }
            return pd_err_errno(e, P->err, sizeof P->err, "%s: cannot append the row of run %ld",
                                P->ps->journal_name ? P->ps->journal_name : "journal", i);
        }
        o += (size_t)k;
    }
    return 0;
}

static void* worker(void* arg)
{
    pool* P = arg;
    const pd_sweep_def* d = P->d;
    line l = { NULL, 0, 0, 0 };
    char err[1024], outdir[4096];
    for (;;) {
        if (P->ps->cancel && *P->ps->cancel) break;
        pthread_mutex_lock(&P->lock);
        long i = P->rc ? -1 : next_run(P);
        pthread_mutex_unlock(&P->lock);
        if (i < 0) break;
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
        // Not the run's failure: the disk's or the machine's.  No row, so
        // a resume runs it again.
        int fatal = rc == PD_ERR_OUTPUT || rc == PD_ERR_NOMEM;
        int ok = fatal ? 0 : format_row(&l, d, i, rc, &res, err);
        double integ = res.timing[PD_T_INTEGRATION] > 0 ? res.timing[PD_T_INTEGRATION] : 0;
        pd_pipeline_result_free(&res);
        double t1 = now_s();
        pthread_mutex_lock(&P->lock);
        if (fatal) {
            if (!P->rc) {
                P->rc = rc;
                snprintf(P->err, sizeof P->err, "run %ld: %s", i, err[0] ? err : "out of memory");
            }
        } else if (l.oom) {
            if (!P->rc) {
                P->rc = PD_ERR_NOMEM;
                snprintf(P->err, sizeof P->err, "out of memory");
            }
        } else if (!P->rc) {
            int r = append_row(P, i, l.s, l.n);
            if (r < 0) P->rc = r;
        }
        if (!fatal && !P->rc) {
            P->st.done++;
            P->st.failed += !ok;
            P->st.integration += integ;
            P->st.total += t1 - t0;
        }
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

int pd_sweep_pool_run(const pd_sweep_def* d, const unsigned char* done, int shard, int nshard, long n,
                      int journal, const pd_sweep_pool_settings* ps, pd_sweep_pool_stats* st, char* err,
                      size_t errlen)
{
    pool P;
    memset(&P, 0, sizeof P);
    P.d = d;
    P.done = done;
    P.shard = nshard > 0 ? shard : 0;
    P.nshard = nshard;
    P.cursor = P.shard;
    P.n = n;
    P.journal = journal;
    P.ps = ps;
    pthread_mutex_init(&P.lock, NULL);
    P.t_begin = P.last_progress = now_s();
    int jobs = ps->jobs < 1 ? 1 : ps->jobs;
    if (jobs > n) jobs = n > 0 ? (int)n : 1;
    pthread_t* th = calloc((size_t)jobs, sizeof(pthread_t));
    if (!th) {
        pthread_mutex_destroy(&P.lock);
        snprintf(err, errlen, "out of memory");
        return PD_ERR_NOMEM;
    }
    int started = 0;
    for (; started < jobs; started++)
        if (pthread_create(&th[started], NULL, worker, &P) != 0) break;
    if (started == 0) worker(&P);  // no thread to be had: run here
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
    free(th);
    pthread_mutex_destroy(&P.lock);
    P.st.wall = now_s() - P.t_begin;
    if (ps->progress) ps->progress(ps->progress_user, NULL, 1);
    *st = P.st;
    if (P.rc) {
        snprintf(err, errlen, "%s", P.err);
        return P.rc;
    }
    if (P.st.done < n && ps->cancel && *ps->cancel) return PD_ERR_INTERRUPTED;
    return 0;
}
