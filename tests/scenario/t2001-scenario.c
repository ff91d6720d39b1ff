/* t2001-scenario — defaults, files, --set overrides, per-link resolution,
 * JSON, and a table of malformed inputs that must each fail with a message
 * naming the origin, the key and the value. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <json-c/json.h>

#include "model/formulation.h"
#include "pd_error.h"
#include "scenario/scenario.h"
#include "tap.h"

#define SQRT2 1.4142135623730951

typedef struct ctx {
    char dir[64];       // mkdtemp directory for the case files
    char paths[128][96];// files written there, removed at the end (n)
    int  n;
} ctx;

/* Writes len bytes of text to dir/name; the path goes into ctx->paths. */
static const char* put_file(ctx* c, const char* name, const char* text, size_t len)
{
    if (c->n >= (int)(sizeof c->paths / sizeof c->paths[0])) return NULL;
    char* path = c->paths[c->n++];
    char tmp[sizeof c->paths[0]];
    snprintf(tmp, sizeof tmp, "%s/%s", c->dir, name);
    memcpy(path, tmp, sizeof tmp);
    FILE* f = fopen(path, "wb");
    if (!f) return NULL;
    size_t w = fwrite(text, 1, len, f);
    if (fclose(f) != 0 || w != len) return NULL;
    return path;
}

static const char* put_text(ctx* c, const char* name, const char* text)
{
    return put_file(c, name, text, strlen(text));
}

/* Loads text written as a file over the defaults and finishes. */
static int load_text(ctx* c, pd_scenario* s, const char* name, const char* text, char* err,
                     size_t errlen)
{
    const char* path = put_text(c, name, text);
    if (!path) return -100;
    int rc = pd_scenario_default(s);
    if (rc == 0) rc = pd_scenario_load(s, path, err, errlen);
    if (rc == 0) rc = pd_scenario_finish(s, err, errlen);
    return rc;
}

/* The first field where a and b differ, or NULL. */
static const char* differ(const pd_scenario* a, const pd_scenario* b)
{
    if (a->model.links != b->model.links) return "links";
    for (int i = 0; i < a->model.links; i++) {
        if (a->model.mass[i] != b->model.mass[i]) return "mass";
        if (a->model.length[i] != b->model.length[i]) return "length";
    }
    for (int i = 0; i < 2 * a->model.links; i++) {
        if (a->initial.pos[i] != b->initial.pos[i]) return "pos";
        if (a->initial.vel[i] != b->initial.vel[i]) return "vel";
    }
    if (a->model.gravity != b->model.gravity || a->model.friction != b->model.friction || a->model.spring != b->model.spring)
        return "model";
    if (a->solver.t0 != b->solver.t0 || a->solver.tf != b->solver.tf || a->solver.rtol != b->solver.rtol || a->solver.atol != b->solver.atol
        || a->solver.samples != b->solver.samples || a->solver.max_steps != b->solver.max_steps)
        return "solver";
    if (a->animation.fps != b->animation.fps || a->animation.width != b->animation.width || a->animation.height != b->animation.height
        || a->animation.trail != b->animation.trail || a->animation.crf != b->animation.crf || strcmp(a->animation.preset, b->animation.preset) != 0)
        return "animation";
    if (a->figures.width != b->figures.width || a->figures.height != b->figures.height
        || a->figures.torque_height != b->figures.torque_height || a->figures.dpi != b->figures.dpi)
        return "figures";
    if (strcmp(a->output.dir, b->output.dir) != 0 || a->output.formats != b->output.formats || a->output.frames != b->output.frames
        || a->output.video != b->output.video)
        return "output";
    return NULL;
}

static void test_defaults(void)
{
    pd_scenario s;
    ok(pd_scenario_default(&s) == 0, "pd_scenario_default succeeds");
    ok(s.model.links == 2, "links = 2");
    ok(s.model.mass[0] == 1.0 && s.model.mass[1] == 1.0, "mass = 1, 1");
    ok(s.model.length[0] == 2.0 && s.model.length[1] == 2.0, "length = 2, 2");
    ok(s.model.gravity == 9.81 && s.model.friction == 0.0 && s.model.spring == 17.5,
       "gravity 9.81, friction 0, spring 17.5");
    int pos_ok = 1;
    for (int i = 0; i < 4; i++) pos_ok &= s.initial.pos[i] == SQRT2;
    ok(pos_ok, "x_i = y_i = 1.4142135623730951 (l_i/sqrt 2, exactly the seed's digits)");
    ok(s.initial.vel[0] == 1 && s.initial.vel[1] == -1 && s.initial.vel[2] == 1 && s.initial.vel[3] == -1, "rates 1, -1");
    ok(s.solver.t0 == 0 && s.solver.tf == 10 && s.solver.rtol == 1e-10 && s.solver.atol == 1e-10, "t0 0, tf 10, tol 1e-10");
    ok(s.solver.samples == 500 && s.solver.max_steps == 100000, "samples 500, max_steps 100000");
    ok(s.animation.fps == 15 && s.animation.width == 700 && s.animation.height == 700 && s.animation.trail == 2.0,
       "fps 15, 700x700, trail 2");
    ok(s.animation.crf == 18 && strcmp(s.animation.preset, "veryfast") == 0, "crf 18, preset veryfast");
    ok(s.figures.width == 800 && s.figures.height == 900 && s.figures.torque_height == 300 && s.figures.dpi == 100,
       "figures 800x900, torque 300, dpi 100");
    ok(strcmp(s.output.dir, "out") == 0 && s.output.formats == (PD_FMT_PNG | PD_FMT_SVG | PD_FMT_PDF)
       && s.output.frames == 1 && s.output.video == 1, "output out, png+svg+pdf, frames, video");
    ok(strcmp(s.source, "<default>") == 0, "source is <default>");
    pd_scenario_free(&s);
    pd_scenario_free(&s);
    ok(s.priv == NULL && s.model.mass == NULL, "free clears the struct and may be repeated");
}

static void test_seed(void)
{
    char err[512] = "";
    pd_scenario d, e, f;
    pd_scenario_default(&d);

    pd_scenario_default(&e);
    int rc = pd_scenario_load(&e, NULL, err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&e, err, sizeof err);
    ok(rc == 0, "embedded default loads (%s)", err);
    const char* diff = differ(&d, &e);
    ok(!diff, "embedded default equals the built-in defaults (differs in: %s)", diff ? diff : "-");
    ok(strcmp(e.source, "<embedded default>") == 0, "source is <embedded default>");

    const char* root = getenv("PD_SOURCE_ROOT");
    char path[1024];
    snprintf(path, sizeof path, "%s/assets/scenarios/seed.ini", root ? root : ".");
    pd_scenario_default(&f);
    rc = pd_scenario_load(&f, path, err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&f, err, sizeof err);
    ok(rc == 0, "assets/scenarios/seed.ini loads (%s)", err);
    diff = differ(&d, &f);
    ok(!diff, "seed.ini equals the embedded default (differs in: %s)", diff ? diff : "-");
    ok(strcmp(f.source, path) == 0, "source is the file's path");

    /* The embedded bytes are the file's bytes. */
    FILE* fp = fopen(path, "rb");
    char buf[8192];
    size_t n = fp ? fread(buf, 1, sizeof buf, fp) : 0;
    if (fp) fclose(fp);
    ok(n == strlen(pd_seed_ini) && memcmp(buf, pd_seed_ini, n) == 0,
       "pd_seed_ini is byte for byte seed.ini (%zu bytes)", n);
    pd_scenario_free(&d);
    pd_scenario_free(&e);
    pd_scenario_free(&f);
}

