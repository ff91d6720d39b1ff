/* plot_env — the text and raster stack of figures and overlays, for the
 * run's environment fingerprint (io/envinfo.h): Cairo, pixman, Pango,
 * HarfBuzz, FreeType, fontconfig (each by its run-time version call) and
 * the font file drawn with, by path and SHA-256 of its bytes. */
#ifndef PDR_PLOT_ENV_H
#define PDR_PLOT_ENV_H

#include "io/envinfo.h"

/* font_file may be NULL or "" (no font used: no font keys). */
void pdr_plot_env(pdr_env* e, const char* font_file);
/* SHA-256 of the file's bytes as 64 hex digits; -errno when unreadable. */
int  pdr_file_sha256(const char* path, char hex[65]);

#endif
