/* cmd_sweep — `pendulum sweep SWEEP.ini [-o DIR] [-j N] [--shard K/N]
 * [--set S.K=V]...` and `pendulum sweep --merge DIR`: many runs of one
 * scenario (src/sweep/sweep.h) on every core, or one shard of them for a cluster
 * job array, and the merge of the shards.  argv[0] is "sweep".  Returns the
 * exit code: 0 done (failed runs are rows), 2 bad input or a missing or
 * incomplete shard (nothing written), 4 figures failed, 130 interrupted
 * (finished rows kept; rerun to resume). */
#ifndef PD_CMD_SWEEP_H
#define PD_CMD_SWEEP_H

#include "cli/cli.h"

int pd_cmd_sweep(pd_cli* cli, int argc, char** argv);

#endif
