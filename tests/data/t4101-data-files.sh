#!/usr/bin/env bash
# [output] data = csv | npz | both: trajectory.npz opens with numpy.load, one
# float64 array per CSV column, equal to the CSV's values to the bit, the
# zip's CRCs check out (zipfile.testzip); data = npz writes no CSV; a bad
# value is exit 2.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"

"$PD" run $Q -o "$T/both" --set output.data=both --set solver.samples=1001 --set model.links=3 --set model.friction=0.2
ok $? "data = both: run exits 0"
# numpy from Debian's python3-numpy: the first python3 that has it.
NP=""
for py in python3 /usr/bin/python3; do
  if command -v "$py" >/dev/null && "$py" -c 'import numpy' 2>/dev/null; then NP=$py; break; fi
done
if [ -z "$NP" ]; then
  skip "numpy.load check" "no python3 with numpy (apt-get install python3-numpy)"
else
"$NP" - "$T/both" <<'PY'
import csv, sys, zipfile
import numpy as np
d = sys.argv[1]
z = np.load(d + "/trajectory.npz")
rows = list(csv.reader(open(d + "/trajectory.csv")))
head, body = rows[0], rows[1:]
assert sorted(z.files) == sorted(head), (z.files, head)
for i, name in enumerate(head):
    a = z[name]
    assert a.dtype == np.float64 and a.shape == (1001,), (name, a.dtype, a.shape)
    b = np.array([float(r[i]) for r in body])
    assert np.array_equal(a, b, equal_nan=True), name
assert zipfile.ZipFile(d + "/trajectory.npz").testzip() is None
assert abs(z["total"][-1] + z["dissipated"][-1] - z["total"][0]) < 1e-5
PY
ok $? "trajectory.npz: numpy.load gives every CSV column, float64, bit-identical; CRCs good"
fi
"$PD" run $Q -o "$T/npz" --set output.data=npz
[ $? = 0 ] && [ -s "$T/npz/trajectory.npz" ] && [ ! -e "$T/npz/trajectory.csv" ] && [ -s "$T/npz/switches.csv" ]
ok $? "data = npz: trajectory.npz and switches.csv, no CSV"
"$PD" run $Q -o "$T/npz2" --set output.data=npz && cmp -s "$T/npz/trajectory.npz" "$T/npz2/trajectory.npz"
ok $? "trajectory.npz byte-identical run to run"
"$PD" run $Q -o "$T/bad" --set output.data=hdf5 2>"$T/msg"; rc=$?
[ $rc = 2 ] && grep -q "output.data" "$T/msg" && grep -q "csv, npz, both" "$T/msg" && [ ! -e "$T/bad" ]
ok $? "data = hdf5: exit 2 naming the key and the choices ($(head -1 "$T/msg"))"
finish
