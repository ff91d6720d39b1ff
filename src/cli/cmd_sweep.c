/* cmd_sweep — the sweep command: options, the run directory and its
 * metadata (resume, shards), and the merge.
 *
 * Layout of DIR: sweep.csv, sweep.json, figures/; the journal sweep.rows and
 * sweep.meta.json of an unsharded sweep; shards/K-of-N/{rows.csv,shard.json}
 * for --shard K/N; runs/NNNNNN/ for keep = data|all.  Shard K of N holds the
 * runs i with i mod N = K (neighbouring runs, often of similar cost, spread
 * over all shards).  The metadata keep the sweep file's text and overrides,
 * so --merge needs only DIR, and a hash of them, so a rerun resumes only the
 * same sweep; and the build id (data/build_id.h), so a rerun resumes only
 * with the same build and --merge takes only shards of one build (which
 * need not be this binary's: merging only assembles rows).
 */
#include "cli/cmd_sweep.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <inttypes.h>
#include <json-c/json.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/afile.h"
#include "pd_error.h"
#include "pipeline/outdir.h"
#include "sweep/sweep.h"
#include "plot/text.h"

#include "cli/cli.h"
#include "data/build_id.h"

static const char usage[] =
    "Usage: pendulum sweep SWEEP.ini [-o DIR] [-j N] [--shard K/N] [--set S.K=V]... [-q]\n"
    "       pendulum sweep --merge DIR [-q]\n"
    "\n"
    "Runs the scenario in SWEEP.ini once for every point its [sweep] section names\n"
    "and writes DIR/sweep.csv (one row per run, in run order), DIR/sweep.json and\n"
    "DIR/figures/.  Rerunning into the same DIR skips the runs already finished.\n"
    "\n"
    "  -o, --output DIR     output directory (default: the scenario's [output] dir)\n"
    "  -j, --jobs N         worker threads (default: the number of cores)\n"
    "      --shard K/N      run only shard K of N (0 <= K < N: runs i with i mod N = K)\n"
    "                       into DIR/shards/K-of-N/; then `pendulum sweep --merge DIR`\n"
    "      --merge DIR      merge DIR/shards/ into sweep.csv, sweep.json and the figures\n"
    "  -s, --set S.K=V      override a scenario value for every run, or with\n"
    "                       sweep.KEY=... the sweep definition (sweep.model.spring=0:50:11)\n"
    "  -q, --quiet          print nothing but errors\n"
    "  -h, --help           this text\n";

static int write_json(const char* path, json_object* o, char* err, size_t errlen)
{
    const char* txt = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
    pdr_afile f;
    int r = txt ? pdr_afile_open(&f, path) : -ENOMEM;
    if (r == 0) {
        errno = 0;
        if (fputs(txt, f.fp) < 0 || fputc('\n', f.fp) < 0) {
            r = errno ? -errno : -EIO;
            pdr_afile_abort(&f);
        } else {
            r = pdr_afile_commit(&f);
        }
    }
    return r < 0 ? pd_err_errno(-r, err, errlen, "%s: cannot write", path) : 0;
}

static void hash_text(uint64_t h, char* buf, size_t n) { snprintf(buf, n, "%016" PRIx64, h); }

/* What a part (the whole unsharded sweep or one shard) records. */
typedef struct part_meta {
    int    shard, nshard;  // -1, 0 when unsharded
    long   runs;           // runs of this part
    long   done;           // rows written
    int    complete;
    double wall, integration, total;  // s, summed over the invocations
    long   failed;
} part_meta;

