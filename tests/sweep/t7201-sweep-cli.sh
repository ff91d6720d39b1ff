#!/usr/bin/env bash
# `pendulum sweep` through the CLI: bad values up front (exit 2, nothing
# written), -j 1 and -j 2 byte-identical, shards merged equal the single
# run, a missing or incomplete shard named (exit 2), resume skips finished
# runs (also after a torn last row), SIGINT keeps the finished rows (exit
# 130) and a rerun completes them, failed runs are rows, keep = data,
# figures for one and two varied keys.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
pid=
at_exit '[ -n "$pid" ] && kill "$pid" 2>/dev/null'

sweep_ini "$T/s.ini" 1 "model.spring = 0:55:12" "model.gravity = 9.81, 3.7"

"$PD" sweep --help | grep -q -- '--shard K/N'; ok $? "sweep --help"
"$PD" sweep -q 2>/dev/null; [ $? = 2 ]; ok $? "no sweep file: exit 2"

# --- bad input up front -----------------------------------------------------
sed 's/0:55:12/5, 10, -1, 20/' "$T/s.ini" > "$T/bad.ini"
"$PD" sweep "$T/bad.ini" -o "$T/bad" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'run 4 (model.spring = -1, model.gravity = 9.81)' "$T/err" && grep -q 'must not be negative' "$T/err"
ok $? "a bad value in run 4: exit 2 naming the run, key and value ($(head -c 160 "$T/err"))"
[ ! -e "$T/bad" ]; ok $? "nothing written for a bad sweep"
"$PD" sweep "$T/s.ini" -o "$T/bad" --set sweep.mode=diagonal -q 2>/dev/null; [ $? = 2 ] && [ ! -e "$T/bad" ]
ok $? "bad --set sweep.mode: exit 2, nothing written"
"$PD" sweep "$T/s.ini" -o "$T/bad" --shard 3/3 -q 2>/dev/null; [ $? = 2 ]; ok $? "--shard 3/3: exit 2"

# --- -j 1 and -j 2 ------------------------------------------------------------
"$PD" sweep "$T/s.ini" -o "$T/j1" -j 1 -q; ok $? "-j 1 exits 0"
"$PD" sweep "$T/s.ini" -o "$T/j2" -j 2 >"$T/out2"; ok $? "-j 2 exits 0"
[ "$(wc -l < "$T/j1/sweep.csv")" = 25 ]; ok $? "sweep.csv: header + 24 rows"
head -1 "$T/j1/sweep.csv" | grep -qx 'run,model.spring,model.gravity,success,message,t_end,steps,energy_deviation,max_abs_constraint,torque_switches,first_switch_t,first_flip_t,flip1_t,flip2_t,theta1_end,theta2_end,ftle,lyapunov_max'
ok $? "sweep.csv columns"
cmp -s "$T/j1/sweep.csv" "$T/j2/sweep.csv"; ok $? "sweep.csv byte-identical for -j 1 and -j 2"
python3 - "$T/j2" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/sweep.csv")))
assert [int(r["run"]) for r in rows] == list(range(24))
assert rows[0]["model.spring"] == "0" and rows[1]["model.gravity"] == "3.7" and rows[23]["model.spring"] == "55"
assert all(r["success"] == "true" and float(r["t_end"]) == 1 and int(r["steps"]) > 10 for r in rows)
j = json.load(open(d + "/sweep.json"))
assert j["runs"] == 24 and j["failed"] == 0 and j["sweep"]["mode"] == "grid"
assert j["timings_s"]["jobs"] == 2 and j["timings_s"]["runs_per_s"] > 0
PY
ok $? "rows in index order with their values; sweep.json counts and timings"
ls "$T/j2/figures/heatmap_first_flip_t.png" "$T/j2/figures/heatmap_steps.png" >/dev/null 2>&1
ok $? "two varied keys: a heatmap per metric"
"$PD" sweep "$T/s.ini" -o "$T/one" --set sweep.model.gravity=9.81 -q && ls "$T/one/figures/sweep_model.spring.png" >/dev/null
ok $? "one varied key (--set sweep.KEY): metrics against it"

