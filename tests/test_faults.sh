#!/usr/bin/env bash
# Fault injection: a full disk (RLIMIT_FSIZE, and a small tmpfs where the
# machine allows mounting one), SIGINT during the run, SIGKILL in the middle
# of writing.  Whatever happens, no output file is ever half-written: every
# file present is complete and valid, and no temporary is left behind except
# by SIGKILL (which no program can clean up after; those are hidden
# dot-files that readers of frame_*.png etc. never match).
set -u
PD=${PD_PENDULUM:?}
T=$(mktemp -d)
trap 'umount "$T/small" 2>/dev/null; rm -rf "$T"' EXIT
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
skip() { n=$((n+1)); echo "ok $n - $1 # SKIP $2"; }

csv_complete() {  # header + rows, every row with the header's column count
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad || NR<2}' "$1"
}
json_valid() { python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$1" 2>/dev/null; }
no_temps() { [ -z "$(find "$1" -name '.*.tmp.*' 2>/dev/null)" ]; }

# --- full disk via RLIMIT_FSIZE: writes past 16 KiB fail with EFBIG ---------
o="$T/fsize"
( trap '' XFSZ; ulimit -f 32; exec "$PD" run -o "$o" --no-frames --no-video --no-figures -q ) 2>"$T/err"; rc=$?
[ $rc != 0 ]; ok $? "file size limit: non-zero exit ($rc)"
grep -q 'trajectory.csv' "$T/err"; ok $? "message names the file: $(head -c 150 "$T/err")"
[ ! -e "$o/trajectory.csv" ] && no_temps "$o"; ok $? "no trajectory.csv and no temporary left"

# --- a real small filesystem, if this machine lets us mount one -----------
mkdir -p "$T/small"
if mount -t tmpfs -o size=128k tmpfs "$T/small" 2>/dev/null; then
  "$PD" run -o "$T/small/out" --no-frames --no-video --no-figures -q 2>"$T/err2"; rc=$?
  [ $rc != 0 ] && grep -q 'No space' "$T/err2"; ok $? "128 KiB tmpfs: failure reported ($rc: $(head -c 120 "$T/err2"))"
  { [ ! -e "$T/small/out/trajectory.csv" ] || csv_complete "$T/small/out/trajectory.csv"; } && no_temps "$T/small/out"
  ok $? "128 KiB tmpfs: nothing half-written"
  umount "$T/small"
else
  skip "128 KiB tmpfs" "mount not permitted here; RLIMIT_FSIZE above covers the full-disk path"
  skip "128 KiB tmpfs: nothing half-written" "mount not permitted here"
fi

# --- SIGINT during a long run ------------------------------------------------
o="$T/int"
"$PD" run -o "$o" --no-frames --no-video --no-figures -q --set solver.tf=100000 --set solver.samples=1000 \
  --set model.friction=0.01 2>"$T/err3" &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid; rc=$?
[ $rc = 130 ]; ok $? "SIGINT: exit 130 (got $rc)"
grep -q 'interrupted' "$T/err3"; ok $? "SIGINT: message ($(head -c 120 "$T/err3" | tr '\n' ' '))"
csv_complete "$o/trajectory.csv" && json_valid "$o/summary.json" && no_temps "$o"
ok $? "SIGINT: what was written is complete and valid"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['success'] is False and 'interrupted' in s['message']" "$o/summary.json"
ok $? "SIGINT: summary says the run was interrupted"

# --- SIGKILL while writing ----------------------------------------------------
o="$T/kill"
"$PD" run -o "$o" -q --no-video --set solver.samples=200000 2>/dev/null &
pid=$!
sleep 0.8
kill -KILL $pid
wait $pid 2>/dev/null
good=0
for f in "$o"/*.csv; do [ -e "$f" ] || continue; csv_complete "$f" || good=1; done
for f in "$o"/*.json; do [ -e "$f" ] || continue; json_valid "$f" || good=1; done
if [ -d "$o/frames" ]; then
  for f in "$o"/frames/frame_*.png; do [ -e "$f" ] || continue; python3 - "$f" <<'PY' || good=1
import sys, zlib, struct
d = open(sys.argv[1], 'rb').read()
assert d[:8] == b'\x89PNG\r\n\x1a\n' and d[-8:-4] == b'IEND'
PY
  done
fi
ok $good "SIGKILL: every visible output file is complete (only hidden temporaries may remain)"

echo "1..$n"
[ $failed = 0 ]
