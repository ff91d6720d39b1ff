#!/usr/bin/env python3
"""Peer check against pytest-mpl: Debian's python3-pytest-mpl generates
baselines for a handful of matplotlib figures, then compares results drawn
with small and large changes at each test's tolerance.  For every figure,
`pendulum compare BASELINE RESULT --tolerance T` must reach pytest-mpl's
verdict, and its RMS must equal matplotlib's compare_images() RMS to 1e-6.
argv[1] is the compare program.  TAP; a visible SKIP without pytest-mpl."""
import json
import os
import subprocess
import sys
import tempfile

try:
    import pytest_mpl  # noqa: F401
    from matplotlib.testing.compare import compare_images
except ImportError:
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_PM_REEXEC"):
        os.environ["PD_PM_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("1..0 # SKIP pytest-mpl or matplotlib missing (apt-get install python3-pytest-mpl)")
    sys.exit(0)

cli = sys.argv[1]
FIGS = r'''
import os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

RUN = os.environ.get("PD_RUN", "base")
def changed(name):
    return RUN == "result" and name in os.environ.get("PD_CHANGE", "").split(",")

@pytest.mark.mpl_image_compare(tolerance=2, savefig_kwargs={"dpi": 50})
def test_line_moved():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot(np.arange(10), np.arange(10) ** 1.5 + (2.0 if changed("line_moved") else 0))
    return fig

@pytest.mark.mpl_image_compare(tolerance=30, savefig_kwargs={"dpi": 50})
def test_tiny_change():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1.0 + (0.004 if changed("tiny_change") else 0)], lw=0.5)
    return fig

@pytest.mark.mpl_image_compare(tolerance=0, savefig_kwargs={"dpi": 40})
def test_same_exact():
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.bar([1, 2, 3], [3, 1, 2])
    return fig

@pytest.mark.mpl_image_compare(tolerance=1, savefig_kwargs={"dpi": 40})
def test_colour():
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.scatter([1, 2, 3], [2, 3, 1], c="C1" if changed("colour") else "C0")
    return fig

@pytest.mark.mpl_image_compare(tolerance=20, savefig_kwargs={"dpi": 40, "transparent": True})
def test_transparent():
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1, 2], [0, 2 if changed("transparent") else 1, 0])
    return fig
'''

with tempfile.TemporaryDirectory() as tmp:
    with open(os.path.join(tmp, "test_figs.py"), "w") as f:
        f.write(FIGS)
    env = dict(os.environ, PD_RUN="base", MPLBACKEND="Agg")
    base, res = os.path.join(tmp, "base"), os.path.join(tmp, "res")
    g = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        "--mpl-generate-path=" + base, "test_figs.py"],
                       cwd=tmp, env=env, capture_output=True, text=True)
    env.update(PD_RUN="result", PD_CHANGE="line_moved,tiny_change,colour,transparent")
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--mpl",
                    "--mpl-baseline-path=" + base, "--mpl-results-path=" + res, "--mpl-results-always",
                    "--mpl-generate-summary=json", "test_figs.py"],
                   cwd=tmp, env=env, capture_output=True, text=True)
    with open(os.path.join(res, "results.json")) as f:
        summary = json.load(f)
    names = sorted(summary)
    print("1..%d" % (2 * len(names) + 1))
    n = failed = 0
    n += 1
    verdicts = sorted(v["status"] for v in summary.values())
    good = len(names) == 5 and "failed" in verdicts and "passed" in verdicts
    failed += not good
    print("%s %d - pytest-mpl ran %d figures, verdicts %s (both kinds present)" %
          ("ok" if good else "not ok", n, len(names), verdicts))
    for name in names:
        v = summary[name]
        tol = v["tolerance"]
        be = os.path.join(res, v["baseline_image"])
        re_ = os.path.join(res, v["result_image"])
        run = subprocess.run([cli, be, re_, "--tolerance", str(tol), "--json"], capture_output=True, text=True)
        pair = json.loads(run.stdout)["pairs"][0]
        ours_pass = pair["status"] == "pass"
        n += 1
        good = ours_pass == (v["status"] == "passed")
        failed += not good
        print("%s %d - %s at tolerance %s: pytest-mpl %s, pendulum %s" %
              ("ok" if good else "not ok", n, name, tol, v["status"], pair["status"]))
        r = compare_images(be, re_, tol=0, in_decorator=True)
        mpl = 0.0 if r is None else float(r["rms"])
        ours = pair["metrics"]["rms"]
        n += 1
        good = abs(ours - mpl) <= 1e-6
        failed += not good
        print("%s %d - %s: RMS pendulum %.9f, matplotlib %.9f" % ("ok" if good else "not ok", n, name, ours, mpl))
sys.exit(1 if failed else 0)
