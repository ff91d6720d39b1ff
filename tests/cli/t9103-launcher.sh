#!/usr/bin/env bash
# The light `pendulum` launcher: its ELF needs only libc, libm, libpng,
# json-c, nettle, zlib, libdeflate (png_fast's checksums; no dependencies of its
# own) (and libdl/libpthread on older glibc); --version and a
# PNG compare do not load pendulum-full.so, a video compare and `run` do.
# (Timing is bench_start's job, not a test's.)
. "$(dirname "$0")/../lib/test-lib.sh"
plan 5
needed=$(readelf -d "$PD" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p' | tr '\n' ' ')
bad=""
for lib in $needed; do
  case $lib in
    libc.so.*|libm.so.*|libpng16.so.*|libjson-c.so.*|libnettle.so.*|libz.so.*|libdeflate.so.*|libdl.so.*|libpthread.so.*) ;;
    libasan.so.*|libubsan.so.*) ;;  # sanitizer runtimes of an -Db_sanitize build
    *) bad="$bad $lib" ;;
  esac
done
if [ -z "$bad" ] && [ -n "$needed" ]; then ok 0 "launcher needs only: $needed"; else ok 1 "launcher also needs:$bad"; fi
loads() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -c 'file=.*pendulum-full.so' ; }
nl=$(loads "$PD" --version)
if [ "$nl" -eq 0 ]; then ok 0 "--version does not load the module"; else ok 1 "--version loads the module"; fi
"$PD" run -o "$T/out" -q --no-video --no-figures --set solver.tf=0.2 > /dev/null 2>&1
f=$(ls "$T/out/frames" | head -n 1)
nl=$(loads "$PD" compare "$T/out/frames/$f" "$T/out/frames/$f")
if [ -n "$f" ] && [ "$nl" -eq 0 ]; then ok 0 "a PNG compare does not load the module"; else ok 1 "PNG compare: module loaded $nl times (frame '$f')"; fi
ffmpeg -loglevel error -y -f lavfi -i testsrc2=s=32x24:d=0.2:r=10 -c:v ffv1 "$T/v.mkv" 2>/dev/null
nl=$(loads "$PD" compare "$T/v.mkv" "$T/v.mkv")
"$PD" compare "$T/v.mkv" "$T/v.mkv" > /dev/null 2>&1
code=$?
if [ -f "$T/v.mkv" ] && [ "$nl" -ge 1 ] && [ $code -eq 0 ]; then ok 0 "a video compare loads the module and passes"; else ok 1 "video compare: loaded $nl, exit $code"; fi
nl=$(loads "$PD" run --help)
if [ "$nl" -ge 1 ]; then ok 0 "run loads the module"; else ok 1 "run did not load the module"; fi
finish
