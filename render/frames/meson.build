# frames: the off-screen GL context behind gl_backend.h — OSMesa, or EGL
# surfaceless (-Dgl_backend=egl) once OSMesa is gone (Mesa >= 25.1) — the
# planar scene, the axes and titles over it (overlay), the frame ring.
pdr_frames_src = files('gl.c', 'scene.c', 'overlay.c', 'frames.c')
if get_option('gl_backend') == 'egl'
  pdr_frames_src += files('gl_egl.c')
  pdr_frames_ext = [dependency('egl'), thread_dep, m_dep]
else
  pdr_frames_src += files('gl_osmesa.c')
  pdr_frames_ext = [osmesa_dep, thread_dep, m_dep]
endif
pdr_frames_lib = static_library('pdr_frames', pdr_frames_src,
  include_directories: layer_inc['render/frames'], implicit_include_directories: false,
  dependencies: [pdr_plot_dep, pdr_video_dep] + pdr_frames_ext)
pdr_frames_dep = declare_dependency(link_with: pdr_frames_lib,
  dependencies: [pdr_plot_dep, pdr_video_dep] + pdr_frames_ext)
