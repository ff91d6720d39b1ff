/* scenario — every setting of a run: defaults, INI files (libinih), --set
 * overrides and validation.
 *
 * A scenario starts from pd_scenario_default() (the published example, the
 * same values as assets/scenarios/seed.ini), then pd_scenario_load() reads a
 * file over it and pd_scenario_set() applies "section.key=value" overrides.
 * pd_scenario_finish() resolves per-link lists against `links` and checks
 * every value.  Each failing call returns a negative code and writes one line
 * into err that names the origin (file:line or the option), the key and the
 * value.  Limits (PD_MAX_*) keep absurd requests from exhausting memory.
 *
 * Values are checked for form (number, list, bool, format names) where they
 * are given, and for range and consistency in pd_scenario_finish(), so a
 * later --set may repair an earlier bad value, and `links` may change after
 * the lists and [initial] keys that depend on it.  Later assignments win; a
 * key given twice in one file is an error.  An empty file is valid (it
 * changes nothing), and so is a section without keys, whatever its name.
 * Files must be UTF-8 text without control characters, at most
 * PD_MAX_INI_BYTES long, with lines that fit libinih's line buffer (197
 * characters with Debian's build); the lists mass, length and formats may
 * continue on indented lines (libinih keeps a `;` comment on those as part
 * of the value).  Numbers are decimal (strtod/strtol in the C locale; hex,
 * nan and inf are rejected); integer keys also take integral values like
 * 1e4.  The PD_MAX_* limits hold whether or not frames or video are wanted.
 * Positions not given default to x_i = y_i = l_i/sqrt(2), rates to
 * x_id = 1, y_id = -1.  The public fields hold resolved values after
 * pd_scenario_default() and after each successful pd_scenario_finish().
 * After a failed call the scenario may be partly updated; free it.
 */
#ifndef PD_SCENARIO_H
#define PD_SCENARIO_H

#include <stddef.h>

#include "model/model_sens.h"

#define PD_MAX_LINKS    64
#define PD_MAX_SAMPLES  10000000
#define PD_MAX_FRAMES   100000
#define PD_MAX_PIXELS   (8192 * 8192)
#define PD_MAX_INI_BYTES (1 << 20)
#define PD_MAX_ENSEMBLE 1000          // chains of one ensemble animation
#define PD_MAX_ENSEMBLE_FRAMES 20000000  // chains x frames of one ensemble animation
/* Tolerances where IDA's error test means something; atol's upper bound is
 * relative to the shortest link. */
#define PD_MIN_RTOL     1e-14
#define PD_MAX_RTOL     1e-2
#define PD_MIN_ATOL     1e-20
#define PD_MAX_ATOL_REL 1e-2
/* An output spacing (samples, frames) must be at least this many times
 * DBL_EPSILON * max(|t0|, |tf|), the spacing of doubles near the times. */
#define PD_TIME_RESOLUTION 1e4
/* Shortest tf - t0, s. */
#define PD_MIN_SPAN     1e-100

/* x264's speed presets, fastest first: the values [animation] preset takes.
 * The one list: the check, the key's documented range and the messages use
 * it; render/video hands the name to libx264 as given. */
#define PD_X264_PRESET_NAMES "ultrafast, superfast, veryfast, faster, fast, medium, slow," \
                             " slower, veryslow, placebo"

enum pd_format {
    PD_FMT_PNG = 1 << 0,
    PD_FMT_SVG = 1 << 1,
    PD_FMT_PDF = 1 << 2,
};

enum pd_anim_format {
    PD_ANIM_MP4  = 1 << 0,
    PD_ANIM_WEBM = 1 << 1,
    PD_ANIM_GIF  = 1 << 2,
    PD_ANIM_APNG = 1 << 3,
};

enum pd_data_file {
    PD_DATA_CSV = 1 << 0,   // trajectory.csv
    PD_DATA_NPZ = 1 << 1,   // trajectory.npz
};

/* [model] */
typedef struct pd_scenario_model {
    int     links;        // number of links N
    double* mass;         // kg, per link (links)
    double* length;       // m, per link (links)
    double  gravity;      // m/s^2
    double  friction;     // N s/m, on each link's relative velocity
    double  spring;       // N m/rad, between consecutive links
} pd_scenario_model;

/* [initial] x_i, y_i relative to P_{i-1}, and their rates (also given as
 * theta<i>/omega<i>: degrees from the downward vertical, ccw) */
typedef struct pd_scenario_initial {
    double* pos;          // m, (x1, y1, x2, y2, ...) (2*links)
    double* vel;          // m/s, (x1d, y1d, ...) (2*links)
} pd_scenario_initial;

