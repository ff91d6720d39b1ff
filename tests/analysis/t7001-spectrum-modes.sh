#!/usr/bin/env bash
# [figures] analysis = spectrum: the dominant frequencies in summary.json
# (analysis.frequencies_hz) of small oscillations are the chain's linearised
# normal modes.  The closed form, computed here with numpy and not by
# pendulum: at rest, in the absolute link angles theta, the mass matrix
#   M_jk = l_j l_k sum_{i >= max(j,k)} m_i + delta_jk m_j l_j^2 / 3
# (mass m_i at the end of link i, inertia m_i l_i^2/3 about it) and the
# stiffness K_jj = g l_j sum_{i >= j} m_i plus the springs' k (theta_{j+1} -
# theta_j)^2 / 2; the frequencies are sqrt(eig(M^-1 K)) / 2 pi.  Cases: N = 2
# and N = 3, unequal masses and lengths, with and without the spring; the
# start excites every mode equally (a sum of the mode shapes, 1 degree
# each), so each is a peak.  TAP output.
. "$(dirname "$0")/../lib/test-lib.sh"
# numpy (python3-numpy, .ci/packages-test) is the peer for the eigenproblem.
PY=python3
"$PY" -c 'import numpy' 2>/dev/null || PY=/usr/bin/python3
if ! "$PY" -c 'import numpy' 2>/dev/null; then
    [ "${CI:-}" = true ] && { echo "Bail out! numpy missing (python3-numpy)"; exit 1; }
    skip_all "numpy missing (install python3-numpy)"
fi

case_modes() {  # name, links, mass list, length list, spring
    "$PY" - "$@" <<'PY'
import sys, numpy as np
name, n, m, l, k = sys.argv[1], int(sys.argv[2]), [float(v) for v in sys.argv[3].split(",")], \
    [float(v) for v in sys.argv[4].split(",")], float(sys.argv[5])
g = 9.81
M = np.zeros((n, n)); K = np.zeros((n, n))
for j in range(n):
    for q in range(n):
        M[j, q] = l[j] * l[q] * sum(m[max(j, q):])
    M[j, j] += m[j] * l[j] ** 2 / 3
    K[j, j] = g * l[j] * sum(m[j:])
for j in range(n - 1):
    K[j, j] += k; K[j + 1, j + 1] += k; K[j, j + 1] -= k; K[j + 1, j] -= k
w2, V = np.linalg.eig(np.linalg.solve(M, K))
order = np.argsort(w2.real); w2 = w2.real[order]; V = V.real[:, order]
V = V / np.abs(V).max(axis=0)
theta = V.sum(axis=1) * 1.0        # every mode at 1 degree
f = np.sqrt(w2) / (2 * np.pi)
open(name + ".modes", "w").write(" ".join("%.17g" % v for v in f) + "\n")
sets = ["--set model.links=%d" % n, "--set model.mass=%s" % sys.argv[3], "--set model.length=%s" % sys.argv[4],
        "--set model.spring=%g" % k]
sets += ["--set initial.theta%d=%.17g --set initial.omega%d=0" % (i + 1, theta[i], i + 1) for i in range(n)]
print(" ".join(sets))
PY
}

modes_case() {  # name, links, mass, length, spring
    local name=$1 sets
    sets=$(cd "$T" && case_modes "$@") || { ok 1 "$name: closed form"; return; }
    # shellcheck disable=SC2086
    # A file of its own: the embedded default places its links by x/y.
    : >"$T/empty.ini"
    local rc=0
    "$PD" run "$T/empty.ini" -o "$T/$name" --no-frames --no-video -f png --set figures.analysis=spectrum \
        --set solver.tf=300 --set solver.samples=200 $sets >"$T/$name.log" 2>&1 || { rc=$?; cat "$T/$name.log" >&2; }
    ok $rc "$name: run exits 0"
    python3 - "$T/$name/summary.json" "$T/$name.modes" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
modes = [float(v) for v in open(sys.argv[2]).read().split()]
got = s["analysis"]["frequencies_hz"]
n = len(modes)
assert len(got) >= n, (got, modes)
top = sorted(got[:n])        # the n strongest peaks are the n modes
df = 1.0 / 300
for f, want in zip(top, modes):
    # Hann window and a parabola through the log powers: within 0.15 of a
    # bin (1/300 Hz) of the true line
    assert abs(f - want) < 0.15 * df, (f, want, top, modes)
    print("# mode %.6f Hz, found %.6f Hz (%.2g bins)" % (want, f, (f - want) / df))
PY
    ok $? "$name: the $2 strongest spectral peaks are the normal modes of M and K at rest"
    test -s "$T/$name/figures/spectrum.png"
    ok $? "$name: figures/spectrum.png written"
}

modes_case n2 2 1.0,0.6 2.0,1.3 17.5
modes_case n2-free 2 1.0,0.6 2.0,1.3 0
modes_case n3 3 1.0,0.5,0.8 1.5,1.0,2.0 6.0
finish
