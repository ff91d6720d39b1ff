# --- scenario, and `pendulum scenario` ----------------------------------------------
test('t2001-scenario', executable('t2001-scenario', 't2001-scenario.c',
                                  dependencies: [pd_scenario_test_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, suite: 'scenario')
test('t2101-scenario-cli', find_program('t2101-scenario-cli.sh'), protocol: 'tap', env: test_env, timeout: 300,
     depends: pendulum_exe, suite: 'scenario')
# Overrides replace the other form of a link's start at a later layer (issue #23).
test('t2102-override-layers', find_program('t2102-override-layers.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'scenario')
