#!/usr/bin/env python3
"""include_views.py SOURCE_ROOT VIEWS_DIR CONFIG_H — one include directory per layer.

For every row of tools/layers it makes VIEWS_DIR/<folder with '-' for '/'>
holding one symbolic link per folder the layer may include (its row, closed
over the rows it names), named as includes spell it ("model" -> src/model), plus
pd_error.h and pd_config.h for the layers of src/.  A library compiled with
only its view cannot reach a folder its row does not name: the include fails
to compile.  Prints "FOLDER VIEW" a line for meson, VIEW relative to
VIEWS_DIR."""
import os, sys

root, views, config_h = sys.argv[1:4]
rows = {}
for line in open(os.path.join(root, 'tools', 'layers')):
    line = line.split('#', 1)[0].split()
    if line:
        rows[line[0]] = line[1:]

def closure(folder, seen=None):
    seen = set() if seen is None else seen
    for dep in rows.get(folder, []):
        if dep not in seen:
            seen.add(dep)
            closure(dep, seen)
    return seen

for folder in rows:
    view = os.path.join(views, folder.replace('/', '-'))
    os.makedirs(view, exist_ok=True)
    want = {}
    # tests see every folder: the row names cli, which names everything
    for f in sorted(closure(folder) | ({folder} if folder != 'tests' else set())):
        want[os.path.basename(f)] = os.path.join(root, f)
    if folder.startswith('src/') or folder == 'tests':
        want['pd_error.h'] = os.path.join(root, 'src', 'pd_error.h')
        want['pd_config.h'] = config_h
    for name in os.listdir(view):
        if name not in want or os.readlink(os.path.join(view, name)) != want[name]:
            os.remove(os.path.join(view, name))
    for name, target in want.items():
        link = os.path.join(view, name)
        if not os.path.lexists(link):
            os.symlink(target, link)
    print(folder, os.path.basename(view))
