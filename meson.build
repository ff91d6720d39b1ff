project('pendulum', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>=1.0.0',
  default_options: ['c_std=gnu11', 'warning_level=2', 'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')

# Extra warnings only where the compiler knows them (dav1d style).
add_project_arguments(cc.get_supported_arguments([
  '-Wundef', '-Wshadow', '-Wmissing-prototypes', '-Wstrict-prototypes',
  '-Wpointer-arith', '-Wvla', '-Wformat=2', '-Wno-format-nonliteral',
  '-Werror=implicit-function-declaration', '-Werror=return-type',
  '-fno-math-errno',
]), language: 'c')

m_dep       = cc.find_library('m')
thread_dep  = dependency('threads')
# Debian's SUNDIALS 6 ships no pkg-config files; the ida library bundles
# nvecserial, the dense matrix and the dense linear solver.  IDAS (IDA with
# quadratures) integrates the dissipated work.
sundials_dep = declare_dependency(dependencies: [
  cc.find_library('sundials_idas'),
  cc.find_library('sundials_cvode'),
  cc.find_library('sundials_arkode'),
  cc.find_library('sundials_nvecserial'),
  cc.find_library('sundials_sunmatrixdense'),
  cc.find_library('sundials_sunlinsoldense'),
  cc.find_library('sundials_sunmatrixband'),
  cc.find_library('sundials_sunlinsolband'),
  m_dep])
inih_dep    = dependency('inih')
jsonc_dep   = dependency('json-c')
cairo_dep   = dependency('cairo')
pango_dep   = dependency('pangocairo')
fc_dep      = dependency('fontconfig')
ft_dep      = dependency('freetype2')
png_dep     = dependency('libpng')
zlib_dep    = dependency('zlib')    # CRC-32 of the .npz entries
deflate_dep = dependency('libdeflate')  # png_fast's Adler-32 and CRC-32
osmesa_dep  = dependency('osmesa')
gl_dep      = dependency('gl', required: false)
avcodec_dep  = dependency('libavcodec')
avformat_dep = dependency('libavformat')
avutil_dep   = dependency('libavutil')
swscale_dep  = dependency('libswscale')
avfilter_dep = dependency('libavfilter')   # GIF palette (palettegen/paletteuse)
xml_dep     = dependency('libxml-2.0', required: false)
# FFTW (issue 19: the angles' power spectrum); fftw3_threads for
# fftw_make_planner_thread_safe(), as sweep workers plan concurrently.
fftw_dep    = declare_dependency(dependencies: [dependency('fftw3'), cc.find_library('fftw3_threads'), thread_dep])

conf = configuration_data()
conf.set_quoted('PD_VERSION', meson.project_version())
conf.set_quoted('PD_FONT_FILE', get_option('font_file'))
# The options that change the numbers or the pixels, for the run's
# environment fingerprint (src/pipeline/environment.c).
conf.set_quoted('PD_BUILD_OPTIONS', 'buildtype=' + get_option('buildtype')
  + ' optimization=' + get_option('optimization') + ' b_ndebug=' + get_option('b_ndebug')
  + ' b_sanitize=' + get_option('b_sanitize') + ' gl_backend=' + get_option('gl_backend')
  + ' c_args=' + ' '.join(get_option('c_args')))
conf.set_quoted('PD_MODULE_NAME', 'pendulum-full.so')
conf.set_quoted('PD_VECTOR_MODULE_NAME', 'pendulum-vector.so')   # SVG / PDF decoders alone (issue 20)
conf.set_quoted('PD_MODULE_DIR', get_option('prefix') / get_option('libdir') / 'pendulum')
conf.set_quoted('PD_MODULE_DIR_REL', get_option('libdir') / 'pendulum')
# Where `meson install` puts the example scenarios (share/pendulum/scenarios).
pd_datadir = get_option('prefix') / get_option('datadir') / 'pendulum'
conf.set_quoted('PD_DATADIR', pd_datadir)
# The same relative to the prefix, for an installed tree that was moved
# (or staged with DESTDIR): <bin>/../<datadir>/pendulum.
conf.set_quoted('PD_DATADIR_REL', get_option('datadir') / 'pendulum')
configure_file(output: 'pd_config.h', configuration: conf)

# One include directory per layer (tools/layers, tools/include_views.py): a
# library is compiled with its own view alone, so an include of a folder its
# row does not name fails to compile.  implicit_include_directories is off
# on every target for the same reason.
python3 = find_program('python3')
layer_inc = {}
foreach row : run_command(python3, files('tools/include_views.py'), meson.project_source_root(),
                          meson.project_build_root() / 'include', meson.project_build_root() / 'pd_config.h',
                          check: true).stdout().strip().split('\n')
  f = row.split(' ')
  # a path under the build root (made above), given relative: meson takes
  # an absolute one inside the source tree (build/ in CI) for a source path
  layer_inc += { f[0]: include_directories('include' / f[1]) }
endforeach

subdir('render')
subdir('src')
subdir('doc')
subdir('tests')
subdir('bench')

# --- installed files: examples, licence, shell completion ------------------------
install_subdir('assets/scenarios', install_dir: pd_datadir)
install_data('LICENSE', 'README.md', install_dir: get_option('datadir') / 'doc' / 'pendulum')
install_data('completion/pendulum.bash', rename: 'pendulum',
             install_dir: get_option('datadir') / 'bash-completion' / 'completions')
