# Every test speaks TAP; the reference data live outside the repository's
# src tree, in tests/data (copied from the shared reference set).
test_env = environment()
test_env.set('PD_TEST_DATA', meson.current_source_dir() / 'data')
test_env.set('PD_SOURCE_ROOT', meson.project_source_root())
test_env.set('PD_PENDULUM', pendulum_exe.full_path())
test_env.set('LSAN_OPTIONS', 'suppressions=' + meson.current_source_dir() / 'lsan.supp')
test_env.set('UBSAN_OPTIONS', 'halt_on_error=1:print_stacktrace=1')

# --- model, start, run -------------------------------------------------------
foreach t : []
  test(t, executable(t, t + '.c', dependencies: pd_dep),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach


# --- scenario ----------------------------------------------------------------


# --- figures / plots ------------------------------------------------------------


# --- animation ------------------------------------------------------------------
# Render-only tests link pdr_dep; the ones that draw a whole frame need
# render/overlay.c (plots branch) and animate.c (compiled in directly until
# pd_lib is complete).
anim_inc = include_directories('../src')
foreach t : ['test_scene', 'test_video']
  test(t, executable(t, t + '.c', dependencies: [pdr_dep, m_dep]),
       protocol: 'tap', env: test_env, timeout: 120)
endforeach
if get_option('overlay_stub') or import('fs').exists(meson.project_source_root() / 'render/overlay.c')
  foreach t : ['test_frame_times', 'test_frames', 'test_animate']
    test(t, executable(t, t + '.c', '../src/animate.c', include_directories: anim_inc,
                       dependencies: [pdr_dep, m_dep]),
         protocol: 'tap', env: test_env, timeout: 120)
  endforeach
endif


# --- compare ----------------------------------------------------------------------

