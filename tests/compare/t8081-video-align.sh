#!/usr/bin/env bash
# compare finds what changed in a video (issue 20): videos made here by ffmpeg
# from one sequence of 30 distinct frames, with a frame dropped, duplicated or
# inserted, an offset start, two edits at once; the message names the edit
# and the aligned frames are compared (they pass: lossless x264, the same
# frames); a changed frame after a drop still fails, named by EXPECTED's index
# and ACTUAL's; a lossy pair with a drop is still aligned; another frame rate
# or a doubled length is one line; the aligned pairs' SSIM and PSNR are
# ffmpeg's on the aligned streams.  Without ffmpeg: SKIP (fails under CI=true).
. "$(dirname "$0")/../lib/test-lib.sh"
if ! command -v ffmpeg >/dev/null 2>&1; then
  [ "${CI:-}" = true ] && { echo "1..1"; echo "not ok 1 - ffmpeg is needed under CI=true"; exit 1; }
  skip_all "ffmpeg not installed"
fi
ffmpeg -v error -f lavfi -i testsrc=size=96x72:rate=15 -frames:v 30 -start_number 0 "$T/f%03d.png"
ffmpeg -v error -f lavfi -i smptebars=size=96x72 -frames:v 1 "$T/x.png"
ffmpeg -v error -i "$T/f012.png" -vf "drawbox=x=20:y=20:w=30:h=20:color=red:t=fill" "$T/c.png"
# seq NAME FRAME...: a directory of PNGs in that order (X: the bars, C: frame 12 changed)
seq_of() {
  local name=$1 k=0 i; shift; mkdir -p "$T/s_$name"
  for i in "$@"; do
    case $i in X) cp "$T/x.png" "$T/s_$name/$(printf %03d $k).png";;
               C) cp "$T/c.png" "$T/s_$name/$(printf %03d $k).png";;
               *) cp "$T/f$(printf %03d "$i").png" "$T/s_$name/$(printf %03d $k).png";; esac
    k=$((k+1))
  done
}
# enc NAME OUT [RATE] [CODEC OPTIONS...]
enc() {
  local name=$1 out=$2 rate=${3:-15}; shift 3 2>/dev/null || shift $#
  [ $# -gt 0 ] || set -- -qp 0
  ffmpeg -v error -y -framerate "$rate" -start_number 0 -i "$T/s_$name/%03d.png" -c:v libx264 "$@" \
    -preset ultrafast -pix_fmt yuv420p "$T/$out"
}
all=$(seq 0 29)
seq_of e $all;                                     enc e e.mp4
seq_of drop $(seq 0 9) $(seq 11 29);               enc drop drop.mp4
seq_of dup $(seq 0 10) 10 $(seq 11 29);            enc dup dup.mp4
seq_of ins $(seq 0 9) X $(seq 10 29);              enc ins ins.mp4
seq_of late $(seq 3 29);                           enc late late.mp4
seq_of early X X $all;                             enc early early.mp4
seq_of cut $(seq 0 26);                            enc cut cut.mp4
seq_of two $(seq 0 4) $(seq 6 19) 19 $(seq 20 29); enc two two.mp4
seq_of chg $(seq 0 9) 11 C $(seq 13 29);           enc chg chg.mp4
enc e rate.mp4 30
seq_of dbl $(for i in $all; do echo "$i $i"; done); enc dbl dbl.mp4
enc e lossy.mp4 15 -crf 28
enc drop lossydrop.mp4 15 -crf 28

# cmpv NAME: runs compare EXPECTED e.mp4 against NAME.mp4; message in $msg, exit in $rc
cmpv() { "$PD" compare "$T/e.mp4" "$T/$1.mp4" --json >"$T/$1.json" 2>"$T/$1.txt"; rc=$?
         msg=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["pairs"][0]["message"])' "$T/$1.json"); }
# has NAME WANT...: each WANT is in the message, exit 1
has() { local name=$1 w; shift; cmpv "$name"; local r=0; [ $rc = 1 ] || r=1
        for w in "$@"; do case $msg in *"$w"*) ;; *) r=1;; esac; done
        ok $r "$name: exit $rc, '$msg'"; }

cmpv e; [ $rc = 0 ]; ok $? "the same video passes (exit $rc)"
has drop "frame count differs: expected 30, actual 29: ACTUAL drops frame 10; frames 10… match EXPECTED's 11… exactly" \
         "the 29 aligned frames pass"
has dup "ACTUAL duplicates frame 10 (its frame 11 repeats it); frames 12… match EXPECTED's 11… exactly" \
        "the 30 aligned frames pass"
has ins "ACTUAL inserts 1 frame before frame 10 (its frame 10); frames 11… match EXPECTED's 10… exactly" \
        "the 30 aligned frames pass"
has late "ACTUAL starts 3 frames late: it lacks EXPECTED's frames 0…2; frames 0… match EXPECTED's 3… exactly" \
         "the 27 aligned frames pass"
