#!/usr/bin/env bash
# The environment beside the goldens (issue 21): --update stores ACTUAL's
# fingerprint as EXPECTED/environment.json; when a pair fails and the
# fingerprints differ, the text, JSON, HTML and JUnit reports all name the
# changed components; when they agree, or nothing fails, none does; and
# `compare --env A B` prints the difference alone.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
mkdir -p "$T/e" "$T/a"
cp "$G/frame_0000.png" "$T/e/f.png"; cp "$G/frame_0000.png" "$T/a/f.png"
cp "$G/frame_0150.png" "$T/e/g.png"; cp "$G/frame_0150.png" "$T/a/g.png"
# ACTUAL is a run directory: its summary.json has the environment.
cat > "$T/a/summary.json" <<'J'
{ "software": "pendulum 0.1.0", "environment": { "Cairo": "1.16.0", "FreeType": "2.13.2",
  "Mesa": "24.0.1", "HarfBuzz": "6.0.0", "libvpx": "v1.13.0" }, "scenario": {} }
J
"$PD" compare "$T/e" "$T/a" --update >"$T/o" 2>&1; rc=$?
python3 -c "
import json,sys
s=json.load(open(sys.argv[1])); a=json.load(open(sys.argv[2]))
assert s['environment']==a['environment'] and s['from'].endswith('summary.json'), s" "$T/e/environment.json" "$T/a/summary.json"
[ $? = 0 ] && [ $rc = 0 ] && grep -q "environment: $T/e/environment.json" "$T/o"
ok $? "--update with no environment.json yet stores ACTUAL's fingerprint (exit $rc)"
# The goldens' stack: FreeType and Mesa older, libvpx absent, one extra.
cat > "$T/e/environment.json" <<'J'
{ "environment": { "Cairo": "1.16.0", "FreeType": "2.12.1", "Mesa": "22.3.6", "HarfBuzz": "6.0.0",
  "x264": "164" } }
J
want='FreeType 2.12.1 -> 2.13.2, Mesa 22.3.6 -> 24.0.1, x264 164 -> (absent), libvpx (absent) -> v1.13.0'
"$PD" compare "$T/e" "$T/a" >"$T/pass" 2>&1; rc=$?
[ $rc = 0 ] && ! grep -q "environment changed" "$T/pass"
ok $? "all pairs pass: the environment is not reported (exit $rc)"
cp "$G/frame_0075.png" "$T/a/f.png"
"$PD" compare "$T/e" "$T/a" --report "$T/rep" --junit "$T/j.xml" >"$T/text" 2>&1; rc=$?
[ $rc = 1 ] && grep -qF "environment changed ($T/e/environment.json -> $T/a/summary.json): $want" "$T/text"
ok $? "text names the changed components (exit $rc)"
"$PD" compare "$T/e" "$T/a" --json >"$T/r.json" 2>/dev/null
python3 - "$T/r.json" "$want" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["environment"]
assert r["changed_text"] == sys.argv[2], r
ch = {c["component"]: (c["expected"], c["actual"]) for c in r["changed"]}
assert ch == {"FreeType": ("2.12.1", "2.13.2"), "Mesa": ("22.3.6", "24.0.1"), "x264": ("164", None),
              "libvpx": (None, "v1.13.0")}, ch
PY
ok $? "--json: environment.changed lists each component with both versions"
python3 - "$T/rep/report.json" "$T/rep/index.html" "$want" <<'PY'
import json, sys, html, re
assert json.load(open(sys.argv[1]))["environment"]["changed_text"] == sys.argv[3]
m = re.search(r'<span id="env-changed">(.*?)</span>', open(sys.argv[2]).read())
assert m and html.unescape(m.group(1)) == sys.argv[3], m
PY
ok $? "HTML report and report.json name them"
python3 - "$T/j.xml" "$want" <<'PY'
import sys, xml.etree.ElementTree as ET
cases = ET.parse(sys.argv[1]).getroot().iter("testcase")
fails = [(c.get("name"), f.get("message")) for c in cases for f in c.findall("failure")]
assert len(fails) == 1 and fails[0][0] == "f.png", fails
assert fails[0][1].endswith("; environment changed: " + sys.argv[2]), fails
PY
ok $? "JUnit: the failing testcase's message names them"
# Same stack, failing pair: nothing to name.
python3 -c "
import json,sys; a=json.load(open(sys.argv[1])); json.dump({'environment': a['environment']}, open(sys.argv[2],'w'))" \
  "$T/a/summary.json" "$T/e/environment.json"
