# solver: the SUNDIALS drivers — IDAS for the DAE formulations, CVODE/ARKODE
# for the ODE ones, events, the chain linear solver.
pd_solver_lib = static_library('pd_solver', files('run.c', 'run_ida.c', 'run_ode.c', 'run_events.c', 'linsol_chain.c', 'tangent.c'),
  include_directories: layer_inc['src/solver'], implicit_include_directories: false,
  dependencies: [pd_model_dep, sundials_dep])
pd_solver_dep = declare_dependency(link_with: pd_solver_lib, dependencies: [pd_model_dep, sundials_dep])
