# Every test speaks TAP; the reference data live outside the repository's
# src tree, in tests/data (copied from the shared reference set).
test_env = environment()
test_env.set('PD_TEST_DATA', meson.current_source_dir() / 'data')
test_env.set('PD_SOURCE_ROOT', meson.project_source_root())
test_env.set('PD_PENDULUM', pendulum_exe.full_path())
test_env.set('LSAN_OPTIONS', 'suppressions=' + meson.current_source_dir() / 'lsan.supp')
test_env.set('UBSAN_OPTIONS', 'halt_on_error=1:print_stacktrace=1')

# --- model, start, run -------------------------------------------------------
foreach t : []
  test(t, executable(t, t + '.c', dependencies: pd_dep),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach


# --- scenario ----------------------------------------------------------------


# --- figures / plots ------------------------------------------------------------
plot_test_args = xml_dep.found() ? ['-DPD_HAVE_LIBXML2'] : []
test('test_ticks', executable('test_ticks', 'test_ticks.c', dependencies: pdr_dep),
     protocol: 'tap', env: test_env)
foreach t : ['test_plot', 'test_overlay']
  test(t, executable(t, t + '.c', dependencies: [pdr_dep, xml_dep], c_args: plot_test_args),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach
test('test_figures', executable('test_figures', 'test_figures.c', dependencies: [pd_dep, xml_dep],
                                c_args: plot_test_args),
     protocol: 'tap', env: test_env, timeout: 120)


# --- animation ------------------------------------------------------------------


# --- compare ----------------------------------------------------------------------

