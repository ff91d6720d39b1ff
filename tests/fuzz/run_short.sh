#!/bin/sh
# Builds the fuzzers with clang and runs each briefly from a copy of its seed
# corpus: the scenario reader, the PNG loader, the video reader, the
# environment fingerprint reader, the data readers (CSV, NPZ, JSON) and
# what a sweep reads back (definition, journal rows, shard metadata),
# SECONDS each — the first argument, else FUZZ_SECONDS, else 20 (CI passes
# 20: two minutes of fuzzing in all).  Non-zero exit if any finds anything.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD_FUZZ:-$root/build-fuzz}
secs=${1:-${FUZZ_SECONDS:-20}}
if [ ! -f "$build/build.ninja" ]; then
    CC=clang meson setup "$build" "$root" -Dfuzz=true
fi
ninja -C "$build" tests/fuzz/fuzz_scenario tests/fuzz/fuzz_png tests/fuzz/fuzz_video tests/fuzz/fuzz_env \
    tests/fuzz/fuzz_data tests/fuzz/fuzz_sweep
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
run() {  # name corpus max_len [extra args]
    name=$1 corpus=$2 maxlen=$3
    shift 3
    mkdir -p "$work/$name"
    cp "$root/tests/fuzz/$corpus"/* "$work/$name"/
    nice -n 19 "$build/tests/fuzz/$name" -max_total_time="$secs" -max_len="$maxlen" \
        -rss_limit_mb=1024 -malloc_limit_mb=512 -timeout=30 \
        -artifact_prefix="$build/$name-" -print_final_stats=1 "$@" "$work/$name"
}
run fuzz_scenario corpus 4096 -dict="$root/tests/fuzz/ini.dict"
run fuzz_png corpus_png 65536
run fuzz_video corpus_video 65536
run fuzz_env corpus_env 65536
run fuzz_sweep corpus_sweep 8192
run fuzz_data corpus_data 65536
