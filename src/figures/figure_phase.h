/* figure_phase — the dynamics figures of one run (issue 19), on render/plot:
 *   figures/phase.*     theta_i against omega_i, one panel per link, each
 *                       path coloured by time (viridis, colorbar "time");
 *                       angles wrapped to (-180, 180] deg, the path broken
 *                       where it wraps, so all panels share one x axis;
 *   figures/poincare.*  the section's crossings as dots: theta_j against
 *                       omega_j of link 2 (link 1 when the surface is on
 *                       another link, or the chain has one link);
 *   figures/spectrum.*  each link's angle PSD, log scale, the dominant
 *                       frequencies as dashed vertical lines.
 * Each builder takes the figure settings (size, dpi, alert) and sets its
 * own title and labels.  0 or a negative code (-EINVAL, -ENOMEM).
 */
#ifndef PD_FIGURE_PHASE_H
#define PD_FIGURE_PHASE_H

#include "analysis/analysis.h"
#include "data/trajectory.h"
#include "plot/plot.h"

int pd_phase_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs, const pd_traj* tr);
/* The link whose theta/omega the Poincare figure plots (0-based). */
int pd_poincare_link(const pd_section* sec, int nlink);
int pd_poincare_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs,
                       const pd_section* sec, const pd_section_points* pts);
int pd_spectrum_figure(pdp_figure** out, pdr_text* text, const pdp_figure_settings* fs,
                       const pd_spectrum* sp);

#endif
