/* cmd_study — `pendulum study formulations|tolerances|all`: the formulations
 * side by side and the work-precision diagram (study.h, study_figures.h),
 * written into DIR/study/.  Exit codes as for run: 0, 2 bad input (nothing
 * written), 3 the reference run failed, 4 rendering, 130 interrupted. */
#ifndef PD_CMD_STUDY_H
#define PD_CMD_STUDY_H

#include "cli/cli.h"


int pd_cmd_study(pd_cli* cli, int argc, char** argv);

#endif
