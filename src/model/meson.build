# model: the equations, pure — residuals and iteration matrices per formulation,
# the minimal-coordinate model, consistent start, energies; no SUNDIALS, no I/O.
pd_model_sources = files('model.c', 'model_dae.c', 'model_ode.c', 'model_minimal.c', 'model_sens.c', 'start.c')  # also tests/fuzz's
pd_model_lib = static_library('pd_model', pd_model_sources,
  include_directories: layer_inc['src/model'], implicit_include_directories: false,
  dependencies: [m_dep])
pd_model_dep = declare_dependency(link_with: pd_model_lib, dependencies: [m_dep])
