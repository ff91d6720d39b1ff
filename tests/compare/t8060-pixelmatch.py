#!/usr/bin/env python3
"""pendulum compare --color-threshold against npm pixelmatch 8.0.0 itself, as TAP.

argv[1] is the compare program (compare_cli), argv[2] tests/peers/pixelmatch.
Node runs the release installed in $PD_NPM_PEERS (default
/opt/pendulum-npm/node_modules; pixelmatch and pngjs) on:
  - every diffTest() pair of the fixtures' test.js, with its options
    (threshold, includeAA); 8.0.0's counts, not test.js's (tests/peers/README.md);
  - generated pairs: anti-aliased discs and lines drawn at sub-pixel offsets,
    opaque and transparent (a transparent-black pixel beside opaque white is a
    brightness step), each at several thresholds, with and without includeAA;
  - checkerboard:false pairs against --composite (pixels that differ only in
    invisible bytes count as equal in both);
  - the same pairs with --color-metric yiq against pixelmatch 7.1.0 (npm alias
    pixelmatch7, YIQ as releases up to 7.2 measure it), with includeAA: the
    anti-aliasing rule is 8.0.0's for both metrics (7.x's older one differs,
    e.g. 6 pixels against 0 on fixture 5a/5b).
Each case asserts pendulum's differing-pixel count equals pixelmatch's.
Without node or the packages the test skips visibly, and fails when CI=true."""
import json
import os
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

cli, fixtures = sys.argv[1], sys.argv[2]
peers = os.environ.get("PD_NPM_PEERS", "/opt/pendulum-npm/node_modules")
node = shutil.which("node")
pm = os.path.join(peers, "pixelmatch", "index.js")
if not node or not os.path.exists(pm) or not os.path.isdir(os.path.join(peers, "pngjs")):
    print(f"1..0 # SKIP node or npm pixelmatch/pngjs missing (node: {node}, PD_NPM_PEERS={peers})")
    sys.exit(1 if os.environ.get("CI") == "true" else 0)
version = json.load(open(os.path.join(peers, "pixelmatch", "package.json")))["version"]

# The runner: reads [{a, b, options}] on stdin, prints pixelmatch's counts.
RUNNER = r"""
import fs from 'node:fs';
import path from 'node:path';
import {pathToFileURL} from 'node:url';
import {createRequire} from 'node:module';
const peers = process.env.PD_NPM_PEERS_DIR;
const match = (await import(pathToFileURL(process.env.PD_PIXELMATCH_JS).href)).default;
const require = createRequire(path.join(peers, 'x.js'));
const {PNG} = require('pngjs');
const jobs = JSON.parse(fs.readFileSync(0, 'utf8'));
const out = [];
for (const j of jobs) {
    if (j.testjs) {   // the diffTest() calls of test.js, options evaluated as JS
        const src = fs.readFileSync(j.testjs, 'utf8');
        const options = eval(src.match(/const options = (\{[^}]*\});/)[1].replace(/^/, '(') + ')');
        const re = /diffTest\('(\w+)', '(\w+)', '(\w+)', (options|\{[\s\S]*?\}), (\d+)\);/g;
        let m;
        while ((m = re.exec(src))) {
            const opt = m[4] === 'options' ? options : eval('(' + m[4] + ')');
            out.push({a: m[1], b: m[2], options: opt, testjs_count: +m[5]});
        }
        continue;
    }
    const a = PNG.sync.read(fs.readFileSync(j.a)), b = PNG.sync.read(fs.readFileSync(j.b));
    out.push({count: match(a.data, b.data, null, a.width, a.height, j.options)});
}
process.stdout.write(JSON.stringify(out));
"""

tmp = tempfile.mkdtemp(prefix="t8060-")
runner = os.path.join(tmp, "run.mjs")
open(runner, "w").write(RUNNER)


def node_run(jobs, module=pm):
    env = dict(os.environ, PD_NPM_PEERS_DIR=peers, PD_PIXELMATCH_JS=module)
    r = subprocess.run([node, runner], input=json.dumps(jobs), capture_output=True, text=True, env=env)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        raise SystemExit("node failed")
    return json.loads(r.stdout)


