/* fuzz_video — libFuzzer target for the video reader compare uses.
 *
 * Input: a container file's bytes (written to a temporary file: libavformat
 * probes by content).  It is opened with a pixel limit of 2^18 a frame and
 * read to the end, converting every frame to RGBA, at most 64 frames.
 * Beyond the sanitizers it checks the contract: failures name the file in a
 * one-line message, frames stay within the limit, and the status is sticky.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "video/video_read.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static void check_message(const char* what, const char* msg, const char* path)
{
    if (!msg[0] || strchr(msg, '\n') || !strstr(msg, path)) {
        fprintf(stderr, "%s: bad message '%s'\n", what, msg);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/fuzz_video.%d.bin", (int)getpid());
    FILE* f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    pdv_log_quiet(1);
    pdv_reader_settings rs;
    pdv_reader_default_settings(&rs);
    rs.threads = 1;
    rs.max_pixels = 1L << 18;
    pdv_reader* r = NULL;
    char err[512] = "";
    if (pdv_reader_open(&r, path, &rs, err, sizeof err) < 0) {
        check_message("open", err, path);
        unlink(path);
        return 0;
    }
    int k = 0, st;
    while (k < 64 && (st = pdv_reader_next(r)) > 0) {
        const uint8_t* px;
        int stride, w, h;
        if (pdv_reader_rgba(r, &px, &stride, &w, &h) == 0) {
            if ((long)w * h > rs.max_pixels || stride < 4 * w) {
                fprintf(stderr, "frame %dx%d over the limit\n", w, h);
                abort();
            }
            volatile uint8_t sink = px[(size_t)(h - 1) * (size_t)stride + 4 * (size_t)(w - 1)];
            (void)sink;
        }
        pdv_planes p;
        pdv_reader_planes(r, &p);
        k++;
    }
    if (pdv_reader_status(r) < 0) {
        check_message("decode", pdv_reader_error(r), path);
        if (pdv_reader_next(r) != pdv_reader_status(r)) {
            fprintf(stderr, "status not sticky\n");
            abort();
        }
    }
    pdv_reader_close(r);
    unlink(path);
    return 0;
}
