# --- compare (render/compare, `pendulum compare`) -------------------------------------
# compare_cli is `pendulum compare` on its own, until src/cli/main.c dispatches to it.
compare_cli = executable('compare_cli', 'compare_cli.c', dependencies: pd_dep)
foreach t : ['t8001-compare', 't8002-features', 't8003-video-pairs', 't8083-align']
  test(t, executable(t, t + '.c', dependencies: [pd_dep, test_lib_dep]),
       protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
endforeach
# Opens the HTML report in headless Chromium (TAP SKIP when it is missing).
test('t8004-report', executable('t8004-report', 't8004-report.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 300, suite: 'compare')
test('t8005-compare-cli', executable('t8005-compare-cli', 't8005-compare-cli.c', dependencies: [pd_dep, test_lib_dep]),
     args: [compare_cli], protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
# The RMS against matplotlib's compare_images() (TAP SKIP without python3-matplotlib).
test('t8006-matplotlib', python3, args: [files('t8006-matplotlib.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
# Verdicts and RMS against pytest-mpl's on its own baselines (TAP SKIP without it).
test('t8007-pytest-mpl', python3, args: [files('t8007-pytest-mpl.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 300, suite: 'compare')
# JUnit XML through junitparser and against tests/junit.xsd (TAP SKIP without them).
test('t8008-junit', python3, args: [files('t8008-junit.py'), compare_cli, files('../junit.xsd')],
     protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
# Outputs never damage what they point at: devices, FIFOs, symlinks, outputs inside the inputs, escaped names.
test('t8009-safe-outputs', find_program('t8009-safe-outputs.sh'), protocol: 'tap', env: test_env,
     timeout: 120, suite: 'compare')
# --generate writes baselines elsewhere: the verdict stands (issue 23)
test('t8010-generate-verdict', find_program('t8010-generate-verdict.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'compare')
# issue 20: the peers' own answers, the peers run (TAP SKIP without them; CI=true fails instead)
test('t8060-pixelmatch', python3, args: [files('t8060-pixelmatch.py'), compare_cli, meson.project_source_root() / 'tests/peers/pixelmatch'],
     protocol: 'tap', env: test_env, timeout: 300, suite: 'compare')
test('t8061-png-readers', python3, args: [files('t8061-png-readers.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
test('t8062-ssim-ffmpeg', python3, args: [files('t8062-ssim-ffmpeg.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 300, suite: 'compare')
test('t8063-regions', python3, args: [files('t8063-regions.py'), compare_cli],
     protocol: 'tap', env: test_env, timeout: 120, suite: 'compare')
# Numbers: CSV, NPZ and JSON compared value by value, rules, grids, reports (issue 21)
foreach t : ['t8020-data', 't8021-numdiff', 't8022-calibrate', 't8023-hostile-data']
  test(t, find_program(t + '.sh'), protocol: 'tap', env: test_env, timeout: 180, depends: pendulum_exe,
       suite: 'compare')
endforeach
# The environment beside the goldens and accepting one change (issue 21)
test('t8040-env-reports', find_program('t8040-env-reports.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'compare')
test('t8041-only', find_program('t8041-only.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'compare')
test('t8042-github', find_program('t8042-github.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: pendulum_exe, suite: 'compare')
test('t8043-env-unit', executable('t8043-env-unit', 't8043-env-unit.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 60, suite: 'compare')
# SVG rasterization against rsvg-convert on the W3C SVG 1.1 suite and sizes in percent (issue 20).
test('t8080-svg-rsvg', executable('t8080-svg-rsvg', 't8080-svg-rsvg.c', dependencies: [pd_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, timeout: 600, suite: 'compare')
# Videos made by ffmpeg with frames dropped, duplicated, inserted, offset: the edit named, the aligned frames compared (issue 20).
test('t8081-video-align', find_program('t8081-video-align.sh'), protocol: 'tap', env: test_env,
     timeout: 400, depends: pendulum_exe, suite: 'compare')
# GIF, APNG (.apng and .png with acTL) and WebM frame by frame against ffmpeg's own decoding (issues 20, 23).
test('t8082-animated-formats', find_program('t8082-animated-formats.sh'), protocol: 'tap', env: test_env,
     timeout: 400, depends: pendulum_exe, suite: 'compare')
# SVG / PDF pairs load pendulum-vector.so, not the full module (issue 20)
test('t8011-vector-module', find_program('t8011-vector-module.sh'), protocol: 'tap', env: test_env,
     timeout: 120, depends: [pendulum_exe, pendulum_module, pendulum_vector_module], suite: 'compare')
# -j N: a directory's pairs decoded on N threads, output byte-identical to -j 1 (issue 20)
test('t8100-jobs', find_program('t8100-jobs.sh'), protocol: 'tap', env: test_env,
     timeout: 300, depends: pendulum_exe, suite: 'compare')
