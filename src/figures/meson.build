# figures: a run's figures and report.pdf, drawn with render/plot.
pd_figures_lib = static_library('pd_figures', files('figures.c', 'figure_path.c', 'report_page.c',
  'figure_phase.c', 'figure_tangent.c'),
  include_directories: layer_inc['src/figures'], implicit_include_directories: false,
  dependencies: [pd_data_dep, pdr_plot_dep, pd_analysis_dep])
pd_figures_dep = declare_dependency(link_with: pd_figures_lib, dependencies: [pd_data_dep, pdr_plot_dep, pd_analysis_dep])
