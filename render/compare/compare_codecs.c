/* compare_codecs.c — the decoder table linked in: video_read.c for videos,
 * and compare_codecs_vector.c's SVG and PDF. */
#include "compare/compare_codecs.h"

#include <errno.h>
#include <librsvg/rsvg.h>
#include <poppler.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const pdc_codecs builtin = {
    .video_open = pdv_reader_open,
    .video_info = pdv_reader_info,
    .video_next = pdv_reader_next,
    .video_index = pdv_reader_index,
    .video_rgba = pdv_reader_rgba,
    .video_planes = pdv_reader_planes,
    .video_status = pdv_reader_status,
    .video_error = pdv_reader_error,
    .video_close = pdv_reader_close,
    .planes_equal = pdv_planes_equal,
    .log_quiet = pdv_log_quiet,
    .vector_open = pdc_vector_open,
    .vector_page = pdc_vector_page,
    .vector_close = pdc_vector_close,
};

void pdc_codecs_env(pdr_env* e)
{
    pdr_env_add(e, "librsvg", "%u.%u.%u", rsvg_major_version, rsvg_minor_version, rsvg_micro_version);
    pdr_env_add(e, "poppler", "%s", poppler_get_version());
}

const pdc_codecs* pdc_codecs_builtin(void)
{
    return &builtin;
}
