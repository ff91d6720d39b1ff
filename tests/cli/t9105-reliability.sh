#!/usr/bin/env bash
# Reliability (issue #14 and #12's directory ownership), one block per class
# of the adversarial pass: time arithmetic (1), memory refused up front (2),
# valid scenarios the solver must take and tolerances it must refuse (3),
# the file contract under every exit (5), input never silently ignored (6),
# long work bounded and shown (7), stdout errors and UTF-8 JSON.
# Every run has a timeout: a hang is a failure, not a stuck test.  TAP.
. "$(dirname "$0")/../lib/test-lib.sh"
json() { python3 -c "import json,sys; s=json.load(open(sys.argv[1], encoding='utf-8')); sys.exit(0 if ($2) else 1)" "$1" 2>/dev/null; }
rows() { echo $(( $(wc -l < "$1") - 1 )); }
# run NAME ARGS...: runs with a 120 s timeout into $T/NAME, rc in $rc, stderr in $T/NAME.err
run() { local name=$1; shift; rm -rf "$T/$name"; timeout 120 "$PD" run -q -o "$T/$name" "$@" 2>"$T/$name.err" >/dev/null; rc=$?; }
msg() { head -c 220 "$T/$1.err" | tr '\n' ' '; }
# bad NAME WORD ARGS...: exit 2, the message holds WORD, the directory was not created
bad() {
  local name=$1 word=$2; shift 2
  run "$name" "$@"
  [ $rc = 2 ] && grep -q -- "$word" "$T/$name.err" && [ ! -e "$T/$name" ]
  ok $? "$name: exit 2 naming '$word', nothing written (rc $rc: $(msg "$name"))"
}

# --- 1. time arithmetic ----------------------------------------------------------
run t_1e8 --set solver.t0=1e8 --set solver.tf=100000010 --no-video --no-figures
[ $rc = 0 ] && [ "$(ls "$T/t_1e8/frames" | wc -l)" = 151 ] && json "$T/t_1e8/summary.json" 's["success"] and s["t_end"] == 100000010'
ok $? "t0 = 1e8, tf = 1e8 + 10 with frames: no hang, 151 frames, tf reached (rc $rc)"
run t_neg --set solver.t0=-5e9 --set solver.tf=-4999999990 --no-video --no-figures
[ $rc = 0 ] && [ "$(ls "$T/t_neg/frames" | wc -l)" = 151 ]
ok $? "t0 = -5e9, span 10 s with frames: runs, 151 frames (rc $rc)"
bad t_1e15 "sample spacing" --set solver.t0=1e15 --set solver.tf=1000000000000010
bad t_huge "overflows" --set solver.t0=-1e308 --set solver.tf=1e308 $NOANIM
bad t_tiny "underflows" --set solver.tf=1e-200 $NOANIM
run t_small --set solver.tf=1e-100 $NOANIM
[ $rc = 0 ]; ok $? "tf = 1e-100: runs (rc $rc: $(msg t_small))"
bad t_fps "frame spacing" --set solver.t0=1e10 --set solver.tf=10000000100 --set solver.samples=100 --set animation.fps=100
run t_far --set solver.t0=-1e300 --set solver.tf=1e300 $NOANIM
[ $rc = 3 ] && grep -q 'max_steps' "$T/t_far.err"
ok $? "t0 = -1e300, tf = 1e300: a solver stop saying what to change, not success with 0 rows (rc $rc)"

# --- 2. memory refused up front ---------------------------------------------------
bad m_64 "max_memory" --set model.links=64 --set solver.samples=1e7
grep -q 'samples' "$T/m_64.err" && grep -q 'links' "$T/m_64.err"; ok $? "m_64: the message names samples and links"
bad m_small "max_memory" --set output.max_memory=1M --set solver.samples=1e6 $NOANIM
bad m_form "max_memory" --set output.max_memory=lots $NOANIM
run m_big --set output.max_memory=64G $NOANIM
[ $rc = 0 ]; ok $? "max_memory = 64G: the default run fits (rc $rc)"
if ldd "$PD" 2>/dev/null | grep -q 'libasan'; then
  skip "RLIMIT_AS 3 GiB: 8 links x 1e7 samples refused by the auto budget" "ASan needs unlimited address space"
else
  rm -rf "$T/m_as"
  ( ulimit -v 3000000; exec timeout 60 "$PD" run -q -o "$T/m_as" --set model.links=8 --set solver.samples=1e7 $NOANIM ) 2>"$T/m_as.err"; rc=$?
  [ $rc = 2 ] && grep -q 'max_memory (auto' "$T/m_as.err" && [ ! -e "$T/m_as" ]
  ok $? "RLIMIT_AS 3 GiB: 8 links x 1e7 samples refused by the auto budget (rc $rc: $(msg m_as))"
fi

