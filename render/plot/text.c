#include "plot/text.h"

#include <errno.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <pango/pangofc-fontmap.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct pdr_text {
    FcConfig*             fc;          // private configuration holding one font
    PangoFontMap*         map;         // cairo (FreeType) font map over fc
    PangoContext*         ctx;         // fixed font options, identity matrix
    PangoFontDescription* desc;        // family; the size is set per string
    char*                 family;      // from the font file (owned)
    int                   bad_markup;  // strings drawn as plain text
};

/* The one font file has one face; bold and italic markup ask fontconfig to
 * synthesize them (what the system's 90-synthetic.conf would do, which our
 * empty configuration lacks). */
static void synthesize(FcPattern* p, gpointer data)
{
    (void)data;
    double w;
    int slant;
    if (FcPatternGetDouble(p, FC_WEIGHT, 0, &w) == FcResultMatch && w > FC_WEIGHT_MEDIUM) {
        FcPatternDel(p, FC_EMBOLDEN);
        FcPatternAddBool(p, FC_EMBOLDEN, FcTrue);
    }
    if (FcPatternGetInteger(p, FC_SLANT, 0, &slant) == FcResultMatch && slant > FC_SLANT_ROMAN) {
        FcMatrix m;
        FcMatrixInit(&m);
        m.xy = 0.2;
        FcPatternDel(p, FC_MATRIX);
        FcPatternAddMatrix(p, FC_MATRIX, &m);
    }
}

int pdr_text_create(pdr_text** out, const char* font_file, char* err, size_t errlen)
{
    *out = NULL;
    const char* file = font_file;
    if (!file) {
        if (err) snprintf(err, errlen, "no font file given");
        return -EINVAL;
    }
    int r = -ENOMEM;
    cairo_font_options_t* fo = NULL;
    pdr_text* t = calloc(1, sizeof(*t));
    if (!t) goto fail;
    t->fc = FcConfigCreate();
    if (!t->fc) goto fail;
    // Only this file is known to the configuration, so every lookup (any
    // family, any missing glyph's fallback) resolves to it.
    if (!FcConfigAppFontAddFile(t->fc, (const FcChar8*)file)) {
        r = -ENOENT;
        if (err) snprintf(err, errlen, "%s: cannot load font file", file);
        goto fail;
    }
    FcFontSet* set = FcConfigGetFonts(t->fc, FcSetApplication);
    FcChar8* fam = NULL;
    if (!set || set->nfont < 1 ||
        FcPatternGetString(set->fonts[0], FC_FAMILY, 0, &fam) != FcResultMatch) {
        r = -ENOENT;
        if (err) snprintf(err, errlen, "%s: no font family in file", file);
        goto fail;
    }
    t->family = strdup((const char*)fam);
    if (!t->family) goto fail;
    t->map = pango_cairo_font_map_new_for_font_type(CAIRO_FONT_TYPE_FT);
    if (!t->map) {
        r = -EIO;
        if (err) snprintf(err, errlen, "%s: cairo has no FreeType font backend", file);
        goto fail;
    }
    pango_fc_font_map_set_config(PANGO_FC_FONT_MAP(t->map), t->fc);
    pango_fc_font_map_set_default_substitute(PANGO_FC_FONT_MAP(t->map), synthesize, NULL, NULL);
    t->ctx = pango_font_map_create_context(t->map);
    fo = cairo_font_options_create();
    if (!t->ctx || cairo_font_options_status(fo) != CAIRO_STATUS_SUCCESS) goto fail;
    // Hinting snaps outlines and advances to the device grid, which makes
    // metrics depend on scale and surface; without it a string measures the
    // same in a PNG and in a PDF.
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    pango_cairo_context_set_font_options(t->ctx, fo);
    pango_context_set_round_glyph_positions(t->ctx, FALSE);
    cairo_font_options_destroy(fo);
    fo = NULL;
    t->desc = pango_font_description_new();
    if (!t->desc) goto fail;
    pango_font_description_set_family(t->desc, t->family);
    *out = t;
    return 0;
fail:
    if (fo) cairo_font_options_destroy(fo);
    if (r == -ENOMEM && err) snprintf(err, errlen, "%s: out of memory", file);
    pdr_text_destroy(t);
    return r;
}

