#!/usr/bin/env bash
# `pendulum study` end to end (issue #9): formulations side by side and the
# work-precision sweep on a short run; files, their contents, determinism
# apart from the timing column, the energy balance with friction, and bad
# input (exit 2, nothing written).  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

SHORT="--set solver.tf=2 --set solver.samples=201 --set output.formats=png,pdf"

"$PD" study --help | grep -q 'formulations'; ok $? "study --help"

out="$T/f"
"$PD" study formulations -q -o "$out" $SHORT >"$T/stdout" 2>"$T/stderr"; rc=$?
ok $rc "study formulations exits 0 (a failed formulation is a result): $(head -c 300 "$T/stderr")"
for f in formulations.png formulations.pdf formulations.csv formulations.json report.pdf; do
    [ -s "$out/study/$f" ]; ok $? "study/$f written"
done
[ ! -e "$out/study/formulations.svg" ]; ok $? "no SVG when [output] formats leaves it out"
python3 - "$out/study/formulations.json" "$out/study/formulations.csv" <<'PY'; ok $? "formulations.json and .csv: every formulation, index3 failed with where and why, the others within 1e-6"
import json, sys, csv
j = json.load(open(sys.argv[1]))
rows = {(r["formulation"], r["method"]): r for r in j["formulations"]}
want = [("ha-index1","bdf"),("ggl","bdf"),("index1","bdf"),("index3","bdf"),("ode-projection","bdf"),("ode-projection","erk"),("minimal","bdf"),("minimal","adams"),("minimal","erk")]
assert sorted(rows) == sorted(want), rows.keys()
for k, r in rows.items():
    for key in ["steps", "residual_evals", "integration_s", "max_g", "max_wtu", "energy_error", "position_error"]:
        assert key in r, (k, key)
    if k[0] == "index3":
        assert r["success"] is False and "cannot integrate" in r["message"], r["message"]
        continue
    assert r["success"] is True, (k, r["message"])
    assert r["position_error"] <= 1e-6, (k, r["position_error"])
    assert r["energy_error"] <= 1e-5, (k, r["energy_error"])
assert rows[("index1","bdf")]["max_g"] > 100 * rows[("ha-index1","bdf")]["max_g"]
assert rows[("minimal","bdf")]["max_g"] < 1e-12
assert "minimal" in j["reference"] and j["scenario"]["solver"]["tf"] == 2
c = list(csv.DictReader(open(sys.argv[2])))
assert len(c) == 9 and c[3]["formulation"] == "index3" and c[3]["success"] == "0"
PY

# Friction: the energy balance E + W - E(0) (W the run's error-controlled work) stays small.
out="$T/fr"
"$PD" study formulations -q -o "$out" $SHORT --set model.friction=0.5 >/dev/null 2>"$T/stderr"; rc=$?
ok $rc "study formulations with friction exits 0"
python3 - "$out/study/formulations.json" <<'PY'; ok $? "with friction 0.5 the energy balance closes to 2e-6 J in every formulation"
import json, sys
j = json.load(open(sys.argv[1]))
for r in j["formulations"]:
    if r["success"]:
        assert 0 < r["energy_error"] <= 2e-6, (r["formulation"], r["energy_error"])
PY

# Work-precision: deterministic apart from the timing column.
for k in 1 2; do
    "$PD" study tolerances -q -o "$T/t$k" $SHORT --rtol 1e-4:1e-6 >/dev/null 2>"$T/stderr$k"; rc=$?
    ok $rc "study tolerances run $k exits 0"
