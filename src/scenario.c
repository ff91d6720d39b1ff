/* scenario — settings from defaults, INI text (libinih) and --set, checked.
 *
 * Every key has a slot holding the text it was last given, where it came
 * from and when.  Setting a key checks only the form of its value; all
 * ranges and cross-key rules wait for pd_scenario_finish(), which parses the
 * slots again into the public fields.  Keeping text and origin per key lets
 * finish() name the file line or option behind any value it rejects.
 *
 * libinih is driven through ini_parse_stream() with our own line reader for
 * files and strings alike: Debian's libinih calls the handler without a
 * line number (INI_HANDLER_LINENO 0) and silently splits lines longer than
 * its buffer, so the reader counts lines and rejects the long ones itself.
 */
#include "scenario.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <ini.h>
#include <json-c/json.h>

#include "formulation.h"
#include "pd_error.h"

#define ORIGIN_DEFAULT  "<default>"
#define ORIGIN_EMBEDDED "<embedded default>"

enum { MAX_CRF = 51, MIN_DPI = 1, MAX_DPI = 10000, MAX_FPS = 1000, MIN_SIDE = 16, MAX_SET_VALUE = 4096 };
/* How much of a value or key a message quotes before "...". */
enum { QUOTE_VALUE = 72, QUOTE_KEY = 40 };

enum vtype { T_INT, T_REAL, T_LIST, T_BOOL, T_TEXT, T_FORMATS };

enum key_id {
    KEY_LINKS, KEY_MASS, KEY_LENGTH, KEY_GRAVITY, KEY_FRICTION, KEY_SPRING,
    KEY_T0, KEY_TF, KEY_RTOL, KEY_ATOL, KEY_SAMPLES, KEY_MAX_STEPS, KEY_MAX_TOTAL_STEPS,
    KEY_FORMULATION, KEY_METHOD,
    KEY_FPS, KEY_WIDTH, KEY_HEIGHT, KEY_TRAIL, KEY_CRF, KEY_PRESET, KEY_MSAA,
    /* issue #12: animation formats, time, scene */
    KEY_ANIM_FORMATS, KEY_GIF_WIDTH, KEY_SPEED, KEY_T_START, KEY_T_END, KEY_TRAIL_MASSES,
    KEY_FIG_WIDTH, KEY_FIG_HEIGHT, KEY_TORQUE_HEIGHT, KEY_DPI,
    KEY_DIR, KEY_FORMATS, KEY_FRAMES, KEY_VIDEO, KEY_DATA, KEY_MAX_MEMORY,
    N_FIXED,
    /* [initial]: slot N_FIXED + INIT_KINDS*(i-1) + c, c = x, y, xd, yd,
     * theta, omega of link i */
    KEY_INITIAL = N_FIXED,
    INIT_KINDS = 6,
    INIT_THETA = 4, INIT_OMEGA = 5,
    N_SLOTS = N_FIXED + INIT_KINDS * PD_MAX_LINKS,
};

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
                           "ultrafast, superfast, veryfast, faster, fast, medium, slow,"
                           " slower, veryslow, placebo", "x264 speed preset"},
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
                           " onto both constraints (CVODE), or absolute link angles (CVODE)"},
    [KEY_METHOD]        = {"solver", "method", T_TEXT, "auto", "",
                           "auto; bdf; adams (minimal only); erk (ode-projection, minimal)",
                           "integration method: BDF (IDA, CVODE), Adams-Moulton (CVODE) or"
                           " explicit Dormand-Prince 5(4) (ARKODE); auto is bdf for the IDA"
                           " formulations and erk for ode-projection and minimal"},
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
};

static const char* const section_names[] = {
    "model", "initial", "solver", "animation", "figures", "output",
};

/* Component suffixes of the [initial] keys, in slot order. */
static const char* const initial_kind[INIT_KINDS] = {"x", "y", "xd", "yd", "theta", "omega"};

/* The [initial] keys, one pattern per component (slot order), documented
 * like the fixed keys; i runs over the links. */
static const struct key_def initial_defs[INIT_KINDS] = {
    {"initial", "x<i>", T_REAL, "l_i/sqrt(2)", "m", "any number; i = 1..links",
     "end of link i relative to the end of link i-1 (or the pivot), to the right"},
    {"initial", "y<i>", T_REAL, "l_i/sqrt(2)", "m", "any number; i = 1..links",
     "the same, upward"},
    {"initial", "x<i>d", T_REAL, "1", "m/s", "any number; i = 1..links", "rate of x<i>"},
    {"initial", "y<i>d", T_REAL, "-1", "m/s", "any number; i = 1..links", "rate of y<i>"},
    {"initial", "theta<i>", T_REAL, "(x<i>,y<i>)", "deg", "any number; i = 1..links",
     "absolute angle of link i from the downward vertical, counter-clockwise positive;"
     " instead of x<i>, y<i> (never with them)"},
    {"initial", "omega<i>", T_REAL, "0", "deg/s", "any number; i = 1..links",
     "rate of theta<i>; instead of x<i>d, y<i>d"},
};

static const char* const x264_presets[] = {
    "ultrafast", "superfast", "veryfast", "faster", "fast",
    "medium", "slow", "slower", "veryslow", "placebo",
};

static const struct format_name { const char* name; unsigned bit; } format_names[] = {
    {"png", PD_FMT_PNG}, {"svg", PD_FMT_SVG}, {"pdf", PD_FMT_PDF},
};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

typedef struct slot {
    char* value;    // text as given, NULL while unset
    char* origin;   // "path:line", "--set a.b=c" or ORIGIN_DEFAULT
    long  seq;      // assignment order, to blame the later of two values
    int   load;     // the load that gave it (0 = none), to find duplicates
    int   line;     // its line in that load
} slot;

typedef struct state {
    slot keys[N_SLOTS];  // (N_SLOTS)
    long seq;            // assignments so far
    int  loads;          // loads so far
    char skip[32];       // a section loads pass over (pd_scenario_ignore_section), "" = none
} state;

/* ---------------------------------------------------------------- text -- */

static char* dup_range(const char* p, size_t n)
{
    char* d = malloc(n + 1);
    if (d) {
        memcpy(d, p, n);
        d[n] = '\0';
    }
    return d;
}

