/* scenario_finish — pd_scenario_finish(): every slot parsed again, checked
 * for range and consistency, and resolved into the public fields.
 *
 * Per-link lists are expanded to `links` values, [initial] keys (by
 * coordinates or by angle) placed over the default start, the formulation's
 * `auto` method chosen, and output spacings checked against the resolution
 * of doubles near t0 and tf.  A rejected value is named with its origin;
 * of two keys that conflict, the one assigned last is blamed.  The public
 * fields change only when every check has passed.
 */
#include "scenario/scenario_internal.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "model/formulation.h"
#include "pd_error.h"

/* Values re-parsed from the slots; a failure names the slot's origin.  One
 * getter per value type, all the same but for the parser. */
#define DEFINE_GETTER(name, type, parser)                                              \
    static int name(const state* st, int k, type* v, char* err, size_t errlen)        \
    {                                                                                   \
        char why[256];                                                                  \
        const char* t = st->keys[k].value;                                              \
        if (parser(t ? t : "", v, why, sizeof why) < 0)                                 \
            return pd_scn_report_slot(st, k, err, errlen, "%s", why);                   \
        return 0;                                                                       \
    }
DEFINE_GETTER(get_int, long, pd_scn_parse_int)
DEFINE_GETTER(get_real, double, pd_scn_parse_real)
DEFINE_GETTER(get_bool, int, pd_scn_parse_bool)
DEFINE_GETTER(get_list, list, pd_scn_parse_list)
DEFINE_GETTER(get_formats, unsigned, pd_scenario_parse_formats)
DEFINE_GETTER(get_anim_formats, unsigned, pd_scn_parse_anim_formats)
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

#define PD_MAX_ANGLE_DEG 1e6  // |theta| allowed: 1e6 degrees keeps ~1e-10 degrees of precision

/* The layer a value came from: 0 the embedded default, 1 a file, 2 --set. */
static int layer_of(const state* st, int k)
{
    const char* o = origin_of(st, k);
    if (strncmp(o, ORIGIN_EMBEDDED, strlen(ORIGIN_EMBEDDED)) == 0 || strcmp(o, ORIGIN_DEFAULT) == 0) return 0;
    return strncmp(o, "--set ", 6) == 0 ? 2 : 1;
}

/* A link placed by angle keeps its xd/yd only when they come from the
 * angle's layer or a later one; a rate of the position it replaced falls away. */
static int keep_rate(const state* st, int kb, int kt)
{
    for (int c = 2; c < 4; c++)
        if (st->keys[kb + c].value && layer_of(st, kb + c) >= layer_of(st, kt)) return 1;
    return 0;
}

#define NEED(cond, k, ...)                                              \
    do {                                                                \
        if (!(cond)) {                                                  \
            rc = pd_scn_report_slot(st, (k), err, errlen, __VA_ARGS__); \
            goto fail;                                                  \
        }                                                               \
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
        return pd_scn_report_slot(st, k, err, errlen,
                                  "has %d entries; links = %ld (%s) needs 1 or %ld",
                                  l.n, links, origin_of(st, KEY_LINKS), links);
    for (int i = 0; i < l.n; i++) {
        if (!(l.v[i] > 0)) {
            if (l.n == 1) return pd_scn_report_slot(st, k, err, errlen, "must be positive");
            return pd_scn_report_slot(st, k, err, errlen, "entry %d must be positive", i + 1);
        }
    }
    for (long i = 0; i < links; i++) out[i] = l.v[l.n == 1 ? 0 : i];
    return 0;
}

/* Sides of an image: each at least MIN_SIDE, their product within
 * PD_MAX_PIXELS. */
static int check_image(const state* st, int kw, int kh, long w, long h, char* err, size_t errlen)
{
    if (w < MIN_SIDE)
        return pd_scn_report_slot(st, kw, err, errlen, "must be at least %d", MIN_SIDE);
    if (h < MIN_SIDE)
        return pd_scn_report_slot(st, kh, err, errlen, "must be at least %d", MIN_SIDE);
    double px = (double)w * (double)h;
    if (px > PD_MAX_PIXELS)
        return pd_scn_report_slot(st, later(st, kw, kh), err, errlen,
                                  "%ld x %ld = %.0f pixels exceeds the limit of %d", w, h, px,
                                  PD_MAX_PIXELS);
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
    if (pd_scn_parse_real(t, v, why, sizeof why) < 0)
        return pd_scn_report_slot(st, k, err, errlen, "%s", why);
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
    return pd_scn_report_slot(st, k, err, errlen, "must be one of %s", words);
}

