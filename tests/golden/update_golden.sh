#!/usr/bin/env bash
# Rewrites the default run's goldens from the current build:
#     meson compile -C build update-golden
# usage: update_golden.sh PENDULUM GOLDEN_DIR
# `pendulum compare --update` copies every golden that fails its tolerance
# (GOLDEN_DIR/tolerances) and prints what changed; new files are not goldens,
# so the run's other frames are left out (no --strict, and only goldens that
# exist are replaced).
set -u
pd=$1 golden=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pd" run -o "$tmp/out" -q --no-video || exit 1
# Only the files the golden directory holds: a subset of the run's outputs.
mkdir -p "$tmp/subset"
# (figures and frames, and the run's numbers: trajectory.csv, summary.json)
(cd "$golden" && find . \( -name '*.png' -o -name '*.csv' -o -name '*.json' \) ! -name environment.json) | while read -r f; do
  mkdir -p "$tmp/subset/$(dirname "$f")"
  cp "$tmp/out/$f" "$tmp/subset/$f"
done
# The run's stack, stored beside the goldens as environment.json (issue 21).
cp "$tmp/out/summary.json" "$tmp/subset/summary.json"
"$pd" compare "$golden" "$tmp/subset" --update
code=$?
[ $code -le 1 ]