static void test_overrides(ctx* c)
{
    char err[512] = "";
    pd_scenario s;
    pd_scenario_default(&s);
    int rc = pd_scenario_load(&s, NULL, err, sizeof err);
    const char* sets[] = {"solver.tf=20", "model.mass = 1.5", "animation.preset=fast",
                          "output.formats=", "output.video=no", "solver.tf=30",
                          "solver.samples=1e3", "figures.dpi=72"};
    for (size_t i = 0; rc == 0 && i < sizeof sets / sizeof sets[0]; i++)
        rc = pd_scenario_set(&s, sets[i], err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0, "--set overrides apply (%s)", err);
    ok(s.solver.tf == 30, "the later --set wins (tf = %g)", s.solver.tf);
    ok(s.model.mass[0] == 1.5 && s.model.mass[1] == 1.5, "one mass applies to every link");
    ok(strcmp(s.animation.preset, "fast") == 0, "preset = fast");
    ok(s.output.formats == 0, "empty formats means none");
    ok(s.output.video == 0 && s.output.frames == 1, "video = no, frames untouched");
    ok(s.solver.samples == 1000, "samples = 1e3 is the integer 1000 (%d)", s.solver.samples);
    ok(s.figures.dpi == 72 && s.figures.width == 800, "figures.dpi = 72");
    pd_scenario_free(&s);

    /* A file over the defaults, then --set over the file. */
    const char* path = put_text(c, "over.ini", "[solver]\ntf = 5\n[output]\nformats = svg, PDF\nframes = off\n");
    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, path, err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "solver.t0=1", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.solver.tf == 5 && s.solver.t0 == 1 && s.output.formats == (PD_FMT_SVG | PD_FMT_PDF) && s.output.frames == 0,
       "file values over defaults, --set over the file (%s)", err);
    /* Two files may give the same key; the second wins. */
    const char* second = put_text(c, "second.ini", "[solver]\ntf = 7\n");
    rc = pd_scenario_load(&s, second, err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.solver.tf == 7, "a second file overrides the first without a duplicate error");
    pd_scenario_free(&s);
}

static void test_links(ctx* c)
{
    char err[512] = "";
    pd_scenario s;
    int rc = load_text(c, &s, "three.ini",
                       "[model]\nlinks = 3\nmass = 1, 2, 3\nlength = 0.5,1,1.5\n", err, sizeof err);
    ok(rc == 0, "per-link lists load (%s)", err);
    ok(rc == 0 && s.model.mass[0] == 1 && s.model.mass[1] == 2 && s.model.mass[2] == 3, "mass list per link");
    ok(rc == 0 && s.model.length[2] == 1.5, "length list per link");
    ok(rc == 0 && s.initial.pos[4] == 1.5 * M_SQRT1_2 && s.initial.pos[5] == 1.5 * M_SQRT1_2 && s.initial.pos[0] == 0.5 * M_SQRT1_2,
       "positions not given default to l_i/sqrt 2");
    pd_scenario_free(&s);

    /* links raised by --set after the seed gave x1..y2: link 3 takes defaults. */
    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, NULL, err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "model.links=3", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.model.links == 3, "--set model.links=3 over the seed (%s)", err);
    ok(rc == 0 && s.initial.pos[4] == SQRT2 && s.initial.pos[5] == SQRT2 && s.initial.vel[4] == 1 && s.initial.vel[5] == -1,
       "x3 = y3 = 1.4142135623730951, x3d = 1, y3d = -1");
    ok(rc == 0 && s.model.mass[2] == 1 && s.model.length[2] == 2, "link 3 has mass 1 and length 2");
    pd_scenario_free(&s);

    /* A list longer than links is fine once --set raises links. */
    const char* path = put_text(c, "list3.ini", "[model]\nmass = 1,2,3\n");
    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, path, err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "model.links=3", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.model.mass[2] == 3, "lists are matched against links only in finish (%s)", err);
    pd_scenario_free(&s);

    rc = load_text(c, &s, "init.ini", "[initial]\nx2 = 0.5\ny2d = 3\n", err, sizeof err);
    ok(rc == 0 && s.initial.pos[2] == 0.5 && s.initial.pos[3] == SQRT2 && s.initial.vel[3] == 3 && s.initial.vel[2] == 1,
       "given initial keys replace only their own defaults (%s)", err);
    pd_scenario_free(&s);

    rc = load_text(c, &s, "cont.ini", "[model]\nlinks = 4\nmass = 1, ; first\n  2\n  3, 4\n",
                   err, sizeof err);
    ok(rc == 0 && s.model.mass[0] == 1 && s.model.mass[1] == 2 && s.model.mass[2] == 3 && s.model.mass[3] == 4,
       "a list continues on indented lines (%s)", err);
    pd_scenario_free(&s);

    /* The maximum: 64 links, a full-precision list on continuation lines. */
    char text[8192];
    size_t o = (size_t)snprintf(text, sizeof text, "[model]\nlinks = %d\nlength =", PD_MAX_LINKS);
    for (int i = 0; i < PD_MAX_LINKS; i++)
        o += (size_t)snprintf(text + o, sizeof text - o, "%s%.17g%s", i % 4 ? "" : "\n  ",
                              1.0 + i / 7.0, i + 1 < PD_MAX_LINKS ? "," : "\n");
    rc = load_text(c, &s, "max.ini", text, err, sizeof err);
    ok(rc == 0 && s.model.links == PD_MAX_LINKS && s.model.length[PD_MAX_LINKS - 1] == 1.0 + 63 / 7.0,
       "%d links with a 17-digit length list (%s)", PD_MAX_LINKS, err);
    pd_scenario_free(&s);
}

