/* video_env.c — versions of the encoding stack. */
#define _GNU_SOURCE
#include "video/video_env.h"

#include <dlfcn.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libswscale/swscale.h>
#include <stdio.h>

static void add_av(pdr_env* e, const char* key, unsigned v)
{
    pdr_env_add(e, key, "%u.%u.%u", v >> 16, (v >> 8) & 255, v & 255);
}

void pdr_video_env(pdr_env* e)
{
    add_av(e, "libavcodec", avcodec_version());
    add_av(e, "libavformat", avformat_version());
    add_av(e, "libswscale", swscale_version());
    pdr_env_add(e, "FFmpeg", "%s", av_version_info());
    char name[256];
    if (pdr_env_loaded_lib("libx264.so", name, sizeof name) == 0) pdr_env_add(e, "libx264", "%s", name);
    const char* (*vpx)(void) = (const char* (*)(void))dlsym(RTLD_DEFAULT, "vpx_codec_version_str");
    if (vpx) pdr_env_add(e, "libvpx", "%s", vpx());
    else if (pdr_env_loaded_lib("libvpx.so", name, sizeof name) == 0) pdr_env_add(e, "libvpx", "%s", name);
}
