#!/usr/bin/env bash
# Allocation failures are error exits with a message, never a crash (issue
# 23, class 3): a default run (frames, video, figures, report) under
# `ulimit -v 1048576` succeeds -- under a limit the process trims what it
# reserves (two malloc arenas, 1 MiB thread stacks; VmPeak ~0.54 GB instead of
# ~1.0 GB) -- and under tighter limits every outcome is exit 0, 2 or 4 with
# the reason on stderr: no signal, no solver failure (3) or output error (5)
# for memory that ran out in IDA, Mesa, GLib/Pango or libx264.  TAP.
. "$(dirname "$0")/../lib/test-lib.sh"

# AddressSanitizer maps terabytes of shadow memory at start: no address-space
# limit can apply to an instrumented build (the limit is what is tested).
if ldd "$PD" "$(dirname "$PD")/pendulum-full.so" 2>/dev/null | grep -q 'libasan'; then
  skip_all "an AddressSanitizer build cannot run under ulimit -v (its shadow memory is terabytes of address space)"
fi

(ulimit -v 1048576; exec "$PD" run -q -o "$T/gb") 2>"$T/err"; rc=$?
[ $rc = 0 ] && [ -s "$T/gb/animation.mp4" ] && [ -s "$T/gb/report.pdf" ] && [ -s "$T/gb/trajectory.csv" ]
ok $? "default run under a 1 GiB address-space limit: exit 0, every output ($(head -c 160 "$T/err"))"

for v in 400000 450000 500000 600000 700000; do
  rm -rf "$T/v"
  (ulimit -v $v; exec "$PD" run -q -o "$T/v") 2>"$T/err"; rc=$?
  case $rc in
    0) good=0 ;;
    2|4) [ -s "$T/err" ]; good=$? ;;
    *) good=1 ;;
  esac
  ok $good "ulimit -v $v: exit $rc, $( [ $rc = 0 ] && echo done || tail -c 160 "$T/err" | tr '\n' ' ')"
done
# the solver and data alone need much less
(ulimit -v 450000; exec "$PD" run $Q --set solver.samples=20000 -o "$T/small") 2>"$T/err"; rc=$?
[ $rc = 0 ] && [ -s "$T/small/trajectory.csv" ]; ok $? "no animation under 450 MB: exit 0 ($(head -c 120 "$T/err"))"
finish
