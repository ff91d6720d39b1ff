/* scenario_keys — the one table of scenario keys and the lookups over it.
 *
 * The fixed keys are rows of key_defs (below), indexed by enum key_id; the
 * [initial] keys are patterns (x<i>, theta<i>, ...), one slot per link and
 * component.  Lookups map section.name to a slot and back, give a slot's
 * type and default, say why a name is unknown (listing the known ones) and
 * hand the documented rows out through pd_scenario_key_info().
 */
#include "scenario/scenario_internal.h"

#include <stdio.h>
#include <string.h>

/* The one key table: the parser reads section, name, type and default; the
 * unit, range and description are what `pendulum scenario`, its --keys
 * list, the generated man page pendulum-scenario(5) and the shell
 * completion show.  A range states what pd_scenario_finish() accepts. */
#define STR_(x) #x
#define STR(x)  STR_(x)
static const struct key_def {
    const char* section;
    const char* name;
    enum vtype  type;
    const char* def;      // built-in default, the value seed.ini gives
    const char* unit;     // "" when the value has none
    const char* range;    // accepted values, as the documentation states them
    const char* desc;     // one line of meaning
} key_defs[N_FIXED] = {
    [KEY_LINKS]         = {"model", "links", T_INT, "2", "",
                           "1.." STR(PD_MAX_LINKS), "number of links N of the chain"},
    [KEY_MASS]          = {"model", "mass", T_LIST, "1.0", "kg",
                           "> 0; one value for all links or N values",
                           "mass at the end of each link"},
    [KEY_LENGTH]        = {"model", "length", T_LIST, "2.0", "m",
                           "> 0; one value for all links or N values", "length of each link"},
    [KEY_GRAVITY]       = {"model", "gravity", T_REAL, "9.81", "m/s^2", ">= 0",
                           "gravitational acceleration, pointing down (-y)"},
    [KEY_FRICTION]      = {"model", "friction", T_REAL, "0.0", "N s/m", ">= 0",
                           "viscous friction on each link's velocity relative to the link before"},
    [KEY_SPRING]        = {"model", "spring", T_REAL, "17.5", "N m/rad", ">= 0",
                           "torsion spring between consecutive links"},
    [KEY_T0]            = {"solver", "t0", T_REAL, "0.0", "s", "< tf", "start time"},
    [KEY_TF]            = {"solver", "tf", T_REAL, "10.0", "s",
                           "> t0; (tf - t0) * fps + 1 <= " STR(PD_MAX_FRAMES)
                           " frames when frames or video are written", "end time"},
    [KEY_RTOL]          = {"solver", "rtol", T_REAL, "1e-10", "", "1e-14..0.01",
                           "IDA relative tolerance"},
    [KEY_ATOL]          = {"solver", "atol", T_REAL, "1e-10", "", ">= 1e-20; at most 0.01 x the shortest link",
                           "IDA absolute tolerance, in the units of each state"},
    [KEY_SAMPLES]       = {"solver", "samples", T_INT, "500", "",
                           "2.." STR(PD_MAX_SAMPLES),
                           "rows of trajectory.csv, evenly spaced on [t0, tf]"},
    [KEY_MAX_STEPS]     = {"solver", "max_steps", T_INT, "100000", "", ">= 1",
                           "IDA steps allowed per output interval"},
    [KEY_FPS]           = {"animation", "fps", T_INT, "15", "1/s", "1..1000",
                           "frames per second of simulated time"},
    [KEY_WIDTH]         = {"animation", "width", T_INT, "700", "px",
                           ">= 16; width * height <= 8192 * 8192", "frame width"},
    [KEY_HEIGHT]        = {"animation", "height", T_INT, "700", "px",
                           ">= 16; width * height <= 8192 * 8192", "frame height"},
    [KEY_TRAIL]         = {"animation", "trail", T_REAL, "2.0", "s", ">= 0",
                           "length of the fading trail behind the last mass, 0 = none"},
    [KEY_CRF]           = {"animation", "crf", T_INT, "18", "", "0..51",
                           "x264 constant rate factor (lower is better and larger)"},
    [KEY_PRESET]        = {"animation", "preset", T_TEXT, "veryfast", "",
                           PD_X264_PRESET_NAMES, "x264 speed preset"},
    [KEY_MSAA]          = {"animation", "msaa", T_INT, "1", "samples/px", "1, 2 or 4",
                           "GL multisampling (1 = off; the shapes antialias themselves)"},
    [KEY_FIG_WIDTH]     = {"figures", "width", T_INT, "800", "px",
                           ">= 16; width * height <= 8192 * 8192", "width of both figures"},
    [KEY_FIG_HEIGHT]    = {"figures", "height", T_INT, "900", "px",
                           ">= 16; width * height <= 8192 * 8192",
                           "height of the diagnostics figure"},
    [KEY_TORQUE_HEIGHT] = {"figures", "torque_height", T_INT, "300", "px",
                           ">= 16; width * torque_height <= 8192 * 8192",
                           "height of the torque-direction figure"},
    [KEY_DPI]           = {"figures", "dpi", T_REAL, "100", "px/in", "1..10000",
                           "pixels per inch: PDF and SVG size = px * 72 / dpi pt"},
    [KEY_DIR]           = {"output", "dir", T_TEXT, "out", "", "a non-empty path",
                           "output directory (-o DIR)"},
    [KEY_FORMATS]       = {"output", "formats", T_FORMATS, "png,svg,pdf", "",
                           "comma list of png, svg, pdf; empty = no figures",
                           "figure formats (-f LIST)"},
    [KEY_FRAMES]        = {"output", "frames", T_BOOL, "1", "",
                           "1/0, true/false, yes/no, on/off", "write PNG frames (--no-frames)"},
    [KEY_VIDEO]         = {"output", "video", T_BOOL, "1", "",
                           "1/0, true/false, yes/no, on/off", "write animation.mp4 (--no-video)"},
    [KEY_MAX_TOTAL_STEPS] = {"solver", "max_total_steps", T_INT, "10000000", "", ">= 1",
                           "IDA steps allowed over the whole run; the run then stops with its"
                           " partial data like any solver failure"},
    [KEY_MAX_MEMORY]    = {"output", "max_memory", T_TEXT, "auto", "bytes",
                           "auto (half of the usable physical memory) or a size with an optional"
                           " K, M, G or T suffix (powers of 1024), at least 1M",
                           "memory a run may hold (samples, frames, figures); larger runs are"
                           " refused up front"},
    [KEY_FORMULATION]   = {"solver", "formulation", T_TEXT, "ha-index1", "",
                           "ha-index1, ggl, index1, index3, ode-projection, minimal",
                           "how the chain is integrated: Hiller-Anantharaman stabilized index 1"
                           " (IDA), Gear-Gupta-Leimkuhler index 2 (IDA), acceleration-level index 1"
                           " (IDA, drifts), position-level index 3 (IDA), the index-1 ODE projected"
                           " onto both constraints (ARKODE or CVODE), or absolute link angles (ARKODE or"
                           " CVODE)"},
    [KEY_METHOD]        = {"solver", "method", T_TEXT, "auto", "",
                           "auto; bdf; adams (minimal only); erk (ode-projection, minimal)",
                           "integration method: BDF (IDA, CVODE), Adams-Moulton (CVODE) or"
                           " explicit Dormand-Prince 5(4) (ARKODE); auto is bdf for the IDA"
                           " formulations and erk for ode-projection and minimal (bdf when strong"
                           " friction makes the chain stiff)"},
    [KEY_ANIM_FORMATS]  = {"animation", "formats", T_TEXT, "mp4", "",
                           "comma list of mp4, webm, gif, apng",
                           "animation files: H.264 MP4, VP9 WebM, GIF (one palette, gif_width"
                           " wide), APNG"},
    [KEY_GIF_WIDTH]     = {"animation", "gif_width", T_INT, "400", "px", "16..8192",
                           "width of animation.gif (height in proportion)"},
    [KEY_SPEED]         = {"animation", "speed", T_REAL, "1", "", "0.01..1000000",
                           "playback speed: simulated seconds per second of video (0.25 = four"
                           " times slower)"},
    [KEY_T_START]       = {"animation", "t_start", T_TEXT, "t0", "s", "t0 <= t_start < tf",
                           "first simulated time animated (t0 = the run's start)"},
    [KEY_T_END]         = {"animation", "t_end", T_TEXT, "tf", "s", "t_start < t_end <= tf",
                           "last simulated time animated (tf = the run's end)"},
    [KEY_TRAIL_MASSES]  = {"animation", "trail_masses", T_TEXT, "last", "", "last or all",
                           "which masses leave a trail"},
    [KEY_DATA]          = {"output", "data", T_TEXT, "csv", "", "csv, npz or both",
                           "trajectory file format: trajectory.csv and/or numpy's trajectory.npz"},
    [KEY_SENSITIVITIES] = {"analysis", "sensitivities", T_TEXT, "none", "",
                           "none (or empty), or a comma list of initial (every theta<i>, omega<i>), model"
                           " (every mass<i>, length<i>, gravity, friction, spring) and those names;"
                           " IDA formulations only",
                           "forward sensitivities d<state>/d<param> (IDAS, error-controlled):"
                           " sensitivity.csv, trajectory.npz, figures/sensitivity; per rad, rad/s,"
                           " kg, m, m/s^2, N s/m, N m/rad, at fixed initial angles and rates"},
    [KEY_LYAPUNOV]      = {"analysis", "lyapunov", T_BOOL, "0", "",
                           "1/0, true/false, yes/no, on/off; IDA formulations only",
                           "largest Lyapunov exponent (Benettin) and FTLE over [t0, tf] from the"
                           " tangent dynamics, metric Euclidean in (theta [rad], omega [rad/s]):"
                           " summary.json analysis.lyapunov_max, analysis.ftle, figures/lyapunov"},
    [KEY_FIG_ANALYSIS]  = {"figures", "analysis", T_TEXT, "none", "",
                           "comma list of phase, poincare, spectrum; none (or empty) = none",
                           "dynamics figures: phase portraits (figures/phase.*), the Poincare section"
                           " (figures/poincare.*, poincare.csv), the power spectrum of the angles"
                           " (figures/spectrum.*, analysis.frequencies_hz in summary.json)"},
    [KEY_SECTION]       = {"analysis", "section", T_TEXT, "theta1=0,omega1>0", "deg, deg/s",
                           "VAR=VALUE[,VAR>VALUE|VAR<VALUE]...; VAR theta<i> or omega<i>, i <= links;"
                           " at most 4 conditions",
                           "surface of section of the Poincare figure, found by root finding (theta"
                           " wrapped: theta_i = VALUE modulo 360), and the conditions a crossing must"
                           " meet"},
    [KEY_ENSEMBLE]      = {"animation", "ensemble", T_INT, "1", "", "1.." STR(PD_MAX_ENSEMBLE)
                           "; ensemble x frames <= " STR(PD_MAX_ENSEMBLE_FRAMES),
                           "chains in the animation: the run and ensemble - 1 runs from perturbed starts,"
                           " each its own colour with a fading trail (1 = the run alone)"},
    [KEY_ENSEMBLE_SPREAD] = {"animation", "ensemble_spread", T_TEXT, "1e-3", "rad, rad/s",
                           "a number >= 0, or a list of up to 8 theta<i>:VALUE / omega<i>:VALUE"
                           " (any sign), i <= links",
                           "perturbation of the ensemble's starts: chain k (k = 0 .. ensemble - 1)"
                           " starts with link 1 turned by k * ensemble_spread rad, its rate unchanged;"
                           " a list moves each theta<i> (rad) or omega<i> (rad/s) named by k * VALUE"},
};

