#!/usr/bin/env python3
"""pendulum compare's SSIM and PSNR against ffmpeg's ssim and psnr filters, run
on the same files, as TAP (issue 20).  argv[1] is the compare program.

Images: SSIM is the ssim filter on luma, the luma being what ffmpeg's
format=gray makes of the RGB pixels ("[0]format=gray[a];[1]format=gray[b];
[a][b]ssim"); PSNR is the psnr filter's psnr_avg on the files as ffmpeg reads
them (gbrp: the mean MSE of R, G, B); for RGBA files with transparency the
mean MSE of R, G, B, A, checked with the planes handed to ffmpeg as raw gbrap
(its own rgba -> gbrap conversion moves some alpha values by one).  Videos: per frame, the ssim filter's Y and the psnr filter's
psnr_avg on the decoded yuv420p planes.  Values are read from ffmpeg's frame
metadata (6 decimals) and must agree to 1e-4.  --min-ssim and manifest ssim=
are checked to fail and pass either side of the measured value.  Skips
visibly without ffmpeg (fails when CI=true)."""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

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
ffmpeg = shutil.which("ffmpeg")
if not ffmpeg:
    print("1..0 # SKIP ffmpeg missing (apt-get install ffmpeg)")
    sys.exit(1 if os.environ.get("CI") == "true" else 0)
tmp = tempfile.mkdtemp(prefix="t8062-")
rng = np.random.default_rng(62)
results = []


def check(ok, name):
    results.append((bool(ok), name))


def ff_meta(a, b, graph):
    r = subprocess.run([ffmpeg, "-hide_banner", "-loglevel", "error", "-i", a, "-i", b, "-lavfi",
                        graph + ",metadata=print:file=-", "-f", "null", "-"], capture_output=True, text=True)
    frames = []
    for line in r.stdout.splitlines():
        if line.startswith("frame:"):
            frames.append({})
        m = re.match(r"lavfi\.(\S+)=(\S+)", line)
        if m:
            frames[-1][m.group(1)] = float(m.group(2))
    return frames


def ours(a, b, *opts):
    r = subprocess.run([cli, a, b, "--json", "--no-manifest"] + list(opts), capture_output=True, text=True)
    return r.returncode, json.loads(r.stdout)["pairs"][0]


def close(x, y, tol=1e-4):
    if x is None or y is None:
        return x is None and (y is None or math.isinf(y))
    return abs(x - y) <= tol


def save(name, arr):
    p = os.path.join(tmp, name + ".png")
    Image.fromarray(arr).save(p)
    return p


def smooth(h, w):
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 3))
    img[..., 0] = 128 + 100 * np.sin(xx / 9.0)
    img[..., 1] = 128 + 100 * np.cos(yy / 7.0)
    img[..., 2] = 128 + 60 * np.sin((xx + yy) / 13.0)
    return np.clip(img, 0, 255).astype(np.uint8)


pairs = []
base = smooth(120, 160)
noisy = np.clip(base.astype(int) + rng.integers(-12, 13, base.shape), 0, 255).astype(np.uint8)
pairs.append(("smooth picture vs noise", base, noisy))
box = base.copy()
box[40:70, 50:90] = (20, 200, 30)
pairs.append(("smooth picture vs a box drawn in", base, box))
odd = smooth(37, 53)
odd2 = odd.copy()
odd2[::3, ::2] = 255 - odd2[::3, ::2]
pairs.append(("odd size 53x37, pattern changed", odd, odd2))
plot = np.full((90, 130, 3), 255, np.uint8)
plot[45, 10:120] = 0
plot[10:80, 20] = 0
plot2 = plot.copy()
plot2[44:47, 10:120] = (60, 60, 60)
pairs.append(("plot-like line thickened", plot, plot2))
t = np.zeros((64, 64, 4), np.uint8)
t[..., :3] = smooth(64, 64)
t[..., 3] = rng.integers(0, 256, (64, 64))
t2 = t.copy()
t2[10:30, 10:30, 3] //= 2
t2[40:50, 5:60, 0] = 0
pairs.append(("RGBA with transparency", t, t2))

