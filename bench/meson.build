# `meson test --benchmark -C build` runs these; they print tables, they do not assert speed.

# --- animation -------------------------------------------------------------------
# Needs render/overlay.c (plots branch).
if get_option('overlay_stub') or import('fs').exists(meson.project_source_root() / 'render/overlay.c')
  benchmark('bench_frames', executable('bench_frames', 'bench_frames.c',
                                       dependencies: [pdr_dep, m_dep]),
            timeout: 300)
endif
