#!/usr/bin/env python3
"""Where a difference is (issue 20): regions of differing pixels, as TAP.
argv[1] is the compare program.  Regions are 8-connected (diagonal neighbours
join); the count, the largest region's area and box are checked against a
breadth-first labelling written here on random difference maps; --max-region
passes scattered noise and fails a compact change of the same pixel count;
manifest region= does the same per file."""
import json
import os
import subprocess
import sys
import tempfile
from collections import deque

try:
    import numpy as np
    from PIL import Image
except ImportError:
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_MPL_REEXEC"):
        os.environ["PD_MPL_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("1..0 # SKIP numpy or PIL missing (apt-get install python3-numpy python3-pil)")
    sys.exit(1 if os.environ.get("CI") == "true" else 0)

cli = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="t8063-")
rng = np.random.default_rng(63)
results = []


def check(ok, name):
    results.append((bool(ok), name))


def label(mask):
    h, w = mask.shape
    seen = np.zeros_like(mask, bool)
    regions = []
    for y in range(h):
        for x in range(w):
            if not mask[y, x] or seen[y, x]:
                continue
            q, pts = deque([(y, x)]), []
            seen[y, x] = True
            while q:
                cy, cx = q.popleft()
                pts.append((cy, cx))
                for dy in (-1, 0, 1):
                    for dx in (-1, 0, 1):
                        ny, nx = cy + dy, cx + dx
                        if 0 <= ny < h and 0 <= nx < w and mask[ny, nx] and not seen[ny, nx]:
                            seen[ny, nx] = True
                            q.append((ny, nx))
            ys, xs = [p[0] for p in pts], [p[1] for p in pts]
            regions.append((len(pts), min(py * w + px for py, px in pts), [min(xs), min(ys), max(xs), max(ys)]))
    return regions


def pair(name, mask, base=None):
    h, w = mask.shape
    a = np.full((h, w, 3), 200, np.uint8) if base is None else base
    b = a.copy()
    b[mask] = 255 - b[mask]
    pa, pb = os.path.join(tmp, name + "-a.png"), os.path.join(tmp, name + "-b.png")
    Image.fromarray(a).save(pa)
    Image.fromarray(b).save(pb)
    return pa, pb


def ours(pa, pb, *opts):
    r = subprocess.run([cli, pa, pb, "--json", "--no-manifest"] + list(opts), capture_output=True, text=True)
    return r.returncode, json.loads(r.stdout)["pairs"][0]


for k, density in enumerate((0.01, 0.05, 0.2, 0.45)):
    mask = rng.random((50, 70)) < density
    pa, pb = pair(f"random{k}", mask)
    code, p = ours(pa, pb)
    m = p["metrics"]
    reg = label(mask)
    big = max(reg, key=lambda r: r[0]) if reg else None
    # of equal largest regions pendulum names the first in reading order (its first pixel)
    firsts = sorted((r for r in reg if r[0] == big[0]), key=lambda r: r[1])
    want_box = firsts[0][2]
    check(m["regions"] == len(reg) and m["region_area"] == big[0] and m["region_box"] == want_box,
          f"random map density {density}: regions {m['regions']} / {len(reg)}, largest {m['region_area']} / {big[0]}, "
          f"box {m['region_box']} / {want_box}")

diag = np.zeros((10, 10), bool)
for i in range(6):
    diag[2 + i, 1 + i] = True
pa, pb = pair("diagonal", diag)
code, p = ours(pa, pb)
check(p["metrics"]["regions"] == 1 and p["metrics"]["region_area"] == 6,
      f"a diagonal line is one 8-connected region: {p['metrics']['regions']} regions, area {p['metrics']['region_area']}")

# Scattered noise and a compact change of the same pixel count.
h, w = 80, 100
scatter = np.zeros((h, w), bool)
scatter[1::4, 2::5] = True
n = int(scatter.sum())
compact = np.zeros((h, w), bool)
side = int(np.ceil(np.sqrt(n)))
flat = compact[30:30 + side, 40:40 + side].reshape(-1)
flat[:n] = True
compact[30:30 + side, 40:40 + side] = flat.reshape(side, side)
assert compact.sum() == n
sa, sb = pair("scatter", scatter)
ca, cb = pair("compact", compact)
c1, p1 = ours(sa, sb, "--max-region", "4")
c2, p2 = ours(ca, cb, "--max-region", "4")
check(p1["metrics"]["diff_pixels"] == p2["metrics"]["diff_pixels"] == n,
      f"same differing-pixel count: scattered {p1['metrics']['diff_pixels']}, compact {p2['metrics']['diff_pixels']}")
check(c1 == 0, f"scattered noise ({p1['metrics']['regions']} regions, largest {p1['metrics']['region_area']}) "
               f"passes --max-region 4: exit {c1}")
check(c2 == 1 and "--max-region" in p2["message"],
      f"compact change (largest region {p2['metrics']['region_area']}) fails --max-region 4: exit {c2}: {p2['message']}")
c3, _ = ours(ca, cb, "--max-region", str(n))
check(c3 == 0, f"--max-region {n} lets the compact change pass: exit {c3}")

de, da = os.path.join(tmp, "de"), os.path.join(tmp, "da")
os.makedirs(de)
os.makedirs(da)
for nm, (a, b) in (("s.png", (sa, sb)), ("c.png", (ca, cb))):
    os.replace(a, os.path.join(de, nm))
    os.replace(b, os.path.join(da, nm))
open(os.path.join(de, "tolerances"), "w").write("*.png - region=4  anti-aliasing noise only\n")
r = subprocess.run([cli, de, da, "--json"], capture_output=True, text=True)
st = {p["name"]: p["status"] for p in json.loads(r.stdout)["pairs"]}
check(st == {"c.png": "differ", "s.png": "pass"}, f"manifest region=4: {st}")

print(f"1..{len(results)}")
for i, (ok, name) in enumerate(results, 1):
    print(f"{'ok' if ok else 'not ok'} {i} - {name}")
sys.exit(0 if all(ok for ok, _ in results) else 1)