static void test_forms(ctx* c)
{
    char err[512] = "";
    pd_scenario s, d;
    pd_scenario_default(&d);
    int rc = load_text(c, &s, "empty.ini", "", err, sizeof err);
    ok(rc == 0 && !differ(&s, &d), "an empty file is valid and changes nothing (%s)", err);
    pd_scenario_free(&s);
    rc = load_text(c, &s, "comments.ini", "; only\n# comments\n\n   \n", err, sizeof err);
    ok(rc == 0 && !differ(&s, &d), "a file of comments and blank lines is valid (%s)", err);
    pd_scenario_free(&s);
    rc = load_text(c, &s, "crlf.ini", "\xef\xbb\xbf; caf\xc3\xa9\r\n[model]\r\nlinks = 3\r\n",
                   err, sizeof err);
    ok(rc == 0 && s.model.links == 3, "BOM, UTF-8 comment and CRLF line ends (%s)", err);
    pd_scenario_free(&s);
    rc = load_text(c, &s, "forms.ini",
                   "[solver]\nsamples = 500.0\nt0 = 1e-320\nmax_steps : 7\n"
                   "[output]\nvideo = TRUE\nframes = 0\nformats = pdf,png,pdf\n", err, sizeof err);
    ok(rc == 0 && s.solver.samples == 500 && s.solver.t0 > 0 && s.solver.max_steps == 7 && s.output.video == 1
       && s.output.frames == 0 && s.output.formats == (PD_FMT_PDF | PD_FMT_PNG),
       "500.0 as integer, underflow to a denormal, ':' pairs, bool words (%s)", err);
    pd_scenario_free(&s);
    pd_scenario_free(&d);

    rc = load_text(c, &s, "sizes.ini", "[output]\nmax_memory = 1.5GiB\n[solver]\nmax_total_steps = 1e3\n"
                   "[model] ; a comment after a section\nlinks = 3\n", err, sizeof err);
    ok(rc == 0 && s.output.max_memory == 1.5 * 1024 * 1024 * 1024 && s.solver.max_total_steps == 1000 && s.model.links == 3,
       "max_memory 1.5GiB, max_total_steps 1e3, a comment after [section] (%s)", err);
    pd_scenario_free(&s);

    pd_scenario_default(&s);
    rc = pd_scenario_load_string(&s, "[model]\nlinks=5\n", "text", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.model.links == 5 && strcmp(s.source, "text") == 0, "pd_scenario_load_string");
    rc = pd_scenario_load_string(&s, "[model]\nlinks=x\n", "text", err, sizeof err);
    ok(rc < 0 && strstr(err, "text:2: [model] links = 'x'"), "its messages name origin:line (%s)", err);
    pd_scenario_free(&s);
}

static void test_json(void)
{
    pd_scenario s;
    pd_scenario_default(&s);
    struct json_object* o = json_object_new_object();
    ok(pd_scenario_to_json(&s, o) == 0, "pd_scenario_to_json succeeds");
    struct json_object *m, *v, *i, *out;
    int got = json_object_object_get_ex(o, "model", &m)
              && json_object_object_get_ex(o, "initial", &i)
              && json_object_object_get_ex(o, "output", &out);
    ok(got, "model, initial and output sections");
    ok(got && json_object_object_get_ex(m, "links", &v) && json_object_get_int(v) == 2,
       "model.links = 2");
    ok(got && json_object_object_get_ex(m, "mass", &v) && json_object_array_length(v) == 2,
       "model.mass is a list of 2");
    ok(got && json_object_object_get_ex(i, "position_keys", &v) && json_object_array_length(v) == 4
       && strcmp(json_object_get_string(json_object_array_get_idx(v, 2)), "x2") == 0,
       "initial.position_keys = x1 y1 x2 y2");
    ok(got && json_object_object_get_ex(i, "velocity_keys", &v)
       && strcmp(json_object_get_string(json_object_array_get_idx(v, 3)), "y2d") == 0,
       "initial.velocity_keys end with y2d");
    ok(got && json_object_object_get_ex(i, "position", &v)
       && json_object_get_double(json_object_array_get_idx(v, 0)) == SQRT2,
       "initial.position[0] reads back exactly");
    ok(got && json_object_object_get_ex(out, "formats", &v) && json_object_array_length(v) == 3,
       "output.formats lists png, svg, pdf");
    const char* text = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PLAIN);
    ok(strstr(text, "\"gravity\":9.81,") && strstr(text, "\"rtol\":1e-10")
       && strstr(text, "\"mass\":[1.0,1.0]") && strstr(text, "\"figures\":{\"width\":800"),
       "numbers written shortest round-trip: %.200s", text);
    json_object_put(o);
    pd_scenario_free(&s);
}

typedef struct bad_case {
    const char* what;
    const char* text;       // file content, NULL = no file
    size_t      len;        // its bytes, 0 = strlen
    const char* set[2];     // --set assignments, after the file
    const char* expect[4];  // parts of the message; a leading '@' stands for the file's path
} bad_case;

#define TXT(s) s, 0
#define BIN(s) s, sizeof(s) - 1
#define ONES8 "1,1,1,1,1,1,1,1,"

