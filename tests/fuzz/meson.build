# libFuzzer targets: CC=clang meson setup build-fuzz -Dfuzz=true
# Each links only the code it fuzzes, compiled again here with coverage
# instrumentation and the sanitizers.
if cc.get_id() != 'clang'
  error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true')
endif
fuzz_flags = ['-fsanitize=fuzzer,address,undefined', '-fno-sanitize-recover=all']
fuzz_lib_flags = ['-fsanitize=fuzzer-no-link,address,undefined', '-fno-sanitize-recover=all', '-g']

# (the scenario layer names the model's parameters: src/model is pure, so it
# is compiled here too)
fuzz_scenario_lib = static_library('pd_scenario_fuzz', pd_scenario_sources + pd_model_sources, seed_ini_c,
  include_directories: layer_inc['src/scenario'], implicit_include_directories: false,
  c_args: fuzz_lib_flags,
  dependencies: [inih_dep, jsonc_dep, m_dep])
fuzz_scenario = executable('fuzz_scenario', 'fuzz_scenario.c',
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  link_with: fuzz_scenario_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: [inih_dep, jsonc_dep, m_dep])

# PNG loader (pngio.c) with the compare core's hash and metrics: render/io
# and render/compare's core from their own source lists (so the fuzzer
# cannot drift from the libraries), no codecs.
fuzz_png_lib = static_library('pdr_png_fuzz', pdr_io_src + pdr_compare_src + files('fuzz_codecs_none.c'),
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  c_args: fuzz_lib_flags,
  dependencies: pdr_io_ext + pdr_compare_ext)
fuzz_png = executable('fuzz_png', 'fuzz_png.c',
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  link_with: fuzz_png_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: pdr_io_ext + pdr_compare_ext)

# Video reader (video_read.c) on libavformat / libavcodec / libswscale.
fuzz_video_lib = static_library('pdv_read_fuzz', files('../../render/video/video_read.c'),
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  c_args: fuzz_lib_flags,
  dependencies: [avcodec_dep, avformat_dep, avutil_dep, swscale_dep])
fuzz_video = executable('fuzz_video', 'fuzz_video.c',
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  link_with: fuzz_video_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: [avcodec_dep, avformat_dep, avutil_dep, swscale_dep])

# What a sweep reads back (issue 23): the definition, journal rows, shard
# metadata.  src/sweep compiled here with coverage; the pipeline below it
# from the project's own libraries.
fuzz_sweep_lib = static_library('pd_sweep_fuzz', files('../../src/sweep/sweep_def.c', '../../src/sweep/sweep_pool.c',
                                                       '../../src/sweep/sweep_table.c'),
  include_directories: layer_inc['src/sweep'], implicit_include_directories: false,
  c_args: fuzz_lib_flags,
  dependencies: [pd_pipeline_dep, inih_dep])
fuzz_sweep = executable('fuzz_sweep', 'fuzz_sweep.c',
  include_directories: layer_inc['src/sweep'], implicit_include_directories: false,
  link_with: fuzz_sweep_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: [pd_pipeline_dep, inih_dep, jsonc_dep])

# The data readers of compare (CSV, NPZ, JSON, the manifest's data lines) and
# the engine: the same library as fuzz_png (render/io and render/compare's
# core from their own source lists, pdr_compare_src including the data files).
fuzz_data = executable('fuzz_data', 'fuzz_data.c',
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  link_with: fuzz_png_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: pdr_io_ext + pdr_compare_ext)

# Environment fingerprints (compare_env.c: summary.json, environment.json) on
# the compare core built above.
fuzz_env = executable('fuzz_env', 'fuzz_env.c',
  include_directories: layer_inc['tests'], implicit_include_directories: false,
  link_with: fuzz_png_lib,
  c_args: fuzz_flags + ['-g'],
  link_args: fuzz_flags,
  dependencies: pdr_io_ext + pdr_compare_ext)
