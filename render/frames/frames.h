/* frames — the frame pipeline: draw (GL scene + overlay) -> PNG -> encode.
 *
 * The calling thread owns the GL context and the overlay; it asks the source
 * for frame k (k = 0, 1, ... in order), draws it into a free slot of a small
 * ring and publishes it.  A PNG thread and one encoder thread per video file
 * each take the published frames in order; a slot is reused once all are
 * done with it.
 * So at most `slots` frames are in memory whatever the frame count, the
 * three stages overlap on two cores, and every output byte depends only on
 * the frame's content, never on thread timing.  The first failure stops all
 * stages; the video's temporary file is then removed (PNG files already
 * written are complete).  Functions return 0 or a negative code with a
 * message in err; stats->failed names the stage.
 */
#ifndef PDR_FRAMES_H
#define PDR_FRAMES_H

#include <stddef.h>

#include "frames/scene.h"
#include "video/video.h"
#include "io/envinfo.h"

#define PDR_MAX_VIDEO 4  // video files of one frame run

typedef struct pdr_frame {
    pdr_chain   chain;   // the chain and its trail
    const char* title;   // Pango markup above the axes, may be NULL
    int         nchain;  // > 0: draw chains[0..nchain) instead of chain (an ensemble)
    const pdr_chain* chains;
} pdr_frame;

/* Fills *f for frame k; what it points to stays valid until the next call.
 * Called from the calling thread only, k ascending.  0 or a negative code. */
typedef int  (*pdr_frame_fn)(void* user, int k, pdr_frame* f, char* err, size_t errlen);
/* done of total frames finished (all outputs written). */
typedef void (*pdr_progress_fn)(void* user, int done, int total);

enum pdr_stage {
    PDR_STAGE_NONE = 0,
    PDR_STAGE_SOURCE,    // the frame callback failed
    PDR_STAGE_DRAW,      // GL, scene or overlay
    PDR_STAGE_PNG,       // a PNG file
    PDR_STAGE_VIDEO,     // the encoder or the video file
};

typedef struct pdr_frames_settings {
    int             width, height;           // frame size, px
    int             nframe;                  // frames, >= 1
    double          xmin, xmax, ymin, ymax;  // data window of the axes
    const char*     xlabel;                  // Pango markup, may be NULL
    const char*     ylabel;                  // Pango markup, may be NULL
    const char*     png_pattern;             // one %d conversion for k, NULL = no PNG
    int             png_fast;                // pngio's fast mode (zlib level 1, Sub filter)
    const char*     video_path;              // NULL = no video
    const char*     more_video[PDR_MAX_VIDEO - 1];  // further files of the same frames
                                             // (.webm, .gif, .apng; NULL = none), encoded
                                             // with `video` on threads of their own
    pdv_settings    video;                   // encoder; its size is taken from width/height
    int             samples;                 // GL MSAA samples; default 1: the scene's
                                             // own antialiasing makes 4x identical, 7x slower
    int             slots;                   // frames in flight, >= 2
    pdr_scene_style style;                   // chain look
    pdr_progress_fn progress;                // may be NULL
    void*           progress_user;
    const char*     font_file;               // overlay's font file (required)
} pdr_frames_settings;

typedef struct pdr_frames_stats {
    int    frames;          // frames finished
    double wall;            // s, whole run
    double draw;            // s busy in GL drawing and readback
    double overlay;         // s busy in the overlay
    double png;             // s busy writing PNG files
    double encode;          // s busy encoding (colour conversion included)
    int    failed;          // enum pdr_stage of the first failure
    char   codec[32];       // encoder used
    char   note[256];       // encoder remarks (padding, fallback)
    char   renderer[160];   // GL backend and renderer
    char   gl_backend[16];  // "OSMesa" or "EGL" ("" before the context exists)
    char   gl_renderer[128];  // GL_RENDERER
    char   gl_version[128];   // GL_VERSION
} pdr_frames_stats;

void pdr_frames_default_settings(pdr_frames_settings* s);
/* The GL stack the frames were drawn with (stats of a run that made its
 * context) into the environment fingerprint: "GL backend", "GL_RENDERER",
 * "GL_VERSION" and "Mesa" (the version GL_VERSION names, if Mesa's). */
void pdr_frames_env(pdr_env* e, const char* backend, const char* renderer, const char* version);
int  pdr_frames_run(const pdr_frames_settings* s, pdr_frame_fn source, void* user,
                    pdr_frames_stats* stats, char* err, size_t errlen);

#endif