/* [solver] */
typedef struct pd_scenario_solver {
    double  t0, tf;       // s
    double  rtol, atol;   // relative; in the units of each state
    int     samples;      // output rows on [t0, tf]
    long    max_steps;    // IDA steps allowed per output interval
    long    max_total_steps;  // IDA steps allowed for the whole run
    int     formulation;  // enum pd_formulation (model/formulation.h)
    int     method;       // enum pd_method, `auto` resolved for the formulation
} pd_scenario_solver;

/* A phase-space variable with a value: theta<i> or omega<i> of link i (an
 * entry of [analysis] section, or of [animation] ensemble_spread). */
enum pd_phase_var { PD_VAR_THETA, PD_VAR_OMEGA };
#define PD_SECTION_MAX_COND 4
typedef struct pd_section_term {
    int     var;          // enum pd_phase_var
    int     link;         // 0-based
    int     op;           // 0 '=' (the surface), +1 '>', -1 '<'
    double  value;        // deg or deg/s
} pd_section_term;
#define PD_MAX_SPREAD 8   // keys of one ensemble_spread list

/* [animation] */
typedef struct pd_scenario_animation {
    int     fps;          // 1/s, frames per played s (per simulated s at speed 1)
    int     width, height;  // px
    double  trail;        // s of trail behind the last mass, 0 = off
    int     crf;          // x264 constant rate factor
    char*   preset;       // x264 preset name
    int     msaa;         // GL samples per pixel: 1 (shapes antialias themselves), 2 or 4
    unsigned formats;     // enum pd_anim_format bits (video files when output.video)
    int     gif_width;    // px of the GIF and APNG (height keeps the aspect)
    double  speed;        // simulated s per played s (0.25 = four times slower)
    double  t_start, t_end;  // s, the simulated range shown (default t0, tf)
    int     trail_all;    // trail behind every mass (1) or the last only (0)
    int     ensemble;     // chains drawn: the run and ensemble - 1 perturbed starts (1 = off)
    double  ensemble_spread;  // rad on theta1 (a number given), else NaN (a key list)
    int     nspread;      // perturbed keys (1..PD_MAX_SPREAD): chain k starts with each
    pd_section_term spread[PD_MAX_SPREAD];  // var<i> moved by k * value (rad, rad/s; op unused)
} pd_scenario_animation;

/* [figures] analysis: the dynamics figures (issue 19) */
enum pd_analysis_fig {
    PD_AFIG_PHASE    = 1 << 0,   // figures/phase.*: theta_i against omega_i
    PD_AFIG_POINCARE = 1 << 1,   // figures/poincare.* and poincare.csv
    PD_AFIG_SPECTRUM = 1 << 2,   // figures/spectrum.*, analysis.frequencies_hz
};

/* [figures] */
typedef struct pd_scenario_figures {
    int     width, height;  // px of the diagnostics figure
    int     torque_height;  // px of the torque-direction figure
    double  dpi;            // px/in
    unsigned analysis;      // enum pd_analysis_fig bits ([figures] analysis)
} pd_scenario_figures;

/* A surface of section ([analysis] section, "theta1=0,omega1>0"): the
 * surface var = value, and conditions var > value or var < value that a
 * crossing must meet.  theta in degrees (a surface on theta<i> is the
 * wrapped angle: theta_i = value modulo 360), omega in deg/s. */
typedef struct pd_section {
    pd_section_term surface;                   // op 0
    int             ncond;                     // conditions (0..PD_SECTION_MAX_COND)
    pd_section_term cond[PD_SECTION_MAX_COND]; // op +1 or -1
} pd_section;

/* [analysis] (this task's keys) */
typedef struct pd_scenario_analysis {
    pd_section section;   // surface of section of the Poincare figure
    char*      section_text;  // as given, for messages and JSON
} pd_scenario_analysis;

/* [output] */
typedef struct pd_scenario_output {
    char*   dir;          // the output directory
    unsigned formats;     // enum pd_format bits
    int     frames;       // write PNG frames
    int     video;        // write the animation files of animation.formats
    unsigned data_files;  // enum pd_data_file bits
    double  max_memory;   // bytes a run may hold; 0 = auto (see pipeline/preflight.h)
} pd_scenario_output;

/* [analysis] sensitivities, lyapunov: the tangent dynamics (issue 19) */
typedef struct pd_scenario_tangent {
    int     nsens;        // sensitivity parameters, 0 = none
    pd_sens_param sens[PD_SENS_MAX(PD_MAX_LINKS)];  // canonical order (model_sens.h) (nsens)
    int     lyapunov;     // Lyapunov exponent and FTLE wanted
} pd_scenario_tangent;

