# --- sweeps (src/sweep, src/cli/cmd_sweep.c) ------------------------------------------
test('t7101-sweep', executable('t7101-sweep', 't7101-sweep.c', dependencies: [pd_dep, m_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 120, suite: 'sweep')
test('t7201-sweep-cli', find_program('t7201-sweep-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'sweep')
# A real one-node Slurm (slurm-wlm, munge) running assets/slurm/sweep.sbatch.
test('t7202-slurm', find_program('t7202-slurm.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, is_parallel: false, suite: 'sweep')
# The build id in the outputs; no resume or merge across builds (issue #23).
test('t7203-build-id', find_program('t7203-build-id.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'sweep')
# Output errors, tampered journals and shards, sizes up front (issue #23).
test('t7204-sweep-reliability', find_program('t7204-sweep-reliability.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'sweep')
