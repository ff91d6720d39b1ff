# io: atomic output files, PNG in and out.  Light: the `pendulum` launcher
# links it (with compare's core) and nothing heavier.
pdr_io_ext = [png_dep, zlib_dep, deflate_dep, m_dep]  # libdeflate: png_fast's checksums, png_read_fast's inflate
pdr_io_src = files('afile.c', 'pngio.c', 'png_fast.c', 'png_read_fast.c', 'envinfo.c')   # also tests/fuzz's
pdr_io_lib = static_library('pdr_io', pdr_io_src,
  include_directories: layer_inc['render/io'], implicit_include_directories: false,
  dependencies: pdr_io_ext)
pdr_io_dep = declare_dependency(link_with: pdr_io_lib, dependencies: pdr_io_ext)