int pd_scenario_finish(pd_scenario* s, char* err, size_t errlen)
{
    state* st = s ? s->priv : NULL;
    if (!st) {
        pd_scn_say(err, errlen, "scenario: not initialised (call pd_scenario_default first)");
        return PD_ERR_INPUT;
    }
    int rc = 0;
    double *mass = NULL, *length = NULL, *pos = NULL, *vel = NULL;
    char *preset = NULL, *dir = NULL, *section_text = NULL;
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
        // A later layer (file over embedded default, --set over file)
        // replaces the link's other form; both forms in one layer are an error.
        int use_t = st->keys[kt].value != NULL, use_w = st->keys[kw].value != NULL;
        for (int c = 0; c < 4; c++) {
            int ka = c < 2 ? kt : kw;
            if (st->keys[ka].value && st->keys[kb + c].value) {
                int la = layer_of(st, ka), lc = layer_of(st, kb + c);
                if (la > lc) continue;  // the angle (rate) replaces x/y (xd/yd): computed below
                if (lc > la) {
                    if (c < 2) use_t = 0;
                    else use_w = 0;
                    continue;
                }
            }
            if ((c < 2 ? !use_t : !use_w) && st->keys[ka].value) continue;
            NEED(!(st->keys[ka].value && st->keys[kb + c].value), later(st, ka, kb + c),
                 "cannot be combined with %s of the same link (%s): give the link by angle or by"
                 " coordinates",
                 pd_scn_slot_name(later(st, ka, kb + c) == ka ? kb + c : ka, qbuf, sizeof qbuf),
                 origin_of(st, later(st, ka, kb + c) == ka ? kb + c : ka));
        }
        double* q = pos + 2 * i;
        double* v = vel + 2 * i;
        if (use_t) {
            double th;
            TRY(get_real(st, kt, &th, err, errlen));
            // sin(1e16 degrees) is noise: the angle has no digits left below a turn.
            NEED(fabs(th) <= PD_MAX_ANGLE_DEG, kt, "must be from -1e6 to 1e6 degrees (an angle this large has no"
                 " precision left below a turn: reduce it modulo 360)");
            q[0] = length[i] * sin(th * M_PI / 180);
            q[1] = -length[i] * cos(th * M_PI / 180);
            if (!use_w && !keep_rate(st, kb, kt))
                v[0] = v[1] = 0;
        }
        if (use_w) {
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
                     ? pd_formulation_auto_method(formulation, links, mass, friction, tf - t0)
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
    NEED(pd_scenario_preset_known(st->keys[KEY_PRESET].value), KEY_PRESET,
         "not an x264 preset (" PD_X264_PRESET_NAMES ")");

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
    NEED(pd_scn_parse_size(st->keys[KEY_MAX_MEMORY].value, &max_memory) == 0, KEY_MAX_MEMORY,
         "expected auto or a size in bytes with an optional K, M, G or T suffix (powers of 1024), "
         "at least 1M");
    static const char* const data_choice[] = { "csv", "npz", "both", NULL };
    TRY(get_choice(st, KEY_DATA, data_choice, &data_files, err, errlen));

    /* [analysis] sensitivities, lyapunov */
    int lyapunov = 0;
    TRY(get_bool(st, KEY_LYAPUNOV, &lyapunov, err, errlen));
    pd_sens_param sens[PD_SENS_MAX(PD_MAX_LINKS)];
    char swhy[256];
    int nsens = pd_sens_parse(st->keys[KEY_SENSITIVITIES].value, (int)links, sens, swhy, sizeof swhy);
    NEED(nsens >= 0, KEY_SENSITIVITIES, "%s", swhy);
    if ((nsens > 0 && pd_formulation_is_ode(formulation))
        || (lyapunov && formulation == PD_FORM_ODE_PROJECTION)) {
        int k = nsens > 0 ? KEY_SENSITIVITIES : KEY_LYAPUNOV;
        const char* why = nsens > 0
            ? "forward sensitivities are integrated by IDAS; use formulation = ha-index1, ggl or index1"
            : "the projected ODE has no tangent dynamics here; use formulation = ha-index1, ggl, "
              "index1 or minimal";
        if (later(st, KEY_FORMULATION, k) == k)
            NEED(0, k, "is not available with formulation = %s (%s): %s", st->keys[KEY_FORMULATION].value,
                 origin_of(st, KEY_FORMULATION), why);
        NEED(0, KEY_FORMULATION, "cannot give [analysis] %s (%s): %s", nsens > 0 ? "sensitivities" : "lyapunov",
             origin_of(st, k), why);
    }

    /* [figures] analysis, [analysis] section (issue 19) */
    unsigned analysis_figs = 0;
    pd_section section;
    {
        char why[256];
        if (pd_scenario_parse_analysis_figs(st->keys[KEY_FIG_ANALYSIS].value, &analysis_figs, why, sizeof why) < 0)
            NEED(0, KEY_FIG_ANALYSIS, "%s", why);
        if (pd_scenario_parse_section(st->keys[KEY_SECTION].value, (int)links, &section, why, sizeof why) < 0)
            NEED(0, later(st, KEY_SECTION, KEY_LINKS) == KEY_LINKS && strstr(why, "does not exist")
                        ? KEY_LINKS : KEY_SECTION, "%s", why);
    }

    long ensemble = 1;
    double ensemble_spread = 0;
    int nspread = 0;
    pd_section_term spread[PD_MAX_SPREAD];
    TRY(get_int(st, KEY_ENSEMBLE, &ensemble, err, errlen));
    NEED(ensemble >= 1 && ensemble <= PD_MAX_ENSEMBLE, KEY_ENSEMBLE,
         "must be between 1 (the run alone) and %d chains", PD_MAX_ENSEMBLE);
    NEED(ensemble == 1 || !(want_frames || want_video) || (double)ensemble * nframes <= PD_MAX_ENSEMBLE_FRAMES,
         KEY_ENSEMBLE, "%ld chains x %.0f frames exceeds the limit of %d chain frames: fewer chains,"
         " a lower fps or a shorter animation", ensemble, nframes, PD_MAX_ENSEMBLE_FRAMES);
    {
        char why[256];
        if (pd_scenario_parse_spread(st->keys[KEY_ENSEMBLE_SPREAD].value, (int)links, &ensemble_spread, &nspread,
                                     spread, why, sizeof why) < 0)
            NEED(0, KEY_ENSEMBLE_SPREAD, "%s", why);
        for (int k = 0; k < nspread; k++)
            NEED(fabs(spread[k].value) * (double)(ensemble - 1) <= 1e6, later(st, KEY_ENSEMBLE, KEY_ENSEMBLE_SPREAD),
                 "(ensemble - 1) x %.3g = %.3g: at most 1e6", spread[k].value,
                 fabs(spread[k].value) * (double)(ensemble - 1));
    }

    preset = strdup(st->keys[KEY_PRESET].value);
    dir = strdup(st->keys[KEY_DIR].value);
    section_text = strdup(st->keys[KEY_SECTION].value);
    if (!preset || !dir || !section_text) goto nomem;

    pd_scn_free_fields(s);
    s->model.links = (int)links;
    s->model.mass = mass;
    s->model.length = length;
    s->model.gravity = gravity;
    s->model.friction = friction;
    s->model.spring = spring;
    s->initial.pos = pos;
    s->initial.vel = vel;
    s->solver.t0 = t0;
    s->solver.tf = tf;
    s->solver.rtol = rtol;
    s->solver.atol = atol;
    s->solver.samples = (int)samples;
    s->solver.max_steps = max_steps;
    s->solver.max_total_steps = max_total_steps;
    s->output.max_memory = max_memory;
    s->solver.formulation = formulation;
    s->solver.method = method;
    s->animation.fps = (int)fps;
    s->animation.width = (int)width;
    s->animation.height = (int)height;
    s->animation.trail = trail;
    s->animation.crf = (int)crf;
    s->animation.msaa = (int)msaa;
    s->animation.preset = preset;
    s->figures.width = (int)fig_w;
    s->figures.height = (int)fig_h;
    s->figures.torque_height = (int)torque_h;
    s->figures.dpi = dpi;
    s->output.dir = dir;
    s->output.formats = formats;
    s->output.frames = frames;
    s->output.video = video;
    s->animation.formats = anim_formats;
    s->animation.gif_width = (int)gif_width;
    s->animation.speed = speed;
    s->animation.t_start = t_start;
    s->animation.t_end = t_end;
    s->animation.trail_all = trail_all;
    s->tangent.nsens = nsens;
    memcpy(s->tangent.sens, sens, sizeof(pd_sens_param) * (size_t)nsens);
    s->tangent.lyapunov = lyapunov;
    s->output.data_files = data_files == 0 ? PD_DATA_CSV : data_files == 1 ? PD_DATA_NPZ : PD_DATA_CSV | PD_DATA_NPZ;
    s->figures.analysis = analysis_figs;
    s->analysis.section = section;
    s->analysis.section_text = section_text;
    s->animation.ensemble = (int)ensemble;
    s->animation.ensemble_spread = ensemble_spread;
    s->animation.nspread = nspread;
    memcpy(s->animation.spread, spread, sizeof(pd_section_term) * (size_t)nspread);
    return 0;

nomem:
    pd_scn_say(err, errlen, "scenario: out of memory");
    rc = PD_ERR_NOMEM;
fail:
    free(mass);
    free(length);
    free(pos);
    free(vel);
    free(preset);
    free(dir);
    free(section_text);
    return rc;
}

#undef NEED
#undef TRY
