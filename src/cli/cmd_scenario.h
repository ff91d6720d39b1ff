/* cmd_scenario — `pendulum scenario [--keys | --list | --man | NAME]`: what a
 * scenario may contain, printed from the key table the parser reads
 * (pd_scenario_key_info), so the documentation cannot drift from the code.
 *   (none)   the embedded default as INI, a comment line per key (unit, range)
 *   --keys   one line per key: section.key  default  unit
 *   --list   the installed example scenarios (PD_DATADIR/scenarios, or
 *            $PENDULUM_DATADIR/scenarios), one per line with its first comment
 *   --man    the scdoc source of pendulum-scenario(5) (the build renders it)
 *   NAME     the installed example NAME (NAME.ini)
 * argv[0] is "scenario".  Returns the exit code: 0, or 2 for a usage error or
 * an unknown example. */
#ifndef PD_CMD_SCENARIO_H
#define PD_CMD_SCENARIO_H

#include "cli/cli.h"

int pd_cmd_scenario(pd_cli* cli, int argc, char** argv);

#endif
