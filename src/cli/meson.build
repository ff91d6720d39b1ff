# cli: the process — argv, environment, signals, stdout/stderr, exit codes.
pd_cli_lib = static_library('pd_cli',
  files('cli.c', 'font.c', 'cmd_compare.c', 'cmd_compare_calibrate.c', 'cmd_plot.c', 'cmd_run.c', 'cmd_scenario.c', 'cmd_study.c', 'cmd_sweep.c'),
  include_directories: layer_inc['src/cli'], implicit_include_directories: false,
  dependencies: [pd_sweep_dep, pd_study_dep, pdr_dep])
pd_cli_dep = declare_dependency(link_with: pd_cli_lib, dependencies: [pd_sweep_dep, pd_study_dep, pdr_dep])

# Everything of src/ and render/ for the tests and benchmarks, which see every
# folder (tools/layers' row "tests").
pd_dep = declare_dependency(include_directories: layer_inc['tests'], dependencies: pd_cli_dep)
pd_scenario_test_dep = declare_dependency(include_directories: layer_inc['tests'], dependencies: pd_scenario_dep)
pdr_test_dep = declare_dependency(include_directories: layer_inc['tests'], dependencies: pdr_dep)
pdc_core_dep = declare_dependency(include_directories: layer_inc['tests'],
                                  dependencies: [pdr_io_dep, pdr_compare_dep])

# Fast start: `pendulum` is a light launcher (libc, libpng, json-c, nettle,
# zlib, libdeflate) that runs --version and compare itself and loads everything else,
# main.c included, from pendulum-full.so beside it (build tree) or in
# libdir/pendulum (installed).
# The module exports the launcher's decoders (pdc_codecs_builtin, looked up
# with dlsym by codecs_dl.c), which nothing in it calls: linked whole.
pendulum_module = shared_module('pendulum-full', 'main.c',
  include_directories: layer_inc['src/cli'], implicit_include_directories: false,
  dependencies: pd_cli_dep, link_whole: pdr_codecs_lib,
  name_prefix: '', install: true, install_dir: get_option('libdir') / 'pendulum')
pendulum_exe = executable('pendulum', 'launcher.c', 'cli.c', 'cmd_compare.c', 'cmd_compare_calibrate.c', 'module_path.c', 'codecs_dl.c',
  include_directories: layer_inc['src/cli'], implicit_include_directories: false,
  link_with: pd_build_id_lib,
  dependencies: [pdr_io_dep, pdr_compare_dep, dl_dep], install: true)

# SVG and PDF decoders alone (render/compare/compare_codecs_vector.c), which
# codecs_dl.c loads for a vector pair instead of the full module (issue 20).
pendulum_vector_module = shared_module('pendulum-vector',
  link_whole: pdr_vector_codecs_lib, dependencies: [pdr_io_dep] + pdr_codecs_ext,
  name_prefix: '', install: true, install_dir: get_option('libdir') / 'pendulum')
