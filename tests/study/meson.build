# --- `pendulum study` (src/study, issue #9) -----------------------------------------
test('t7601-study-cli', find_program('t7601-study-cli.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'study')
