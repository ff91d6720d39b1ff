#!/usr/bin/env bash
# The ensemble animation (issue 19): 100 chains x 151 frames at 700 x 700,
# PNG frames and the MP4, the default scenario (`pendulum run --set
# animation.ensemble=100 --no-figures`): the 99 further runs on the worker
# pool, every frame drawn from each run's own states.  Target: <= 3 s wall
# on an idle 2-core machine.  Prints wall and CPU (user + sys) of 3 runs and
# the machine's load, as wall time on a loaded machine says little.
set -u
PD=${PD_PENDULUM:?PD_PENDULUM not set}
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
for i in 1 2 3; do
    rm -rf "$T/out"
    /usr/bin/time -f "run $i: wall %e s, cpu %U + %S s" "$PD" run -q -o "$T/out" --no-figures \
        --set animation.ensemble=100 2>&1 || exit 1
done
n=$(ls "$T/out/frames" | wc -l)
echo "frames: $n, animation.mp4: $(stat -c %s "$T/out/animation.mp4") bytes"
