#!/usr/bin/env bash
# `pendulum run` end to end through the CLI: the default run's files, the
# solver-failure path, and bad input (exit 2, one message naming the
# problem, nothing written).  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"


# --- the default run -------------------------------------------------------
"$PD" --version | grep -q '^pendulum [0-9]'; ok $? "--version"
"$PD" --help | grep -q 'Usage: pendulum COMMAND'; ok $? "--help"
"$PD" run --help | grep -q -- '--set'; ok $? "run --help"
"$PD" >/dev/null 2>&1; [ $? = 2 ]; ok $? "no command: exit 2"

out="$T/default"
"$PD" run -o "$out" $NOANIM >"$T/stdout" 2>"$T/stderr"; rc=$?
ok $rc "default run exits 0"
grep -q 'success' "$T/stdout" && grep -q 'steps' "$T/stdout" && grep -q 'energy deviation' "$T/stdout" && grep -q 'wall time' "$T/stdout"
ok $? "human summary: success, steps, energy deviation, wall time"
[ "$(wc -l < "$out/trajectory.csv")" = 501 ]; ok $? "trajectory.csv: header + 500 samples"
head -1 "$out/trajectory.csv" | grep -qx 't,x1,y1,x2,y2,x1d,y1d,x2d,y2d,lam1,lam2,nu1,nu2,lam1d,lam2d,nu1d,nu2d,constraint1,constraint2,kinetic,potential,spring,total,dissipated,torque_dir1,X1,Y1,X2,Y2,theta1,theta2,omega1,omega2'
ok $? "trajectory.csv columns"
python3 - "$out/summary.json" "$out/trajectory.csv" <<'PY'
import json, sys, csv
s = json.load(open(sys.argv[1]))
assert s["success"] is True, s["message"]
assert abs(s["t_end"] - 10) < 1e-12
for k in ["steps", "residual_evals", "jacobian_evals", "linear_setups", "error_test_failures",
          "nonlinear_iterations", "nonlinear_convergence_failures"]:
    assert isinstance(s["stats"][k], int) and s["stats"][k] >= 0, k
assert s["stats"]["steps"] > 1000
assert len(s["max_abs_constraint"]) == 2 and max(s["max_abs_constraint"]) <= 1e-9
assert 0 <= s["energy_deviation"] <= 1e-6
assert len(s["torque_switch_times"]) == 1 and len(s["torque_switch_times"][0]) == 11
assert abs(s["torque_switch_times"][0][0] - 1.0219669244982577) < 1e-6
assert s["validity_warnings"] == []
ir = s["initial_residuals"]
assert ir["F"] < 1e-12 and ir["WT_qdot"] < 1e-12 and ir["d_dt_WT_u"] < 1e-12
for k in ["initial_conditions", "integration", "output", "total"]:
    assert s["timings_s"][k] >= 0, k
sc = s["scenario"]
assert sc["model"]["links"] == 2 and sc["solver"]["samples"] == 500 and sc["solver"]["rtol"] == 1e-10
rows = list(csv.DictReader(open(sys.argv[2])))
e = [float(r["total"]) for r in rows]
assert abs(max(e) - min(e) - s["energy_deviation"]) < 1e-15
assert rows[0]["torque_dir1"] == "-1" and rows[1]["torque_dir1"] == "1"
PY
ok $? "summary.json: keys, values and consistency with the CSV"
ls -A "$out" | grep -q 'tmp' ; [ $? != 0 ]; ok $? "no temporary files left"

"$PD" run "$SRC/assets/scenarios/seed.ini" -o "$T/seed" $NOANIM -q >"$T/q" 2>&1; rc=$?
[ $rc = 0 ] && [ ! -s "$T/q" ]; ok $? "-q prints nothing"
cmp -s "$out/trajectory.csv" "$T/seed/trajectory.csv"; ok $? "seed.ini gives the same trajectory as the embedded default"

