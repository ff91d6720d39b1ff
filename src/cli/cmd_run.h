/* cmd_run — `pendulum run`: simulate one scenario and write its data,
 * figures, report.pdf, frames and animation (src/pipeline/pipeline.h).
 * argv[0] is "run".  Returns the exit code (cli.h's table). */
#ifndef PD_CMD_RUN_H
#define PD_CMD_RUN_H

#include "cli/cli.h"

int pd_cmd_run(pd_cli* cli, int argc, char** argv);

#endif
