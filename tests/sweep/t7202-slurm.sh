#!/usr/bin/env bash
# The shipped Slurm array script on a real, private, one-node Slurm: starts
# munged, slurmctld and slurmd with config, keys, logs and spool in a
# temporary directory (SLURM_CONF, own ports, node address 127.0.0.1),
# submits assets/slurm/sweep.sbatch with `sbatch --wait` as a 3-task array,
# waits for the merge job the array submits, and checks that sweep.csv
# equals the single-process run byte for byte.  The daemons it started are
# stopped by PID (also on failure), the directory removed.  A visible SKIP
# only when the daemons cannot be started here.  TAP output.
TEST_TMPROOT=/tmp   # T in /tmp, wherever $TMPDIR points: the daemons keep their files there
. "$(dirname "$0")/../lib/test-lib.sh"
PD=$(readlink -f "$PD")

[ "$(id -u)" = 0 ] || skip_all "needs root to run slurmd"
for b in munged slurmctld slurmd sbatch sinfo squeue scancel runuser; do
    command -v $b >/dev/null 2>&1 || [ -x /usr/sbin/$b ] || skip_all "$b not installed (Debian packages slurm-wlm munge)"
done
[ -r /etc/munge/munge.key ] || skip_all "no /etc/munge/munge.key (package munge)"
id munge >/dev/null 2>&1 || skip_all "no munge user"
PATH=$PATH:/usr/sbin

chmod 755 "$T"
stop_daemons() {
    # Jobs first (their steps are children of slurmd), then the daemons by PID.
    [ -f "$T/slurmctld.pid" ] && timeout 10 scancel --quiet --partition=pd 2>/dev/null
    for f in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munge/munged.pid"; do
        [ -s "$f" ] || continue
        p=$(cat "$f")
        kill "$p" 2>/dev/null || continue
        for i in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null
    done
}
at_exit stop_daemons

host=$(hostname -s)
base=$((20000 + $$ % 20000))
mkdir -p "$T/munge" "$T/ctld" "$T/spool" "$T/out"
cp /etc/munge/munge.key "$T/munge/munge.key"
chown -R munge:munge "$T/munge"; chmod 700 "$T/munge"; chmod 600 "$T/munge/munge.key"
cat > "$T/slurm.conf" <<CONF
ClusterName=pdtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/ctld
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=pd Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf

runuser -u munge -- munged --force --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed" \
    >/dev/null 2>&1 || skip_all "munged does not start: $(tail -1 "$T/munge/munged.log" 2>/dev/null)"
for i in $(seq 1 50); do [ -S "$T/munge/munge.sock" ] && break; sleep 0.1; done
slurmctld -c >/dev/null 2>&1 || skip_all "slurmctld does not start: $(tail -1 "$T/slurmctld.log" 2>/dev/null)"
slurmd >/dev/null 2>&1 || skip_all "slurmd does not start: $(tail -1 "$T/slurmd.log" 2>/dev/null)"
state=
for i in $(seq 1 150); do
    state=$(timeout 5 sinfo -h -o %t 2>/dev/null | head -1)
    [ "$state" = idle ] && break
    sleep 0.2
done
[ "$state" = idle ] || skip_all "the node does not come up (sinfo: '${state}'; $(tail -1 "$T/slurmd.log" 2>/dev/null))"
ok 0 "private Slurm up: munged, slurmctld, slurmd; node idle"

# A small flip map: 6 x 5 starts, 3 shards.
cat > "$T/s.ini" <<'INI'
[model]
links = 2
length = 1.0
spring = 0
[initial]
theta1 = 0
theta2 = 0
[solver]
tf = 3
rtol = 1e-6
atol = 1e-8
samples = 2
[output]
formats = png
[sweep]
initial.theta1 = -150:150:6
initial.theta2 = -160:160:5
stop_at = first_flip
INI
"$PD" sweep "$T/s.ini" -o "$T/single" -j 2 -q; ok $? "single-process sweep"

cd "$T/out"
PENDULUM=$PD timeout 180 sbatch --wait --array=0-2 --cpus-per-task=1 --output="$T/out/task-%a.log" \
    "$SRC/assets/slurm/sweep.sbatch" "$T/s.ini" "$T/cl" >"$T/sbatch.out" 2>&1
rc=$?
ok $rc "sbatch --wait of the array script: all tasks succeeded (rc $rc; $(tr '\n' ' ' < "$T/sbatch.out" | head -c 200))"
ls -d "$T/cl/shards/0-of-3" "$T/cl/shards/1-of-3" "$T/cl/shards/2-of-3" >/dev/null 2>&1
ok $? "three shard directories K-of-3"
# The merge job runs once the array is done.
for i in $(seq 1 300); do
    [ -f "$T/cl/sweep.csv" ] && [ -z "$(timeout 5 squeue -h 2>/dev/null)" ] && break
    sleep 0.2
done
[ -f "$T/cl/sweep.csv" ]; ok $? "the dependent merge job wrote sweep.csv ($(cat "$T"/cl/merge-*.log 2>/dev/null | tr '\n' ' ' | head -c 200))"
cmp -s "$T/single/sweep.csv" "$T/cl/sweep.csv"; ok $? "cluster sweep.csv byte-identical to the single-process run"
[ -f "$T/cl/figures/heatmap_first_flip_t.png" ]; ok $? "the merge drew the flip-time heatmap"
"$PD" sweep --merge "$T/cl" -q && cmp -s "$T/single/sweep.csv" "$T/cl/sweep.csv"; ok $? "merging again by hand: same table"

finish