static json_object* meta_json(const pd_sweep_def* d, const part_meta* pm)
{
    json_object* o = json_object_new_object();
    char h[32];
    hash_text(d->hash, h, sizeof h);
    json_object_object_add(o, "file", json_object_new_string(d->path));
    // The build that ran the rows: a resume and a merge refuse another's.
    json_object_object_add(o, "build", json_object_new_string(pd_build_id()));
    json_object_object_add(o, "hash", json_object_new_string(h));
    json_object_object_add(o, "ini", json_object_new_string_len(d->ini, (int)d->ini_len));
    json_object* set = json_object_new_array();
    for (int i = 0; i < d->nargset; i++) json_object_array_add(set, json_object_new_string(d->argset[i]));
    // Every --set as given (sweep.* change the definition itself).
    json_object_object_add(o, "set", set);
    json_object_object_add(o, "count", json_object_new_int64(d->count));
    json_object_object_add(o, "max_links", json_object_new_int(d->max_links));
    json_object_object_add(o, "formats", json_object_new_int((int)d->formats));
    json_object_object_add(o, "fig_width", json_object_new_int(d->fig_width));
    json_object_object_add(o, "dpi", json_object_new_double(d->dpi));
    json_object_object_add(o, "shard", json_object_new_int(pm->shard));
    json_object_object_add(o, "shards", json_object_new_int(pm->nshard));
    json_object_object_add(o, "runs", json_object_new_int64(pm->runs));
    json_object_object_add(o, "done", json_object_new_int64(pm->done));
    json_object_object_add(o, "failed", json_object_new_int64(pm->failed));
    json_object_object_add(o, "complete", json_object_new_boolean(pm->complete));
    json_object_object_add(o, "wall_s", json_object_new_double(pm->wall));
    json_object_object_add(o, "integration_s", json_object_new_double(pm->integration));
    json_object_object_add(o, "run_total_s", json_object_new_double(pm->total));
    return o;
}

static double jnum(json_object* o, const char* k)
{
    json_object* v;
    return json_object_object_get_ex(o, k, &v) ? json_object_get_double(v) : 0;
}

static const char* jstr(json_object* o, const char* k)
{
    json_object* v;
    return json_object_object_get_ex(o, k, &v) && json_object_is_type(v, json_type_string)
               ? json_object_get_string(v) : NULL;
}

/* What a build id from a file is called in a message. */
static const char* build_words(const char* b) { return b ? b : "(none recorded: from before build ids)"; }

/* sweep.json: the definition, counts, failures and timings; the build that
 * ran the rows (build) and, for a merge, the one that merged them. */
static int write_summary(const pd_sweep_def* d, const char* dir, const char* build, long failed, long skipped,
                         int jobs, int nshard, double wall, double integration, double total, long ran,
                         char* err, size_t errlen)
{
    static const char* const modes[] = { "grid", "zip", "random" };
    static const char* const keeps[] = { "summary", "data", "all" };
    static const char* const kinds[] = { "linspace", "logspace", "list" };
    json_object* o = json_object_new_object();
    json_object_object_add(o, "build", json_object_new_string(build));
    if (nshard) json_object_object_add(o, "merged_by", json_object_new_string(pd_build_id()));
    json_object* def = json_object_new_object();
    json_object_object_add(def, "file", json_object_new_string(d->path));
    json_object* keys = json_object_new_array();
    for (int k = 0; k < d->nkey; k++) {
        json_object* kj = json_object_new_object();
        json_object_object_add(kj, "key", json_object_new_string(d->key[k].name));
        json_object_object_add(kj, "spec", json_object_new_string(d->key[k].spec));
        json_object_object_add(kj, "kind", json_object_new_string(kinds[d->key[k].kind]));
        json_object_object_add(kj, "values", json_object_new_int(d->key[k].n));
        json_object_array_add(keys, kj);
    }
    json_object_object_add(def, "keys", keys);
    json_object_object_add(def, "mode", json_object_new_string(modes[d->mode]));
    if (d->mode == PD_SWEEP_RANDOM) json_object_object_add(def, "seed", json_object_new_int64((int64_t)d->seed));
    json_object_object_add(def, "keep", json_object_new_string(keeps[d->keep]));
    json_object_object_add(def, "stop_at", json_object_new_string(d->stop_at_flip ? "first_flip" : "none"));
    json_object* set = json_object_new_array();
    for (int i = 0; i < d->nset; i++) json_object_array_add(set, json_object_new_string(d->set[i]));
    json_object_object_add(def, "set", set);
    json_object_object_add(o, "sweep", def);
    json_object_object_add(o, "runs", json_object_new_int64(d->count));
    json_object_object_add(o, "succeeded", json_object_new_int64(d->count - failed));
    json_object_object_add(o, "failed", json_object_new_int64(failed));
    json_object_object_add(o, "skipped_as_finished", json_object_new_int64(skipped));
    json_object_object_add(o, "shards", json_object_new_int(nshard));
    json_object* t = json_object_new_object();
    json_object_object_add(t, "jobs", json_object_new_int(jobs));
    json_object_object_add(t, "runs_timed", json_object_new_int64(ran));
    json_object_object_add(t, "wall_s", json_object_new_double(wall));
    json_object_object_add(t, "runs_per_s", json_object_new_double(wall > 0 ? ran / wall : 0));
    json_object_object_add(t, "mean_run_s", json_object_new_double(ran ? total / ran : 0));
    json_object_object_add(t, "mean_integration_s", json_object_new_double(ran ? integration / ran : 0));
    json_object_object_add(t, "mean_overhead_s", json_object_new_double(ran ? (total - integration) / ran : 0));
    json_object_object_add(o, "timings_s", t);
    char path[4096];
    snprintf(path, sizeof path, "%s/sweep.json", dir);
    int rc = write_json(path, o, err, errlen);
    json_object_put(o);
    return rc;
}