static const bad_case bad_cases[] = {
    {"unknown section", TXT("[modle]\nlinks = 2\n"), {0}, {"@:2", "[modle]", "links", "section"}},
    {"unknown key", TXT("[model]\nlinx = 2\n"), {0}, {"@:2", "linx", "'2'", "unknown key"}},
    {"number with trailing junk", TXT("[model]\ngravity = 1.0abc\n"), {0}, {"@:2", "gravity", "'1.0abc'"}},
    {"empty number", TXT("[model]\ngravity =\n"), {0}, {"@:2", "gravity = ''", "empty"}},
    {"bare hex prefix", TXT("[solver]\ntf = 0x\n"), {0}, {"@:2", "tf", "'0x'"}},
    {"hex number", TXT("[solver]\ntf = 0x10\n"), {0}, {"@:2", "tf", "'0x10'", "decimal"}},
    {"nan", TXT("[model]\nspring = nan\n"), {0}, {"@:2", "spring", "'nan'", "finite"}},
    {"inf", TXT("[solver]\natol = inf\n"), {0}, {"@:2", "atol", "'inf'", "finite"}},
    {"1e400 overflow", TXT("[solver]\ntf = 1e400\n"), {0}, {"@:2", "tf", "'1e400'", "range"}},
    {"-1e400 overflow", TXT("[model]\ngravity = -1e400\n"), {0}, {"@:2", "gravity", "'-1e400'"}},
    {"huge integer", TXT("[solver]\nsamples = 99999999999999999999999\n"), {0},
     {"@:2", "samples", "'99999999999999999999999'", "range"}},
    {"negative samples", TXT("[solver]\nsamples = -5\n"), {0}, {"@:2", "samples", "'-5'"}},
    {"one sample", TXT("[solver]\nsamples = 1\n"), {0}, {"@:2", "samples", "'1'", "at least 2"}},
    {"absurd samples 1e9", TXT("[solver]\nsamples = 1e9\n"), {0}, {"@:2", "samples", "'1e9'", "limit"}},
    {"links = 0", TXT("[model]\nlinks = 0\n"), {0}, {"@:2", "links", "'0'"}},
    {"links = 10000", TXT("[model]\nlinks = 10000\n"), {0}, {"@:2", "links", "'10000'", "64"}},
    {"fractional links", TXT("[model]\nlinks = 2.5\n"), {0}, {"@:2", "links", "'2.5'", "integer"}},
    {"mass list too short", TXT("[model]\nlinks = 3\nmass = 1,2\n"), {0},
     {"@:3", "mass", "'1,2'", "needs 1 or 3"}},
    {"length list too long", TXT("[model]\nlength = 1,2,3\n"), {0}, {"@:2", "length", "'1,2,3'"}},
    {"more entries than links can be", TXT("[model]\nmass = " ONES8 ONES8 ONES8 ONES8 ONES8 ONES8
                                          ONES8 ONES8 "1\n"), {0}, {"@:2", "mass", "more than 64"}},
    {"mass zero", TXT("[model]\nmass = 0\n"), {0}, {"@:2", "mass", "'0'", "positive"}},
    {"negative mass entry", TXT("[model]\nmass = 1,-2\n"), {0}, {"@:2", "mass", "'1,-2'", "entry 2"}},
    {"empty list entry", TXT("[model]\nlength = 1,,2\n"), {0}, {"@:2", "length", "'1,,2'", "empty"}},
    {"empty list", TXT("[model]\nmass =\n"), {0}, {"@:2", "mass = ''", "empty"}},
    {"list ending in a comma", TXT("[output]\nformats = png,\n[model]\nlinks = 2\n"), {0},
     {"@:2", "formats", "'png,'", "entry 2 is empty"}},
    {"bad list entry", TXT("[model]\nlength = 1,two\n"), {0}, {"@:2", "length", "'1,two'", "'two'"}},
    {"negative gravity", TXT("[model]\ngravity = -9.81\n"), {0}, {"@:2", "gravity", "'-9.81'"}},
    {"negative friction", TXT("[model]\nfriction = -1\n"), {0}, {"@:2", "friction", "'-1'"}},
    {"negative spring", TXT("[model]\nspring = -0.1\n"), {0}, {"@:2", "spring", "'-0.1'"}},
    {"tf equal to t0", TXT("[solver]\nt0 = 5\ntf = 5\n"), {0}, {"@:3", "tf", "'5'", "t0 = 5"}},
    {"zero rtol", TXT("[solver]\nrtol = 0\n"), {0}, {"@:2", "rtol", "'0'", "positive"}},
    {"negative atol", TXT("[solver]\natol = -1e-10\n"), {0}, {"@:2", "atol", "'-1e-10'"}},
    {"zero max_steps", TXT("[solver]\nmax_steps = 0\n"), {0}, {"@:2", "max_steps", "'0'"}},
    {"unknown formulation", TXT("[solver]\nformulation = index2\n"), {0},
     {"@:2", "formulation", "'index2'", "ggl"}},
    {"unknown method", TXT("[solver]\nmethod = rk4\n"), {0}, {"@:2", "method", "'rk4'", "auto, bdf, adams"}},
    {"adams with projection", TXT("[solver]\nformulation = ode-projection\nmethod = adams\n"), {0},
     {"@:3", "method", "'adams'", "BDF only"}},
    {"--set adams on an IDA formulation", TXT("[solver]\nformulation = ggl\n"), {"solver.method=adams"},
     {"--set solver.method=adams", "method", "'adams'", "IDA"}},
    {"erk on an IDA formulation", TXT("[solver]\nformulation = index1\nmethod = erk\n"), {0},
     {"@:3", "method", "'erk'", "IDA"}},
    {"--set formulation after adams", TXT("[solver]\nmethod = adams\n"), {"solver.formulation=index1"},
     {"--set solver.formulation=index1", "formulation", "'index1'", "@:2"}},
    {"zero fps", TXT("[animation]\nfps = 0\n"), {0}, {"@:2", "fps", "'0'"}},
    {"narrow frame", TXT("[animation]\nwidth = 8\n"), {0}, {"@:2", "width", "'8'", "16"}},
    {"100000x100000 frames", TXT("[animation]\nwidth = 100000\nheight = 100000\n"), {0},
     {"@:3", "height", "'100000'", "pixels"}},
    {"too many frames", TXT("[animation]\nfps = 1000\n[solver]\ntf = 1000\n"), {0},
     {"@:4", "tf", "'1000'", "frames"}},
    {"negative trail", TXT("[animation]\ntrail = -1\n"), {0}, {"@:2", "trail", "'-1'"}},
    {"crf beyond x264's range", TXT("[animation]\ncrf = 60\n"), {0}, {"@:2", "crf", "'60'", "51"}},
    {"unknown preset", TXT("[animation]\npreset = turbo\n"), {0}, {"@:2", "preset", "'turbo'", "x264"}},
    {"zero dpi", TXT("[figures]\ndpi = 0\n"), {0}, {"@:2", "dpi", "'0'"}},
    {"flat torque figure", TXT("[figures]\ntorque_height = 10\n"), {0}, {"@:2", "torque_height", "'10'"}},
    {"huge figure", TXT("[figures]\nwidth = 9000\nheight = 9000\n"), {0}, {"@:3", "height", "'9000'"}},
    {"empty dir", TXT("[output]\ndir =\n"), {0}, {"@:2", "dir = ''", "empty"}},
    {"unknown format", TXT("[output]\nformats = png,gif\n"), {0}, {"@:2", "formats", "'png,gif'", "'gif'"}},
    {"bad bool", TXT("[output]\nframes = maybe\n"), {0}, {"@:2", "frames", "'maybe'", "boolean"}},
    {"duplicate key", TXT("[model]\nlinks = 2\n\nlinks = 3\n"), {0}, {"@:4", "links", "'3'", "line 2"}},
    {"duplicate key across sections of one name", TXT("[solver]\ntf = 3\n[model]\n[solver]\ntf = 4\n"),
     {0}, {"@:5", "tf", "'4'", "line 2"}},
    {"initial key beyond links", TXT("[initial]\nx3 = 1.0\n"), {0}, {"@:2", "x3", "'1.0'", "links = 2"}},
    {"initial key beyond the limit", TXT("[initial]\ny65d = 1\n"), {0}, {"@:2", "y65d", "64"}},
    {"initial key of another form", TXT("[initial]\nz1 = 1\n"), {0}, {"@:2", "z1", "'1'"}},
    {"initial index with a leading zero", TXT("[initial]\nx01 = 1\n"), {0}, {"@:2", "x01"}},
    {"line without =", TXT("[model]\nthis is not a pair\n"), {0}, {"@:2", "'this is not a pair'"}},
    {"unterminated section", TXT("[model\nlinks = 2\n"), {0}, {"@:1", "'[model'"}},
    {"key before any section", TXT("links = 2\n"), {0}, {"@:1", "links", "'2'", "section"}},
    {"indented scalar continuation", TXT("[model]\nlinks = 2\n  3\n"), {0}, {"@:3", "links", "'3'", "indent"}},
    {"indented key after a key", TXT("[model]\nlinks = 2\n  mass = 1\n"), {0},
     {"@:3", "links", "'mass = 1'", "indent"}},
    {"comment on a continuation line (libinih keeps it)", TXT("[model]\nlinks = 2\nmass = 1,\n  2 ; kg\n"),
     {0}, {"@:4", "mass", "'1,2 ; kg'", "entry 2"}},
    {"NUL bytes", BIN("[model]\nlinks = 2\n\0\0\x01garbage"), {0}, {"@:3", "NUL", "column 1"}},
    {"binary garbage", BIN("\x7f" "ELF\x02\x01\x01\0\0\0\x02\0\x3e\0"), {0}, {"@:1", "not a text file"}},
    {"invalid UTF-8", BIN("[model]\n; caf\xe9\nlinks = 2\n"), {0}, {"@:2", "UTF-8", "column 6"}},
    {"overlong UTF-8", BIN("[model]\n; \xc0\xaf\n"), {0}, {"@:2", "UTF-8"}},
    {"--set without '='", NULL, 0, {"model.links"}, {"--set", "'model.links'", "section.key=value"}},
    {"--set without '.'", NULL, 0, {"links=2"}, {"--set", "'links=2'", "section.key=value"}},
    {"--set empty section", NULL, 0, {".links=2"}, {"--set", "'.links=2'"}},
    {"--set empty key", NULL, 0, {"model.=2"}, {"--set", "'model.=2'"}},
    {"--set unknown key", NULL, 0, {"model.bogus=1"}, {"--set model.bogus=1", "bogus", "'1'"}},
    {"--set unknown section", NULL, 0, {"modle.links=1"}, {"--set modle.links=1", "modle"}},
    {"--set malformed number", NULL, 0, {"solver.samples=abc"}, {"--set solver.samples=abc", "'abc'"}},
    {"--set control character", NULL, 0, {"output.dir=a\nb"}, {"--set output.dir=a\\x0ab", "control"}},
    {"--set links below a file's list", TXT("[model]\nmass = 1,2\n"), {"model.links=3"},
     {"@:2", "mass", "'1,2'", "--set model.links=3"}},
    {"--set links below a file's initial key", TXT("[initial]\ny3 = 0\n"), {"model.links=3", "model.links=2"},
     {"@:2", "y3", "'0'", "links = 2"}},
    {"--set initial key beyond links", NULL, 0, {"initial.x3=1"}, {"--set initial.x3=1", "x3", "'1'"}},
    {"--set t0 past tf", NULL, 0, {"solver.t0=20"}, {"--set solver.t0=20", "t0", "'20'", "tf = 10.0"}},
    {"--set fps past the frame limit", NULL, 0, {"animation.fps=1000", "solver.tf=200"},
     {"--set solver.tf=200", "tf", "'200'", "frames"}},
    /* reliability (issue #14) */
    {"tf - t0 overflows", TXT("[solver]\nt0 = -1e308\ntf = 1e308\n"), {0}, {"@:3", "tf", "'1e308'", "overflows"}},
    {"samples finer than times near 1e15 resolve", TXT("[solver]\nt0 = 1e15\ntf = 1000000000000010\n"), {0},
     {"@:3", "tf", "sample spacing", "resolve"}},
    {"frames finer than times near 1e10 resolve", TXT("[solver]\nt0 = 1e10\ntf = 10000000100\nsamples = 100\n"
     "[animation]\nfps = 100\n"), {0}, {"@:6", "fps", "frame spacing"}},
    {"tf - t0 below the integrator's arithmetic", TXT("[solver]\ntf = 1e-200\n"), {0}, {"@:2", "tf", "'1e-200'", "underflows"}},
    {"rtol below what doubles give", TXT("[solver]\nrtol = 1e-300\n"), {0}, {"@:2", "rtol", "'1e-300'", "between"}},
    {"rtol above control", TXT("[solver]\nrtol = 1e300\n"), {0}, {"@:2", "rtol", "'1e300'", "between"}},
    {"atol against the shortest link", TXT("[model]\nlength = 2,0.1\n[solver]\natol = 0.01\n"), {0},
     {"@:4", "atol", "'0.01'", "shortest link"}},
    {"dpi below 1", TXT("[figures]\ndpi = 0.01\n"), {0}, {"@:2", "dpi", "'0.01'", "between 1"}},
    {"zero max_total_steps", TXT("[solver]\nmax_total_steps = 0\n"), {0}, {"@:2", "max_total_steps", "'0'"}},
    {"max_memory not a size", TXT("[output]\nmax_memory = lots\n"), {0}, {"@:2", "max_memory", "'lots'", "auto"}},
    {"max_memory below 1M", TXT("[output]\nmax_memory = 1000\n"), {0}, {"@:2", "max_memory", "'1000'", "1M"}},
    {"lone CR line ends", BIN("[model]\rlinks = 3\r"), {0}, {"@:1", "carriage return", "column 8"}},
    {"text after a section header", TXT("[model]\nlinks = 2\n[solver] tf = 5\n"), {0},
     {"@:3", "'[solver] tf = 5'", "after the section"}},
    /* issue #12 keys */
    {"animation formats: unknown entry", NULL, 0, {"animation.formats=mp4,avi"},
     {"--set animation.formats=mp4,avi", "formats", "'avi'", "mp4, webm, gif, apng"}},
    {"animation formats: empty", NULL, 0, {"animation.formats="}, {"formats", "names no format"}},
    {"speed 0", NULL, 0, {"animation.speed=0"}, {"--set animation.speed=0", "speed", "'0'", "between 0.01"}},
    {"t_start past tf", NULL, 0, {"animation.t_start=11"}, {"t_start", "'11'", "[t0, tf)"}},
    {"t_end before t_start", NULL, 0, {"animation.t_start=5", "animation.t_end=4"},
     {"--set animation.t_end=4", "t_end", "'4'", "t_start = 5"}},
    {"slow motion past the frame limit", NULL, 0, {"animation.speed=0.01", "solver.tf=100"}, {"frames", "limit"}},
    {"gif_width too small", NULL, 0, {"animation.gif_width=3"}, {"gif_width", "'3'", "between 16"}},
    {"trail_masses unknown", NULL, 0, {"animation.trail_masses=some"}, {"trail_masses", "'some'", "last, all"}},
    {"output data unknown", NULL, 0, {"output.data=hdf5"}, {"--set output.data=hdf5", "data", "csv, npz, both"}},
};

