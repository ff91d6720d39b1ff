/* sweep — many runs of one scenario with some keys varied.
 *
 * A sweep file is a scenario plus a [sweep] section: `section.key = SPEC`
 * lines name the varied keys (SPEC: `start:stop:count` evenly spaced,
 * `logspace(a, b, count)` for 10^a .. 10^b, or a comma list of values), and
 * the reserved keys `mode` (grid: every combination, the first key slowest;
 * zip: the i-th value of every key), `random` (COUNT runs, each key drawn
 * uniformly from its range, log-uniformly for logspace, or from its list),
 * `seed`, `keep` (summary | data | all: what each run writes besides its row)
 * and `stop_at` (none | first_flip).  Runs are numbered 0..count-1; run i's
 * values are a pure function of the definition and i, so any process can
 * run any subset (shards) and the rows agree.
 *
 * The pieces: sweep_def.c expands the definition and builds each run's
 * scenario; sweep_pool.c runs a list of runs on worker threads, appending one
 * CSV row per finished run to a journal; sweep_table.c owns the journals
 * (resume, shards, merge) and writes sweep.csv and sweep.json;
 * sweep_fig.c draws the figures.
 */
#ifndef PD_SWEEP_H
#define PD_SWEEP_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "pipeline/progress.h"
#include "scenario/scenario.h"

#define PD_SWEEP_MAX_KEYS  16
#define PD_SWEEP_MAX_RUNS  100000000L
#define PD_SWEEP_MAX_SHARDS 100000

enum pd_sweep_spec { PD_SPEC_LIN, PD_SPEC_LOG, PD_SPEC_LIST };
enum pd_sweep_mode { PD_SWEEP_GRID, PD_SWEEP_ZIP, PD_SWEEP_RANDOM };
enum pd_sweep_keep { PD_KEEP_SUMMARY, PD_KEEP_DATA, PD_KEEP_ALL };

typedef struct pd_sweep_key {
    char*   name;       // "section.key"
    char*   spec;       // as written
    int     kind;       // enum pd_sweep_spec
    int     n;          // values
    char**  text;       // each value as it goes into --set (n)
    double* num;        // each value as a number, NaN if it is not one (n)
    double  lo, hi;     // range for random draws (exponents for logspace)
} pd_sweep_key;

typedef struct pd_sweep_def {
    char*         path;        // the sweep file, for messages
    char*         ini;         // its text
    size_t        ini_len;
    int           nset;        // scenario overrides from the command line
    char**        set;         // "section.key=value" (nset)
    int           nargset;     // every --set as given, sweep.* included
    char**        argset;      // (nargset): what a merge needs to rebuild the definition
    int           nkey;
    pd_sweep_key  key[PD_SWEEP_MAX_KEYS];
    int           mode;        // enum pd_sweep_mode
    long          random;      // runs drawn (random mode)
    uint64_t      seed;
    int           keep;        // enum pd_sweep_keep
    int           stop_at_flip;
    long          count;       // runs
    uint64_t      hash;        // of ini text and overrides: the same sweep
    int           max_links;   // over all runs (after the check)
    unsigned      formats;     // figure formats of the base scenario
    int           fig_width;   // px
    double        dpi;
    double        budget;      // bytes: [output] max_memory of the base scenario, the process's
    double        run_bytes;   // bytes: the most one run holds (preflight estimate, over the runs checked)
} pd_sweep_def;

/* Reads path (its [sweep] section and the scenario around it), applies the
 * sweep.* overrides among set[] to the definition and keeps the others for
 * the runs.  0 or PD_ERR_INPUT / PD_ERR_NOMEM with one line in err. */
int  pd_sweep_def_load(pd_sweep_def* d, const char* path, int nset, const char* const* set,
                       char* err, size_t errlen);
/* The same from text kept in a shard's metadata. */
int  pd_sweep_def_parse(pd_sweep_def* d, const char* path, const char* ini, size_t len, int nset,
                        const char* const* set, char* err, size_t errlen);
void pd_sweep_def_free(pd_sweep_def* d);
/* Value index of key k in run i. */
int  pd_sweep_value_index(const pd_sweep_def* d, long i, int k);
/* The text of key k's value in run i, into buf (random mode draws it). */
const char* pd_sweep_value_text(const pd_sweep_def* d, long i, int k, char* buf, size_t size);
/* Run i's resolved scenario (pd_scenario_free it).  outdir: the run's
 * output.dir, or NULL to keep the base one. */
int  pd_sweep_scenario(const pd_sweep_def* d, long i, const char* outdir, pd_scenario* sc,
                       char* err, size_t errlen);
/* Value j of key k, as a number (NaN for a list entry that is not one) and
 * as the text a run gets; evenly spaced keys compute them on demand. */
double      pd_sweep_key_num(const pd_sweep_key* k, long j);
const char* pd_sweep_key_text(const pd_sweep_key* k, long j, char* buf, size_t size);
/* The base scenario's part: max_links (over the links key's values when it
 * varies, else the base scenario's), formats, fig_width, dpi, the budget and
 * the base run's estimate. */
int  pd_sweep_base(pd_sweep_def* d, char* err, size_t errlen);
/* The memory one process holds for the sweep's bookkeeping with rows rows
 * in its table, and one table row's estimate. */
