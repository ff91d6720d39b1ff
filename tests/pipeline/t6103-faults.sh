#!/usr/bin/env bash
# Fault injection: a full disk (RLIMIT_FSIZE, and a small tmpfs where the
# machine allows mounting one), SIGINT during the run, SIGKILL in the middle
# of writing.  Whatever happens, no output file is ever half-written: every
# file present is complete and valid, and no temporary is left behind except
# by SIGKILL (which no program can clean up after; those are hidden
# dot-files that readers of frame_*.png etc. never match).
. "$(dirname "$0")/../lib/test-lib.sh"
at_exit 'umount "$T/small" 2>/dev/null'

csv_complete() {  # header + rows, every row with the header's column count
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad || NR<2}' "$1"
}
json_valid() { python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$1" 2>/dev/null; }
# Every frame_*.png in $1 is a whole PNG (signature ... IEND); prints the count.
frames_complete() {
  python3 - "$1" <<'PY'
import glob, os, sys
fs = sorted(glob.glob(os.path.join(sys.argv[1], "frame_*.png")))
for f in fs:
    d = open(f, "rb").read()
    if d[:8] != b"\x89PNG\r\n\x1a\n" or d[-8:-4] != b"IEND":
        sys.exit("incomplete: " + f)
print(len(fs))
PY
}
# Waits (up to 30 s) until $1 holds a frame_*.png: the run is then inside the animation.
# A run writes into DIR/.pendulum.stage until it ends (src/pipeline/outdir.h).
wait_frames() {
  for _ in $(seq 300); do
    ls "$1"/frame_*.png >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}
# Waits (up to 30 s) until the run holds its output directory's lock: its
# signal handlers are then installed (start-up may take a second when loaded).
wait_started() {
  for _ in $(seq 300); do
    [ -e "$1/.pendulum.lock" ] && return 0
    sleep 0.1
  done
  return 1
}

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
  # 2 MiB: the data and figures fit, the disk fills during the frames.
  mount -t tmpfs -o size=2m tmpfs "$T/small"
  "$PD" run -o "$T/small/out" -q 2>"$T/err5"; rc=$?
  good=0
  [ $rc = 5 ] || good=1
  grep -q 'No space' "$T/err5" || good=1
  # Either the complete files were committed, or (no room even for the list
  # of outputs) nothing is left: never a part, never an empty folder.
  if [ -e "$T/small/out" ]; then
    frames_complete "$T/small/out/frames" >/dev/null || good=1
    [ ! -e "$T/small/out/animation.mp4" ] && no_temps "$T/small/out" && csv_complete "$T/small/out/trajectory.csv" || good=1
  fi
  ok $good "2 MiB tmpfs filled by the frames: exit $rc (output error), complete files or none, no video, no temporaries ($(grep -o "PNG write failed.*" "$T/err5" | head -c 90))"
  umount "$T/small"
else
  skip "128 KiB tmpfs" "mount not permitted here; RLIMIT_FSIZE above covers the full-disk path"
  skip "128 KiB tmpfs: nothing half-written" "mount not permitted here"
  skip "2 MiB tmpfs filled by the frames" "mount not permitted here"
fi

# --- SIGINT during a long run ------------------------------------------------
o="$T/int"
"$PD" run -o "$o" --no-frames --no-video --no-figures -q --set solver.tf=100000 --set solver.samples=1000 \
  --set model.friction=0.01 2>"$T/err3" &
pid=$!
wait_started "$o"
sleep 0.3
kill -INT $pid
wait $pid; rc=$?
[ $rc = 130 ]; ok $? "SIGINT: exit 130 (got $rc)"
grep -q 'interrupted' "$T/err3"; ok $? "SIGINT: message ($(head -c 120 "$T/err3" | tr '\n' ' '))"
csv_complete "$o/trajectory.csv" && json_valid "$o/summary.json" && no_temps "$o"
ok $? "SIGINT: what was written is complete and valid"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['success'] is False and 'interrupted' in s['message']" "$o/summary.json"
ok $? "SIGINT: summary says the run was interrupted"

# --- SIGINT while frames are drawn ----------------------------------------------
o="$T/int_anim"
"$PD" run -o "$o" -q --set animation.fps=60 2>"$T/err4" &
pid=$!
wait_frames "$o/.pendulum.stage/frames"
kill -INT $pid
wait $pid; rc=$?
[ $rc = 130 ]; ok $? "SIGINT during the animation: exit 130 (got $rc)"
grep -q 'interrupted' "$T/err4"; ok $? "SIGINT during the animation: message ($(head -c 100 "$T/err4" | tr '\n' ' '))"
good=0
nf=$(frames_complete "$o/frames") || good=1
[ "$nf" -gt 0 ] && [ "$nf" -lt 601 ] || good=1
[ ! -e "$o/animation.mp4" ] && no_temps "$o" || good=1
ok $good "SIGINT during the animation: $nf complete frames kept, no video, no temporaries"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['interrupted'] is True" "$o/summary.json"
ok $? "SIGINT during the animation: summary says interrupted"

# --- SIGKILL while writing ----------------------------------------------------
o="$T/kill"
"$PD" run -o "$o" -q --set animation.fps=60 2>/dev/null &
pid=$!
wait_frames "$o/.pendulum.stage/frames"
sleep 0.2
kill -KILL $pid
wait $pid 2>/dev/null
good=0
for f in "$o"/*.csv; do [ -e "$f" ] || continue; csv_complete "$f" || good=1; done
for f in "$o"/*.json; do [ -e "$f" ] || continue; json_valid "$f" || good=1; done
if [ -d "$o/frames" ]; then frames_complete "$o/frames" >/dev/null || good=1; fi
ok $good "SIGKILL: every visible output file is complete (only hidden temporaries may remain)"

finish
