/* summary — what a run amounts to: the digest (constraint maxima, energy
 * deviation, switch times per joint, validity warnings) and summary.json.
 * Timings live under the single key "timings_s", so everything else in the
 * file is identical for identical input on one machine; "environment" holds
 * the stack the run was made with (src/pipeline/environment.h), the part that
 * differs between machines and that `pendulum compare` reports on. */
#ifndef PD_SUMMARY_H
#define PD_SUMMARY_H

#include <stdio.h>

#include "model/model.h"
#include "solver/run.h"
#include "scenario/scenario.h"
#include "model/start.h"
#include "data/trajectory.h"

typedef struct pd_digest {
    int      nc, njoint;
    double*  max_abs_constraint;  // over the samples and the end state (nc); NaN if none measured
    double   energy_deviation;    // max - min of the total energy over the same, J; NaN under two states
    int      friction;            // the model has friction (the balance below applies)
    double   dissipated;          // work done against friction, t0 to the last sample, J
    double   balance_error;       // max - min of total + dissipated, J (NaN if unknown)
    int*     nswitch;             // torque switches per joint (njoint)
    double** switch_t;            // switch times per joint (njoint)[nswitch]
    int      nwarning;
    char**   warning;             // validity warnings (nwarning)
} pd_digest;

int  pd_digest_make(pd_digest* d, const pd_model* m, const pd_traj* tr, const pd_run_data* rd);
void pd_digest_free(pd_digest* d);

enum { PD_T_START, PD_T_INTEGRATION, PD_T_OUTPUT, PD_T_FIGURES, PD_T_ANIMATION, PD_T_TOTAL, PD_NTIMING };

typedef struct pd_summary_input {
    const pd_scenario*     scenario;
    const pd_start_report* start;
    const pd_run_data*     run;
    const pd_digest*       digest;
    double                 timing[PD_NTIMING];   // seconds; < 0 = stage not run
    int                    interrupted;          // SIGINT stopped a stage
    const char*            font_requested;       // non-NULL when the figures fell back
    const char*            font_used;            //   to this font: not byte-reproducible
    int                    nenv;                 // the environment fingerprint's components
    const char* const*     env_key;              //   their names ("FreeType") (nenv)
    const char* const*     env_value;            //   and versions ("2.12.1") (nenv)
    /* issue 19, phase space: written under "analysis" when asked for */
    int                    nfrequency;           // dominant frequencies; -1 = no spectrum
    const double*          frequency_hz;         // Hz, strongest first (nfrequency)
    const double*          frequency_rel;        // power over its link's largest (nfrequency)
    int                    section_points;       // Poincare crossings kept; -1 = no section
} pd_summary_input;

/* Writes the summary as JSON to fp.  0 or negative. */
int pd_summary_write(const pd_summary_input* in, FILE* fp);

#endif
