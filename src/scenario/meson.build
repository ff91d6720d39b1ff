# scenario: settings in — lifetime and slot store, key table, value parsers,
# text and messages, reading (INI, --set), checks and resolution, JSON.  The
# fuzzer builds an instrumented copy from the same sources (tests/fuzz).
seed_ini_c = custom_target('seed_ini.c',
  input: files('../../assets/scenarios/seed.ini'),
  output: 'seed_ini.c',
  command: [python3, files('embed_text.py'), '@INPUT@', '@OUTPUT@', 'pd_seed_ini'])
pd_scenario_sources = files('scenario.c', 'scenario_keys.c', 'scenario_values.c', 'scenario_text.c',
  'scenario_read.c', 'scenario_finish.c', 'scenario_json.c',
  'scenario_analysis.c')
pd_scenario_lib = static_library('pd_scenario', pd_scenario_sources + [seed_ini_c],
  include_directories: layer_inc['src/scenario'], implicit_include_directories: false,
  dependencies: [pd_model_dep, inih_dep, jsonc_dep, m_dep])
pd_scenario_dep = declare_dependency(link_with: pd_scenario_lib, dependencies: [pd_model_dep, inih_dep, jsonc_dep, m_dep])
