# sweep: many runs through pipeline.h — definition and expansion, worker pool,
# journals and table, figures.
pd_sweep_lib = static_library('pd_sweep', files('sweep_def.c', 'sweep_pool.c', 'sweep_table.c', 'sweep_fig.c'),
  include_directories: layer_inc['src/sweep'], implicit_include_directories: false,
  dependencies: [pd_pipeline_dep, inih_dep])
pd_sweep_dep = declare_dependency(link_with: pd_sweep_lib, dependencies: [pd_pipeline_dep, inih_dep])