static int check_message(const char* what, int rc, const char* err, const char* const* expect,
                         const char* path)
{
    int good = rc < 0 && err[0] && !strchr(err, '\n');
    const char* missing = NULL;
    for (int i = 0; i < 4 && expect[i]; i++) {
        char want[512];
        if (expect[i][0] == '@') snprintf(want, sizeof want, "%s%s", path ? path : "?", expect[i] + 1);
        else snprintf(want, sizeof want, "%s", expect[i]);
        if (!strstr(err, want)) {
            good = 0;
            missing = expect[i];
        }
    }
    return ok(good, "%s fails (rc %d) with a one-line message: %s%s%s", what, rc, err,
              missing ? " -- MISSING " : "", missing ? missing : "");
}

/* The issue #12 keys resolve and reach the JSON. */
static void test_media_keys(void)
{
    pd_scenario s;
    char err[512] = "";
    int rc = pd_scenario_default(&s);
    ok(rc == 0 && s.animation.formats == PD_ANIM_MP4 && s.animation.gif_width == 400 && s.animation.speed == 1.0 && s.animation.t_start == 0.0
           && s.animation.t_end == 10.0 && !s.animation.trail_all && s.output.data_files == PD_DATA_CSV,
       "defaults: formats mp4, gif_width 400, speed 1, t_start/t_end = t0/tf, trail last, data csv");
    const char* set[] = { "animation.formats=GIF, webm ,apng", "animation.speed=0.25", "animation.t_start=2",
                          "animation.t_end=4.5", "animation.trail_masses=all", "output.data=both",
                          "animation.gif_width=320" };
    for (size_t i = 0; rc == 0 && i < sizeof set / sizeof *set; i++) rc = pd_scenario_set(&s, set[i], err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.animation.formats == (PD_ANIM_GIF | PD_ANIM_WEBM | PD_ANIM_APNG) && s.animation.speed == 0.25 && s.animation.t_start == 2
           && s.animation.t_end == 4.5 && s.animation.trail_all && s.output.data_files == (PD_DATA_CSV | PD_DATA_NPZ) && s.animation.gif_width == 320,
       "formats (any case, spaces), speed, range, trail_masses, data, gif_width resolve (%s)", err);
    json_object* o = json_object_new_object();
    pd_scenario_to_json(&s, o);
    const char* txt = json_object_to_json_string(o);
    ok(strstr(txt, "\"formats\": [ \"webm\", \"gif\", \"apng\" ]") && strstr(txt, "\"speed\": 0.25")
           && strstr(txt, "\"data\": \"both\"") && strstr(txt, "\"trail_masses\": \"all\""),
       "the JSON holds them: %.300s", strstr(txt, "\"animation\"") ? strstr(txt, "\"animation\"") : txt);
    json_object_put(o);
    pd_scenario_free(&s);
}

