# render/: a drawing and media toolkit that knows nothing of pendulums.
# It never includes a src/ header.

pdr_sources = []
pdr_deps = [png_dep, m_dep, zlib_dep]

# --- plots (plot.c) ---------------------------------------------------------
# text: one font by file (pangoft2 for the private fontconfig set-up);
# ticks: axis numbers; canvas: PNG/SVG/PDF files; plot: figures; overlay:
# axes and titles over animation frames.
pdr_plot_sources = files('plot/text.c', 'plot/ticks.c', 'plot/canvas.c', 'plot/plot.c', 'frames/overlay.c')
# heatmaps, coloured lines, colorbars (plot_image.c) and their colour maps
pdr_plot_sources += files('plot/plot_image.c', 'plot/colormap.c')
# a figure's layout, drawing and legends (plot.c is the builder; plot_priv.h
# holds what the plot*.c files share)
pdr_plot_sources += files('plot/plot_layout.c', 'plot/plot_draw.c', 'plot/plot_legend.c')
pdr_deps += [dependency('pangoft2')]


# --- off-screen GL, scene, overlay, frames, video encoder -------------------
# The GL context provider behind gl_backend.h: OSMesa, or EGL surfaceless
# (-Dgl_backend=egl) once OSMesa is gone (Mesa >= 25.1).  overlay.c is in
# the plots block.
pdr_media_sources = files('frames/gl.c', 'frames/scene.c', 'video/video.c', 'video/video_gif.c', 'frames/frames.c')
if get_option('gl_backend') == 'egl'
  pdr_media_sources += files('frames/gl_egl.c')
  pdr_deps += [dependency('egl')]
else
  pdr_media_sources += files('frames/gl_osmesa.c')
endif


# --- image and video comparison ---------------------------------------------
# The core (PNG, metrics, walk, manifest, reports, hashes) needs only libpng,
# json-c and nettle; videos, SVG and PDF come through compare_codecs.h.
pdr_compare_sources = files('compare/compare.c', 'compare/compare_result.c', 'compare/compare_image.c', 'compare/compare_metrics.c', 'compare/compare_walk.c',
                            'compare/compare_manifest.c', 'compare/compare_video.c', 'compare/compare_hash.c',
                            'compare/compare_report.c', 'compare/compare_junit.c')
pdr_codec_sources = files('video/video_read.c', 'compare/compare_codecs.c')
nettle_dep = dependency('nettle')
rsvg_dep = dependency('librsvg-2.0')
poppler_dep = dependency('poppler-glib')
pdr_deps += [jsonc_dep, nettle_dep, rsvg_dep, poppler_dep]


# libavfilter's headers only: video_gif.c dlopen()s the library for GIFs.
avfilter_headers = avfilter_dep.partial_dependency(compile_args: true)
pdr_deps += [cc.find_library('dl', required: false)]
# The light part (afile, pngio, the compare core) is a library of its own:
# the `pendulum` launcher links it alone (src/cli/launcher.c).
pdc_core_deps = [png_dep, m_dep, zlib_dep, jsonc_dep, nettle_dep, thread_dep]
pdc_core_lib = static_library('pdc_core', files('io/afile.c', 'io/pngio.c', 'io/png_fast.c') + pdr_compare_sources,
  include_directories: config_inc,
  dependencies: pdc_core_deps)
pdc_core_dep = declare_dependency(link_with: pdc_core_lib,
  include_directories: [include_directories('.'), config_inc],
  dependencies: pdc_core_deps)

pdr_lib = static_library('pdr',
  pdr_sources + pdr_plot_sources + pdr_media_sources
    + pdr_codec_sources + files('compare/compare_codecs_static.c'),
  include_directories: config_inc,
  dependencies: pdr_deps + [cairo_dep, pango_dep, fc_dep, ft_dep, osmesa_dep, thread_dep,
                            avcodec_dep, avformat_dep, avutil_dep, swscale_dep, avfilter_headers])
pdr_dep = declare_dependency(link_with: [pdr_lib, pdc_core_lib],
  include_directories: [include_directories('.'), config_inc],
  dependencies: pdr_deps + [cairo_dep, pango_dep, fc_dep, ft_dep, osmesa_dep, thread_dep,
                            avcodec_dep, avformat_dep, avutil_dep, swscale_dep, avfilter_headers])
