# --- the plot layer (render/plot) --------------------------------------------------
test('t5501-ticks', executable('t5501-ticks', 't5501-ticks.c', dependencies: [pdr_test_dep, test_lib_dep]),
     protocol: 'tap', env: test_env, suite: 'plot')
# t5503: heatmaps, coloured lines, colorbars, colour maps (render/plot/plot_image.c, colormap.c)
foreach t : ['t5502-plot', 't5503-plot-image']
  test(t, executable(t, t + '.c', dependencies: [pdr_test_dep, xml_dep, test_lib_dep], c_args: plot_test_args),
       protocol: 'tap', env: test_env, timeout: 120, suite: 'plot')
endforeach
