#!/usr/bin/env bash
# Hostile CSV, NPZ and JSON (issue 21): huge, truncated, deeply nested,
# wrong types, mismatched headers, non-numeric cells.  Each is refused with
# exit 2 and a message naming the file and what is wrong (or, for data that
# reads but differs, exit 1 naming the column), within a time bound, never a
# crash or an unbounded allocation.
. "$(dirname "$0")/../lib/test-lib.sh"
PY=python3; "$PY" -c 'import numpy' 2>/dev/null || PY=/usr/bin/python3
if ! "$PY" -c 'import numpy' 2>/dev/null; then
  [ "${CI:-}" = true ] && { echo "not ok 1 - python3-numpy missing (CI=true)"; echo "1..1"; exit 1; }
  skip_all "python3-numpy missing"
fi
cd "$T" || exit 1
printf 't,x\n0,1\n1,2\n' > good.csv
printf '{"a": 1}\n' > good.json
"$PY" -c "import numpy as np; np.savez('good.npz', t=np.arange(3.0))"
# expect CODE FILE WORDS GOOD: compare GOOD against FILE, exit CODE, the words in the output
expect() {
  local code=$1 file=$2 words=$3 good=$4 desc=$5
  timeout 60 "$PD" compare "$good" "$file" > out 2>&1; local rc=$?
  if [ "$rc" = "$code" ] && grep -qF -- "$words" out; then ok 0 "$desc (exit $rc): $(grep -F -- "$words" out | head -1 | cut -c1-150)"
  else ok 1 "$desc: exit $rc, want $code and '$words'; got: $(head -3 out)"; fi
}
truncate -s 80M huge.csv
expect 2 huge.csv "huge.csv: 83886080 bytes, more than the 67108864 a data file may have" good.csv "a file over 64 MiB is refused before it is read"
"$PY" -c "
import sys
with open('cells.csv', 'w') as f:
    f.write(','.join('c%d' % i for i in range(64)) + '\n')
    row = ','.join(['1'] * 64) + '\n'
    f.write(row * 70000)
"
expect 2 cells.csv "more than 4194304 values: too big to compare" good.csv "more than 2^22 cells is refused"
"$PY" -c "
with open('wide.csv', 'w') as f: f.write(','.join('c%d' % i for i in range(70000)) + '\n')"
expect 2 wide.csv "more than 65536 columns" good.csv "more than 65536 columns is refused"
printf 't,x\n0,"1\n1,2\n' > quote.csv
expect 2 quote.csv 'quote.csv:2: a quoted field is not closed (truncated file?)' good.csv "a truncated quoted field"
printf 't,x\n0,1,5\n' > fields.csv
expect 2 fields.csv "fields.csv:2: more fields than the header's 2" good.csv "a row with more fields than the header"
printf 't,x\n0\n' > fewer.csv
expect 2 fewer.csv "fewer.csv:2: 1 field, the header has 2" good.csv "a row with fewer fields than the header"
printf 't,x\n0,1\x00\n' > nul.csv
expect 2 nul.csv "nul.csv:2: a NUL byte: not a text file" good.csv "binary data in a CSV"
printf 't,t\n0,1\n' > dup.csv
expect 2 dup.csv "dup.csv:1: column 't' appears twice in the header" good.csv "a duplicate column"
: > empty.csv
expect 2 empty.csv "empty.csv: empty: a CSV file needs a header line" good.csv "an empty CSV"
printf 't,y\n0,1\n1,2\n' > hdr.csv
expect 1 hdr.csv "1 column only in EXPECTED: x; 1 column only in ACTUAL: y" good.csv "mismatched headers: a verdict naming the columns"
printf 't,x\n0,1\n1,abc\n' > text.csv
expect 1 text.csv 'x: agrees to exact until t = 1 (row 2): expected 2, actual "abc"' good.csv "a non-numeric cell where a number was"
printf '{"a": 1' > trunc.json
expect 2 trunc.json "trunc.json: JSON ends early" good.json "truncated JSON"
"$PY" -c "open('deep.json','w').write('[' * 100000 + ']' * 100000)"
expect 2 deep.json "(nested deeper than 64)" good.json "100000 levels of nesting"
printf '{"a": "1"}\n' > type.json
expect 1 type.json 'a: expected 1, actual "1"' good.json "a string where a number was"
printf '{"a": 1} trailing' > trail.json
expect 2 trail.json "text after the JSON document" good.json "text after the document"
"$PY" -c "
import numpy as np
np.savez('str.npz', t=np.array(['a', 'b', 'c']))
np.savez_compressed('bomb.npz', t=np.zeros(9 * 1024 * 1024))
np.savez('obj.npz', t=np.arange(3.0).reshape(1, 1, 3))
data = open('good.npz', 'rb').read()
open('cut.npz', 'wb').write(data[:len(data) // 2])
# a header claiming 10^12 elements in a small member
import zipfile, io
h = b\"{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000000,), }\"
h = h + b' ' * (118 - len(h)) + b'\n'
with zipfile.ZipFile('claim.npz', 'w') as z: z.writestr('t.npy', b'\x93NUMPY\x01\x00' + bytes([len(h), 0]) + h + b'\0' * 64)
"
expect 2 str.npz "array t has dtype '<U1': only numbers" good.npz "an NPZ array of strings"
expect 2 bomb.npz "array t inflates to 75497600 bytes: too big to compare" good.npz "a deflated member over 64 MiB (a small file) is refused before inflating"
expect 2 obj.npz "only 0-, 1- and 2-D arrays" good.npz "a 3-D array"
expect 2 cut.npz "not a readable NPZ file" good.npz "a truncated NPZ"
expect 2 claim.npz "1000000000000 elements: too big to compare" good.npz "an NPZ header claiming 10^12 elements"
printf 'PK\x03\x04garbage' > junk.npz
expect 2 junk.npz "junk.npz: not a readable NPZ file: no zip directory" good.npz "garbage after a zip signature"
finish
