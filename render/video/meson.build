# video: the encoder (libavcodec; GIFs through libavfilter, dlopen()ed, so
# only its headers here) and the decoder compare reads videos with.
pdr_video_ext = [avcodec_dep, avformat_dep, avutil_dep, swscale_dep,
                 avfilter_dep.partial_dependency(compile_args: true), dl_dep, thread_dep]
pdr_video_lib = static_library('pdr_video', files('video.c', 'video_gif.c', 'video_read.c', 'video_env.c'),
  include_directories: layer_inc['render/video'], implicit_include_directories: false,
  dependencies: [pdr_io_dep] + pdr_video_ext)
pdr_video_dep = declare_dependency(link_with: pdr_video_lib, dependencies: [pdr_io_dep] + pdr_video_ext)
