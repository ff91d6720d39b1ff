#!/usr/bin/env bash
# Overrides override (issue 23, class 4): a value at a later layer (file
# over the embedded default, --set over the file) replaces the same link's
# other form (theta<i> for x<i>/y<i>, omega<i> for xd<i>/yd<i>); both forms
# in one layer stay an error.  Checked on the first trajectory row.  TAP.
. "$(dirname "$0")/../lib/test-lib.sh"

# col NAME FILE: the value of column NAME in the first data row of a CSV
col() { awk -F, -v n="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i } NR == 2 { print $c }' "$2"; }
near() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; exit !(d < 1e-9 && d > -1e-9) }'; }

"$PD" run $Q --set solver.tf=0.1 --set initial.theta1=90 --set initial.theta2=180 -o "$T/a" 2>"$T/err"; rc=$?
[ $rc = 0 ] && near "$(col theta1 "$T/a/trajectory.csv")" 90 && near "$(col theta2 "$T/a/trajectory.csv")" 180 &&
  near "$(col omega1 "$T/a/trajectory.csv")" 0 && near "$(col omega2 "$T/a/trajectory.csv")" 0
ok $? "--set theta1=90 --set theta2=180 on the embedded default (x/y): starts there, at rest ($(head -c 120 "$T/err"))"

printf '[initial]\ntheta1 = 30\ntheta2 = 60\n' > "$T/f.ini"
"$PD" run "$T/f.ini" $Q --set solver.tf=0.1 -o "$T/b"; rc=$?
[ $rc = 0 ] && near "$(col theta1 "$T/b/trajectory.csv")" 30 && near "$(col theta2 "$T/b/trajectory.csv")" 60
ok $? "a file's theta over the embedded default's x/y"

# --set x/y over a file's theta: the coordinates win (link lengths 2 and 1 in the default)
"$PD" run "$T/f.ini" $Q --set solver.tf=0.1 --set initial.x1=2 --set initial.y1=0 -o "$T/c" 2>"$T/err"; rc=$?
[ $rc = 0 ] && near "$(col theta1 "$T/c/trajectory.csv")" 90 && near "$(col theta2 "$T/c/trajectory.csv")" 60
ok $? "--set x1/y1 over the file's theta1 ($(head -c 120 "$T/err"))"

printf '[initial]\ntheta1 = 10\nx1 = 0.5\n' > "$T/both.ini"
"$PD" run "$T/both.ini" $Q -o "$T/d" 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'cannot be combined with theta1' "$T/err" && [ ! -e "$T/d" ]
ok $? "both forms in one file: exit 2, nothing written"
"$PD" run $Q --set initial.theta1=10 --set initial.x1=1 -o "$T/e" 2>"$T/err"; rc=$?
[ $rc = 2 ] && grep -q 'cannot be combined' "$T/err" && [ ! -e "$T/e" ]
ok $? "both forms in --set: exit 2"

# omega over the default's xd/yd
"$PD" run $Q --set solver.tf=0.1 --set initial.theta1=0 --set initial.omega1=45 -o "$T/g"; rc=$?
[ $rc = 0 ] && near "$(col omega1 "$T/g/trajectory.csv")" 45; ok $? "--set theta1 and omega1 over the default's x/y, xd/yd"
finish
