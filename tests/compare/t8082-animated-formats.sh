#!/usr/bin/env bash
# GIF, APNG and WebM compare like MP4, frame by frame (issues 20 and 23):
# pairs made by ffmpeg from 12 frames, one with its 5th frame (index 4)
# changed; the frames compare reports failing are exactly those whose decoded
# frames ffmpeg itself (framemd5) says differ; an APNG named .png (acTL
# chunk) is a video at the top level and in directories; an APNG beside its
# own first frame as a still PNG is a frame count mismatch; the decoded
# pixels are bounded (--max-video-pixels); and pendulum's own animation.apng
# is checked frame by frame: two runs that share their first frame but not
# their motion differ.  Without ffmpeg: SKIP (fails under CI=true).
. "$(dirname "$0")/../lib/test-lib.sh"
if ! command -v ffmpeg >/dev/null 2>&1; then
  [ "${CI:-}" = true ] && { echo "1..1"; echo "not ok 1 - ffmpeg is needed under CI=true"; exit 1; }
  skip_all "ffmpeg not installed"
fi
mkdir -p "$T/f" "$T/c"
ffmpeg -v error -f lavfi -i testsrc=size=96x72:rate=10 -frames:v 12 -start_number 0 "$T/f/%03d.png"
cp "$T"/f/*.png "$T/c/"
ffmpeg -v error -y -i "$T/f/004.png" -vf "drawbox=x=20:y=20:w=30:h=20:color=red:t=fill" "$T/c/004.png"
for fmt in gif apng webm; do
  case $fmt in webm) o="-c:v libvpx-vp9 -lossless 1";; apng) o="-plays 0 -f apng";; gif) o="";; esac
  for s in f c; do
    # shellcheck disable=SC2086
    ffmpeg -v error -y -framerate 10 -start_number 0 -i "$T/$s/%03d.png" $o "$T/$s.$fmt"
  done
done

# failing NAME-E NAME-A: the failing frame indices compare reports, space separated
failing() { "$PD" compare "$1" "$2" --json 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)["pairs"][0]
print(d["kind"], d["video"]["frames_compared"], " ".join(str(f["index"]) for f in d["video"]["failed_frames"]))'; }
# peer NAME-E NAME-A: the frames whose decoded pixels ffmpeg's framemd5 says differ
peer() { diff <(ffmpeg -v error -i "$1" -pix_fmt rgba -f framemd5 - | grep -v '^#' | awk -F, '{print $6}') \
              <(ffmpeg -v error -i "$2" -pix_fmt rgba -f framemd5 - | grep -v '^#' | awk -F, '{print $6}') \
         | awk '/^[0-9]+c[0-9]+$/ { split($0, r, "c"); print r[1] - 1 }
                /^[0-9]+,[0-9]+c/ { split($0, r, "c"); split(r[1], q, ","); for (i = q[1]; i <= q[2]; i++) print i - 1 }' \
         | tr '\n' ' ' | sed 's/ $//'; }

for fmt in gif apng webm; do
  "$PD" compare "$T/f.$fmt" "$T/f.$fmt" >"$T/out" 2>&1; rc=$?
  [ $rc = 0 ] && grep -q "frames 12/12" "$T/out"; ok $? "$fmt: the same file passes, 12 frames compared (exit $rc)"
  got=$(failing "$T/f.$fmt" "$T/c.$fmt"); want=$(peer "$T/f.$fmt" "$T/c.$fmt")
  case $got in "video 12 4"*) r=0;; *) r=1;; esac
  [ "${got#video 12 }" = "$want" ] || r=1
  ok $r "$fmt: 5th frame changed: failing frames '${got#video 12 }', ffmpeg's differing frames '$want'"
  "$PD" compare "$T/f.$fmt" "$T/c.$fmt" >/dev/null 2>&1; rc=$?
  [ $rc = 1 ]; ok $? "$fmt: exit 1 (got $rc)"
done

# An APNG named .png: compared as a video, at the top level and in directories.
cp "$T/f.apng" "$T/fa.png"; cp "$T/c.apng" "$T/ca.png"
got=$(failing "$T/fa.png" "$T/ca.png")
[ "$got" = "video 12 4" ]; ok $? "an APNG named .png is a video: '$got'"
mkdir -p "$T/de" "$T/da"; cp "$T/f.apng" "$T/de/anim.png"; cp "$T/c.apng" "$T/da/anim.png"
cp "$T/f/000.png" "$T/de/still.png"; cp "$T/f/000.png" "$T/da/still.png"
cp "$T/f.gif" "$T/de/a.gif"; cp "$T/f.gif" "$T/da/a.gif"
"$PD" compare "$T/de" "$T/da" --json >"$T/dir.json" 2>/dev/null; rc=$?
python3 - "$T/dir.json" <<'EOF'
import json, sys
pairs = {p["name"]: p for p in json.load(open(sys.argv[1]))["pairs"]}
good = (pairs["anim.png"]["kind"] == "video" and pairs["anim.png"]["status"] == "differ"
        and [f["index"] for f in pairs["anim.png"]["video"]["failed_frames"]] == [4]
        and pairs["still.png"]["kind"] == "image" and pairs["still.png"]["status"] == "pass"
        and pairs["a.gif"]["kind"] == "video" and pairs["a.gif"]["status"] == "pass")
sys.exit(0 if good else 1)
EOF
ok $? "directories: anim.png (APNG) fails at frame 4, still.png is an image, a.gif a video (exit $rc)"
"$PD" compare "$T/f/000.png" "$T/fa.png" >"$T/out" 2>&1; rc=$?
[ $rc = 1 ] && grep -q "frame count differs: expected 1, actual 12" "$T/out"
ok $? "a still PNG against an APNG: frame count differs (exit $rc)"
# Bounded like videos: 12 frames of 96x72 on each side are 165888 pixels.
"$PD" compare "$T/fa.png" "$T/ca.png" --max-video-pixels 100000 >"$T/out" 2>&1; rc=$?
[ $rc = 2 ] && grep -q "more pixels than the limits" "$T/out"
ok $? "an APNG past --max-video-pixels is unreadable, exit 2 (got $rc)"
"$PD" compare "$T/f.gif" "$T/c.gif" --max-video-pixels 100000 >/dev/null 2>&1; rc=$?
[ $rc = 2 ]; ok $? "a GIF past --max-video-pixels: exit 2 (got $rc)"

# pendulum's own animation.apng: every frame is checked, not the first alone.
A="--no-figures --set solver.tf=1 --set animation.formats=apng --set animation.width=96 --set animation.height=96"
# shellcheck disable=SC2086
"$PD" run -q -o "$T/r1" $A && "$PD" run -q -o "$T/r2" $A && "$PD" run -q -o "$T/r3" $A --set model.gravity=12
ok $? "three runs with animation.apng"
got=$(failing "$T/r1/animation.apng" "$T/r2/animation.apng")
case $got in "video 1"[0-9]" ") r=0;; *) r=1;; esac; ok $r "two equal runs: every frame compared, none fails: '$got'"
cmp -s "$T/r1/frames/frame_0000.png" "$T/r3/frames/frame_0000.png"
ok $? "the run with other gravity starts from the same first frame"
got=$(failing "$T/r1/animation.apng" "$T/r3/animation.apng")
case $got in "video 1"[0-9]" "[1-9]*) r=0;; *) r=1;; esac
"$PD" compare "$T/r1" "$T/r3" >/dev/null 2>&1; rc=$?
[ $rc = 1 ] || r=1
ok $r "other gravity: later frames of animation.apng fail: '$got' (directories: exit $rc)"
finish
