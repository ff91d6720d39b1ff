#!/usr/bin/env bash
# No silent values (issue 23, class 5): what would be read as something else
# is an error naming the file, the line and the value (exit 2): mask
# integers beyond range (no wrap modulo 2^32), a signed pixel budget (not the
# reason), a 'key: value' line in a manifest, text after a hash library's
# JSON object, an angle of 1e16 degrees.  TAP.
. "$(dirname "$0")/../lib/test-lib.sh"

mkdir -p "$T/e" "$T/a"
cp "$SRC/tests/golden/synthetic_diagnostics.png" "$T/e/p.png"
cp "$SRC/tests/golden/synthetic_diagnostics.png" "$T/a/p.png"
"$PD" compare "$T/e" "$T/a" >/dev/null; ok $? "the pair itself compares equal"

bad_manifest() {  # DESC LINE WANT: a manifest whose 2nd line is LINE fails naming it
  printf '# rules\n%s\n' "$2" > "$T/tol"
  "$PD" compare "$T/e" "$T/a" --manifest "$T/tol" 2>"$T/err"; local rc=$?
  [ $rc = 2 ] && grep -q "tol:2: .*$3" "$T/err"
  ok $? "$1: exit 2 naming the file, line and value ($(head -c 160 "$T/err"))"
}
bad_manifest "mask X = 2^32 + 1 (wrapped to 1 before)" 'p.png 0 - mask=4294967297,0,4,4' "mask=4294967297,0,4,4"
bad_manifest "mask W = 2^32 (wrapped to 0)" 'p.png 0 - mask=0,0,4294967296,4' "mask=0,0,4294967296,4"
bad_manifest "mask with a fifth number" 'p.png 0 - mask=0,0,4,4,4' "mask=0,0,4,4,4"
bad_manifest "pixel budget -1 (was read as the reason)" 'p.png 0 -1 flaky' "pixels '-1'"
bad_manifest "a 'key: value' line" 'tolerance: 5' "'tolerance:': a 'key: value' line"
printf 'p.png 0 - mask=0,0,4,4 clock\n' > "$T/tol"
"$PD" compare "$T/e" "$T/a" --manifest "$T/tol" >/dev/null; ok $? "a good mask still parses"

"$PD" compare "$T/e" "$T/a" --write-hashes "$T/lib.json" >/dev/null; ok $? "--write-hashes"
"$PD" compare --hashes "$T/lib.json" "$T/a" >/dev/null; ok $? "the hash library passes its own files"
{ cat "$T/lib.json"; printf '\n{"q.png": "00"}\n'; } > "$T/lib2.json"
"$PD" compare --hashes "$T/lib2.json" "$T/a" 2>"$T/err"; rc=$?
lines=$(($(wc -l < "$T/lib.json") + 2))
[ $rc = 2 ] && grep -q "lib2.json:$lines: text after the JSON object: '{\"q.png\"" "$T/err"
ok $? "text after a hash library: exit 2 naming line $lines and the text ($(head -c 160 "$T/err"))"
{ cat "$T/lib.json"; printf '\n  \n'; } > "$T/lib3.json"
"$PD" compare --hashes "$T/lib3.json" "$T/a" >/dev/null; ok $? "blank lines after it are fine"

printf '[initial]\ntheta1 = 1e16\ntheta2 = 0\n' > "$T/big.ini"
"$PD" run "$T/big.ini" $Q -o "$T/big" 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q "big.ini:2: \[initial\] theta1 = '1e16': must be from -1e6 to 1e6 degrees" "$T/err" && [ ! -e "$T/big" ]
ok $? "theta1 = 1e16: exit 2 naming file, line and value"
"$PD" run $Q --set initial.theta1=-1e6 --set initial.theta2=720 --set solver.tf=0.01 -o "$T/ok"; ok $? "theta1 = -1e6, theta2 = 720 run"
finish
