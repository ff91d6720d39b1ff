/* video_gif — an animated GIF with one optimal palette, for video.c.
 *
 * GIF holds 256 colours a frame.  Frames are scaled (Lanczos) to the output
 * size and, as they stream in, counted by libavfilter's palettegen and
 * spooled to an unnamed temporary file (output size RGB24), so memory does
 * not grow with the frame count.  Closing takes the palette from all
 * frames, maps each spooled frame onto it with paletteuse (its default
 * error diffusion) and encodes GIF into `tmp`, looping forever.  Every
 * step runs single-threaded and bit-exact: same frames, same bytes.
 * Functions return 0 or a negative AVERROR code with a message in err.
 */
#ifndef PDV_VIDEO_GIF_H
#define PDV_VIDEO_GIF_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <libavformat/avio.h>

typedef struct pdv_gif pdv_gif;

/* Input frames w x h RGBA; output ow x oh at fps into the file tmp (created
 * at close); path names the file in messages; comment may be NULL. */
int  pdv_gif_open(pdv_gif** g, const char* path, const char* tmp, int w, int h, int ow, int oh,
                  int fps, const char* comment, char* err, size_t errlen);
int  pdv_gif_write(pdv_gif* g, const uint8_t* rgba, int stride, char* err, size_t errlen);
/* Writes the whole file into pb (the caller's: opened by pdv_avio_open on
 * the output's afile, flushed here, freed by the caller). */
int  pdv_gif_finish(pdv_gif* g, AVIOContext* pb, char* err, size_t errlen);
void pdv_gif_free(pdv_gif* g);

/* (video.c) An AVIOContext writing to fp (seekable when fp is), for a
 * muxer under AVFMT_FLAG_CUSTOM_IO; pdv_avio_close flushes it, frees it
 * and returns its write error. */
int  pdv_avio_open(AVIOContext** pb, FILE* fp);
int  pdv_avio_close(AVIOContext** pb);

#endif
