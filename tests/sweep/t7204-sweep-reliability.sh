#!/usr/bin/env bash
# `pendulum sweep` when the disk fails and the files lie (issue 23): a file
# size limit (`ulimit -f`, SIGXFSZ ignored, so writes fail with EFBIG: the
# same path as ENOSPC through pd_err_from_errno) stops the sweep with the
# output-error code, the journal holds whole rows only, no run is written
# off as failed, and a resume without the limit finishes a table equal byte
# for byte to an uninterrupted sweep's; journal rows and shard metadata are
# checked against the definition (tampered ones refused, exit 2); --merge
# is bounded by the shards on disk; a sweep too big for max_memory is
# refused up front with the estimate and the key to change, and the
# up-front check stops on SIGINT; --set of a swept key is an error.  TAP.
. "$(dirname "$0")/../lib/test-lib.sh"
pid=
at_exit '[ -n "$pid" ] && kill "$pid" 2>/dev/null'

sweep_ini "$T/s.ini" 0.5 "model.spring = 0:5:40"
"$PD" sweep "$T/s.ini" -o "$T/ref" -j 2 -q; ok $? "the uninterrupted sweep"

# --- a full disk mid-sweep: the journal ---------------------------------------
# 2 KiB (ulimit -f counts 1024-byte blocks in bash): the journal of 40 rows
# (~110 bytes each) outgrows it after about 18 rows.
(ulimit -f 2; exec "$PD" sweep "$T/s.ini" -o "$T/full" -j 2 -q) 2>"$T/err"; rc=$?
rows=$(wc -l < "$T/full/sweep.rows")
[ $rc = 5 ] && grep -q 'File too large' "$T/err" && grep -q 'rerun to resume' "$T/err" && [ ! -e "$T/full/sweep.csv" ]
ok $? "journal write fails: exit 5 naming the cause, no table ($(head -c 200 "$T/err"))"
[ "$rows" -ge 1 ] && [ "$rows" -lt 40 ] && [ "$(tail -c 1 "$T/full/sweep.rows" | od -An -c | tr -d ' ')" = '\n' ] &&
  [ "$(grep -c -v '^[0-9]*,[0-9.e+-]*,true,reached tf' "$T/full/sweep.rows")" = 0 ]
ok $? "the journal holds $rows whole rows, each a finished run (none spliced, none written off as failed)"
"$PD" sweep "$T/s.ini" -o "$T/full" -j 2 > "$T/out"; rc=$?
[ $rc = 0 ] && grep -q "skipped $rows runs already finished" "$T/out" && cmp -s "$T/ref/sweep.csv" "$T/full/sweep.csv"
ok $? "after space is freed the resume finishes a table byte-identical to the uninterrupted one"

# --- a full disk mid-sweep: a run's own files (keep = data) ---------------------
sweep_ini "$T/d.ini" 0.5 "model.spring = 0:5:6" "keep = data"
"$PD" sweep "$T/d.ini" -o "$T/dref" -j 1 -q; ok $? "keep = data, uninterrupted"
(ulimit -f 2; exec "$PD" sweep "$T/d.ini" -o "$T/dfull" -j 1 -q) 2>"$T/err"; rc=$?
[ $rc = 5 ] && grep -q 'File too large' "$T/err" && ! grep -q ',false,' "$T/dfull/sweep.rows" 2>/dev/null
ok $? "a run's file fails: exit 5, not a failed run in the journal ($(head -c 160 "$T/err"))"
"$PD" sweep "$T/d.ini" -o "$T/dfull" -j 1 -q && cmp -s "$T/dref/sweep.csv" "$T/dfull/sweep.csv" &&
  [ "$(ls "$T/dfull/runs" | wc -l)" = 6 ] && cmp -s "$T/dref/runs/000003/trajectory.csv" "$T/dfull/runs/000003/trajectory.csv"
ok $? "the resume reruns that run: same table, every run's files"

