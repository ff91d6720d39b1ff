# compare: the core (PNG, metrics, walk, manifest, reports, hashes) needs
# only libpng, json-c and nettle — the `pendulum` launcher links it alone;
# videos, SVG and PDF come through compare_codecs.h, provided by
# compare_codecs_static.c in the module or by src/cli/codecs_dl.c.
nettle_dep = dependency('nettle')
pdr_compare_ext = [jsonc_dep, nettle_dep, thread_dep, deflate_dep, m_dep]  # libdeflate: deflated NPZ members
pdr_compare_src = files('compare.c', 'compare_result.c', 'compare_image.c', 'compare_metrics.c',
  'compare_walk.c', 'compare_manifest.c', 'compare_video.c', 'compare_align.c', 'compare_hash.c', 'compare_report.c',
  'compare_junit.c', 'compare_paths.c', 'compare_env.c', 'compare_peers.c')   # also tests/fuzz's
# Numbers (CSV, NPZ, JSON): the readers, the engine, the manifest's data lines.
pdr_compare_data_src = files('compare_table.c', 'compare_csv.c', 'compare_json.c', 'compare_npz.c',
  'compare_data.c', 'compare_data_pair.c', 'compare_manifest_data.c', 'compare_calibrate.c', 'compare_data_report.c')   # also tests/fuzz's
pdr_compare_src += pdr_compare_data_src
pdr_compare_lib = static_library('pdr_compare', pdr_compare_src,
  include_directories: layer_inc['render/compare'], implicit_include_directories: false,
  dependencies: [pdr_io_dep] + pdr_compare_ext)
pdr_compare_dep = declare_dependency(link_with: pdr_compare_lib, dependencies: [pdr_io_dep] + pdr_compare_ext)

pdr_codecs_ext = [dependency('librsvg-2.0'), dependency('poppler-glib'), cairo_dep]
pdr_codecs_lib = static_library('pdr_codecs', files('compare_codecs.c', 'compare_codecs_vector.c', 'compare_codecs_static.c'),
  include_directories: layer_inc['render/compare'], implicit_include_directories: false,
  dependencies: [pdr_compare_dep, pdr_video_dep] + pdr_codecs_ext)
pdr_codecs_dep = declare_dependency(link_with: pdr_codecs_lib,
  dependencies: [pdr_compare_dep, pdr_video_dep] + pdr_codecs_ext)

# SVG and PDF alone, for the light launcher's vector pairs (src/cli builds
# the module pendulum-vector.so from this: librsvg, poppler, Cairo and
# render/io, no libav*, SUNDIALS or OSMesa).
pdr_vector_codecs_lib = static_library('pdr_vector_codecs', files('compare_codecs_vector.c'),
  include_directories: layer_inc['render/compare'], implicit_include_directories: false,
  dependencies: [pdr_io_dep] + pdr_codecs_ext)
