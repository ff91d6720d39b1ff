#!/usr/bin/env bash
# `pendulum scenario`: the printed default is a scenario that runs to the
# same resolved values as the embedded one, with a comment line (unit,
# range) before every key; --keys lists every key of the table; example
# names and option misuse fail with one line and exit 2.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

"$PD" scenario > "$T/d.ini"; ok $? "scenario exits 0"
"$PD" scenario --keys > "$T/keys"; ok $? "scenario --keys exits 0"
# every line: section.key default unit, three columns
awk 'NF < 3 || $1 !~ /^[a-z]+\.[a-z_<>0-9]+$/ {bad = 1} END {exit bad}' "$T/keys"
ok $? "--keys: section.key  default  unit on every line"
[ "$(awk '{print $1}' "$T/keys" | sort | uniq -d | wc -l)" = 0 ]; ok $? "--keys: no key twice"

# Every fixed key is printed as key = value under its [section], right after
# a comment line; every [initial] pattern has its comment line too.
python3 - "$T/d.ini" "$T/keys" <<'PY'
import sys, re
lines = open(sys.argv[1]).read().splitlines()
keys = [l.split()[0] for l in open(sys.argv[2]) if l.strip()]
sec, seen, prev = None, {}, ""
for l in lines:
    m = re.match(r"^\[(\w+)\]$", l)
    if m: sec = m.group(1)
    m = re.match(r"^(?:; )?(\w+) = (.*)$", l)   # "; key = default": left unset
    if m:
        assert prev.startswith("; ") or re.match(r"^(\w+) = ", prev), (l, prev)
        seen.setdefault((sec, m.group(1)), prev)
    prev = l
for k in keys:
    s, name = k.split(".", 1)
    if "<i>" in name:
        one = name.replace("<i>", "1")
        assert (s, one) in seen, k
        assert seen[(s, one)].startswith("; "), (k, "no comment line")
    else:
        assert (s, name) in seen, ("missing in the printed default", k)
        assert seen[(s, name)].startswith("; "), (k, "no comment line")
PY
ok $? "printed default: every key of --keys, each after its comment line"
grep -qx '; mass at the end of each link \[kg\], range: > 0; one value for all links or N values' "$T/d.ini"
ok $? "printed default: comment gives meaning, unit and range"

# The key reference, pendulum-scenario(5) (`scenario --man`), names every key of --keys in its section.
"$PD" scenario --man > "$T/man.scd"; missing=0
while read -r key def unit; do
  sec=${key%%.*}; name=${key#*.}
  S="## [$sec]" K="*${name//_/\\_}* = " awk '$0 == ENVIRON["S"] {s = 1; next} /^#/ {s = 0} s && index($0, ENVIRON["K"]) == 1 {f = 1} END {exit !f}' "$T/man.scd" || { missing=$((missing+1)); echo "# pendulum-scenario(5) lacks $key"; }
done < "$T/keys"
[ $missing = 0 ]; ok $? "pendulum-scenario(5) lists every key of --keys in its section ($missing missing)"

# It runs, to exactly the embedded default's resolved scenario and trajectory.
"$PD" run -o "$T/emb" $Q; r1=$?
"$PD" run "$T/d.ini" -o "$T/prt" $Q; r2=$?
[ $r1 = 0 ] && [ $r2 = 0 ] && cmp -s "$T/emb/trajectory.csv" "$T/prt/trajectory.csv" \
  && python3 -c '
import json, sys
a, b = (json.load(open(p))["scenario"] for p in sys.argv[1:])
for s in (a, b): del s["output"]["dir"]   # -o differs on purpose
sys.exit(a != b)' "$T/emb/summary.json" "$T/prt/summary.json"
ok $? "printed default runs to the embedded default's scenario and trajectory"

# Examples by name; bad names and misuse.
export PENDULUM_DATADIR="$T/data"
mkdir -p "$T/data/scenarios"
cp "$SRC"/assets/scenarios/*.ini "$T/data/scenarios/"
printf '; A tiny test example\n[solver]\ntf = 1\n' > "$T/data/scenarios/tiny.ini"
"$PD" scenario tiny | cmp -s - "$T/data/scenarios/tiny.ini"; ok $? "scenario NAME prints the example"
"$PD" scenario tiny.ini | cmp -s - "$T/data/scenarios/tiny.ini"; ok $? "scenario NAME.ini too"
"$PD" scenario --list > "$T/list"
grep -Eqx 'tiny +A tiny test example' "$T/list" && grep -q '^seed  ' "$T/list"
ok $? "--list: names with their first comment, sorted: $(tr '\n' '|' < "$T/list")"
bad() {  # name expected-text -- args
  local name=$1 want=$2; shift 3
  "$PD" scenario "$@" >"$T/o" 2>"$T/e"; local rc=$?
  [ $rc = 2 ] && [ ! -s "$T/o" ] && [ "$(wc -l < "$T/e")" = 1 ] && grep -qF -- "$want" "$T/e"
  ok $? "scenario $name: exit $rc, $(head -c 160 "$T/e")"
}
bad "unknown example" "no example 'nosuch'" -- nosuch
bad "path as name" "not an example name" -- ../etc/passwd
bad "unknown option" "unknown option '--bogus'" -- --bogus
bad "two modes" "exclude each other" -- --keys --list
bad "two names" "unexpected argument" -- seed tiny
"$PD" scenario --help | head -1 | grep -q '^Usage: pendulum scenario'; ok $? "scenario --help"

finish
