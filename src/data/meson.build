# data: a run's numbers as files (trajectory.csv, summary.json, .npz) and read
# back (rundir).
pd_data_lib = static_library('pd_data', files('trajectory.c', 'summary.c', 'npz.c', 'fmt17.c', 'rundir.c'),
  include_directories: layer_inc['src/data'], implicit_include_directories: false,
  dependencies: [pd_solver_dep, pd_scenario_dep, jsonc_dep, zlib_dep])
pd_data_dep = declare_dependency(link_with: pd_data_lib, dependencies: [pd_solver_dep, pd_scenario_dep, jsonc_dep, zlib_dep])