"$PD" compare "$T/e" "$T/a" --junit "$T/j2.xml" >"$T/same" 2>&1; rc=$?
[ $rc = 1 ] && ! grep -q "environment changed" "$T/same" "$T/j2.xml"
ok $? "a failing pair with the same stack names no change (exit $rc)"
# --env alone: directories, a summary.json, an environment file.
cat > "$T/old.json" <<'J'
{ "environment": { "Cairo": "1.16.0", "FreeType": "2.12.1", "Mesa": "22.3.6", "HarfBuzz": "6.0.0", "libvpx": "v1.13.0" } }
J
"$PD" compare --env "$T/old.json" "$T/a" >"$T/env" 2>&1; rc=$?
[ $rc = 1 ] && [ "$(head -2 "$T/env")" = "$(printf 'FreeType 2.12.1 -> 2.13.2\nMesa 22.3.6 -> 24.0.1')" ] \
  && grep -q "2 of 5 components differ" "$T/env"
ok $? "--env A B prints each changed component, exit 1 (got $rc)"
"$PD" compare --env "$T/a/summary.json" "$T/e" >"$T/env0" 2>&1; rc=$?
[ $rc = 0 ] && grep -q "0 of 5 components differ" "$T/env0"
ok $? "--env on equal fingerprints: exit 0 (got $rc)"
"$PD" compare --env "$T/old.json" "$T/a" --json >"$T/env.json" 2>/dev/null
python3 -c "
import json,sys; r=json.load(open(sys.argv[1]))
assert [c['component'] for c in r['changed']]==['FreeType','Mesa'], r" "$T/env.json"
ok $? "--env --json: the changed components as JSON"
echo '{ "environment": { "FreeType": { "nested": 1 } } }' > "$T/bad.json"
printf '{ "environment": { "FreeType": "2.1' > "$T/trunc.json"
echo '{ "software": "pendulum 0.0.9", "scenario": {} }' > "$T/oldsum.json"
"$PD" compare --env "$T/bad.json" "$T/a" 2>"$T/e1"; r1=$?
"$PD" compare --env "$T/trunc.json" "$T/a" 2>"$T/e2"; r2=$?
"$PD" compare --env "$T/oldsum.json" "$T/a" 2>"$T/e3"; r3=$?
"$PD" compare --env "$T/nowhere" "$T/a" 2>"$T/e4"; r4=$?
[ "$r1$r2$r3$r4" = 2222 ] && grep -q 'bad.json: key "environment"."FreeType": expected a version string, found object' "$T/e1" \
  && grep -q "trunc.json: not valid JSON" "$T/e2" && grep -q 'oldsum.json: no "environment" key' "$T/e3" \
  && grep -q "nowhere" "$T/e4"
ok $? "bad fingerprints: exit 2 naming the file and the key ($r1$r2$r3$r4)"
# Deep nesting and a huge file are refused, bounded.
python3 -c "print('{\"environment\":' + '['*100000 + ']'*100000 + '}')" > "$T/deep.json"
"$PD" compare --env "$T/deep.json" "$T/a" 2>"$T/e5"; r5=$?
[ $r5 = 2 ] && grep -q "deep.json: not valid JSON" "$T/e5"
ok $? "100000 levels of nesting: refused (exit $r5)"
# --generate writes the fingerprint into the generate directory, not EXPECTED.
cp "$T/old.json" "$T/e/environment.json"
"$PD" compare "$T/e" "$T/a" --generate "$T/gen" >/dev/null 2>&1
cmp -s "$T/old.json" "$T/e/environment.json" && python3 -c "
import json,sys; assert json.load(open(sys.argv[1]))['environment']['FreeType']=='2.13.2'" "$T/gen/environment.json"
ok $? "--generate DIR stores ACTUAL's fingerprint in DIR, EXPECTED's untouched"
# environment.json in EXPECTED is the goldens' own file, not a pair.
"$PD" compare "$T/e" "$T/a" --json 2>/dev/null | python3 -c "
import json,sys; r=json.load(sys.stdin); assert 'environment.json' not in r['ignored'] and all(p['name']!='environment.json' for p in r['pairs']), r['ignored']"
ok $? "EXPECTED/environment.json is neither compared nor listed as ignored"
finish
