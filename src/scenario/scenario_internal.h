/* scenario_internal — what the scenario files share; nothing else includes it.
 *
 * Every key has a slot holding the text it was last given, where it came
 * from and when (state, owned by pd_scenario.priv).  Setting a key checks
 * only the form of its value (scenario_values.c); pd_scenario_finish()
 * (scenario_finish.c) parses the slots again into the public fields, so any
 * value it rejects is named with its file line or option.  Slots are
 * numbered by enum key_id: the fixed keys of the table (scenario_keys.c),
 * then six [initial] components per possible link.
 *
 * The modules: scenario.c (lifetime, slot store), scenario_keys.c (the key
 * table and lookups), scenario_values.c (value parsers), scenario_text.c
 * (text helpers, the one-line messages), scenario_read.c (INI files, --set),
 * scenario_finish.c (checks and resolution), scenario_json.c (JSON).
 * Helpers that cross files carry the prefix pd_scn_; each returns 0 or a
 * negative code (parsers: -1 with the reason in why) unless stated.
 */
#ifndef PD_SCENARIO_INTERNAL_H
#define PD_SCENARIO_INTERNAL_H

#include <stddef.h>

#include "scenario/scenario.h"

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
    /* issue #19: forward sensitivities, Lyapunov exponents */
    KEY_SENSITIVITIES, KEY_LYAPUNOV,
    /* issue 19: phase space, sections, spectra */
    KEY_FIG_ANALYSIS, KEY_SECTION, KEY_ENSEMBLE, KEY_ENSEMBLE_SPREAD,
    N_FIXED,
    /* [initial]: slot N_FIXED + INIT_KINDS*(i-1) + c, c = x, y, xd, yd,
     * theta, omega of link i */
    KEY_INITIAL = N_FIXED,
    INIT_KINDS = 6,
    INIT_THETA = 4, INIT_OMEGA = 5,
    N_SLOTS = N_FIXED + INIT_KINDS * PD_MAX_LINKS,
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

/* A per-link number list as written: one value or up to PD_MAX_LINKS. */
typedef struct list { double v[PD_MAX_LINKS]; int n; } list;

/* A format word and its enum pd_format / enum pd_anim_format bit. */
typedef struct format_name { const char* name; unsigned bit; } format_name;
enum { N_FIG_FORMATS = 3, N_ANIM_FORMATS = 4 };

/* scenario.c: the slot store and the public fields' memory. */
/* Stores value into slot k; takes origin (malloc'ed, may be NULL after a
 * failed allocation) in any case. */
int  pd_scn_slot_store(state* st, int k, const char* value, char* origin, int load, int line);
/* Frees the public fields pd_scenario_finish() allocates (not source). */
void pd_scn_free_fields(pd_scenario* s);

/* scenario_keys.c: the key table. */
int         pd_scn_known_section(const char* section);
int         pd_scn_find_slot(const char* section, const char* name);  // slot or -1
enum vtype  pd_scn_slot_type(int k);
const char* pd_scn_slot_default(int k);     // fixed keys (k < N_FIXED) only
const char* pd_scn_slot_section(int k);
const char* pd_scn_slot_name(int k, char* buf, size_t size);  // buf for [initial] names
/* Why section.name is unknown, listing what is known. */
void        pd_scn_unknown_key_why(const char* section, const char* name, char* why, size_t size);

/* scenario_values.c: parsers of one value's text. */
extern const format_name pd_scn_fig_formats[N_FIG_FORMATS];
extern const format_name pd_scn_anim_formats[N_ANIM_FORMATS];
int pd_scn_parse_real(const char* text, double* out, char* why, size_t size);
int pd_scn_parse_int(const char* text, long* out, char* why, size_t size);
int pd_scn_parse_bool(const char* text, int* out, char* why, size_t size);
int pd_scn_parse_list(const char* text, list* out, char* why, size_t size);
int pd_scn_parse_anim_formats(const char* text, unsigned* out, char* why, size_t size);
/* [output] max_memory: bytes, 0 for auto; -1 if malformed or below 1 MiB. */
int pd_scn_parse_size(const char* text, double* out);
/* The form check done when a key is set. */
int pd_scn_check_form(enum vtype type, const char* text, char* why, size_t size);
/* The same for one line of a file, where a list may continue below. */
int pd_scn_check_line_form(enum vtype type, const char* text, char* why, size_t size);

/* scenario_text.c: text helpers and messages. */
char* pd_scn_dup_range(const char* p, size_t n);
char* pd_scn_dup_printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
/* Text made safe for a one-line message: control bytes as \xNN, cut after
 * max characters with "...".  out holds at least 4 * max + 4 bytes. */
const char* pd_scn_quote(char* out, size_t size, const char* text, size_t max);
/* snprintf into err unless err is NULL or errlen 0. */
void pd_scn_say(char* err, size_t errlen, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));
void pd_scn_trim_range(const char** b, const char** e);
/* Length of the UTF-8 sequence at p (n bytes left), or 0 if it is invalid. */
size_t pd_scn_utf8_len(const unsigned char* p, size_t n);
/* "<origin>: [section] key = 'value': why" */
void pd_scn_report(char* err, size_t errlen, const char* origin, const char* section,
                   const char* name, const char* value, const char* why);
/* The same for slot k, why from fmt; returns PD_ERR_INPUT. */
int  pd_scn_report_slot(const state* st, int k, char* err, size_t errlen, const char* fmt, ...)
    __attribute__((format(printf, 5, 6)));

#endif
