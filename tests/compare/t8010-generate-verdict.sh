#!/usr/bin/env bash
# `compare --generate DIR` writes baselines and never changes the verdict:
# a differing pair still exits 1 and is a JUnit failure, a passing one 0;
# only --update, which replaces the baseline in EXPECTED, passes the pair.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
mkdir -p "$T/e" "$T/a"
cp "$G/frame_0000.png" "$T/e/f.png"; cp "$G/frame_0075.png" "$T/a/f.png"
cp "$G/frame_0150.png" "$T/e/same.png"; cp "$G/frame_0150.png" "$T/a/same.png"

"$PD" compare "$T/e" "$T/a" --generate "$T/gen" --junit "$T/j.xml" >"$T/out" 2>&1; rc=$?
[ $rc = 1 ]; ok $? "--generate with a differing pair: exit 1 (got $rc)"
grep -q "<failure" "$T/j.xml"; ok $? "--generate: the JUnit report keeps the failure"
[ -f "$T/gen/f.png" ] && [ -f "$T/gen/same.png" ] && grep -q "generated $T/gen/f.png" "$T/out"
ok $? "--generate wrote both baselines and said so"
cmp -s "$T/e/f.png" "$G/frame_0000.png"; ok $? "--generate left EXPECTED untouched"
"$PD" compare "$T/e/same.png" "$T/a/same.png" --generate "$T/gen2" >/dev/null 2>&1; rc=$?
[ $rc = 0 ]; ok $? "--generate with a passing pair: exit 0 (got $rc)"
"$PD" compare "$T/e" "$T/a" --update --junit "$T/u.xml" >/dev/null 2>&1; rc=$?
[ $rc = 0 ] && ! grep -q "<failure" "$T/u.xml" && cmp -s "$T/e/f.png" "$T/a/f.png"
ok $? "--update replaces the baseline and passes the pair (got $rc)"
finish
