/* compare_codecs_static.c — pdc_codecs_get() for programs that link the
 * decoders in (tests, benchmarks, the module itself). */
#include "compare/compare_codecs.h"

const pdc_codecs* pdc_codecs_get(char* err, size_t errlen)
{
    (void)err;
    (void)errlen;
    return pdc_codecs_builtin();
}

const pdc_codecs* pdc_codecs_get_vector(char* err, size_t errlen)
{
    (void)err;
    (void)errlen;
    return pdc_codecs_builtin();
}
