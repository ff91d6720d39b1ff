/* video — MP4 (H.264), WebM (VP9), GIF and APNG encoders for RGBA8 frames
 * through libavcodec, chosen by the file's extension (.mp4, .webm, .gif,
 * .apng; anything else is MP4).
 *
 * WebM: libvpx-vp9 at constant quality (crf 32, no bitrate cap), one
 * thread, no row multithreading.  GIF: one palette for the whole animation
 * from libavfilter's palettegen/paletteuse (video_gif.h), scaled to
 * out_width.  APNG: RGB24, lossless, scaled to out_width, looping forever.
 * Everything below on H.264 holds for WebM likewise (yuv420p, even sizes,
 * one thread, bit-exact muxer).
 *
 * Frames stream through: pdv_encoder_write() converts one frame to yuv420p
 * (BT.709, limited range; own fixed-point code with a flat-block shortcut)
 * and hands it to libx264, which keeps only its small
 * look-ahead, so memory does not grow with the frame count.  The file is
 * written by afile.h's rules through a custom AVIOContext on its FILE*: a
 * regular file under a temporary name renamed by pdv_encoder_close() (and
 * removed by pdv_encoder_abort()), a device or FIFO in place (MP4 then
 * without faststart, which reads the file back; a FIFO cannot seek, so MP4
 * into one fails with the muxer's words), a symlink's target, never the link.  Output is
 * deterministic on one machine: x264 runs single-threaded (its frame threads
 * are not), and codec and muxer run bit-exact (no version tag).  H.264 wants
 * even sizes, so an odd width or height is padded by one repeated edge
 * column/row.  Without libx264 (absent or failing to open) the encoder falls
 * back to MPEG-4 Part 2 and says so in pdv_encoder_note(); a preset libx264
 * refuses fails the open instead (the caller's names, not a reason to fall
 * back; the list of presets is the caller's to keep).  One encoder per
 * thread.  Functions return 0 or a negative AVERROR/errno code and write a
 * message into err.
 */
#ifndef PDV_VIDEO_H
#define PDV_VIDEO_H

#include <stddef.h>
#include <stdint.h>

typedef struct pdv_encoder pdv_encoder;

typedef struct pdv_settings {
    int         width, height;  // px of the frames passed in (any size >= 1)
    int         fps;            // frames per second
    int         crf;            // x264 constant rate factor, 0..51 (lower = better)
    const char* preset;         // x264 preset, e.g. "veryfast"; libx264 refuses unknown ones
    const char* codec;          // encoder name, NULL = "libx264"
    int         quiet;          // lower libav's (process-wide) log level to errors
    int         out_width;      // GIF/APNG width, px (height keeps the aspect); 0 = frame width
    const char* comment;        // MP4/WebM "comment" metadata (e.g. the program), may be NULL
} pdv_settings;

void pdv_default_settings(pdv_settings* s);
/* The container follows the extension of path (.mp4 if unknown). */
int  pdv_encoder_open(pdv_encoder** e, const char* path, const pdv_settings* s,
                      char* err, size_t errlen);
/* Encodes one width x height RGBA8 frame, rows top-down, stride bytes apart. */
int  pdv_encoder_write(pdv_encoder* e, const uint8_t* rgba, int stride,
                       char* err, size_t errlen);
/* Flushes, finishes the file and renames it into place; always frees e. */
int  pdv_encoder_close(pdv_encoder* e, char* err, size_t errlen);
/* Drops the temporary file; frees e (NULL is fine). */
void pdv_encoder_abort(pdv_encoder* e);
/* "" or e.g. "width 701 padded to 702; libx264 unavailable, MPEG-4 Part 2 used". */
const char* pdv_encoder_note(const pdv_encoder* e);
const char* pdv_encoder_codec(const pdv_encoder* e);  // encoder in use, e.g. "libx264"
long        pdv_encoder_frames(const pdv_encoder* e); // frames written so far

#endif
