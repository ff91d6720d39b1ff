#!/usr/bin/env bash
# Bad values of the issue 19 keys: a clear message naming the key and the
# value, exit 2, nothing written (the output directory is not even made).
# TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
: >"$T/empty.ini"

refuse() {  # description, expected words, run arguments...
    local what=$1 words=$2 rc=0
    shift 2
    "$PD" run -o "$T/out" ${ANIM:---no-frames --no-video} "$@" >"$T/log" 2>&1 || rc=$?
    [ "$rc" = 2 ] && grep -q -- "$words" "$T/log" && [ ! -e "$T/out" ]
    local r=$?
    [ $r = 0 ] || { echo "# rc=$rc"; sed 's/^/# /' "$T/log"; }
    ok $r "$what: exit 2, '$words', nothing written"
}

refuse "unknown analysis figure" "analysis = 'phase,lyapunov-ish': unknown analysis figure 'lyapunov-ish'" \
    --set figures.analysis=phase,lyapunov-ish
refuse "empty entry in the list" "unknown analysis figure ''" --set figures.analysis=phase,
refuse "surface on a missing link" "link 3 does not exist" --set analysis.section=theta3=0
refuse "surface without =" "the first entry is the surface" --set 'analysis.section=theta1>0'
refuse "unknown variable" "expected theta<i> or omega<i>" --set 'analysis.section=phi1=0'
refuse "condition with =" "conditions take > or <" --set 'analysis.section=theta1=0,omega1=0'
refuse "bad number" "section = 'theta1=zero'" --set 'analysis.section=theta1=zero'
refuse "links lowered below the surface's link" "link 2 does not exist" \
    --set analysis.section=theta2=0 --set model.links=1
# Found after the integration, still before any file is written.
refuse "a surface the run never crosses" "never crosses the surface" "$T/empty.ini" \
    --set figures.analysis=poincare --set initial.theta1=5 --set initial.theta2=0 --set analysis.section=theta1=90
refuse "conditions that turn every crossing down" "the conditions turn every crossing down" \
    --set figures.analysis=poincare --set solver.tf=5 --set 'analysis.section=theta1=0,omega1>1e6'
refuse "an ensemble of no chains" "ensemble = '0': must be between 1" --set animation.ensemble=0
refuse "an ensemble beyond the limit" "ensemble = '1001'" --set animation.ensemble=1001
refuse "a negative spread" "ensemble_spread = '-0.001': must not be negative" --set animation.ensemble=4 \
    --set animation.ensemble_spread=-0.001
refuse "a spread list naming a missing link" "link 3 does not exist" --set animation.ensemble=4 \
    --set animation.ensemble_spread=theta1:1e-3,omega3:0.1
refuse "a spread list entry without a value" "expected theta<i>:VALUE or omega<i>:VALUE" --set animation.ensemble=4 \
    --set animation.ensemble_spread=theta1:1e-3,omega2
refuse "a spread that is neither" "expected a number (rad on theta1) or a list" --set animation.ensemble=4 \
    --set animation.ensemble_spread=wide
ANIM=--no-figures refuse "too many chain frames (with frames or video)" "chain frames" --set animation.ensemble=1000 --set solver.tf=1000 --set animation.fps=30
# Without poincare the section is not looked for: no refusal.
"$PD" run -q -o "$T/ok" --no-frames --no-video --no-figures --set solver.tf=1 "$T/empty.ini" \
    --set initial.theta1=5 --set analysis.section=theta1=90
ok $? "an uncrossed surface is no error when poincare is not asked for"
"$PD" scenario --keys >"$T/keys"
grep -q '^figures.analysis' "$T/keys" && grep -q '^analysis.section  *theta1=0,omega1>0' "$T/keys" \
    && grep -q '^animation.ensemble  *1 ' "$T/keys" && grep -q '^animation.ensemble_spread  *1e-3 ' "$T/keys"
ok $? "pendulum scenario --keys lists figures.analysis, analysis.section, animation.ensemble and ensemble_spread"
finish
