# plot: one font by file (pangoft2 for the private fontconfig set-up), axis
# ticks, PNG/SVG/PDF canvases, figures (plot.c builds, plot_layout/draw/legend
# lay out and draw, plot_priv.h is what they share), heatmaps and colour maps.
pdr_plot_ext = [cairo_dep, pango_dep, dependency('pangoft2'), fc_dep, ft_dep, m_dep,
                dependency('pixman-1'), dependency('harfbuzz'), dependency('glib-2.0')]  # the last three: plot_env.c
pdr_plot_lib = static_library('pdr_plot',
  files('text.c', 'ticks.c', 'canvas.c', 'plot.c', 'plot_layout.c', 'plot_draw.c', 'plot_legend.c',
        'plot_image.c', 'colormap.c', 'plot_env.c'),
  include_directories: layer_inc['render/plot'], implicit_include_directories: false,
  dependencies: [pdr_io_dep] + pdr_plot_ext)
pdr_plot_dep = declare_dependency(link_with: pdr_plot_lib, dependencies: [pdr_io_dep] + pdr_plot_ext)
