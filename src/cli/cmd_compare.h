/* cmd_compare — `pendulum compare EXPECTED ACTUAL [options]`, the CI visual
 * regression check: two PNGs, two videos or two directories, compared by
 * render/compare/compare.h.  argv[0] is "compare".  Returns the exit code:
 * 0 all pass, 1 some pair differs (or a file is missing on one side),
 * 2 usage error or unreadable input. */
#ifndef PD_CMD_COMPARE_H
#define PD_CMD_COMPARE_H

#include "cli/cli.h"

int pd_cmd_compare(pd_cli* cli, int argc, char** argv);

#endif
