#!/usr/bin/env bash
# compare -j N: a directory of pairs decoded on N threads gives -j 1's output
# byte for byte, in the same order (issue 20): the text (-v), --json, the
# HTML and JSON report with its images, the JUnit file (its time attributes
# aside) and the hash library, on a tree of 60 pairs that pass, differ,
# differ in size, are missing, new, truncated, not PNG files, unreadable
# (mode 000, unless run as root) or dangling links, in subdirectories, with
# a manifest line.  And -j 0 / -j x are usage errors.
. "$(dirname "$0")/../lib/test-lib.sh"
G="$SRC/tests/golden/default/frames"
F=$(ls "$SRC"/tests/golden/default/figures/*.png | head -1)
E="$T/e"; A="$T/a"
mkdir -p "$E/sub/deeper" "$A/sub/deeper"
for i in $(seq -w 0 59); do
    d=$E; [ $((10#$i % 3)) = 1 ] && d=$E/sub; [ $((10#$i % 7)) = 2 ] && d=$E/sub/deeper
    rel=${d#"$E"}; rel=${rel#/}; ad=$A${rel:+/$rel}
    case $((10#$i % 10)) in
        0|1|2) cp "$G/frame_0075.png" "$d/p$i.png"; cp "$G/frame_0075.png" "$ad/p$i.png" ;;  # pass
        3|4)   cp "$G/frame_0000.png" "$d/p$i.png"; cp "$G/frame_0150.png" "$ad/p$i.png" ;;  # differ
        5)     cp "$G/frame_0000.png" "$d/p$i.png"; cp "$F" "$ad/p$i.png" ;;                 # size differs
        6)     cp "$G/frame_0000.png" "$d/p$i.png" ;;                                        # missing
        7)     cp "$G/frame_0150.png" "$ad/p$i.png" ;;                                       # new
        8)     cp "$G/frame_0000.png" "$d/p$i.png"; head -c 3000 "$G/frame_0000.png" >"$ad/p$i.png" ;;  # truncated
        9)     cp "$G/frame_0000.png" "$d/p$i.png"; echo "not a png" >"$ad/p$i.png" ;;       # not a PNG
    esac
done
cp "$G/frame_0000.png" "$E/locked.png"; cp "$G/frame_0000.png" "$A/locked.png"; chmod 000 "$A/locked.png"
cp "$G/frame_0000.png" "$E/dangling.png"; ln -s "$T/nowhere.png" "$A/dangling.png"
printf 'sub/*.png 2 - reason: a looser rule\n' >"$E/tolerances"
run() {  # run J: every output of compare -j J, written to $T/o (the paths are printed), moved to $T/out.J
    local o="$T/o"; rm -rf "$o"; mkdir -p "$o"
    "$PD" compare "$E" "$A" -j "$1" -v --report "$o/report" --junit "$o/junit.xml" \
        --write-hashes "$o/hashes.json" >"$o/text" 2>&1
    echo $? >"$o/rc"
    "$PD" compare "$E" "$A" -j "$1" --json >"$o/json" 2>/dev/null
    sed -i 's/time="[0-9.]*"/time=""/g' "$o/junit.xml"
    sed -i 's/"seconds": *[0-9.e+-]*/"seconds": 0/g' "$o/json" "$o/report/report.json"
    mv "$o" "$T/out.$1"
}
run 1; run 2; run 4
[ "$(cat "$T/out.1/rc")" = 2 ]; ok $? "-j 1: exit 2 (unreadable files among them; got $(cat "$T/out.1/rc"))"
n1=$(grep -c . "$T/out.1/text"); [ "$n1" -gt 60 ]; ok $? "-j 1 lists every pair ($n1 lines)"
grep -q "^ERROR   locked.png\|^ERROR   dangling.png" "$T/out.1/text"; ok $? "-j 1: unreadable files are errors"
for j in 2 4; do
    for f in rc text json junit.xml hashes.json; do
        cmp -s "$T/out.1/$f" "$T/out.$j/$f"; ok $? "-j $j: $f is -j 1's byte for byte"
    done
    diff -r "$T/out.1/report" "$T/out.$j/report" >/dev/null; ok $? "-j $j: the report directory (HTML, JSON, images) is -j 1's"
done
"$PD" compare "$E" "$A" -j 0 >/dev/null 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q "\-j '0'" "$T/err"; ok $? "-j 0: usage error, exit 2 (got $rc)"
"$PD" compare "$E" "$A" --jobs x >/dev/null 2>&1; rc=$?
[ $rc = 2 ]; ok $? "--jobs x: usage error, exit 2 (got $rc)"
finish
