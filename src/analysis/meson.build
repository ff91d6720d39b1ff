# analysis: the dynamics of a run in phase space — surface of section
# crossings (Poincare), the angles' power spectrum (FFTW) — issue 19.
pd_analysis_lib = static_library('pd_analysis', files('section.c', 'spectrum.c'),
  include_directories: layer_inc['src/analysis'], implicit_include_directories: false,
  dependencies: [pd_scenario_dep, fftw_dep, m_dep])
pd_analysis_dep = declare_dependency(link_with: pd_analysis_lib, dependencies: [pd_scenario_dep, fftw_dep, m_dep])
