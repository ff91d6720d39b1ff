# --- the command line end to end: `pendulum run`, rough edges, the launcher,
# --- install (issue #13), reliability (issue #14) -----------------------------------
test('t9101-run-cli', find_program('t9101-run-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'cli')
test('t9102-cli-edges', find_program('t9102-cli-edges.sh'), protocol: 'tap', env: test_env, timeout: 300,
     depends: pendulum_exe, suite: 'cli')
test('t9103-launcher', find_program('t9103-launcher.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: [pendulum_exe, pendulum_module], suite: 'cli')
install_env = test_env
install_env.set('PD_MESON', find_program('meson').full_path())
install_env.set('PD_BUILD_ROOT', meson.project_build_root())
install_env.set('PD_PREFIX', get_option('prefix'))
test('t9104-install', find_program('t9104-install.sh'), protocol: 'tap', env: install_env,
     timeout: 300, depends: [pendulum_exe, man_pendulum, man_scenario], suite: 'cli')
test('t9105-reliability', find_program('t9105-reliability.sh'), protocol: 'tap', env: test_env,
     timeout: 600, depends: pendulum_exe, is_parallel: false, suite: 'cli')
# one exit table: every command driven into every class (src/cli/cli.h)
test('t9106-exit-codes', find_program('t9106-exit-codes.sh'), protocol: 'tap', env: test_env,
     timeout: 600, depends: [pendulum_exe, pendulum_module], suite: 'cli')
# one command context: the font (PENDULUM_FONT_FILE, its fallback) for every command that draws
test('t9107-font', find_program('t9107-font.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: [pendulum_exe, pendulum_module], suite: 'cli')
# no silent values: masks, pixel budgets, manifest lines, hash libraries, angles (issue #23, class 5)
test('t9108-no-silent-values', find_program('t9108-no-silent-values.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: [pendulum_exe, pendulum_module], suite: 'cli')
# allocation failures under an address-space limit: an exit with the reason, never a crash (issue #23, class 3)
test('t9109-address-space', find_program('t9109-address-space.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: [pendulum_exe, pendulum_module], suite: 'cli', is_parallel: false)
