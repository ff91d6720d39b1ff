# `meson test --benchmark -C build` runs these; they print tables, they do not assert speed.
