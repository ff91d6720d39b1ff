#!/usr/bin/env bash
# [animation] ensemble = K: K chains in one video, each from its own run.
# Every video format holds every frame (ffprobe counts them); the frames are
# byte-identical from run to run (the K runs go to worker threads, the
# result must not depend on which ran where); ensemble = 1 is the plain
# animation byte for byte; chaos shows: a spread of
# 1e-4 rad is invisible at the start and a fan after 20 s on the chaotic
# spring-free chain, while the default scenario's ensemble stays together.
# TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
: >"$T/empty.ini"

if ! command -v ffprobe >/dev/null; then
    [ "${CI:-}" = true ] && { echo "Bail out! ffprobe missing (ffmpeg)"; exit 1; }
    skip_all "ffprobe missing (install ffmpeg)"
fi

"$PD" run -q -o "$T/a" --no-figures --set solver.tf=4 --set animation.ensemble=12 \
    --set animation.formats=mp4,webm,gif,apng
ok $? "ensemble of 12 chains in mp4, webm, gif, apng: exit 0"
nf=$(ls "$T/a/frames" | wc -l)
for f in mp4 webm gif apng; do
    got=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 \
          "$T/a/animation.$f" 2>/dev/null | head -1)
    [ "$got" = "$nf" ]
    ok $? "animation.$f decodes to all $nf frames (got '$got')"
done

"$PD" run -q -o "$T/b" --no-figures --no-video --set solver.tf=4 --set animation.ensemble=12
diff -r "$T/a/frames" "$T/b/frames" >/dev/null
ok $? "the same ensemble twice: frames byte-identical"

"$PD" run -q -o "$T/one" --no-figures --no-video --set solver.tf=2 --set animation.ensemble=1
"$PD" run -q -o "$T/plain" --no-figures --no-video --set solver.tf=2
diff -r "$T/one/frames" "$T/plain/frames" >/dev/null
ok $? "ensemble = 1 draws the plain animation byte for byte"

# A key list moves several keys; the summary records it.
"$PD" run -q -o "$T/list" --no-figures --no-video --set solver.tf=2 --set animation.ensemble=6 \
    --set animation.ensemble_spread='theta2:2e-3, omega1:-0.01'
python3 - "$T/list/summary.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["scenario"]["animation"]
assert a["ensemble"] == 6 and a["ensemble_spread"] == {"theta2": 2e-3, "omega1": -0.01}, a
PY
r=$?
cmp -s "$T/list/frames/frame_0020.png" "$T/one/frames/frame_0020.png"
same=$?
[ $r = 0 ] && [ $same != 0 ]
ok $? "ensemble_spread = theta2:2e-3, omega1:-0.01: runs, summary.json records the keys, frames differ from one chain"

# Colours and the spread of the fan, from the PNGs (matplotlib's imread):
# the hue classes that own a patch of pixels.
"$PD" run -q "$T/empty.ini" -o "$T/chaos" --no-figures --no-video --set model.spring=0 --set solver.tf=20 \
    --set initial.theta1=120 --set initial.theta2=-60 --set animation.ensemble=8 --set animation.ensemble_spread=1e-4 \
    --set animation.trail=0
ok $? "chaotic ensemble runs"
"$PD" run -q -o "$T/calm" --no-figures --no-video --set solver.tf=20 --set animation.ensemble=8 \
    --set animation.ensemble_spread=1e-4 --set animation.trail=0
ok $? "regular ensemble runs"
PY=python3
"$PY" -c 'import matplotlib' 2>/dev/null || PY=/usr/bin/python3
"$PY" - "$T/chaos/frames" "$T/calm/frames" <<'PY'
import sys, glob, colorsys
import matplotlib.image as mpimg
def hues(path):
    img = mpimg.imread(path)[:, :, :3]
    count = [0] * 8
    for row in img[60:-60:2]:
        for r, g, b in row[60:-60:2]:
            h, s, v = colorsys.rgb_to_hsv(r, g, b)
            if s > 0.5 and v > 0.3:
                count[int(h * 8 + 0.5) % 8] += 1
    # a chain shows when it owns a patch like the top one's, not the edges
    # peeking out from under it
    return {k for k in range(8) if count[k] >= 0.15 * max(count)}
chaos = sorted(glob.glob(sys.argv[1] + "/*.png"))
calm = sorted(glob.glob(sys.argv[2] + "/*.png"))
first, last, calm_last = hues(chaos[0]), hues(chaos[-1]), hues(calm[-1])
print("# hue classes seen: chaos first %s, chaos last %s, calm last %s" % (sorted(first), sorted(last), sorted(calm_last)))
# 1e-4 rad apart: at t0 the last chain covers the others (one hue); after
# 20 s of chaos they have fanned out (most of the 8 hues show); the regular
# chain keeps them on top of each other.
assert len(first) <= 2, first
assert len(last) >= 5, last
assert len(calm_last) <= 2, calm_last
PY
ok $? "chaos fans the chains out (>= 5 of 8 colours at 20 s), regular motion keeps them together"
finish
