#!/usr/bin/env bash
# `pendulum compare` on CSV, NPZ and JSON pairs as numbers (issue 21):
# the abs-or-rel rule, exact integers and strings, empty cells and NaN,
# manifest data lines (several per file, first match per column), bad rules
# (file:line, nothing written), rows paired by t / run, a different sample
# grid and --interpolate, directories, and the text / JSON / HTML / JUnit
# reports with max |d|, where and the first time beyond the tolerance.
. "$(dirname "$0")/../lib/test-lib.sh"
need() {  # a peer the test runs: missing fails under CI=true, else skips visibly
  if ! "$@" >/dev/null 2>&1; then
    [ "${CI:-}" = true ] && { echo "not ok 1 - $* unavailable (CI=true)"; echo "1..1"; exit 1; }
    skip_all "$* unavailable"
  fi
}
# Debian's python3-numpy: the first python3 on PATH may be another interpreter.
PY=python3; "$PY" -c 'import numpy' 2>/dev/null || PY=/usr/bin/python3
need "$PY" -c 'import numpy'
cd "$T" || exit 1
mkdir -p e a
# A trajectory: x(t) = sin t, 101 samples; ACTUAL's x2 drifts from t = 4.2 on.
"$PY" - <<'PY'
import math
def write(path, drift):
    with open(path, 'w') as f:
        f.write('t,x1,x2,n,label\n')
        for i in range(101):
            t = i * 0.1
            x2 = math.cos(t) + (drift * (t - 4.2) if drift and t > 4.2 + 1e-9 else 0.0)
            f.write('%.17g,%.17g,%.17g,%d,%s\n' % (t, math.sin(t), x2, i, 'a' if i % 2 else 'b'))
write('e/traj.csv', 0)
write('a/traj.csv', 1e-3)
PY
"$PD" compare e/traj.csv e/traj.csv >/dev/null 2>&1; ok $? "identical CSV files pass (exit 0)"
"$PD" compare e/traj.csv a/traj.csv > out 2>&1; rc=$?
[ $rc = 1 ]; ok $? "a drifting column fails (exit $rc)"
grep -q "x2: agrees to exact until t = 4.3" out; ok $? "the first time beyond the tolerance: t = 4.3 ($(grep -o 'x2: agrees[^:]*' out))"
grep -q "max |d| 0.0058 at t = 10 (row 101)" out; ok $? "max |d| and where it is (row 101, t = 10)"
! grep -q "x1:" out; ok $? "the unchanged column x1 is not reported"
# abs OR rel: the drift is at most 5.8e-3 and |x2| >= ~0.03 where it matters
"$PD" compare e/traj.csv a/traj.csv --abs 6e-3 >/dev/null 2>&1; ok $? "--abs 6e-3 passes (|d| <= abs)"
"$PD" compare e/traj.csv a/traj.csv --abs 1e-3 >/dev/null 2>&1; [ $? = 1 ]; ok $? "--abs 1e-3 fails"
"$PD" compare e/traj.csv a/traj.csv --abs 1e-3 --rel 100 >/dev/null 2>&1; ok $? "abs OR rel: --rel 100 rescues --abs 1e-3"
# Integers and strings exact; a number's spelling does not matter.
sed 's/^0,0,1,0,b$/0.0,0e0,1.000,0,b/' e/traj.csv > a2.csv
"$PD" compare e/traj.csv a2.csv >/dev/null 2>&1; ok $? "0 = 0.0 = 0e0, 1 = 1.000: numbers compare by value"
awk -F, 'BEGIN{OFS=","} NR==12{$4=$4+1} {print}' e/traj.csv > a3.csv
"$PD" compare e/traj.csv a3.csv --abs 10 > o3 2>&1; [ $? = 1 ] && grep -q "n: agrees to abs 10 / rel 0 until t = 1 (row 11)" o3
ok $? "integers are exact unless a rule names them (--abs 10 does not apply): $(grep -o 'n: [^;]*' o3 | head -1)"
awk -F, 'BEGIN{OFS=","} NR==5{$5="c"} {print}' e/traj.csv > a4.csv
"$PD" compare e/traj.csv a4.csv --abs 1 > o4 2>&1; [ $? = 1 ] && grep -q 'expected "a", actual "c"' o4; ok $? "strings are exact"
# Empty cells and NaN equal only to each other.
printf 'k,v\n1,\n2,nan\n3,1\n' > ne.csv
printf 'k,v\n1,\n2,NaN\n3,1\n' > na.csv
"$PD" compare ne.csv na.csv >/dev/null 2>&1; ok $? "empty = empty, nan = NaN"
printf 'k,v\n1,0\n2,nan\n3,1\n' > nb.csv
"$PD" compare ne.csv nb.csv --abs 1e9 > ob 2>&1; [ $? = 1 ] && grep -q "expected (empty), actual 0" ob; ok $? "empty != 0 whatever the tolerance"
printf 'k,v\n1,\n2,1\n3,1\n' > nc.csv
"$PD" compare ne.csv nc.csv --abs 1e9 > oc 2>&1; [ $? = 1 ] && grep -q "expected NaN, actual 1" oc; ok $? "NaN != 1 whatever the tolerance"
# Manifest data lines: several for one file, first match per column.
cp e/traj.csv a/x.csv 2>/dev/null
cat > tol <<'TOL'
# x2 allowed to drift; everything else exact
traj.csv  columns=x2  abs=6e-3  drift allowed
traj.csv  columns=x*  abs=0     positions exact
traj.csv  abs=0 rel=0 the rest
TOL
"$PD" compare e/traj.csv a/traj.csv --manifest tol >/dev/null 2>&1; ok $? "columns=x2 (first line) before columns=x* (second): passes"
printf 'traj.csv  columns=x*  abs=0  positions exact\ntraj.csv  columns=x2  abs=6e-3  never reached\n' > tol2
"$PD" compare e/traj.csv a/traj.csv --manifest tol2 > o5 2>&1; [ $? = 1 ]; ok $? "the first matching line wins per column (columns=x* before x2: fails)"
printf 'traj.csv  columns=x2  ignore=1  not compared\n' > tol3
"$PD" compare e/traj.csv a/traj.csv --manifest tol3 >/dev/null 2>&1; ok $? "ignore=1 leaves a column out"
printf 'traj.csv  columns=x2  abs=6e-3  ok\ntraj.csv  columns=x1  abs=oops  bad\n' > bad.tol
"$PD" compare e/traj.csv a/traj.csv --manifest bad.tol --report rep --junit j.xml > o6 2>&1; rc=$?
[ $rc = 2 ] && grep -q "bad.tol:2: 'abs=oops'" o6 && [ ! -e rep/index.html ] && [ ! -e j.xml ]
ok $? "a bad rule: exit 2 ($rc), file:line and value, nothing written: $(head -1 o6)"
printf 'traj.csv  columns=x2  wild=1\n' > bad2.tol
"$PD" compare e/traj.csv a/traj.csv --manifest bad2.tol > o7 2>&1; [ $? = 2 ] && grep -q "bad2.tol:1: unknown option 'wild=1'" o7
ok $? "an unknown data option: exit 2 with file:line"
# Sample grids.
"$PY" - <<'PY'
import math
with open('g.csv', 'w') as f:
    f.write('t,x1\n')
    for i in range(81):
        t = i * 0.125
        f.write('%.17g,%.17g\n' % (t, math.sin(t)))
