/* fuzz_data — libFuzzer target for compare's data readers (issue 21).
 *
 * Input: one selector byte, then a file's bytes.  The selector's low two
 * bits pick the reader: 0 CSV, 1 NPZ, 2 JSON, 3 manifest data lines (one
 * rule a line).  A table that reads is compared with itself, by row index
 * and by its first column as the key, with and without interpolation.
 * Beyond the sanitizers it checks the contract: a failure leaves one
 * non-empty line naming the input; a table stays within PDC_DATA_MAX_*;
 * a CSV or NPZ table measured against itself has no numeric difference.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_data.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static void check_msg(int r, const char* err)
{
    if (r < 0 && (!err[0] || strchr(err, '\n') || !strstr(err, "fuzz."))) {
        fprintf(stderr, "bad message for %d: '%s'\n", r, err);
        abort();
    }
}

static void rules(const uint8_t* data, size_t size)
{
    char* buf = malloc(size + 1);
    if (!buf) return;
    memcpy(buf, data, size);
    buf[size] = 0;
    for (char* line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        if (!pdc_drule_is_line(line)) continue;
        pdc_drule r;
        char err[512] = "";
        int rc = pdc_drule_parse(line, "fuzz.tol", 1, &r, err, sizeof err);
        check_msg(rc, err);
        if (rc == 0) {
            pdc_data_rules dr = { 0, 0, NULL, 0, 1, &r };
            (void)pdc_drule_match(&dr, "fuzz.csv", "x1");
            (void)pdc_drule_key(&dr, "fuzz.csv");
        }
        pdc_drule_free(&r);
    }
    free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size < 1) return 0;
    int sel = data[0] & 3;
    if (sel == 3) {
        rules(data + 1, size - 1);
        return 0;
    }
    static const char* const names[] = { "fuzz.csv", "fuzz.npz", "fuzz.json" };
    pdc_table t;
    char err[512] = "";
    int r = pdc_table_parse((pdc_data_format)sel, names[sel], data + 1, size - 1, &t, err, sizeof err);
    check_msg(r, err);
    if (r < 0) return 0;
    if (t.ncol > PDC_DATA_MAX_COLS || (double)t.nrow * t.ncol > PDC_DATA_MAX_CELLS) {
        fprintf(stderr, "table over the limits: %d columns, %ld rows\n", t.ncol, t.nrow);
        abort();
    }
    for (int mode = 0; mode < 3; mode++) {
        pdc_data_rules dr = { 0, 0, mode && t.ncol ? t.col[0] : NULL, mode == 2, 0, NULL };
        pdc_data_result d;
        char e2[512] = "";
        int rc = pdc_data_compare(&t, &t, names[sel], &dr, &d, e2, sizeof e2);
        if (rc == 0 && sel != PDC_FMT_JSON && !d.grid_differs)
            for (int i = 0; i < d.ncol; i++)
                if (d.col[i].max_abs != 0 && !isnan(d.col[i].max_abs)) {
                    fprintf(stderr, "column %s differs from itself by %g\n", d.col[i].name, d.col[i].max_abs);
                    abort();
                }
        if (rc == 0) {
            char line[1024];
            pdc_data_message(&d, line, sizeof line);
            for (int i = 0; i < d.ncol; i++) pdc_data_col_line(&d, &d.col[i], line, sizeof line);
        }
        pdc_data_result_free(&d);
    }
    pdc_table_free(&t);
    return 0;
}
