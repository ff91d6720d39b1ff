#!/usr/bin/env bash
# `meson install` into a DESTDIR, then the installed tree used from another
# directory as a new user would: the binary runs; `man -l` renders each page
# without troff warnings; pendulum-scenario(5) lists exactly the keys of
# `pendulum scenario --keys` (the parser's table) and pendulum(1) every
# option of each --help; every installed example scenario runs; LICENSE is
# installed; bash completion completes subcommands, options and --set keys.
# TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
MESON=${PD_MESON:?PD_MESON not set}
BUILD=${PD_BUILD_ROOT:?}
PREFIX=${PD_PREFIX:?}

D="$T/dest"
"$MESON" install -C "$BUILD" --destdir "$D" --no-rebuild --quiet >"$T/install.log" 2>&1
ok $? "meson install --destdir: $(tail -c 300 "$T/install.log" | tr '\n' ' ')"
R="$D$PREFIX"
PD="$R/bin/pendulum"
[ -x "$PD" ]; ok $? "bin/pendulum installed"
[ -x "$PD" ] || finish

mkdir -p "$T/elsewhere" && cd "$T/elsewhere" || exit 1
unset PENDULUM_DATADIR PENDULUM_FONT_FILE
"$PD" --version | grep -q '^pendulum [0-9]'; ok $? "installed binary runs from another directory"

# --- man pages -----------------------------------------------------------------
for page in man1/pendulum.1 man5/pendulum-scenario.5; do
  f="$R/share/man/$page"
  [ -f "$f" ]; ok $? "$page installed"
  MANWIDTH=80 man -l "$f" >"$T/page.txt" 2>"$T/page.err"; rc=$?
  name=$(basename "$page" | sed 's/\.[0-9]$//')
  [ $rc = 0 ] && [ ! -s "$T/page.err" ] && grep -q '^NAME' "$T/page.txt" && grep -q "^       $name - " "$T/page.txt"
  ok $? "man -l $page renders (NAME section, no troff warnings: $(head -c 200 "$T/page.err"))"
