# Every test speaks TAP; the reference data live outside the repository's
# src tree, in tests/reference (copied from the shared reference set).
# The tests mirror the tree: tests/<folder>/ holds the tests of src/<folder>
# or render/<folder>, as one meson suite of that name (tests/README.md).
test_env = environment()
test_env.set('PD_TEST_DATA', meson.current_source_dir() / 'reference')
test_env.set('PD_SOURCE_ROOT', meson.project_source_root())
test_env.set('PD_PENDULUM', pendulum_exe.full_path())
test_env.set('LSAN_OPTIONS', 'print_suppressions=0:suppressions=' + meson.current_source_dir() / 'lsan.supp')
test_env.set('UBSAN_OPTIONS', 'halt_on_error=1:print_stacktrace=1')

# The shared C helpers (tap.h, csv.h, figtest.h, files_util.h, compare_util.h)
# for every test program; the shell tests source lib/test-lib.sh.
test_lib_dep = declare_dependency(include_directories: include_directories('lib'))
plot_test_args = xml_dep.found() ? ['-DPD_HAVE_LIBXML2'] : []

run_target('update-golden', depends: pendulum_module, command: [find_program('golden/update_golden.sh'), pendulum_exe,
                                      meson.current_source_dir() / 'golden' / 'default'])

foreach folder : ['house', 'model', 'scenario', 'solver', 'data', 'figures', 'plot', 'io',
                  'pipeline', 'frames', 'video', 'sweep', 'study', 'compare', 'cli', 'analysis']
  subdir(folder)
endforeach

if get_option('fuzz')
  subdir('fuzz')
endif