"$PD" run -o "$T/over" $NOANIM -q --set solver.tf=2 --set solver.samples=11 --set model.friction=0.5
[ "$(wc -l < "$T/over/trajectory.csv")" = 12 ] && tail -1 "$T/over/trajectory.csv" | grep -q '^2,'
ok $? "--set overrides: tf = 2, 11 samples"

"$PD" run -o "$T/n3" $NOANIM -q --set model.links=3 --set solver.tf=2
head -1 "$T/n3/trajectory.csv" | grep -q 'x3,y3' && head -1 "$T/n3/trajectory.csv" | grep -q 'torque_dir2'
ok $? "three links through --set model.links=3"

# --- progress line: only on a terminal, never with -q -----------------------
if command -v script >/dev/null; then
  script -qc "'$PD' run -o '$T/tty' --no-figures --set solver.tf=2" /dev/null > "$T/tty.out" 2>&1
  tr '\r' '\n' < "$T/tty.out" | grep -aq '^frames 31/31 .*fps'; ok $? "terminal: updating progress line (frames done/total, fps, ETA)"
  script -qc "'$PD' run -o '$T/tty' --no-figures --set solver.tf=2 -q" /dev/null > "$T/ttyq.out" 2>&1
  ! grep -aq 'frames' "$T/ttyq.out"; ok $? "terminal with -q: no progress line"
else
  skip "progress line" "script(1) missing"
fi
"$PD" run -o "$T/pipe" --no-figures --set solver.tf=2 | cat > "$T/pipe.out"
! grep -aq 'frames [0-9]' "$T/pipe.out"; ok $? "stdout not a terminal: no progress line"

# --- solver failure ----------------------------------------------------------
"$PD" run -o "$T/fail" $NOANIM -q --set solver.max_steps=30 --set solver.samples=3 2>"$T/err"; rc=$?
[ $rc = 3 ]; ok $? "solver failure: exit 3 (got $rc)"
grep -q 'max_steps' "$T/err" && grep -q 't = ' "$T/err"; ok $? "says where and why: $(head -c 160 "$T/err")"
python3 -c "import json,sys; s=json.load(open('$T/fail/summary.json')); assert s['success'] is False and s['t_end'] < 10 and 'max_steps' in s['message']"
ok $? "summary.json written with success: false"
[ "$(wc -l < "$T/fail/trajectory.csv")" = 2 ]; ok $? "partial trajectory kept (the t0 row)"

"$PD" run -o "$T/fail2" -q --no-frames --no-video --set solver.max_steps=100 --set solver.samples=100 2>/dev/null; rc=$?
[ $rc = 3 ] && [ -s "$T/fail2/figures/diagnostics.png" ] && [ -s "$T/fail2/figures/torque_direction.svg" ] && [ -s "$T/fail2/report.pdf" ]
ok $? "solver failure: the partial run's figures and report.pdf are still drawn"
python3 -c "
import re, sys
d = open(sys.argv[1], 'rb').read()
n = len(re.findall(rb'/Type\s*/Page[^s]', d))
assert n == 4, n
" "$T/fail2/report.pdf"
ok $? "report.pdf: diagnostics, torque direction, path and the summary page"
n_rows=$(($(wc -l < "$T/fail2/trajectory.csv") - 1))
[ "$n_rows" -gt 1 ] && [ "$n_rows" -lt 100 ]; ok $? "partial trajectory has $n_rows of 100 rows"

# --- bad input -----------------------------------------------------------------
# bad NAME EXPECT... -- ARGS: exit 2, each EXPECT in the one-line message, no output.
bad() {
  local name=$1; shift
  local expect=()
  while [ "$1" != "--" ]; do expect+=("$1"); shift; done; shift
  local o="$T/bad_out"
  rm -rf "$o"
  "$PD" run -o "$o" "$@" >"$T/bo" 2>"$T/be"; local rc=$?
  local good=0
  [ $rc = 2 ] || good=1
  for e in "${expect[@]}"; do grep -qF -- "$e" "$T/be" || good=1; done
  [ "$(wc -l < "$T/be")" -le 2 ] || good=1
  if [ -e "$o" ] && [ -n "$(ls -A "$o" 2>/dev/null)" ]; then good=1; fi
  ok $good "bad input: $name -> exit $rc: $(head -c 200 "$T/be" | tr '\n' ' ')"
}
ini() { printf '%b' "$2" > "$T/$1"; echo "$T/$1"; }

