#!/usr/bin/env bash
# Every run records its stack (issue 21): summary.json's "environment" and
# the run manifest's "# env KEY = VALUE" lines hold the same components, and
# the versions are those of the libraries installed here, as dpkg knows them
# (the peer: the package database, not our headers), the font's SHA-256 is
# sha256sum's, and a run that drew no frames names no GL context.
. "$(dirname "$0")/../lib/test-lib.sh"
"$PD" run -o "$T/r" -q --no-video >"$T/log" 2>&1; rc=$?
[ $rc = 0 ]; ok $? "default run without video (exit $rc)"
python3 - "$T/r" <<'PY'
import json, sys
d = sys.argv[1]
env = json.load(open(d + "/summary.json"))["environment"]
need = ["pendulum", "pendulum build", "build options", "compiler", "vector extensions (build)",
        "vector extensions (CPU)", "SUNDIALS", "Cairo", "pixman", "Pango", "HarfBuzz", "FreeType",
        "fontconfig", "font file", "font SHA-256", "GL backend", "GL_RENDERER", "GL_VERSION",
        "libavcodec", "FFmpeg", "libpng", "zlib", "librsvg", "poppler"]
missing = [k for k in need if not env.get(k)]
assert not missing, missing
notes = {}
for line in open(d + "/.pendulum.manifest"):
    if line.startswith("# env "):
        k, v = line[6:].rstrip("\n").split(" = ", 1)
        notes[k] = v
assert notes == env, (set(notes.items()) ^ set(env.items()))
files = [l for l in open(d + "/.pendulum.manifest") if not l.startswith("#")]
assert "summary.json\n" in files and not any(l.startswith("env ") for l in files)
PY
ok $? "summary.json's environment: every component, and the same in .pendulum.manifest"
python3 - "$T/r/summary.json" <<'PY' > "$T/font"
import json, sys
e = json.load(open(sys.argv[1]))["environment"]; print(e["font file"]); print(e["font SHA-256"])
PY
font=$(sed -n 1p "$T/font"); hash=$(sed -n 2p "$T/font")
[ -n "$hash" ] && [ "$(sha256sum "$font" | cut -d' ' -f1)" = "$hash" ]
ok $? "font SHA-256 = sha256sum of $font"
if command -v dpkg-query >/dev/null && command -v dpkg >/dev/null; then
python3 - "$T/r/summary.json" <<'PY'
import json, re, subprocess, sys
env = json.load(open(sys.argv[1]))["environment"]
def pkg_version(lib):
    out = subprocess.run(["dpkg", "-S", "*/" + lib], capture_output=True, text=True).stdout
    pkg = out.splitlines()[0].split(":")[0]
    v = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", pkg], capture_output=True, text=True).stdout
    return re.sub(r"^\d+:", "", v)   # no epoch
checks = [("FreeType", "libfreetype.so.6"), ("Cairo", "libcairo.so.2"), ("Pango", "libpango-1.0.so.0"),
          ("HarfBuzz", "libharfbuzz.so.0"), ("fontconfig", "libfontconfig.so.1"), ("pixman", "libpixman-1.so.0"),
          ("libpng", "libpng16.so.16"), ("zlib", "libz.so.1"), ("librsvg", "librsvg-2.so.2"),
          ("poppler", "libpoppler-glib.so.8"), ("FFmpeg", "libavcodec.so.59"), ("SUNDIALS", "libsundials_idas.so.*")]
if env.get("GL backend") == "OSMesa": checks.append(("Mesa", "libOSMesa.so.8"))
bad = []
for key, lib in checks:
    v = pkg_version(lib)
    if not v.startswith(env[key]): bad.append((key, env[key], lib, v))
assert not bad, bad
print("# %d versions agree with dpkg" % len(checks))
PY
ok $? "versions agree with the installed packages (dpkg-query)"
else
  if [ "${CI:-}" = true ]; then ok 1 "dpkg-query missing (CI=true)"; else skip "versions against dpkg" "no dpkg-query here"; fi
fi
"$PD" run -o "$T/nf" $Q >/dev/null 2>&1
python3 -c "
import json,sys; e=json.load(open(sys.argv[1]))['environment']
assert 'GL_RENDERER' not in e and 'font file' not in e and e['Cairo'], e" "$T/nf/summary.json"
ok $? "a run without figures and frames names no GL context and no font"
finish
