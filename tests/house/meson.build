# --- the house: layers, includes, headers (tools/layers) ---------------------------
test('t0001-layers', python3, args: [files('t0001-layers.py'), meson.project_build_root()],
     protocol: 'tap', env: test_env, timeout: 300, suite: 'house')
# comments cite files that exist, and each C file's opening line names it
test('t0002-cited-files', python3, args: [files('t0002-cited-files.py'), meson.project_source_root()],
     protocol: 'tap', env: test_env, suite: 'house')
