/* animate — the animation stage: frame times, chain points at those times,
 * and the frame pipeline (render/frames) that draws, writes PNG frames and
 * encodes the MP4.
 *
 * Frame k shows t0 + k/fps; the last frame shows tf exactly, so there are
 * floor((tf - t0) * fps + eps) + 1 frames, plus one more at tf when tf is not
 * on the grid.  With [animation] speed s and the range t_start..t_end, frame
 * k shows t_start + k*s/fps (s = 0.25: four times slower) and the video
 * still plays at fps.  Disc areas are proportional to mass (the heaviest
 * at the default size, none below MIN_DISC of its radius); trails follow
 * the last mass or every mass.  Video files: animation.{mp4,webm,gif,apng}
 * as [animation] formats asks, stamped with the program's version where
 * the container has a comment field (MP4, WebM).  With an ensemble, every
 * chain is drawn in every frame from its own run's states (see nchain).  The caller asks the run for the states at these times (the
 * integrator's own interpolant) and passes the link vectors here.
 */
#ifndef PD_ANIMATE_H
#define PD_ANIMATE_H

#include <signal.h>
#include <stddef.h>
#include "pipeline/progress.h"
#include "scenario/scenario.h"

typedef struct pd_anim_input {
    int           nlink;   // N
    const double* length;  // m (nlink)
    int           nframe;  // frames
    const double* t;       // frame times, s (nframe)
    const double* q;       // link vectors (x_i, y_i) relative to P_{i-1} (nframe * 2*nlink)
    const double* mass;    // kg (nlink), for the disc sizes; NULL = all equal
    const volatile sig_atomic_t* cancel;  // stop between frames when non-zero (may be NULL)
    const char*   font_file;  // overlay font file (required)
    pd_progress_fn* progress;  // "frames 12/300  41 fps  ETA 7.0 s" lines (may be NULL)
    void*         progress_user;
    /* An ensemble (issue 19): nchain > 1 chains in every frame, chain 0
     * the run (q above), each with its own colour (hues around the wheel),
     * a fading trail of its last mass and thinner bars. */
    int           nchain;     // chains; 0 or 1 = the run alone
    const double* const* chain_q;  // (nchain) link vectors as q, chain_q[0] = q
    double        spread;     // rad between consecutive chains' theta1, for the title;
                              // NaN: a key list, spread_text is shown
    const char*   spread_text;  // [animation] ensemble_spread as given (may be NULL)
} pd_anim_input;

typedef struct pd_anim_stats {
    int    frames;         // frames drawn
    double seconds;        // wall time of the whole stage
    char   note[256];      // e.g. "width rounded up to even", codec fallback
    char   gl_backend[16];    // the GL context the frames were drawn in ("" if none was made)
    char   gl_renderer[128];  //   its GL_RENDERER
    char   gl_version[128];   //   its GL_VERSION
} pd_anim_stats;

/* Allocates *t (free() it) with the frame times. */
int pd_frame_times(double t0, double tf, int fps, double** t, int* n);
/* The same at speed s: t0 + k*s/fps, the last at tf. */
int pd_frame_times_speed(double t0, double tf, int fps, double speed, double** t, int* n);
/* Draws as the [animation] section an says and writes <outdir>/frames/frame_%04d.png
 * (if frames, [output] frames) and <outdir>/animation.<ext> for each of an->formats
 * (if video, [output] video).  Returns 0, PD_ERR_INPUT, PD_ERR_RENDER, PD_ERR_OUTPUT,
 * PD_ERR_NOMEM or PD_ERR_INTERRUPTED (frames written so far stay; the unfinished video
 * is removed) with err set.  quiet: no progress lines even with in->progress. */
int pd_animate(const pd_anim_input* in, const pd_scenario_animation* an, int frames, int video,
               const char* outdir, int quiet, pd_anim_stats* st, char* err, size_t errlen);

#endif