bad "missing file" "nope.ini" -- "$T/nope.ini"
bad "unknown section" "[bogus]" -- "$(ini a.ini '[bogus]\nx = 1\n')"
bad "unknown key" "colour" -- "$(ini b.ini '[model]\ncolour = red\n')"
bad "malformed number" "mass" "1.0abc" "c.ini:2" -- "$(ini c.ini '[model]\nmass = 1.0abc\n')"
bad "nan" "gravity" "nan" -- "$(ini d.ini '[model]\ngravity = nan\n')"
bad "1e400" "spring" "1e400" -- "$(ini e.ini '[model]\nspring = 1e400\n')"
bad "wrong list length" "length" "1,2,3" -- "$(ini f.ini '[model]\nlinks = 2\nlength = 1,2,3\n')"
bad "mass <= 0" "mass" "0" -- --set model.mass=0
bad "length < 0" "length" "-2" -- --set model.length=-2
bad "gravity < 0" "gravity" "-9.81" -- --set model.gravity=-9.81
bad "tf <= t0" "tf" "0" -- --set solver.tf=0
bad "samples < 2" "samples" "1" -- --set solver.samples=1
bad "rtol <= 0" "rtol" "0" -- --set solver.rtol=0
bad "atol < 0" "atol" "-1e-9" -- --set solver.atol=-1e-9
bad "bad --set syntax" "--set" "solver.tf" -- --set solver.tf
bad "--set unknown section" "nosuch" -- --set nosuch.key=1
bad "links = 0" "links" "0" -- --set model.links=0
bad "links = 10000" "links" "10000" -- --set model.links=10000
bad "position far off the link" "link 1" -- --set initial.x1=1.9
bad "absurd samples" "samples" "1000000000" -- --set solver.samples=1000000000
bad "directory as scenario" "$T" -- "$T"
touch "$T/afile"
bad "output dir is a file" "afile" "not a directory" -- --set "output.dir=$T/afile"
bad "unknown option" "--bogus" -- --bogus
bad "two scenarios" "more than one scenario" -- a.ini b.ini
bad "bad format" "formats" "gif" -- --format png,gif
bad "msaa 3" "msaa" "3" -- --set animation.msaa=3
printf '\x7fELF\x02\x01\x00\x00\xff\xfe garbage \x00\x01\n' > "$T/garbage.ini"
bad "binary garbage" "garbage.ini" -- "$T/garbage.ini"
bad "duplicate key" "duplicate key" "dup.ini:3" -- "$(ini dup.ini '[model]\nmass = 1\nmass = 2\n')"
bad "huge number" "gravity" "1e308000" -- --set model.gravity=1e308000
bad "negative samples" "samples" "-5" -- --set solver.samples=-5
bad "inf" "tf" "inf" -- --set solver.tf=inf
bad "over-long line" "long.ini" -- "$(ini long.ini "[model]\nmass = $(printf '1%.0s' $(seq 1 5000))\n")"
bad "fps 0" "fps" "0" -- --set animation.fps=0
bad "tiny frame" "width" "5" -- --set animation.width=5
bad "absurd frame 100000x100000" "100000" -- --set animation.width=100000 --set animation.height=100000
bad "crf 99" "crf" "99" -- --set animation.crf=99
bad "unknown preset" "preset" "warp" -- --set animation.preset=warp
bad "negative trail" "trail" "-1" -- --set animation.trail=-1
bad "initial key beyond links" "x3" -- --set initial.x3=1.0
bad "dpi 0" "dpi" "0" -- --set figures.dpi=0
bad "bad bool" "frames" "maybe" -- --set output.frames=maybe
bad "empty --set value" "tf" -- --set solver.tf=
finish
