/* report_page — the text of report.pdf's summary page: parameters, initial
 * state, tolerances, solver statistics, initial residuals, switch times,
 * validity warnings, energy deviation and constraint maxima, as sections of
 * key/value lines for pd_figures_write(). */
#ifndef PD_REPORT_PAGE_H
#define PD_REPORT_PAGE_H

#include "figures/figures.h"
#include "data/summary.h"

typedef struct pd_report_page {
    int                nsection;
    pd_report_section* section;  // (nsection), pointing into the storage below
    int                nline;    // lines over all sections
    int                cap;      // lines allocated
    char**             key;      // (nline), owned
    char**             value;    // (nline), owned
    int*               first;    // first line of each section (nsection)
} pd_report_page;

int  pd_report_page_build(pd_report_page* p, const pd_summary_input* in);
void pd_report_page_free(pd_report_page* p);

#endif