/* 1 when file loads as a font with a family name (what pdr_text_create
 * needs), else 0; *family (may be NULL) gets a copy of the name. */
static int font_loads(const char* file, char** family)
{
    FcConfig* fc = FcConfigCreate();
    int ok = 0;
    if (fc && FcConfigAppFontAddFile(fc, (const FcChar8*)file)) {
        FcFontSet* set = FcConfigGetFonts(fc, FcSetApplication);
        FcChar8* fam = NULL;
        ok = set && set->nfont >= 1 && FcPatternGetString(set->fonts[0], FC_FAMILY, 0, &fam) == FcResultMatch;
        if (ok && family) ok = (*family = strdup((const char*)fam)) != NULL;
    }
    if (fc) FcConfigDestroy(fc);
    return ok;
}

int pdr_text_font_resolve(const char* file, const char* family, char* used, size_t usedlen,
                          char* used_family, size_t famlen)
{
    char* fam = NULL;
    if (font_loads(file, &fam)) {
        snprintf(used, usedlen, "%s", file);
        if (used_family) snprintf(used_family, famlen, "%s", fam);
        free(fam);
        return 0;
    }
    // The system's own configuration, as any fontconfig client sees it;
    // made and dropped here, so the process-wide one stays untouched.
    int r = -ENOENT;
    FcConfig* sys = FcInitLoadConfigAndFonts();
    FcPattern* pat = FcNameParse((const FcChar8*)family);
    FcPattern* match = NULL;
    FcChar8* path = NULL;
    if (sys && pat && FcConfigSubstitute(sys, pat, FcMatchPattern)) {
        FcDefaultSubstitute(pat);
        FcResult res;
        match = FcFontMatch(sys, pat, &res);
        if (match && FcPatternGetString(match, FC_FILE, 0, &path) == FcResultMatch
            && font_loads((const char*)path, &fam)) {
            snprintf(used, usedlen, "%s", (const char*)path);
            if (used_family) snprintf(used_family, famlen, "%s", fam);
            free(fam);
            r = 1;
        }
    }
    if (match) FcPatternDestroy(match);
    if (pat) FcPatternDestroy(pat);
    if (sys) FcConfigDestroy(sys);
    return r;
}

void pdr_text_destroy(pdr_text* t)
{
    if (!t) return;
    if (t->desc) pango_font_description_free(t->desc);
    if (t->ctx) g_object_unref(t->ctx);
    if (t->map) {
        // Shutting the map down first closes it to the matching and sorting
        // threads Pango 1.50 starts per font set: without it a late one
        // could load the default fontconfig set-up after the map is gone,
        // which makes a later FcFini() abort (seen 1 run in 7 here).
        pango_fc_font_map_shutdown(PANGO_FC_FONT_MAP(t->map));
        // Pango 1.50's font map never drops the reference set_config() took
        // (its finalize forgets it); detaching the configuration releases it.
        pango_fc_font_map_set_config(PANGO_FC_FONT_MAP(t->map), NULL);
        g_object_unref(t->map);
    }
    if (t->fc) FcConfigDestroy(t->fc);
    free(t->family);
    free(t);
}

const char* pdr_text_family(const pdr_text* t) { return t->family; }

int pdr_text_bad_markup(const pdr_text* t) { return t->bad_markup; }