has early "ACTUAL starts 2 frames early: its frames 0…1 come before EXPECTED's first; frames 2… match EXPECTED's 0… exactly" \
          "the 30 aligned frames pass"
has cut "ACTUAL lacks EXPECTED's last 3 frames (frames 27…29)" "the 27 aligned frames pass"
has two "frames out of step: ACTUAL drops frame 5; frames 5… match EXPECTED's 6… exactly" \
        "ACTUAL duplicates frame 19 (its frame 19 repeats it); frames 20… match EXPECTED's 20… exactly" \
        "the 29 aligned frames pass"
has chg "ACTUAL drops frame 10; frames 10… pair with EXPECTED's 11… (18 of 19 identical)" \
        "1 of 29 aligned frames differ; worst frame 12" "first frame 12 (ACTUAL's 11): RMS"
python3 - "$T/chg.json" <<'EOF'
import json, sys
p = json.load(open(sys.argv[1]))["pairs"][0]
v = p["video"]; al = v["alignment"]
ff = v["failed_frames"]
good = (al["events"] == [{"kind": "drop", "expected": 10, "actual": 10, "count": 1}]
        and [(f["index"], f["index_actual"]) for f in ff] == [(12, 11)]
        and v["frames_compared"] == 29 and "drops frame 10" in al["sentence"])
print("#", json.dumps(al), json.dumps([(f["index"], f["index_actual"]) for f in ff]))
sys.exit(0 if good else 1)
EOF
ok $? "JSON: the alignment's events, and the failing frame by both indices"
has rate "frame rate differs: expected 15/1 (15 fps), actual 30/1 (30 fps)"
case $msg in *";"*) r=1;; *) r=0;; esac; ok $r "another rate: that one verdict, nothing else"
has dbl "length differs: expected 30 frames (2 s), actual 60 frames (4 s)"
case $msg in *";"*|*"frame 1"*) r=1;; *) r=0;; esac; ok $r "a doubled length: that one verdict, nothing else"
has lossydrop "ACTUAL drops frame 10; frames 10… pair with EXPECTED's 11…"
cmpv lossy; case $msg in *"out of step"*|*drops*|*inserts*|*duplicates*) r=1;; *) r=0;; esac
ok $r "a lossy copy in step is not realigned: '$msg'"
"$PD" compare "$T/e.mp4" "$T/lossydrop.mp4" --tolerance 8 >/dev/null 2>&1; rc=$?
[ $rc = 1 ]; ok $? "a lossy drop within the RMS tolerance still fails: the drop is a difference (exit $rc)"
# Every aligned pair has its SSIM and PSNR (the first pass's dropped): ffmpeg's
# ssim and psnr filters on EXPECTED without frame 10 against the lossy drop.
cmpv lossydrop
for f in ssim psnr; do
  ffmpeg -v error -i "$T/e.mp4" -i "$T/lossydrop.mp4" -lavfi \
    "[0:v]select='not(eq(n\,10))',setpts=N/FRAME_RATE/TB[e];[e][1:v]$f,metadata=print:file=$T/ff$f.txt" \
    -f null - 2>"$T/ff$f.err"
done
cat "$T/ffssim.txt" "$T/ffpsnr.txt" >"$T/ffq.txt"
python3 - "$T/lossydrop.json" "$T/ffq.txt" <<'EOF'
import json, re, sys
v = json.load(open(sys.argv[1]))["pairs"][0]["video"]
txt = open(sys.argv[2]).read()
fs = [float(x) for x in re.findall(r"lavfi\.ssim\.Y=(\S+)", txt)]
fp = [float(x) for x in re.findall(r"lavfi\.psnr\.psnr_avg=(\S+)", txt)]
qs, qp = v["frames_ssim"], v["frames_psnr"]
low = qs.index(min(qs))
good = (len(fs) == 29 and len(fp) == 29 and len(qs) == 29 and len(qp) == 29
        and v["frames_compared"] == 29
        and all(abs(a - b) <= 1e-4 for a, b in zip(qs, fs))
        and all(a is not None and abs(a - b) <= 1e-3 for a, b in zip(qp, fp))
        and v["ssim_min"] == qs[low] and v["ssim_min_frame"] == low + (low >= 10))
print("# ours", [round(x, 4) for x in qs[8:13]], "ffmpeg", [round(x, 4) for x in fs[8:13]],
      "psnr", [round(x, 3) for x in qp[8:13]], [round(x, 3) for x in fp[8:13]],
      "min", v["ssim_min"], "at", v["ssim_min_frame"])
sys.exit(0 if good else 1)
EOF
ok $? "the aligned pairs' SSIM and PSNR are ffmpeg's on the aligned frames (29 each; the lowest named by EXPECTED's index)"
# The report shows the aligned frames under EXPECTED's index.
"$PD" compare "$T/e.mp4" "$T/chg.mp4" --report "$T/rep" >/dev/null 2>&1
grep -q "drops frame 10" "$T/rep/index.html" && ls "$T/rep/img" | grep -q -- '-f00012-diff.png'
ok $? "the HTML report says the edit and shows frame 12"
finish
