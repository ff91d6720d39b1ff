# test-lib.sh — what every shell test shares; sourced first thing:
#     . "$(dirname "$0")/../lib/test-lib.sh"
# TAP (meson's protocol: 'tap'): ok STATUS DESC counts a test point (status 0
# passes), check DESC CMD... runs CMD quietly and counts its exit status,
# skip DESC WHY counts a skipped point, skip_all WHY skips the whole script
# ("1..0 # SKIP WHY", exit 0).  finish prints the plan "1..N" after the last
# point and exits 0 only if every point passed; a script that knows its count
# up front says plan N first instead, and finish then prints no second plan.
# The environment (tests/meson.build): PD, the pendulum binary
# (PD_PENDULUM), and SRC, the source root (PD_SOURCE_ROOT).  T is a fresh
# temporary directory, removed on exit (made writable first, so a test may
# leave read-only files in it); at_exit CMD runs CMD before that (stop a
# process, unmount).  TEST_TMPROOT set before sourcing puts T under it
# instead of $TMPDIR or /tmp.  NOANIM and Q are the options of a run without
# frames, video and figures, Q also quiet.  no_temps DIR: no write
# temporary (.*.tmp.*) left in DIR.  sweep_ini writes a small sweep file.
set -u
PD=${PD_PENDULUM:?PD_PENDULUM not set}
SRC=${PD_SOURCE_ROOT:?PD_SOURCE_ROOT not set}
NOANIM="--no-frames --no-video --no-figures"
Q="-q $NOANIM"

n=0; failed=0; _tl_plan=
ok() { n=$((n+1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
check() { local d=$1; shift; "$@" >/dev/null 2>&1; ok $? "$d"; }
skip() { n=$((n+1)); echo "ok $n - $1 # SKIP $2"; }
skip_all() { echo "1..0 # SKIP $1"; exit 0; }
plan() { _tl_plan=$1; echo "1..$1"; }
finish() { [ -n "$_tl_plan" ] || echo "1..$n"; [ $failed = 0 ]; exit $?; }

# sweep_ini FILE TF [SWEEP-LINE]...: a sweep of two samples per run and PNG
# figures only, over the [sweep] lines given ("model.spring = 0, 1").
sweep_ini() {
  local f=$1 tf=$2; shift 2
  printf '[solver]\ntf = %s\nsamples = 2\n[output]\nformats = png\nframes = false\nvideo = false\n[sweep]\n' "$tf" > "$f"
  printf '%s\n' "$@" >> "$f"
}

no_temps() { [ -z "$(find "$1" -name '.*.tmp.*' 2>/dev/null)" ]; }

_tl_exit=()
at_exit() { _tl_exit+=("$1"); }
_tl_cleanup() {
  local c
  for c in "${_tl_exit[@]}"; do eval "$c"; done
  chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"
}
T=$(mktemp -d "${TEST_TMPROOT:-${TMPDIR:-/tmp}}/pd-$(basename "$0" .sh).XXXXXX") || { echo "Bail out! mktemp -d failed"; exit 1; }
trap _tl_cleanup EXIT
