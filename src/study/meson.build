# study: formulations side by side and work-precision, through pipeline.h.
pd_study_lib = static_library('pd_study', files('study.c', 'study_figures.c'),
  include_directories: layer_inc['src/study'], implicit_include_directories: false,
  dependencies: [pd_pipeline_dep])
pd_study_dep = declare_dependency(link_with: pd_study_lib, dependencies: [pd_pipeline_dep])