done
for f in "$R"/share/man/man*/*; do
  MANWIDTH=80 man -l "$f" >/dev/null 2>"$T/any.err" && [ ! -s "$T/any.err" ]
  ok $? "man -l $(basename "$f") (every installed page)"
done

# pendulum-scenario(5) against the key table: same keys, same defaults, and
# every section heading.
MANWIDTH=200 man -l "$R/share/man/man5/pendulum-scenario.5" 2>/dev/null | col -b > "$T/scen.txt"
"$PD" scenario --keys > "$T/keys.txt"; ok $? "scenario --keys"
nkeys=$(wc -l < "$T/keys.txt")
missing=0
while read -r key def unit; do
  sec=${key%%.*}; name=${key#*.}
  # the key's entry "name = default" below its section's heading
  awk -v s="   [$sec]" -v e="       $name = $def" '$0 == s {in_s = 1; next} /^   \[/ {in_s = 0} in_s && $0 == e {f = 1} END {exit !f}' "$T/scen.txt" || { missing=$((missing+1)); echo "# not in pendulum-scenario(5): $key = $def"; }
  [ "$unit" = "-" ] && unit=none
  grep -qF "Unit: $unit." "$T/scen.txt" || { missing=$((missing+1)); echo "# unit of $key not in the page: $unit"; }
done < "$T/keys.txt"
[ "$nkeys" -ge 31 ] && [ $missing = 0 ]; ok $? "pendulum-scenario(5) documents all $nkeys keys of --keys with their defaults and units ($missing missing)"
entries=$(sed -n '/^KEYS/,/^EXAMPLES/p' "$T/scen.txt" | grep -cE '^       [a-z_<>0-9]+ = ')
[ "$entries" = "$nkeys" ]; ok $? "pendulum-scenario(5) has no key the table lacks ($entries entries, $nkeys keys)"

# pendulum(1) names every option of every --help
help_options() {  # the long options a command's --help lists, one per line
  "$PD" "$1" --help | grep -oE -- '^ +(-[a-zA-Z], )?--[a-z][a-z-]*' | grep -oE -- '--[a-z-]+' | sort -u
}
MANWIDTH=200 man -l "$R/share/man/man1/pendulum.1" 2>/dev/null | col -b > "$T/pd1.txt"
missing=0
# the commands `pendulum --help` lists
commands=$("$PD" --help | sed -n '/^Commands:/,/^$/p' | grep -oE '^  [a-z]+' | tr -d ' ')
[ "$(echo $commands | wc -w)" -ge 3 ]; ok $? "pendulum --help lists commands: $(echo $commands)"
for cmd in $commands; do
  for opt in $(help_options $cmd); do
    grep -qE -- "(^|[^a-z-])$opt([^a-z-]|$)" "$T/pd1.txt" || { missing=$((missing+1)); echo "# pendulum(1) lacks $cmd $opt"; }
  done
  grep -qE "^       $cmd( |$)" "$T/pd1.txt" || { missing=$((missing+1)); echo "# pendulum(1) lacks command $cmd"; }
done
[ $missing = 0 ]; ok $? "pendulum(1) covers every command and every option of each --help ($missing missing)"

# --- examples, licence ----------------------------------------------------------
S="$R/share/pendulum/scenarios"
nsrc=$(ls "$SRC/assets/scenarios"/*.ini | wc -l)
ninst=$(ls "$S"/*.ini 2>/dev/null | wc -l)
[ "$ninst" = "$nsrc" ] && [ "$ninst" -ge 1 ]; ok $? "all $nsrc example scenarios installed under share/pendulum/scenarios ($ninst)"
"$PD" scenario --list > "$T/list.txt"; rc=$?
[ $rc = 0 ] && [ "$(wc -l < "$T/list.txt")" = "$ninst" ] && grep -q '^seed ' "$T/list.txt"
ok $? "scenario --list finds the installed examples beside the binary: $(head -c 200 "$T/list.txt" | tr '\n' '|')"
PENDULUM_DATADIR="$T/none" "$PD" scenario --list >/dev/null 2>"$T/e"; rc=$?
[ $rc = 2 ] && grep -q "$T/none/scenarios" "$T/e"; ok $? "PENDULUM_DATADIR is honoured (missing dir: exit $rc, $(cat "$T/e"))"
for f in "$S"/*.ini; do
  name=$(basename "$f" .ini)
  "$PD" scenario "$name" | cmp -s - "$f"; ok $? "scenario $name prints the installed file"
  if grep -q '^\[sweep\]' "$f"; then
    # A sweep example runs as a sweep, on a small grid of its own keys.
    "$PD" sweep "$f" -o "$T/run_$name" -j 2 --set sweep.initial.theta1=-90:90:3 --set sweep.initial.theta2=-90:90:3 >"$T/run.log" 2>&1; rc=$?
    [ $rc = 0 ] && [ -s "$T/run_$name/sweep.csv" ]
  else
    "$PD" run "$f" -o "$T/run_$name" --no-frames --no-video -q >"$T/run.log" 2>&1; rc=$?
    [ $rc = 0 ] && grep -q '"success": *true' "$T/run_$name/summary.json"
  fi
  ok $? "installed example $name runs (exit $rc) $(head -c 200 "$T/run.log" | tr '\n' ' ')"
done
cmp -s "$R/share/doc/pendulum/LICENSE" "$SRC/LICENSE"; ok $? "LICENSE installed in share/doc/pendulum"
grep -q "license: 'MIT'" "$SRC/meson.build" && grep -q '^MIT License' "$SRC/LICENSE"; ok $? "LICENSE is the licence meson.build declares"

# --- bash completion ----------------------------------------------------------------
C="$R/share/bash-completion/completions/pendulum"
[ -f "$C" ]; ok $? "bash completion installed"
if [ -f /usr/share/bash-completion/bash_completion ]; then
  complete_words() {  # words... -> COMPREPLY one per line
    PATH="$R/bin:$PATH" bash -c '
      source /usr/share/bash-completion/bash_completion; source "$1"; shift
      COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
      COMP_LINE="$*"; COMP_POINT=${#COMP_LINE}
      _pendulum pendulum "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD-1]}"
      printf "%s\n" "${COMPREPLY[@]}"' _ "$C" "$@" 2>/dev/null
  }
  complete_words pendulum "" > "$T/c1"
  missing=0
  for cmd in $commands; do grep -qx "$cmd" "$T/c1" || { missing=$((missing+1)); echo "# completion lacks $cmd"; }; done
  [ $missing = 0 ]; ok $? "completion: every command of pendulum --help ($(tr '\n' ' ' < "$T/c1"))"
  for cmd in $commands; do
    complete_words pendulum $cmd -- > "$T/c2"
    missing=0
    for opt in $(help_options $cmd); do
      grep -qx -- "$opt" "$T/c2" || { missing=$((missing+1)); echo "# completion lacks $cmd $opt"; }
    done
    nopt=$(help_options $cmd | wc -l)
    [ $missing = 0 ] && [ "$nopt" -ge 2 ]; ok $? "completion: all $nopt options of $cmd --help ($missing missing)"
  done
  complete_words pendulum run --set "" > "$T/c3"
  fixed=$(grep -vc '<' "$T/keys.txt")
  [ "$(grep -c '=$' "$T/c3")" = "$fixed" ] && grep -qx 'model.links=' "$T/c3" && grep -qx 'solver.tf=' "$T/c3"
  ok $? "completion: --set offers all $fixed fixed keys of --keys ($(wc -l < "$T/c3") offered)"
  complete_words pendulum run --set mod > "$T/c4"
  ! grep -qv '^model\.' "$T/c4" && grep -qx 'model.spring=' "$T/c4"; ok $? "completion: --set mod -> model keys only"
  complete_words pendulum scenario "" > "$T/c5"
  grep -qx seed "$T/c5"; ok $? "completion: scenario NAME offers the installed examples"
else
  skip "completion" "bash-completion not installed (package bash-completion)"
fi

finish
