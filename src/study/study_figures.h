/* study_figures — the figures of `pendulum study`, on render/plot:
 *   formulations.{png,svg,pdf}   |g|, |W^T u|, energy (balance) error and the
 *                                position difference to the reference over t,
 *                                one line per formulation, log y axes; a failed
 *                                formulation is in the legend with where and why
 *   work_precision.{png,svg,pdf} max position error against log10 integration
 *                                time and against log10 steps, side by side
 *   report.pdf                   one page per study that was given
 * in the scenario's [output] formats, into dir (which must exist).
 */
#ifndef PD_STUDY_FIGURES_H
#define PD_STUDY_FIGURES_H

#include <stddef.h>

#include "scenario/scenario.h"
#include "study/study.h"

/* st or wp may be NULL (that study is left out).  Returns 0, PD_ERR_INPUT
 * (unwritable) or PD_ERR_RENDER with err set. */
int pd_study_figures_write(const pd_study* st, const pd_study_wp* wp, const pd_scenario* sc, const char* dir,
                           const char* font_file,
                           char* err, size_t errlen);

#endif