# --- resume -------------------------------------------------------------------
"$PD" sweep "$T/s.ini" -o "$T/j2" -j 2 >"$T/again"; rc=$?
[ $rc = 0 ] && grep -q 'skipped 24 runs already finished' "$T/again" && cmp -s "$T/j1/sweep.csv" "$T/j2/sweep.csv"
ok $? "rerun into the same DIR skips all 24 runs, same table"
head -10 "$T/j2/sweep.rows" > "$T/part"; printf '17,5,9.8' >> "$T/part"; cp "$T/part" "$T/j2/sweep.rows"
"$PD" sweep "$T/s.ini" -o "$T/j2" -j 2 >"$T/again"; rc=$?
[ $rc = 0 ] && grep -q 'skipped 10 runs' "$T/again" && cmp -s "$T/j1/sweep.csv" "$T/j2/sweep.csv"
ok $? "resume after a torn row: 10 skipped, the rest rerun, same table"
"$PD" sweep "$T/s.ini" -o "$T/j2" --set solver.tf=2 -q 2>"$T/err"; [ $? = 2 ] && grep -q 'another sweep' "$T/err"
ok $? "another sweep into the same DIR: exit 2"

# --- shards -----------------------------------------------------------------
for k in 0 1 2; do "$PD" sweep "$T/s.ini" -o "$T/sh" --shard $k/3 -j 1 -q || echo fail; done > "$T/shout"
[ ! -s "$T/shout" ] && [ -f "$T/sh/shards/1-of-3/rows.csv" ]; ok $? "three shards run into shards/K-of-3/"
[ "$(wc -l < "$T/sh/shards/1-of-3/rows.csv")" = 8 ] && cut -d, -f1 "$T/sh/shards/1-of-3/rows.csv" | sort -n | tr '\n' ' ' | grep -qx '1 4 7 10 13 16 19 22 '
ok $? "shard 1 of 3 holds the runs i with i mod 3 = 1"
"$PD" sweep --merge "$T/sh" -q; ok $? "--merge exits 0"
cmp -s "$T/j1/sweep.csv" "$T/sh/sweep.csv"; ok $? "merged sweep.csv byte-identical to the single-process run"
for k in 0 1; do "$PD" sweep "$T/s.ini" -o "$T/shs" --shard $k/2 -q --set sweep.model.spring=1,2,3 --set solver.tf=0.5 || echo fail; done > "$T/shout"
"$PD" sweep "$T/s.ini" -o "$T/ones" -q --set sweep.model.spring=1,2,3 --set solver.tf=0.5
[ ! -s "$T/shout" ] && "$PD" sweep --merge "$T/shs" -q && cmp -s "$T/ones/sweep.csv" "$T/shs/sweep.csv" && [ "$(wc -l < "$T/shs/sweep.csv")" = 7 ]
ok $? "shards run with --set sweep.KEY and --set: the merge rebuilds the same definition"
cp -r "$T/sh" "$T/miss"; rm -rf "$T/miss/shards/1-of-3" "$T/miss/sweep.csv"
"$PD" sweep --merge "$T/miss" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'shard 1-of-3 missing' "$T/err" && [ ! -e "$T/miss/sweep.csv" ]
ok $? "a missing shard: exit 2 naming it, no sweep.csv"
cp -r "$T/sh" "$T/inc"; rm -f "$T/inc/sweep.csv"; head -3 "$T/sh/shards/2-of-3/rows.csv" > "$T/inc/shards/2-of-3/rows.csv"
"$PD" sweep --merge "$T/inc" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'shard 2-of-3 incomplete (3 of 8 runs)' "$T/err" && [ ! -e "$T/inc/sweep.csv" ]
ok $? "an incomplete shard: exit 2 naming it"

