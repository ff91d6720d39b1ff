# --- the tangent dynamics: forward sensitivities, Lyapunov exponents, FTLE (issue 19) ---
test('t7503-tangent', executable('t7503-tangent', 't7503-tangent.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'analysis')
foreach t : ['t7501-sens-fd', 't7502-lyapunov-minimal']
  test(t, find_program(t + '.py'), protocol: 'tap', env: test_env,
       timeout: 600, depends: pendulum_exe, suite: 'analysis')
endforeach
test('t7504-analysis-cli', find_program('t7504-analysis-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'analysis')
