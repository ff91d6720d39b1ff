#!/usr/bin/env bash
# An SVG or PDF pair in the light `pendulum` binary loads pendulum-vector.so
# (librsvg, poppler, Cairo), not the full module and its ~160 libraries
# (issue 20: one vector pair in 0.1 s); the verdicts are the full module's.
# A video pair still loads the full module.
. "$(dirname "$0")/../lib/test-lib.sh"
cat >"$T/a.svg" <<'SVG'
<svg xmlns="http://www.w3.org/2000/svg" width="40" height="30"><rect x="5" y="5" width="20" height="10" fill="#c00"/></svg>
SVG
sed 's/#c00/#0c0/' "$T/a.svg" >"$T/b.svg"
LD_DEBUG=files "$PD" compare "$T/a.svg" "$T/a.svg" >"$T/out" 2>"$T/ld"; rc=$?
[ $rc = 0 ]; ok $? "equal SVGs: exit 0 (got $rc)"
grep -q "file=.*pendulum-vector.so" "$T/ld"; ok $? "an SVG pair loads pendulum-vector.so"
! grep -q "file=.*pendulum-full.so" "$T/ld"; ok $? "an SVG pair does not load pendulum-full.so"
ninit=$(grep -c "calling init:" "$T/ld")
[ "$ninit" -lt 100 ]; ok $? "an SVG pair initialises $ninit libraries (< 100; the full module: ~160)"
"$PD" compare "$T/a.svg" "$T/b.svg" >"$T/out" 2>&1; rc=$?
[ $rc = 1 ] && grep -q "pixels 200 " "$T/out"; ok $? "differing SVGs: exit 1, the 20x10 rectangle's 200 pixels (got $rc: $(head -1 "$T/out"))"
if command -v rsvg-convert >/dev/null; then
    rsvg-convert -f pdf -o "$T/a.pdf" "$T/a.svg" && rsvg-convert -f pdf -o "$T/b.pdf" "$T/b.svg"
    LD_DEBUG=files "$PD" compare "$T/a.pdf" "$T/b.pdf" >"$T/out" 2>"$T/ld"; rc=$?
    [ $rc = 1 ] && grep -q "pendulum-vector.so" "$T/ld" && ! grep -q "file=.*pendulum-full.so" "$T/ld"
    ok $? "a PDF pair: exit 1 (got $rc) from pendulum-vector.so alone"
elif [ "$CI" = true ]; then
    ok 1 "rsvg-convert (librsvg2-bin) is installed (CI needs it for the PDF pair)"
else
    skip "a PDF pair from pendulum-vector.so alone" "rsvg-convert (librsvg2-bin) not installed"
fi
ffmpeg -v error -f lavfi -i color=white:size=32x32:rate=5 -frames:v 3 -pix_fmt yuv420p "$T/v.mp4" 2>/dev/null
LD_DEBUG=files "$PD" compare "$T/v.mp4" "$T/v.mp4" >"$T/out" 2>"$T/ld"; rc=$?
[ $rc = 0 ] && grep -q "file=.*pendulum-full.so" "$T/ld"; ok $? "a video pair loads the full module (exit $rc)"
finish
