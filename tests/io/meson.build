# --- PNG files (render/io) -------------------------------------------------------------
test('t5801-png-fast', executable('t5801-png-fast', 't5801-png-fast.c', dependencies: [pdr_test_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, suite: 'io')
test('t5802-png-read-fast', executable('t5802-png-read-fast', 't5802-png-read-fast.c',
                                       dependencies: [pdr_test_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, suite: 'io')
