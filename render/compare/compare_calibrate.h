/* compare_calibrate — tolerances from repeated runs, and flaky files.
 *
 * pdc_calibrate runs EXPECTED against each ACTUAL under the command line's
 * rules and the manifest, and keeps each file's verdict per run (flaky: the
 * verdicts differ) and its observed difference, which no tolerance changes:
 * per file the largest RMS (images, pages, videos' worst frame) and per data
 * column the largest |actual - expected|, with the run and the place.
 * pdc_calibrate_write writes a tolerances manifest (afile.h): each file's
 * tolerance is its largest observed difference times factor, the reason
 * says from how many runs and where; files and columns that never differed
 * stay exact (RMS 0, abs=0 rel=0); what cannot be expressed as a tolerance
 * (sizes, missing files, text cells, different sample grids) stays exact
 * with a comment saying why.
 */
#ifndef PDC_COMPARE_CALIBRATE_H
#define PDC_COMPARE_CALIBRATE_H

#include "compare/compare.h"

typedef struct pdc_calib_col {
    char*  name;          // column / key path (owned)
    double max_abs;       // largest |actual - expected| seen
    int    run;           // where (0-based run; -1: never differed)
    double key;           // the key there (t; NAN without one)
    long   row;           // the row there (0-based; -1 none)
    int    text_run;      // first run where a non-numeric cell differed (-1: none)
    int    integer;       // 1: every differing pair was of integers
} pdc_calib_col;

typedef struct pdc_calib_file {
    char*          name;     // relative path, a PDF's pages as one file (owned)
    pdc_kind       kind;
    double         max_rms;  // images: largest RMS seen
    int            rms_run;  // its run (-1: never differed)
    char           note[300];// why it cannot be calibrated ("" if it can)
    char           key[128]; // data: the key column ("" by row index)
    int            ncol;
    pdc_calib_col* col;      // data columns (ncol)
    pdc_status*    status;   // verdict per run (nrun; the worst page of a PDF)
} pdc_calib_file;

typedef struct pdc_calib {
    int             nrun;
    int             nfile;
    pdc_calib_file* file;    // in the order first seen (sorted by the walk)
} pdc_calib;

int  pdc_calibrate(const char* expected, const char* const* actual, int nrun, const pdc_settings* s,
                   pdc_calib* cal, char* err, size_t errlen);
/* manifest: the one the runs were judged by (its ignore= and key= lines are kept; NULL: none). */
int  pdc_calibrate_write(const pdc_calib* cal, const char* expected, const char* const* actual,
                         double factor, const char* manifest, const char* path, char* err, size_t errlen);
/* 1 when the file's verdict is not the same in every run. */
int  pdc_calib_flaky(const pdc_calib* cal, const pdc_calib_file* f);
void pdc_calib_free(pdc_calib* cal);

#endif
