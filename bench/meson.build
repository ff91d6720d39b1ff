# `meson test --benchmark -C build --verbose` runs these; they print tables, they do not assert speed.

# --- run ------------------------------------------------------------------------
# IDA's settings, then every formulation and method (bench_formulations.c, issue #9)
bench_run = executable('bench_run', 'bench_run.c', 'bench_formulations.c', dependencies: pd_dep,
                       include_directories: include_directories('../tests/lib'))
benchmark('run', bench_run, env: test_env, timeout: 900)


# --- compare ----------------------------------------------------------------------
benchmark('bench_compare', executable('bench_compare', 'bench_compare.c', dependencies: pdr_test_dep),
          timeout: 300)


# --- start: the light launcher's short commands -------------------------------
benchmark('bench_start', executable('bench_start', 'bench_start.c', dependencies: pdc_core_dep),
          args: [pendulum_exe], timeout: 300)


# --- figures ----------------------------------------------------------------------
benchmark('bench_figures', executable('bench_figures', 'bench_figures.c', dependencies: pd_dep),
          timeout: 300)


# --- frames -----------------------------------------------------------------------
benchmark('bench_frames', executable('bench_frames', 'bench_frames.c',
                                     dependencies: [pdr_test_dep, m_dep]),
          timeout: 300)


# --- sweep (the 100 x 100 flip map) ---------------------------------------------------
bench_sweep = executable('bench_sweep', 'bench_sweep.c', dependencies: pd_dep)
benchmark('bench_sweep', bench_sweep, env: test_env, timeout: 900)
# The FTLE map (issue 19): the same grid, each run with its tangent dynamics.
ftle_env = environment({'PD_SOURCE_ROOT': meson.project_source_root(),
                        'PD_BENCH_SWEEP_FILE': 'ftle_map.ini'})
benchmark('bench_sweep_ftle', bench_sweep, env: ftle_env, timeout: 900)
# --- data files (issue #12) ------------------------------------------------------------
benchmark('bench_data', executable('bench_data', 'bench_data.c', dependencies: [pd_dep, m_dep]),
          timeout: 300)
# --- the ensemble animation: 100 chains x 151 frames (issue 19) --------------------
benchmark('bench_ensemble', find_program('bench_ensemble.sh'), env: test_env, depends: pendulum_module,
          timeout: 300)


# --- compare against odiff: two 4000 x 3000 PNG pairs with a diff image (issue 20) ------
benchmark('bench_compare_big', executable('bench_compare_big', 'bench_compare_big.c',
                                          dependencies: [pdr_test_dep, m_dep]),
          args: [pendulum_exe], timeout: 900)
