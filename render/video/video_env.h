/* video_env — the encoding stack, for the run's environment fingerprint
 * (io/envinfo.h): libavcodec, libavformat, libswscale (run-time version
 * calls), FFmpeg's release (av_version_info), and the codec libraries
 * libavcodec has loaded: libx264 has no version call, so its loaded file
 * name says its build ("libx264.so.164"); libvpx answers
 * vpx_codec_version_str(), looked up in the process (we never link it). */
#ifndef PDR_VIDEO_ENV_H
#define PDR_VIDEO_ENV_H

#include "io/envinfo.h"

void pdr_video_env(pdr_env* e);

#endif
