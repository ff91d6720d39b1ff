#!/usr/bin/env bash
# [analysis] sensitivities and lyapunov from the command line (issue 19):
# the figures and files a run writes with them, byte-identical run to run;
# bad values (unknown parameter names, a formulation that cannot give them,
# a non-boolean) exit 2 naming the key and writing nothing; tf = 2000 s with
# samples = 2 runs within a 64 MiB budget; `pendulum scenario --keys` lists
# the keys; a small FTLE map fills the sweep's ftle and lyapunov_max
# columns and draws heatmap_ftle.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

A=(--set analysis.sensitivities=initial,gravity --set analysis.lyapunov=true --set solver.tf=2
   --set solver.samples=101 --set output.formats=png,svg,pdf)
"$PD" run -q --no-frames --no-video -o "$T/a" "${A[@]}"
ok $? "sensitivities = initial,gravity and lyapunov = true: run exits 0"
for f in sensitivity lyapunov; do
  for e in png svg pdf; do [ -s "$T/a/figures/$f.$e" ] || { echo "# missing $f.$e"; false; }; done
done
ok $? "figures/sensitivity and figures/lyapunov in png, svg and pdf"
head -1 "$T/a/sensitivity.csv" | grep -q '^t,dx1/dtheta1,dy1/dtheta1,dx2/dtheta1,dy2/dtheta1,dx1d/dtheta1,'
ok $? "sensitivity.csv: t, then d<state>/d<param> columns"
[ "$(wc -l < "$T/a/sensitivity.csv")" = 102 ] && [ "$(head -1 "$T/a/sensitivity.csv" | tr ',' '\n' | wc -l)" = 41 ]
ok $? "sensitivity.csv: one row per sample, 8 states x 5 parameters"
python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["analysis"]; assert a["lyapunov_max"] > 0 and a["ftle"] > 0' "$T/a/summary.json"
ok $? "summary.json: analysis.lyapunov_max and analysis.ftle are numbers"
"$PD" run -q --no-frames --no-video -o "$T/b" "${A[@]}" && cmp -s "$T/a/figures/sensitivity.png" "$T/b/figures/sensitivity.png" \
  && cmp -s "$T/a/figures/lyapunov.png" "$T/b/figures/lyapunov.png" && cmp -s "$T/a/sensitivity.csv" "$T/b/sensitivity.csv"
ok $? "sensitivity.csv and both PNGs byte-identical run to run"

bad() {  # description, expected words in the message, --set ...
  local d=$1 w=$2; shift 2
  rm -rf "$T/bad"
  "$PD" run $Q -o "$T/bad" "$@" 2>"$T/msg"; local rc=$?
  [ $rc = 2 ] && grep -q -- "$w" "$T/msg" && [ ! -e "$T/bad" ]
  ok $? "$d: exit 2, nothing written ($(head -1 "$T/msg"))"
}
bad "unknown parameter mass3 on 2 links" "analysis.*sensitivities.*mass3" --set analysis.sensitivities=initial,mass3
bad "unknown parameter damping" "'damping' is not a parameter" --set analysis.sensitivities=damping
bad "sensitivities with formulation = minimal" "sensitivities" --set solver.formulation=minimal --set analysis.sensitivities=initial
bad "sensitivities with formulation = ode-projection" "IDAS" --set analysis.sensitivities=model --set solver.formulation=ode-projection
bad "lyapunov with formulation = ode-projection" "lyapunov" --set solver.formulation=ode-projection --set analysis.lyapunov=1
bad "lyapunov = maybe" "analysis.*lyapunov" --set analysis.lyapunov=maybe

cat > "$T/long.ini" <<'INI'
[model]
links = 2
mass = 1.0
length = 1.0
spring = 0.0
[initial]
theta1 = 120
theta2 = 60
[solver]
formulation = minimal
tf = 2000
samples = 2
rtol = 1e-8
atol = 1e-8
[analysis]
lyapunov = true
[output]
max_memory = 64M
INI
"$PD" run $Q -o "$T/long" "$T/long.ini"
ok $? "tf = 2000 s, samples = 2, max_memory = 64M: exit 0"
python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["analysis"]; assert a["lyapunov_interval_s"] == 2000 and a["lyapunov_renormalisations"] > 0 and a["lyapunov_max"] > 0, a' "$T/long/summary.json"
ok $? "tf = 2000 s: the exponents over 2000 s, the tangent vectors renormalised"

"$PD" scenario --keys > "$T/keys" && grep -q '^analysis.sensitivities' "$T/keys" && grep -q '^analysis.lyapunov' "$T/keys"
ok $? "pendulum scenario --keys lists analysis.sensitivities and analysis.lyapunov"

"$PD" sweep "$PD_SOURCE_ROOT/assets/scenarios/ftle_map.ini" -q -o "$T/sw" \
  --set sweep.initial.theta1=-150:150:3 --set sweep.initial.theta2=-150:150:3
ok $? "ftle_map.ini on a 3 x 3 grid: exit 0"
python3 - "$T/sw/sweep.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 9
for r in rows:
    assert float(r["ftle"]) > 0 and float(r["lyapunov_max"]) > 0, r
# the start at rest near the bottom is regular, the one near the top chaotic
small = [float(r["ftle"]) for r in rows if r["initial.theta1"] == "0"]
assert min(small) < max(float(r["ftle"]) for r in rows)
PY
ok $? "sweep.csv: ftle and lyapunov_max filled for every run"
[ -s "$T/sw/figures/heatmap_ftle.png" ] && [ -s "$T/sw/figures/heatmap_lyapunov_max.png" ]
ok $? "the sweep draws heatmap_ftle and heatmap_lyapunov_max"
"$PD" sweep "$PD_SOURCE_ROOT/assets/scenarios/flip_map.ini" -q -o "$T/fl" \
  --set sweep.initial.theta1=-150:150:3 --set sweep.initial.theta2=-150:150:3 && [ ! -e "$T/fl/figures/heatmap_ftle.png" ]
ok $? "a sweep without lyapunov draws no FTLE heatmap"
finish
