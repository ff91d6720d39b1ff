#!/usr/bin/env bash
# One exit table (src/cli/cli.h): every command driven into every class of
# failure it can meet — bad input, solver stop, output error (the file-size
# limit, /dev/full), memory budget, interrupt (SIGINT, SIGTERM, SIGHUP) —
# exits with the class's one code and says the same words for the same
# cause.  A class a command cannot meet is named as such, not skipped.
# TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
# expect CODE NAME CMD...: runs CMD with stderr in $T/NAME.err, checks the code
expect() {
  local want=$1 name=$2; shift 2
  "$@" >"$T/$name.out" 2>"$T/$name.err"; rc=$?
  [ "$rc" = "$want" ]; ok $? "$name: exit $want (got $rc: $(head -c 200 "$T/$name.err" | tr '\n' ' '))"
}
has() { grep -q -- "$2" "$T/$1.err"; ok $? "$1: says '$2'"; }
NOANIM="--no-frames --no-video"

# A finished run for plot, a small sweep, a study scenario.
"$PD" run -q -o "$T/r1" --no-frames --no-video --no-figures --set solver.tf=0.5 --set solver.samples=20
sweep_ini "$T/s.ini" 0.5 "model.spring = 0, 1"
G="$SRC/tests/golden/default/frames"

# --- bad input: 2, nothing written ---------------------------------------------------
expect 2 run_input   "$PD" run -o "$T/bi_run" --set solver.tf=abc
has run_input "solver.tf"
[ ! -e "$T/bi_run" ]; ok $? "run_input: nothing written"
expect 2 sweep_input "$PD" sweep "$T/s.ini" -o "$T/bi_sweep" --set solver.tf=abc
has sweep_input "solver.tf"
expect 2 study_input "$PD" study formulations --set solver.tf=abc
has study_input "solver.tf"
expect 2 plot_input  "$PD" plot "$T/nonexistent" -o "$T/bi_plot"
has plot_input "nonexistent"
expect 2 compare_input "$PD" compare "$T/nonexistent.png" "$G/frame_0000.png"
has compare_input "nonexistent"
expect 2 run_sweepfile "$PD" run -q -o "$T/bi_swf" "$T/s.ini"
has run_sweepfile "pendulum sweep FILE"
expect 2 scenario_input "$PD" scenario no_such_example
has scenario_input "no_such_example"

# --- solver stop: 3, the partial result kept ----------------------------------------
expect 3 run_solver "$PD" run -q -o "$T/so_run" $NOANIM --no-figures --set solver.max_total_steps=300
has run_solver "max_total_steps"
[ -s "$T/so_run/trajectory.csv" ]; ok $? "run_solver: the partial trajectory is kept"
expect 3 study_solver "$PD" study formulations -o "$T/so_study" --set solver.max_total_steps=300 -q
echo "# sweep: a run's solver stop is a row (success = false), the sweep exits 0 — no class 3"
expect 0 sweep_solver "$PD" sweep "$T/s.ini" -o "$T/so_sweep" -q --set solver.max_total_steps=5
grep -q false "$T/so_sweep/sweep.csv"; ok $? "sweep_solver: the failed run is a row"
echo "# plot, compare, scenario run no solver: no class 3"

# --- output error: 5, the errno's own words --------------------------------------------
# The file-size limit: the first figure (a PNG of some 60 KB) passes 16 KB.
lim() { ( ulimit -f 16; exec "$@" ); }
expect 5 run_efbig lim "$PD" run -q -o "$T/o_run" $NOANIM
has run_efbig "File too large"
expect 5 study_efbig lim "$PD" study formulations -q -o "$T/o_study" --set solver.tf=1
has study_efbig "File too large"
sweep_ini "$T/big.ini" 0.5 "model.spring = 0:4:40"
expect 5 sweep_efbig lim "$PD" sweep "$T/big.ini" -q -o "$T/o_sweep"
has sweep_efbig "File too large"
expect 5 plot_efbig lim "$PD" plot "$T/r1" -o "$T/o_plot"
has plot_efbig "File too large"
# compare's report: a JUnit file past the limit (ulimit counts 512-byte blocks)
head -c 20000 /dev/zero | tr '\0' 'x' > "$T/long"
mkdir -p "$T/ce" "$T/ca"
for i in $(seq 1 40); do cp "$G/frame_0000.png" "$T/ce/a_$(cat "$T/long" | head -c 150)_$i.png"; cp "$G/frame_0075.png" "$T/ca/a_$(cat "$T/long" | head -c 150)_$i.png"; done
expect 5 compare_efbig bash -c "ulimit -f 1; exec '$PD' compare '$T/ce' '$T/ca' --junit '$T/o_junit.xml'"
has compare_efbig "File too large"
# Standard output that cannot be written.
for c in "run --help" "sweep --help" "study --help" "plot --help" "scenario" "compare --help"; do
  name="stdout_${c%% *}"
  "$PD" $c >/dev/full 2>"$T/$name.err"; rc=$?
  [ $rc = 5 ] && grep -q "cannot write to standard output" "$T/$name.err"
  ok $? "$c > /dev/full: exit 5, 'cannot write to standard output' (got $rc)"
