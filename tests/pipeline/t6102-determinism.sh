#!/usr/bin/env bash
# Same input, same output: three runs of the default scenario give
# byte-identical CSV, JSON (but for the "timings_s" key), PNG/SVG/PDF figures,
# report.pdf and PNG frames, and identical decoded video frames.
. "$(dirname "$0")/../lib/test-lib.sh"

# Each run in its own directory with the same relative output path, so the
# resolved scenario in summary.json is the same too.
for r in 1 2 3; do
  mkdir -p "$T/w$r"
  (cd "$T/w$r" && "$PD" run -o out -q); ok $? "run $r exits 0"
  mv "$T/w$r/out" "$T/r$r"
done
strip_timings() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); s.pop('timings_s'); print(json.dumps(s, sort_keys=True))" "$1"; }
for r in 2 3; do
  cmp -s "$T/r1/trajectory.csv" "$T/r$r/trajectory.csv"; ok $? "trajectory.csv identical (1 vs $r)"
  [ "$(strip_timings "$T/r1/summary.json")" = "$(strip_timings "$T/r$r/summary.json")" ]
  ok $? "summary.json identical but for timings_s (1 vs $r)"
  good=0
  for f in figures/diagnostics.png figures/diagnostics.svg figures/diagnostics.pdf \
           figures/torque_direction.png figures/torque_direction.svg figures/torque_direction.pdf report.pdf; do
    [ -s "$T/r1/$f" ] && cmp -s "$T/r1/$f" "$T/r$r/$f" || { good=1; echo "# differs or missing: $f"; }
  done
  ok $good "figures and report.pdf byte-identical (1 vs $r)"
  nf=$(ls "$T/r1/frames" | wc -l)
  diff -r -q "$T/r1/frames" "$T/r$r/frames" >/dev/null && [ "$nf" = 151 ]
  ok $? "151 PNG frames byte-identical (1 vs $r)"
  ffmpeg -v error -i "$T/r1/animation.mp4" -f framemd5 - 2>/dev/null | grep -v '^#' > "$T/m1"
  ffmpeg -v error -i "$T/r$r/animation.mp4" -f framemd5 - 2>/dev/null | grep -v '^#' > "$T/m$r"
  [ "$(wc -l < "$T/m1")" = 151 ] && cmp -s "$T/m1" "$T/m$r"
  ok $? "decoded video frames identical (1 vs $r)"
done
finish