static char* dup_printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static char* dup_printf(const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return NULL;
    char* d = malloc((size_t)n + 1);
    if (!d) return NULL;
    va_start(ap, fmt);
    vsnprintf(d, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return d;
}

/* Text made safe for a one-line message: control bytes as \xNN, cut after
 * max characters with "...".  out holds at least 4 * max + 4 bytes. */
static const char* quote(char* out, size_t size, const char* text, size_t max)
{
    size_t o = 0, i = 0;
    for (; text[i] && i < max && o + 5 < size; i++) {
        unsigned char c = (unsigned char)text[i];
        if (c < 0x20 || c == 0x7f) o += (size_t)snprintf(out + o, size - o, "\\x%02x", c);
        else out[o++] = (char)c;
    }
    if (text[i] && o + 4 <= size) {
        memcpy(out + o, "...", 3);
        o += 3;
    }
    out[o] = '\0';
    return out;
}

static void say(char* err, size_t errlen, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(char* err, size_t errlen, const char* fmt, ...)
{
    if (!err || !errlen) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

static void trim_range(const char** b, const char** e)
{
    while (*b < *e && isspace((unsigned char)**b)) (*b)++;
    while (*e > *b && isspace((unsigned char)(*e)[-1])) (*e)--;
}

/* ---------------------------------------------------------------- keys -- */

static int known_section(const char* section)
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
static int find_slot(const char* section, const char* name)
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

static enum vtype slot_type(int k)
{
    return k < N_FIXED ? key_defs[k].type : T_REAL;
}

static const char* slot_section(int k)
{
    return k < N_FIXED ? key_defs[k].section : "initial";
}

static const char* slot_name(int k, char* buf, size_t size)
{
    if (k < N_FIXED) return key_defs[k].name;
    int r = k - KEY_INITIAL;
    const char* kind = initial_kind[r % INIT_KINDS];
    if (r % INIT_KINDS >= INIT_THETA) snprintf(buf, size, "%s%d", kind, r / INIT_KINDS + 1);
    else snprintf(buf, size, "%c%d%s", kind[0], r / INIT_KINDS + 1, kind + 1);
    return buf;
}

/* Why section.name is unknown, listing what is known. */
static void unknown_key_why(const char* section, const char* name, char* why, size_t size)
{
    if (!*section) {
        snprintf(why, size, "key outside any [section]");
    } else if (!known_section(section)) {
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

const char* pd_scenario_value(const pd_scenario* s, const char* section, const char* name)
{
    const state* st = s ? s->priv : NULL;
    if (!st || !section || !name) return NULL;
    int k = find_slot(section, name);
    return k < 0 ? NULL : st->keys[k].value;
}

/* -------------------------------------------------------------- values -- */

/* Each parser returns 0, or -1 with the reason in why. */

static int parse_real(const char* text, double* out, char* why, size_t size)
{
    const char* p = text;
    while (isspace((unsigned char)*p)) p++;
    if (!*p) {
        snprintf(why, size, "empty, expected a number");
        return -1;
    }
    const char* digits = p + (*p == '+' || *p == '-');
    if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
        snprintf(why, size, "not a decimal number");
        return -1;
    }
    char* end;
    errno = 0;
    double v = strtod(p, &end);
    int range = errno == ERANGE;
    if (end == p) {
        snprintf(why, size, "not a number");
        return -1;
    }
    while (isspace((unsigned char)*end)) end++;
    if (*end) {
        snprintf(why, size, "not a number (trailing '%c')", isprint((unsigned char)*end) ? *end : '?');
        return -1;
    }
    if (!isfinite(v)) {
        snprintf(why, size, range ? "out of range of a double" : "not a finite number");
        return -1;
    }
    /* ERANGE with a finite result is an underflow to (nearly) zero: keep it. */
    *out = v;
    return 0;
}

static int parse_int(const char* text, long* out, char* why, size_t size)
{
    const char* p = text;
    while (isspace((unsigned char)*p)) p++;
    if (!*p) {
        snprintf(why, size, "empty, expected an integer");
        return -1;
    }
    char* end;
    errno = 0;
    long v = strtol(p, &end, 10);
    int range = errno == ERANGE;
    if (end != p) {
        while (isspace((unsigned char)*end)) end++;
        if (!*end) {
            if (range) {
                snprintf(why, size, "out of range of an integer");
                return -1;
            }
            *out = v;
            return 0;
        }
    }
    /* Integral values written like 1e4 or 500.0 are accepted too. */
    double d;
    if (parse_real(p, &d, why, size) < 0) {
        if (strncmp(why, "not a number", 12) == 0) snprintf(why, size, "not an integer");
        return -1;
    }
    if (d != floor(d)) {
        snprintf(why, size, "not an integer");
        return -1;
    }
    if (!(d >= (double)LONG_MIN && d < -(double)LONG_MIN)) {
        snprintf(why, size, "out of range of an integer");
        return -1;
    }
    *out = (long)d;
    return 0;
}

static int parse_bool(const char* text, int* out, char* why, size_t size)
{
    static const char* const yes[] = {"1", "true", "yes", "on"};
    static const char* const no[] = {"0", "false", "no", "off"};
    const char* b = text;
    const char* e = text + strlen(text);
    trim_range(&b, &e);
    size_t n = (size_t)(e - b);
    for (size_t i = 0; i < COUNT(yes); i++) {
        if (n == strlen(yes[i]) && strncasecmp(b, yes[i], n) == 0) {
            *out = 1;
            return 0;
        }
        if (n == strlen(no[i]) && strncasecmp(b, no[i], n) == 0) {
            *out = 0;
            return 0;
        }
    }
    snprintf(why, size, "not a boolean (expected 1/0, true/false, yes/no, on/off)");
    return -1;
}

/* Comma-separated entries of text; calls each(entry, index, ctx) on the
 * trimmed entry.  An empty text has no entries; an empty entry is an error. */
typedef int (*entry_fn)(const char* b, size_t n, int index, void* ctx, char* why, size_t size);

static int for_entries(const char* text, entry_fn each, void* ctx, char* why, size_t size)
{
    const char* b = text;
    const char* e = text + strlen(text);
    trim_range(&b, &e);
    if (b == e) return 0;
    int index = 0;
    for (const char* p = b;; index++) {
        const char* comma = memchr(p, ',', (size_t)(e - p));
        const char* q = comma ? comma : e;
        const char* eb = p;
        const char* ee = q;
        trim_range(&eb, &ee);
        if (eb == ee) {
            snprintf(why, size, "entry %d is empty", index + 1);
            return -1;
        }
        if (each(eb, (size_t)(ee - eb), index, ctx, why, size) < 0) return -1;
        if (!comma) break;
        p = comma + 1;
    }
    return 0;
}

typedef struct list { double v[PD_MAX_LINKS]; int n; } list;

static int list_entry(const char* b, size_t n, int index, void* ctx, char* why, size_t size)
{
    list* l = ctx;
    if (index >= PD_MAX_LINKS) {
        snprintf(why, size, "more than %d entries (the link limit)", PD_MAX_LINKS);
        return -1;
    }
    char tmp[64];
    char sub[96];
    if (n >= sizeof tmp) {
        snprintf(why, size, "entry %d is not a number", index + 1);
        return -1;
    }
    memcpy(tmp, b, n);
    tmp[n] = '\0';
    if (parse_real(tmp, &l->v[index], sub, sizeof sub) < 0) {
        snprintf(why, size, "entry %d '%s' is %s", index + 1, tmp, sub);
        return -1;
    }
    l->n = index + 1;
    return 0;
}

static int parse_list(const char* text, list* out, char* why, size_t size)
{
    out->n = 0;
    if (for_entries(text, list_entry, out, why, size) < 0) return -1;
    if (out->n == 0) {
        snprintf(why, size, "empty, expected one number or a comma list");
        return -1;
    }
    return 0;
}

static int format_entry(const char* b, size_t n, int index, void* ctx, char* why, size_t size)
{
    unsigned* bits = ctx;
    for (size_t i = 0; i < COUNT(format_names); i++) {
        if (n == strlen(format_names[i].name) && strncasecmp(b, format_names[i].name, n) == 0) {
            *bits |= format_names[i].bit;
            return 0;
        }
    }
    snprintf(why, size, "entry %d '%.*s' is not a format (expected png, svg, pdf)",
             index + 1, (int)(n < QUOTE_KEY ? n : QUOTE_KEY), b);
    return -1;
}

static int parse_formats(const char* text, unsigned* out, char* why, size_t size)
{
    *out = 0;
    return for_entries(text, format_entry, out, why, size);
}

/* [output] max_memory: "auto" (0) or bytes with an optional K/M/G/T
 * suffix (powers of 1024, an optional trailing B or iB); at least 1 MiB. */
static int parse_size(const char* text, double* out)
{
    const char* b = text;
    const char* e = text + strlen(text);
    trim_range(&b, &e);
    if (e - b == 4 && strncasecmp(b, "auto", 4) == 0) {
        *out = 0;
        return 0;
    }
    char num[64];
    size_t n = (size_t)(e - b);
    if (n == 0 || n >= sizeof num) return -1;
    memcpy(num, b, n);
    num[n] = 0;
    char* end;
    errno = 0;
    double v = strtod(num, &end);
    if (end == num || !isfinite(v) || (num[0] == '0' && (num[1] == 'x' || num[1] == 'X'))) return -1;
    static const char units[] = "KMGT";
    const char* u = *end ? strchr(units, toupper((unsigned char)*end)) : NULL;
    if (*end && !u) return -1;
    if (u) {
        v *= pow(1024.0, (double)(u - units + 1));
        end++;
        if (*end == 'i' || *end == 'I') end++;
        if (*end == 'b' || *end == 'B') end++;
    } else if (*end == 'b' || *end == 'B') {
        end++;
    }
    if (*end || !(v >= 1024.0 * 1024.0) || v > 9e18) return -1;
    *out = v;
    return 0;
}

/* The form check done when a key is set. */
static int check_form(enum vtype type, const char* text, char* why, size_t size)
{
    long i;
    double r;
    int b;
    unsigned f;
    list* l;
    int rc;
    switch (type) {
    case T_INT:     return parse_int(text, &i, why, size);
    case T_REAL:    return parse_real(text, &r, why, size);
    case T_BOOL:    return parse_bool(text, &b, why, size);
    case T_FORMATS: return parse_formats(text, &f, why, size);
    case T_TEXT:
        for (const char* p = text; *p; p++) {
            if ((unsigned char)*p < 0x20 || *p == 0x7f) {
                snprintf(why, size, "contains a control character");
                return -1;
            }
        }
        return 0;
    case T_LIST:
        l = malloc(sizeof *l);
        if (!l) {
            snprintf(why, size, "out of memory");
            return -1;
        }
        rc = parse_list(text, l, why, size);
        free(l);
        return rc;
    }
    return -1;
}

/* The form check for one line of a file: a list may still continue on
 * the next (indented) line, so it may be empty or end in a comma for now;
 * check_loaded() checks the whole value once the file is read. */
static int check_line_form(enum vtype type, const char* text, char* why, size_t size)
{
    if (type != T_LIST && type != T_FORMATS) return check_form(type, text, why, size);
    const char* b = text;
    const char* e = text + strlen(text);
    trim_range(&b, &e);
    if (e > b && e[-1] == ',') e--;
    if (e == b) return 0;
    char* head = dup_range(b, (size_t)(e - b));
    if (!head) {
        snprintf(why, size, "out of memory");
        return -1;
    }
    int rc = check_form(type, head, why, size);
    free(head);
    return rc;
}

/* ------------------------------------------------------------ messages -- */

/* "<origin>: [section] key = 'value': why" */
static void report(char* err, size_t errlen, const char* origin, const char* section,
                   const char* name, const char* value, const char* why)
{
    char qo[4 * 256 + 4], qs[4 * QUOTE_KEY + 4], qn[4 * QUOTE_KEY + 4], qv[4 * QUOTE_VALUE + 4];
    char qw[4 * 512 + 4];   // why may quote user text too
    say(err, errlen, "%s: [%s] %s = '%s': %s", quote(qo, sizeof qo, origin, 256),
        quote(qs, sizeof qs, section, QUOTE_KEY), quote(qn, sizeof qn, name, QUOTE_KEY),
        quote(qv, sizeof qv, value ? value : "", QUOTE_VALUE), quote(qw, sizeof qw, why, 512));
}

static int report_slot(const state* st, int k, char* err, size_t errlen, const char* fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int report_slot(const state* st, int k, char* err, size_t errlen, const char* fmt, ...)
{
    char why[512], name[16];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    const slot* sl = &st->keys[k];
    report(err, errlen, sl->origin ? sl->origin : ORIGIN_DEFAULT, slot_section(k),
           slot_name(k, name, sizeof name), sl->value, why);
    return PD_ERR_INPUT;
}

/* ---------------------------------------------------------- assignment -- */

static void slot_clear(slot* sl)
{
    free(sl->value);
    free(sl->origin);
    memset(sl, 0, sizeof *sl);
}

/* Stores value into slot k; takes origin (malloc'ed) in any case. */
static int slot_store(state* st, int k, const char* value, char* origin, int load, int line)
{
    char* v = strdup(value);
    if (!v || !origin) {
        free(v);
        free(origin);
        return PD_ERR_NOMEM;
    }
    slot* sl = &st->keys[k];
    free(sl->value);
    free(sl->origin);
    sl->value = v;
    sl->origin = origin;
    sl->seq = ++st->seq;
    sl->load = load;
    sl->line = line;
    return 0;
}

/* ---------------------------------------------------------- INI input -- */

typedef struct loader {
    state*      st;
    const char* name;      // file name or origin label for messages
    int         load;      // this load's number
    /* the line reader over the text */
    const char* p;         // next unread byte
    const char* end;       // end of text
    int         line;      // lines handed to libinih
    const char* buf;       // libinih's line buffer (last read)
    size_t      bufsize;   // its size
    int         long_line; // first line too long for the buffer, 0 = none
    size_t      room;      // characters a line may have
    /* first error found by the handler */
    int         status;    // 0 or negative code
    int         err_line;
    char*       err;
    size_t      errlen;
} loader;

/* A "[section]" line with more than a comment after the ']': libinih
 * would silently drop the rest. */
static int section_junk(const char* p, size_t n)
{
    const char* e = p + n;
    while (p < e && isspace((unsigned char)*p)) p++;
    if (p == e || *p != '[') return 0;
    const char* close = memchr(p, ']', (size_t)(e - p));
    if (!close) return 0;  // libinih reports the missing ']' itself
    for (p = close + 1; p < e && isspace((unsigned char)*p); p++) {}
    return p < e && *p != ';' && *p != '#';
}

/* fgets for libinih over the text in memory, counting lines. */
static char* read_line(char* str, int num, void* stream)
{
    loader* L = stream;
    if (L->status || L->long_line || L->p >= L->end || num < 4) return NULL;
    const char* nl = memchr(L->p, '\n', (size_t)(L->end - L->p));
    const char* stop = nl ? nl + 1 : L->end;
    size_t len = (size_t)(stop - L->p);
    size_t text = len - (nl != NULL);
    if (text && L->p[text - 1] == '\r') text--;
    L->line++;
    /* libinih needs room for "\r\n" and the terminator after a line. */
    L->room = (size_t)num - 3;
    if (text > L->room) {
        L->long_line = L->line;
        return NULL;
    }
    if (section_junk(L->p, text)) {
        L->status = PD_ERR_INPUT;
        L->err_line = L->line;
        char ql[4 * QUOTE_VALUE + 4], tmp[QUOTE_VALUE + 2];
        size_t m = text < sizeof tmp - 1 ? text : sizeof tmp - 1;
        memcpy(tmp, L->p, m);
        tmp[m] = '\0';
        say(L->err, L->errlen, "%s:%d: '%s': text after the section header's ']' (expected "
            "[section], optionally followed by a ; or # comment)", L->name, L->line,
            quote(ql, sizeof ql, tmp, QUOTE_VALUE));
        return NULL;
    }
    memcpy(str, L->p, len);
    str[len] = '\0';
    L->buf = str;
    L->bufsize = (size_t)num;
    L->p = stop;
    return str;
}

static int handler_fail(loader* L, int rc)
{
    L->status = rc;
    L->err_line = L->line;
    return 0;
}


/* libinih's callback for each name = value (and each continuation line). */
static int on_pair(void* user, const char* section, const char* name, const char* value)
{
    loader* L = user;
    state* st = L->st;
    char why[512];
    char* joined = NULL;
    int rc = PD_ERR_INPUT;
    if (L->status) return 0;
    if (st->skip[0] && strcmp(section, st->skip) == 0) return 1;
    char* origin = dup_printf("%s:%d", L->name, L->line);
    if (!origin) return handler_fail(L, PD_ERR_NOMEM);
    /* libinih passes a continuation line's value with the previous name,
     * kept outside the line buffer; a new pair's name lies inside it. */
    uintptr_t np = (uintptr_t)name, bp = (uintptr_t)L->buf;
    int continued = !(L->buf && np >= bp && np < bp + L->bufsize);

    int k = find_slot(section, name);
    if (k < 0) {
        unknown_key_why(section, name, why, sizeof why);
        goto fail;
    }
    slot* sl = &st->keys[k];
    enum vtype type = slot_type(k);
    if (continued) {
        if ((type != T_LIST && type != T_FORMATS) || sl->load != L->load || !sl->value) {
            snprintf(why, sizeof why, "an indented line continues the value above, which is not"
                     " a list (remove the indentation)");
            goto fail;
        }
        size_t n = strlen(sl->value);
        int sep = n && sl->value[n - 1] != ',' && value[0] != ',';
        joined = dup_printf("%s%s%s", sl->value, sep ? "," : "", value);
        if (!joined) {
            rc = PD_ERR_NOMEM;
            snprintf(why, sizeof why, "out of memory");
            goto fail;
        }
        value = joined;
    } else if (sl->load == L->load) {
        snprintf(why, sizeof why, "duplicate key, first given on line %d", sl->line);
        goto fail;
    }
    if (check_line_form(type, value, why, sizeof why) < 0) goto fail;
    if (continued) {
        /* The value keeps the origin of its first line. */
        free(origin);
        origin = strdup(sl->origin);
        rc = slot_store(st, k, value, origin, L->load, sl->line);
    } else {
        rc = slot_store(st, k, value, origin, L->load, L->line);
    }
    origin = NULL;
    free(joined);
    if (rc < 0) {
        say(L->err, L->errlen, "%s:%d: out of memory", L->name, L->line);
        return handler_fail(L, rc);
    }
    return 1;

fail:
    report(L->err, L->errlen, origin, section, name, value, why);
    free(origin);
    free(joined);
    return handler_fail(L, rc);
}

/* Length of the UTF-8 sequence at p, or 0 if it is invalid. */
static size_t utf8_len(const unsigned char* p, size_t n)
{
    unsigned lo = 0x80, hi = 0xbf;
    size_t need;
    if (p[0] >= 0xc2 && p[0] <= 0xdf) {
        need = 1;
    } else if (p[0] >= 0xe0 && p[0] <= 0xef) {
        need = 2;
        if (p[0] == 0xe0) lo = 0xa0;   // overlong
        if (p[0] == 0xed) hi = 0x9f;   // surrogates
    } else if (p[0] >= 0xf0 && p[0] <= 0xf4) {
        need = 3;
        if (p[0] == 0xf0) lo = 0x90;   // overlong
        if (p[0] == 0xf4) hi = 0x8f;   // beyond U+10FFFF
    } else {
        return 0;
    }
    if (n <= need || p[1] < lo || p[1] > hi) return 0;
    for (size_t i = 2; i <= need; i++)
        if (p[i] < 0x80 || p[i] > 0xbf) return 0;
    return need + 1;
}

/* A scenario is UTF-8 text without control characters: anything else is a
 * binary or mangled file, better named as such than parsed as garbage. */
static int check_text(const char* data, size_t len, const char* name, char* err, size_t errlen)
{
    char qn[4 * 256 + 4];
    quote(qn, sizeof qn, name, 256);
    if (len > PD_MAX_INI_BYTES) {
        say(err, errlen, "%s: larger than the limit of %d bytes for a scenario file", qn,
            PD_MAX_INI_BYTES);
        return PD_ERR_INPUT;
    }
    const unsigned char* u = (const unsigned char*)data;
    int line = 1;
    size_t bol = 0;
    for (size_t i = 0; i < len;) {
        unsigned c = u[i];
        size_t n = 1;
        if (c == '\n') {
            line++;
            bol = i + 1;
        } else if (c >= 0x80) {
            n = utf8_len(u + i, len - i);
            if (!n) {
                say(err, errlen, "%s:%d: byte 0x%02x at column %zu is not UTF-8 text", qn, line,
                    c, i - bol + 1);
                return PD_ERR_INPUT;
            }
        } else if (c == '\r' && (i + 1 >= len || u[i + 1] != '\n')) {
            // A lone CR would glue lines together for the parser (old Mac
            // line ends): every key after it would be taken as garbage.
            say(err, errlen, "%s:%d: carriage return without line feed at column %zu (CR line "
                "ends are not supported: save the file with LF or CRLF line ends)", qn, line,
                i - bol + 1);
            return PD_ERR_INPUT;
        } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
            say(err, errlen, "%s:%d: %s byte 0x%02x at column %zu: not a text file", qn, line,
                c ? "control" : "NUL", c, i - bol + 1);
            return PD_ERR_INPUT;
        }
        i += n;
    }
    return 0;
}

/* Line number n (from 1) of data, trimmed, quoted into out. */
static const char* quote_line(char* out, size_t size, const char* data, size_t len, int n)
{
    const char* p = data;
    const char* end = data + len;
    for (int i = 1; i < n && p < end; i++) {
        const char* nl = memchr(p, '\n', (size_t)(end - p));
        p = nl ? nl + 1 : end;
    }
    const char* nl = memchr(p, '\n', (size_t)(end - p));
    const char* e = nl ? nl : end;
    trim_range(&p, &e);
    char tmp[QUOTE_VALUE + 2];
    size_t m = (size_t)(e - p);
    if (m > QUOTE_VALUE + 1) m = QUOTE_VALUE + 1;   // quote() marks the cut
    memcpy(tmp, p, m);
    tmp[m] = '\0';
    return quote(out, size, tmp, QUOTE_VALUE);
}

int pd_scenario_load_buffer(pd_scenario* s, const char* data, size_t len, const char* origin,
                            char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    if (!origin) origin = "<string>";
    if (!st || (!data && len)) {
        say(err, errlen, "%s: no scenario to load into", origin);
        return PD_ERR_INPUT;
    }
    if (!data) data = "";
    int rc = check_text(data, len, origin, err, errlen);
    if (rc < 0) return rc;

    loader L = {
        .st = st, .name = origin, .load = ++st->loads,
        .p = data, .end = data + len, .err = err, .errlen = errlen,
    };
    int r = ini_parse_stream(read_line, &L, on_pair, &L);
    char qo[4 * 256 + 4], ql[4 * QUOTE_VALUE + 4];
    quote(qo, sizeof qo, origin, 256);
    if (r == -2) {
        say(err, errlen, "%s: out of memory", qo);
        return PD_ERR_NOMEM;
    }
    /* Report the first of: a line libinih could not parse (it keeps going
     * after those), the handler's error, a line too long for the buffer. */
    int syntax = r > 0 && !(L.status && r == L.err_line) ? r : 0;
    if (syntax && (!L.status || syntax < L.err_line) && (!L.long_line || syntax < L.long_line)) {
        say(err, errlen, "%s:%d: '%s': expected [section] or key = value", qo, syntax,
            quote_line(ql, sizeof ql, data, len, syntax));
        return PD_ERR_INPUT;
    }
    if (L.status) return L.status;
    if (L.long_line) {
        say(err, errlen, "%s:%d: line longer than %zu characters (a long list may continue on"
            " indented lines)", qo, L.long_line, L.room);
        return PD_ERR_INPUT;
    }
    /* Lists are complete now; check them whole. */
    for (int k = 0; k < N_FIXED; k++) {
        char why[512];
        if (st->keys[k].load != L.load) continue;
        if (check_form(key_defs[k].type, st->keys[k].value, why, sizeof why) < 0)
            return report_slot(st, k, err, errlen, "%s", why);
    }
    char* src = strdup(origin);
    if (!src) {
        say(err, errlen, "%s: out of memory", qo);
        return PD_ERR_NOMEM;
    }
    free(s->source);
    s->source = src;
    return 0;
}

int pd_scenario_load_string(pd_scenario* s, const char* text, const char* origin, char* err,
                            size_t errlen)
{
    return pd_scenario_load_buffer(s, text, text ? strlen(text) : 0, origin, err, errlen);
}

/* The whole file, at most PD_MAX_INI_BYTES + 1 bytes (check_text tells). */
static int read_file(const char* path, char** out, size_t* outlen, char* err, size_t errlen)
{
    char qp[4 * 256 + 4];
    quote(qp, sizeof qp, path, 256);
    char* data = NULL;
    size_t len = 0, cap = 0;
    int rc = PD_ERR_INPUT;
    FILE* f = fopen(path, "rb");
    if (!f) {
        say(err, errlen, "%s: cannot open: %s", qp, strerror(errno));
        return PD_ERR_INPUT;
    }
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
        say(err, errlen, "%s: is a directory, not a scenario file", qp);
        goto fail;
    }
    for (;;) {
        if (len == cap) {
            if (cap > PD_MAX_INI_BYTES) break;
            size_t ncap = cap ? 2 * cap : 4096;
            if (ncap > (size_t)PD_MAX_INI_BYTES + 1) ncap = (size_t)PD_MAX_INI_BYTES + 1;
            char* d = realloc(data, ncap);
            if (!d) {
                say(err, errlen, "%s: out of memory", qp);
                rc = PD_ERR_NOMEM;
                goto fail;
            }
            data = d;
            cap = ncap;
        }
        size_t n = fread(data + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    if (ferror(f)) {
        say(err, errlen, "%s: cannot read: %s", qp, strerror(errno));
        goto fail;
    }
    fclose(f);
    *out = data;
    *outlen = len;
    return 0;

fail:
    fclose(f);
    free(data);
    return rc;
}

int pd_scenario_load(pd_scenario* s, const char* path, char* err, size_t errlen)
{
    if (!path) return pd_scenario_load_string(s, pd_seed_ini, ORIGIN_EMBEDDED, err, errlen);
    char* data = NULL;
    size_t len = 0;
    int rc = read_file(path, &data, &len, err, errlen);
    if (rc < 0) return rc;
    rc = pd_scenario_load_buffer(s, data, len, path, err, errlen);
    free(data);
    return rc;
}

/* ------------------------------------------------------------- --set ---- */

int pd_scenario_ignore_section(pd_scenario* s, const char* section)
{
    state* st = s ? s->priv : NULL;
    if (!st || strlen(section) >= sizeof st->skip || known_section(section)) return PD_ERR_INPUT;
    snprintf(st->skip, sizeof st->skip, "%s", section);
    return 0;
}

int pd_scenario_set(pd_scenario* s, const char* assignment, char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    const char* a = assignment ? assignment : "";
    char qa[4 * 256 + 4], why[512];
    char *section = NULL, *name = NULL, *value = NULL, *origin = NULL;
    int rc = PD_ERR_INPUT;
    quote(qa, sizeof qa, a, 256);
    if (!st) {
        say(err, errlen, "--set '%s': no scenario to set", qa);
        return PD_ERR_INPUT;
    }
    const char* eq = strchr(a, '=');
    const char* dot = eq ? memchr(a, '.', (size_t)(eq - a)) : NULL;
    if (!dot) {
        say(err, errlen, "--set '%s': expected section.key=value", qa);
        return PD_ERR_INPUT;
    }
    const char *sb = a, *se = dot, *kb = dot + 1, *ke = eq, *vb = eq + 1, *ve = eq + strlen(eq);
    trim_range(&sb, &se);
    trim_range(&kb, &ke);
    trim_range(&vb, &ve);
    if (sb == se || kb == ke) {
        say(err, errlen, "--set '%s': expected section.key=value", qa);
        return PD_ERR_INPUT;
    }
    section = dup_range(sb, (size_t)(se - sb));
    name = dup_range(kb, (size_t)(ke - kb));
    value = dup_range(vb, (size_t)(ve - vb));
    origin = dup_printf("--set %s", a);
    if (!section || !name || !value || !origin) {
        say(err, errlen, "--set '%s': out of memory", qa);
        rc = PD_ERR_NOMEM;
        goto done;
    }
    int k = find_slot(section, name);
    if (k < 0) {
        unknown_key_why(section, name, why, sizeof why);
        report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    if (ve - vb > MAX_SET_VALUE) {
        snprintf(why, sizeof why, "longer than %d characters", MAX_SET_VALUE);
        report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    if (check_form(slot_type(k), value, why, sizeof why) < 0) {
        report(err, errlen, origin, section, name, value, why);
        goto done;
    }
    rc = slot_store(st, k, value, origin, 0, 0);
    origin = NULL;
    if (rc < 0) say(err, errlen, "--set '%s': out of memory", qa);

done:
    free(section);
    free(name);
    free(value);
    free(origin);
    return rc;
}

/* ----------------------------------------------------------- resolving -- */

/* Values re-parsed from the slots; a failure names the slot's origin.  One
 * getter per value type, all the same but for the parser. */
#define DEFINE_GETTER(name, type, parser)                                              \
    static int name(const state* st, int k, type* v, char* err, size_t errlen)        \
    {                                                                                   \
        char why[256];                                                                  \
        const char* t = st->keys[k].value;                                              \
        if (parser(t ? t : "", v, why, sizeof why) < 0)                                 \
            return report_slot(st, k, err, errlen, "%s", why);                          \
        return 0;                                                                       \
    }
DEFINE_GETTER(get_int, long, parse_int)
DEFINE_GETTER(get_real, double, parse_real)
DEFINE_GETTER(get_bool, int, parse_bool)
DEFINE_GETTER(get_list, list, parse_list)
DEFINE_GETTER(get_formats, unsigned, parse_formats)
#undef DEFINE_GETTER

/* Of two or three keys that conflict, the one assigned last is blamed. */
static int later(const state* st, int a, int b)
{
    return st->keys[b].seq > st->keys[a].seq ? b : a;
}

static const char* origin_of(const state* st, int k)
{
    return st->keys[k].origin ? st->keys[k].origin : ORIGIN_DEFAULT;
}

#define NEED(cond, k, ...)                                           \
    do {                                                             \
        if (!(cond)) {                                               \
            rc = report_slot(st, (k), err, errlen, __VA_ARGS__);     \
            goto fail;                                               \
        }                                                            \
    } while (0)

#define TRY(call)                       \
    do {                                \
        if ((rc = (call)) < 0) goto fail; \
    } while (0)

/* A per-link list: one value for all links or exactly `links` values, each
 * positive. */
static int resolve_list(const state* st, int k, long links, double* out, char* err, size_t errlen)
{
    list l;
    int rc = get_list(st, k, &l, err, errlen);
    if (rc < 0) return rc;
    if (l.n != 1 && l.n != links)
        return report_slot(st, k, err, errlen, "has %d entries; links = %ld (%s) needs 1 or %ld",
                           l.n, links, origin_of(st, KEY_LINKS), links);
    for (int i = 0; i < l.n; i++) {
        if (!(l.v[i] > 0)) {
            if (l.n == 1) return report_slot(st, k, err, errlen, "must be positive");
            return report_slot(st, k, err, errlen, "entry %d must be positive", i + 1);
        }
    }
    for (long i = 0; i < links; i++) out[i] = l.v[l.n == 1 ? 0 : i];
    return 0;
}

/* Sides of an image: each at least MIN_SIDE, their product within
 * PD_MAX_PIXELS. */
static int check_image(const state* st, int kw, int kh, long w, long h, char* err, size_t errlen)
{
    if (w < MIN_SIDE) return report_slot(st, kw, err, errlen, "must be at least %d", MIN_SIDE);
    if (h < MIN_SIDE) return report_slot(st, kh, err, errlen, "must be at least %d", MIN_SIDE);
    double px = (double)w * (double)h;
    if (px > PD_MAX_PIXELS)
        return report_slot(st, later(st, kw, kh), err, errlen,
                           "%ld x %ld = %.0f pixels exceeds the limit of %d", w, h, px,
                           PD_MAX_PIXELS);
    return 0;
}

static const struct format_name anim_format_names[] = {
    {"mp4", PD_ANIM_MP4}, {"webm", PD_ANIM_WEBM}, {"gif", PD_ANIM_GIF}, {"apng", PD_ANIM_APNG},
};

static int anim_format_entry(const char* b, size_t n, int index, void* ctx, char* why, size_t size)
{
    unsigned* bits = ctx;
    for (size_t i = 0; i < COUNT(anim_format_names); i++) {
        if (n == strlen(anim_format_names[i].name) && strncasecmp(b, anim_format_names[i].name, n) == 0) {
            *bits |= anim_format_names[i].bit;
            return 0;
        }
    }
    snprintf(why, size, "entry %d '%.*s' is not an animation format (expected mp4, webm, gif, apng)",
             index + 1, (int)(n < QUOTE_KEY ? n : QUOTE_KEY), b);
    return -1;
}

static int get_anim_formats(const state* st, int k, unsigned* out, char* err, size_t errlen)
{
    char why[256];
    *out = 0;
    if (for_entries(st->keys[k].value ? st->keys[k].value : "", anim_format_entry, out, why, sizeof why) < 0)
        return report_slot(st, k, err, errlen, "%s", why);
    return 0;
}

/* An optional time: empty = `dflt`. */
static int get_opt_time(const state* st, int k, double dflt, double* v, char* err, size_t errlen)
{
    const char* t = st->keys[k].value;
    // Unset, or the documented default's word: the run's own start or end.
    if (!t || !*t || !strcmp(t, k == KEY_T_START ? "t0" : "tf")) {
        *v = dflt;
        return 0;
    }
    char why[256];
    if (parse_real(t, v, why, sizeof why) < 0) return report_slot(st, k, err, errlen, "%s", why);
    return 0;
}

/* One of the words in `choices` (NULL-terminated); its index in *v. */
static int get_choice(const state* st, int k, const char* const* choices, int* v, char* err, size_t errlen)
{
    const char* t = st->keys[k].value ? st->keys[k].value : "";
    char words[128] = "";
    for (int i = 0; choices[i]; i++) {
        if (strcasecmp(t, choices[i]) == 0) {
            *v = i;
            return 0;
        }
        snprintf(words + strlen(words), sizeof words - strlen(words), "%s%s", i ? ", " : "", choices[i]);
    }
    return report_slot(st, k, err, errlen, "must be one of %s", words);
}

int pd_scenario_finish(pd_scenario* s, char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    if (!st) {
        say(err, errlen, "scenario: not initialised (call pd_scenario_default first)");
        return PD_ERR_INPUT;
    }
    int rc = 0;
    double *mass = NULL, *length = NULL, *pos = NULL, *vel = NULL;
    char *preset = NULL, *dir = NULL;
    long links, samples, max_steps, max_total_steps, fps, width, height, crf, msaa, fig_w, fig_h, torque_h;
    double gravity, friction, spring, t0, tf, rtol, atol, trail, dpi;
    unsigned formats, anim_formats;
    int frames, video, trail_all, data_files;
    long gif_width;
    double speed, t_start, t_end;
    char qbuf[32];

    /* [model] */
    TRY(get_int(st, KEY_LINKS, &links, err, errlen));
    NEED(links >= 1 && links <= PD_MAX_LINKS, KEY_LINKS, "must be between 1 and %d", PD_MAX_LINKS);
    mass = malloc((size_t)links * sizeof *mass);
    length = malloc((size_t)links * sizeof *length);
    pos = malloc(2 * (size_t)links * sizeof *pos);
    vel = malloc(2 * (size_t)links * sizeof *vel);
    if (!mass || !length || !pos || !vel) goto nomem;
    TRY(resolve_list(st, KEY_MASS, links, mass, err, errlen));
    TRY(resolve_list(st, KEY_LENGTH, links, length, err, errlen));
    TRY(get_real(st, KEY_GRAVITY, &gravity, err, errlen));
    NEED(gravity >= 0, KEY_GRAVITY, "must not be negative");
    TRY(get_real(st, KEY_FRICTION, &friction, err, errlen));
    NEED(friction >= 0, KEY_FRICTION, "must not be negative");
    TRY(get_real(st, KEY_SPRING, &spring, err, errlen));
    NEED(spring >= 0, KEY_SPRING, "must not be negative");

    /* [initial]: bars at 45 degrees, moving (1, -1), unless given */
    for (long i = 0; i < links; i++) {
        pos[2 * i] = pos[2 * i + 1] = length[i] * M_SQRT1_2;
        vel[2 * i] = 1.0;
        vel[2 * i + 1] = -1.0;
    }
    for (int k = KEY_INITIAL; k < N_SLOTS; k++) {
        if (!st->keys[k].value) continue;
        int r = k - KEY_INITIAL;
        long link = r / INIT_KINDS + 1;
        /* The embedded default describes its own links; with fewer links
         * asked for, its extra [initial] keys just fall away.  A user's
         * file or --set naming a missing link stays an error. */
        const char* from = st->keys[k].origin;
        if (link > links && from && strncmp(from, ORIGIN_EMBEDDED, strlen(ORIGIN_EMBEDDED)) == 0)
            continue;
        NEED(link <= links, k, "link %ld does not exist (links = %ld, %s)", link, links,
             origin_of(st, KEY_LINKS));
        if (r % INIT_KINDS >= INIT_THETA) continue;
        double* dst = (r % INIT_KINDS < 2 ? pos : vel) + 2 * (link - 1) + r % 2;
        TRY(get_real(st, k, dst, err, errlen));
    }
    /* theta<i>, omega<i>: absolute angle from the downward vertical,
     * counter-clockwise, and its rate, in degrees; instead of x/y (and
     * xd/yd) of that link, never with them.  A link placed by angle
     * without any rate starts at rest. */
    for (long i = 0; i < links; i++) {
        int kb = KEY_INITIAL + INIT_KINDS * (int)i;
        int kt = kb + INIT_THETA, kw = kb + INIT_OMEGA;
        for (int c = 0; c < 4; c++) {
            int ka = c < 2 ? kt : kw;
            NEED(!(st->keys[ka].value && st->keys[kb + c].value), later(st, ka, kb + c),
                 "cannot be combined with %s of the same link (%s): give the link by angle or by"
                 " coordinates", slot_name(later(st, ka, kb + c) == ka ? kb + c : ka, qbuf, sizeof qbuf),
                 origin_of(st, later(st, ka, kb + c) == ka ? kb + c : ka));
        }
        double* q = pos + 2 * i;
        double* v = vel + 2 * i;
        if (st->keys[kt].value) {
            double th;
            TRY(get_real(st, kt, &th, err, errlen));
            q[0] = length[i] * sin(th * M_PI / 180);
            q[1] = -length[i] * cos(th * M_PI / 180);
            if (!st->keys[kw].value && !st->keys[kb + 2].value && !st->keys[kb + 3].value)
                v[0] = v[1] = 0;
        }
        if (st->keys[kw].value) {
            double w;
            TRY(get_real(st, kw, &w, err, errlen));
            w *= M_PI / 180;
            v[0] = -w * q[1];  // d/dt l (sin th, -cos th) = omega (-y, x)
            v[1] = w * q[0];
        }
    }

    /* [solver] */
    TRY(get_real(st, KEY_T0, &t0, err, errlen));
    TRY(get_real(st, KEY_TF, &tf, err, errlen));
    if (!(tf > t0)) {
        if (later(st, KEY_T0, KEY_TF) == KEY_TF)
            NEED(0, KEY_TF, "must be greater than t0 = %s (%s)", st->keys[KEY_T0].value,
                 origin_of(st, KEY_T0));
        NEED(0, KEY_T0, "must be less than tf = %s (%s)", st->keys[KEY_TF].value,
             origin_of(st, KEY_TF));
    }
    NEED(isfinite(tf - t0), later(st, KEY_T0, KEY_TF),
         "tf - t0 = %s - (%s) overflows a double", st->keys[KEY_TF].value, st->keys[KEY_T0].value);
    // IDA multiplies time differences (e.g. (tstop - t) * h): below this
    // they underflow to zero and it refuses to step.
    NEED(tf - t0 >= PD_MIN_SPAN, later(st, KEY_T0, KEY_TF),
         "tf - t0 = %.3g s is below %g s, where the integrator's time arithmetic underflows",
         tf - t0, PD_MIN_SPAN);
    TRY(get_real(st, KEY_RTOL, &rtol, err, errlen));
    NEED(rtol > 0, KEY_RTOL, "must be positive");
    // Outside these ranges IDA's error test means nothing: below, double
    // precision cannot deliver it; above, the error is not controlled.
    NEED(rtol >= PD_MIN_RTOL && rtol <= PD_MAX_RTOL, KEY_RTOL, "must be between %g and %g",
         PD_MIN_RTOL, PD_MAX_RTOL);
    TRY(get_real(st, KEY_ATOL, &atol, err, errlen));
    NEED(atol > 0, KEY_ATOL, "must be positive");
    double lmin = length[0];
    for (long i = 1; i < links; i++) lmin = fmin(lmin, length[i]);
    NEED(atol >= PD_MIN_ATOL && atol <= PD_MAX_ATOL_REL * lmin, later(st, KEY_ATOL, KEY_LENGTH),
         "must be between %g and %g x the shortest link (%g m), i.e. at most %g", PD_MIN_ATOL,
         PD_MAX_ATOL_REL, lmin, PD_MAX_ATOL_REL * lmin);
    TRY(get_int(st, KEY_SAMPLES, &samples, err, errlen));
    NEED(samples >= 2, KEY_SAMPLES, "must be at least 2");
    NEED(samples <= PD_MAX_SAMPLES, KEY_SAMPLES, "exceeds the limit of %d", PD_MAX_SAMPLES);
    TRY(get_int(st, KEY_MAX_STEPS, &max_steps, err, errlen));
    NEED(max_steps >= 1, KEY_MAX_STEPS, "must be at least 1");
    TRY(get_int(st, KEY_MAX_TOTAL_STEPS, &max_total_steps, err, errlen));
    NEED(max_total_steps >= 1, KEY_MAX_TOTAL_STEPS, "must be at least 1");
    // Times near T are spaced DBL_EPSILON * T apart: an output spacing
    // needs many of those steps to be a time the integrator can reach.
    double tres = PD_TIME_RESOLUTION * DBL_EPSILON * fmax(fabs(t0), fabs(tf));
    double dts = (tf - t0) / (double)(samples - 1);
    NEED(dts >= tres, later(st, later(st, KEY_T0, KEY_TF), KEY_SAMPLES),
         "sample spacing (tf - t0)/(samples - 1) = %.3g s is below the %.3g s that times near "
         "%.3g s resolve (t0 = %s, tf = %s, samples = %s): move t0 and tf towards 0, widen them, "
         "or take fewer samples", dts, tres, fmax(fabs(t0), fabs(tf)), st->keys[KEY_T0].value,
         st->keys[KEY_TF].value, st->keys[KEY_SAMPLES].value);
    int formulation = pd_formulation_from_name(st->keys[KEY_FORMULATION].value);
    NEED(formulation >= 0, KEY_FORMULATION, "not a formulation (ha-index1, ggl, index1, index3, "
         "ode-projection, minimal)");
    int method = strcmp(st->keys[KEY_METHOD].value, "auto") == 0 && formulation >= 0
                     ? pd_formulation_default_method(formulation)
                     : pd_method_from_name(st->keys[KEY_METHOD].value);
    NEED(method >= 0, KEY_METHOD, "not a method (auto, bdf, adams, erk)");
    if (!pd_formulation_allows_method(formulation, method)) {
        const char* why = pd_formulation_is_ode(formulation)
            ? "CVODE's projection (CVodeSetProjFn) is BDF only; adams is for minimal"
            : "IDA is a BDF code; adams and erk are for ode-projection and minimal";
        if (later(st, KEY_FORMULATION, KEY_METHOD) == KEY_METHOD)
            NEED(0, KEY_METHOD, "is not available with formulation = %s (%s): %s",
                 st->keys[KEY_FORMULATION].value, origin_of(st, KEY_FORMULATION), why);
        NEED(0, KEY_FORMULATION, "cannot use method = %s (%s): %s",
             st->keys[KEY_METHOD].value, origin_of(st, KEY_METHOD), why);
    }

    /* [animation] */
    TRY(get_int(st, KEY_FPS, &fps, err, errlen));
    NEED(fps >= 1 && fps <= MAX_FPS, KEY_FPS, "must be between 1 and %d", MAX_FPS);
    // The frame limit only matters when frames or a video are drawn.
    int want_frames = 1, want_video = 1;
    TRY(get_bool(st, KEY_FRAMES, &want_frames, err, errlen));
    TRY(get_bool(st, KEY_VIDEO, &want_video, err, errlen));
    TRY(get_real(st, KEY_SPEED, &speed, err, errlen));
    NEED(speed >= 0.01 && speed <= 1e6, KEY_SPEED, "must be between 0.01 (100 times slower) and 1e6");
    TRY(get_opt_time(st, KEY_T_START, t0, &t_start, err, errlen));
    TRY(get_opt_time(st, KEY_T_END, tf, &t_end, err, errlen));
    NEED(t_start >= t0 && t_start < tf, KEY_T_START, "must be within [t0, tf) = [%.17g, %.17g)", t0, tf);
    NEED(t_end > t0 && t_end <= tf, KEY_T_END, "must be within (t0, tf] = (%.17g, %.17g]", t0, tf);
    if (!(t_end > t_start)) {
        if (later(st, KEY_T_START, KEY_T_END) == KEY_T_END)
            NEED(0, KEY_T_END, "must be greater than animation.t_start = %.17g", t_start);
        NEED(0, KEY_T_START, "must be less than animation.t_end = %.17g", t_end);
    }
    NEED(speed / (double)fps >= tres || !(want_frames || want_video),
         later(st, later(st, later(st, KEY_T0, KEY_TF), KEY_FPS), KEY_SPEED),
         "frame spacing speed/fps = %.3g s is below the %.3g s that times near %.3g s resolve "
         "(t0 = %s, tf = %s, fps = %s, speed = %s): move t0 and tf towards 0 or lower fps",
         speed / (double)fps, tres, fmax(fabs(t0), fabs(tf)), st->keys[KEY_T0].value,
         st->keys[KEY_TF].value, st->keys[KEY_FPS].value, st->keys[KEY_SPEED].value);
    double nframes = (t_end - t_start) * (double)fps / speed + 1;
    NEED(nframes <= PD_MAX_FRAMES || !(want_frames || want_video),
         later(st, later(st, later(st, KEY_T0, KEY_TF), KEY_FPS), KEY_SPEED),
         "(t_end - t_start) * fps / speed + 1 = %.*g frames exceeds the limit of %d (t0 = %s, tf = %s, fps = %s, speed = %s)",
         nframes < 1e15 ? 15 : 3, nframes, PD_MAX_FRAMES, st->keys[KEY_T0].value, st->keys[KEY_TF].value,
         st->keys[KEY_FPS].value, st->keys[KEY_SPEED].value);
    TRY(get_anim_formats(st, KEY_ANIM_FORMATS, &anim_formats, err, errlen));
    NEED(anim_formats, KEY_ANIM_FORMATS, "names no format (mp4, webm, gif, apng)");
    TRY(get_int(st, KEY_GIF_WIDTH, &gif_width, err, errlen));
    NEED(gif_width >= MIN_SIDE && gif_width <= 8192, KEY_GIF_WIDTH, "must be between %d and 8192", MIN_SIDE);
    static const char* const trail_choice[] = { "last", "all", NULL };
    TRY(get_choice(st, KEY_TRAIL_MASSES, trail_choice, &trail_all, err, errlen));
    TRY(get_int(st, KEY_WIDTH, &width, err, errlen));
    TRY(get_int(st, KEY_HEIGHT, &height, err, errlen));
    TRY(check_image(st, KEY_WIDTH, KEY_HEIGHT, width, height, err, errlen));
    TRY(get_int(st, KEY_MSAA, &msaa, err, errlen));
    NEED(msaa == 1 || msaa == 2 || msaa == 4, KEY_MSAA, "must be 1 (off), 2 or 4 samples per pixel");
    TRY(get_real(st, KEY_TRAIL, &trail, err, errlen));
    NEED(trail >= 0, KEY_TRAIL, "must not be negative");
    TRY(get_int(st, KEY_CRF, &crf, err, errlen));
    NEED(crf >= 0 && crf <= MAX_CRF, KEY_CRF, "must be between 0 and %d", MAX_CRF);
    int preset_ok = 0;
    for (size_t i = 0; i < COUNT(x264_presets); i++)
        preset_ok |= strcmp(st->keys[KEY_PRESET].value, x264_presets[i]) == 0;
    NEED(preset_ok, KEY_PRESET, "not an x264 preset (ultrafast, superfast, veryfast, faster, fast,"
         " medium, slow, slower, veryslow, placebo)");

    /* [figures] */
    TRY(get_int(st, KEY_FIG_WIDTH, &fig_w, err, errlen));
    TRY(get_int(st, KEY_FIG_HEIGHT, &fig_h, err, errlen));
    TRY(get_int(st, KEY_TORQUE_HEIGHT, &torque_h, err, errlen));
    TRY(check_image(st, KEY_FIG_WIDTH, KEY_FIG_HEIGHT, fig_w, fig_h, err, errlen));
    TRY(check_image(st, KEY_FIG_WIDTH, KEY_TORQUE_HEIGHT, fig_w, torque_h, err, errlen));
    TRY(get_real(st, KEY_DPI, &dpi, err, errlen));
    NEED(dpi >= MIN_DPI && dpi <= MAX_DPI, KEY_DPI, "must be between %d and %d", MIN_DPI, MAX_DPI);

    /* [output] */
    NEED(st->keys[KEY_DIR].value[0], KEY_DIR, "must not be empty");
    TRY(get_formats(st, KEY_FORMATS, &formats, err, errlen));
    TRY(get_bool(st, KEY_FRAMES, &frames, err, errlen));
    TRY(get_bool(st, KEY_VIDEO, &video, err, errlen));
    double max_memory = 0;
    NEED(parse_size(st->keys[KEY_MAX_MEMORY].value, &max_memory) == 0, KEY_MAX_MEMORY,
         "expected auto or a size in bytes with an optional K, M, G or T suffix (powers of 1024), "
         "at least 1M");
    static const char* const data_choice[] = { "csv", "npz", "both", NULL };
    TRY(get_choice(st, KEY_DATA, data_choice, &data_files, err, errlen));

    preset = strdup(st->keys[KEY_PRESET].value);
    dir = strdup(st->keys[KEY_DIR].value);
    if (!preset || !dir) goto nomem;

    free(s->mass);
    free(s->length);
    free(s->pos);
    free(s->vel);
    free(s->preset);
    free(s->dir);
    s->links = (int)links;
    s->mass = mass;
    s->length = length;
    s->gravity = gravity;
    s->friction = friction;
    s->spring = spring;
    s->pos = pos;
    s->vel = vel;
    s->t0 = t0;
    s->tf = tf;
    s->rtol = rtol;
    s->atol = atol;
    s->samples = (int)samples;
    s->max_steps = max_steps;
    s->max_total_steps = max_total_steps;
    s->max_memory = max_memory;
    s->formulation = formulation;
    s->method = method;
    s->fps = (int)fps;
    s->width = (int)width;
    s->height = (int)height;
    s->trail = trail;
    s->crf = (int)crf;
    s->msaa = (int)msaa;
    s->preset = preset;
    s->fig_width = (int)fig_w;
    s->fig_height = (int)fig_h;
    s->torque_height = (int)torque_h;
    s->dpi = dpi;
    s->dir = dir;
    s->formats = formats;
    s->frames = frames;
    s->video = video;
    s->anim_formats = anim_formats;
    s->gif_width = (int)gif_width;
    s->speed = speed;
    s->t_start = t_start;
    s->t_end = t_end;
    s->trail_all = trail_all;
    s->data_files = data_files == 0 ? PD_DATA_CSV : data_files == 1 ? PD_DATA_NPZ : PD_DATA_CSV | PD_DATA_NPZ;
    return 0;

nomem:
    say(err, errlen, "scenario: out of memory");
    rc = PD_ERR_NOMEM;
fail:
    free(mass);
    free(length);
    free(pos);
    free(vel);
    free(preset);
    free(dir);
    return rc;
}

#undef NEED
#undef TRY

/* ------------------------------------------------------------ lifetime -- */

int pd_scenario_default(pd_scenario* s)
{
    memset(s, 0, sizeof *s);
    state* st = calloc(1, sizeof *st);
    if (!st) return PD_ERR_NOMEM;
    s->priv = st;
    int rc = PD_ERR_NOMEM;
    for (int k = 0; k < N_FIXED; k++)
        if (slot_store(st, k, key_defs[k].def, strdup(ORIGIN_DEFAULT), 0, 0) < 0) goto fail;
    s->source = strdup(ORIGIN_DEFAULT);
    if (!s->source) goto fail;
    rc = pd_scenario_finish(s, NULL, 0);
    if (rc < 0) goto fail;
    return 0;

fail:
    pd_scenario_free(s);
    return rc;
}

void pd_scenario_free(pd_scenario* s)
{
    if (!s) return;
    state* st = s->priv;
    if (st) {
        for (int k = 0; k < N_SLOTS; k++) slot_clear(&st->keys[k]);
        free(st);
    }
    free(s->mass);
    free(s->length);
    free(s->pos);
    free(s->vel);
    free(s->preset);
    free(s->dir);
    free(s->source);
    memset(s, 0, sizeof *s);
}

/* ---------------------------------------------------------------- JSON -- */

/* The shortest text that reads back as v, so 9.81 stays "9.81". */
static struct json_object* jreal(double v)
{
    char buf[40];
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) break;
    }
    if (!strpbrk(buf, ".eEn")) strcat(buf, ".0");
    return json_object_new_double_s(v, buf);
}

/* A JSON string of text that may not be UTF-8 (a directory name from the
 * command line): each invalid byte becomes U+FFFD, so the JSON stays valid. */
static struct json_object* jtext(const char* text)
{
    size_t n = strlen(text), o = 0;
    char* buf = malloc(3 * n + 1);
    if (!buf) return NULL;
    const unsigned char* u = (const unsigned char*)text;
    for (size_t i = 0; i < n;) {
        size_t k = u[i] < 0x80 ? 1 : utf8_len(u + i, n - i);
        if (k) {
            memcpy(buf + o, text + i, k);
            o += k;
            i += k;
        } else {
            memcpy(buf + o, "\xef\xbf\xbd", 3);
            o += 3;
            i++;
        }
    }
    buf[o] = 0;
    struct json_object* j = json_object_new_string(buf);
    free(buf);
    return j;
}

/* Adds v (which may be NULL after a failed allocation) to o under key. */
static int put(struct json_object* o, const char* key, struct json_object* v)
{
    if (!v) return PD_ERR_NOMEM;
    if (json_object_object_add(o, key, v) < 0) {
        json_object_put(v);
        return PD_ERR_NOMEM;
    }
    return 0;
}

static int push(struct json_object* a, struct json_object* v)
{
    if (!v) return PD_ERR_NOMEM;
    if (json_object_array_add(a, v) < 0) {
        json_object_put(v);
        return PD_ERR_NOMEM;
    }
    return 0;
}

static struct json_object* jreal_array(const double* v, int n)
{
    struct json_object* a = json_object_new_array();
    for (int i = 0; a && i < n; i++) {
        if (push(a, jreal(v[i])) < 0) {
            json_object_put(a);
            return NULL;
        }
    }
    return a;
}

/* Names of the [initial] keys for components c0 and c0 + 1 of every link. */
static struct json_object* jinitial_keys(int links, int c0)
{
    struct json_object* a = json_object_new_array();
    char name[16];
    for (int k = KEY_INITIAL; a && k < KEY_INITIAL + INIT_KINDS * links; k++) {
        if ((k - KEY_INITIAL) % INIT_KINDS >= INIT_THETA) continue;
        if ((k - KEY_INITIAL) % INIT_KINDS / 2 != c0 / 2) continue;
        if (push(a, json_object_new_string(slot_name(k, name, sizeof name))) < 0) {
            json_object_put(a);
            return NULL;
        }
    }
    return a;
}

/* A new object added to o under key, or NULL. */
static struct json_object* section(struct json_object* o, const char* key)
{
    struct json_object* sec = json_object_new_object();
    return put(o, key, sec) < 0 ? NULL : sec;
}

int pd_scenario_to_json(const pd_scenario* s, struct json_object* obj)
{
    if (!s || !s->mass || !s->length || !s->pos || !s->vel || !s->preset || !s->dir || !obj
        || !json_object_is_type(obj, json_type_object))
        return PD_ERR_INPUT;
    int n = s->links;
    struct json_object* o;
    int rc = 0;
    if (!(o = section(obj, "model"))) return PD_ERR_NOMEM;
    rc |= put(o, "links", json_object_new_int(n));
    rc |= put(o, "mass", jreal_array(s->mass, n));
    rc |= put(o, "length", jreal_array(s->length, n));
    rc |= put(o, "gravity", jreal(s->gravity));
    rc |= put(o, "friction", jreal(s->friction));
    rc |= put(o, "spring", jreal(s->spring));
    if (!(o = section(obj, "initial"))) return PD_ERR_NOMEM;
    rc |= put(o, "position_keys", jinitial_keys(n, 0));
    rc |= put(o, "position", jreal_array(s->pos, 2 * n));
    rc |= put(o, "velocity_keys", jinitial_keys(n, 2));
    rc |= put(o, "velocity", jreal_array(s->vel, 2 * n));
    /* The same start as theta<i>/omega<i> would give it: each link's
     * absolute angle from the downward vertical and its rate, degrees. */
    double* ang = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    if (!ang) return PD_ERR_NOMEM;
    for (int i = 0; i < n; i++) {
        double x = s->pos[2 * i], y = s->pos[2 * i + 1], r2 = x * x + y * y;
        ang[i] = atan2(x, -y) * 180 / M_PI;
        ang[n + i] = r2 > 0 ? (x * s->vel[2 * i + 1] - y * s->vel[2 * i]) / r2 * 180 / M_PI : 0;
    }
    rc |= put(o, "theta_deg", jreal_array(ang, n));
    rc |= put(o, "omega_deg_s", jreal_array(ang + n, n));
    free(ang);
    if (!(o = section(obj, "solver"))) return PD_ERR_NOMEM;
    rc |= put(o, "t0", jreal(s->t0));
    rc |= put(o, "tf", jreal(s->tf));
    rc |= put(o, "rtol", jreal(s->rtol));
    rc |= put(o, "atol", jreal(s->atol));
    rc |= put(o, "samples", json_object_new_int(s->samples));
    rc |= put(o, "max_steps", json_object_new_int64(s->max_steps));
    rc |= put(o, "max_total_steps", json_object_new_int64(s->max_total_steps));
    rc |= put(o, "formulation", json_object_new_string(pd_formulation_names[s->formulation]));
    rc |= put(o, "method", json_object_new_string(pd_method_names[s->method]));
    if (!(o = section(obj, "animation"))) return PD_ERR_NOMEM;
    rc |= put(o, "fps", json_object_new_int(s->fps));
    rc |= put(o, "width", json_object_new_int(s->width));
    rc |= put(o, "height", json_object_new_int(s->height));
    rc |= put(o, "trail", jreal(s->trail));
    rc |= put(o, "crf", json_object_new_int(s->crf));
    rc |= put(o, "msaa", json_object_new_int(s->msaa));
    rc |= put(o, "preset", json_object_new_string(s->preset));
    struct json_object* af = json_object_new_array();
    for (size_t i = 0; af && i < COUNT(anim_format_names); i++)
        if (s->anim_formats & anim_format_names[i].bit)
            rc |= push(af, json_object_new_string(anim_format_names[i].name));
    rc |= put(o, "formats", af);
    rc |= put(o, "gif_width", json_object_new_int(s->gif_width));
    rc |= put(o, "speed", jreal(s->speed));
    rc |= put(o, "t_start", jreal(s->t_start));
    rc |= put(o, "t_end", jreal(s->t_end));
    rc |= put(o, "trail_masses", json_object_new_string(s->trail_all ? "all" : "last"));
    if (!(o = section(obj, "figures"))) return PD_ERR_NOMEM;
    rc |= put(o, "width", json_object_new_int(s->fig_width));
    rc |= put(o, "height", json_object_new_int(s->fig_height));
    rc |= put(o, "torque_height", json_object_new_int(s->torque_height));
    rc |= put(o, "dpi", jreal(s->dpi));
    if (!(o = section(obj, "output"))) return PD_ERR_NOMEM;
    rc |= put(o, "dir", jtext(s->dir));
    struct json_object* f = json_object_new_array();
    for (size_t i = 0; f && i < COUNT(format_names); i++)
        if (s->formats & format_names[i].bit)
            rc |= push(f, json_object_new_string(format_names[i].name));
    rc |= put(o, "formats", f);
    rc |= put(o, "frames", json_object_new_boolean(s->frames));
    rc |= put(o, "video", json_object_new_boolean(s->video));
    if (s->max_memory > 0) rc |= put(o, "max_memory", json_object_new_int64((int64_t)s->max_memory));
    else rc |= put(o, "max_memory", json_object_new_string("auto"));
    rc |= put(o, "data", json_object_new_string(s->data_files == PD_DATA_CSV ? "csv"
                                                : s->data_files == PD_DATA_NPZ ? "npz" : "both"));
    return rc ? PD_ERR_NOMEM : 0;
}
