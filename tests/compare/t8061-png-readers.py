#!/usr/bin/env python3
"""pendulum compare's PNG reading against matplotlib's and odiff's, as TAP
(issue 20).  argv[1] is the compare program (compare_cli).

tRNS: optimisers store RGBA baselines whose alpha is only 0 or 255 as
palette + tRNS, RGB + tRNS or grey + tRNS.  pendulum applies the chunk by
default (the PNG spec; what pixelmatch and odiff do), so an optimised
baseline equals its RGBA original: its RMS equals matplotlib's
compare_images() on the files Pillow expands with the chunk applied
(convert("RGBA")).  --png-trns matplotlib ignores the chunk as
compare_images() does (Pillow's convert("RGB")): the RMS, or the refusal of an
RGB/RGBA pair, equals matplotlib's on the files themselves.

IEND: a file whose image data is complete but that ends before IEND is read,
with a warning, as matplotlib and odiff read it; a file whose image data is
cut short is an error, as it is for both.  Skips (visibly) without matplotlib,
fails instead when CI=true; odiff's cases likewise without odiff-bin."""
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from PIL import Image
    import matplotlib.image as mpimg
    from matplotlib.testing.compare import compare_images
    from matplotlib.testing.exceptions import ImageComparisonFailure
except ImportError:
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_MPL_REEXEC"):
        os.environ["PD_MPL_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("1..0 # SKIP matplotlib, numpy or PIL missing (apt-get install python3-matplotlib)")
    sys.exit(1 if os.environ.get("CI") == "true" else 0)

cli = sys.argv[1]
odiff = os.path.join(os.environ.get("PD_NPM_PEERS", "/opt/pendulum-npm/node_modules"), ".bin", "odiff")
tmp = tempfile.mkdtemp(prefix="t8061-")
rng = np.random.default_rng(61)
h, w = 24, 32
results = []


def check(ok, name):
    results.append((bool(ok), name))


def path(n):
    return os.path.join(tmp, n)


def ours(e, a, *opts):
    r = subprocess.run([cli, e, a, "--json", "--no-manifest"] + list(opts), capture_output=True, text=True)
    pair = json.loads(r.stdout)["pairs"][0]
    return r.returncode, pair


def mpl_rms(e, a):
    try:
        res = compare_images(e, a, tol=0, in_decorator=True)
        return 0.0 if res is None else float(res["rms"])
    except ImageComparisonFailure:
        return None        # matplotlib refuses the shapes (RGB against RGBA)


# The RGBA original: opaque colours and fully transparent pixels whose RGB
# bytes are arbitrary (the bytes an optimiser is free to change).
colours = rng.integers(0, 256, (6, 3))
idx = rng.integers(0, 6, (h, w))
orig = np.zeros((h, w, 4), np.uint8)
orig[..., :3] = colours[idx]
orig[..., 3] = 255
hole = rng.random((h, w)) < 0.3
orig[hole, 3] = 0
orig[hole, :3] = rng.integers(0, 256, (int(hole.sum()), 3))
Image.fromarray(orig, "RGBA").save(path("orig.png"))

# palette + tRNS: index 6 is transparent (its colour black, not the original bytes)
pal = np.where(hole, 6, idx).astype(np.uint8)
im = Image.fromarray(pal, "P")
im.putpalette([int(v) for v in colours.flatten()] + [0, 0, 0] + [0] * (3 * 249))
im.save(path("pal.png"), transparency=bytes([255] * 6 + [0]))
# RGB + tRNS: the transparent colour is a colour the picture does not use
key = (1, 2, 3)
rgbt = orig[..., :3].copy()
rgbt[hole] = key
Image.fromarray(rgbt, "RGB").save(path("rgbt.png"), transparency=key)
# grey + tRNS
gorig = np.zeros((h, w, 4), np.uint8)
gv = rng.integers(10, 256, (h, w)).astype(np.uint8)
gorig[..., 0] = gorig[..., 1] = gorig[..., 2] = gv
gorig[..., 3] = 255
gorig[hole, 3] = 0
gorig[hole, :3] = 0
Image.fromarray(gorig, "RGBA").save(path("gorig.png"))
gt = np.where(hole, 0, gv).astype(np.uint8)
Image.fromarray(gt, "L").save(path("gt.png"), transparency=0)
# the same pictures without the chunk: what matplotlib sees
# (through numpy: Pillow's convert() keeps the transparency key and would write it back)
Image.fromarray(np.asarray(Image.open(path("pal.png")).convert("RGB"))).save(path("pal-rgb.png"))
Image.fromarray(rgbt, "RGB").save(path("rgbt-plain.png"))
Image.fromarray(gt, "L").save(path("gt-plain.png"))

optimised = [("palette+tRNS", "pal.png", "orig.png"), ("RGB+tRNS", "rgbt.png", "orig.png"),
             ("grey+tRNS", "gt.png", "gorig.png")]
for name, opt, original in optimised:
    # Default: the chunk applied, as Pillow's convert("RGBA") applies it.
    Image.open(path(opt)).convert("RGBA").save(path(opt + "-rgba.png"))
    want = mpl_rms(path(opt + "-rgba.png"), path(original))
    code, pair = ours(path(opt), path(original))
    got = pair["metrics"]["rms"] if pair.get("metrics") else None
    check(want is not None and got is not None and abs(got - want) <= 1e-7 * max(1, want),
          f"{name} baseline vs its RGBA original, tRNS applied: pendulum RMS {got}, "
          f"matplotlib on the expanded files {want}")
    # ... and with --composite the invisible bytes no longer count: the pair passes.
    code, pair = ours(path(opt), path(original), "--composite")
    check(code == 0 and pair["metrics"]["rms"] == 0,
          f"{name} baseline vs its RGBA original with --composite: exit {code}, RMS {pair['metrics']['rms']}")
    # --png-trns matplotlib: the files as compare_images() reads them.
    want = mpl_rms(path(opt), path(original))
    code, pair = ours(path(opt), path(original), "--png-trns", "matplotlib")
    if want is None:
        check(pair["status"] == "differ" and pair["metrics"]["opacity_mismatch"],
              f"{name} vs RGBA original, --png-trns matplotlib: matplotlib refuses the shapes, "
              f"pendulum: {pair['status']} (opacity mismatch {pair['metrics']['opacity_mismatch']})")
    else:
        check(abs(pair["metrics"]["rms"] - want) <= 1e-7 * max(1, want),
              f"{name} vs RGBA original, --png-trns matplotlib: pendulum {pair['metrics']['rms']}, matplotlib {want}")
    plain = {"pal.png": "pal-rgb.png", "rgbt.png": "rgbt-plain.png", "gt.png": "gt-plain.png"}[opt]
    want = mpl_rms(path(opt), path(plain))
    code, pair = ours(path(opt), path(plain), "--png-trns", "matplotlib")
    check(want is not None and abs(pair["metrics"]["rms"] - want) <= 1e-7 * max(1, want) and code == (0 if want == 0 else 1),
          f"{name} vs the same picture without tRNS, --png-trns matplotlib: pendulum RMS "
          f"{pair['metrics']['rms']} exit {code}, matplotlib {want}")
    code, pair = ours(path(opt), path(plain))
    check(code == 1 and pair["metrics"]["opacity_mismatch"],
          f"{name} vs the same picture without tRNS, tRNS applied: fails (one side has transparency): exit {code}")

# Manifest key trns= picks the reading per file.
d_e, d_a = path("me"), path("ma")
os.makedirs(d_e)
os.makedirs(d_a)
os.replace(path("rgbt-plain.png"), os.path.join(d_a, "x.png"))
Image.open(path("rgbt.png")).save(os.path.join(d_e, "x.png"), transparency=key)
open(os.path.join(d_e, "tolerances"), "w").write("x.png 0 trns=matplotlib  optimised baseline read as matplotlib does\n")
r = subprocess.run([cli, d_e, d_a], capture_output=True, text=True)
check(r.returncode == 0, f"manifest trns=matplotlib passes the RGB+tRNS pair: exit {r.returncode}")
open(os.path.join(d_e, "tolerances"), "w").write("x.png 0 trns=apply\n")
r = subprocess.run([cli, d_e, d_a], capture_output=True, text=True)
check(r.returncode == 1, f"manifest trns=apply fails it: exit {r.returncode}")

# IEND
full = rng.integers(0, 256, (40, 50, 3)).astype(np.uint8)
Image.fromarray(full).save(path("full.png"))
data = open(path("full.png"), "rb").read()
assert data[-8:-4] == b"IEND"
variants = [("no IEND chunk", data[:-12], True), ("IEND cut in half", data[:-6], True),
            ("image data cut short", data[: len(data) // 2], False)]
for name, b, readable in variants:
    f = path(name.replace(" ", "_") + ".png")
    open(f, "wb").write(b)
    try:
        x = mpimg.imread(f)
        mpl_ok = bool(np.array_equal(np.round(x * 255).astype(np.uint8), full))
    except Exception:
        mpl_ok = False
    code, pair = ours(path("full.png"), f)
    if readable:
        check(mpl_ok and code == 0 and pair.get("warning"),
              f"{name}: matplotlib reads it ({mpl_ok}); pendulum passes it (exit {code}) with a warning: "
              f"{pair.get('warning')!r}")
    else:
        check(not mpl_ok and code == 2 and pair["status"] == "error",
              f"{name}: matplotlib refuses it ({not mpl_ok}), pendulum too (exit {code}, {pair['status']})")
    if os.path.exists(odiff):
        o = subprocess.run([odiff, path("full.png"), f, path("odiff-diff.png")], capture_output=True, text=True)
        od_ok = o.returncode == 0 and "Could not load" not in (o.stdout + o.stderr)
        check(od_ok == readable and (code == 0) == readable,
              f"{name}: odiff {'reads' if od_ok else 'refuses'} it (exit {o.returncode}), pendulum exit {code}")
    elif os.environ.get("CI") == "true":
        check(False, f"{name}: odiff missing at {odiff} (CI=true)")
    else:
        print(f"# odiff missing at {odiff}: its IEND case skipped")

print(f"1..{len(results)}")
for i, (ok, name) in enumerate(results, 1):
    print(f"{'ok' if ok else 'not ok'} {i} - {name}")
sys.exit(0 if all(ok for ok, _ in results) else 1)
