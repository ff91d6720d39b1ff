# --- the run (IDA, CVODE, ARKODE), formulations (issue #9), bounds (issue #14) -----
test('t3001-run', executable('t3001-run', 't3001-run.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'solver')
test('t3002-formulations', executable('t3002-formulations', 't3002-formulations.c',
                                      dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 300, suite: 'solver')
# IDA's structured linear solver for long chains (linsol_chain.c)
test('t3003-linsol-chain', executable('t3003-linsol-chain', 't3003-linsol-chain.c',
                                      dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, suite: 'solver')
# energy balance and the absolute data columns (issue #12)
test('t3004-energy-balance', executable('t3004-energy-balance', 't3004-energy-balance.c',
                                        dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'solver')
test('t3005-run-bounds', executable('t3005-run-bounds', 't3005-run-bounds.c',
                                    dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'solver')
