/* compare_data — numbers: CSV, NPZ and JSON files compared value by value.
 *
 * Every file becomes a table (pdc_table): named columns of cells.  A CSV is
 * its header and rows; an NPZ one column per array (a 2-D array one column
 * per index, "name[j]"); a JSON document one row whose columns are the key
 * paths of its leaves ("stats.steps", "torque_switch_times.0.3").
 * Two tables are paired column by column (by name) and row by row: by a
 * key column (the rule's or --key; else `t`, else `run`, when both have it;
 * a time column, `t` or `time`, is a sample grid, any other key pairs rows
 * by equal values in any order),
 * else by row index.  A numeric key (t) must give the same sample grid on
 * both sides, or with interpolate the columns are compared on the union of
 * the times (linear interpolation inside the common range).
 * A numeric value passes when |a - e| <= abs or |a - e| <= rel * |e|
 * (numdiff's rule with -F 1, e = EXPECTED); two integers are equal exactly
 * unless a manifest rule gives the column a tolerance; strings, booleans and
 * null equal only themselves; empty cells equal only empty ones, NaN only
 * NaN, an infinity only the same infinity.
 * Inputs are bounded (PDC_DATA_MAX_*): a bigger, truncated or malformed
 * file is an error naming the file, the line or key, and the value.
 * Functions return 0 or a negative code with a one-line message in err.
 */
#ifndef PDC_COMPARE_DATA_H
#define PDC_COMPARE_DATA_H

#include <stddef.h>
#include <stdint.h>

enum {
    PDC_DATA_MAX_BYTES = 64 << 20,     // a data file's size
    PDC_DATA_MAX_CELLS = 1 << 22,      // cells of one table (16 bytes each)
    PDC_DATA_MAX_COLS = 1 << 16,       // columns (CSV) / leaves (JSON) / arrays (NPZ)
    PDC_DATA_MAX_DEPTH = 64,           // JSON nesting
    PDC_DATA_PLOT_POINTS = 400,        // points kept per failing column for the HTML plot
    PDC_DATA_REPORT_COLS = 12,         // failing columns spelled out in the text message
};

typedef enum pdc_cell_type {
    PDC_CELL_ABSENT,   // past the end of a shorter NPZ array
    PDC_CELL_EMPTY,    // an empty CSV field
    PDC_CELL_NAN,
    PDC_CELL_INT,      // an integer literal (i)
    PDC_CELL_NUM,      // any other number, infinities included (v)
    PDC_CELL_STR,      // text that is not a number
    PDC_CELL_BOOL,     // JSON true / false (i)
    PDC_CELL_NULL,     // JSON null
    PDC_CELL_OBJECT,   // JSON {} or [] with nothing inside (i: 1 for an array)
} pdc_cell_type;

typedef struct pdc_cell {
    union {
        double  v;     // PDC_CELL_NUM
        int64_t i;     // PDC_CELL_INT, PDC_CELL_BOOL
    };
    uint32_t off;      // its text in the table's text (bytes)
    uint32_t meta;     // text length << 4 | pdc_cell_type
} pdc_cell;

static inline pdc_cell_type pdc_cell_kind(const pdc_cell* c) { return (pdc_cell_type)(c->meta & 15u); }

typedef enum pdc_data_format { PDC_FMT_CSV, PDC_FMT_NPZ, PDC_FMT_JSON } pdc_data_format;

typedef struct pdc_table {
    pdc_data_format format;
    int       ncol;
    char**    col;       // column names / key paths (ncol, owned)
    int       capcol;    // allocated entries of col
    long      nrow;
    pdc_cell* cell;      // row-major (nrow * ncol)
    char*     text;      // the cells' text (ntext bytes, owned)
    size_t    ntext;
    size_t    captext;
} pdc_table;

/* 1 if the name ends in .csv, .npz or .json (any case). */
int  pdc_is_data_name(const char* name);
/* Reads path by its extension (or, for a file given alone, its first bytes). */
int  pdc_table_load(const char* path, pdc_table* t, char* err, size_t errlen);
/* The same from memory (the fuzzer's entry); name is for messages. */
int  pdc_table_parse(pdc_data_format f, const char* name, const unsigned char* buf, size_t n,
                     pdc_table* t, char* err, size_t errlen);
void pdc_table_free(pdc_table* t);
/* Control characters in s (a message quoting names or cells) become '?'. */
void pdc_one_line(char* s);
/* The cell's text ("" for cells without one); *len its length. */
const char* pdc_cell_text(const pdc_table* t, const pdc_cell* c, size_t* len);
/* A cell's value as a double (NAN for what is not a number). */
double pdc_cell_number(const pdc_cell* c);