static int figures(pd_cli* c, const pd_sweep_def* d, const char* dir, const char* table, size_t len)
{
    char fdir[4200], err[1024] = "";
    snprintf(fdir, sizeof fdir, "%.4000s/figures", dir);
    int nfig = 0;
    const char* font = pd_cli_font(c, err, sizeof err);
    int r = font ? pd_sweep_figures(d, table, len, fdir, font, &nfig, err, sizeof err) : PD_ERR_RENDER;
    pdr_text_release_globals();
    pd_outdir_unstage(fdir);
    pd_outdir_unstage(err);
    if (r < 0) {
        char msg[1100];
        snprintf(msg, sizeof msg, "figures: %s", err);
        return pd_cli_fail(c, r, msg);
    }
    if (!c->quiet && nfig) fprintf(c->out, "pendulum sweep: %d figure files in %s/\n", nfig, fdir);
    return PD_EXIT_OK;
}

typedef struct options {
    pd_cli*      cli;
    const char*  ini;
    const char*  dir;
    const char*  merge;
    int          jobs;
    int          shard, nshard;
    int          nset;
    const char** set;
} options;

static int run_sweep(const options* o)
{
    char err[2048] = "";
    pd_sweep_def d;
    int rc = pd_sweep_def_load(&d, o->ini, o->nset, o->set, err, sizeof err);
    if (rc == 0) rc = pd_sweep_check(&d, o->shard, o->nshard, o->cli->cancel, err, sizeof err);
    if (rc < 0) {
        pd_sweep_def_free(&d);
        return pd_cli_fail(o->cli, rc, err);
    }
    int code = PD_EXIT_INPUT;
    // The sweep's results (table, summary, figures) are staged and committed
    // as a run's are; the journal and metadata beside them are its resumable
    // working state, kept under the same lock.  A shard locks its own work
    // directory, so the shards of one sweep run side by side.
    static const char* const planned[] = { "sweep.csv", "sweep.json", "figures/", NULL };
    static const char* const planned_shard[] = { NULL };
    pd_outdir od = { .lock_fd = -1 };
    char dir[4096], work[4096], journal[4200], meta[4200], rundir[4200];
    unsigned char* done = NULL;
    int jfd = -1;
    char* table = NULL;
    json_object* old = NULL;
    if (o->dir) {
        snprintf(dir, sizeof dir, "%s", o->dir);
    } else {
        pd_scenario sc;
        pd_sweep_scenario(&d, -1, NULL, &sc, err, sizeof err);
        snprintf(dir, sizeof dir, "%s", sc.output.dir);
        pd_scenario_free(&sc);
    }
    if (o->nshard) {
        snprintf(work, sizeof work, "%.3000s/shards/%d-of-%d", dir, o->shard, o->nshard);
        snprintf(journal, sizeof journal, "%s/rows.csv", work);
        snprintf(meta, sizeof meta, "%s/shard.json", work);
    } else {
        snprintf(work, sizeof work, "%s", dir);
        snprintf(journal, sizeof journal, "%s/sweep.rows", work);
        snprintf(meta, sizeof meta, "%s/sweep.meta.json", work);
    }
    snprintf(rundir, sizeof rundir, "%s/runs", dir);
    part_meta pm = { o->nshard ? o->shard : -1, o->nshard, 0, 0, 0, 0, 0, 0, 0 };
    // A rerun resumes only the same sweep.
    struct stat sb;
    if (stat(meta, &sb) == 0) {
        old = json_object_from_file(meta);
        char h[32];
        hash_text(d.hash, h, sizeof h);
        const char* oh = old ? jstr(old, "hash") : NULL;
        if (!oh || strcmp(oh, h) != 0) {
            fprintf(o->cli->err, "pendulum sweep: %s holds %s (%s); use another -o DIR or remove it\n", work,
                    oh ? "another sweep" : "unreadable metadata", meta);
            goto done;
        }
        // ... and only with the build that ran its rows.
        const char* ob = jstr(old, "build");
        if (!ob || strcmp(ob, pd_build_id()) != 0) {
            char msg[5000];
            snprintf(msg, sizeof msg,
                     "%.4000s was written by build %s, this is build %s: resume it with that build, "
                     "or use another -o DIR or remove it", meta, build_words(ob), pd_build_id());
            code = pd_cli_fail(o->cli, PD_ERR_INPUT, msg);
            goto done;
        }
        pm.wall = jnum(old, "wall_s");
        pm.integration = jnum(old, "integration_s");
        pm.total = jnum(old, "run_total_s");
    }
    done = calloc((size_t)d.count, 1);
    if (!done) {
        code = pd_cli_fail(o->cli, PD_ERR_NOMEM, NULL);
        goto done;
    }
    long prior = 0, prior_failed = 0;
    long whole = old ? pd_sweep_journal_scan(&d, journal, o->shard, o->nshard, done, &prior, &prior_failed, err,
                                             sizeof err) : 0;
    if (whole < 0) {
        char msg[2200];
        snprintf(msg, sizeof msg, "%s; use another -o DIR or remove it", err);
        code = pd_cli_fail(o->cli, PD_ERR_INPUT, msg);
        goto done;
    }
    if ((rc = pd_outdir_open(&od, work, o->nshard ? planned_shard : planned, err, sizeof err)) < 0) {
        code = pd_cli_fail(o->cli, rc, err);
        goto done;
    }
    long n = 0, skipped = 0;
    for (long i = o->nshard ? o->shard : 0; i < d.count; i += o->nshard ? o->nshard : 1) {
        pm.runs++;
        if (done[i]) skipped++;
        else n++;
    }
    // max_memory is the process's: as many workers as fit beside the table.
    int jobs = pd_sweep_jobs_fit(&d, pm.runs, o->jobs);
    if (!o->cli->quiet)
        fprintf(o->cli->out, "pendulum sweep: %ld runs%s, %ld to do on %d worker%s%s", pm.runs, o->nshard ? " in this shard" : "",
               n, jobs, jobs == 1 ? "" : "s", skipped || jobs < o->jobs ? "" : "\n");
    if (!o->cli->quiet && jobs < o->jobs)
        fprintf(o->cli->out, " (of -j %d: [output] max_memory holds %d run%s at once)%s", o->jobs, jobs,
                jobs == 1 ? "" : "s", skipped ? "" : "\n");
    if (!o->cli->quiet && skipped) fprintf(o->cli->out, " (skipped %ld runs already finished)\n", skipped);
    // Drop a torn last row before appending.
    if (old && truncate(journal, whole) < 0 && errno != ENOENT) {
        code = pd_cli_fail(o->cli, pd_err_errno(errno, err, sizeof err, "%s", journal), err);
        goto done;
    }
    pm.done = skipped;
    pm.failed = prior_failed;
    json_object* mj = meta_json(&d, &pm);
    rc = write_json(meta, mj, err, sizeof err);
    json_object_put(mj);
    if (rc == 0 && (jfd = open(journal, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666)) < 0)
        rc = pd_err_errno(errno, err, sizeof err, "%s", journal);
    if (rc == 0 && d.keep != PD_KEEP_SUMMARY) rc = pd_outdir_prepare(rundir, err, sizeof err);
    if (rc < 0) {
        code = pd_cli_fail(o->cli, rc, err);
        goto done;
    }
    pd_sweep_pool_settings ps = { jobs, rundir, o->cli->cancel, pd_cli_progress, o->cli,
                                  o->cli->font_file, journal };
    pd_sweep_pool_stats st;
    rc = pd_sweep_pool_run(&d, done, o->shard, o->nshard, n, jfd, &ps, &st, err, sizeof err);
    if (close(jfd) != 0 && rc == 0) rc = pd_err_errno(errno, err, sizeof err, "%s", journal);
    jfd = -1;
    pm.done = skipped + st.done;
    pm.complete = pm.done == pm.runs;
    pm.wall += st.wall;
    pm.integration += st.integration;
    pm.total += st.total;
    pm.failed = prior_failed + st.failed;
    char merr[1024] = "";
    mj = meta_json(&d, &pm);
    int r2 = write_json(meta, mj, merr, sizeof merr);
    json_object_put(mj);
    if (!o->cli->quiet && st.done)
        fprintf(o->cli->out, "pendulum sweep: %ld runs in %.2f s (%.0f runs/s), %ld failed\n", st.done, st.wall,
               st.wall > 0 ? st.done / st.wall : 0, st.failed);
    if (rc == PD_ERR_INTERRUPTED) {
        snprintf(err, sizeof err, "interrupted: %ld of %ld runs finished, rows kept in %.1900s; rerun to resume",
                 pm.done, pm.runs, journal);
        code = pd_cli_fail(o->cli, rc, err);
        goto done;
    }
    if (rc < 0) {
        // The disk's failure, not the runs': the rows so far are kept whole
        // and the run that could not be written has none.
        char msg[3200];
        snprintf(msg, sizeof msg, "%s; %ld of %ld runs finished, rows kept in %.1900s; rerun to resume once "
                 "the cause is gone", err, pm.done, pm.runs, journal);
        code = pd_cli_fail(o->cli, rc, msg);
        goto done;
    }
    if (r2 < 0) {
        code = pd_cli_fail(o->cli, r2, merr);
        goto done;
    }
    if (o->nshard) {
        if (!o->cli->quiet) fprintf(o->cli->out, "pendulum sweep: shard %d-of-%d complete in %s/\n", o->shard, o->nshard, work);
        code = PD_EXIT_OK;
        goto done;
    }
    size_t len = 0;
    long failed = 0;
    const char* js[1] = { journal };
    if ((rc = pd_sweep_assemble(&d, 1, js, od.stage, &table, &len, &failed, err, sizeof err)) < 0 ||
        (rc = write_summary(&d, od.stage, pd_build_id(), failed, skipped, o->jobs, 0, pm.wall, pm.integration, pm.total,
                            pm.done - (old ? 0 : skipped), err, sizeof err)) < 0) {
        pd_outdir_unstage(err);
        code = pd_cli_fail(o->cli, rc, err);
        goto done;
    }
    if (!o->cli->quiet) fprintf(o->cli->out, "pendulum sweep: %s/sweep.csv (%ld runs, %ld failed)\n", dir, d.count, failed);
    code = figures(o->cli, &d, od.stage, table, len);
    if ((rc = pd_outdir_commit(&od, err, sizeof err)) < 0) code = pd_cli_fail(o->cli, rc, err);
done:
    pd_outdir_close(&od);
    if (jfd >= 0) close(jfd);
    if (old) json_object_put(old);
    free(done);
    free(table);
    pd_sweep_def_free(&d);
    return code;
}

