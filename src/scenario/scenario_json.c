/* scenario_json — pd_scenario_to_json(): the resolved scenario as JSON.
 *
 * One object per section holding every resolved value, defaults included:
 * per-link lists expanded, the start both as coordinates (with the names of
 * their [initial] keys) and as angles, `auto` values resolved.  Numbers are
 * written in the shortest form that reads back exactly; text that may not
 * be UTF-8 (a directory name) has each invalid byte replaced by U+FFFD.
 */
#include "scenario/scenario_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <json-c/json.h>

#include "model/formulation.h"
#include "pd_error.h"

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
        size_t k = u[i] < 0x80 ? 1 : pd_scn_utf8_len(u + i, n - i);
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
        if (push(a, json_object_new_string(pd_scn_slot_name(k, name, sizeof name))) < 0) {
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
    if (!s || !s->model.mass || !s->model.length || !s->initial.pos || !s->initial.vel || !s->animation.preset
        || !s->output.dir || !obj || !json_object_is_type(obj, json_type_object))
        return PD_ERR_INPUT;
    int n = s->model.links;
    struct json_object* o;
    int rc = 0;
    if (!(o = section(obj, "model"))) return PD_ERR_NOMEM;
    rc |= put(o, "links", json_object_new_int(n));
    rc |= put(o, "mass", jreal_array(s->model.mass, n));
    rc |= put(o, "length", jreal_array(s->model.length, n));
    rc |= put(o, "gravity", jreal(s->model.gravity));
    rc |= put(o, "friction", jreal(s->model.friction));
    rc |= put(o, "spring", jreal(s->model.spring));
    if (!(o = section(obj, "initial"))) return PD_ERR_NOMEM;
    rc |= put(o, "position_keys", jinitial_keys(n, 0));
    rc |= put(o, "position", jreal_array(s->initial.pos, 2 * n));
    rc |= put(o, "velocity_keys", jinitial_keys(n, 2));
    rc |= put(o, "velocity", jreal_array(s->initial.vel, 2 * n));
    /* The same start as theta<i>/omega<i> would give it: each link's
     * absolute angle from the downward vertical and its rate, degrees. */
    double* ang = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    if (!ang) return PD_ERR_NOMEM;
    for (int i = 0; i < n; i++) {
        double x = s->initial.pos[2 * i], y = s->initial.pos[2 * i + 1], r2 = x * x + y * y;
        ang[i] = atan2(x, -y) * 180 / M_PI;
        ang[n + i] = r2 > 0 ? (x * s->initial.vel[2 * i + 1] - y * s->initial.vel[2 * i]) / r2 * 180 / M_PI : 0;
    }
    rc |= put(o, "theta_deg", jreal_array(ang, n));
    rc |= put(o, "omega_deg_s", jreal_array(ang + n, n));
    free(ang);
    if (!(o = section(obj, "solver"))) return PD_ERR_NOMEM;
    rc |= put(o, "t0", jreal(s->solver.t0));
    rc |= put(o, "tf", jreal(s->solver.tf));
    rc |= put(o, "rtol", jreal(s->solver.rtol));
    rc |= put(o, "atol", jreal(s->solver.atol));
    rc |= put(o, "samples", json_object_new_int(s->solver.samples));
    rc |= put(o, "max_steps", json_object_new_int64(s->solver.max_steps));
    rc |= put(o, "max_total_steps", json_object_new_int64(s->solver.max_total_steps));
    rc |= put(o, "formulation", json_object_new_string(pd_formulation_names[s->solver.formulation]));
    rc |= put(o, "method", json_object_new_string(pd_method_names[s->solver.method]));
    if (!(o = section(obj, "animation"))) return PD_ERR_NOMEM;
    rc |= put(o, "fps", json_object_new_int(s->animation.fps));
    rc |= put(o, "width", json_object_new_int(s->animation.width));
    rc |= put(o, "height", json_object_new_int(s->animation.height));
    rc |= put(o, "trail", jreal(s->animation.trail));
    rc |= put(o, "crf", json_object_new_int(s->animation.crf));
    rc |= put(o, "msaa", json_object_new_int(s->animation.msaa));
    rc |= put(o, "preset", json_object_new_string(s->animation.preset));
    struct json_object* af = json_object_new_array();
    for (size_t i = 0; af && i < COUNT(pd_scn_anim_formats); i++)
        if (s->animation.formats & pd_scn_anim_formats[i].bit)
            rc |= push(af, json_object_new_string(pd_scn_anim_formats[i].name));
    rc |= put(o, "formats", af);
    rc |= put(o, "gif_width", json_object_new_int(s->animation.gif_width));
    rc |= put(o, "speed", jreal(s->animation.speed));
    rc |= put(o, "t_start", jreal(s->animation.t_start));
    rc |= put(o, "t_end", jreal(s->animation.t_end));
    rc |= put(o, "trail_masses", json_object_new_string(s->animation.trail_all ? "all" : "last"));
    rc |= put(o, "ensemble", json_object_new_int(s->animation.ensemble));
    if (isnan(s->animation.ensemble_spread)) {
        struct json_object* sp = json_object_new_object();
        for (int k = 0; sp && k < s->animation.nspread; k++) {
            char name[32];
            const pd_section_term* t = &s->animation.spread[k];
            snprintf(name, sizeof name, "%s%d", t->var == PD_VAR_THETA ? "theta" : "omega", t->link + 1);
            rc |= put(sp, name, jreal(t->value));
        }
        rc |= put(o, "ensemble_spread", sp);
    } else {
        rc |= put(o, "ensemble_spread", jreal(s->animation.ensemble_spread));
    }
    if (!(o = section(obj, "figures"))) return PD_ERR_NOMEM;
    rc |= put(o, "width", json_object_new_int(s->figures.width));
    rc |= put(o, "height", json_object_new_int(s->figures.height));
    rc |= put(o, "torque_height", json_object_new_int(s->figures.torque_height));
    rc |= put(o, "dpi", jreal(s->figures.dpi));
    {
        static const char* const an[] = { "phase", "poincare", "spectrum" };
        struct json_object* a = json_object_new_array();
        for (int i = 0; a && i < 3; i++)
            if (s->figures.analysis & (1u << i)) rc |= push(a, json_object_new_string(an[i]));
        rc |= put(o, "analysis", a);
    }
    if (!(o = section(obj, "output"))) return PD_ERR_NOMEM;
    rc |= put(o, "dir", jtext(s->output.dir));
    struct json_object* f = json_object_new_array();
    for (size_t i = 0; f && i < COUNT(pd_scn_fig_formats); i++)
        if (s->output.formats & pd_scn_fig_formats[i].bit)
            rc |= push(f, json_object_new_string(pd_scn_fig_formats[i].name));
    rc |= put(o, "formats", f);
    rc |= put(o, "frames", json_object_new_boolean(s->output.frames));
    rc |= put(o, "video", json_object_new_boolean(s->output.video));
    if (s->output.max_memory > 0) rc |= put(o, "max_memory", json_object_new_int64((int64_t)s->output.max_memory));
    else rc |= put(o, "max_memory", json_object_new_string("auto"));
    rc |= put(o, "data", json_object_new_string(s->output.data_files == PD_DATA_CSV ? "csv"
                                                : s->output.data_files == PD_DATA_NPZ ? "npz" : "both"));
    if (!(o = section(obj, "analysis"))) return PD_ERR_NOMEM;
    struct json_object* sv = json_object_new_array();
    for (int i = 0; sv && i < s->tangent.nsens; i++) {
        char name[32];
        rc |= push(sv, json_object_new_string(pd_sens_name(&s->tangent.sens[i], name, sizeof name)));
    }
    rc |= put(o, "sensitivities", sv);
    rc |= put(o, "lyapunov", json_object_new_boolean(s->tangent.lyapunov));
    rc |= put(o, "section", jtext(s->analysis.section_text ? s->analysis.section_text : ""));
    return rc ? PD_ERR_NOMEM : 0;
}
