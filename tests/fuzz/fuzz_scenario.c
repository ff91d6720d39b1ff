/* fuzz_scenario — libFuzzer target for the scenario reader.
 *
 * Input: INI text, optionally followed by a line "%%" and one --set
 * assignment per line.  The text goes through pd_scenario_load_buffer()
 * (the path files and strings take), the assignments through
 * pd_scenario_set(), then pd_scenario_finish() and pd_scenario_to_json().
 * Every call runs whatever the earlier ones returned, as a careless caller
 * would.  Beyond the sanitizers it checks the contract: a failure leaves
 * one non-empty line in err, a success leaves values within the limits.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <json-c/json.h>

#include "scenario/scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static const char separator[] = "\n%%\n";

static void check_message(int rc, const char* err)
{
    if (rc < 0 && (!err[0] || strchr(err, '\n'))) {
        fprintf(stderr, "bad message for rc %d: '%s'\n", rc, err);
        abort();
    }
}

static int finite_positive(const double* v, int n)
{
    for (int i = 0; i < n; i++)
        if (!(isfinite(v[i]) && v[i] > 0)) return 0;
    return 1;
}

static int finite_all(const double* v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static void check_resolved(const pd_scenario* s)
{
    int n = s->model.links;
    int good = n >= 1 && n <= PD_MAX_LINKS
               && finite_positive(s->model.mass, n) && finite_positive(s->model.length, n)
               && finite_all(s->initial.pos, 2 * n) && finite_all(s->initial.vel, 2 * n)
               && s->model.gravity >= 0 && s->model.friction >= 0 && s->model.spring >= 0
               && isfinite(s->solver.t0) && isfinite(s->solver.tf) && s->solver.tf > s->solver.t0
               && s->solver.rtol > 0 && s->solver.atol > 0
               && s->solver.samples >= 2 && s->solver.samples <= PD_MAX_SAMPLES && s->solver.max_steps >= 1
               && s->animation.fps >= 1 && (s->solver.tf - s->solver.t0) * s->animation.fps + 1 <= PD_MAX_FRAMES
               && s->animation.width >= 16 && s->animation.height >= 16
               && (double)s->animation.width * s->animation.height <= PD_MAX_PIXELS
               && (double)s->figures.width * s->figures.height <= PD_MAX_PIXELS
               && (double)s->figures.width * s->figures.torque_height <= PD_MAX_PIXELS
               && s->animation.trail >= 0 && isfinite(s->animation.trail) && s->figures.dpi > 0
               && s->animation.crf >= 0 && s->animation.crf <= 51 && s->animation.preset && s->output.dir && s->output.dir[0]
               && s->output.formats <= (PD_FMT_PNG | PD_FMT_SVG | PD_FMT_PDF)
               && (s->output.frames == 0 || s->output.frames == 1) && (s->output.video == 0 || s->output.video == 1);
    if (!good) {
        fprintf(stderr, "finish() accepted values outside the contract\n");
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const char* text = (const char*)data;
    size_t ini = size;
    for (size_t i = 0; i + sizeof separator - 1 <= size; i++) {
        if (memcmp(text + i, separator, sizeof separator - 1) == 0) {
            ini = i + 1;
            break;
        }
    }
    char err[160];
    pd_scenario s;
    if (pd_scenario_default(&s) < 0) return 0;
    err[0] = '\0';
    int rc = pd_scenario_load_buffer(&s, text, ini, "fuzz.ini", err, sizeof err);
    check_message(rc, err);

    /* Each line after the separator is one --set assignment. */
    const char* p = ini < size ? text + ini + sizeof separator - 2 : text + size;
    const char* end = text + size;
    while (p < end) {
        const char* nl = memchr(p, '\n', (size_t)(end - p));
        size_t n = (size_t)((nl ? nl : end) - p);
        char* a = malloc(n + 1);
        if (!a) break;
        memcpy(a, p, n);
        a[n] = '\0';
        err[0] = '\0';
        rc = pd_scenario_set(&s, a, err, sizeof err);
        check_message(rc, err);
        free(a);
        p += n + 1;
    }

    err[0] = '\0';
    rc = pd_scenario_finish(&s, err, sizeof err);
    check_message(rc, err);
    if (rc == 0) {
        check_resolved(&s);
        struct json_object* o = json_object_new_object();
        if (o && pd_scenario_to_json(&s, o) == 0) {
            const char* js = json_object_to_json_string(o);
            struct json_object* back = js ? json_tokener_parse(js) : NULL;
            if (!back) {
                fprintf(stderr, "pd_scenario_to_json wrote unreadable JSON\n");
                abort();
            }
            json_object_put(back);
        }
        json_object_put(o);
    }
    pd_scenario_free(&s);
    return 0;
}
