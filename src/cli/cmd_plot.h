/* cmd_plot — `pendulum plot DIR1 DIR2 ... [-o DIR] [--label L]... [-f LIST]`:
 * several finished runs overlaid in one set of figures, read back from their
 * trajectory.csv and summary.json (src/data/rundir.h):
 *   DIR/diagnostics.{png,svg,pdf}  constraints, dlambda/dt, |dnu/dt| of every run
 *   DIR/energy.{png,svg,pdf}       total energy E (and E + W_diss with friction),
 *                                  the work done against friction
 *   DIR/path.{png,svg,pdf}         every mass's path, equal aspect (figure_path.h)
 * One colour per run (the tab10 cycle), labelled by --label (one per run, in
 * order) or the directory's name.  Every input is read and checked before
 * anything is written.  argv[0] is "plot".  Returns the exit code: 0, 2 for
 * usage or a malformed file (the message names the file and line), 4 when
 * drawing fails.
 */
#ifndef PD_CMD_PLOT_H
#define PD_CMD_PLOT_H

#include "cli/cli.h"

int pd_cmd_plot(pd_cli* cli, int argc, char** argv);

#endif
