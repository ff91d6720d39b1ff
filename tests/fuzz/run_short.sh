#!/bin/sh
# Builds the scenario fuzzer with clang and runs it briefly (default 30 s)
# from a copy of the seed corpus.  Non-zero exit if it finds anything.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD_FUZZ:-$root/build-fuzz}
secs=${FUZZ_SECONDS:-30}
if [ ! -f "$build/build.ninja" ]; then
    CC=clang meson setup "$build" "$root" -Dfuzz=true
fi
ninja -C "$build" tests/fuzz/fuzz_scenario
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
cp "$root"/tests/fuzz/corpus/* "$work"/
nice -n 19 "$build/tests/fuzz/fuzz_scenario" -max_total_time="$secs" -max_len=4096 \
    -dict="$root/tests/fuzz/ini.dict" -artifact_prefix="$build/" -print_final_stats=1 "$work"
