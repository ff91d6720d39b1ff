/* codecs_dl.c — pdc_codecs_get() for the light `pendulum` binary:
 * the decoders are the module's (module_path.h), loaded on the first video;
 * SVG and PDF load pendulum-vector.so (librsvg, poppler, Cairo) instead,
 * some 40 libraries rather than 160.  The handles stay open for the life of
 * the process. */
#include "compare/compare_codecs.h"
#include "cli/module_path.h"
#include "pd_config.h"

#include <dlfcn.h>
#include <stdio.h>

const pdc_codecs* pdc_codecs_get(char* err, size_t errlen)
{
    void* h = pdr_module_open(PD_MODULE_NAME, PD_MODULE_DIR_REL, PD_MODULE_DIR, err, errlen);
    if (!h) return NULL;
    const pdc_codecs* (*get)(void) = (const pdc_codecs* (*)(void))dlsym(h, "pdc_codecs_builtin");
    if (!get) {
        snprintf(err, errlen, "%s has no pdc_codecs_builtin", PD_MODULE_NAME);
        return NULL;
    }
    return get();
}

const pdc_codecs* pdc_codecs_get_vector(char* err, size_t errlen)
{
    void* h = pdr_module_open(PD_VECTOR_MODULE_NAME, PD_MODULE_DIR_REL, PD_MODULE_DIR, err, errlen);
    if (!h) return NULL;
    const pdc_codecs* (*get)(void) = (const pdc_codecs* (*)(void))dlsym(h, "pdc_codecs_vector_builtin");
    if (!get) {
        snprintf(err, errlen, "%s has no pdc_codecs_vector_builtin", PD_VECTOR_MODULE_NAME);
        return NULL;
    }
    return get();
}