static void test_bad_cases(ctx* c)
{
    int n = (int)(sizeof bad_cases / sizeof bad_cases[0]);
    for (int i = 0; i < n; i++) {
        const bad_case* b = &bad_cases[i];
        char err[1024] = "", name[32];
        const char* path = NULL;
        pd_scenario s;
        int rc = pd_scenario_default(&s);
        if (b->text) {
            snprintf(name, sizeof name, "bad%02d.ini", i);
            path = put_file(c, name, b->text, b->len ? b->len : strlen(b->text));
            if (!path) rc = -100;
            if (rc == 0) rc = pd_scenario_load(&s, path, err, sizeof err);
        }
        for (int j = 0; rc == 0 && j < 2 && b->set[j]; j++)
            rc = pd_scenario_set(&s, b->set[j], err, sizeof err);
        if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
        check_message(b->what, rc, err, b->expect, path);
        pd_scenario_free(&s);
    }
    ok(n >= 30, "%d malformed inputs in the table", n);
}

/* Cases that need the file system rather than a file's content. */
static void test_bad_files(ctx* c)
{
    char err[1024] = "", path[160];
    pd_scenario s;

    snprintf(path, sizeof path, "%s/missing.ini", c->dir);
    pd_scenario_default(&s);
    int rc = pd_scenario_load(&s, path, err, sizeof err);
    check_message("nonexistent file", rc, err, (const char* const[]){"@", "cannot open", NULL}, path);
    pd_scenario_free(&s);

    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, c->dir, err, sizeof err);
    check_message("directory as file", rc, err, (const char* const[]){"@", "directory", NULL}, c->dir);
    pd_scenario_free(&s);

    const char* locked = put_text(c, "locked.ini", "[model]\nlinks = 2\n");
    if (locked && chmod(locked, 0) == 0 && access(locked, R_OK) == 0) {
        ok(1, "unreadable file # SKIP running as root: chmod 000 does not stop reading");
    } else {
        pd_scenario_default(&s);
        rc = pd_scenario_load(&s, locked, err, sizeof err);
        check_message("unreadable file", rc, err,
                      (const char* const[]){"@", "cannot open", "ermission", NULL}, locked);
        pd_scenario_free(&s);
    }

    /* /proc/self/mem opens but reading offset 0 fails, even for root. */
    if (access("/proc/self/mem", F_OK) == 0) {
        pd_scenario_default(&s);
        rc = pd_scenario_load(&s, "/proc/self/mem", err, sizeof err);
        check_message("file that cannot be read", rc, err,
                      (const char* const[]){"@", "cannot read", NULL}, "/proc/self/mem");
        pd_scenario_free(&s);
    } else {
        ok(1, "file that cannot be read # SKIP no /proc/self/mem");
    }

    /* Too large: comment lines past PD_MAX_INI_BYTES. */
    size_t big = PD_MAX_INI_BYTES + 64;
    char* text = malloc(big);
    for (size_t i = 0; text && i < big; i++) text[i] = i % 64 == 63 ? '\n' : i % 64 ? 'x' : ';';
    const char* large = text ? put_file(c, "large.ini", text, big) : NULL;
    free(text);
    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, large, err, sizeof err);
    check_message("file over the size limit", rc, err, (const char* const[]){"@", "limit", NULL}, large);
    pd_scenario_free(&s);

    /* A line longer than libinih's buffer, which libinih would split. */
    char line[1024];
    int o = snprintf(line, sizeof line, "[model]\nlinks = 2\nmass = 1");
    while (o < 700) line[o++] = ' ';
    snprintf(line + o, sizeof line - (size_t)o, "\n");
    const char* longp = put_file(c, "long.ini", line, strlen(line));
    pd_scenario_default(&s);
    rc = pd_scenario_load(&s, longp, err, sizeof err);
    check_message("over-long line", rc, err, (const char* const[]){"@:3", "longer than", NULL}, longp);
    pd_scenario_free(&s);

    /* An absurdly long --set value. */
    char* huge = malloc(8192);
    if (huge) {
        int m = snprintf(huge, 8192, "model.mass=");
        while (m < 8000) m += snprintf(huge + m, 8192 - (size_t)m, "1,");
        huge[m - 1] = '\0';
        pd_scenario_default(&s);
        rc = pd_scenario_set(&s, huge, err, sizeof err);
        check_message("--set value of 8000 characters", rc, err,
                      (const char* const[]){"--set model.mass=1,1", "mass", "longer than", NULL}, NULL);
        pd_scenario_free(&s);
        free(huge);
    }

    /* A set after a failed load still works on a valid scenario object. */
    pd_scenario_default(&s);
    rc = pd_scenario_set(&s, NULL, err, sizeof err);
    ok(rc < 0 && strstr(err, "--set"), "a NULL assignment is an error (%s)", err);
    rc = pd_scenario_load(&s, NULL, NULL, 0);
    ok(rc == 0, "a NULL message buffer is allowed");
    pd_scenario_free(&s);
}