double pd_sweep_book_bytes(const pd_sweep_def* d, long rows);
double pd_sweep_row_bytes(const pd_sweep_def* d);
/* Refuses (PD_ERR_INPUT, the estimate and the key to change in err) when
 * the bookkeeping for rows rows and one run of per_run bytes exceed the budget. */
int  pd_sweep_budget(const pd_sweep_def* d, long rows, double per_run, char* err, size_t errlen);
/* pd_sweep_base, the estimate against the budget (before anything is
 * built), then every run's scenario once (of shard K of N when nshard > 0):
 * the first bad one is an input error naming the run and its values.  Each
 * run's memory budget is checked as `pendulum run` checks it
 * (pd_preflight_memory), and run_bytes keeps the largest.  The cancel flag
 * stops it (PD_ERR_INTERRUPTED). */
int  pd_sweep_check(pd_sweep_def* d, int shard, int nshard, const volatile sig_atomic_t* cancel, char* err,
                    size_t errlen);
/* Workers (at most jobs) whose runs fit the process's budget beside the
 * bookkeeping of rows rows: max_memory is the process's, not each run's. */
int  pd_sweep_jobs_fit(const pd_sweep_def* d, long rows, int jobs);

/* ---- sweep_pool.c ---- */
typedef struct pd_sweep_pool_settings {
    int          jobs;        // worker threads
    const char*  rundir;      // parent of per-run directories (keep = data|all)
    const volatile sig_atomic_t* cancel;  // stop taking runs when non-zero
    pd_progress_fn* progress; // the runs-done line (called under the pool's lock; may be NULL)
    void*        progress_user;
    const char*  font_file;   // the runs' font, when they draw (keep = all)
    const char*  journal_name;  // the journal's path, for messages
} pd_sweep_pool_settings;

typedef struct pd_sweep_pool_stats {
    long   done, failed;      // rows written by this pool
    double wall;              // s
    double integration;       // s, summed over runs
    double total;             // s, summed over runs (scenario build + pipeline)
} pd_sweep_pool_stats;

/* Runs every run not marked in done[] (of shard K of N when nshard > 0; n
 * of them) and appends each finished run's row to the journal fd (O_APPEND;
 * one write under a lock, cut back off when it fails).  Returns 0,
 * PD_ERR_INTERRUPTED once the cancel flag stopped it (rows of the runs in
 * flight are written), or the sweep's own failure with its words in err:
 * PD_ERR_OUTPUT (the journal or a run's files could not be written: that
 * run has no row, a resume reruns it) or PD_ERR_NOMEM. */
int  pd_sweep_pool_run(const pd_sweep_def* d, const unsigned char* done, int shard, int nshard, long n,
                       int journal, const pd_sweep_pool_settings* ps, pd_sweep_pool_stats* st, char* err,
                       size_t errlen);
/* The start of run i's row: its index and its values, as the row has them
 * (*out malloc'd, *len bytes). */
int  pd_sweep_row_prefix(const pd_sweep_def* d, long i, char** out, size_t* len);
/* The pool's workers without a sweep: job(user, i) for i = 0 .. n-1 on up to
 * `jobs` threads taking the next i from one shared counter (the calling
 * thread alone when no thread can be started); returns when all are done,
 * 0 or PD_ERR_NOMEM.  The ensemble animation's runs use it through
 * pd_pipeline_settings.parallel.  What a job writes is its own: the result
 * never depends on which thread ran it. */
int  pd_sweep_parallel(int jobs, long n, void (*job)(void* user, long i), void* user);
/* The header line of sweep.csv, with its '\n'. */
int  pd_sweep_csv_header(const pd_sweep_def* d, char** out);

/* ---- sweep_table.c ---- */
/* Every row is checked against the definition before it is believed: the
 * run index (< count, of the journal's shard, once), the run's values as the
 * definition gives them, the number of fields, success true|false, numbers
 * where numbers go.  One bad row makes the journal "not of this sweep". */
int  pd_sweep_row_check(const pd_sweep_def* d, const char* row, size_t len, int shard, int nshard, long* run,
                        int* failed, char* why, size_t whylen);
/* Marks done[i] for each whole row of a journal of shard K of N (nshard 0:
 * unsharded), read line by line (memory: one line), every row checked; a
 * torn last line is not a row.  Returns the length of the whole-row part
 * (to truncate to before appending), 0 without a file, or PD_ERR_INPUT with
 * the file, line and reason in err.  *nrows, *nfailed: rows and failed rows. */
long pd_sweep_journal_scan(const pd_sweep_def* d, const char* path, int shard, int nshard, unsigned char* done,
                           long* nrows, long* nfailed, char* err, size_t errlen);
/* sweep.csv in dir from the journals (nj == 1: the unsharded journal; else
 * journal k is shard k of nj): header, then every run's row in index order,
 * each checked as above.  *table gets the whole text (free it) and *failed
 * the rows with success = false.  A run without a row is an error naming
 * how many are missing; a write error is PD_ERR_OUTPUT. */
int  pd_sweep_assemble(const pd_sweep_def* d, int nj, const char* const* journals, const char* dir,
                       char** table, size_t* len, long* failed, char* err, size_t errlen);

/* ---- sweep_fig.c ---- */
/* Figures of the table (rows in index order, columns as the header) into dir. */
int  pd_sweep_figures(const pd_sweep_def* d, const char* csv, size_t len, const char* dir,
                      const char* font_file, int* nfig, char* err, size_t errlen);

#endif
