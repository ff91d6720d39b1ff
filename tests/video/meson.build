# --- video (render/video), the default run's video, [animation] formats ------------
test('t6601-video', executable('t6601-video', 't6601-video.c', dependencies: [pdr_test_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'video')
test('t6602-default-video', executable('t6602-default-video', 't6602-default-video.c',
                                       dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 300, depends: pendulum_exe, suite: 'video')
test('t6603-anim-formats', executable('t6603-anim-formats', 't6603-anim-formats.c',
                                      dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 300, depends: pendulum_exe, suite: 'video')