done
[ -s "$T/t1/study/work_precision.png" ] && [ -s "$T/t1/study/work_precision.csv" ] && [ -s "$T/t1/study/report.pdf" ]
ok $? "work_precision.png, .csv and report.pdf written"
[ "$(wc -l < "$T/t1/study/work_precision.csv")" = 28 ]; ok $? "work_precision.csv: 9 formulations and methods x 3 tolerances"
cmp -s <(cut -d, -f1-5 "$T/t1/study/work_precision.csv") <(cut -d, -f1-5 "$T/t2/study/work_precision.csv")
ok $? "work_precision.csv identical apart from time_ms"
python3 - "$T/t1/study/work_precision.csv" <<'PY'; ok $? "work-precision: ha-index1's error falls as the tolerance tightens"
import csv, sys
r = [x for x in csv.DictReader(open(sys.argv[1])) if x["formulation"] == "ha-index1"]
e = [float(x["position_error"]) for x in r]
assert len(e) == 3 and e[2] < e[0], e
assert all(float(x["time_ms"]) > 0 for x in r)
PY
"$PD" study all -q -o "$T/a" $SHORT --rtol 1e-5 >/dev/null 2>&1; rc=$?
ok $rc "study all exits 0"
python3 -c "import sys; d=open(sys.argv[1],'rb').read(); sys.exit(0 if d.count(b'/Type /Page') - d.count(b'/Type /Pages') == 2 else 1)" "$T/a/study/report.pdf"
ok $? "study all: report.pdf has a page per study"

# `pendulum run` with each formulation: same files, absent columns empty.
for f in ggl index1 ode-projection minimal; do
    "$PD" run -q --no-frames --no-video -f png -o "$T/run_$f" --set solver.formulation=$f --set solver.tf=2 >/dev/null 2>"$T/err"; rc=$?
    ok $rc "run --set solver.formulation=$f exits 0 ($(head -c 200 "$T/err"))"
done
python3 - "$T" <<'PY'; ok $? "trajectory.csv: same columns, absent multipliers empty, summary.json names the formulation"
import csv, json, sys
T = sys.argv[1]
empty = {"ggl": ["lam1", "nu1"], "index1": ["lam1", "nu1", "nu1d"], "ode-projection": ["lam1", "nu1", "nu1d"],
         "minimal": ["lam1", "nu1", "lam1d", "nu1d"]}
for f, cols in empty.items():
    rows = list(csv.DictReader(open(f"{T}/run_{f}/trajectory.csv")))
    assert len(rows) == 500, (f, len(rows))
    for c in ["lam1", "nu1", "lam1d", "nu1d"]:
        vals = [r[c] for r in rows[1:]]
        if c in cols:
            assert all(v == "" for v in vals), (f, c, vals[:3])
        else:
            assert all(v != "" for v in vals), (f, c)
    assert all(r["x1"] != "" and r["constraint1"] != "" and r["total"] != "" for r in rows)
    s = json.load(open(f"{T}/run_{f}/summary.json"))
    assert s["success"] is True and s["scenario"]["solver"]["formulation"] == f, f
PY
[ -s "$T/run_minimal/figures/diagnostics.png" ] && [ -s "$T/run_minimal/report.pdf" ]; ok $? "figures and report.pdf for minimal"
"$PD" run -q --no-frames --no-video -f png -o "$T/run_i3" --set solver.formulation=index3 --set solver.max_steps=2000 >/dev/null 2>"$T/err"; rc=$?
[ $rc = 3 ] && grep -q "index-3" "$T/err" && [ "$(wc -l < "$T/run_i3/trajectory.csv")" -ge 2 ] && grep -q '"success": *false' "$T/run_i3/summary.json"
ok $? "run index3: exit 3, says why, partial trajectory and summary kept"
"$PD" run -q --no-frames --no-video -o "$T/run_bad" --set solver.formulation=ode-projection --set solver.method=adams >/dev/null 2>"$T/err"; rc=$?
[ $rc = 2 ] && [ ! -e "$T/run_bad" ] && grep -q "BDF only" "$T/err"; ok $? "run ode-projection with adams: exit 2, nothing written"

# Bad input: exit 2, nothing written.
bad() {
    local what=$1; shift
    rm -rf "$T/bad"
    "$PD" study "$@" -o "$T/bad" >/dev/null 2>"$T/err"; rc=$?
    [ $rc = 2 ] && [ ! -e "$T/bad" ] && [ "$(wc -l < "$T/err")" = 1 ]; ok $? "$what: exit 2, one line, nothing written ($(head -c 120 "$T/err"))"
}
bad "unknown study" speed
bad "no study" 
bad "bad --rtol" tolerances --rtol 1e-3:abc
bad "--rtol above 1" tolerances --rtol 10:1e-3
bad "--repeats 1" tolerances --repeats 1
bad "bad scenario value" formulations --set solver.formulation=index2
bad "missing scenario" formulations "$T/nope.ini"
finish
