/* fuzz_env — libFuzzer target for the environment fingerprint reader
 * (compare_env.h, issue 21).
 *
 * Input: the bytes of a summary.json or environment file.  Beyond the
 * sanitizers it checks the contract: a failure leaves one non-empty line
 * naming the input; a fingerprint has at most PDC_ENV_MAX_KEYS one-line
 * components, agrees with itself (no change, no words), and differs from
 * the empty one in exactly its components.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_env.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    pdc_env e;
    char err[512] = "";
    int r = pdc_env_parse((const char*)data, size, "fuzz.json", &e, err, sizeof err);
    if (r < 0) {
        if (!err[0] || strchr(err, '\n') || !strstr(err, "fuzz.json")) {
            fprintf(stderr, "bad message for %d: '%s'\n", r, err);
            abort();
        }
        return 0;
    }
    if (e.n > PDC_ENV_MAX_KEYS) abort();
    for (int i = 0; i < e.n; i++)
        if (strchr(e.key[i], '\n') || strchr(e.value[i], '\n')) abort();
    pdc_env_change* ch = NULL;
    int n = -1;
    if (pdc_env_diff(&e, &e, &ch, &n) == 0 && (n != 0 || pdc_env_changes_text(ch, n))) abort();
    pdc_env_changes_free(ch, n > 0 ? n : 0);
    pdc_env none = { 0 };
    if (pdc_env_diff(&e, &none, &ch, &n) == 0) {
        if (n != e.n) abort();
        char* t = pdc_env_changes_text(ch, n);
        if (n && (!t || strchr(t, '\n'))) abort();
        free(t);
        pdc_env_changes_free(ch, n);
    }
    pdc_env_free(&e);
    return 0;
}
