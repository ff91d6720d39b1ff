#!/usr/bin/env bash
# Rewrites the default run's goldens from the current build:
#     meson compile -C build update-golden
# usage: update_golden.sh PENDULUM GOLDEN_DIR
# Each golden's tolerance stays in GOLDEN_DIR/tolerances.
set -eu
pd=$1 golden=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pd" run -o "$tmp/out" -q --no-video
for f in figures/diagnostics.png figures/torque_direction.png figures/path.png \
         frames/frame_0000.png frames/frame_0075.png frames/frame_0150.png; do
  mkdir -p "$golden/$(dirname "$f")"
  cp "$tmp/out/$f" "$golden/$f"
  echo "updated $golden/$f"
done