for name, a, b in pairs:
    pa, pb = save(name.replace(" ", "_") + "-a", a), save(name.replace(" ", "_") + "-b", b)
    code, p = ours(pa, pb)
    s = ff_meta(pa, pb, "[0:v]format=gray[a];[1:v]format=gray[b];[a][b]ssim")[0]["ssim.Y"]
    if a.shape[2:] == (4,):
        # ffmpeg's own rgba -> gbrap conversion (swscale) moves some alpha
        # values by 1; given the planes as they are (raw gbrap, no
        # conversion), its psnr_avg is the mean MSE of R, G, B, A.
        raw = []
        for n, img in (("a", a), ("b", b)):
            f = os.path.join(tmp, n + ".gbrap")
            np.stack([img[..., 1], img[..., 2], img[..., 0], img[..., 3]]).tofile(f)
            raw.append(f)
        size = f"{a.shape[1]}x{a.shape[0]}"
        r = subprocess.run([ffmpeg, "-hide_banner", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "gbrap",
                            "-s", size, "-i", raw[0], "-f", "rawvideo", "-pix_fmt", "gbrap", "-s", size, "-i", raw[1],
                            "-lavfi", "[0:v][1:v]psnr,metadata=print:file=-", "-f", "null", "-"],
                           capture_output=True, text=True)
        q = float(re.search(r"psnr_avg=(\S+)", r.stdout).group(1))
    else:
        q = ff_meta(pa, pb, "[0:v][1:v]psnr")[0]["psnr.psnr_avg"]
    check(close(p["metrics"]["ssim"], s), f"{name}: SSIM pendulum {p['metrics']['ssim']:.6f}, ffmpeg {s:.6f}")
    check(close(p["metrics"]["psnr"], q), f"{name}: PSNR pendulum {p['metrics']['psnr']:.6f}, ffmpeg {q:.6f}")
    lo, hi = s - 0.002, s + 0.002
    c1, _ = ours(pa, pb, "--min-ssim", f"{lo:.6f}")
    c2, p2 = ours(pa, pb, "--min-ssim", f"{min(hi, 1):.6f}")
    check(c1 == 0 and c2 == 1 and "SSIM" in p2["message"],
          f"{name}: --min-ssim {lo:.4f} passes (exit {c1}), --min-ssim {hi:.4f} fails (exit {c2})")

# Identical images: SSIM 1 and PSNR +inf (null), as ffmpeg says 1 / inf.
pa = save("same", base)
code, p = ours(pa, pa)
s = ff_meta(pa, pa, "[0:v]format=gray[a];[1:v]format=gray[b];[a][b]ssim")[0]["ssim.Y"]
check(p["metrics"]["ssim"] == 1 and s == 1 and p["metrics"]["psnr"] is None,
      f"identical images: SSIM pendulum {p['metrics']['ssim']}, ffmpeg {s}; PSNR null")

# The manifest key ssim= in a directory pair.
de, da = os.path.join(tmp, "de"), os.path.join(tmp, "da")
os.makedirs(de)
os.makedirs(da)
shutil.copy(os.path.join(tmp, "smooth_picture_vs_noise-a.png"), os.path.join(de, "x.png"))
shutil.copy(os.path.join(tmp, "smooth_picture_vs_noise-b.png"), os.path.join(da, "x.png"))
s0 = ours(os.path.join(de, "x.png"), os.path.join(da, "x.png"))[1]["metrics"]["ssim"]
for want, val in ((0, s0 - 0.01), (1, s0 + 0.01)):
    open(os.path.join(de, "tolerances"), "w").write(f"*.png - ssim={val:.6f}\n")
    r = subprocess.run([cli, de, da], capture_output=True, text=True)
    check(r.returncode == want, f"manifest ssim={val:.4f} (measured {s0:.4f}): exit {r.returncode}, want {want}")

# Videos: frame by frame on the decoded planes.
va, vb = os.path.join(tmp, "a.mp4"), os.path.join(tmp, "b.mp4")
enc = ["-c:v", "libx264", "-preset", "veryfast", "-pix_fmt", "yuv420p", "-g", "5", "-bf", "0"]
subprocess.run([ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "lavfi", "-i",
                "testsrc2=size=160x96:rate=10:duration=1.2"] + enc + [va], check=True)
subprocess.run([ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "lavfi", "-i",
                "testsrc2=size=160x96:rate=10:duration=1.2", "-vf",
                "drawbox=x=20:y=20:w=40:h=30:color=red:t=fill:enable='between(n,3,6)',noise=alls=6:allf=t:enable='gte(n,9)'"]
               + enc + [vb], check=True)
code, p = ours(va, vb)
fs = ff_meta(va, vb, "[0:v][1:v]ssim")
fp = ff_meta(va, vb, "[0:v][1:v]psnr")
qs, qp = p["video"]["frames_ssim"], p["video"]["frames_psnr"]
check(len(qs) == len(fs) == len(fp) and len(qs) > 0, f"video: {len(qs)} frames measured, ffmpeg {len(fs)}")
for k in range(min(len(qs), len(fs), len(fp))):
    check(close(qs[k], fs[k]["ssim.Y"]) and close(qp[k], fp[k]["psnr.psnr_avg"]),
          f"video frame {k}: SSIM Y pendulum {qs[k]}, ffmpeg {fs[k]['ssim.Y']:.6f}; PSNR pendulum {qp[k]}, "
          f"ffmpeg {fp[k]['psnr.psnr_avg']}")
low = min(f["ssim.Y"] for f in fs)
c1, _ = ours(va, vb, "--min-ssim", f"{low - 0.002:.6f}")
c2, p2 = ours(va, vb, "--min-ssim", f"{low + 0.002:.6f}")
check(c1 == 0 and c2 == 1 and close(p["video"]["ssim_min"], low),
      f"video --min-ssim around its lowest frame SSIM {low:.4f}: exit {c1} / {c2}; ssim_min {p['video']['ssim_min']}")

print(f"1..{len(results)}")
for i, (ok, name) in enumerate(results, 1):
    print(f"{'ok' if ok else 'not ok'} {i} - {name}")
shutil.rmtree(tmp, ignore_errors=True)
sys.exit(0 if all(ok for ok, _ in results) else 1)
