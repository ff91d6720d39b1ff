# --- the house: layers, includes, headers (tools/layers) ---------------------------
test('t0001-layers', python3, args: [files('t0001-layers.py'), meson.project_build_root()],
     protocol: 'tap', env: test_env, timeout: 300, suite: 'house')
