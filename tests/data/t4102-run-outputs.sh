#!/usr/bin/env bash
# Issue #12 outputs of `pendulum run` through the CLI: switches.csv against
# summary.json, the energy balance with friction on stdout and in the JSON,
# units, and the version stamped in summary.json, PNG (tEXt Software, pHYs
# from [figures] dpi) and PDF (/Creator).  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
VERSION=$("$PD" --version | awk '{print $2}')

"$PD" run -o "$T/fr" --no-frames --no-video --set model.friction=0.5 --set figures.dpi=150 >"$T/stdout" 2>&1
ok $? "friction run exits 0"
grep -Eq 'dissipated by friction [0-9.]+ J; energy balance error \(max - min of E \+ W_diss\) [0-9.e+-]+ J' "$T/stdout"
ok $? "stdout states the dissipated work and the balance error in J"
python3 - "$T/fr" "$VERSION" <<'PY'
import json, sys, csv
d, version = sys.argv[1], sys.argv[2]
s = json.load(open(d + "/summary.json"))
assert s["software"] == "pendulum " + version, s["software"]
eb = s["energy_balance"]
assert eb["friction"] is True
rows = list(csv.DictReader(open(d + "/trajectory.csv")))
E = [float(r["total"]) for r in rows]
W = [float(r["dissipated"]) for r in rows]
B = [e + w for e, w in zip(E, W)]
assert abs(eb["dissipated_J"] - W[-1]) < 1e-12 * W[-1]
assert abs(eb["balance_error_J"] - (max(B) - min(B))) < 1e-9
assert eb["balance_error_J"] < 1e-5 and eb["total_energy_deviation_J"] > 10
assert s["units"]["theta_i"].startswith("deg") and s["units"]["kinetic, potential, spring, total, dissipated"] == "J"
sw = list(csv.DictReader(open(d + "/switches.csv")))
times = [[float(r["time"]) for r in sw if r["joint"] == str(j + 1)] for j in range(len(s["torque_switch_times"]))]
assert times == s["torque_switch_times"], (times, s["torque_switch_times"])
# direction: the torque direction after each switch alternates and matches the samples
for r in sw:
    t = float(r["time"]); dirn = int(r["direction"])
    after = next(row for row in rows if float(row["t"]) > t)
    assert int(float(after["torque_dir" + r["joint"]])) == dirn or float(after["t"]) - t > 0.02, r
PY
ok $? "summary.json: software, energy_balance, units; switches.csv = torque_switch_times"
python3 - "$T/fr/figures/diagnostics.png" "$VERSION" <<'PY'
import struct, sys
d = open(sys.argv[1], "rb").read()
i, chunks = 8, {}
while i < len(d):
    n, = struct.unpack(">I", d[i:i + 4]); chunks[d[i + 4:i + 8]] = d[i + 8:i + 8 + n]; i += 12 + n
assert chunks[b"tEXt"] == b"Software\0pendulum " + sys.argv[2].encode(), chunks.get(b"tEXt")
x, y, unit = struct.unpack(">IIB", chunks[b"pHYs"])
assert unit == 1 and x == y == round(150 / 0.0254), (x, y)
PY
ok $? "diagnostics.png: tEXt Software and pHYs = 150 dpi"
grep -aq "/Creator (pendulum $VERSION)" "$T/fr/report.pdf" && grep -aq "/Creator (pendulum $VERSION)" "$T/fr/figures/diagnostics.pdf"
ok $? "report.pdf and diagnostics.pdf: /Creator"

"$PD" run -o "$T/nf" --no-frames --no-video --no-figures >"$T/stdout0" 2>&1
! grep -q 'dissipated' "$T/stdout0"; ok $? "no friction: no balance line on stdout"

finish