static const char* const section_names[] = {
    "model", "initial", "solver", "animation", "figures", "output", "analysis",
};

/* Component suffixes of the [initial] keys, in slot order. */
static const char* const initial_kind[INIT_KINDS] = {"x", "y", "xd", "yd", "theta", "omega"};

/* The [initial] keys, one pattern per component (slot order), documented
 * like the fixed keys; i runs over the links. */
static const struct key_def initial_defs[INIT_KINDS] = {
    {"initial", "x<i>", T_REAL, "l_i/sqrt(2)", "m", "-1e6 to 1e6; i = 1..links",
     "end of link i relative to the end of link i-1 (or the pivot), to the right"},
    {"initial", "y<i>", T_REAL, "l_i/sqrt(2)", "m", "-1e6 to 1e6; i = 1..links",
     "the same, upward"},
    {"initial", "x<i>d", T_REAL, "1", "m/s", "-1e6 to 1e6; i = 1..links", "rate of x<i>"},
    {"initial", "y<i>d", T_REAL, "-1", "m/s", "-1e6 to 1e6; i = 1..links", "rate of y<i>"},
    {"initial", "theta<i>", T_REAL, "(x<i>,y<i>)", "deg", "-1e6 to 1e6; i = 1..links",
     "absolute angle of link i from the downward vertical, counter-clockwise positive;"
     " instead of x<i>, y<i> (never with them)"},
    {"initial", "omega<i>", T_REAL, "0", "deg/s", "-1e6 to 1e6; i = 1..links",
     "rate of theta<i>; instead of x<i>d, y<i>d"},
};

