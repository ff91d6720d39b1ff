#!/usr/bin/env bash
# Rough edges of the command line (issue #13): fewer links than the embedded
# default's, named bad options, one "Usage:" spelling, every option in its
# command's --help, and the font fallback (PENDULUM_FONT_FILE).  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
unset PENDULUM_FONT_FILE

# --- fewer links than the embedded default describes ----------------------------
for links in 1; do
  "$PD" run --set model.links=$links -o "$T/l$links" $Q 2>"$T/e"; rc=$?
  [ $rc = 0 ] && python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["success"] and s["scenario"]["model"]["links"] == 1
assert s["scenario"]["initial"]["position_keys"] == ["x1", "y1"]' "$T/l$links/summary.json" \
    && head -1 "$T/l$links/trajectory.csv" | grep -q '^t,x1,y1,x1d,y1d,'
  ok $? "--set model.links=$links on the embedded default runs (exit $rc) $(head -c 200 "$T/e")"
done
"$PD" run --set model.links=3 -o "$T/l3" $Q; ok $? "--set model.links=3 on the embedded default runs"
printf '[initial]\nx2 = 1.0\n' > "$T/mine.ini"
"$PD" run "$T/mine.ini" --set model.links=1 -o "$T/m1" $Q 2>"$T/e"; rc=$?
[ $rc = 2 ] && grep -qF "mine.ini:2: [initial] x2 = '1.0': link 2 does not exist" "$T/e" && [ ! -e "$T/m1" ]
ok $? "a user's file naming a missing link stays an error: $(cat "$T/e")"
"$PD" run --set model.links=1 --set initial.y2=0 -o "$T/m2" $Q 2>"$T/e"; rc=$?
[ $rc = 2 ] && grep -qF "y2" "$T/e" && grep -qF "does not exist" "$T/e"
ok $? "--set of a missing link stays an error: $(cat "$T/e")"

# --- bad options are named --------------------------------------------------------
badopt() {  # want -- args
  local want=$1; shift 2
  "$PD" "$@" >/dev/null 2>"$T/e"; local rc=$?
  [ $rc = 2 ] && [ "$(wc -l < "$T/e")" = 1 ] && grep -qF -- "$want" "$T/e"
  ok $? "$* -> exit $rc: $(cat "$T/e")"
}
badopt "option '-o' needs a value" -- run -o
badopt "option '--output' needs a value" -- run --output
badopt "option '--set' needs a value" -- run --set
badopt "option '-f' needs a value" -- run -f
badopt "unknown option '--bogus'" -- run --bogus=1
badopt "unknown option '-Z'" -- run -qZ
badopt "option '--tolerance' needs a value" -- compare a b --tolerance
badopt "unknown option '--bogus'" -- compare --bogus a b
badopt "unknown option '--bogus'" -- scenario --bogus

# --- one spelling of "Usage:", every option in --help ------------------------------
for c in "" run compare scenario sweep; do
  "$PD" $c --help > "$T/h" 2>&1
  [ "$(head -c 16 "$T/h")" = "Usage: pendulum " ]; ok $? "pendulum $c --help starts with 'Usage: pendulum '"
