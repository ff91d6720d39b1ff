# render/: a drawing and media toolkit that knows nothing of pendulums.
# A library per folder, each compiled with its layer's include view alone
# (tools/layers): render/** never sees src/**.
dl_dep = cc.find_library('dl', required: false)
subdir('io')
subdir('plot')
subdir('video')
subdir('frames')
subdir('compare')

# Everything of render/ for the module and the tests.
pdr_dep = declare_dependency(dependencies: [pdr_io_dep, pdr_plot_dep, pdr_video_dep, pdr_frames_dep,
                                            pdr_compare_dep, pdr_codecs_dep])