/* An integer field of shard metadata, or 0 when absent or not an integer. */
static int jint(json_object* o, const char* k, int64_t* v)
{
    json_object* x;
    if (!json_object_object_get_ex(o, k, &x) || !json_object_is_type(x, json_type_int)) return 0;
    *v = json_object_get_int64(x);
    return 1;
}

/* The set array of shard metadata as one string (for comparing shards). */
static int same_set(json_object* a, json_object* b)
{
    json_object *x, *y;
    if (!json_object_object_get_ex(a, "set", &x) || !json_object_object_get_ex(b, "set", &y)) return 0;
    return json_object_equal(x, y);
}

#define PROBLEM(...) (po += (size_t)snprintf(problems + po, po < sizeof problems ? sizeof problems - po : 0, \
                                             __VA_ARGS__))

static int merge(const options* o)
{
    const char* dir = o->merge;
    char sdir[4096], err[2048] = "", problems[4096] = "";
    size_t po = 0;
    snprintf(sdir, sizeof sdir, "%s/shards", dir);
    DIR* dh = opendir(sdir);
    if (!dh) {
        fprintf(o->cli->err, "pendulum sweep: --merge %s: no shards (%s: %s)\n", dir, sdir, strerror(errno));
        return PD_EXIT_INPUT;
    }
    // The shards on disk bound the work, whatever N their names claim.
    int N = 0, mixed = 0, present = 0, cap = 0;
    int* have = NULL;
    struct dirent* e;
    while ((e = readdir(dh))) {
        int k, n;
        char tail, canon[64];
        if (sscanf(e->d_name, "%d-of-%d%c", &k, &n, &tail) != 2 || n < 1 || k < 0 || k >= n) continue;
        snprintf(canon, sizeof canon, "%d-of-%d", k, n);
        if (strcmp(canon, e->d_name) != 0) continue;  // 01-of-4: not a name --shard writes
        if (N && n != N) mixed = 1;
        if (n > N) N = n;
        if (present == cap) {
            int* h = realloc(have, sizeof(int) * (size_t)(cap = cap ? 2 * cap : 64));
            if (!h) break;
            have = h;
        }
        have[present++] = k;
    }
    closedir(dh);
    if (!N || mixed || N > PD_SWEEP_MAX_SHARDS) {
        fprintf(o->cli->err, "pendulum sweep: --merge %s: %s\n", dir,
                mixed ? "shards of different counts N in shards/ (K-of-N): remove the stale ones"
                : N > PD_SWEEP_MAX_SHARDS ? "a shard of more than 100000 shards in shards/ (--shard allows N <= 100000)"
                : "no shard directories K-of-N in shards/");
        free(have);
        return PD_EXIT_INPUT;
    }
    if (present < N) {
        // Name the first missing one without visiting all N.
        unsigned char* seen = calloc((size_t)N, 1);
        int first_missing = 0;
        for (int i = 0; seen && i < present; i++) seen[have[i]] = 1;
        while (seen && first_missing < N && seen[first_missing]) first_missing++;
        free(seen);
        fprintf(o->cli->err, "pendulum sweep: --merge %s: shard %d-of-%d missing (%d of %d shards missing); nothing merged\n",
                dir, first_missing, N, N - present, N);
        free(have);
        return PD_EXIT_INPUT;
    }
    free(have);
    int code = PD_EXIT_INPUT;
    static const char* const planned[] = { "sweep.csv", "sweep.json", "figures/", NULL };
    pd_outdir od = { .lock_fd = -1 };
    char** journals = calloc((size_t)N, sizeof(char*));
    json_object* first = NULL;
    pd_sweep_def d;
    memset(&d, 0, sizeof d);
    char* table = NULL;
    unsigned char* done = NULL;
    double wall = 0, integ = 0, total = 0;
    long ran = 0;
    int rc;
    if (!journals) {
        code = pd_cli_fail(o->cli, PD_ERR_NOMEM, NULL);
        goto done;
    }
    // The definition, as shard 0 ran it, rebuilt from its text: every field
    // of every shard's metadata is checked against it, never believed.
    {
        char meta[4300];
        snprintf(meta, sizeof meta, "%s/0-of-%d/shard.json", sdir, N);
        struct stat sb;
        first = stat(meta, &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size < 4 * PD_MAX_INI_BYTES
                    ? json_object_from_file(meta) : NULL;
        const char* ini = first ? jstr(first, "ini") : NULL;
        const char* file = first ? jstr(first, "file") : NULL;
        json_object* setj;
        int nset = first && json_object_object_get_ex(first, "set", &setj) && json_object_is_type(setj, json_type_array)
                       ? (int)json_object_array_length(setj) : 0;
        const char** set = calloc((size_t)(nset + 1), sizeof(char*));
        int okset = set != NULL;
        for (int i = 0; set && i < nset; i++) {
            json_object* v = json_object_array_get_idx(setj, (size_t)i);
            okset &= json_object_is_type(v, json_type_string);
            set[i] = json_object_get_string(v);
        }
        rc = ini && file && okset && strlen(ini) <= PD_MAX_INI_BYTES
                 ? pd_sweep_def_parse(&d, file, ini, strlen(ini), nset, set, err, sizeof err) : PD_ERR_INPUT;
        free((void*)set);
        if (rc == 0) rc = pd_sweep_base(&d, err, sizeof err);
        if (rc < 0) {
            fprintf(o->cli->err, "pendulum sweep: --merge %s: %s unusable: %s\n", dir, meta,
                    err[0] ? err : first ? "no sweep text" : "missing or not JSON");
            goto done;
        }
    }
    char hash[32];
    hash_text(d.hash, hash, sizeof hash);
    const char* build0 = jstr(first, "build");
    done = calloc((size_t)d.count, 1);
    if (!done) {
        code = pd_cli_fail(o->cli, PD_ERR_NOMEM, NULL);
        goto done;
    }
    for (int k = 0; k < N; k++) {
        if (o->cli->cancel && *o->cli->cancel) break;
        char meta[4300], jp[4300];
        snprintf(meta, sizeof meta, "%s/%d-of-%d/shard.json", sdir, k, N);
        snprintf(jp, sizeof jp, "%s/%d-of-%d/rows.csv", sdir, k, N);
        if (!(journals[k] = strdup(jp))) {
            code = pd_cli_fail(o->cli, PD_ERR_NOMEM, NULL);
            goto done;
        }
        struct stat sb;
        json_object* m = k == 0 ? first
                         : stat(meta, &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size < 4 * PD_MAX_INI_BYTES
                               ? json_object_from_file(meta) : NULL;
        if (!m) {
            PROBLEM("%sshard %d-of-%d: no readable shard.json", po ? "; " : "", k, N);
            continue;
        }
        long expect = (d.count - k + N - 1) / N;
        if (expect < 0) expect = 0;
        const char* h = jstr(m, "hash");
        const char* b = jstr(m, "build");
        const char* ini = jstr(m, "ini");
        int64_t v_shard = -1, v_shards = -1, v_count = -1, v_runs = -1, v_done = -1, v_failed = -1, v_links = -1,
                v_formats = -1, v_width = -1;
        json_object* cj;
        int complete = json_object_object_get_ex(m, "complete", &cj) && json_object_is_type(cj, json_type_boolean)
                       && json_object_get_boolean(cj);
        jint(m, "shard", &v_shard);
        jint(m, "shards", &v_shards);
        jint(m, "count", &v_count);
        jint(m, "runs", &v_runs);
        jint(m, "done", &v_done);
        jint(m, "failed", &v_failed);
        jint(m, "max_links", &v_links);
        jint(m, "formats", &v_formats);
        jint(m, "fig_width", &v_width);
        const char* field = NULL;
        if (!h || strcmp(h, hash) != 0 || !ini || strcmp(ini, d.ini) != 0 || !same_set(m, first))
            field = "hash, ini or set (another sweep, or the sweep text does not give its hash)";
        else if (v_shard != k || v_shards != N) field = "shard, shards";
        else if (v_count != d.count) field = "count";
        else if (v_links != d.max_links || v_formats != (int64_t)d.formats || v_width != d.fig_width
                 || jnum(m, "dpi") != d.dpi)
            field = "max_links, formats, fig_width or dpi";
        else if (v_runs != expect) field = "runs";
        if (field) {
            PROBLEM("%sshard %d-of-%d: shard.json does not match the sweep it holds (%s)", po ? "; " : "", k, N,
                    field);
        } else if (!b || !build0 || strcmp(b, build0) != 0) {
            // The shards of one sweep all come from one build (not
            // necessarily this one: merging only assembles their rows).
            if (k)
                PROBLEM("%sshard %d-of-%d is of build %s, shard 0-of-%d of build %s", po ? "; " : "", k, N,
                        build_words(b), N, build_words(build0));
            else
                PROBLEM("%sshard %d-of-%d is of build %s, this is build %s", po ? "; " : "", k, N, build_words(b),
                        pd_build_id());
        } else {
            long rows = 0, nfailed = 0;
            char jerr[1024] = "";
            long r = pd_sweep_journal_scan(&d, jp, k, N, done, &rows, &nfailed, jerr, sizeof jerr);
            if (r < 0) PROBLEM("%s%s", po ? "; " : "", jerr);
            else if (rows != expect || !complete)
                PROBLEM("%sshard %d-of-%d incomplete (%ld of %ld runs)", po ? "; " : "", k, N, rows, expect);
            else if (v_done != rows || v_failed != nfailed)
                PROBLEM("%sshard %d-of-%d: shard.json says %lld done, %lld failed; its rows say %ld, %ld", po ? "; " : "",
                        k, N, (long long)v_done, (long long)v_failed, rows, nfailed);
        }
        wall = wall > jnum(m, "wall_s") ? wall : jnum(m, "wall_s");
        integ += jnum(m, "integration_s");
        total += jnum(m, "run_total_s");
        ran += v_done > 0 ? (long)v_done : 0;
        if (m != first) json_object_put(m);
        if (po >= sizeof problems - 1) break;
    }
    if (o->cli->cancel && *o->cli->cancel) {
        code = pd_cli_fail(o->cli, PD_ERR_INTERRUPTED, "interrupted while checking the shards; nothing merged");
        goto done;
    }
    if (problems[0]) {
        fprintf(o->cli->err, "pendulum sweep: --merge %s: %s; nothing merged\n", dir, problems);
        goto done;
    }
    if ((rc = pd_sweep_budget(&d, d.count, 0, err, sizeof err)) < 0) {
        code = pd_cli_fail(o->cli, rc, err);
        goto done;
    }
    size_t len = 0;
    long failed = 0;
    if ((rc = pd_outdir_open(&od, dir, planned, err, sizeof err)) < 0 ||
        (rc = pd_sweep_assemble(&d, N, (const char* const*)journals, od.stage, &table, &len, &failed, err,
                                sizeof err)) < 0 ||
        (rc = write_summary(&d, od.stage, build0, failed, 0, 0, N, wall, integ, total, ran, err, sizeof err)) < 0) {
        pd_outdir_unstage(err);
        char msg[2200];
        snprintf(msg, sizeof msg, "--merge %s: %s", dir, err);
        code = pd_cli_fail(o->cli, rc, msg);
        goto done;
    }
    if (!o->cli->quiet) fprintf(o->cli->out, "pendulum sweep: merged %d shards into %s/sweep.csv (%ld runs, %ld failed)\n", N, dir,
                          d.count, failed);
    if (o->cli->cancel && *o->cli->cancel) {
        code = pd_cli_fail(o->cli, PD_ERR_INTERRUPTED, "interrupted before the merged table was committed");
        goto done;
    }
    code = figures(o->cli, &d, od.stage, table, len);
    if ((rc = pd_outdir_commit(&od, err, sizeof err)) < 0) code = pd_cli_fail(o->cli, rc, err);
done:
    pd_outdir_close(&od);
    for (int k = 0; journals && k < N; k++) free(journals[k]);
    free(journals);
    if (first) json_object_put(first);
    free(table);
    free(done);
    pd_sweep_def_free(&d);
    return code;
}

int pd_cmd_sweep(pd_cli* cli, int argc, char** argv)
{
    static const struct option opts[] = {
        { "output", required_argument, NULL, 'o' }, { "jobs", required_argument, NULL, 'j' },
        { "shard", required_argument, NULL, 'S' },  { "merge", required_argument, NULL, 'M' },
        { "set", required_argument, NULL, 's' },    { "quiet", no_argument, NULL, 'q' },
        { "help", no_argument, NULL, 'h' },         { NULL, 0, NULL, 0 },
    };
    options o;
    memset(&o, 0, sizeof o);
    o.cli = cli;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    o.jobs = ncpu > 0 ? (int)ncpu : 1;
    o.set = calloc((size_t)argc + 1, sizeof(char*));
    if (!o.set) return pd_cli_fail(cli, PD_ERR_NOMEM, NULL);
    int rc = PD_EXIT_INPUT, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "o:j:s:qh", opts, NULL)) != -1) {
        char* end;
        switch (c) {
        case 'o': o.dir = optarg; break;
        case 'j': {
            long j = strtol(optarg, &end, 10);
            if (*end || end == optarg || j < 1 || j > 1024) {
                fprintf(cli->err, "pendulum sweep: -j %s: expected a number of workers, 1 to 1024\n", optarg);
                goto done;
            }
            o.jobs = (int)j;
            break;
        }
        case 'S': {
            int k, n;
            char tail;
            if (sscanf(optarg, "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 0 || k >= n || n > PD_SWEEP_MAX_SHARDS) {
                fprintf(cli->err, "pendulum sweep: --shard %s: expected K/N with 0 <= K < N\n", optarg);
                goto done;
            }
            o.shard = k;
            o.nshard = n;
            break;
        }
        case 'M': o.merge = optarg; break;
        case 's': o.set[o.nset++] = optarg; break;
        case 'q': cli->quiet = 1; break;
        case 'h': fputs(usage, cli->out); rc = 0; goto done;
        default:
            fprintf(cli->err, "pendulum sweep: unknown option or missing value: '%s' (see pendulum sweep --help)\n",
                    argv[optind - 1]);
            goto done;
        }
    }
    if (o.merge) {
        if (optind < argc || o.nshard || o.nset) {
            fprintf(cli->err, "pendulum sweep: --merge DIR takes no sweep file, --shard or --set\n");
            goto done;
        }
    } else if (argc - optind != 1) {
        fprintf(cli->err, "pendulum sweep: %s\n", argc - optind ? "more than one sweep file given" : "no sweep file given (see pendulum sweep --help)");
        goto done;
    } else {
        o.ini = argv[optind];
    }
    rc = o.merge ? merge(&o) : run_sweep(&o);
done:
    free((void*)o.set);
    return rc;
}