# The GNU parallel one-liner of doc/sweep.md, as written there.
if command -v parallel >/dev/null 2>&1; then
    line=$(grep -m1 '^    parallel -j 4 pendulum sweep' "${PD_SOURCE_ROOT:?}/doc/sweep.md" | sed 's/^    //')
    line=${line//pendulum sweep/\"\$PD\" sweep}; line=${line//SWEEP.ini/\"\$T\/s.ini\"}; line=${line//DIR/\"\$T\/par\"}
    [ -n "$line" ] && PARALLEL=--will-cite eval "$line" >/dev/null 2>&1 && cmp -s "$T/j1/sweep.csv" "$T/par/sweep.csv"
    ok $? "doc/sweep.md's GNU parallel one-liner gives the single-process table"
else
    skip "GNU parallel one-liner" "parallel not installed (Debian package parallel)"
fi

# --- failed runs, keep = data ---------------------------------------------------
cat > "$T/f.ini" <<'INI'
[solver]
tf = 1
samples = 3
[output]
formats = png
[sweep]
mode = zip
solver.max_steps = 100000, 3
model.spring = 1, 2
keep = data
INI
"$PD" sweep "$T/f.ini" -o "$T/f" -q; rc=$?
[ $rc = 0 ] && sed -n 3p "$T/f/sweep.csv" | grep -q '^1,3,2,false,"*IDA stopped' && sed -n 2p "$T/f/sweep.csv" | grep -q '^0,100000,1,true,'
ok $? "a failed run is a row with success = false and the reason; the sweep goes on"
[ -f "$T/f/runs/000000/trajectory.csv" ] && [ -f "$T/f/runs/000001/summary.json" ]; ok $? "keep = data: per-run data in runs/NNNNNN/"
[ ! -e "$T/j1/runs" ]; ok $? "keep = summary (default): no per-run files"

# --- SIGINT ---------------------------------------------------------------------
cat > "$T/slow.ini" <<'INI'
[solver]
tf = 30
samples = 2
[output]
formats = png
[sweep]
model.spring = 0:60:40
INI
"$PD" sweep "$T/slow.ini" -o "$T/int" -j 2 -q 2>"$T/interr" & pid=$!
for i in $(seq 1 100); do [ -s "$T/int/sweep.rows" ] && break; sleep 0.1; done
kill -INT $pid; wait $pid; rc=$?; pid=
rows=$(wc -l < "$T/int/sweep.rows" 2>/dev/null || echo 0)
[ $rc = 130 ] && [ "$rows" -ge 1 ] && [ "$rows" -lt 40 ] && [ ! -e "$T/int/sweep.csv" ] && grep -q 'rerun to resume' "$T/interr"
ok $? "SIGINT: exit 130, the $rows finished rows kept, no table yet"
cp "$T/int/sweep.rows" "$T/kept"
"$PD" sweep "$T/slow.ini" -o "$T/int" -j 2 > "$T/resume"; rc=$?
[ $rc = 0 ] && grep -q "skipped $rows runs" "$T/resume" && [ "$(wc -l < "$T/int/sweep.csv")" = 41 ]
ok $? "the rerun skips those $rows and completes the table"
missing=0; while IFS= read -r line; do grep -qxF -- "$line" "$T/int/sweep.csv" || missing=1; done < "$T/kept"
ok $missing "rows from before the interrupt stand unchanged in sweep.csv"

# A start folded back on itself (theta2 - theta1 = 180 degrees, at rest):
# h stays in rounding noise, which once made IDA's root search cycle for
# ever; run 252 of the flip map is such a start.
timeout -s KILL 60 "$PD" sweep "$PD_SOURCE_ROOT/assets/scenarios/flip_map.ini" -o "$T/fold" -j 1 -q \
  --shard 252/10000 2>"$T/fold.err"; rc=$?
[ $rc = 0 ] && grep -q '^252,.*,true,' "$T/fold/shards/252-of-10000/rows.csv"
ok $? "folded start (flip map run 252): finishes and succeeds (rc $rc)"

finish
