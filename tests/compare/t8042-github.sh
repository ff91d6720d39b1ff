#!/usr/bin/env bash
# --format github (issue 21): one GitHub Actions annotation per failing pair
# beside the usual text, parsed the way the Actions runner parses workflow
# commands (::error k=v,k=v::message, GitHub's escapes %25 %0D %0A, and in
# properties %3A %2C), so file names holding '%', ':' and ',' survive.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
mkdir -p "$T/e" "$T/a"
for f in 'plain.png' 'odd: 100%, sure.png' 'gone.png' 'same.png'; do cp "$G/frame_0000.png" "$T/e/$f"; done
cp "$G/frame_0075.png" "$T/a/plain.png"; cp "$G/frame_0075.png" "$T/a/odd: 100%, sure.png"
cp "$G/frame_0000.png" "$T/a/same.png"
"$PD" compare "$T/e" "$T/a" --format github >"$T/out" 2>&1; rc=$?
python3 - "$T/out" "$T/e" <<'PY'
import sys, re
lines = open(sys.argv[1], encoding="utf-8").read().split("\n")
def unesc_data(s): return s.replace("%0D", "\r").replace("%0A", "\n").replace("%25", "%")
def unesc_prop(s): return s.replace("%0D", "\r").replace("%0A", "\n").replace("%3A", ":").replace("%2C", ",").replace("%25", "%")
ann = []
for l in lines:
    if not l.startswith("::"): continue
    m = re.match(r"^::([A-Za-z-]+) (.*?)::(.*)$", l)
    assert m, l
    props = {}
    for kv in m.group(2).split(","):
        k, v = kv.split("=", 1)
        props[k] = unesc_prop(v)
    ann.append((m.group(1), props, unesc_data(m.group(3))))
files = sorted(p["file"] for c, p, _ in ann)
e = sys.argv[2]
assert [c for c, _, _ in ann] == ["error"] * 3, ann
assert files == sorted([e + "/plain.png", e + "/odd: 100%, sure.png", e + "/gone.png"]), files
for c, p, msg in ann:
    name = p["file"][len(e) + 1:]
    assert p["title"].startswith("pendulum compare: ") and p["title"].endswith(name), p
    assert msg, msg
gone = [m for _, p, m in ann if p["file"].endswith("gone.png")][0]
assert gone.startswith("missing in ACTUAL"), gone
odd = [m for _, p, m in ann if "odd" in p["file"]][0]
assert "rms " in odd and "accept with: " in odd.split("\n")[1], odd
PY
r=$?
[ $r = 0 ] && [ $rc = 1 ] && grep -q "^pendulum compare: 4 pairs" "$T/out"
ok $? "three failing pairs, three ::error annotations that parse back to their files; the summary too (exit $rc)"
"$PD" compare "$T/e/same.png" "$T/a/same.png" --format github >"$T/pass" 2>&1; rc=$?
[ $rc = 0 ] && ! grep -q "^::" "$T/pass"
ok $? "nothing fails: no annotation (exit $rc)"
"$PD" compare "$T/e" "$T/a" --format github --json >"$T/j" 2>"$T/t"
python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$T/j" && [ "$(grep -c '^::error ' "$T/t")" = 3 ]
ok $? "--json keeps stdout JSON; the annotations go with the text to stderr"
"$PD" compare "$T/e" "$T/a" --format gitlab >/dev/null 2>"$T/u"; rc=$?
[ $rc = 2 ] && grep -q "expected text or github" "$T/u"
ok $? "--format with an unknown value: usage error (exit $rc)"
finish
