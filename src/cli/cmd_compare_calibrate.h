/* cmd_compare_calibrate — `pendulum compare --calibrate EXPECTED ACTUAL... -o FILE
 * [--factor F]` and `--flaky` (render/compare/compare_calibrate.h): the
 * operands and the output checked, the comparisons run, the manifest
 * written, the flaky files listed.  Returns the exit code: 0 done (no flaky
 * file), 1 some file's verdict changes between the runs (--flaky), 2 usage
 * or unreadable input, 5 the manifest could not be written. */
#ifndef PD_CMD_COMPARE_CALIBRATE_H
#define PD_CMD_COMPARE_CALIBRATE_H

#include "cli/cli.h"
#include "compare/compare.h"

int pd_cmd_compare_calibrate(pd_cli* cli, const pdc_settings* s, int nop, char** op, int calibrate,
                             int flaky, double factor, const char* output, int json);

#endif
