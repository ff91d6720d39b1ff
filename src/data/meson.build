# The build's identity (data/build_id.h): one generated file, its own library,
# so that a new commit recompiles only it.  vcs_tag reruns the command on
# every build and rewrites the file only when the id changed.
pd_build_id_c = vcs_tag(command: [python3, meson.project_source_root() / 'tools' / 'build_id.py',
                                  meson.project_source_root(), meson.project_version()],
  input: 'build_id.c.in', output: 'build_id.c', replace_string: '@PD_BUILD_ID@',
  fallback: meson.project_version() + '-unknown')
pd_build_id_lib = static_library('pd_build_id', pd_build_id_c,
  include_directories: layer_inc['src/data'], implicit_include_directories: false)

# data: a run's numbers as files (trajectory.csv, summary.json, .npz) and read
# back (rundir).
pd_data_lib = static_library('pd_data', files('trajectory.c', 'summary.c', 'npz.c', 'fmt17.c', 'rundir.c', 'sensitivity.c'),
  include_directories: layer_inc['src/data'], implicit_include_directories: false,
  dependencies: [pd_solver_dep, pd_scenario_dep, jsonc_dep, zlib_dep])
pd_data_dep = declare_dependency(link_with: [pd_data_lib, pd_build_id_lib], dependencies: [pd_solver_dep, pd_scenario_dep, jsonc_dep, zlib_dep])
