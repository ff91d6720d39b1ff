# `meson test --benchmark -C build` runs these; they print tables, they do not assert speed.

# --- figures / plots ------------------------------------------------------------
benchmark('bench_figures', executable('bench_figures', 'bench_figures.c', dependencies: pd_dep),
          timeout: 300)
