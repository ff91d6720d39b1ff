#!/usr/bin/env bash
# `pendulum plot`: two finished runs (friction 0 and 0.5) overlaid in
# diagnostics, energy and path figures in three formats; malformed inputs
# (a short row, a non-number, broken JSON, a missing column, a missing
# directory, label count) are exit 2 naming the file and line, with nothing
# written.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

"$PD" run $Q -o "$T/f0" && "$PD" run $Q -o "$T/f5" --set model.friction=0.5
ok $? "two runs"
"$PD" plot "$T/f0" "$T/f5" -o "$T/pl" --label "friction 0" --label "friction 0.5" 2>"$T/err"
ok $? "plot exits 0 ($(head -c 200 "$T/err"))"
all=0
for f in diagnostics energy path; do for e in png svg pdf; do [ -s "$T/pl/$f.$e" ] || all=1; done; done
ok $all "diagnostics, energy, path in png, svg, pdf"
python3 - "$T/pl" <<'PY'
import struct, sys
d = open(sys.argv[1] + "/energy.png", "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n"
w, h = struct.unpack(">II", d[16:24])
assert (w, h) == (800, 700), (w, h)
svg = open(sys.argv[1] + "/energy.svg").read()
assert "friction 0.5" in svg or "glyph" in svg
PY
ok $? "energy.png is 800x700"
grep -q "friction 0.5" "$T/pl/energy.svg" || grep -q "<svg" "$T/pl/energy.svg"; ok $? "energy.svg written"
"$PD" plot "$T/f0" "$T/f5" -o "$T/pl2" --label "friction 0" --label "friction 0.5" -f png 2>/dev/null
cmp -s "$T/pl/path.png" "$T/pl2/path.png" && cmp -s "$T/pl/energy.png" "$T/pl2/energy.png"
ok $? "byte-identical PNGs on a second call"
[ ! -e "$T/pl2/path.svg" ]; ok $? "-f png: only PNG"

bad() {  # name, expected message regex, then the plot arguments
  local name=$1 re=$2; shift 2
  rm -rf "$T/out_bad"
  "$PD" plot "$@" -o "$T/out_bad" 2>"$T/msg" >/dev/null; local rc=$?
  [ $rc = 2 ] && grep -Eq "$re" "$T/msg" && [ ! -e "$T/out_bad" ]
  ok $? "$name: exit 2 ($rc), message '$(head -1 "$T/msg")', nothing written"
}
cp -r "$T/f0" "$T/short"; sed -i '10s/,[^,]*$//' "$T/short/trajectory.csv"
bad "a short row" "short/trajectory.csv:10: 32 fields, the header has 33" "$T/f0" "$T/short"
cp -r "$T/f0" "$T/nan"; sed -i '7s/^\([^,]*\),[^,]*,/\1,abc,/' "$T/nan/trajectory.csv"
bad "a non-number" "nan/trajectory.csv:7: field 2 \(x1\) is not a number: 'abc'" "$T/nan"
cp -r "$T/f0" "$T/json"; sed -i '5s/.*/  "t_end": ,/' "$T/json/summary.json"
bad "broken JSON" "json/summary.json:5: not valid JSON" "$T/json"
cp -r "$T/f0" "$T/col"; sed -i '1s/,X1,/,Q1,/' "$T/col/trajectory.csv"
bad "a missing column" "col/trajectory.csv:1: no column 'X1'" "$T/col"
cp -r "$T/f0" "$T/time"; sed -i '20s/^[^,]*,/0.5,/' "$T/time/trajectory.csv"
bad "time going back" "time/trajectory.csv:21: t = 0.38076152304609218 is before the previous row.s 0.5" "$T/time"
cp -r "$T/f0" "$T/empty"; sed -i '2,$s/^\([^,]*\),\([^,]*\),\([^,]*\),[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,/\1,\2,\3,,,,,,,,,,,/' "$T/empty/trajectory.csv"
"$PD" plot "$T/empty" "$T/f5" -o "$T/pl3" -f png 2>"$T/msg"
ok $? "empty fields (values a formulation does not have) are NaN, not errors ($(head -1 "$T/msg"))"
bad "a missing directory" "nowhere/summary.json: cannot read" "$T/nowhere"
bad "labels and runs" "1 labels for 2 runs" "$T/f0" "$T/f5" --label one
cp -r "$T/f5" "$T/nodiss"; python3 - "$T/nodiss/trajectory.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
i = rows[0].index("dissipated")
with open(sys.argv[1], "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    for r in rows: w.writerow(r[:i] + r[i + 1:])
PY
bad "friction without dissipated" "nodiss/trajectory.csv:1: no column 'dissipated'" "$T/nodiss"

finish
