#!/usr/bin/env bash
# The default run's figures and frames against tests/golden/default, by
# `pendulum compare` on the two directories: the goldens' own manifest
# (tests/golden/default/tolerances) gives each file its tolerance; the run's
# files without a golden are reported as new and do not fail.  On failure the
# HTML report (expected / actual / diff) is left in the build directory's
# golden-report/ and the JUnit XML beside it.
set -u
PD=${PD_PENDULUM:?}
SRC=${PD_SOURCE_ROOT:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
report=${PD_GOLDEN_REPORT:-$T/report}
golden=$SRC/tests/golden/default
echo "1..3"
if ! "$PD" run -o "$T/out" -q --no-video; then
  echo "not ok 1 - default run failed"; echo "not ok 2 - skipped"; echo "not ok 3 - skipped"; exit 1
fi
echo "ok 1 - default run"
"$PD" compare "$golden" "$T/out" --report "$report" --junit "$T/junit.xml" --json \
  > "$T/result.json" 2> "$T/text"
code=$?
sed 's/^/# /' "$T/text"
if [ $code -eq 0 ]; then
  echo "ok 2 - every golden matches within its manifest tolerance (exit $code)"
else
  echo "not ok 2 - pendulum compare exit $code (report: $report/index.html)"
fi
# Each golden was compared under its manifest line, not the default exact rule.
n=$(grep -c '"manifest_line": [0-9]' "$T/result.json")
want=$(cd "$golden" && find . -name '*.png' | wc -l)
if [ "$n" -ge "$want" ] && [ "$want" -gt 0 ]; then
  echo "ok 3 - $want goldens judged by their manifest lines ($n pairs with a rule)"
else
  echo "not ok 3 - $n pairs with a manifest rule, $want goldens"
fi
[ $code -eq 0 ] && [ "$n" -ge "$want" ]