/* The key table the documentation is printed from: every entry documented,
 * every fixed key accepted by --set with its own default, every [initial]
 * pattern accepted for link 1, and each section's keys contiguous. */
static void test_key_table(void)
{
    pd_key_info k;
    char err[1024], a[256];
    int n = 0, patterns = 0, prev_changes = 0;
    const char* prev = "";
    pd_scenario s;
    pd_scenario_default(&s);
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++, n++) {
        ok(k.section && k.name && k.type && k.def && k.unit && k.range && k.desc && k.desc[0]
           && k.range[0] && k.def[0], "key %d [%s] %s documented (range '%s', desc '%s')", i,
           k.section, k.name, k.range, k.desc);
        if (strcmp(prev, k.section) != 0) prev_changes++;
        prev = k.section;
        char* lt = strstr(k.name, "<i>");
        if (lt) {
            patterns++;
            snprintf(a, sizeof a, "%s.%.*s1%s=0.5", k.section, (int)(lt - k.name), k.name, lt + 3);
        } else {
            snprintf(a, sizeof a, "%s.%s=%s", k.section, k.name, k.def);
        }
        // theta/omega stand instead of x/y of a link: set them on a scenario of their own.
        int alt = lt && (!strncmp(k.name, "theta", 5) || !strncmp(k.name, "omega", 5));
        pd_scenario s2;
        pd_scenario_default(&s2);
        int rc = pd_scenario_set(alt ? &s2 : &s, a, err, sizeof err);
        if (alt && rc == 0) rc = pd_scenario_finish(&s2, err, sizeof err);
        pd_scenario_free(&s2);
        ok(rc == 0, "--set %s accepted (%s)", a, rc ? err : "");
        if (!lt) {
            const char* v = pd_scenario_value(&s, k.section, k.name);
            ok(v && strcmp(v, k.def) == 0, "value of %s.%s reads back as '%s'", k.section, k.name,
               v ? v : "(null)");
        }
    }
    err[0] = 0;
    ok(pd_scenario_finish(&s, err, sizeof err) == 0, "the table's defaults finish (%s)", err);
    pd_scenario_free(&s);
    ok(n >= 31, "%d keys documented", n);
    ok(patterns == 6, "6 [initial] patterns (%d)", patterns);
    ok(prev_changes == 7, "7 sections, each contiguous (%d runs)", prev_changes);
    ok(pd_scenario_key_info(n, &k) < 0 && pd_scenario_key_info(-1, &k) < 0,
       "indices outside the table are refused");
}

/* finish() after one --set over the built-in defaults: 0 or the code. */
static int set_finish(const char* section, const char* name, double v, char* err, size_t errlen)
{
    char a[160];
    snprintf(a, sizeof a, "%s.%s=%.17g", section, name, v);
    pd_scenario s;
    pd_scenario_default(&s);
    int rc = pd_scenario_set(&s, a, err, errlen);
    if (rc == 0) rc = pd_scenario_finish(&s, err, errlen);
    pd_scenario_free(&s);
    return rc;
}

/* The documented ranges are the ones finish() enforces: for every numeric
 * range of the table ("A..B", ">= A", "> A", "<= B" after a comma), the
 * bounds are accepted and the values just outside refused. */
static void test_key_ranges(void)
{
    pd_key_info k;
    char err[1024];
    int checked = 0;
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++) {
        if (strstr(k.name, "<i>")) continue;
        int integer = strcmp(k.type, "integer") == 0;
        double step = integer ? 1 : 1e-3;  // lengths far below atol are refused by a cross-key rule
        double lo, hi;
        char* end;
        const char* r = k.range;
        int have_lo = 0, have_hi = 0, lo_open = 0;
        if (strstr(r, "..") && (lo = strtod(r, &end), end != r && end[0] == '.' && end[1] == '.')) {
            hi = strtod(end + 2, NULL);
            have_lo = have_hi = 1;
        } else if (strncmp(r, ">= ", 3) == 0 || strncmp(r, "> ", 2) == 0) {
            lo_open = r[1] != '=';
            lo = strtod(r + (lo_open ? 2 : 3), &end);
            have_lo = end != r + (lo_open ? 2 : 3);
            const char* le = strstr(r, ", <= ");
            if (le) {
                hi = strtod(le + 5, NULL);
                have_hi = 1;
            }
        }
        if (!have_lo) continue;
        checked++;
        double first = lo_open ? lo + step : lo;
        int rc_in = set_finish(k.section, k.name, first, err, sizeof err);
        ok(rc_in == 0, "[%s] %s = %g accepted (range '%s') %s", k.section, k.name, first, k.range,
           rc_in ? err : "");
        double below = lo_open ? lo : lo - step;
        ok(set_finish(k.section, k.name, below, err, sizeof err) < 0,
           "[%s] %s = %g refused (range '%s')", k.section, k.name, below, k.range);
        if (have_hi) {
            int rc_hi = set_finish(k.section, k.name, hi, err, sizeof err);
            ok(rc_hi == 0, "[%s] %s = %g accepted %s", k.section, k.name, hi, rc_hi ? err : "");
            ok(set_finish(k.section, k.name, hi + step * (integer ? 1 : hi), err, sizeof err) < 0,
               "[%s] %s above %g refused", k.section, k.name, hi);
        }
    }
    ok(checked >= 15, "%d numeric ranges checked against finish()", checked);
}

/* [initial] theta<i>/omega<i> (issue #10): degrees from the downward
 * vertical, counter-clockwise; instead of x/y, never with them; through
 * --set like any key, and the skipped [sweep] section. */
