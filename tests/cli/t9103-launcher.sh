#!/usr/bin/env bash
# The light `pendulum` launcher: its ELF needs only libc, libm, libpng,
# json-c, nettle, zlib (and libdl/libpthread on older glibc); --version and a
# PNG compare do not load pendulum-full.so, a video compare and `run` do.
# (Timing is bench_start's job, not a test's.)
set -u
PD=${PD_PENDULUM:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "1..5"
needed=$(readelf -d "$PD" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p' | tr '\n' ' ')
bad=""
for lib in $needed; do
  case $lib in
    libc.so.*|libm.so.*|libpng16.so.*|libjson-c.so.*|libnettle.so.*|libz.so.*|libdl.so.*|libpthread.so.*) ;;
    libasan.so.*|libubsan.so.*) ;;  # sanitizer runtimes of an -Db_sanitize build
    *) bad="$bad $lib" ;;
  esac
done
if [ -z "$bad" ] && [ -n "$needed" ]; then echo "ok 1 - launcher needs only: $needed"; else echo "not ok 1 - launcher also needs:$bad"; fi
loads() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -c 'file=.*pendulum-full.so' ; }
n=$(loads "$PD" --version)
if [ "$n" -eq 0 ]; then echo "ok 2 - --version does not load the module"; else echo "not ok 2 - --version loads the module"; fi
"$PD" run -o "$T/out" -q --no-video --no-figures --set solver.tf=0.2 > /dev/null 2>&1
f=$(ls "$T/out/frames" | head -n 1)
n=$(loads "$PD" compare "$T/out/frames/$f" "$T/out/frames/$f")
if [ -n "$f" ] && [ "$n" -eq 0 ]; then echo "ok 3 - a PNG compare does not load the module"; else echo "not ok 3 - PNG compare: module loaded $n times (frame '$f')"; fi
ffmpeg -loglevel error -y -f lavfi -i testsrc2=s=32x24:d=0.2:r=10 -c:v ffv1 "$T/v.mkv" 2>/dev/null
n=$(loads "$PD" compare "$T/v.mkv" "$T/v.mkv")
"$PD" compare "$T/v.mkv" "$T/v.mkv" > /dev/null 2>&1
code=$?
if [ -f "$T/v.mkv" ] && [ "$n" -ge 1 ] && [ $code -eq 0 ]; then echo "ok 4 - a video compare loads the module and passes"; else echo "not ok 4 - video compare: loaded $n, exit $code"; fi
n=$(loads "$PD" run --help)
if [ "$n" -ge 1 ]; then echo "ok 5 - run loads the module"; else echo "not ok 5 - run did not load the module"; fi
