# --- analysis: phase portraits, Poincaré sections, spectra (issue 19) ----------
foreach t : ['t7001-spectrum-modes', 't7002-poincare', 't7003-analysis-input', 't7004-ensemble']
  test(t, find_program(t + '.sh'), protocol: 'tap', env: test_env,
       timeout: 300, depends: pendulum_exe, suite: 'analysis')
endforeach
