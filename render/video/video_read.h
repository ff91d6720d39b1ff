/* video_read — decode any video libavformat opens, one frame at a time.
 *
 * A reader opens the best video stream of a file and hands out its frames in
 * presentation order.  Each frame is available two ways: its decoded planes
 * as the codec produced them (no copy, no conversion: cheap to compare
 * byte for byte) and, on request, as RGBA8 rows top-down, converted with
 * swscale honouring the frame's colour matrix and range.  The conversion is
 * done at most once per frame.  Decoding uses libavcodec's frame and slice
 * threads.
 *
 * The reader carries a sticky status (Cairo style): once a call fails, every
 * later call returns the same negative code and pdv_reader_error() names the
 * file and the cause.  Memory is bounded: a stream whose frame size exceeds
 * max_pixels is refused at open, and the decoder refuses such frames too.  Frame counts from containers are hints (-1 when the
 * container does not store one); the frames pdv_reader_next() yields are the
 * truth.  One reader must not be used by two threads at once.
 */
#ifndef PDV_VIDEO_READ_H
#define PDV_VIDEO_READ_H

#include <stddef.h>
#include <stdint.h>

typedef struct pdv_reader pdv_reader;

typedef struct pdv_reader_settings {
    int  threads;           // decoder threads; 0 = as many as libavcodec picks
    long max_pixels;        // frame width*height allowed (0: 2^26); checked before decoding
} pdv_reader_settings;

typedef struct pdv_read_info {
    int    width;           // px (of the stream; a frame may differ, see pdv_planes)
    int    height;          // px
    int    nframe;          // frame count the container states, -1 if unknown
    int    fps_num;         // frame rate as a fraction (average, else real base rate)
    int    fps_den;         //   0/1 when unknown
    double fps;             // fps_num / fps_den, 0 when unknown
    double duration;        // s, -1 if unknown
    char   codec[32];       // decoder name, e.g. "h264"
    char   pix_fmt[32];     // decoded pixel format name, e.g. "yuv420p"
} pdv_read_info;

/* The planes of the current frame, as decoded. */
typedef struct pdv_planes {
    int            format;      // AVPixelFormat of the frame
    int            width;       // px
    int            height;      // px
    int            nplane;      // planes in use (1..4); 0 if the layout is not byte-comparable
    const uint8_t* data[4];     // plane starts
    int            linesize[4]; // bytes between rows
    int            rowbytes[4]; // meaningful bytes per row
    int            rows[4];     // rows per plane
    int            colorspace;  // AVColorSpace; equal planes only give equal RGBA if
    int            color_range; //   these match too
} pdv_planes;

void pdv_reader_default_settings(pdv_reader_settings* s);
/* Opens path; on failure *r is NULL and err names the file and the cause. */
int  pdv_reader_open(pdv_reader** r, const char* path, const pdv_reader_settings* s,
                     char* err, size_t errlen);
const pdv_read_info* pdv_reader_info(const pdv_reader* r);
/* Decodes the next frame: 1 = a frame is current, 0 = end of stream, < 0 = error. */
int  pdv_reader_next(pdv_reader* r);
/* Index (0-based) of the current frame; -1 before the first. */
int  pdv_reader_index(const pdv_reader* r);
/* The current frame as RGBA8 (alpha 255 unless the codec carries alpha); valid
 * until the next pdv_reader_next().  Sets *width and *height if not NULL. */
int  pdv_reader_rgba(pdv_reader* r, const uint8_t** rgba, int* stride, int* width, int* height);
int  pdv_reader_planes(const pdv_reader* r, pdv_planes* p);
/* 0 or the sticky negative code; the message is "" while all is well. */
int  pdv_reader_status(const pdv_reader* r);
const char* pdv_reader_error(const pdv_reader* r);
void pdv_reader_close(pdv_reader* r);

/* Process-wide: 1 silences libav's own log lines (the reader's messages say
 * what failed), 0 lets warnings and errors through. */
void pdv_log_quiet(int quiet);

/* Whether two frames' planes are byte-identical (same format, size and colour
 * tags); 0 when they differ or cannot be compared that way. */
int  pdv_planes_equal(const pdv_planes* a, const pdv_planes* b);

#endif