def ours(a, b, opts, metric="oklab"):
    args = [cli, a, b, "--json", "--no-manifest", "--color-metric", metric]
    t = opts.get("threshold")
    args += ["--color-threshold", str(0.1 if t is None else t)]
    if not opts.get("includeAA"):
        args.append("--ignore-aa")
    if opts.get("checkerboard") is False:
        args.append("--composite=white")
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.stderr.write(r.stdout + r.stderr)
        return None
    return json.loads(r.stdout)["pairs"][0]["metrics"]["diff_pixels"]


cases = []   # (name, a, b, options)
for c in node_run([{"testjs": os.path.join(fixtures, "test.js")}]):
    opts = {k: v for k, v in c["options"].items() if k in ("threshold", "includeAA")}
    cases.append((f"fixture {c['a']}/{c['b']} {json.dumps(opts)} (test.js says {c['testjs_count']})",
                  os.path.join(fixtures, c["a"] + ".png"), os.path.join(fixtures, c["b"] + ".png"), opts))


def coverage_disc(h, w, cx, cy, r, ss=8):
    yy, xx = np.mgrid[0:h * ss, 0:w * ss]
    inside = ((xx + 0.5) / ss - cx) ** 2 + ((yy + 0.5) / ss - cy) ** 2 <= r * r
    return inside.reshape(h, ss, w, ss).mean(axis=(1, 3))


def coverage_line(h, w, x0, y0, x1, y1, width, ss=8):
    yy, xx = np.mgrid[0:h * ss, 0:w * ss]
    px, py = (xx + 0.5) / ss, (yy + 0.5) / ss
    dx, dy = x1 - x0, y1 - y0
    t = np.clip(((px - x0) * dx + (py - y0) * dy) / (dx * dx + dy * dy), 0, 1)
    d = np.hypot(px - (x0 + t * dx), py - (y0 + t * dy))
    return (d <= width / 2).reshape(h, ss, w, ss).mean(axis=(1, 3))


def save(name, arr):
    path = os.path.join(tmp, name + ".png")
    Image.fromarray(arr, "RGBA").save(path)
    return path


def opaque(cov, fg, bg=(255, 255, 255)):
    out = np.empty(cov.shape + (4,), np.uint8)
    for k in range(3):
        out[..., k] = np.round(bg[k] + (fg[k] - bg[k]) * cov)
    out[..., 3] = 255
    return out


def transparent(cov, fg=(0, 0, 0)):
    out = np.zeros(cov.shape + (4,), np.uint8)
    for k in range(3):
        out[..., k] = fg[k]
    out[..., 3] = np.round(255 * cov)
    return out


