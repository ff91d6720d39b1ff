#!/usr/bin/env bash
# Agreement with a peer (issue 21): Debian's numdiff, run with -a ABS -r REL
# -F 1 (relative errors against FILE1, the expected values) on CSV pairs of
# our own making, gives the same pass/fail per file as pendulum compare with
# the same tolerances in a manifest data line.  Both pass a value when
# |d| <= abs or |d| <= rel * |expected|.  Pairs whose verdict hangs on
# rounding (a cell within 1 % of its bound) are not made.
. "$(dirname "$0")/../lib/test-lib.sh"
if ! command -v numdiff >/dev/null 2>&1; then
  [ "${CI:-}" = true ] && { echo "not ok 1 - numdiff missing (CI=true; Debian package numdiff)"; echo "1..1"; exit 1; }
  skip_all "numdiff missing (Debian package numdiff)"
fi
cd "$T" || exit 1
mkdir -p e a
python3 - <<'PY'
import random
rnd = random.Random(21)
made = 0
with open('cases', 'w') as cases, open('tolerances', 'w') as tol:
    while made < 24:
        name = 'p%02d.csv' % made
        n = rnd.randint(5, 60)
        scale = 10 ** rnd.uniform(-12, 3)
        pert = 10 ** rnd.uniform(-14, 0)
        absv = 10 ** rnd.uniform(-13, -1) if rnd.random() < 0.8 else 0.0
        relv = 10 ** rnd.uniform(-12, -2) if rnd.random() < 0.8 else 0.0
        rows_e, rows_a, worst, close = [], [], 0.0, False
        for i in range(n):
            ve = [rnd.uniform(-1, 1) * scale for _ in range(3)]
            if rnd.random() < 0.1: ve[1] = 0.0
            va = []
            for x in ve:
                d = rnd.gauss(0, pert) if rnd.random() < 0.7 else 0.0
                y = x + d
                dd = abs(y - x)
                bound = max(absv, relv * abs(x))
                if dd > 0 and bound > 0 and 0.99 < dd / bound < 1.01: close = True
                if dd > bound: worst = 1
                va.append(y)
            rows_e.append(ve); rows_a.append(va)
        if close: continue
        for path, rows in (('e/' + name, rows_e), ('a/' + name, rows_a)):
            with open(path, 'w') as f:
                f.write('t,u,v,w\n')
                for i, r in enumerate(rows):
                    f.write('%d,%s\n' % (i, ','.join('%.17g' % x for x in r)))
        tol.write('%s  abs=%.17g  rel=%.17g  made for numdiff\n' % (name, absv, relv))
        cases.write('%s %.17g %.17g %d\n' % (name, absv, relv, worst))
        made += 1
PY
"$PD" compare e a --manifest tolerances --json > result.json 2>/dev/null
python3 -c "
import json
for p in json.load(open('result.json'))['pairs']: print(p['name'], 0 if p['status'] == 'pass' else 1)" > verdicts
npass=0 nfail=0 agree=0 total=0
while read -r name absv relv _; do
  numdiff -q -s ', \n' -a "$absv" -r "$relv" -F 1 "e/$name" "a/$name" >/dev/null 2>&1; nd=$?
  pc=$(awk -v n="$name" '$1 == n {print $2}' verdicts)
  total=$((total+1))
  if [ "$nd" = "$pc" ]; then agree=$((agree+1)); else echo "# $name: numdiff $nd, pendulum compare $pc (abs $absv rel $relv)"; fi
  [ "$nd" = 0 ] && npass=$((npass+1)); [ "$nd" = 1 ] && nfail=$((nfail+1))
done < cases
[ "$agree" = "$total" ] && [ "$total" = 24 ]; ok $? "numdiff and pendulum compare agree on $agree of $total files"
[ "$npass" -ge 3 ] && [ "$nfail" -ge 3 ]; ok $? "both verdicts occur: numdiff passes $npass, fails $nfail"
# The same with the tolerances on the command line (no integer columns are judged
# differently: t is the same on both sides).
"$PD" compare e/p00.csv a/p00.csv --abs 1 >/dev/null 2>&1; a1=$?
numdiff -q -s ', \n' -a 1 -F 1 e/p00.csv a/p00.csv >/dev/null 2>&1; a2=$?
[ "$a1" = "$a2" ]; ok $? "--abs 1 on the command line: the same verdict as numdiff -a 1 ($a1, $a2)"
finish
