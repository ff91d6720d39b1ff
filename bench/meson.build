# `meson test --benchmark -C build` runs these; they print tables, they do not assert speed.

bench_run = executable('bench_run', 'bench_run.c', dependencies: pd_dep,
                       include_directories: include_directories('../tests'))
benchmark('run', bench_run, env: test_env, timeout: 600)