static void test_angles(void)
{
    char err[512] = "";
    pd_scenario s;
    pd_scenario_default(&s);
    pd_scenario_ignore_section(&s, "sweep");
    int r = pd_scenario_load_string(&s, "[initial]\ntheta1 = -90\n[sweep]\nmodel.spring = 1:2:2\n", "a.ini", err, sizeof err);
    if (r == 0) r = pd_scenario_set(&s, "initial.omega2=-90", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&s, err, sizeof err);
    ok(r == 0, "theta1 in a file, omega2 by --set, [sweep] passed over (%s)", err);
    ok(fabs(s.initial.pos[0] + 2) < 1e-15 && fabs(s.initial.pos[1]) < 1e-15 && s.initial.vel[0] == 0 && s.initial.vel[1] == 0,
       "theta1 = -90: link 1 to the left, at rest");
    // Link 2 keeps its default position (45 degrees up-right); omega about it.
    double w = -M_PI / 2, x = s.initial.pos[2], y = s.initial.pos[3];
    ok(fabs(s.initial.vel[2] + w * y) < 1e-15 && fabs(s.initial.vel[3] - w * x) < 1e-15, "omega2 = -90 deg/s turns link 2 clockwise");
    pd_scenario_free(&s);
    pd_scenario_default(&s);
    r = pd_scenario_load_string(&s, "[initial]\nx2 = 1\ntheta2 = 10\n", "b.ini", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&s, err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "b.ini:3") && strstr(err, "theta2") && strstr(err, "x2") && strstr(err, "b.ini:2"),
       "x2 and theta2: error at the later line naming both keys and lines (%s)", err);
    pd_scenario_free(&s);
    pd_scenario_default(&s);
    r = pd_scenario_load_string(&s, "[sweep]\nx = 1\n", "c.ini", err, sizeof err);
    ok(r == PD_ERR_INPUT && strstr(err, "sweep"), "[sweep] is an unknown section unless passed over");
    ok(pd_scenario_ignore_section(&s, "model") == PD_ERR_INPUT, "a scenario section cannot be passed over");
    pd_scenario_free(&s);
    pd_scenario_default(&s);
    r = pd_scenario_load_string(&s, "[initial]\ntheta1 = 30\nomega1 = -20\n", "d.ini", err, sizeof err);
    if (r == 0) r = pd_scenario_finish(&s, err, sizeof err);
    struct json_object* o = json_object_new_object();
    struct json_object *sec, *th, *om;
    int got = r == 0 && pd_scenario_to_json(&s, o) == 0 && json_object_object_get_ex(o, "initial", &sec) &&
              json_object_object_get_ex(sec, "theta_deg", &th) && json_object_object_get_ex(sec, "omega_deg_s", &om);
    ok(got && fabs(json_object_get_double(json_object_array_get_idx(th, 0)) - 30) < 1e-12 &&
       fabs(json_object_get_double(json_object_array_get_idx(om, 0)) + 20) < 1e-12 &&
       fabs(json_object_get_double(json_object_array_get_idx(th, 1)) - 135) < 1e-12,
       "summary JSON: initial.theta_deg (30, 135 by default) and omega_deg_s (-20)");
    json_object_put(o);
    pd_scenario_free(&s);
}

/* [solver] formulation and method (issue #9). */
static void test_formulation_keys(void)
{
    pd_scenario s;
    char err[512] = "";
    pd_scenario_default(&s);
    ok(s.solver.formulation == PD_FORM_HA_INDEX1 && s.solver.method == PD_METHOD_BDF, "default formulation ha-index1, method bdf");
    int rc = pd_scenario_set(&s, "solver.formulation=minimal", err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "solver.method=adams", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.solver.formulation == PD_FORM_MINIMAL && s.solver.method == PD_METHOD_ADAMS, "minimal with adams: %s", err);
    rc = pd_scenario_set(&s, "solver.formulation=ode-projection", err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "solver.method=erk", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    ok(rc == 0 && s.solver.formulation == PD_FORM_ODE_PROJECTION && s.solver.method == PD_METHOD_ERK, "ode-projection with erk: %s", err);
    rc = pd_scenario_set(&s, "solver.formulation=minimal", err, sizeof err);
    if (rc == 0) rc = pd_scenario_set(&s, "solver.method=adams", err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
    struct json_object* o = json_object_new_object();
    struct json_object *sv, *v;
    pd_scenario_to_json(&s, o);
    ok(json_object_object_get_ex(o, "solver", &sv) && json_object_object_get_ex(sv, "formulation", &v)
       && strcmp(json_object_get_string(v), "minimal") == 0 && json_object_object_get_ex(sv, "method", &v)
       && strcmp(json_object_get_string(v), "adams") == 0, "summary JSON names formulation and method");
    json_object_put(o);
    for (int f = 0; f < PD_NFORM; f++) {
        char set[64];
        snprintf(set, sizeof set, "solver.formulation=%s", pd_formulation_names[f]);
        rc = pd_scenario_set(&s, set, err, sizeof err);
        if (rc == 0) rc = pd_scenario_set(&s, "solver.method=bdf", err, sizeof err);
        if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
        ok(rc == 0 && s.solver.formulation == f, "formulation %s with bdf", pd_formulation_names[f]);
        // method = auto: bdf for IDA, erk for the ODE family.
        rc = pd_scenario_set(&s, "solver.method=auto", err, sizeof err);
        if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
        int want = f == PD_FORM_ODE_PROJECTION || f == PD_FORM_MINIMAL ? PD_METHOD_ERK : PD_METHOD_BDF;
        ok(rc == 0 && s.solver.method == want, "formulation %s with method auto is %s (got %s): %s",
           pd_formulation_names[f], pd_method_names[want], rc == 0 ? pd_method_names[s.solver.method] : "error", err);
    }
    // Strong friction makes the chain stiff: auto takes bdf for the ODEs too.
    static const struct { const char* friction; const char* tf; int method; } stiff[] = {
        { "model.friction=0.5", "solver.tf=10", PD_METHOD_ERK },
        { "model.friction=1000", "solver.tf=10", PD_METHOD_ERK },
        { "model.friction=1e5", "solver.tf=10", PD_METHOD_BDF },
        { "model.friction=1e5", "solver.tf=0.001", PD_METHOD_ERK },  // too short a span to matter
    };
    for (size_t i = 0; i < sizeof stiff / sizeof stiff[0]; i++) {
        rc = pd_scenario_set(&s, "solver.formulation=minimal", err, sizeof err);
        if (rc == 0) rc = pd_scenario_set(&s, "solver.method=auto", err, sizeof err);
        if (rc == 0) rc = pd_scenario_set(&s, stiff[i].friction, err, sizeof err);
        if (rc == 0) rc = pd_scenario_set(&s, stiff[i].tf, err, sizeof err);
        if (rc == 0) rc = pd_scenario_finish(&s, err, sizeof err);
        ok(rc == 0 && s.solver.method == stiff[i].method, "minimal, %s, %s: method auto is %s (%s)", stiff[i].friction,
           stiff[i].tf, pd_method_names[stiff[i].method], rc == 0 ? pd_method_names[s.solver.method] : err);
    }
    pd_scenario_free(&s);
}

int main(void)
{
    ctx c = {.n = 0};
    snprintf(c.dir, sizeof c.dir, "/tmp/pd_scenario_XXXXXX");
    if (!mkdtemp(c.dir)) {
        ok(0, "mkdtemp: %s", strerror(errno));
        return tap_done();
    }
    test_defaults();
    test_seed();
    test_overrides(&c);
    test_links(&c);
    test_forms(&c);
    test_json();
    test_formulation_keys();
    test_bad_cases(&c);
    test_media_keys();
    test_bad_files(&c);
    test_key_table();
    test_key_ranges();
    test_angles();
    for (int i = 0; i < c.n; i++) unlink(c.paths[i]);
    rmdir(c.dir);
    return tap_done();
}
