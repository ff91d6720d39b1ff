/* study — formulations side by side, in process, on one scenario.
 *
 * pd_study_formulations() runs every formulation with every method it can
 * use (formulation.h) at the scenario's tolerance through the one-run pipeline
 * (no files), and measures along the samples: |g| (position constraint),
 * |W^T u| (velocity constraint), the energy balance error
 * |E(t) + W(t) - E(0)| (W = work dissipated by friction so far, as each run
 * integrates it under error control: run.h), and the
 * position difference to a reference computed in process: minimal
 * coordinates, CVODE Adams, rtol = atol = PD_STUDY_REF_TOL.  A failed
 * formulation keeps its partial samples and where/why.
 * pd_study_tolerances() is the work-precision sweep: each formulation at
 * rtol = atol over a list, max position error against the same reference,
 * steps and the median integration time of `repeats` runs.  Everything but
 * the times is deterministic.  Every run gets at most PD_STUDY_MAX_STEPS
 * steps per output interval (or the scenario's max_steps if smaller).  Both take the scenario mutable: they set
 * [solver] formulation, method, rtol and atol per run and put the given
 * values back before returning.
 */
#ifndef PD_STUDY_H
#define PD_STUDY_H

#include <signal.h>
#include <stdio.h>

#include "solver/run.h"
#include "scenario/scenario.h"

#define PD_STUDY_REF_TOL 1e-13
#define PD_STUDY_MAX_TOLS 64
#define PD_STUDY_MAX_STEPS 2000   // steps per output interval, for every run of a study

typedef struct pd_study_entry {
    int          formulation;   // enum pd_formulation
    int          method;        // enum pd_method
    char         name[40];      // "minimal (adams)"
    int          rc;            // the pipeline's code: 0 or PD_ERR_SOLVER
    int          success;       // reached tf
    char         message[512];  // where and why it stopped, or "reached tf"
    char         reason[160];   // why, in a few words
    double       t_reached;     // s
    pd_run_stats stats;
    double       time_s;        // integration time, s
    double       max_g;         // max |g_i| over samples and links, m^2
    double       max_wu;        // max |W^T u|, m^2/s
    double       energy_err;    // max |E + W - E(0)|, J
    double       pos_err;       // max position difference to the reference, m
    int          n;             // samples delivered
    double*      g;             // max_i |g_i| per sample (n)
    double*      wu;            // max_i |(W^T u)_i| per sample (n)
    double*      energy;        // energy balance error per sample (n)
    double*      dpos;          // position difference per sample (n)
} pd_study_entry;

typedef struct pd_study {
    double          rtol, atol;     // the scenario's
    double          friction;       // N s/m, for the energy panel's wording
    int             nsample;
    double*         t;              // sample times (nsample)
    char            reference[256]; // how the reference was computed
    char            energy_note[200]; // why the energy balance cannot close, or ""
    int             nentry;
    pd_study_entry* entry;          // (nentry)
} pd_study;

typedef struct pd_study_wp {
    int     nentry;
    char    (*name)[40];    // (nentry)
    int     ntol;
    double  rtol[PD_STUDY_MAX_TOLS];
    int     repeats;
    char    reference[256];
    /* per entry e and tolerance k at [e * ntol + k] */
    int*    success;
    long*   steps;
    double* time_s;         // median integration time
    double* pos_err;        // max position difference to the reference
} pd_study_wp;

/* 0, PD_ERR_NOMEM, PD_ERR_INTERRUPTED, or PD_ERR_SOLVER when the reference
 * itself fails (err says why). */
int  pd_study_formulations(pd_scenario* sc, const volatile sig_atomic_t* cancel, pd_study* st,
                           char* err, size_t errlen);
void pd_study_free(pd_study* st);
int  pd_study_write_csv(const pd_study* st, FILE* fp);
int  pd_study_write_json(const pd_study* st, const pd_scenario* sc, FILE* fp);

int  pd_study_tolerances(pd_scenario* sc, const double* rtol, int ntol, int repeats,
                         const volatile sig_atomic_t* cancel, pd_study_wp* wp, char* err, size_t errlen);
void pd_study_wp_free(pd_study_wp* wp);
/* One row per formulation and tolerance; time_ms is the only column that
 * varies run to run. */
int  pd_study_wp_write_csv(const pd_study_wp* wp, FILE* fp);

#endif
