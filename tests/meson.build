# Every test speaks TAP; the reference data live outside the repository's
# src tree, in tests/data (copied from the shared reference set).
test_env = environment()
test_env.set('PD_TEST_DATA', meson.current_source_dir() / 'data')
test_env.set('PD_SOURCE_ROOT', meson.project_source_root())
test_env.set('PD_PENDULUM', pendulum_exe.full_path())
test_env.set('LSAN_OPTIONS', 'print_suppressions=0:suppressions=' + meson.current_source_dir() / 'lsan.supp')
test_env.set('UBSAN_OPTIONS', 'halt_on_error=1:print_stacktrace=1')

# --- model, start, run -------------------------------------------------------
foreach t : ['test_model', 'test_start', 'test_run', 'test_pipeline']
  test(t, executable(t, t + '.c', dependencies: pd_dep),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach
test('test_cli_run', find_program('test_cli_run.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
test('test_faults', find_program('test_faults.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
test('test_default_video', executable('test_default_video', 'test_default_video.c', dependencies: pd_dep),
     protocol: 'tap', env: test_env, timeout: 300, depends: pendulum_exe)
golden_env = test_env
golden_env.set('PD_GOLDEN_REPORT', meson.current_build_dir() / 'golden-report')
test('test_golden', find_program('test_golden.sh'), protocol: 'tap', env: golden_env,
     timeout: 300, depends: pendulum_exe)
test('test_determinism', find_program('test_determinism.sh'), protocol: 'tap', env: test_env,
     timeout: 600, depends: pendulum_exe, is_parallel: false)
run_target('update-golden', depends: pendulum_module, command: [find_program('update_golden.sh'), pendulum_exe,
                                      meson.current_source_dir() / 'golden' / 'default'])


# --- scenario ----------------------------------------------------------------
test('test_scenario', executable('test_scenario', 'test_scenario.c', dependencies: pd_scenario_test_dep),
     protocol: 'tap', env: test_env)
if get_option('fuzz')
  subdir('fuzz')
endif


# --- figures / plots ------------------------------------------------------------
plot_test_args = xml_dep.found() ? ['-DPD_HAVE_LIBXML2'] : []
test('test_ticks', executable('test_ticks', 'test_ticks.c', dependencies: pdr_test_dep),
     protocol: 'tap', env: test_env)
foreach t : ['test_plot', 'test_overlay']
  test(t, executable(t, t + '.c', dependencies: [pdr_test_dep, xml_dep], c_args: plot_test_args),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach
# heatmaps, coloured lines, colorbars, colour maps (render/plot/plot_image.c, colormap.c)
test('test_plot_image', executable('test_plot_image', 'test_plot_image.c',
                                   dependencies: [pdr_test_dep, xml_dep], c_args: plot_test_args),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_figures', executable('test_figures', 'test_figures.c', dependencies: [pd_dep, xml_dep],
                                c_args: plot_test_args),
     protocol: 'tap', env: test_env, timeout: 120)


# --- animation ------------------------------------------------------------------
# scene and video are render/ alone; the frame pipeline and the stage need
# the overlay (plots) and animate.c, so they take pd_dep.
foreach t : ['test_scene', 'test_video']
  test(t, executable(t, t + '.c', dependencies: [pdr_test_dep, m_dep]),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach
foreach t : ['test_frame_times', 'test_frames', 'test_animate']
  test(t, executable(t, t + '.c', dependencies: [pd_dep, m_dep]),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach


# --- compare ----------------------------------------------------------------------

# compare_cli is `pendulum compare` on its own, until src/cli/main.c dispatches to it.
compare_cli = executable('compare_cli', 'compare_cli.c', dependencies: pd_dep)
# The RMS against matplotlib's compare_images() (TAP SKIP without python3-matplotlib).
test('compare_matplotlib', python3, args: [files('compare_matplotlib.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 120)
# Verdicts and RMS against pytest-mpl's on its own baselines (TAP SKIP without it).
test('compare_pytest_mpl', python3, args: [files('compare_pytest_mpl.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 300)
test('test_launcher', find_program('test_launcher.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: [pendulum_exe, pendulum_module])
# JUnit XML through junitparser and against tests/junit.xsd (TAP SKIP without them).
test('compare_junit', python3, args: [files('compare_junit.py'), compare_cli, files('junit.xsd')],
     protocol: 'tap', env: test_env, timeout: 120)
# Opens the HTML report in headless Chromium (TAP SKIP when it is missing).
test('test_compare_report', executable('test_compare_report', 'test_compare_report.c',
                                       dependencies: pd_dep),
     protocol: 'tap', env: test_env, timeout: 300)
test('test_compare_cli', executable('test_compare_cli', 'test_compare_cli.c', dependencies: pd_dep),
     args: [compare_cli], protocol: 'tap', env: test_env, timeout: 120)
foreach t : ['test_compare', 'test_compare_video', 'test_compare_features']
  test(t, executable(t, t + '.c', dependencies: pd_dep),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach


# --- install, man pages, pendulum scenario, completion (issue #13) -------------------
install_env = test_env
install_env.set('PD_MESON', find_program('meson').full_path())
install_env.set('PD_BUILD_ROOT', meson.project_build_root())
install_env.set('PD_PREFIX', get_option('prefix'))
test('test_install', find_program('test_install.sh'), protocol: 'tap', env: install_env,
     timeout: 300, depends: [pendulum_exe, man_pendulum, man_scenario])
# The summary page read back with poppler (libpoppler-glib-dev, a test package).
poppler_dep = dependency('poppler-glib', required: false)
if poppler_dep.found()
  test('test_report_layout', executable('test_report_layout', 'test_report_layout.c',
                                        dependencies: [poppler_dep, jsonc_dep, m_dep]),
       protocol: 'tap', env: test_env, timeout: 120, depends: pendulum_exe)
else
  test('test_report_layout', python3, args: ['-c', 'print("1..0 # SKIP poppler-glib not found (package libpoppler-glib-dev)")'],
       protocol: 'tap')
endif
foreach t : ['test_scenario_cli', 'test_cli_edges']
  test(t, find_program(t + '.sh'), protocol: 'tap', env: test_env, timeout: 300,
       depends: pendulum_exe)
endforeach
# --- sweeps (src/sweep*.c, cmd_sweep.c) --------------------------------------------
test('test_sweep', executable('test_sweep', 'test_sweep.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_sweep_cli', find_program('test_sweep_cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
# A real one-node Slurm (slurm-wlm, munge) running assets/slurm/sweep.sbatch.
test('test_slurm', find_program('test_slurm.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, is_parallel: false)
# --- formulations (issue #9) --------------------------------------------------------
test('test_formulations', executable('test_formulations', 'test_formulations.c', dependencies: pd_dep),
     protocol: 'tap', env: test_env, timeout: 300)
# IDA's structured linear solver for long chains (linsol_chain.c)
test('test_linsol_chain', executable('test_linsol_chain', 'test_linsol_chain.c', dependencies: pd_dep),
     protocol: 'tap', env: test_env)
test('test_study', find_program('test_study.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
# --- energy balance and data columns (issue #12) -------------------------------
test('test_energy_balance', executable('test_energy_balance', 'test_energy_balance.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_run_outputs', find_program('test_run_outputs.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
test('test_anim_formats', executable('test_anim_formats', 'test_anim_formats.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 300, depends: pendulum_exe)
test('test_mass_discs', executable('test_mass_discs', 'test_mass_discs.c', dependencies: [pdr_test_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120, depends: pendulum_exe)
test('test_figure_path', executable('test_figure_path', 'test_figure_path.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_cmd_plot', find_program('test_cmd_plot.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
test('test_fmt17', executable('test_fmt17', 'test_fmt17.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_data_files', find_program('test_data_files.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe)
# --- reliability (issue #14, #12: directory ownership) ---------------------------
test('test_reliability', find_program('test_reliability.sh'), protocol: 'tap', env: test_env,
     timeout: 600, depends: pendulum_exe, is_parallel: false)
test('test_outdir', executable('test_outdir', 'test_outdir.c', dependencies: pd_dep),
     protocol: 'tap', env: test_env, timeout: 60)
test('test_run_bounds', executable('test_run_bounds', 'test_run_bounds.c', dependencies: [pd_dep, m_dep]),
     protocol: 'tap', env: test_env, timeout: 120)
test('test_png_fast', executable('test_png_fast', 'test_png_fast.c', dependencies: [pdr_test_dep]),
     protocol: 'tap', env: test_env)


# --- the house: layers, includes, headers (tools/layers) ---------------------------
test('test_layers', python3, args: [files('test_layers.py'), meson.project_build_root()],
     protocol: 'tap', env: test_env, timeout: 300)

# Every file a comment cites exists (src/, render/, tests/, bench/).
test('test_cited_files', python3, args: [files('test_cited_files.py'), meson.project_source_root()],
     protocol: 'tap')
