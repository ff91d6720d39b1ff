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
plan 3
if ! "$PD" run -o "$T/out" -q --no-video; then
  ok 1 "default run failed"; ok 1 "skipped"; ok 1 "skipped"; finish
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
finish