# --- 3. valid scenarios IDA must take; tolerances it must refuse -----------------------
for a in model.links=17 model.links=20 model.spring=1e6 model.friction=1e6; do
  run "s_$a" --set "$a" $NOANIM
  [ $rc = 0 ] && json "$T/s_$a/summary.json" 's["success"]'
  ok $? "$a: succeeds (rc $rc: $(msg "s_$a"))"
done
run s_l17_spring --set model.links=17 --set model.spring=1e4 --set solver.tf=2 $NOANIM
[ $rc = 0 ]; ok $? "links = 17 with spring 1e4: succeeds (rc $rc: $(msg s_l17_spring))"
bad s_g "gravity" --set model.gravity=1e300
bad s_rtol "rtol" --set solver.rtol=1e-300
bad s_tol "rtol" --set solver.rtol=1e300 --set solver.atol=1e300
bad s_atol "atol" --set solver.atol=1
run s_steps --set solver.max_steps=10 $NOANIM
[ $rc = 3 ] && grep -q 'raise \[solver\] max_steps' "$T/s_steps.err"
ok $? "max_steps = 10: exit 3 saying what to change ($(msg s_steps))"

# --- 5. the file contract under every exit ---------------------------------------------
bad f_dpi "dpi" --set figures.dpi=0.01
mkdir -p "$T/f_frames"; : > "$T/f_frames/frames"
timeout 60 "$PD" run -q -o "$T/f_frames" 2>"$T/f_frames.err"; rc=$?
[ $rc = 2 ] && grep -q "'frames'" "$T/f_frames.err" && [ "$(ls -A "$T/f_frames")" = frames ]
ok $? "frames is a file: exit 2 before any write, the directory unchanged (rc $rc: $(msg f_frames))"
mkdir -p "$T/f_mp4/animation.mp4"
timeout 60 "$PD" run -q -o "$T/f_mp4" 2>"$T/f_mp4.err"; rc=$?
[ $rc = 2 ] && [ "$(ls -A "$T/f_mp4")" = animation.mp4 ]
ok $? "animation.mp4 is a directory: exit 2, the directory unchanged (rc $rc: $(msg f_mp4))"
rm -rf "$T/f_full"
( trap '' XFSZ; ulimit -f 16; exec timeout 60 "$PD" run -q -o "$T/f_full" $NOANIM ) 2>"$T/f_full.err"; rc=$?
[ $rc = 5 ] && grep -q 'trajectory.csv' "$T/f_full.err" && [ ! -e "$T/f_full" ]
ok $? "file size limit (full disk): exit 5 naming the file, no empty folder left (rc $rc: $(msg f_full))"
for sig in TERM HUP; do
  o="$T/f_sig$sig"; rm -rf "$o"
  timeout 120 "$PD" run -q -o "$o" --set animation.fps=60 2>"$o.err" & pid=$!
  for _ in $(seq 600); do ls "$o"/.pendulum.stage/frames/frame_*.png >/dev/null 2>&1 && break; sleep 0.1; done
  kill -$sig $pid; wait $pid; rc=$?
  [ $rc = 130 ] && json "$o/summary.json" 's["interrupted"]' && no_temps "$o" && [ ! -e "$o/animation.mp4" ] \
    && [ "$(ls "$o/frames" | wc -l)" -gt 0 ]
  ok $? "SIG$sig during frames: exit 130, summary says interrupted, frames kept, no partial video (rc $rc)"
done
# Two runs into one directory at once: the second is refused, the first unharmed.
o="$T/f_two"; rm -rf "$o"
timeout 120 "$PD" run -q -o "$o" --no-video --set animation.fps=30 2>"$T/f_two1.err" & pid=$!
for _ in $(seq 300); do [ -e "$o/.pendulum.lock" ] && break; sleep 0.1; done
timeout 60 "$PD" run -q -o "$o" $NOANIM 2>"$T/f_two2.err"; rc2=$?
wait $pid; rc1=$?
[ $rc2 = 2 ] && grep -q 'in use by another pendulum run' "$T/f_two2.err"
ok $? "second run into a busy directory: exit 2 with a message (rc $rc2: $(msg f_two2))"
[ $rc1 = 0 ] && [ "$(ls "$o/frames" | wc -l)" = 301 ] && [ -e "$o/report.pdf" ] && json "$o/summary.json" 's["success"]'
ok $? "the first run's files are all there (rc $rc1)"
# A rerun removes what the previous run wrote and this one does not, and nothing else.
o="$T/f_rerun"; rm -rf "$o"
timeout 120 "$PD" run -q -o "$o" --no-video >/dev/null 2>&1
echo mine > "$o/notes.txt"; echo mine > "$o/frames/notes.txt"
timeout 60 "$PD" run -q -o "$o" $NOANIM 2>"$T/f_rerun.err"; rc=$?
[ $rc = 0 ] && [ -e "$o/notes.txt" ] && [ -e "$o/frames/notes.txt" ] && [ -z "$(ls "$o/frames" | grep frame_)" ] \
  && [ ! -e "$o/figures" ] && [ ! -e "$o/report.pdf" ] && [ "$(ls "$o")" = "$(printf 'frames\nnotes.txt\nsummary.json\nswitches.csv\ntrajectory.csv')" ]
