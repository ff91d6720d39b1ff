#!/usr/bin/env python3
"""The house's rules, held against the tree and the build (doc/ARCHITECTURE.md).

- Every folder's library is compiled with its layer's include view alone: an
  include of a folder that tools/layers does not allow it fails to compile
  (probed with the library's own compile command from compile_commands.json),
  and one it allows compiles.
- Every header compiles alone, twice included, with its folder's flags.
- Includes name the folder ("model/model.h"): no "../", no "src/", no
  "render/"; nothing outside src/cli includes cli/; model/ includes no
  SUNDIALS header (system headers are visible to every library, so this one
  is the check's, not the compiler's).
- Only src/cli touches the process: nowhere else stdout, stderr, getenv,
  exit, signal handlers or printf (comments and strings aside).
TAP output.  Argument: the build directory."""
import json, os, re, shlex, subprocess, sys, tempfile

build = sys.argv[1]
root = os.environ.get('PD_SOURCE_ROOT') or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
n = failed = 0


def ok(cond, what):
    global n, failed
    n += 1
    if not cond:
        failed += 1
    print(('ok' if cond else 'not ok') + ' %d - %s' % (n, what), flush=True)


rows = {}
for line in open(os.path.join(root, 'tools', 'layers')):
    f = line.split('#', 1)[0].split()
    if f:
        rows[f[0]] = f[1:]


def closure(folder):
    seen, todo = set(), list(rows.get(folder, []))
    while todo:
        d = todo.pop()
        if d not in seen:
            seen.add(d)
            todo += rows.get(d, [])
    return seen | {folder}


layers = [r for r in rows if r.startswith(('src/', 'render/'))]
on_disk = sorted(os.path.relpath(os.path.join(dp), root) for top in ('src', 'render')
                 for dp, dn, fn in os.walk(os.path.join(root, top)) if dp != os.path.join(root, top))
ok(sorted(layers) == on_disk, 'tools/layers has a row for every folder of src/ and render/ (%s)'
   % ', '.join(sorted(set(on_disk) ^ set(layers))) if sorted(layers) != on_disk else
   'tools/layers has a row for every folder of src/ and render/')


def headers(folder):
    d = os.path.join(root, folder)
    return sorted(h for h in os.listdir(d) if h.endswith('.h'))


# One compile command per layer: that of one of its own sources.
cmds = {}
for e in json.load(open(os.path.join(build, 'compile_commands.json'))):
    src = os.path.relpath(os.path.normpath(os.path.join(e['directory'], e['file'])), root)
    folder = os.path.dirname(src)
    if folder in rows and folder not in cmds and '-fsanitize=fuzzer' not in e['command']:
        cmds[folder] = e
ok(all(f in cmds for f in layers), 'every layer has a library in the build (%s missing)'
   % ', '.join(f for f in layers if f not in cmds))


def compile_probe(folder, text):
    e = cmds[folder]
    argv = shlex.split(e['command'])
    out = []
    skip = False
    for a in argv:
        if skip:
            skip = False
            continue
        if a in ('-o', '-MF', '-MQ', '-c'):
            skip = True
            continue
        if a in ('-MD', '-MMD'):
            continue
        out.append(a)
    with tempfile.NamedTemporaryFile('w', suffix='.c', delete=False) as t:
        t.write(text)
    try:
        r = subprocess.run(out + ['-fsyntax-only', '-Werror', '-c', t.name], cwd=e['directory'],
                           capture_output=True, text=True)
    finally:
        os.unlink(t.name)
    return r.returncode, r.stderr


# Forbidden includes fail, allowed ones compile.
for folder in layers:
    if folder not in cmds:
        continue
    allowed = closure(folder)
    bad = []
    for other in layers:
        hs = headers(other)
        if not hs or other == folder:
            continue
        inc = '%s/%s' % (os.path.basename(other), hs[0])
        rc, err = compile_probe(folder, '#include "%s"\n' % inc)
        if other in allowed:
            if rc != 0:
                bad.append('%s refused: %s' % (inc, err.strip().splitlines()[0] if err else rc))
        elif rc == 0 or 'No such file' not in err:
            bad.append('%s reached' % inc)
    for b in bad:
        print('# %s: %s' % (folder, b))
    ok(not bad, '%s: includes of its allowed folders compile, every other folder\'s fail' % folder)

