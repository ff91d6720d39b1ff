#!/usr/bin/env python3
"""[analysis] lyapunov and the sensitivities to the initial angles and
rates against an independent computation (issue 19), as TAP: the same
double pendulum in minimal coordinates (tests/reference/README.md section 3:
equal links, no spring, no friction), its variational equations with the
Jacobian by complex-step differentiation (exact to rounding), both
integrated together by fixed-step RK4 in numpy (h = 1e-3 s; halving h
changes the FTLE by < 1e-9 here: the method's own convergence).  For five
energies, from small oscillations to above the flip threshold, over 10 s:
 * the FTLE (ln sigma_max of the state-transition matrix in (theta, omega))
   and Benettin's exponent with v0 = (1,1,1,1)/2 agree to 1e-6 relative;
 * d x_i/d theta_j, d y_i/d omega_j ... at tf, the minimal STM mapped to x/y,
   agree with IDAS's sensitivity.csv to 1e-5 relative to the largest (the
   chaotic starts amplify both integrations' errors by |Phi| ~ 1e4);
 * over 60 s from (90, 0) deg (quasi-periodic): FTLE and Benettin agree to
   1e-5 (t7503 checks the renormalisation itself)."""
import csv
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
except ImportError:
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_NUMPY_REEXEC"):
        os.environ["PD_NUMPY_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    if os.environ.get("CI") == "true":
        print("1..1\nnot ok 1 - numpy missing (apt-get install python3-numpy)")
        sys.exit(1)
    print("1..0 # SKIP numpy missing (apt-get install python3-numpy)")
    sys.exit(0)

P = os.environ.get("PD_PENDULUM", "pendulum")
m, l, g = 1.0, 1.0, 9.81
TF, H = 10.0, 1e-3
INI = """[model]
links = 2
mass = 1.0
length = 1.0
gravity = 9.81
friction = 0.0
spring = 0.0
[initial]
theta1 = %r
theta2 = %r
omega1 = 0
omega2 = 0
[solver]
tf = %r
samples = 11
rtol = 1e-11
atol = 1e-11
[output]
formats =
frames = false
video = false
[analysis]
sensitivities = initial
lyapunov = true
"""


def rhs(z):
    """z: (..., 4) = phi1, phi2, w1, w2 (phi from +x, as the reference); complex allowed."""
    p1, p2, w1, w2 = z[..., 0], z[..., 1], z[..., 2], z[..., 3]
    c, s = np.cos(p1 - p2), np.sin(p1 - p2)
    f1 = -2 * m * g * l * np.cos(p1) - m * l * l * w2 * w2 * s
    f2 = -m * g * l * np.cos(p2) + m * l * l * w1 * w1 * s
    a, b, d = m * l * l * 7 / 3, m * l * l * c, m * l * l * 4 / 3
    det = a * d - b * b
    return np.stack([w1, w2, (d * f1 - b * f2) / det, (a * f2 - b * f1) / det], axis=-1)


def jac(z):
    hc = 1e-30
    zc = z[None, :].astype(complex) + 1j * hc * np.eye(4)
    return (rhs(zc).imag / hc).T  # column k = dF/dz_k


def aug(z, Phi):
    return rhs(z), jac(z) @ Phi


def minimal(th1, th2, TF):
    z = np.array([np.radians(th1) - np.pi / 2, np.radians(th2) - np.pi / 2, 0.0, 0.0])
    Phi = np.eye(4)
    for _ in range(int(round(TF / H))):
        k1 = aug(z, Phi)
        k2 = aug(z + H / 2 * k1[0], Phi + H / 2 * k1[1])
        k3 = aug(z + H / 2 * k2[0], Phi + H / 2 * k2[1])
        k4 = aug(z + H * k3[0], Phi + H * k3[1])
        z = z + H / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        Phi = Phi + H / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return z, Phi


n = 0
fails = 0


def ok(cond, what):
    global n, fails
    n += 1
    print(("ok %d - %s" if cond else "not ok %d - %s") % (n, what))
    if not cond:
        fails += 1


tmp = tempfile.mkdtemp(prefix="t7502-")
for th1, th2 in [(10.0, 5.0), (40.0, -30.0), (90.0, 0.0), (120.0, 60.0), (160.0, 170.0)]:
    ini = os.path.join(tmp, "s.ini")
    open(ini, "w").write(INI % (th1, th2, TF))
    d = os.path.join(tmp, "o_%g_%g" % (th1, th2))
    subprocess.run([P, "run", ini, "-o", d, "-q"], check=True)
    an = json.load(open(d + "/summary.json"))["analysis"]
    z, Phi = minimal(th1, th2, TF)
    # Columns of Phi: d/d(phi1, phi2, w1, w2) = d/d(theta1, theta2, omega1, omega2).
    ftle = np.log(np.linalg.svd(Phi, compute_uv=False)[0]) / TF
    lyap = np.log(np.linalg.norm(Phi @ (np.ones(4) / 2))) / TF
    e0 = -m * g * l * (2 * np.cos(np.radians(th1)) + np.cos(np.radians(th2)))
    ok(abs(an["ftle"] - ftle) <= 1e-6 * abs(ftle),
       "E = %.3g J (theta = %g, %g deg): FTLE %.10g vs minimal %.10g" % (e0, th1, th2, an["ftle"], ftle))
    ok(abs(an["lyapunov_max"] - lyap) <= 1e-6 * abs(lyap),
       "E = %.3g J: Benettin %.10g vs minimal %.10g" % (e0, an["lyapunov_max"], lyap))
    S = list(csv.DictReader(open(d + "/sensitivity.csv")))[-1]
    worst, big = 0.0, 0.0
    col = {"theta1": 0, "theta2": 1, "omega1": 2, "omega2": 3}
    for p, j in col.items():
        for i in (0, 1):
            # x_i = l cos phi_i, y_i = l sin phi_i (relative to P_{i-1})
            dx = -l * np.sin(z[i]) * Phi[i, j]
            dy = l * np.cos(z[i]) * Phi[i, j]
            dxd = -l * np.cos(z[i]) * z[2 + i] * Phi[i, j] - l * np.sin(z[i]) * Phi[2 + i, j]
            dyd = -l * np.sin(z[i]) * z[2 + i] * Phi[i, j] + l * np.cos(z[i]) * Phi[2 + i, j]
            for name, v in (("x%d" % (i + 1), dx), ("y%d" % (i + 1), dy), ("x%dd" % (i + 1), dxd),
                            ("y%dd" % (i + 1), dyd)):
                got = float(S["d%s/d%s" % (name, p)])
                worst = max(worst, abs(got - v))
                big = max(big, abs(v))
    ok(worst <= 1e-5 * big, "E = %.3g J: IDAS sensitivities at tf vs the minimal STM mapped to x/y: "
       "%.2g of %.3g" % (e0, worst, big))
# Renormalisation: a longer run.
TL = 60.0
ini = os.path.join(tmp, "s.ini")
open(ini, "w").write((INI % (90.0, 0.0, TL)).replace("sensitivities = initial", "sensitivities ="))
d = os.path.join(tmp, "o_long")
subprocess.run([P, "run", ini, "-o", d, "-q"], check=True)
an = json.load(open(d + "/summary.json"))["analysis"]
z, Phi = minimal(90.0, 0.0, TL)
ftle = np.log(np.linalg.svd(Phi, compute_uv=False)[0]) / TL
lyap = np.log(np.linalg.norm(Phi @ (np.ones(4) / 2))) / TL
ok(abs(an["ftle"] - ftle) <= 1e-5 * abs(ftle), "60 s: FTLE %.10g vs minimal %.10g" % (an["ftle"], ftle))
ok(abs(an["lyapunov_max"] - lyap) <= 1e-5 * abs(lyap),
   "60 s: Benettin %.10g vs minimal %.10g" % (an["lyapunov_max"], lyap))
print("1..%d" % n)
sys.exit(1 if fails else 0)