int pd_scn_known_section(const char* section)
{
    for (size_t i = 0; i < COUNT(section_names); i++)
        if (strcmp(section, section_names[i]) == 0) return 1;
    return 0;
}

/* Slot of [initial] name: x<i>, y<i>, x<i>d, y<i>d with i = 1..PD_MAX_LINKS
 * written without leading zeros.  -1 if the name has another form, -2 if
 * the form is right but i is too large. */
static int initial_slot(const char* name)
{
    int c;
    const char* p = name + 1;
    if (name[0] == 'x') c = 0;
    else if (name[0] == 'y') c = 1;
    else if (strncmp(name, "theta", 5) == 0) c = INIT_THETA, p = name + 5;
    else if (strncmp(name, "omega", 5) == 0) c = INIT_OMEGA, p = name + 5;
    else return -1;
    if (*p < '1' || *p > '9') return -1;
    long i = 0;
    int big = 0;
    for (; *p >= '0' && *p <= '9'; p++) {
        i = i * 10 + (*p - '0');
        if (i > PD_MAX_LINKS) {
            big = 1;
            i = PD_MAX_LINKS;
        }
    }
    if (*p == 'd' && c < 2) {
        c += 2;
        p++;
    }
    if (*p) return -1;
    if (big) return -2;
    return KEY_INITIAL + INIT_KINDS * (int)(i - 1) + c;
}

