#!/usr/bin/env bash
# The default run's figures, frames and numbers (trajectory.csv, summary.json,
# compared value by value) against tests/golden/default, by
# `pendulum compare` on the two directories: the goldens' own manifest
# (tests/golden/default/tolerances) gives each file its tolerance; the run's
# files without a golden are reported as new and do not fail.  On failure the
# HTML report (expected / actual / diff) is left in the build directory's
# golden-report/ and the JUnit XML beside it.
. "$(dirname "$0")/../lib/test-lib.sh"
report=${PD_GOLDEN_REPORT:-$T/report}
golden=$SRC/tests/golden/default
plan 4
if ! "$PD" run -o "$T/out" -q --no-video; then
  ok 1 "default run failed"; ok 1 "skipped"; ok 1 "skipped"; ok 1 "skipped"; finish
fi
ok 0 "default run"
"$PD" compare "$golden" "$T/out" --report "$report" --junit "$T/junit.xml" --json \
  > "$T/result.json" 2> "$T/text"
code=$?
sed 's/^/# /' "$T/text"
if [ $code -eq 0 ]; then
  ok 0 "every golden matches within its manifest tolerance (exit $code)"
else
  ok 1 "pendulum compare exit $code (report: $report/index.html)"
fi
# Each golden was compared under its manifest line, not the default exact rule.
ruled=$(grep -c '"manifest_line": [0-9]' "$T/result.json")
want=$(cd "$golden" && find . -name '*.png' -o -name '*.csv' -o -name '*.json' | wc -l)
if [ "$ruled" -ge "$want" ] && [ "$want" -gt 0 ]; then
  ok 0 "$want goldens judged by their manifest lines ($ruled pairs with a rule)"
else
  ok 1 "$ruled pairs with a manifest rule, $want goldens"
fi
# A change of the numbers fails with where and by how much: x2 moved by 1e-4
# from row 250 (t = 4.99) on, within the figures' resolution.
mkdir -p "$T/moved"
awk -F, 'BEGIN { OFS = ","; OFMT = CONVFMT = "%.17g" } NR == 1 { for (i = 1; i <= NF; i++) if ($i == "x2") c = i }
         NR > 250 { $c = $c + 1e-4 } { print }' "$T/out/trajectory.csv" > "$T/moved/trajectory.csv"
"$PD" compare "$golden/trajectory.csv" "$T/moved/trajectory.csv" --manifest "$golden/tolerances" > "$T/moved.txt" 2>&1
code=$?
sed 's/^/# /' "$T/moved.txt"
[ $code = 1 ] && grep -q "x2: agrees to abs 2e-06 / rel 0 until t = 4.98997996 (row 250)" "$T/moved.txt" \
  && grep -q "max |d| 0.0001 " "$T/moved.txt"
ok $? "x2 moved by 1e-4 from row 250 fails, naming the column, the first t and max |d| (exit $code)"
finish
