# libFuzzer targets: CC=clang meson setup build-fuzz -Dfuzz=true
# Each links only the code it fuzzes, compiled again here with coverage
# instrumentation and the sanitizers.
if cc.get_id() != 'clang'
  error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true')
endif
fuzz_flags = ['-fsanitize=fuzzer,address,undefined', '-fno-sanitize-recover=all']
fuzz_lib_flags = ['-fsanitize=fuzzer-no-link,address,undefined', '-fno-sanitize-recover=all', '-g']

fuzz_scenario_lib = static_library('pd_scenario_fuzz', pd_scenario_sources, seed_ini_c,
  include_directories: config_inc,
  c_args: fuzz_lib_flags,
  dependencies: [inih_dep, jsonc_dep, m_dep])
fuzz_scenario = executable('fuzz_scenario', 'fuzz_scenario.c',
  include_directories: [include_directories('../../src'), config_inc],
  link_with: fuzz_scenario_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: [inih_dep, jsonc_dep, m_dep])
