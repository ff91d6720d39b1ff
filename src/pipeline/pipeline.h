/* pipeline — one run as a library call: a resolved scenario in, the chosen
 * outputs written, a result out.
 *
 * What `pendulum run` does, and what sweep workers and studies call many
 * times: model, consistent start, integration (samples and frame times from
 * the one pass), digest, then — as the settings ask — trajectory.csv and
 * summary.json, figures and report.pdf, frames and the video into the
 * scenario's output directory.  The only process state it reads is the
 * caller's cancel flag; everything else is in its arguments, so several
 * pipelines may run at once on different threads (each run has its own
 * SUNDIALS context).
 *
 * Errors: the return value is the run's PD_* code (pd_error.h) — 0,
 * PD_ERR_INPUT (nothing written), PD_ERR_SOLVER (partial data written and
 * kept in the result, res->run says where and why), PD_ERR_RENDER,
 * PD_ERR_NOMEM, PD_ERR_OUTPUT or PD_ERR_INTERRUPTED — and err holds one line
 * for anything but a solver stop.  Messages meant for the user go to the settings' log
 * streams, never to stdout/stderr directly.
 */
#ifndef PD_PIPELINE_H
#define PD_PIPELINE_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "model/model.h"
#include "solver/run.h"
#include "scenario/scenario.h"
#include "model/start.h"
#include "data/summary.h"
#include "data/trajectory.h"
#include "data/sensitivity.h"
#include "pipeline/progress.h"
#include "io/envinfo.h"

typedef struct pd_pipeline_settings {
    int   data;           // write trajectory.csv and summary.json (default 1)
    int   figures;        // draw figures and report.pdf, in the scenario's formats (default 1)
    int   animation;      // frames / video as the scenario's [output] asks (default 1)
    int   keep_traj;      // keep the samples in the result (default 0)
    pd_progress_fn* progress;  // the integration's and the frames' progress lines (default NULL)
    void* progress_user;  // progress's first argument
    FILE* log;            // notes and the closing summary; NULL = silent (default NULL)
    FILE* errlog;         // warnings and errors; NULL = silent (default NULL)
    const volatile sig_atomic_t* cancel;  // stop cleanly when non-zero (may be NULL)
    const char* font_file;  // figures' and frames' font (required when drawing).  If it
                            // cannot be loaded, fontconfig's DejaVu Sans is used with
                            // a warning (output then not byte-reproducible)
    int   flips;          // record link flips as run events (default 0)
    int   stop_at_flip;   // end each run at its first flip (default 0)
    /* Runs job(job_user, i) for i = 0 .. n-1 on up to `jobs` threads and
     * returns when all are done (0, or PD_ERR_NOMEM when it could not run
     * them all); the ensemble animation's runs go through it.  NULL = one
     * after another here.  The CLI hands in the sweep's worker pool
     * (pd_sweep_parallel, sweep.h), which this layer cannot include. */
    int (*parallel)(int jobs, long n, void (*job)(void* job_user, long i), void* job_user);
    int   jobs;           // threads for parallel (default 1)
} pd_pipeline_settings;

void pd_pipeline_default_settings(pd_pipeline_settings* s);

typedef struct pd_pipeline_result {
    int             rc;                  // the return value
    pd_model        model;               // the run's model
    pd_start_report start;               // consistent start
    pd_run_data     run;                 // solver status, statistics, events
    pd_digest       digest;              // constraint maxima, energy deviation, switches
    pd_traj         traj;                // samples, if keep_traj (else empty)
    double*         y_end;               // state at the last sample (model.ny); NULL if none
    double          t_end;               // time of y_end, s
    double          timing[PD_NTIMING];  // s; < 0 = stage not run
    pd_sens_table   sens;                // [analysis] sensitivities at the samples (empty if none)
    char            font_used[512];      // the font file drawn with ("" = none needed)
    int             font_fallback;       // font_used is fontconfig's match, not font_file
    pdr_env         env;                 // the run's stack (environment.h), when data was written
} pd_pipeline_result;

/* sc must have passed pd_scenario_finish().  res is always initialised and
 * must be freed, whatever the return value. */
int  pd_pipeline_run(const pd_scenario* sc, const pd_pipeline_settings* ps, pd_pipeline_result* res,
                     char* err, size_t errlen);
void pd_pipeline_result_free(pd_pipeline_result* res);

#endif
