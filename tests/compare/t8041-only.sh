#!/usr/bin/env bash
# Accepting one change (issue 21): --update --only GLOB (repeatable) copies
# exactly the pairs the globs match and nothing else; the HTML report and
# report.json give each failing pair a shell-quoted command that, run as
# is, accepts that pair alone, whatever characters its name holds.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
names=("a/x.png" "a/y.png" "b/z.png" "c[1].png" "it's a.png" "d/same.png")
setup() {
  rm -rf "$T/e" "$T/a"; mkdir -p "$T/e/a" "$T/e/b" "$T/e/d" "$T/a/a" "$T/a/b" "$T/a/d"
  for f in "${names[@]}"; do cp "$G/frame_0000.png" "$T/e/$f"; cp "$G/frame_0075.png" "$T/a/$f"; done
  cp "$G/frame_0150.png" "$T/e/d/same.png"; cp "$G/frame_0150.png" "$T/a/d/same.png"
}
# accepted NAME...: exactly these EXPECTED files now equal ACTUAL's.
accepted() {
  local f want
  for f in "${names[@]}"; do
    want=0
    for w in "$@"; do [ "$w" = "$f" ] && want=1; done
    [ "$f" = d/same.png ] && continue
    if cmp -s "$T/e/$f" "$T/a/$f"; then [ $want = 1 ] || { echo "# $f accepted"; return 1; }
    else [ $want = 0 ] || { echo "# $f not accepted"; return 1; }; fi
  done
}
setup
"$PD" compare "$T/e" "$T/a" --update --only 'a/*' >"$T/o" 2>&1; rc=$?
[ $rc = 1 ] && accepted a/x.png a/y.png && grep -q "updated $T/e/a/x.png" "$T/o" && ! grep -q "updated $T/e/b" "$T/o"
ok $? "--only 'a/*' accepts a/x.png and a/y.png alone; the rest still fail (exit $rc)"
setup
"$PD" compare "$T/e" "$T/a" --update --only b/z.png --only 'c\[1\].png' >/dev/null 2>&1; rc=$?
[ $rc = 1 ] && accepted b/z.png 'c[1].png'
ok $? "--only twice: the union of both globs (exit $rc)"
setup
"$PD" compare "$T/e" "$T/a" --update --only 'nothing*' >/dev/null 2>&1; rc=$?
[ $rc = 1 ] && accepted
ok $? "--only matching nothing copies nothing (exit $rc)"
"$PD" compare "$T/e" "$T/a" --only 'a/*' >/dev/null 2>"$T/u"; rc=$?
[ $rc = 2 ] && grep -q -- "--only needs --update or --generate" "$T/u"
ok $? "--only without --update or --generate: usage error (exit $rc)"
# Every failing pair's accepting command, run through the shell as printed.
mkdir -p "$T/bin"; ln -s "$(readlink -f "$PD")" "$T/bin/pendulum"
setup
"$PD" compare "$T/e" "$T/a" --report "$T/rep" --threshold 3 >/dev/null 2>&1
python3 - "$T/rep/report.json" "$T/rep/index.html" > "$T/cmds" <<'PY'
import json, sys, html, re
r = json.load(open(sys.argv[1]))
cmds = {p["name"]: p["accept_command"] for p in r["pairs"] if p["status"] == "differ"}
page = [html.unescape(c) for c in re.findall(r'<code class="accept">(.*?)</code>', open(sys.argv[2]).read())]
assert sorted(page) == sorted(cmds.values()) and len(cmds) == 5, (page, cmds)
assert all(p.get("accept_command") is None for p in r["pairs"] if p["status"] == "pass")
assert all("--threshold 3" in c for c in cmds.values()), cmds
for n in sorted(cmds): print(n + "\t" + cmds[n])
PY
ok $? "report: one accepting command per failing pair, in the HTML and report.json, with the run's rules"
good=0
while IFS=$'\t' read -r name cmd; do
  setup
  (cd "$T" && PATH="$T/bin:$PATH" sh -c "$cmd" >/dev/null 2>&1)
  if accepted "$name"; then good=$((good+1)); else echo "# $cmd"; fi
done < "$T/cmds"
[ $good = 5 ]; ok $? "each command, run by sh, accepts its pair and nothing else ($good of 5)"
finish
