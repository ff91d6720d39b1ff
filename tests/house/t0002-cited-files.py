#!/usr/bin/env python3
"""test_cited_files — every file a comment cites exists.

Reads the comments of the C sources and headers under src/, render/,
tests/ and bench/, and the '#' comments of their Python, shell and meson
files; picks the words that name a .c, .h, .py or .sh file or a path under
src/, render/, tests/ or bench/, and checks each: a path (with a '/')
against the tree (as written, under src/ or render/ the way includes name
them, or relative to the citing file), a bare name against the names of
the tree's files and EXTERNAL (files of other projects).  A C file's
opening comment "/* name — ..." names the file itself.  Prints TAP: one
test per file that cites something, naming what does not exist.
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..'))
DIRS = ('src', 'render', 'tests', 'bench')
# Files of other projects that comments cite by name.
EXTERNAL = {'_cm_listed.py'}
SKIP = ('tests/golden/', 'tests/data/', 'tests/fuzz/corpus')
TITLE = re.compile(r'/\* ([\w.-]+) \u2014 ')
# Opening comments that name the program, not the file.
PROGRAM = {'pendulum'}
NAME = re.compile(r'(?<![\w./<-])((?:[\w.-]+/)*[\w-]+\.(?:[ch]|py|sh)(?![\w/-])'
                  r'|(?:src|render|tests|bench)/[\w.-]+(?:/[\w.-]+)*(?<![.,;:]))')


def tree_files():
    out = []
    for top in DIRS + ('include', 'tools', 'doc', 'assets'):
        for d, subdirs, files in os.walk(os.path.join(ROOT, top)):
            subdirs[:] = [s for s in subdirs if not s.startswith('.')]
            out += [os.path.relpath(os.path.join(d, f), ROOT) for f in files + subdirs]
    out += [f for f in os.listdir(ROOT) if os.path.isfile(os.path.join(ROOT, f))]
    return out


def comments(path, text):
    if path.endswith(('.c', '.h')):
        # Strings first, so that a "//" or "/*" inside one is not a comment.
        pat = re.compile(r'"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'|/\*.*?\*/|//[^\n]*', re.S)
        return [m.group(0) for m in pat.finditer(text) if m.group(0)[0] == '/']
    return [m.group(1) for m in re.finditer(r'(?:^|\s)#([^\n]*)', text)]


def main():
    files = tree_files()
    have = set(files)
    base = {os.path.basename(f) for f in files} | EXTERNAL
    n = 0
    bad = 0
    for path in sorted(files):
        if not path.startswith(tuple(d + '/' for d in DIRS)) or path.startswith(SKIP):
            continue
        if not path.endswith(('.c', '.h', '.py', '.sh')) and os.path.basename(path) != 'meson.build':
            continue
        try:
            text = open(os.path.join(ROOT, path), encoding='utf-8').read()
        except (UnicodeDecodeError, OSError):
            continue
        missing = []
        cited = 0
        for c in comments(path, text):
            for m in NAME.finditer(c):
                name = m.group(1)
                cited += 1
                if '/' in name:
                    here = os.path.normpath(os.path.join(os.path.dirname(path), name))
                    ok = any(p in have for p in (name, 'src/' + name, 'render/' + name, here))
                else:
                    ok = name in base
                if not ok and name not in missing:
                    missing.append(name)
        title = TITLE.match(text) if path.endswith(('.c', '.h')) else None
        if title:
            cited += 1
            stem = os.path.basename(path)
            if title.group(1) not in (stem, os.path.splitext(stem)[0]) and title.group(1) not in PROGRAM:
                missing.append('"%s" in its opening line (the file is %s)' % (title.group(1), stem))
        if not cited:
            continue
        n += 1
        if missing:
            bad += 1
            print('not ok %d - %s cites what does not exist: %s' % (n, path, ', '.join(missing)))
        else:
            print('ok %d - %s cites only files that exist' % (n, path))
    print('1..%d' % n)
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