PY
"$PD" compare e/traj.csv g.csv > o8 2>&1; [ $? = 1 ] && grep -q "sample grids differ: EXPECTED 101 rows (t 0 .. 10), ACTUAL 81 rows" o8
ok $? "a different sample grid is its own verdict"
"$PD" compare e/traj.csv g.csv --interpolate --abs 2e-3 --key t > o9 2>&1; rc=$?
grep -q "compared on the union of 161 times (t 0 .. 10) by linear interpolation" o9 && grep -q "3 columns only in EXPECTED" o9
ok $? "--interpolate: compared on the union of the times, said so ($rc)"
cut -d, -f1,2 e/traj.csv > e2.csv
"$PD" compare e2.csv g.csv --interpolate --abs 2e-3 >/dev/null 2>&1; ok $? "--interpolate: sin t within linear interpolation error 2e-3 passes"
"$PD" compare e2.csv g.csv --interpolate --abs 1e-4 > o10 2>&1; [ $? = 1 ] && grep -q "(interpolated)" o10; ok $? "--interpolate: beyond 1e-4 fails at an interpolated time"
# Rows paired by the run column, in any order; rows without a partner.
printf 'run,a,b\n0,1,2\n1,3,4\n2,5,6\n' > s1.csv
printf 'run,a,b\n2,5,6\n0,1,2\n1,3,4\n' > s2.csv
"$PD" compare s1.csv s2.csv >/dev/null 2>&1; ok $? "sweep rows pair by run, whatever their order"
printf 'run,a,b\n0,1,2\n2,5,6\n3,7,8\n' > s3.csv
"$PD" compare s1.csv s3.csv > o11 2>&1; [ $? = 1 ] && grep -q "only in EXPECTED: row 2, run = 1" o11; ok $? "a run without a partner fails, named"
printf 'a,b,c\n1,2,x\n1,3,y\n' > k1.csv; printf 'a,b,c\n1,3,y\n1,2,x\n' > k2.csv
printf 'k.csv  key=a,b  swept parameters\n' > ktol; mkdir -p ke ka; cp k1.csv ke/k.csv; cp k2.csv ka/k.csv
"$PD" compare ke/k.csv ka/k.csv --manifest ktol >/dev/null 2>&1; ok $? "key=a,b pairs rows by several swept parameters"
# JSON key paths.
printf '{"a": {"b": [1, 2.5, "x"]}, "t": 1e-3, "ok": true, "z": null}' > j1.json
printf '{"a": {"b": [1, 2.5000001, "x"]}, "t": 1e-3, "ok": true, "z": null}' > j2.json
"$PD" compare j1.json j2.json > o12 2>&1; [ $? = 1 ] && grep -q "a.b.1: expected 2.5, actual 2.5000001" o12; ok $? "JSON: the key path of the change"
printf 'j.json  keys=a.b.*  rel=1e-6  close enough\n' > jt; mkdir -p je ja; cp j1.json je/j.json; cp j2.json ja/j.json
"$PD" compare je/j.json ja/j.json --manifest jt >/dev/null 2>&1; ok $? "JSON: keys= rule with rel"
printf '{"a": {"b": [1, 2.5, "x"]}, "t": 1e-3, "ok": false, "z": null}' > j3.json
"$PD" compare j1.json j3.json --abs 10 >/dev/null 2>&1; [ $? = 1 ]; ok $? "JSON: booleans exact"
# NPZ: numpy's own files, stored and deflated, against the CSV-like numbers.
"$PY" - <<'PY'
import numpy as np
t = np.linspace(0, 10, 101)
np.savez('e.npz', t=t, x=np.sin(t), n=np.arange(101, dtype=np.int32), m=np.ones((101, 2)))
np.savez_compressed('a.npz', t=t, x=np.sin(t) + np.where(t > 5, 1e-6, 0), n=np.arange(101, dtype=np.int32), m=np.ones((101, 2)))
np.savez('b.npz', t=t.astype('>f8'), x=np.sin(t), n=np.arange(101, dtype=np.int64), m=np.asfortranarray(np.ones((101, 2))))
PY
"$PD" compare e.npz b.npz >/dev/null 2>&1; ok $? "NPZ: big-endian, int64 and Fortran order read as the same numbers"
"$PD" compare e.npz a.npz > o13 2>&1; [ $? = 1 ] && grep -q "x: agrees to exact until t = 5.1" o13; ok $? "NPZ (deflated): x beyond exact from t = 5.1"
"$PD" compare e.npz a.npz --abs 2e-6 >/dev/null 2>&1; ok $? "NPZ: --abs 2e-6 passes"
"$PD" run -o run1 $Q --set output.data=both >/dev/null 2>&1 && "$PD" run -o run2 $Q --set output.data=both --set solver.rtol=1.2e-10 >/dev/null 2>&1
"$PD" compare run1/trajectory.npz run2/trajectory.npz > o14 2>&1; rc=$?
"$PD" compare run1/trajectory.csv run2/trajectory.csv > o15 2>&1
[ $rc = 1 ] && [ "$(grep -c 'agrees' o14)" = "$(grep -c 'agrees' o15)" ] && [ "$(grep -c agrees o14)" -gt 10 ]
ok $? "pendulum's own trajectory.npz and .csv give the same failing columns ($(grep -c agrees o14))"
# Directories: data files are paired and compared, no longer ignored.
mkdir -p de da; cp e/traj.csv j1.json e.npz de/; cp a/traj.csv j1.json e.npz da/
"$PD" compare de da --json > dj.json 2> dt; rc=$?
"$PY" - "$rc" <<'PY'
import json, sys
d = json.load(open('dj.json'))
by = {p['name']: p for p in d['pairs']}
assert sys.argv[1] == '1', sys.argv[1]
assert d['counts']['pairs'] == 3 and d['counts']['ignored'] == 0, d['counts']
assert by['j1.json']['status'] == 'pass' and by['e.npz']['status'] == 'pass'
c = [c for c in by['traj.csv']['data']['columns'] if c['name'] == 'x2'][0]
assert c['status'] == 'differ' and abs(c['first_fail_key'] - 4.3) < 1e-9 and c['max_abs_row'] == 101, c
PY
ok $? "directories: CSV, JSON, NPZ paired; JSON result has the column's first failing t and worst row"
"$PD" compare de da --report rep2 --junit j2.xml >/dev/null 2>&1
grep -q '<polyline' rep2/index.html && grep -q 'x2: agrees to exact until t = 4.3' rep2/index.html; ok $? "HTML: a plot (SVG polyline) and the line for the failing column"
"$PY" -c "
import xml.etree.ElementTree as E
r = E.parse('j2.xml').getroot()
f = [c for c in r.iter('testcase') if c.get('name') == 'traj.csv'][0].find('failure')
assert f is not None and 'x2: agrees to exact until t = 4.3' in f.get('message'), f
"; ok $? "JUnit: the failing column in the failure message"
finish
