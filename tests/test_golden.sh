#!/usr/bin/env bash
# The default run's figures and frames (first, middle, last) against
# tests/golden/default with the tolerances stated in its `tolerances` file,
# through `pendulum compare`.  On failure the HTML report (expected / actual /
# diff) is left in the build directory's golden-report/.
set -u
PD=${PD_PENDULUM:?}
SRC=${PD_SOURCE_ROOT:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
report=${PD_GOLDEN_REPORT:-$T/report}
if ! "$PD" run -o "$T/out" -q --no-video; then
  echo "1..1"; echo "not ok 1 - default run failed"; exit 1
fi
bash "$SRC/tests/golden_check.sh" "$PD" "$SRC/tests/golden/default" "$T/out" "$report"
