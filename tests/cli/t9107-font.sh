#!/usr/bin/env bash
# One command context: PENDULUM_FONT_FILE and the fallback hold for every
# command that draws — run, plot, study and sweep.  Another font file gives
# other pixels; an unloadable one draws with fontconfig's DejaVu Sans and
# says so.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

mono=$(dirname "$(grep -m1 -o "'[^']*DejaVuSans.ttf'" "$SRC/meson_options.txt" | tr -d "'")")/DejaVuSansMono.ttf
[ -r "$mono" ] || skip_all "no $mono (fonts-dejavu-core)"

"$PD" run -q -o "$T/r" --no-frames --no-video --no-figures --set solver.tf=0.5 --set solver.samples=20
sweep_ini "$T/s.ini" 0.5 "model.spring = 0, 1, 2"

# draw CMD TAG: runs CMD's drawing with the environment as it is, into $T/TAG
draw() {
  local c=$1 d="$T/$2"
  case $c in
    run)   "$PD" run -q -o "$d" --no-frames --no-video --set solver.tf=0.5 --set output.formats=png ;;
    plot)  "$PD" plot "$T/r" -o "$d" -f png ;;
    study) "$PD" study formulations -q -o "$d" --set solver.tf=0.5 --set output.formats=png ;;
    sweep) "$PD" sweep "$T/s.ini" -q -j 1 -o "$d" ;;
  esac
}
png_of() {  # the first figure each command writes
  case $1 in
    run)   echo "$T/$2/figures/diagnostics.png" ;;
    plot)  echo "$T/$2/diagnostics.png" ;;
    study) echo "$T/$2/study/formulations.png" ;;
    sweep) ls "$T/$2"/figures/*.png | head -1 ;;
  esac
}
for c in run plot study sweep; do
  draw $c "${c}_default" >/dev/null 2>"$T/${c}_default.err"; rc1=$?
  PENDULUM_FONT_FILE="$mono" draw $c "${c}_mono" >/dev/null 2>"$T/${c}_mono.err"; rc2=$?
  a=$(png_of $c "${c}_default"); b=$(png_of $c "${c}_mono")
  [ $rc1 = 0 ] && [ $rc2 = 0 ] && [ -s "$a" ] && [ -s "$b" ] && ! cmp -s "$a" "$b"
  ok $? "$c: PENDULUM_FONT_FILE=DejaVuSansMono.ttf draws other pixels than the default (rc $rc1/$rc2)"
  PENDULUM_FONT_FILE="$T/no-such-font.ttf" draw $c "${c}_missing" >/dev/null 2>"$T/${c}_missing.err"; rc=$?
  [ $rc = 0 ] && grep -q "no-such-font.ttf: cannot load font file" "$T/${c}_missing.err" \
    && [ -s "$(png_of $c "${c}_missing")" ]
  ok $? "$c: an unloadable PENDULUM_FONT_FILE falls back with a warning (rc $rc: $(head -c 160 "$T/${c}_missing.err"))"
done

finish
