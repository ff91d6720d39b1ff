/* plot_env.c — versions of the text and raster stack, the font's hash. */
#include "plot/plot_env.h"

#include <cairo.h>
#include <errno.h>
#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <glib.h>
#include <hb.h>
#include <pango/pango.h>
#include <pixman.h>
#include <stdio.h>
#include <string.h>

int pdr_file_sha256(const char* path, char hex[65])
{
    hex[0] = 0;
    FILE* f = fopen(path, "rb");
    if (!f) return -errno;
    GChecksum* ck = g_checksum_new(G_CHECKSUM_SHA256);
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) g_checksum_update(ck, buf, (gssize)n);
    int r = ferror(f) ? -EIO : 0;
    fclose(f);
    if (r == 0) snprintf(hex, 65, "%s", g_checksum_get_string(ck));
    g_checksum_free(ck);
    return r;
}

void pdr_plot_env(pdr_env* e, const char* font_file)
{
    pdr_env_add(e, "Cairo", "%s", cairo_version_string());
    pdr_env_add(e, "pixman", "%s", pixman_version_string());
    pdr_env_add(e, "Pango", "%s", pango_version_string());
    pdr_env_add(e, "HarfBuzz", "%s", hb_version_string());
    // FreeType answers through a library instance: the one Cairo and Pango
    // load is the same shared object.
    FT_Library ft;
    if (FT_Init_FreeType(&ft) == 0) {
        FT_Int ma = 0, mi = 0, pa = 0;
        FT_Library_Version(ft, &ma, &mi, &pa);
        pdr_env_add(e, "FreeType", "%d.%d.%d", ma, mi, pa);
        FT_Done_FreeType(ft);
    }
    int fc = FcGetVersion();   // major*10000 + minor*100 + revision
    pdr_env_add(e, "fontconfig", "%d.%d.%d", fc / 10000, fc / 100 % 100, fc % 100);
    if (font_file && font_file[0]) {
        char hex[65];
        pdr_env_add(e, "font file", "%s", font_file);
        if (pdr_file_sha256(font_file, hex) == 0) pdr_env_add(e, "font SHA-256", "%s", hex);
        else pdr_env_add(e, "font SHA-256", "unreadable");
    }
}