# A deliberate forbidden include, named: the rules the issue states.
for folder, inc in (('render/plot', 'pd_config.h'), ('render/compare', 'scenario/scenario.h'),
                    ('src/model', 'solver/run.h'), ('src/model', 'plot/plot.h'),
                    ('src/solver', 'scenario/scenario.h'), ('src/solver', 'data/trajectory.h'),
                    ('src/solver', 'figures/figures.h'), ('src/pipeline', 'cli/cmd_sweep.h')):
    rc, err = compile_probe(folder, '#include "%s"\n' % inc)
    ok(rc != 0 and 'No such file' in err, '%s cannot include "%s"' % (folder, inc))

# Every header alone, twice.
for folder in layers:
    if folder not in cmds:
        continue
    bad = []
    for h in headers(folder):
        inc = '%s/%s' % (os.path.basename(folder), h)
        rc, err = compile_probe(folder, '#include "%s"\n#include "%s"\n' % (inc, inc))
        if rc != 0:
            bad.append('%s: %s' % (inc, err.strip().splitlines()[0] if err else rc))
    for b in bad:
        print('# ' + b)
    ok(not bad, '%s: every header compiles alone (%d headers)' % (folder, len(headers(folder))))

# The spelling of includes, and what no compiler can hold.
inc_re = re.compile(r'^\s*#\s*include\s+([<"])([^">]+)[">]', re.M)
sundials = ('sundials/', 'ida/', 'idas/', 'cvode/', 'cvodes/', 'arkode/', 'nvector/', 'sunlinsol/',
            'sunmatrix/', 'sunnonlinsol/')
spelling, cli_in, model_sun = [], [], []
for folder in layers:
    for fn in sorted(os.listdir(os.path.join(root, folder))):
        if not fn.endswith(('.c', '.h')):
            continue
        path = os.path.join(folder, fn)
        for kind, name in inc_re.findall(open(os.path.join(root, path)).read()):
            if kind == '"' and (name.startswith(('../', 'src/', 'render/')) or
                                ('/' not in name and name not in ('pd_error.h', 'pd_config.h'))):
                spelling.append('%s: "%s"' % (path, name))
            if kind == '"' and name.startswith('cli/') and folder != 'src/cli':
                cli_in.append('%s: "%s"' % (path, name))
            if folder == 'src/model' and name.startswith(sundials):
                model_sun.append('%s: <%s>' % (path, name))
for x in spelling + cli_in + model_sun:
    print('# ' + x)
ok(not spelling, 'every quoted include names its folder ("model/model.h")')
ok(not cli_in, 'nothing outside src/cli includes cli/')
ok(not model_sun, 'src/model includes no SUNDIALS header')

# Only src/cli touches the process.
proc_re = re.compile(r'\b(stdout|stderr|stdin|getenv|secure_getenv|setenv|putenv|unsetenv|exit|_exit|'
                     r'_Exit|quick_exit|atexit|signal|sigaction|sigprocmask|printf|vprintf|puts|putchar|'
                     r'perror|isatty)\b')
def code_only(text):
    # drop comments, string and character literals; keep line breaks for line numbers
    out = re.sub(r'/\*.*?\*/', lambda m: '\n' * m.group(0).count('\n'), text, flags=re.S)
    out = re.sub(r'//[^\n]*', '', out)
    out = re.sub(r'^\s*#[^\n]*', '', out, flags=re.M)            # <signal.h> for sig_atomic_t
    out = re.sub(r'format\s*\(\s*printf', 'format(', out)       # __attribute__((format(printf, ..)))
    out = re.sub(r'"(\\.|[^"\\\n])*"', '""', out)
    return re.sub(r"'(\\.|[^'\\\n])*'", "''", out)
touch = []
for folder in layers:
    if folder == 'src/cli':
        continue
    for fn in sorted(os.listdir(os.path.join(root, folder))):
        if not fn.endswith(('.c', '.h')):
            continue
        text = code_only(open(os.path.join(root, folder, fn)).read())
        for i, line in enumerate(text.split('\n'), 1):
            m = proc_re.search(line)
            if m:
                touch.append('%s/%s:%d: %s' % (folder, fn, i, m.group(1)))
for x in touch:
    print('# ' + x)
ok(not touch, 'outside src/cli nothing prints to stdout/stderr, reads the environment, handles signals or exits')
# ... and the check can fail: a line that would break the rule is caught
ok(proc_re.search(code_only('x = 1; fprintf(stderr, "/* no */"); // stdout')) is not None and
   proc_re.search(code_only('/* stdout */ snprintf(b, n, "stderr");')) is None,
   'the process check sees code and not comments or strings')

print('1..%d' % n)
sys.exit(1 if failed else 0)
