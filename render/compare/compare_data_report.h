/* compare_data_report — a data pair's part of the reports (not an API):
 * the "data" object of report.json and --json, its HTML section with a plot
 * of actual − expected per failing column, and the failing columns as one
 * line for JUnit. */
#ifndef PDC_COMPARE_DATA_REPORT_H
#define PDC_COMPARE_DATA_REPORT_H

#include <json-c/json.h>
#include <stdio.h>

#include "compare/compare.h"
#include "compare/compare_data.h"

json_object* pdc_data_json(const pdc_data_result* d);
void pdc_data_html(FILE* f, const pdc_data_result* d);
void pdc_data_junit_line(const pdc_data_result* d, char* b, size_t n);

#endif
