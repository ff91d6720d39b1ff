# `meson test --benchmark -C build` runs these; they print tables, they do not assert speed.

# --- compare ----------------------------------------------------------------------
benchmark('bench_compare', executable('bench_compare', 'bench_compare.c', dependencies: pdr_dep),
          timeout: 300)