/* How one column was judged and what was found. */
typedef struct pdc_col_result {
    char*   name;          // column / key path (owned)
    double  abs_tol;       // the rule applied
    double  rel_tol;
    int     exact_int;     // 1: integers compared exactly (no rule named the column)
    int     rule_line;     // manifest line; 0: the command line's
    int     ignored;       // 1: a rule says ignore=1: not compared
    long    ncompared;     // pairs of cells compared
    long    nfail;         // cells beyond the rule
    long    nnumeric_fail; // of those, numeric pairs beyond the tolerance
    double  max_abs;       // largest |a - e| over numeric pairs (0 if none)
    long    max_abs_row;   // its row in EXPECTED (0-based; -1 none or interpolated)
    double  max_abs_key;   // the key there (t); NAN without a numeric key
    double  max_rel;       // largest |a - e| / |e| (INFINITY when e = 0 and a != 0)
    long    max_rel_row;
    double  max_rel_key;
    long    first_row;     // first failing row (-1: none)
    double  first_key;     // the key there: "agrees until t = ..."
    char    first[200];    // the first failing pair of cells, as text
    int     npt;           // plot of a - e over the key (failing numeric columns only)
    double* pt_x;          // key or row (npt, owned)
    double* pt_d;          // a - e (npt, owned)
} pdc_col_result;

typedef struct pdc_data_result {
    pdc_data_format format;
    long    nrow_e, nrow_a;     // rows of each side
    char    key[128];           // key column(s), comma-separated; "" = by row index
    int     numeric_key;        // 1: the key is one numeric column (t)
    int     grid_differs;       // 1: the key's sample grids differ
    int     interpolated;       // 1: compared on the union of the times
    long    npaired;            // rows (or union times) compared
    long    rows_only_e;        // rows without a partner (key pairing / row count)
    long    rows_only_a;
    double  key_lo, key_hi;     // range compared (numeric key)
    char    only_e[256];        // columns only in EXPECTED (comma list, cut)
    char    only_a[256];        // columns only in ACTUAL
    int     ncol_only_e, ncol_only_a;
    int     ncol;
    pdc_col_result* col;        // the common columns, in EXPECTED's order (ncol)
    int     ncol_fail;          // of them beyond their rules
    char    grid[300];          // why the grids differ ("" when they agree)
} pdc_data_result;

void pdc_data_result_free(pdc_data_result* d);

/* ---- rules (compare_manifest_data.c) ------------------------------------ */

/* A data line of the tolerances manifest:
 *     PATTERN  [columns=G,G...|keys=G,G...]  [abs=A] [rel=R] [ignore=1] [key=C,C...]  REASON
 * columns= (CSV/NPZ) and keys= (JSON paths) are the same list of globs;
 * without one the line covers every column of the file. */
typedef struct pdc_drule {
    char*  pattern;    // file glob (owned)
    int    line;       // 1-based
    int    ncolglob;
    char** colglob;    // column / key path globs (owned; 0: every column)
    double abs_tol;    // < 0: the command line's
    double rel_tol;    // < 0: the command line's
    int    ignore;     // 1: not compared
    char*  key;        // key column(s), comma-separated (owned, NULL: default)
    char*  reason;     // (owned, NULL if none)
} pdc_drule;

/* 1 if a manifest line (comment-free, trimmed) is a data rule. */
int  pdc_drule_is_line(const char* s);
/* Parses one data line; -EINVAL with "path:line: ..." in err. */
int  pdc_drule_parse(char* s, const char* path, int line, pdc_drule* r, char* err, size_t errlen);
void pdc_drule_free(pdc_drule* r);

/* The rules one column is judged by. */
typedef struct pdc_col_rules {
    double abs_tol, rel_tol;
    int    exact_int;
    int    ignore;
    int    line;
    const char* reason;
} pdc_col_rules;

/* What compare_data needs of the settings and the manifest. */
typedef struct pdc_data_rules {
    double            abs_tol;     // the command line's
    double            rel_tol;
    const char*       key;         // --key (NULL: default)
    int               interpolate; // --interpolate
    int               ndrule;
    const pdc_drule*  drule;       // the manifest's data lines (file order)
} pdc_data_rules;

/* The first data line matching file and column (NULL: none). */
const pdc_drule* pdc_drule_match(const pdc_data_rules* dr, const char* file, const char* column);
/* The key= of the first line for file that has one (NULL: none). */
const char* pdc_drule_key(const pdc_data_rules* dr, const char* file);

/* ---- the engine (compare_data.c) ----------------------------------------- */

/* Compares two tables under the rules for file name; fills d.  Returns 0
 * (the verdict is d->ncol_fail, d->grid_differs, the only_* counts) or a
 * negative code (out of memory, a bad key column) with the words in err. */
int  pdc_data_compare(const pdc_table* e, const pdc_table* a, const char* name,
                      const pdc_data_rules* dr, pdc_data_result* d, char* err, size_t errlen);
/* 1 when d passes. */
int  pdc_data_pass(const pdc_data_result* d);
/* One line of verdict for the pair's message. */
void pdc_data_message(const pdc_data_result* d, char* buf, size_t len);
/* One failing column as a line: "x2: agrees to ... until t = 4.21 (row 211); max |d| ..." */
void pdc_data_col_line(const pdc_data_result* d, const pdc_col_result* c, char* buf, size_t len);

#endif
