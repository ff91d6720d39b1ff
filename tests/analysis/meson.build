# --- the tangent dynamics: forward sensitivities, Lyapunov exponents, FTLE (issue 19) ---
test('t7503-tangent', executable('t7503-tangent', 't7503-tangent.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'analysis')
foreach t : ['t7501-sens-fd', 't7502-lyapunov-minimal']
  test(t, find_program(t + '.py'), protocol: 'tap', env: test_env,
       timeout: 600, depends: pendulum_exe, suite: 'analysis')
endforeach
test('t7504-analysis-cli', find_program('t7504-analysis-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'analysis')
# --- analysis: phase portraits, Poincaré sections, spectra (issue 19) ----------
foreach t : ['t7001-spectrum-modes', 't7002-poincare', 't7003-analysis-input', 't7004-ensemble']
  test(t, find_program(t + '.sh'), protocol: 'tap', env: test_env,
       timeout: 300, depends: pendulum_exe, suite: 'analysis')
endforeach