done

# --- memory budget: refused up front, 2 ---------------------------------------------------
expect 2 run_budget "$PD" run -q -o "$T/m_run" $NOANIM --set output.max_memory=1M --set solver.samples=1e6
has run_budget "max_memory"
expect 2 sweep_budget "$PD" sweep "$T/s.ini" -q -o "$T/m_sweep" --set output.max_memory=1M --set solver.samples=1e6
has sweep_budget "max_memory"
expect 2 study_budget "$PD" study formulations -q -o "$T/m_study" --set output.max_memory=1M --set solver.samples=1e6
has study_budget "max_memory"
echo "# plot, compare, scenario hold no run's memory: no budget (their inputs are bounded by their readers)"

# --- interrupt: 130 for SIGINT, SIGTERM and SIGHUP alike ----------------------------------
sweep_ini "$T/slow.ini" 30 "model.spring = 0:60:40"
# stop SIG NAME CMD...: starts CMD, waits for WAITFILE, sends SIG, checks 130
stop() {
  local sig=$1 name=$2 wait_for=$3; shift 3
  "$@" >"$T/$name.out" 2>"$T/$name.err" & local pid=$!
  for _ in $(seq 1 150); do [ -e "$wait_for" ] && break; sleep 0.1; done
  sleep 0.3
  kill -"$sig" $pid; wait $pid; rc=$?
  [ $rc = 130 ]; ok $? "$name: SIG$sig gives exit 130 (got $rc: $(head -c 160 "$T/$name.err" | tr '\n' ' '))"
}
for sig in INT TERM HUP; do
  stop $sig "sweep_$sig" "$T/i_sweep_$sig/sweep.rows" "$PD" sweep "$T/slow.ini" -j 1 -q -o "$T/i_sweep_$sig"
  stop $sig "run_$sig" "$T/i_run_$sig" "$PD" run -q -o "$T/i_run_$sig" $NOANIM --no-figures --set solver.tf=2000 --set solver.samples=2000
done
grep -q "interrupted" "$T/sweep_HUP.err" && grep -q "interrupted" "$T/run_HUP.err"
ok $? "SIGHUP: sweep and run both say 'interrupted'"
stop HUP study_HUP "$T/i_study" "$PD" study tolerances -q -o "$T/i_study" --set solver.tf=200
echo "# plot checks the flag between figures and --merge before its commit, each in well under a second here;"
echo "# compare and scenario keep the default action (the launcher runs compare without the module's handlers)"

# --- one output-directory contract: a directory another process holds is refused ------
if command -v flock >/dev/null; then
  for c in run sweep study plot; do
    d="$T/lock_$c"; [ $c = study ] && d="$T/lock_study/study"
    mkdir -p "$d"; : > "$d/.pendulum.lock"
    flock "$d/.pendulum.lock" sleep 30 & holder=$!
    sleep 0.3
    case $c in
      run)   "$PD" run -q -o "$d" $NOANIM --set solver.tf=0.5 ;;
      sweep) "$PD" sweep "$T/s.ini" -q -o "$d" ;;
      study) "$PD" study formulations -q -o "$T/lock_study" --set solver.tf=0.5 ;;
      plot)  "$PD" plot "$T/r1" -o "$d" ;;
    esac >/dev/null 2>"$T/lock_$c.err"; rc=$?
    kill $holder 2>/dev/null; wait $holder 2>/dev/null
    [ $rc = 2 ] && grep -q "in use\|lock\|pid" "$T/lock_$c.err" && [ -z "$(ls "$d")" ]
    ok $? "$c into a locked directory: exit 2, refused, nothing written (got $rc: $(head -c 160 "$T/lock_$c.err"))"
  done
else
  skip "locked output directories" "no flock(1)"
fi

finish
