# --- data files: number text, .npz, the run's outputs (issue #12) --------------
test('t4001-fmt17', executable('t4001-fmt17', 't4001-fmt17.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'data')
foreach t : ['t4101-data-files', 't4102-run-outputs', 't4103-environment']
  test(t, find_program(t + '.sh'), protocol: 'tap', env: test_env,
       timeout: 300, depends: pendulum_exe, suite: 'data')
endforeach