/* Slot of section.name, or -1. */
int pd_scn_find_slot(const char* section, const char* name)
{
    if (strcmp(section, "initial") == 0) {
        int k = initial_slot(name);
        return k >= 0 ? k : -1;
    }
    for (int k = 0; k < N_FIXED; k++)
        if (strcmp(section, key_defs[k].section) == 0 && strcmp(name, key_defs[k].name) == 0)
            return k;
    return -1;
}

enum vtype pd_scn_slot_type(int k)
{
    return k < N_FIXED ? key_defs[k].type : T_REAL;
}

const char* pd_scn_slot_default(int k)
{
    return key_defs[k].def;
}

const char* pd_scn_slot_section(int k)
{
    return k < N_FIXED ? key_defs[k].section : "initial";
}

const char* pd_scn_slot_name(int k, char* buf, size_t size)
{
    if (k < N_FIXED) return key_defs[k].name;
    int r = k - KEY_INITIAL;
    const char* kind = initial_kind[r % INIT_KINDS];
    if (r % INIT_KINDS >= INIT_THETA) snprintf(buf, size, "%s%d", kind, r / INIT_KINDS + 1);
    else snprintf(buf, size, "%c%d%s", kind[0], r / INIT_KINDS + 1, kind + 1);
    return buf;
}

/* Why section.name is unknown, listing what is known. */
void pd_scn_unknown_key_why(const char* section, const char* name, char* why, size_t size)
{
    if (!*section) {
        snprintf(why, size, "key outside any [section]");
    } else if (strcmp(section, "sweep") == 0) {
        // `pendulum sweep` reads its [sweep] from the same file (and tells
        // the reader to pass it over); a run is one scenario
        snprintf(why, size, "a [sweep] section is for `pendulum sweep FILE`, which runs every point of it;"
                 " `pendulum run` takes one scenario");
    } else if (!pd_scn_known_section(section)) {
        size_t o = (size_t)snprintf(why, size, "unknown section (known:");
        for (size_t i = 0; i < COUNT(section_names) && o < size; i++)
            o += (size_t)snprintf(why + o, size - o, " %s", section_names[i]);
        if (o < size) snprintf(why + o, size - o, ")");
    } else if (strcmp(section, "initial") == 0) {
        if (initial_slot(name) == -2)
            snprintf(why, size, "link index beyond the limit of %d links", PD_MAX_LINKS);
        else
            snprintf(why, size, "unknown key (known: x<i>, y<i>, x<i>d, y<i>d, theta<i>, omega<i> for link i)");
    } else {
        size_t o = (size_t)snprintf(why, size, "unknown key (known:");
        for (int k = 0; k < N_FIXED && o < size; k++)
            if (strcmp(key_defs[k].section, section) == 0)
                o += (size_t)snprintf(why + o, size - o, " %s", key_defs[k].name);
        if (o < size) snprintf(why + o, size - o, ")");
    }
}

static const char* type_name(enum vtype t)
{
    switch (t) {
    case T_INT:     return "integer";
    case T_REAL:    return "number";
    case T_LIST:    return "list";
    case T_BOOL:    return "boolean";
    case T_TEXT:    return "text";
    case T_FORMATS: return "formats";
    }
    return "?";
}

static void fill_info(const struct key_def* d, pd_key_info* out)
{
    *out = (pd_key_info){
        .section = d->section, .name = d->name, .type = type_name(d->type),
        .def = d->def ? d->def : "", .unit = d->unit ? d->unit : "",
        .range = d->range ? d->range : "", .desc = d->desc ? d->desc : "",
    };
}

int pd_scenario_key_info(int i, pd_key_info* out)
{
    if (i < 0) return -1;
    for (size_t s = 0; s < COUNT(section_names); s++) {
        if (strcmp(section_names[s], "initial") == 0) {
            if (i < (int)COUNT(initial_defs)) {
                fill_info(&initial_defs[i], out);
                return 0;
            }
            i -= (int)COUNT(initial_defs);
            continue;
        }
        for (int k = 0; k < N_FIXED; k++) {
            if (strcmp(key_defs[k].section, section_names[s]) != 0) continue;
            if (i-- == 0) {
                fill_info(&key_defs[k], out);
                return 0;
            }
        }
    }
    return -1;
}