static PangoLayout* make_layout(pdr_text* t, const char* markup, double size, double ax)
{
    PangoLayout* l = pango_layout_new(t->ctx);
    if (!l) return NULL;
    // Pango sizes are ints in 1/1024 units; keep them in a range it accepts.
    if (!(size > 0.01)) size = 0.01;
    if (size > 1e5) size = 1e5;
    pango_font_description_set_absolute_size(t->desc, size * PANGO_SCALE);
    pango_layout_set_font_description(l, t->desc);
    PangoAttrList* attrs = NULL;
    char* text = NULL;
    GError* e = NULL;
    // pango_layout_set_markup() would print a warning on bad markup; parse
    // here so the failure is counted instead.
    if (pango_parse_markup(markup, -1, 0, &attrs, &text, NULL, &e)) {
        pango_layout_set_text(l, text, -1);
        pango_layout_set_attributes(l, attrs);
        pango_attr_list_unref(attrs);
        g_free(text);
    } else {
        if (e) g_error_free(e);
        t->bad_markup++;
        pango_layout_set_text(l, markup, -1);
    }
    pango_layout_set_alignment(l, ax < 0.25 ? PANGO_ALIGN_LEFT
                                  : ax > 0.75 ? PANGO_ALIGN_RIGHT : PANGO_ALIGN_CENTER);
    return l;
}

static void logical_box(PangoLayout* l, PangoRectangle* lr, pdr_text_box* box)
{
    pango_layout_get_extents(l, NULL, lr);
    box->w = (double)lr->width / PANGO_SCALE;
    box->h = (double)lr->height / PANGO_SCALE;
    box->baseline = (double)(pango_layout_get_baseline(l) - lr->y) / PANGO_SCALE;
}

int pdr_text_measure(pdr_text* t, const char* markup, double size, pdr_text_box* box)
{
    memset(box, 0, sizeof(*box));
    if (!markup || !*markup) return 0;
    PangoLayout* l = make_layout(t, markup, size, 0);
    if (!l) return -ENOMEM;
    PangoRectangle lr;
    logical_box(l, &lr, box);
    g_object_unref(l);
    return 0;
}

int pdr_text_draw(pdr_text* t, cairo_t* cr, const char* markup, double size,
                  double x, double y, double ax, double ay, double angle)
{
    if (!markup || !*markup) return 0;
    PangoLayout* l = make_layout(t, markup, size, ax);
    if (!l) return -ENOMEM;
    PangoRectangle lr;
    pdr_text_box box;
    logical_box(l, &lr, &box);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    if (angle != 0) cairo_rotate(cr, angle);
    cairo_move_to(cr, -ax * box.w - (double)lr.x / PANGO_SCALE,
                  -ay * box.h - (double)lr.y / PANGO_SCALE);
    pango_cairo_show_layout(cr, l);
    cairo_restore(cr);
    g_object_unref(l);
    return 0;
}

static PangoLayout* make_wrapped(pdr_text* t, const char* markup, double size, double width)
{
    PangoLayout* l = make_layout(t, markup, size, 0);
    if (!l) return NULL;
    if (width > 0 && width < 1e6) {
        pango_layout_set_width(l, (int)(width * PANGO_SCALE));
        pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
    }
    return l;
}

int pdr_text_measure_wrap(pdr_text* t, const char* markup, double size, double width,
                          pdr_text_box* box)
{
    memset(box, 0, sizeof(*box));
    if (!markup || !*markup) return 0;
    PangoLayout* l = make_wrapped(t, markup, size, width);
    if (!l) return -ENOMEM;
    PangoRectangle lr;
    logical_box(l, &lr, box);
    g_object_unref(l);
    return 0;
}

int pdr_text_draw_wrap(pdr_text* t, cairo_t* cr, const char* markup, double size,
                       double x, double y, double width, double* height)
{
    if (height) *height = 0;
    if (!markup || !*markup) return 0;
    PangoLayout* l = make_wrapped(t, markup, size, width);
    if (!l) return -ENOMEM;
    PangoRectangle lr;
    pdr_text_box box;
    logical_box(l, &lr, &box);
    cairo_move_to(cr, x, y - (double)lr.y / PANGO_SCALE);
    pango_cairo_show_layout(cr, l);
    g_object_unref(l);
    if (height) *height = box.h;
    return 0;
}

char* pdr_text_escape(const char* s)
{
    gchar* g = g_markup_escape_text(s ? s : "", -1);
    if (!g) return NULL;
    char* r = strdup(g);
    g_free(g);
    return r;
}

void pdr_text_release_globals(void)
{
    pango_cairo_font_map_set_default(NULL);
    cairo_debug_reset_static_data();
    FcFini();
}
