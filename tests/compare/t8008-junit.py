#!/usr/bin/env python3
"""`pendulum compare --junit` read by a real consumer (Debian's
python3-junitparser) and validated against tests/junit.xsd (the shape
Jenkins and GitLab read) with xmllint, as TAP.  argv[1] is the compare
program, argv[2] the schema.  Skips visibly without junitparser, PIL or
xmllint."""
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import junitparser
    import numpy as np
    from PIL import Image
except ImportError:
    if os.path.exists("/usr/bin/python3") and not os.environ.get("PD_JU_REEXEC"):
        os.environ["PD_JU_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("1..0 # SKIP junitparser, numpy or PIL missing (apt-get install python3-junitparser python3-pil)")
    sys.exit(0)

cli, xsd = sys.argv[1], sys.argv[2]
n = 0
failed = 0


def check(good, what):
    global n, failed
    n += 1
    failed += not good
    print("%s %d - %s" % ("ok" if good else "not ok", n, what))


rng = np.random.default_rng(3)
img = rng.integers(0, 256, (20, 30, 3), dtype=np.uint8)
with tempfile.TemporaryDirectory() as tmp:
    e, a = os.path.join(tmp, "exp"), os.path.join(tmp, "act")
    for d in (e, a, os.path.join(e, "sub"), os.path.join(a, "sub")):
        os.makedirs(d, exist_ok=True)
    Image.fromarray(img).save(os.path.join(e, "same.png"))
    Image.fromarray(img).save(os.path.join(a, "same.png"))
    changed = img.copy()
    changed[4, 5, 0] ^= 0x40
    Image.fromarray(img).save(os.path.join(e, "sub", "changed.png"))
    Image.fromarray(changed).save(os.path.join(a, "sub", "changed.png"))
    Image.fromarray(img).save(os.path.join(e, "gone.png"))
    Image.fromarray(img).save(os.path.join(a, "fresh & <new>.png"))
    with open(os.path.join(a, "broken.png"), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n garbage")
    shutil.copy(os.path.join(e, "same.png"), os.path.join(e, "broken.png"))
    out = os.path.join(tmp, "junit.xml")
    rep = os.path.join(tmp, "report")
    run = subprocess.run([cli, e, a, "--junit", out, "--report", rep], capture_output=True, text=True)
    check(run.returncode == 2, "exit %d (an unreadable file)" % run.returncode)
    xml = junitparser.JUnitXml.fromfile(out)
    suites = list(xml) if isinstance(xml, junitparser.JUnitXml) else [xml]
    cases = {c.name: c for s in suites for c in s}
    check(len(cases) == 5, "junitparser: %d testcases, one per pair" % len(cases))

    def kinds(name):
        c = cases.get(name)
        return [type(r).__name__ for r in c.result] if c is not None else None

    check(kinds("same.png") == [], "same.png passes: %s" % kinds("same.png"))
    check(kinds("sub/changed.png") == ["Failure"], "sub/changed.png is a failure: %s" % kinds("sub/changed.png"))
    f = cases["sub/changed.png"].result[0]
    check("rms" in f.message and "diff: " in f.message and f.message.rstrip().endswith("-diff.png")
          and os.path.exists(f.message.split("diff: ")[1]),
          "failure message holds the metrics and an existing diff image path: %r" % f.message)
    check(kinds("gone.png") == ["Failure"] and cases["gone.png"].result[0].type == "missing",
          "gone.png (missing in ACTUAL) is a failure of type missing")
    check(kinds("fresh & <new>.png") == ["Skipped"], "a new file is skipped without --strict (name escaped)")
    check(kinds("broken.png") == ["Error"], "the unreadable file is an error: %s" % kinds("broken.png"))
    s = suites[0]
    check((s.tests, s.failures, s.errors, s.skipped) == (5, 2, 1, 1),
          "suite counts tests/failures/errors/skipped = %s" % ((s.tests, s.failures, s.errors, s.skipped),))
    if shutil.which("xmllint"):
        v = subprocess.run(["xmllint", "--noout", "--schema", xsd, out], capture_output=True, text=True)
        check(v.returncode == 0, "valid against junit.xsd: %s" % v.stderr.strip().replace("\n", " | "))
    else:
        n += 1
        print("ok %d - # SKIP xmllint missing (apt-get install libxml2-utils)" % n)
    run = subprocess.run([cli, e, a, "--junit", out, "--strict"], capture_output=True, text=True)
    xml = junitparser.JUnitXml.fromfile(out)
    cases = {c.name: c for s in (list(xml) if isinstance(xml, junitparser.JUnitXml) else [xml]) for c in s}
    r = cases["fresh & <new>.png"].result
    check(len(r) == 1 and type(r[0]).__name__ == "Failure", "--strict: the new file is a failure")
print("1..%d" % n)
sys.exit(1 if failed else 0)