done
"$PD" >/dev/null 2>"$T/e"; head -1 "$T/e" | grep -q '^Usage: pendulum '; ok $? "no command: 'Usage:' on stderr"
! grep -rhoE '"usage: ' "$SRC/src" "$SRC/render" | grep -q .; ok $? "no lower-case \"usage:\" in the sources"
# The options each command's getopt table accepts, all in its --help.
for pair in run:cmd_run.c compare:cmd_compare.c scenario:cmd_scenario.c sweep:cmd_sweep.c; do
  c=${pair%%:*}; f=${pair#*:}
  missing=0; count=0
  "$PD" $c --help > "$T/h"
  for o in $(grep -oE '\{ *"[a-z][a-z-]*", *(required|no|optional)_argument' "$SRC/src/cli/$f" | grep -oE '"[a-z-]+"' | tr -d '"'); do
    count=$((count+1))
    grep -qE -- "--$o([^a-z-]|\$)" "$T/h" || { missing=$((missing+1)); echo "# $c --help lacks --$o"; }
  done
  [ $count -ge 3 ] && [ $missing = 0 ]; ok $? "$c --help lists all $count options of its getopt table ($missing missing)"
done

# --- README: its two commands, no links out of the repository ----------------------
blocks=$(awk '/^```sh$/ {b++; in_b = 1; next} /^```$/ {in_b = 0; next} in_b && b <= 2 {print b ": " $0}' "$SRC/README.md")
echo "$blocks" | grep -q '^1: .*install -y $(cat .ci/packages) ' && ! echo "$blocks" | grep -q '^1: .*packages-test' \
  && echo "$blocks" | grep -q '^2: .*install -y $(cat .ci/packages-test) .*meson test'
ok $? "README: first command installs .ci/packages only, second .ci/packages-test and tests"
for f in .ci/packages .ci/packages-test; do
  [ -s "$SRC/$f" ] && [ "$(wc -l < "$SRC/$f")" = 1 ]; ok $? "$f: one line"
done
for p in chromium clang python3-matplotlib man-db; do
  grep -qw "$p" "$SRC/.ci/packages-test" && ! grep -qw "$p" "$SRC/.ci/packages"; ok $? "$p is a test package only"
done
grep -q 'cat .ci/packages .ci/packages-test' "$SRC/.ci/run"; ok $? ".ci/run installs both lists"
! grep -nE '\]\(\.\./|`\.\./' "$SRC/README.md"; ok $? "README links no file outside the repository"
for md in "$SRC/README.md" "$SRC"/doc/*.md "$SRC/bench/README.md"; do   # the README and the manual it points to
  for f in $(grep -oE '`(tests|src|render|assets|doc|completion|bench|tools)/[A-Za-z0-9_./-]+`' "$md" | tr -d '`' | sort -u); do
    case $f in *'*'*|*'{'*) continue;; esac
    [ -e "$SRC/$f" ] || [ -e "$SRC/${f%/}" ] || { echo "# ${md#"$SRC"/} names missing $f"; false; } || ok 1 "${md#"$SRC"/}: $f exists"
  done
  for l in $(grep -oE '\]\([^)#: ]+' "$md" | cut -c3- | sort -u); do   # links and pictures, relative to the file: inside the repository, existing
    r=$(realpath -m "$(dirname "$md")/$l"); case $r in "$(realpath "$SRC")"/*) [ -e "$r" ];; *) false;; esac || ok 1 "${md#"$SRC"/} links $l: missing or outside the repository"
  done
done
ok 0 "repository paths and links of README.md, doc/*.md, bench/README.md checked"

# --- font fallback ------------------------------------------------------------------
short="--set solver.tf=1 --no-video"
"$PD" run -o "$T/f0" $short -q; ok $? "reference run with the configured font"
PENDULUM_FONT_FILE="$T/missing.ttf" "$PD" run -o "$T/f1" $short >"$T/o" 2>"$T/e"; rc=$?
[ $rc = 0 ] && grep -q "warning: $T/missing.ttf: cannot load font file" "$T/e" \
  && grep -q "not byte-reproducible" "$T/e" && [ "$(wc -l < "$T/e")" = 1 ] && grep -q '^pendulum: success' "$T/o"
ok $? "missing font file: exit $rc, one warning line, success: $(cat "$T/e")"
[ -s "$T/f1/figures/diagnostics.png" ] && [ -s "$T/f1/figures/torque_direction.pdf" ] && [ -s "$T/f1/report.pdf" ] \
  && [ "$(ls "$T/f1/frames" | wc -l)" = 16 ]
ok $? "missing font file: figures, report and all 16 frames drawn"
python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
f = s["font_fallback"]
assert f["byte_reproducible"] is False and f["requested"] == sys.argv[2] and f["used"], f
assert "fontconfig" in f["note"]' "$T/f1/summary.json" "$T/missing.ttf"
ok $? "summary.json: font_fallback says the figures are not byte-reproducible"
cp "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["font_fallback"]["used"])' "$T/f1/summary.json")" "$T/copy.ttf" 2>/dev/null
PENDULUM_FONT_FILE="$T/copy.ttf" "$PD" run -o "$T/f2" $short -q 2>"$T/e"; rc=$?
[ $rc = 0 ] && [ ! -s "$T/e" ] && ! grep -q font_fallback "$T/f2/summary.json"
ok $? "PENDULUM_FONT_FILE naming a loadable font: no warning, no font_fallback ($(cat "$T/e"))"
! grep -q font_fallback "$T/f0/summary.json"; ok $? "configured font: no font_fallback in summary.json"
printf '<?xml version="1.0"?>\n<fontconfig></fontconfig>\n' > "$T/empty.conf"
FONTCONFIG_FILE="$T/empty.conf" PENDULUM_FONT_FILE="$T/missing.ttf" "$PD" run -o "$T/f3" $short >"$T/o" 2>"$T/e"; rc=$?
[ $rc = 4 ] && [ "$(wc -l < "$T/e")" = 1 ] && grep -q "missing.ttf: cannot load font file" "$T/e" \
  && ! grep -q success "$T/o" && [ ! -e "$T/f3" ]
ok $? "no font at all: exit $rc before writing anything: $(cat "$T/e")"

finish
