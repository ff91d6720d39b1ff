/* figures — the report figures of a run, built on render/plot:
 * figures/diagnostics.{png,svg,pdf}, figures/torque_direction.{png,svg,pdf},
 * figures/path.{png,svg,pdf} (figure_path.h)
 * and report.pdf (both figures as vectors plus a summary page).
 */
#ifndef PD_FIGURES_H
#define PD_FIGURES_H

#include <stddef.h>
#include "scenario/scenario.h"
#include "data/trajectory.h"
#include "plot/canvas.h"
#include "analysis/analysis.h"

/* The figure file formats in the order they are written: each enum
 * pd_format bit ([output] formats, pd_scenario_parse_formats()) with the
 * render format that writes it. */
typedef struct pd_figure_format {
    unsigned   bit;    // enum pd_format
    pdr_format fmt;
} pd_figure_format;
#define PD_FIGURE_NFORMATS 3
extern const pd_figure_format pd_figure_formats[PD_FIGURE_NFORMATS];

/* One section of the report's summary page: title and key/value lines. */
typedef struct pd_report_section {
    const char*        title;
    int                n;
    const char* const* key;    // (n)
    const char* const* value;  // (n)
} pd_report_section;

typedef struct pd_figures_input {
    const pd_traj*           traj;
    double                   friction;        // for the energy panel's title
    int                      njoint;
    const int*               nswitch;         // switch count per joint (njoint)
    const double* const*     switch_t;        // switch times per joint (njoint)[nswitch]
    const char*              stopped_early;   // NULL, or why the run ended before tf
    int                      nsection;
    const pd_report_section* section;         // summary page (nsection)
    const char*              font_file;       // the font's file (pd_figures_font)
    /* issue 19: the dynamics figures (figure_phase.h) */
    unsigned                 analysis;        // enum pd_analysis_fig bits to draw
    const pd_section*        surface;         // the surface of section (with POINCARE)
    const pd_section_points* section_points;  // its crossings, NULL = none
    const pd_spectrum*       spectrum;        // the angles' spectrum, NULL = none
} pd_figures_input;

/* The font file every drawing command draws with: requested (the command
 * context's: PENDULUM_FONT_FILE, else the build's) when it loads, else
 * fontconfig's match for DejaVu Sans — *fallback = 1 and warn says so, for
 * the output then depends on the machine.  0, or PD_ERR_RENDER with err
 * naming the file. */
int pd_figures_font(const char* requested, char* used, size_t usedlen, int* fallback,
                    char* warn, size_t warnlen, char* err, size_t errlen);

/* Writes the figures in formats (enum pd_format bits, [output] formats) at
 * the sizes of fig into <outdir>/figures/ and <outdir>/report.pdf.
 * Returns 0, PD_ERR_INPUT (unwritable place), PD_ERR_OUTPUT (a write failed:
 * disk, quota, file-size limit), PD_ERR_NOMEM or PD_ERR_RENDER with err set. */
int pd_figures_write(const pd_figures_input* in, const pd_scenario_figures* fig, unsigned formats,
                     const char* outdir, char* err, size_t errlen);

#endif
