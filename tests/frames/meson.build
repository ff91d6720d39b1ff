# --- animation frames (render/frames) ----------------------------------------------
# scene, overlay and the discs are render/ alone; the frame pipeline takes pd_dep.
test('t6301-scene', executable('t6301-scene', 't6301-scene.c', dependencies: [pdr_test_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'frames')
test('t6302-frames', executable('t6302-frames', 't6302-frames.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'frames')
test('t6303-overlay', executable('t6303-overlay', 't6303-overlay.c',
                                 dependencies: [pdr_test_dep, xml_dep, test_lib_dep], c_args: plot_test_args),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'frames')
test('t6304-mass-discs', executable('t6304-mass-discs', 't6304-mass-discs.c',
                                    dependencies: [pdr_test_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, depends: pendulum_exe, suite: 'frames')
