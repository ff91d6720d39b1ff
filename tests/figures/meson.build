# --- the report figures, report.pdf, `pendulum plot` -------------------------------
test('t5001-figures', executable('t5001-figures', 't5001-figures.c', dependencies: [pd_dep, xml_dep, test_lib_dep],
                                 c_args: plot_test_args),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'figures')
test('t5002-figure-path', executable('t5002-figure-path', 't5002-figure-path.c',
                                     dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'figures')
# The summary page read back with poppler (libpoppler-glib-dev, a test package).
poppler_dep = dependency('poppler-glib', required: false)
if poppler_dep.found()
  test('t5003-report-layout', executable('t5003-report-layout', 't5003-report-layout.c',
                                         dependencies: [poppler_dep, jsonc_dep, m_dep, test_lib_dep]),
       protocol: 'tap', env: test_env, timeout: 120, depends: pendulum_exe, suite: 'figures')
else
  test('t5003-report-layout', python3, args: ['-c', 'print("1..0 # SKIP poppler-glib not found (package libpoppler-glib-dev)")'],
       protocol: 'tap', suite: 'figures')
endif
test('t5101-plot-cli', find_program('t5101-plot-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'figures')
