#!/usr/bin/env bash
# Issue 23, class 1: compare's outputs never damage what they point at.
# afile.h's rules (a device or FIFO is written in place, a symlink followed,
# never replaced, a dangling one refused), compare_paths.c's check of
# outputs against inputs (an output that is an input, or inside EXPECTED or
# ACTUAL, or an --update that a symlinked subdirectory takes out of
# EXPECTED: exit 2, nothing written), and pd_cli_textf's escaping of names.
. "$(dirname "$0")/../lib/test-lib.sh"

red=iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGP4z8AAAAMBAQDJ/pLvAAAAAElFTkSuQmCC
blue=iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGNgYPgPAAEDAQAIicLsAAAAAElFTkSuQmCC
mkdir -p "$T/E" "$T/A"
echo "$red" | base64 -d > "$T/E/x.png"
echo "$blue" | base64 -d > "$T/A/x.png"
cp "$T/E/x.png" "$T/x.orig"
cmp_one() { "$PD" compare "$T/E/x.png" "$T/A/x.png" "$@" > "$T/out" 2> "$T/err"; echo $?; }

# --- afile: devices, FIFOs, symlinks --------------------------------------
c=$(cmp_one --junit /dev/null)
[ "$c" = 1 ] && [ -c /dev/null ]; ok $? "--junit /dev/null: exit 1 (the pair differs), /dev/null still a character device (exit $c)"

mkfifo "$T/fifo"
timeout 20 cat "$T/fifo" > "$T/fifo.got" &
reader=$!
at_exit "kill $reader 2>/dev/null"
c=$(cmp_one --junit "$T/fifo")
wait $reader
[ "$c" = 1 ] && [ -p "$T/fifo" ] && grep -q '<testsuites' "$T/fifo.got"
ok $? "--junit FIFO: the reader gets the XML, the FIFO stays a FIFO (exit $c)"

echo old > "$T/real.xml"
ln -s real.xml "$T/link.xml"
c=$(cmp_one --junit "$T/link.xml")
[ "$c" = 1 ] && [ -L "$T/link.xml" ] && [ "$(readlink "$T/link.xml")" = real.xml ] && grep -q '<testsuites' "$T/real.xml"
ok $? "--junit through a symlink: the link stays, the file it names is replaced (exit $c)"
no_temps "$T"; ok $? "no temporary left beside the link's target"

ln -s nowhere.xml "$T/dangling.xml"
c=$(cmp_one --junit "$T/dangling.xml")
[ "$c" = 2 ] && [ ! -e "$T/nowhere.xml" ] && [ -L "$T/dangling.xml" ]
ok $? "--junit at a dangling symlink: refused (exit $c), nothing created where it points"

ln -s real.png "$T/diff-link.png"
echo keep > "$T/real.png"
c=$(cmp_one --diff "$T/diff-link.png")
[ "$c" = 1 ] && [ -L "$T/diff-link.png" ] && [ "$(head -c 4 "$T/real.png" | tail -c 3)" = PNG ]
ok $? "--diff through a symlink: the link stays, its target gets the PNG (exit $c)"

# --- outputs against inputs -------------------------------------------------
c=$(cmp_one --diff "$T/E/x.png")
[ "$c" = 2 ] && cmp -s "$T/E/x.png" "$T/x.orig" && grep -q 'is EXPECTED' "$T/err"
ok $? "--diff at the baseline: refused (exit $c), the baseline unchanged"

ln "$T/E/x.png" "$T/hardlink.png"
c=$(cmp_one --diff "$T/hardlink.png")
[ "$c" = 2 ] && cmp -s "$T/E/x.png" "$T/x.orig"
ok $? "--diff at a hard link of the baseline: refused (exit $c)"

"$PD" compare "$T/E" "$T/A" --junit "$T/E/j.xml" > /dev/null 2> "$T/err"; c=$?
[ "$c" = 2 ] && [ ! -e "$T/E/j.xml" ] && grep -q 'inside EXPECTED' "$T/err"
ok $? "--junit inside EXPECTED: refused (exit $c), not written"

"$PD" compare "$T/E" "$T/A" --report "$T/A/rep" > /dev/null 2> "$T/err"; c=$?
[ "$c" = 2 ] && [ ! -e "$T/A/rep" ] && grep -q 'inside ACTUAL' "$T/err"
ok $? "--report inside ACTUAL: refused (exit $c), not created"

"$PD" compare "$T/E" "$T/A" --write-hashes "$T/A/sub/../h.json" > /dev/null 2> "$T/err"; c=$?
[ "$c" = 2 ] && [ ! -e "$T/A/h.json" ]
ok $? "--write-hashes inside ACTUAL (spelled with ..): refused (exit $c)"

ln -s "$T/A" "$T/Alink"
"$PD" compare "$T/E" "$T/A" --junit "$T/Alink/j.xml" > /dev/null 2> "$T/err"; c=$?
[ "$c" = 2 ] && [ ! -e "$T/A/j.xml" ]
ok $? "--junit inside ACTUAL through a symlink: refused (exit $c)"

"$PD" compare "$T/E" "$T/A" --junit "$T/j.xml" > /dev/null 2>&1; c=$?
[ "$c" = 1 ] && grep -q '<testsuites' "$T/j.xml"
ok $? "--junit beside the trees: written (exit $c)"

# --- --update through a symlinked subdirectory -----------------------------
mkdir -p "$T/E2" "$T/A2/sub" "$T/outside"
cp "$T/E/x.png" "$T/E2/x.png"
cp "$T/A/x.png" "$T/A2/x.png"
ln -s "$T/outside" "$T/E2/sub"
cp "$T/A/x.png" "$T/A2/sub/y.png"
"$PD" compare "$T/E2" "$T/A2" --update > /dev/null 2> "$T/err"; c=$?
[ "$c" = 2 ] && [ -z "$(ls -A "$T/outside")" ] && cmp -s "$T/E2/x.png" "$T/x.orig" && grep -q 'outside' "$T/err"
ok $? "--update through a symlinked subdirectory of EXPECTED: refused (exit $c), nothing written anywhere"

rm "$T/E2/sub"; mkdir -p "$T/E2/real"; ln -s real "$T/E2/sub"
"$PD" compare "$T/E2" "$T/A2" --update > /dev/null 2>&1; c=$?
[ "$c" -le 1 ] && [ -f "$T/E2/real/y.png" ] && cmp -s "$T/E2/x.png" "$T/A2/x.png"
ok $? "--update through a symlink that stays inside EXPECTED: updated (exit $c)"

# --- names with terminal escapes --------------------------------------------
esc=$(printf '\033')
name="e${esc}[31mred${esc}]0;pwned$(printf '\007').png"
cp "$T/A/x.png" "$T/A/$name"
cp "$T/E/x.png" "$T/E/$name"
"$PD" compare "$T/E" "$T/A" > "$T/out" 2>&1
! grep -q "$esc" "$T/out" && grep -qF 'e\x1b[31mred\x1b]0;pwned\x07.png' "$T/out"
ok $? "a name with ESC and BEL is printed escaped (\\x1b), no raw control byte"
"$PD" compare "$T/E/$name" "$T/A/missing${esc}.png" > "$T/out" 2>&1
! grep -q "$esc" "$T/out" && grep -qF 'missing\x1b.png' "$T/out"
ok $? "an error message quoting such a name is escaped too"
"$PD" compare "$T/E" "$T/A" --json 2>/dev/null > "$T/json"
! grep -q "$esc" "$T/json" && grep -qF '\u001b' "$T/json"
ok $? "--json escapes it as \\u001b"
finish
