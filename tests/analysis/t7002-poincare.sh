#!/usr/bin/env bash
# [figures] analysis = poincare: the crossings of the surface of section,
# found by root finding, over long runs (tf = 2000 s; only crossings are
# kept).  Each row of poincare.csv is on the surface (theta1 = 0 to
# rounding, omega1 > 0); regular motion puts the points on a closed curve,
# chaos scatters them.  The property asserted is the box-counting dimension
# D of the points (both axes scaled to [0, 1], boxes of 1/8 and 1/16: a
# few hundred points fill those): a
# curve has D near 1, a scatter over an area near 2.  Known cases: small
# oscillations (quasi-periodic) and the default scenario (its spring keeps
# it regular: a closed curve, measured), against the spring-free double
# pendulum started at theta = (120, -60) deg (chaotic).  Also a surface on
# omega and the minimal-coordinate formulation.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
: >"$T/empty.ini"

run_case() {  # name, scenario file, --set...
    local name=$1 file=$2 rc=0
    shift 2
    "$PD" run $file -o "$T/$name" --no-frames --no-video -f png --set figures.analysis=poincare \
        --set solver.tf=2000 --set solver.samples=50 "$@" >"$T/$name.log" 2>&1 || { rc=$?; cat "$T/$name.log" >&2; }
    ok $rc "$name: run of 2000 s exits 0"
}

dimension() {  # dir, surface column, min D, max D, min points
    python3 - "$@" <<'PY'
import csv, json, math, sys
d, col, dmin, dmax, nmin = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
rows = list(csv.DictReader(open(d + "/poincare.csv")))
s = json.load(open(d + "/summary.json"))
assert s["analysis"]["poincare_points"] == len(rows), (s["analysis"], len(rows))
assert len(rows) >= nmin, len(rows)
t = [float(r["t"]) for r in rows]
assert all(b > a for a, b in zip(t, t[1:])), "times increase"
if col == "theta1":
    for r in rows:
        assert abs(float(r["theta1"])) < 1e-8 and float(r["omega1"]) > 0, r
x = [float(r["theta2"]) for r in rows]
y = [float(r["omega2"]) for r in rows]
def box(v):
    lo, hi = min(v), max(v)
    return [(a - lo) / (hi - lo) if hi > lo else 0.0 for a in v]
X, Y = box(x), box(y)
def count(e):
    k = int(round(1 / e))
    return len({(min(int(a * k), k - 1), min(int(b * k), k - 1)) for a, b in zip(X, Y)})
n8, n16 = count(1 / 8), count(1 / 16)
D = math.log(n16 / n8) / math.log(2)
print("# %s: %d points, boxes %d (1/8) %d (1/16), D = %.2f" % (d.split("/")[-1], len(rows), n8, n16, D))
assert dmin <= D <= dmax, D
PY
}

run_case small "$T/empty.ini" --set initial.theta1=8 --set initial.theta2=-3
dimension "$T/small" theta1 0.6 1.3 300
ok $? "small oscillations: the crossings lie on a closed curve (D <= 1.3), each on theta1 = 0 with omega1 > 0"
run_case default ""
dimension "$T/default" theta1 0.6 1.3 250
ok $? "default scenario: a closed curve"
run_case chaos "$T/empty.ini" --set model.spring=0 --set initial.theta1=120 --set initial.theta2=-60
dimension "$T/chaos" theta1 1.5 2.1 300
ok $? "spring-free double pendulum at (120, -60) deg: a scatter (D >= 1.5)"
test -s "$T/chaos/figures/poincare.png"
ok $? "figures/poincare.png written"

# Another surface: omega1 = 0 while theta1 > 0 (the turning points on the
# right); the minimal formulation delivers the same crossings.
run_case omega "$T/empty.ini" --set initial.theta1=8 --set initial.theta2=-3 --set solver.tf=200 \
    --set analysis.section='omega1=0,theta1>0'
run_case omega-min "$T/empty.ini" --set initial.theta1=8 --set initial.theta2=-3 --set solver.tf=200 \
    --set analysis.section='omega1=0,theta1>0' --set solver.formulation=minimal
python3 - "$T/omega/poincare.csv" "$T/omega-min/poincare.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) > 20 and len(a) == len(b), (len(a), len(b))
for r, q in zip(a, b):
    assert abs(float(r["omega1"])) < 1e-6 and float(r["theta1"]) > 0, r
    assert abs(float(r["t"]) - float(q["t"])) < 1e-5, (r, q)
    assert abs(float(r["theta2"]) - float(q["theta2"])) < 1e-4, (r, q)
print("# %d turning points, ha-index1 and minimal agree" % len(a))
PY
ok $? "surface omega1 = 0, theta1 > 0: rows on it, and the same crossings from the minimal formulation"
finish
