# pipeline: one run end to end and the directory it owns (lock, manifest,
# staged commit, preflight); the animation glue.
pd_pipeline_lib = static_library('pd_pipeline', files('pipeline.c', 'outdir.c', 'preflight.c', 'animate.c', 'environment.c'),
  include_directories: layer_inc['src/pipeline'], implicit_include_directories: false,
  dependencies: [pd_figures_dep, pdr_frames_dep, pdr_codecs_dep])
pd_pipeline_dep = declare_dependency(link_with: pd_pipeline_lib, dependencies: [pd_figures_dep, pdr_frames_dep, pdr_codecs_dep])
