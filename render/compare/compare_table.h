/* compare_table — what the data readers share (not an API): appending text
 * and columns to a table, classifying a field, the three parsers. */
#ifndef PDC_COMPARE_TABLE_H
#define PDC_COMPARE_TABLE_H

#include "compare/compare_data.h"

/* Appends n bytes to t's text; *off where they start. -E2BIG past 4 GiB. */
int  pdc_tbl_text(pdc_table* t, const char* s, size_t n, uint32_t* off);
/* Appends a column name; -E2BIG past PDC_DATA_MAX_COLS. */
int  pdc_tbl_add_col(pdc_table* t, const char* name, size_t n);
/* A CSV field's kind and value (its text at off, n bytes). */
void pdc_cell_classify(const char* s, size_t n, pdc_cell* c, uint32_t off);

int  pdc_csv_parse(const char* name, const char* s, size_t n, pdc_table* t, char* err, size_t errlen);
int  pdc_npz_parse(const char* name, const unsigned char* b, size_t n, pdc_table* t, char* err,
                   size_t errlen);
int  pdc_json_parse(const char* name, const char* s, size_t n, pdc_table* t, char* err, size_t errlen);

#endif
