/* environment.c — the run's stack, each layer asked for its own part. */
#include "pipeline/environment.h"

#include <stdio.h>
#include <string.h>

#include "compare/compare_codecs.h"
#include "data/build_id.h"
#include "frames/frames.h"
#include "pd_config.h"
#include "plot/plot_env.h"
#include "solver/run.h"
#include "video/video_env.h"

static void append(char* s, int n, const char* word)
{
    size_t k = strlen(s);
    if (k + strlen(word) + 2 > (size_t)n) return;
    snprintf(s + k, (size_t)n - k, "%s%s", k ? " " : "", word);
}

void pd_environment_vectors(char* build, int nbuild, char* cpu, int ncpu)
{
    build[0] = cpu[0] = 0;
    // What this build's own code may be compiled to use.
#ifdef __SSE2__
    append(build, nbuild, "sse2");
#endif
#ifdef __SSE4_2__
    append(build, nbuild, "sse4.2");
#endif
#ifdef __AVX__
    append(build, nbuild, "avx");
#endif
#ifdef __AVX2__
    append(build, nbuild, "avx2");
#endif
#ifdef __FMA__
    append(build, nbuild, "fma");
#endif
#ifdef __AVX512F__
    append(build, nbuild, "avx512f");
#endif
#if defined(__ARM_NEON) || defined(__ARM_NEON__)
    append(build, nbuild, "neon");
#endif
    if (!build[0]) append(build, nbuild, "none");
    // What the libraries that choose their code at run time (pixman,
    // llvmpipe, FFmpeg, x264) find on this CPU.
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("sse2")) append(cpu, ncpu, "sse2");
    if (__builtin_cpu_supports("ssse3")) append(cpu, ncpu, "ssse3");
    if (__builtin_cpu_supports("sse4.1")) append(cpu, ncpu, "sse4.1");
    if (__builtin_cpu_supports("sse4.2")) append(cpu, ncpu, "sse4.2");
    if (__builtin_cpu_supports("avx")) append(cpu, ncpu, "avx");
    if (__builtin_cpu_supports("avx2")) append(cpu, ncpu, "avx2");
    if (__builtin_cpu_supports("fma")) append(cpu, ncpu, "fma");
    if (__builtin_cpu_supports("avx512f")) append(cpu, ncpu, "avx512f");
    if (__builtin_cpu_supports("avx512bw")) append(cpu, ncpu, "avx512bw");
#else
    append(cpu, ncpu, "not probed on this architecture");
#endif
    if (!cpu[0]) append(cpu, ncpu, "none");
}

void pd_environment(pdr_env* e, const char* font_file, const char* gl_backend,
                    const char* gl_renderer, const char* gl_version)
{
    memset(e, 0, sizeof *e);
    pdr_env_add(e, "pendulum", "%s", PD_VERSION);
    pdr_env_add(e, "pendulum build", "%s", pd_build_id());
    pdr_env_add(e, "build options", "%s", PD_BUILD_OPTIONS);
#if defined(__clang__)
    pdr_env_add(e, "compiler", "clang %s", __clang_version__);
#elif defined(__GNUC__)
    pdr_env_add(e, "compiler", "GCC %s", __VERSION__);
#else
    pdr_env_add(e, "compiler", "unknown C compiler");
#endif
    char vb[256], vc[256];
    pd_environment_vectors(vb, sizeof vb, vc, sizeof vc);
    pdr_env_add(e, "vector extensions (build)", "%s", vb);
    pdr_env_add(e, "vector extensions (CPU)", "%s", vc);
    char sv[64];
    pd_run_sundials_version(sv, sizeof sv);
    pdr_env_add(e, "SUNDIALS", "%s", sv[0] ? sv : "unknown");
    pdr_plot_env(e, font_file);
    pdr_frames_env(e, gl_backend, gl_renderer, gl_version);
    pdr_video_env(e);
    pdr_io_env(e);
    pdc_codecs_env(e);
}
