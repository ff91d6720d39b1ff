#!/usr/bin/env python3
"""pendulum compare's RMS against matplotlib's compare_images() on the same
PNG files, as TAP.  argv[1] is the compare program (compare_cli).  Skips when
matplotlib (with numpy and PIL) is not installed: apt-get install
python3-matplotlib.  Each case asserts that the two RMS values agree to 1e-7,
or, where matplotlib refuses the pair (RGB against RGBA), that we fail it too."""
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from PIL import Image
    from matplotlib.testing.compare import compare_images
    from matplotlib.testing.exceptions import ImageComparisonFailure
except ImportError:
    # Debian's matplotlib lives with Debian's python, which may not be first in PATH.
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_MPL_REEXEC"):
        os.environ["PD_MPL_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("1..0 # SKIP matplotlib, numpy or PIL missing (apt-get install python3-matplotlib)")
    sys.exit(0)

cli = sys.argv[1]
rng = np.random.default_rng(7)
rgb = rng.integers(0, 256, (30, 40, 3), dtype=np.uint8)


def rgba(img, alpha=255):
    a = np.full(img.shape[:2] + (1,), alpha, dtype=np.uint8)
    return np.concatenate([img, a], axis=2)


def one_pixel(img, y, x, c, d):
    out = img.copy()
    out[y, x, c] = np.uint8((int(out[y, x, c]) + d) % 256)
    return out


t_rgba = rgba(rgb)
t_rgba[5, 5, 3] = 128
gray = rng.integers(0, 256, (30, 40), dtype=np.uint8)
cases = [
    ("rgb one pixel +10", rgb, one_pixel(rgb, 4, 3, 0, 10)),
    ("rgb noise", rgb, np.clip(rgb.astype(int) + rng.integers(-6, 7, rgb.shape), 0, 255).astype(np.uint8)),
    ("rgb shifted one column", rgb, np.roll(rgb, 1, axis=1)),
    ("rgba opaque vs rgb (alpha dropped by both)", rgba(rgb), one_pixel(rgb, 0, 0, 2, 3)),
    ("rgba transparent, alpha-only change", t_rgba, one_pixel(t_rgba, 5, 5, 3, -28)),
    ("rgba transparent, colour and alpha change", t_rgba, one_pixel(one_pixel(t_rgba, 9, 9, 1, 50), 1, 2, 3, -9)),
    ("grey images", gray, np.clip(gray.astype(int) + 3, 0, 255).astype(np.uint8)),
    ("opaque vs transparent (matplotlib: shape mismatch)", rgba(rgb), one_pixel(rgba(rgb), 2, 2, 3, -1)),
]

# Where pendulum's definition differs from matplotlib's on purpose (README,
# compare --help), both sides are checked against their own formula and
# shown to disagree: (name, file maker, our formula, matplotlib's formula).
g16 = rng.integers(0, 65536, (20, 30), dtype=np.uint16)
g16b = g16.copy()
g16b[3, 4] ^= 0x00FF               # low byte only
g16b[7, 9] = np.uint16(100)        # and one value below 255
la = rng.integers(0, 256, (20, 30, 2), dtype=np.uint8)
lb = la.copy()
lb[..., 1] = rng.integers(0, 256, (20, 30), dtype=np.uint8)   # alpha changed everywhere
lb[2, 2, 0] ^= 0x30                                            # and one grey value
f = lambda v: v.astype(np.float64)
differences = [
    ("16-bit grey: ours at 16 bits (/257), matplotlib clips at 255", g16, g16b, None,
     np.sqrt(np.mean(((f(g16) - f(g16b)) / 257) ** 2)),
     np.sqrt(np.mean((np.clip(f(g16), 0, 255) - np.clip(f(g16b), 0, 255)) ** 2))),
    ("grey+alpha: ours keeps alpha (4 channels), matplotlib drops it", la, lb, "LA",
     np.sqrt((3 * np.sum((f(la[..., 0]) - f(lb[..., 0])) ** 2) + np.sum((f(la[..., 1]) - f(lb[..., 1])) ** 2))
             / (la.shape[0] * la.shape[1] * 4)),
     np.sqrt(np.mean((f(la[..., 0]) - f(lb[..., 0])) ** 2))),
]

print("1..%d" % (len(cases) + 2 * len(differences)))
failed = 0
with tempfile.TemporaryDirectory() as tmp:
    for i, (name, e, a) in enumerate(cases, 1):
        pe, pa = os.path.join(tmp, "e%d.png" % i), os.path.join(tmp, "a%d.png" % i)
        Image.fromarray(e).save(pe)
        Image.fromarray(a).save(pa)
        try:
            res = compare_images(pe, pa, tol=0, in_decorator=True)
            mpl = 0.0 if res is None else float(res["rms"])
        except ImageComparisonFailure:
            mpl = None
        run = subprocess.run([cli, pe, pa, "--json"], capture_output=True, text=True)
        pair = json.loads(run.stdout)["pairs"][0]
        ours = pair["metrics"]["rms"]
        if mpl is None:
            good = pair["status"] == "differ" and pair["metrics"]["opacity_mismatch"]
            detail = "matplotlib refuses, ours: %s (opacity mismatch)" % pair["status"]
        else:
            good = abs(ours - mpl) <= 1e-7 * max(1.0, mpl)
            detail = "matplotlib %.9f, ours %.9f" % (mpl, ours)
        failed += not good
        print("%s %d - %s: %s" % ("ok" if good else "not ok", i, name, detail))
    k = len(cases)
    for name, e, a, mode, ours_want, mpl_want in differences:
        pe, pa = os.path.join(tmp, "de%d.png" % k), os.path.join(tmp, "da%d.png" % k)
        Image.fromarray(e, mode).save(pe) if mode else Image.fromarray(e).save(pe)
        Image.fromarray(a, mode).save(pa) if mode else Image.fromarray(a).save(pa)
        res = compare_images(pe, pa, tol=0, in_decorator=True)
        mpl = 0.0 if res is None else float(res["rms"])
        run = subprocess.run([cli, pe, pa, "--json"], capture_output=True, text=True)
        ours = json.loads(run.stdout)["pairs"][0]["metrics"]["rms"]
        k += 1
        good = abs(ours - ours_want) <= 1e-7 * max(1, ours_want) and run.returncode == 1
        failed += not good
        print("%s %d - %s: ours %.9f == formula %.9f (exit %d)" % ("ok" if good else "not ok", k, name, ours,
                                                                  ours_want, run.returncode))
        k += 1
        good = abs(mpl - mpl_want) <= 1e-7 * max(1, mpl_want) and abs(mpl - ours) > 1e-3
        failed += not good
        print("%s %d - %s: matplotlib %.9f == its formula %.9f, != ours" % ("ok" if good else "not ok", k, name,
                                                                           mpl, mpl_want))
sys.exit(1 if failed else 0)
