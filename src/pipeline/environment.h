/* environment — the stack a run was made with, assembled from each layer's
 * own report (io/envinfo.h): pendulum's version, build and build options,
 * the compiler, the vector extensions the build uses and the CPU offers,
 * SUNDIALS (solver), libpng / zlib / libdeflate (render/io), Cairo,
 * pixman, Pango, HarfBuzz, FreeType, fontconfig and the font file's SHA-256
 * (render/plot), the GL context the frames were drawn in (render/frames,
 * only when this run drew frames), libavcodec and the codec libraries
 * (render/video), librsvg and poppler (render/compare's rasterizers).
 * The pipeline writes it into summary.json ("environment") and the run
 * manifest ("# env KEY = VALUE" lines); `pendulum compare` names what
 * changed between two such lists. */
#ifndef PD_ENVIRONMENT_H
#define PD_ENVIRONMENT_H

#include "io/envinfo.h"

/* font_file: the font drawn with (NULL or "": none); gl_*: the frames' GL
 * context as pd_anim_stats has it (NULL or "" backend: no frames drawn). */
void pd_environment(pdr_env* e, const char* font_file, const char* gl_backend,
                    const char* gl_renderer, const char* gl_version);
/* The build's vector extensions (compile-time macros: what the compiler
 * may use) and the CPU's (run-time probe), space-separated. */
void pd_environment_vectors(char* build, int nbuild, char* cpu, int ncpu);

#endif
