/* compare_codecs — the decoders compare needs beyond PNG: videos (libav*),
 * SVG (librsvg) and PDF (poppler-glib).
 *
 * compare.c reaches them only through this table, so the light `pendulum`
 * binary can load them from a module when a pair needs them
 * (codecs_dl.c) while libraries and tests link them in
 * (compare_codecs.c).  pdc_codecs_get() returns NULL with a message when
 * they cannot be had.
 */
#ifndef PDC_COMPARE_CODECS_H
#define PDC_COMPARE_CODECS_H

#include <stddef.h>
#include "io/envinfo.h"
#include "io/pngio.h"
#include "video/video_read.h"

typedef struct pdc_vector pdc_vector;   // an open SVG or PDF document

typedef struct pdc_codecs {
    // video_read.h
    int  (*video_open)(pdv_reader** r, const char* path, const pdv_reader_settings* s,
                       char* err, size_t errlen);
    const pdv_read_info* (*video_info)(const pdv_reader* r);
    int  (*video_next)(pdv_reader* r);
    int  (*video_index)(const pdv_reader* r);
    int  (*video_rgba)(pdv_reader* r, const uint8_t** rgba, int* stride, int* width, int* height);
    int  (*video_planes)(const pdv_reader* r, pdv_planes* p);
    int  (*video_status)(const pdv_reader* r);
    const char* (*video_error)(const pdv_reader* r);
    void (*video_close)(pdv_reader* r);
    int  (*planes_equal)(const pdv_planes* a, const pdv_planes* b);
    void (*log_quiet)(int quiet);
    // SVG (one page) and PDF documents
    int  (*vector_open)(const char* path, pdc_vector** v, int* npage, char* err, size_t errlen);
    /* Page (0-based) at dpi as RGBA8; -EFBIG over max_pixels (checked before rendering). */
    int  (*vector_page)(pdc_vector* v, int page, double dpi, long max_pixels, pdr_image* out,
                        char* err, size_t errlen);
    void (*vector_close)(pdc_vector* v);
} pdc_codecs;

/* The decoders; NULL with the reason in err when they are unavailable. */
const pdc_codecs* pdc_codecs_get(char* err, size_t errlen);
/* At least the vector_* entries and log_quiet (the light binary loads only
 * librsvg and poppler for them); NULL with the reason in err. */
const pdc_codecs* pdc_codecs_get_vector(char* err, size_t errlen);
/* The rasterizers' versions (librsvg, poppler: their run-time version
 * calls) into an environment fingerprint (io/envinfo.h).  Linked where the
 * decoders are linked: the module, and through it every run. */
void pdc_codecs_env(pdr_env* e);
/* The table itself (what the full module exports as "pdc_codecs_builtin"). */
const pdc_codecs* pdc_codecs_builtin(void);
/* The vector entries alone (pendulum-vector.so's "pdc_codecs_vector_builtin"). */
const pdc_codecs* pdc_codecs_vector_builtin(void);

/* compare_codecs_vector.c's decoders, for the tables. */
int  pdc_vector_open(const char* path, pdc_vector** v, int* npage, char* err, size_t errlen);
int  pdc_vector_page(pdc_vector* v, int page, double dpi, long max_pixels, pdr_image* out,
                     char* err, size_t errlen);
void pdc_vector_close(pdc_vector* v);

#endif
