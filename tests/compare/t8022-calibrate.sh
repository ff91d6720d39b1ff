#!/usr/bin/env bash
# `pendulum compare --calibrate EXPECTED ACTUAL... -o FILE [--factor F]` and
# `--flaky` (issue 21): tolerances = the largest difference observed over the
# runs x factor, per file (RMS) and per data column (abs), with the reason;
# files and columns that never differed stay exact; the manifest's ignore=
# lines are kept; the calibrated manifest passes every run it came from;
# --flaky lists the files whose verdict changes between the runs.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
cd "$T" || exit 1
mkdir -p e a1 a2 a3
for d in e a1 a2 a3; do cp "$G/frame_0150.png" $d/same.png; cp "$G/frame_0000.png" $d/f.png; done
cp "$G/frame_0075.png" a2/f.png       # run 2 moves the frame
python3 - <<'PY'
import math
def write(path, eps, label='x'):
    with open(path, 'w') as f:
        f.write('t,x,y,s,w\n')
        for i in range(50):
            t = i * 0.2
            f.write('%.17g,%.17g,%.17g,%s,%.17g\n' % (t, math.sin(t) + eps * math.sin(3 * t), math.cos(t), label, t * 1e3))
write('e/d.csv', 0)
write('a1/d.csv', 1e-9)
write('a2/d.csv', -3e-9)          # the largest: 3e-9 * max|sin 3t| over the grid
write('a3/d.csv', 2e-9, 'x')
PY
printf '{"timing": 1.5, "n": 3}\n' > e/s.json; printf '{"timing": 2.5, "n": 3}\n' > a1/s.json
cp a1/s.json a2/; cp a1/s.json a3/
printf 's.json  keys=timing  ignore=1  wall time\n' > e/tolerances
"$PD" compare --calibrate e a1 a2 a3 -o cal > out 2>&1; rc=$?
sed 's/^/# /' cal
[ $rc = 0 ] && grep -q "calibrated 4 files from 3 runs (factor 2): cal" out; ok $? "--calibrate writes the manifest (exit $rc)"
rms=$("$PD" compare e/f.png a2/f.png --json 2>/dev/null | python3 -c "import json,sys; print(json.load(sys.stdin)['pairs'][0]['metrics']['rms'])")
python3 - "$rms" <<'PY'
import sys, math
rms = float(sys.argv[1])
lines = [l.split() for l in open('cal') if l.strip() and not l.startswith('#')]
by = {}
for l in lines: by.setdefault(l[0], []).append(l)
f = by['f.png'][0]
assert abs(float(f[1]) - 2 * rms) <= 0.006 * rms and float(f[1]) >= 2 * rms, (f, rms)
assert 'calibrated from 3 runs, largest RMS' in ' '.join(f) and 'in run 2 (a2)' in ' '.join(f), f
s = by['same.png'][0]
assert s[1] == '0' and 'never differed' in ' '.join(s), s
d = by['d.csv']
x = [l for l in d if l[1] == 'columns=x'][0]
want = 2 * max(abs(3e-9 * math.sin(3 * i * 0.2)) for i in range(50))
got = float(x[2][4:])
assert x[2].startswith('abs=') and want <= got <= want * 1.006, (x, want)
assert 'in run 2 (a2)' in ' '.join(x), x
assert not [l for l in d if l[1] in ('columns=y', 'columns=s', 'columns=t')], d
last = d[-1]
assert last[1:3] == ['abs=0', 'rel=0'] and 'the other columns never differed' in ' '.join(last), last
assert [l for l in lines if l[:3] == ['s.json', 'keys=timing', 'ignore=1']], 'ignore line kept'
PY
ok $? "f.png: 2 x RMS $rms of run 2; d.csv x: 2 x its largest |d|; same.png and the other columns exact; ignore= kept"
for r in a1 a2 a3; do "$PD" compare e $r --manifest cal >/dev/null 2>&1 || echo "# $r fails its calibrated manifest"; done > fails
[ ! -s fails ]; ok $? "every run passes the manifest calibrated from it"
python3 -c "
import math
with open('a4.csv', 'w') as f:
    f.write('t,x,y,s,w\n')
    for i in range(50):
        t = i * 0.2
        f.write('%.17g,%.17g,%.17g,x,%.17g\n' % (t, math.sin(t) + 2e-8 * math.sin(3 * t), math.cos(t), t * 1e3))
"
mkdir -p a4; cp a1/f.png a1/same.png a1/s.json a4/; cp a4.csv a4/d.csv
"$PD" compare e a4 --manifest cal > o4 2>&1; [ $? = 1 ] && grep -q "x: agrees to abs" o4; ok $? "a difference beyond the calibrated tolerance fails"
"$PD" compare --calibrate e a1 a2 a3 -o cal3 --factor 3 >/dev/null 2>&1
f2=$(awk '$1=="f.png"{print $2}' cal); f3=$(awk '$1=="f.png"{print $2}' cal3)
python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if abs(b / a - 1.5) < 0.01 else 1)" "$f2" "$f3"
ok $? "--factor 3: 1.5 x the factor-2 tolerance ($f2 -> $f3)"
# A text cell that changes cannot become a tolerance: it stays exact, said so.
mkdir -p a5; cp a1/* a5/; sed 's/,x,/,z,/' a1/d.csv > a5/d.csv
"$PD" compare --calibrate e a1 a5 -o cal5 >/dev/null 2>&1
grep -q "# d.csv column s: text differs in run 2: not calibrated, stays exact" cal5; ok $? "a changing text column stays exact with a comment"
# --flaky: under a manifest where f.png passes in runs 1 and 3 and fails in run 2.
printf 'f.png 1 - one run moves it\n' > flaky.tol
"$PD" compare --flaky e a1 a2 a3 --manifest flaky.tol > fl 2>&1; rc=$?
sed 's/^/# /' fl
[ $rc = 1 ] && grep -q "^flaky   f.png: pass in runs 1, 3; differ in run 2" fl && ! grep -q "same.png" fl && grep -q "1 of 4 files flaky across 3 runs" fl
ok $? "--flaky lists f.png only, with its verdict per run (exit $rc)"
"$PD" compare --flaky e a1 a3 --manifest flaky.tol > fl2 2>&1; [ $? = 0 ] && grep -q "0 of 4 files flaky" fl2; ok $? "--flaky: no change of verdict, exit 0"
"$PD" compare --calibrate e a1 >/dev/null 2>&1; [ $? = 2 ]; ok $? "--calibrate without -o: usage error (exit 2)"
"$PD" compare --calibrate e a1 -o a1/tolerances >/dev/null 2>&1; [ $? = 2 ] && [ ! -e a1/tolerances ]; ok $? "-o inside an ACTUAL directory is refused"
finish