rng = np.random.default_rng(20)
h, w = 64, 96
gen = []
for k, (dx, dy) in enumerate([(0.3, 0.0), (0.5, 0.25), (1.0, 0.0)]):
    d1 = coverage_disc(h, w, 40, 30, 17) + coverage_line(h, w, 5, 60, 90, 8, 2.5)
    d2 = coverage_disc(h, w, 40 + dx, 30 + dy, 17) + coverage_line(h, w, 5 + dx, 60, 90 + dx, 8 + dy, 2.5)
    d1, d2 = np.clip(d1, 0, 1), np.clip(d2, 0, 1)
    gen.append((f"aa opaque black on white, shift {dx},{dy}", opaque(d1, (0, 0, 0)), opaque(d2, (0, 0, 0))))
    gen.append((f"aa opaque blue on orange, shift {dx},{dy}", opaque(d1, (30, 60, 200), (250, 160, 40)),
                opaque(d2, (30, 60, 200), (250, 160, 40))))
    gen.append((f"aa transparent black, shift {dx},{dy}", transparent(d1), transparent(d2)))
    # Transparent black beside opaque white: the one image has a white backdrop half.
    t1, t2 = transparent(d1), transparent(d2)
    t1[:, w // 2:] = opaque(d1[:, w // 2:], (0, 0, 0))
    t2[:, w // 2:] = opaque(d2[:, w // 2:], (0, 0, 0))
    gen.append((f"aa transparent beside opaque white, shift {dx},{dy}", t1, t2))
noise = opaque(coverage_disc(h, w, 48, 32, 20), (90, 20, 20))
noisy = noise.copy()
idx = rng.integers(0, h * w, 300)
noisy.reshape(-1, 4)[idx, :3] = np.clip(noisy.reshape(-1, 4)[idx, :3].astype(int) + rng.integers(-40, 41, (300, 3)), 0, 255)
gen.append(("random colour noise", noise, noisy))
half = np.zeros((h, w, 4), np.uint8)
half[..., :3] = rng.integers(0, 256, (h, w, 3))
half[..., 3] = rng.integers(0, 256, (h, w))
half2 = half.copy()
half2[..., 3] = np.clip(half[..., 3].astype(int) + rng.integers(-30, 31, (h, w)), 0, 255)
gen.append(("random translucent pixels, alpha changes (checkerboard)", half, half2))
for name, a, b in gen:
    pa, pb = save(name.replace(" ", "_").replace(",", "_") + "-a", a), save(name.replace(" ", "_").replace(",", "_") + "-b", b)
    for t in (0.05, 0.1, 0.3):
        for inc in (False, True):
            cases.append((f"{name}, threshold {t}, includeAA {inc}", pa, pb, {"threshold": t, "includeAA": inc}))

# Invisible bytes: fully transparent pixels whose RGB differ; checkerboard:false is --composite=white.
inv1 = np.zeros((h, w, 4), np.uint8)
inv1[..., :3] = rng.integers(0, 256, (h, w, 3))
inv2 = inv1.copy()
inv2[..., :3] = rng.integers(0, 256, (h, w, 3))
inv1[: h // 2, :, 3] = 255
inv2[: h // 2, :, 3] = 255
inv2[: h // 2, :, :3] = inv1[: h // 2, :, :3]
pa, pb = save("invisible-a", inv1), save("invisible-b", inv2)
cases.append(("invisible bytes of transparent pixels, checkerboard false / --composite", pa, pb,
              {"threshold": 0.1, "checkerboard": False, "includeAA": True}))

counts = node_run([{"a": a, "b": b, "options": o} for _, a, b, o in cases])
# YIQ, as releases up to 7.2 measure it: pixelmatch 7.1.0, installed by .ci/run
# as the alias pixelmatch7 (PD_NPM_PEERS7 may point elsewhere).
pm7_dir = os.environ.get("PD_NPM_PEERS7", peers)
pm7 = os.path.join(pm7_dir, "pixelmatch7", "index.js")
# The colour distance alone (includeAA): pendulum's anti-aliasing rule is
# 8.0.0's for both metrics, 7.x's older rule is not offered.
yiq = [(n, a, b, dict(o, includeAA=True)) for n, a, b, o in cases
       if o.get("checkerboard") is None and (o.get("includeAA") or n.startswith("fixture"))]
counts7 = node_run([{"a": a, "b": b, "options": o} for _, a, b, o in yiq], pm7) if os.path.exists(pm7) else None
total = len(cases) + (len(yiq) if counts7 is not None else 1)
print(f"1..{total}")
bad = 0
for i, ((name, a, b, o), c) in enumerate(zip(cases, counts), 1):
    mine = ours(a, b, o)
    ok = mine == c["count"]
    bad += not ok
    print(f"{'ok' if ok else 'not ok'} {i} - {name}: pendulum {mine}, pixelmatch {version} {c['count']}")
i = len(cases)
if counts7 is None:
    ci = os.environ.get("CI") == "true"
    bad += ci
    print(f"{'not ok' if ci else 'ok'} {i + 1} - # SKIP --color-metric yiq: pixelmatch 7 missing at {pm7} "
          "(npm install pixelmatch7@npm:pixelmatch@7.1.0)")
else:
    v7 = json.load(open(os.path.join(pm7_dir, "pixelmatch7", "package.json")))["version"]
    for (name, a, b, o), c in zip(yiq, counts7):
        i += 1
        mine = ours(a, b, o, "yiq")
        ok = mine == c["count"]
        bad += not ok
        print(f"{'ok' if ok else 'not ok'} {i} - YIQ {name}: pendulum {mine}, pixelmatch {v7} {c['count']}")
shutil.rmtree(tmp, ignore_errors=True)
sys.exit(1 if bad else 0)