ok $? "rerun without frames and figures: the old frames, figures and report are gone, the user's files stay"
grep -qx 'trajectory.csv' "$o/.pendulum.manifest" && grep -qx 'summary.json' "$o/.pendulum.manifest" \
  && grep -qx 'switches.csv' "$o/.pendulum.manifest" && [ "$(grep -vc '^#' "$o/.pendulum.manifest")" = 3 ]
ok $? "the manifest lists exactly the run's files"
# SIGKILL in the middle of a rerun leaves the previous set, byte for byte.
o="$T/f_kill"; rm -rf "$o"
timeout 120 "$PD" run -q -o "$o" --no-video --set solver.tf=2 >/dev/null 2>&1
before=$(cd "$o" && find . -path ./.pendulum.lock -prune -o -type f -print | sort | xargs md5sum)
# (no timeout(1) here: SIGKILL must reach pendulum itself)
"$PD" run -q -o "$o" --no-video --set animation.fps=60 --set model.spring=5 >/dev/null 2>&1 & pid=$!
for _ in $(seq 600); do ls "$o"/.pendulum.stage/frames/frame_*.png >/dev/null 2>&1 && break; sleep 0.1; done
kill -KILL $pid; wait $pid 2>/dev/null
after=$(cd "$o" && find . -path ./.pendulum.lock -prune -o -path ./.pendulum.stage -prune -o -type f -print | sort | xargs md5sum)
[ -n "$before" ] && [ "$before" = "$after" ]
ok $? "SIGKILL during a rerun: the previous run's set is intact, no mix"
timeout 60 "$PD" run -q -o "$o" $NOANIM; rc=$?
[ $rc = 0 ] && [ ! -e "$o/.pendulum.stage" ] && [ ! -e "$o/frames" ]
ok $? "the next run discards the killed run's stage and replaces the set (rc $rc)"

# --- 6. input never silently ignored -----------------------------------------------------
printf '[model]\rlinks = 3\r' > "$T/cr.ini"
bad p_cr "cr.ini:1" "$T/cr.ini"
grep -q 'carriage return' "$T/p_cr.err"; ok $? "CR-only line ends: the message says why"
printf '[model]\nlinks = 3\n[solver] tf = 5\n' > "$T/junk.ini"
bad p_junk "junk.ini:3" "$T/junk.ini"
printf '[model] ; links\nlinks = 3\n' > "$T/comment.ini"
run p_comment "$T/comment.ini" $NOANIM
[ $rc = 0 ] && json "$T/p_comment/summary.json" 's["scenario"]["model"]["links"] == 3'
ok $? "a comment after a section header is fine, the keys are taken (rc $rc)"

# --- 7. long work: a bound on total steps, progress on a terminal -------------------------------
run w_total --set solver.max_total_steps=300 $NOANIM
[ $rc = 3 ] && grep -q 'max_total_steps' "$T/w_total.err" && [ "$(rows "$T/w_total/trajectory.csv")" -gt 0 ] \
  && [ "$(rows "$T/w_total/trajectory.csv")" -lt 500 ] && json "$T/w_total/summary.json" 'not s["success"]'
ok $? "max_total_steps = 300: exit 3 naming the key, partial data kept (rc $rc: $(msg w_total))"
bad w_form "max_total_steps" --set solver.max_total_steps=0
if command -v script >/dev/null; then
  rm -rf "$T/w_tty"
  timeout 120 script -qc "'$PD' run -o '$T/w_tty' $NOANIM --set solver.tf=300" /dev/null > "$T/w_tty.out" 2>&1
  tr '\r' '\n' < "$T/w_tty.out" | grep -aq '^integrating: t = .* s (.*%), [0-9]* steps'
  ok $? "terminal: a progress line during the integration"
else
  skip "terminal: a progress line during the integration" "script(1) missing"
fi

# --- stdout errors, UTF-8 JSON -----------------------------------------------------------
"$PD" run -o "$T/o_full" $NOANIM >/dev/full 2>"$T/o_full.err"; rc=$?
[ $rc = 5 ] && grep -q 'standard output' "$T/o_full.err"; ok $? "run >/dev/full: exit 5 with a message (rc $rc)"
"$PD" --help >/dev/full 2>/dev/null; rc=$?
[ $rc = 5 ]; ok $? "--help >/dev/full: exit 5 (rc $rc)"
d="$T/$(printf 'bad\xff\xfe name\xc3')"
timeout 60 "$PD" run -q -o "$d" $NOANIM; rc=$?
[ $rc = 0 ] && python3 -c "import json,sys; json.loads(open(sys.argv[1],'rb').read().decode('utf-8'))" "$d/summary.json"
ok $? "a directory name with invalid UTF-8: summary.json is valid UTF-8 JSON (rc $rc)"

finish
