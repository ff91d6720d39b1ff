/* scene — a planar chain of points drawn with OpenGL (render/frames/gl.h).
 *
 * A chain is a pivot P0 and points P1..Pn joined by bars; every Pi (i >= 1)
 * carries a disc (each its own radius factor), P0 a ring marker.  Optionally
 * trails of past positions (of the last point, or of several) fade out over
 * `fade` seconds of age.  All shapes are
 * capsules and discs shaded by their signed distance in pixels, so edges are
 * antialiased analytically at any MSAA setting, and a trail never doubles up
 * where it overlaps itself.  The view maps a data window onto a pixel box
 * (origin top-left, as the overlay's axes box); drawing is clipped to it and
 * the rest of the frame gets the background colour.  Sizes are fractions of
 * the box's shorter side.  The scene knows nothing of what the chain is.
 */
#ifndef PDR_SCENE_H
#define PDR_SCENE_H

#include <stddef.h>

#include "frames/gl.h"

typedef struct pdr_scene pdr_scene;

typedef struct pdr_scene_style {
    float  background[4];  // RGBA, the whole frame
    float  bar[4];         // RGBA, bar fill
    float  bar_edge[4];    // RGBA, bar outline
    float  mass[4];        // RGBA, disc fill
    float  mass_edge[4];   // RGBA, disc outline
    float  pivot[4];       // RGBA, pivot ring
    float  pivot_hole[4];  // RGBA, inside the ring
    float  trail[4];       // RGBA, trail at age 0 (alpha = its strongest)
    double bar_width;      // fraction of the box side
    double mass_radius;    // fraction of the box side
    double pivot_radius;   // fraction of the box side
    double trail_width;    // fraction of the box side
    double edge_width;     // outline width, fraction of the box side
    int    trail_smooth;   // sub-segments per trail segment (Catmull-Rom), 1 = polyline
} pdr_scene_style;

typedef struct pdr_chain {
    int           npoint;      // points P0..P(npoint-1), npoint >= 1
    const double* xy;          // data coordinates (2*npoint)
    int           ntrail;      // trail points, oldest first; 0 = no trail
    const double* trail_xy;    // data coordinates (2*ntrail)
    const double* trail_age;   // age of each trail point, s (ntrail)
    double        trail_fade;  // age at which the trail has faded out, s (> 0)
    int           ntrails;     // polylines in trail_xy, ntrail points each, one after
                               // another (all share trail_age); 0 counts as 1
    const double* radius;      // disc radius of P1.. as a factor of mass_radius
                               // (npoint - 1), NULL = all 1
    const float*  color;       // RGB(A) of this chain's bars, discs and trail (outlines
                               // a darker shade; the trail keeps the style's alpha),
                               // NULL = the style's colours
} pdr_chain;

void pdr_scene_default_style(pdr_scene_style* st);
/* The GL context must be current; the scene uses it until destroyed. */
int  pdr_scene_create(pdr_scene** sc, pdr_gl* gl, const pdr_scene_style* st,
                      char* err, size_t errlen);
/* Maps [xmin,xmax] x [ymin,ymax] onto the box (bx, by, bw, bh), px, top-left origin. */
void pdr_scene_set_view(pdr_scene* sc, double xmin, double xmax, double ymin, double ymax,
                        int bx, int by, int bw, int bh);
/* Clears the frame and draws the chain into the context's framebuffer. */
int  pdr_scene_draw(pdr_scene* sc, const pdr_chain* c, char* err, size_t errlen);
/* The same for nchain >= 1 chains in one frame (an ensemble): all trails
 * first, then the chains in order, one pivot ring on top. */
int  pdr_scene_draw_chains(pdr_scene* sc, const pdr_chain* chains, int nchain, char* err, size_t errlen);
void pdr_scene_destroy(pdr_scene* sc);

#endif