# --- journal rows checked against the definition -------------------------------
cp -r "$T/ref" "$T/tam"; rm "$T/tam/sweep.csv"
sed -i '5s/^\([0-9]*\),[^,]*,/\1,99,/' "$T/tam/sweep.rows"
"$PD" sweep "$T/s.ini" -o "$T/tam" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'sweep.rows line 5: not a row of this sweep' "$T/err" && [ ! -e "$T/tam/sweep.csv" ]
ok $? "a row whose values are not its run's: exit 2 naming the line ($(head -c 160 "$T/err"))"
cp -r "$T/ref" "$T/spl"; rm "$T/spl/sweep.csv"
awk 'NR==7{printf "%s", substr($0, 1, 20); next} {print}' "$T/ref/sweep.rows" > "$T/spl/sweep.rows"
"$PD" sweep "$T/s.ini" -o "$T/spl" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'line 7: not a row of this sweep' "$T/err"
ok $? "a spliced row (a torn row continued by the next): exit 2 ($(head -c 160 "$T/err"))"

# --- shards and --merge --------------------------------------------------------
for k in 0 1; do "$PD" sweep "$T/s.ini" -o "$T/sh" --shard $k/2 -j 1 -q; done
cp -r "$T/sh" "$T/m0"; "$PD" sweep --merge "$T/m0" -q && cmp -s "$T/ref/sweep.csv" "$T/m0/sweep.csv"
ok $? "two shards merge into the uninterrupted table"
tamper() {  # NAME SED-EXPR FILE-IN-SHARD-1: a copy of the shards with one edit
  rm -rf "$T/$1"; cp -r "$T/sh" "$T/$1"; sed -i "$2" "$T/$1/shards/1-of-2/$3"
}
for c in 's/"count":40/"count":41/' 's/"hash":"[0-9a-f]*"/"hash":"0123456789abcdef"/' 's/"max_links":2/"max_links":3/' \
         's/"runs":20/"runs":21/' 's/"done":20/"done":19/' 's/"shard":1/"shard":0/' 's/tf = 0.5/tf = 0.6/'; do
  tamper tm "$c" shard.json
  "$PD" sweep --merge "$T/tm" -q 2>"$T/err"; rc=$?
  [ $rc = 2 ] && grep -q 'shard 1-of-2' "$T/err" && grep -q 'nothing merged' "$T/err" && [ ! -e "$T/tm/sweep.csv" ]
  ok $? "shard.json edited ($c): exit 2, nothing merged ($(head -c 180 "$T/err"))"
done
tamper tr '3s/,true,/,tru,/' rows.csv
"$PD" sweep --merge "$T/tr" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'rows.csv line 3: not a row of this sweep' "$T/err"; ok $? "a corrupt row in a shard: exit 2 naming it"
rm -rf "$T/x"; cp -r "$T/sh" "$T/x"; head -1 "$T/sh/shards/0-of-2/rows.csv" >> "$T/x/shards/1-of-2/rows.csv"
"$PD" sweep --merge "$T/x" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'is not of shard 1-of-2' "$T/err" && ! grep -q 'incomplete (21 of 20' "$T/err"
ok $? "a row of another shard: named, not 'incomplete (21 of 20 runs)' ($(head -c 160 "$T/err"))"
mkdir -p "$T/huge/shards/0-of-99999"; cp "$T/sh/shards/0-of-2/"* "$T/huge/shards/0-of-99999/"
"$PD" sweep --merge "$T/huge" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'shard 1-of-99999 missing (99998 of 99999 shards missing)' "$T/err"
ok $? "0-of-99999 alone: the missing shards counted from what is on disk ($(head -c 160 "$T/err"))"
mkdir -p "$T/huge2/shards/0-of-2147483647"
"$PD" sweep --merge "$T/huge2" -q 2>"$T/err"; [ $? = 2 ] && grep -q 'more than 100000 shards' "$T/err"
ok $? "0-of-2147483647: refused by name"

# --- sizes refused up front -------------------------------------------------------
sweep_ini "$T/big.ini" 1 "model.spring = 0:1:100000000"
"$PD" sweep "$T/big.ini" -o "$T/big" -q --set output.max_memory=1G 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'model.spring = 0:1:100000000 (100000000 values)' "$T/err" && grep -q 'max_memory' "$T/err" &&
  grep -q 'would hold about' "$T/err" && [ ! -e "$T/big" ]
