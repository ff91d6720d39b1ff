/* fuzz_codecs_none — the PNG fuzzer's compare core without decoders. */
#include "compare/compare_codecs.h"

#include <stdio.h>

const pdc_codecs* pdc_codecs_get(char* err, size_t errlen)
{
    snprintf(err, errlen, "no video, SVG or PDF decoders in this program");
    return NULL;
}

const pdc_codecs* pdc_codecs_get_vector(char* err, size_t errlen)
{
    return pdc_codecs_get(err, errlen);
}
