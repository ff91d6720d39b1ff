#!/usr/bin/env bash
# Issue #23: the build's identity (version and source commit) in every data
# output, and no mixing of builds.  --version prints it; summary.json,
# sweep.json, sweep.meta.json and shard.json record it; a resume of a sweep
# whose sweep.meta.json (or shard.json) names another build, or none, is
# refused (exit 2, naming both, the journal untouched); --merge of shards of
# different builds is refused naming both; shards that agree merge even when
# this binary is another build, and sweep.json says who merged.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

ver=$("$PD" --version); ok $? "--version exits 0"
B=$(printf '%s\n' "$ver" | sed -n 's/^pendulum [0-9][^ ]* (build \(.*\))$/\1/p')
V=$(printf '%s\n' "$ver" | awk '{print $2}')
case "$B" in "$V"-g[0-9a-f]*|"$V"-src-[0-9a-f]*) true ;; *) false ;; esac
ok $? "--version prints the version and the build id ($ver)"

sweep_ini "$T/s.ini" 0.5 "model.spring = 1, 2, 3, 4" "keep = data"

# --- the id in the outputs ----------------------------------------------------
"$PD" sweep "$T/s.ini" -o "$T/a" -j 1 -q; ok $? "a sweep exits 0"
python3 - "$T/a" "$B" <<'PY'
import json, sys, glob
d, b = sys.argv[1:3]
assert json.load(open(d + "/sweep.meta.json"))["build"] == b
j = json.load(open(d + "/sweep.json"))
assert j["build"] == b and "merged_by" not in j, j.get("build")
s = sorted(glob.glob(d + "/runs/*/summary.json"))
assert len(s) == 4, s
for f in s:
    x = json.load(open(f))
    assert x["build"] == b and x["software"].startswith("pendulum "), (f, x.get("build"))
PY
ok $? "sweep.meta.json, sweep.json and every run's summary.json record the build id"
"$PD" run -o "$T/r" $Q --set solver.tf=0.2 && python3 -c '
import json, sys; assert json.load(open(sys.argv[1]))["build"] == sys.argv[2]' "$T/r/summary.json" "$B"
ok $? "pendulum run: summary.json has the build id"

# --- resume: another build, or none, is refused -------------------------------
cp -r "$T/a" "$T/res"; cp "$T/a/sweep.rows" "$T/rows.before"
sed -i '$d' "$T/res/sweep.rows"   # one run left to do
cp "$T/res/sweep.rows" "$T/rows.cut"
"$PD" sweep "$T/s.ini" -o "$T/res" -j 1 -q; ok $? "the same build resumes its own sweep"
cmp -s "$T/res/sweep.rows" "$T/rows.before"; ok $? "... and completes the journal"
sed -i '$d' "$T/res/sweep.rows"
python3 - "$T/res/sweep.meta.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["build"] = "0.0.9-gdeadbeef0000"
json.dump(m, open(sys.argv[1], "w"))
PY
"$PD" sweep "$T/s.ini" -o "$T/res" -j 1 -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -qF "build 0.0.9-gdeadbeef0000, this is build $B" "$T/err" && cmp -s "$T/res/sweep.rows" "$T/rows.cut"
ok $? "resume of another build's sweep.meta.json: exit 2 naming both, journal untouched ($(head -c 200 "$T/err"))"
python3 - "$T/res/sweep.meta.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); del m["build"]
json.dump(m, open(sys.argv[1], "w"))
PY
"$PD" sweep "$T/s.ini" -o "$T/res" -j 1 -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -qF "build (none recorded" "$T/err" && grep -qF "this is build $B" "$T/err"
ok $? "resume of a journal from before build ids: exit 2 ($(head -c 200 "$T/err"))"

# --- shards -----------------------------------------------------------------
for k in 0 1; do "$PD" sweep "$T/s.ini" -o "$T/sh" --shard $k/2 -j 1 --set sweep.keep=summary -q || echo fail; done > "$T/shout"
[ ! -s "$T/shout" ] && python3 -c '
import json, sys; assert json.load(open(sys.argv[1]))["build"] == sys.argv[2]' "$T/sh/shards/1-of-2/shard.json" "$B"
ok $? "shard.json records the build id"
cp -r "$T/sh" "$T/mix"
python3 - "$T/mix/shards/1-of-2/shard.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["build"] = "0.0.9-gdeadbeef0000"
json.dump(m, open(sys.argv[1], "w"))
PY
"$PD" sweep --merge "$T/mix" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -qF "shard 1-of-2 is of build 0.0.9-gdeadbeef0000, shard 0-of-2 of build $B" "$T/err" &&
  [ ! -e "$T/mix/sweep.csv" ]
ok $? "--merge of shards of two builds: exit 2 naming both, nothing merged ($(head -c 200 "$T/err"))"
cp -r "$T/sh" "$T/old"
for k in 0 1; do python3 - "$T/old/shards/$k-of-2/shard.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); del m["build"]
json.dump(m, open(sys.argv[1], "w"))
PY
done
"$PD" sweep --merge "$T/old" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -qF "shard 0-of-2 is of build (none recorded" "$T/err" && [ ! -e "$T/old/sweep.csv" ]
ok $? "--merge of shards without a build id: exit 2 ($(head -c 200 "$T/err"))"
"$PD" sweep "$T/s.ini" -o "$T/old" --shard 0/2 -j 1 --set sweep.keep=summary -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -qF "(none recorded" "$T/err"
ok $? "resume of a shard without a build id: exit 2"
cp -r "$T/sh" "$T/other"
for k in 0 1; do python3 - "$T/other/shards/$k-of-2/shard.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["build"] = "0.0.9-gdeadbeef0000"
json.dump(m, open(sys.argv[1], "w"))
PY
done
"$PD" sweep --merge "$T/other" -q && python3 - "$T/other/sweep.json" "$B" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["build"] == "0.0.9-gdeadbeef0000" and j["merged_by"] == sys.argv[2], j
PY
ok $? "shards of one other build merge; sweep.json names their build and the merging one"
"$PD" sweep --merge "$T/sh" -q && python3 - "$T/sh/sweep.json" "$B" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["build"] == sys.argv[2] and j["merged_by"] == sys.argv[2], j
PY
ok $? "shards of this build merge"

finish
