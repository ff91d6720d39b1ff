#!/usr/bin/env python3
"""build_id.py SOURCE_ROOT VERSION — the build's identity, one line, for
meson's vcs_tag() (src/data/build_id.c.in).

In a git checkout: VERSION-g<commit, 12 hex>, and when tracked files differ
from the commit or untracked files exist, -dirty-<8 hex of the diff and
those files>, so two builds of different uncommitted edits differ too.  Outside git (a tarball): VERSION-src-<12 hex
of a SHA-256 over the sources' paths and contents>.  Never fails: with no
git and no sources, VERSION-unknown."""
import hashlib, os, subprocess, sys

root, version = sys.argv[1:3]

def git(*args):
    return subprocess.run(['git', '-C', root] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, check=True).stdout

def from_git():
    # the source root itself must be the top of the checkout, not a tarball
    # unpacked inside some other repository
    top = git('rev-parse', '--show-toplevel').decode().strip()
    if os.path.realpath(top) != os.path.realpath(root):
        raise RuntimeError('not the top of a checkout')
    commit = git('rev-parse', '--short=12', 'HEAD').decode().strip()
    ident = '%s-g%s' % (version, commit)
    h = hashlib.sha256(git('diff', 'HEAD', '--no-ext-diff', '--binary'))
    dirty = h.digest() != hashlib.sha256(b'').digest()
    # new files not yet added (and not ignored) change the build too
    for f in sorted(git('ls-files', '-z', '--others', '--exclude-standard').split(b'\0')):
        p = os.path.join(root, f.decode())
        if f and os.path.isfile(p):
            dirty = True
            h.update(f + b'\0')
            with open(p, 'rb') as fh:
                h.update(fh.read())
    if dirty:
        ident += '-dirty-' + h.hexdigest()[:8]
    return ident

def from_sources():
    h = hashlib.sha256()
    n = 0
    for top in ('meson.build', 'meson_options.txt', 'src', 'render', 'tools'):
        p = os.path.join(root, top)
        files = [p] if os.path.isfile(p) else sorted(
            os.path.join(d, f) for d, _, fs in os.walk(p) for f in fs)
        for f in sorted(files):
            h.update(os.path.relpath(f, root).encode() + b'\0')
            with open(f, 'rb') as fh:
                h.update(fh.read())
            n += 1
    if not n:
        raise RuntimeError('no sources')
    return '%s-src-%s' % (version, h.hexdigest()[:12])

for way in (from_git, from_sources):
    try:
        print(way())
        break
    except Exception:
        continue
else:
    print('%s-unknown' % version)
