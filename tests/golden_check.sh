#!/usr/bin/env bash
# golden_check.sh — the rendered outputs against the committed goldens, as TAP.
#
# usage: golden_check.sh PENDULUM GOLDEN_DIR OUT_DIR [REPORT_DIR]
#
# For every PNG or video X under GOLDEN_DIR (recursively) it runs
#     PENDULUM compare GOLDEN_DIR/X OUT_DIR/X --tolerance T [--report REPORT_DIR/X]
# and prints one TAP line.  T is X's line in GOLDEN_DIR/tolerances
# ("relative/path.png 2.5", '#' starts a comment), else $GOLDEN_TOLERANCE,
# else 0 (exact).  $GOLDEN_ARGS adds options to every call (e.g.
# "--threshold 2").  A missing OUT_DIR/X fails its line.  No goldens at all
# is a TAP skip.  Exit status: 0 all pass, 1 otherwise (2: usage).
set -u

if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: golden_check.sh PENDULUM GOLDEN_DIR OUT_DIR [REPORT_DIR]" >&2
  exit 2
fi
pendulum=$1 golden=$2 out=$3 report=${4:-}

if [ ! -d "$golden" ]; then
  echo "1..0 # SKIP no golden directory $golden"
  exit 0
fi
mapfile -d '' files < <(cd "$golden" && find . -type f \( -iname '*.png' -o -iname '*.mp4' \
  -o -iname '*.mkv' -o -iname '*.webm' -o -iname '*.avi' -o -iname '*.mov' \) -print0 | sort -z)
if [ ${#files[@]} -eq 0 ]; then
  echo "1..0 # SKIP no goldens in $golden"
  exit 0
fi

tolerance_of() {  # $1 = relative path
  local t=""
  if [ -f "$golden/tolerances" ]; then
    t=$(awk -v f="$1" '{ sub(/#.*/, "") } $1 == f { print $2; exit }' "$golden/tolerances")
  fi
  echo "${t:-${GOLDEN_TOLERANCE:-0}}"
}

n=0 failed=0
echo "1..${#files[@]}"
for f in "${files[@]}"; do
  rel=${f#./}
  n=$((n + 1))
  tol=$(tolerance_of "$rel")
  args=(compare "$golden/$rel" "$out/$rel" --tolerance "$tol")
  if [ -n "$report" ]; then args+=(--report "$report/$rel"); fi
  # shellcheck disable=SC2206
  if [ -n "${GOLDEN_ARGS:-}" ]; then args+=(${GOLDEN_ARGS}); fi
  text=$("$pendulum" "${args[@]}" 2>&1)
  code=$?
  first=$(printf '%s\n' "$text" | head -n 1)
  if [ $code -eq 0 ]; then
    echo "ok $n - $rel (tolerance $tol): $first"
  else
    failed=$((failed + 1))
    echo "not ok $n - $rel (tolerance $tol, exit $code)"
    printf '%s\n' "$text" | sed 's/^/# /'
  fi
done
[ $failed -eq 0 ]