typedef struct pd_scenario {
    pd_scenario_model     model;
    pd_scenario_initial   initial;
    pd_scenario_solver    solver;
    pd_scenario_animation animation;
    pd_scenario_figures   figures;
    pd_scenario_output    output;
    pd_scenario_tangent   tangent;
    pd_scenario_analysis  analysis;
    /* where each value came from, for messages after parsing */
    char*   source;       // last file loaded, "<embedded default>" or "<default>"
    void*   priv;         // parser state (origins of keys, raw lists)
} pd_scenario;

struct json_object;

/* Built-in defaults (equal to seed.ini), resolved.  0 or PD_ERR_NOMEM. */
int  pd_scenario_default(pd_scenario* s);
/* path == NULL reads the embedded default scenario. */
int  pd_scenario_load(pd_scenario* s, const char* path, char* err, size_t errlen);
/* INI text of len bytes (any bytes; checked like a file); messages name
 * origin:line.  _string takes a NUL-terminated text. */
int  pd_scenario_load_buffer(pd_scenario* s, const char* data, size_t len,
                             const char* origin, char* err, size_t errlen);
int  pd_scenario_load_string(pd_scenario* s, const char* text, const char* origin,
                             char* err, size_t errlen);
/* Later loads pass over [section] (a name that is not a scenario section):
 * `pendulum sweep` reads its [sweep] from the same file.  0 or PD_ERR_INPUT. */
int  pd_scenario_ignore_section(pd_scenario* s, const char* section);
/* "section.key=value", as given to --set. */
int  pd_scenario_set(pd_scenario* s, const char* assignment, char* err, size_t errlen);
int  pd_scenario_finish(pd_scenario* s, char* err, size_t errlen);
void pd_scenario_free(pd_scenario* s);
/* Adds one object per section (model, initial, solver, animation, figures,
 * output) holding every resolved value, defaults included, to obj.  0 or a
 * negative code. */
int  pd_scenario_to_json(const pd_scenario* s, struct json_object* obj);

/* One documented key, from the table the parser reads: a fixed key, or an
 * [initial] pattern such as "x<i>d" (i = link index).  Strings are static;
 * unit is "" for a value without one. */
typedef struct pd_key_info {
    const char* section;
    const char* name;     // key, or pattern with <i>
    const char* type;     // integer, number, list, boolean, text or formats
    const char* def;      // built-in default as text
    const char* unit;
    const char* range;    // what pd_scenario_finish() accepts
    const char* desc;     // one line of meaning
} pd_key_info;
/* The i-th key (0, 1, ...) in section order; 0, or -1 past the last. */
int  pd_scenario_key_info(int i, pd_key_info* out);
/* The text key section.name was last given (NULL if unknown or unset). */
const char* pd_scenario_value(const pd_scenario* s, const char* section, const char* name);

/* A comma list of figure format names (png, svg, pdf; any case, blanks
 * around entries) as enum pd_format bits, read as [output] formats is: the
 * one mapping of those names.  An empty list gives 0 bits.  0, or
 * PD_ERR_INPUT with why saying which entry is wrong. */
int  pd_scenario_parse_formats(const char* text, unsigned* bits, char* why, size_t size);
/* [analysis] section text ("theta1=0,omega1>0": one surface var=value,
 * then conditions var>value or var<value; var theta<i> or omega<i>,
 * i <= links) into sec.  0, or PD_ERR_INPUT with why saying what is wrong. */
int  pd_scenario_parse_section(const char* text, int links, pd_section* sec, char* why, size_t size);
/* [figures] analysis: a comma list of phase, poincare, spectrum (empty =
 * none) as enum pd_analysis_fig bits.  0, or PD_ERR_INPUT with why. */
int  pd_scenario_parse_analysis_figs(const char* text, unsigned* bits, char* why, size_t size);
/* [animation] ensemble_spread: a number >= 0 (rad on theta1; *number set,
 * else NaN) or a list "theta1:1e-3, omega2:-0.01" (rad, rad/s, any sign,
 * at most PD_MAX_SPREAD, links <= links).  0, or PD_ERR_INPUT with why. */
int  pd_scenario_parse_spread(const char* text, int links, double* number, int* n,
                              pd_section_term* terms, char* why, size_t size);

/* 1 if name is one of PD_X264_PRESET_NAMES, spelled as x264 does. */
int  pd_scenario_preset_known(const char* name);

/* The embedded default, byte for byte assets/scenarios/seed.ini. */
extern const char pd_seed_ini[];

#endif
