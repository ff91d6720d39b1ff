#!/usr/bin/env python3
"""[analysis] sensitivities against central finite differences of whole runs
(issue 19), as TAP.  A regular motion (small angles, friction, spring,
unequal links), rtol = atol = 1e-12: each d<state>/d<param> at tf from IDAS
against the Richardson-extrapolated central difference of runs at p +- h and
p +- h/2 (truncation O(h^4)), max over the states relative to the largest;
it must agree to <= 1e-5.  Also: the columns of sensitivity.csv and
trajectory.npz, and the consistent start (linearised position and velocity
constraints at t0 hold to rounding)."""
import csv
import math
import os
import subprocess
import sys
import tempfile

if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_NUMPY_REEXEC"):
    try:
        import numpy  # noqa: F401
    except ImportError:  # Debian's numpy lives with Debian's python
        os.environ["PD_NUMPY_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)

P = os.environ.get("PD_PENDULUM", "pendulum")
INI = """[model]
links = 2
mass = 1.0, 1.5
length = 1.0, 0.8
gravity = 9.81
friction = 0.1
spring = 2.0
[initial]
theta1 = 12
theta2 = -6
omega1 = 20
omega2 = 0
[solver]
tf = 2
samples = 11
rtol = 1e-12
atol = 1e-12
[output]
formats =
frames = false
video = false
data = both
[analysis]
sensitivities = initial,model
"""
MODEL = dict(mass=[1.0, 1.5], length=[1.0, 0.8], gravity=9.81, friction=0.1, spring=2.0)
INIT = dict(theta1=12.0, theta2=-6.0, omega1=20.0, omega2=0.0)
STATES = ["x1", "y1", "x2", "y2", "x1d", "y1d", "x2d", "y2d"]
tmp = tempfile.mkdtemp(prefix="t7501-")
ini = os.path.join(tmp, "s.ini")
open(ini, "w").write(INI)
n = 0
fails = 0


def ok(cond, what):
    global n, fails
    n += 1
    print(("ok %d - %s" if cond else "not ok %d - %s") % (n, what))
    if not cond:
        fails += 1


def run(sets, sens=False):
    d = tempfile.mkdtemp(dir=tmp)
    args = [P, "run", ini, "-o", d, "-q"]
    if not sens:
        args += ["--set", "analysis.sensitivities="]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)
    return d


def last(path):
    return list(csv.DictReader(open(path)))[-1]


base = run([], True)
S = last(base + "/sensitivity.csv")
names = ["theta1", "omega1", "theta2", "omega2", "mass1", "length1", "mass2", "length2",
         "gravity", "friction", "spring"]
hdr = open(base + "/sensitivity.csv").readline().strip().split(",")
ok(hdr[0] == "t" and len(hdr) == 1 + 8 * len(names)
   and hdr[1:9] == ["d%s/dtheta1" % s for s in STATES], "sensitivity.csv columns d<state>/d<param>")
try:
    import numpy as np
    z = np.load(base + "/trajectory.npz")
    ok("dx2/dtheta1" in z.files and abs(z["dx2/dtheta1"][-1] - float(S["dx2/dtheta1"])) == 0,
       "trajectory.npz carries the same d<state>/d<param> columns")
except ImportError:
    if os.environ.get("CI") == "true":
        ok(False, "numpy missing (apt-get install python3-numpy)")
    else:
        n += 1
        print("ok %d # SKIP numpy missing (apt-get install python3-numpy)" % n)

# Consistent start: linearised g = |r|^2 - l^2 and W^T u at t0.
T0 = list(csv.DictReader(open(base + "/trajectory.csv")))[0]
S0 = list(csv.DictReader(open(base + "/sensitivity.csv")))[0]
worst = 0.0
for p in names:
    for i in (1, 2):
        x, y = float(T0["x%d" % i]), float(T0["y%d" % i])
        u, v = float(T0["x%dd" % i]), float(T0["y%dd" % i])
        sx, sy = float(S0["dx%d/d%s" % (i, p)]), float(S0["dy%d/d%s" % (i, p)])
        su, sv = float(S0["dx%dd/d%s" % (i, p)]), float(S0["dy%dd/d%s" % (i, p)])
        dl = MODEL["length"][i - 1] if p == "length%d" % i else 0.0
        worst = max(worst, abs(x * sx + y * sy - dl), abs(x * su + y * sv + u * sx + v * sy))
ok(worst < 1e-12, "initial sensitivities satisfy the linearised constraints (max %.2g)" % worst)


def lst(v):
    return ",".join("%.17g" % x for x in v)


def setter(p, delta):
    """--set for parameter p moved by delta (rad, rad/s or its unit)."""
    if p[:5] in ("theta", "omega"):
        return "initial.%s=%.17g" % (p, INIT[p] + delta * 180 / math.pi)
    for k in ("mass", "length"):
        if p.startswith(k):
            v = list(MODEL[k])
            v[int(p[len(k):]) - 1] += delta
            return "model.%s=%s" % (k, lst(v))
    return "model.%s=%.17g" % (p, MODEL[p] + delta)


def central(p, h):
    a = last(run([setter(p, h)]) + "/trajectory.csv")
    b = last(run([setter(p, -h)]) + "/trajectory.csv")
    return [(float(a[s]) - float(b[s])) / (2 * h) for s in STATES]


for p in names:
    scale = 1.0
    for k in ("mass", "length"):
        if p.startswith(k):
            scale = MODEL[k][int(p[len(k):]) - 1]
    if p in ("gravity", "friction", "spring"):
        scale = MODEL[p]
    h = 1e-3 * scale
    d1, d2 = central(p, h), central(p, h / 2)
    fd = [(4 * b - a) / 3 for a, b in zip(d1, d2)]
    sv = [float(S["d%s/d%s" % (s, p)]) for s in STATES]
    big = max(abs(v) for v in sv)
    err = max(abs(a - b) for a, b in zip(fd, sv)) / big
    ok(err <= 1e-5, "d(state)/d%s at tf against central differences: relative %.2g (<= 1e-5)" % (p, err))

print("1..%d" % n)
sys.exit(1 if fails else 0)