ok $? "a key of 10^8 values: refused before expanding, with the estimate and the key ($(head -c 260 "$T/err"))"
sweep_ini "$T/grid.ini" 1 "initial.theta1 = -90:90:10000" "initial.theta2 = -90:90:10000"
"$PD" sweep "$T/grid.ini" -o "$T/grid" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'the sweep has 100000000 runs' "$T/err" && [ ! -e "$T/grid" ]
ok $? "a grid of 10^8 runs under the default budget: refused up front"
sweep_ini "$T/e12.ini" 1 "model.spring = 0:1:1e12"
"$PD" sweep "$T/e12.ini" -o "$T/e12" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'beyond the limit of 100000000' "$T/err" && ! grep -q 'count >= 1' "$T/err"
ok $? "a count of 1e12: the limit named, not 'count >= 1'"
sweep_ini "$T/ovf.ini" 1 "model.spring = -1e308:1e308:3"
"$PD" sweep "$T/ovf.ini" -o "$T/ovf" -q 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'overflows' "$T/err" && ! grep -qi 'nan' "$T/err"; ok $? "an overflowing range: said so, no -nan"
sweep_ini "$T/sig.ini" 1 "initial.theta1 = -90:90:1000" "initial.theta2 = -90:90:1000"
"$PD" sweep "$T/sig.ini" -o "$T/sig" -q --set output.max_memory=100G 2>"$T/err" & pid=$!
sleep 1; kill -INT $pid; wait $pid; rc=$?; pid=
[ $rc = 130 ] && grep -q 'interrupted while checking' "$T/err" && [ ! -e "$T/sig" ]
ok $? "SIGINT during the up-front check of 10^6 runs: exit 130, nothing written"

# --- max_memory is the process's: -j fitted to it ----------------------------------
sweep_ini "$T/mem.ini" 0.2 "model.spring = 0, 1, 2, 3"
"$PD" sweep "$T/mem.ini" -o "$T/mem" -j 4 --set solver.samples=200000 --set output.max_memory=60M >"$T/out" 2>&1; rc=$?
[ $rc = 0 ] && grep -q 'on 1 worker (of -j 4: \[output\] max_memory holds 1 run at once)' "$T/out"
ok $? "runs of ~40 MB under max_memory = 60M: -j 4 runs one at a time ($(head -1 "$T/out"))"

# --- a --set of a swept key ---------------------------------------------------------
"$PD" sweep "$T/s.ini" -o "$T/dup" -q --set model.spring=3 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'model.spring is varied by the sweep' "$T/err" && grep -q 'sweep.model.spring=SPEC' "$T/err" && [ ! -e "$T/dup" ]
ok $? "--set of a swept key: exit 2, said so ($(head -c 160 "$T/err"))"

# --- names printed escaped (class 1): a directory with ESC in its name ---------------
esc=$(printf '%s/d\033[31mred' "$T")
sweep_ini "$T/e.ini" 0.2 "model.spring = 0, 1"
"$PD" sweep "$T/e.ini" -o "$esc" -j 1 > "$T/out" 2>&1; rc=$?
[ $rc = 0 ] && [ -s "$esc/sweep.csv" ] && ! grep -q "$(printf '\033')" "$T/out" && grep -qF 'd\x1b[31mred/sweep.csv' "$T/out"
ok $? "a directory named with ESC: used as given, printed as \\x1b ($(grep sweep.csv "$T/out" | head -c 120))"

# --- digests of runs stopped at their first flip ------------------------------------
sweep_ini "$T/flip.ini" 10 "initial.theta1 = 170, 160" "stop_at = first_flip"
"$PD" sweep "$T/flip.ini" -o "$T/flip" -j 1 -q
# two samples, t0 and tf: a flipped run has one sample, so only the end state
# it stopped at can measure anything (energy_deviation, max_abs_constraint: columns 7, 8)
awk -F, 'NR > 1 && /first flip/ { n++; if ($7 == "" || $7 + 0 <= 0 || $8 == "" || $8 + 0 <= 0) bad++ }
         END { exit !(n == 2 && bad == 0) }' "$T/flip/sweep.csv"
ok $? "flipped runs: energy deviation and constraint measured up to the stop, not 0 ($(sed -n 2p "$T/flip/sweep.csv" | cut -d, -f4-8))"
finish
