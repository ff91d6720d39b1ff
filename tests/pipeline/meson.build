# --- the pipeline: library call, output directory, animation driver, whole runs ----
test('t6001-pipeline', executable('t6001-pipeline', 't6001-pipeline.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'pipeline')
# the directory contract (issue #12: directory ownership)
test('t6002-outdir', executable('t6002-outdir', 't6002-outdir.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 60, suite: 'pipeline')
# the frame pipeline and the stage need the overlay (plots) and animate.c
foreach t : ['t6003-frame-times', 't6004-animate']
  test(t, executable(t, t + '.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
       protocol: 'tap', env: test_env, timeout: 120, suite: 'pipeline')
endforeach
golden_env = test_env
golden_env.set('PD_GOLDEN_REPORT', meson.project_build_root() / 'tests' / 'golden-report')
test('t6101-golden', find_program('t6101-golden.sh'), protocol: 'tap', env: golden_env,
     timeout: 300, depends: pendulum_exe, suite: 'pipeline')
test('t6102-determinism', find_program('t6102-determinism.sh'), protocol: 'tap', env: test_env,
     timeout: 600, depends: pendulum_exe, is_parallel: false, suite: 'pipeline')
test('t6103-faults', find_program('t6103-faults.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'pipeline')
