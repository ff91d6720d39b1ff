python3 = find_program('python3')
seed_ini_c = custom_target('seed_ini.c',
  input: files('../assets/scenarios/seed.ini'),
  output: 'seed_ini.c',
  command: [python3, files('scenario/embed_text.py'), '@INPUT@', '@OUTPUT@', 'pd_seed_ini'])

# --- model, start, run, data -------------------------------------------------
pd_sources = files('model/model.c', 'model/start.c', 'solver/run.c', 'pipeline/pipeline.c', 'data/trajectory.c', 'data/summary.c', 'pipeline/files.c')
# formulations: the IDA family's residuals, the CVODE family (issue #9)
pd_sources += files('model/model_dae.c', 'model/model_ode.c', 'model/model_minimal.c', 'solver/run_ode.c', 'solver/run_events.c')
# long chains: IDA's linear solver from the chain's structure
pd_sources += files('solver/linsol_chain.c')


# --- reliability: output directory ownership, preflight checks ----------------
pd_sources += files('pipeline/outdir.c', 'pipeline/preflight.c')
# issue #12: exact fast %.17g for trajectory.csv, numpy .npz
pd_sources += files('data/fmt17.c', 'data/npz.c')


# --- scenario -----------------------------------------------------------------
# lifetime and slot store, key table, value parsers, text and messages,
# reading (INI, --set), checks and resolution, JSON
pd_scenario_sources = files('scenario/scenario.c', 'scenario/scenario_keys.c', 'scenario/scenario_values.c',
  'scenario/scenario_text.c', 'scenario/scenario_read.c', 'scenario/scenario_finish.c', 'scenario/scenario_json.c')
# The scenario code alone (no SUNDIALS, Cairo, ...) for its test; the
# fuzzer builds an instrumented copy from the same sources (tests/fuzz).
pd_scenario_lib = static_library('pd_scenario', pd_scenario_sources, seed_ini_c,
  include_directories: config_inc,
  dependencies: [inih_dep, jsonc_dep, m_dep])
pd_scenario_dep = declare_dependency(link_with: pd_scenario_lib,
  include_directories: [include_directories('.'), config_inc],
  dependencies: [inih_dep, jsonc_dep, m_dep])


# --- figures --------------------------------------------------------------------
pd_figure_sources = files('figures/figures.c', 'figures/figure_path.c', 'figures/report_page.c')


# --- animation -------------------------------------------------------------------
pd_anim_sources = files('pipeline/animate.c')


# --- study command (issue #9) ----------------------------------------------------
pd_study_sources = files('study/study.c', 'study/study_figures.c', 'cli/cmd_study.c')


# --- compare command ---------------------------------------------------------------
pd_compare_cmd_sources = files('cli/cmd_compare.c')


# --- scenario command ---------------------------------------------------------------
pd_scenario_cmd_sources = files('cli/cmd_scenario.c')

# --- sweeps -----------------------------------------------------------------------
# definition and expansion, worker pool, journals/table, figures; the command
pd_sweep_sources = files('sweep/sweep_def.c', 'sweep/sweep_pool.c', 'sweep/sweep_table.c', 'sweep/sweep_fig.c', 'cli/cmd_sweep.c')
# --- plot command (runs overlaid, read back from their directories) -------------------
pd_compare_cmd_sources += files('cli/cmd_plot.c', 'data/rundir.c')


pd_lib = static_library('pd',
  pd_sources + pd_scenario_sources + pd_figure_sources + pd_anim_sources
    + pd_compare_cmd_sources + pd_scenario_cmd_sources + pd_sweep_sources + pd_study_sources
    + [seed_ini_c],
  include_directories: config_inc,
  dependencies: [pdr_dep, sundials_dep, inih_dep, jsonc_dep, m_dep, zlib_dep])
pd_dep = declare_dependency(link_with: pd_lib,
  include_directories: [include_directories('.'), config_inc],
  dependencies: [pdr_dep, sundials_dep, inih_dep, jsonc_dep, m_dep, zlib_dep])

# Fast start: `pendulum` is a light launcher (libc, libpng, json-c, nettle,
# zlib) that runs --version and compare itself and loads everything else,
# main.c included, from pendulum-full.so beside it (build tree) or in
# libdir/pendulum (installed).
pendulum_module = shared_module('pendulum-full', 'cli/main.c', dependencies: pd_dep,
  name_prefix: '', install: true, install_dir: get_option('libdir') / 'pendulum')
pendulum_exe = executable('pendulum', 'cli/launcher.c', 'cli/cmd_compare.c', 'cli/module_path.c', 'cli/codecs_dl.c',
  include_directories: [include_directories('.'), config_inc],
  dependencies: [pdc_core_dep, cc.find_library('dl', required: false)], install: true)
