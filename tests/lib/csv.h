/* csv — reads a numeric CSV with one header line into a row-major table;
 * for the tests' reference data. */
#ifndef PD_TEST_CSV_H
#define PD_TEST_CSV_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct csv_table {
    int     nrow, ncol;
    char**  name;   // (ncol)
    double* v;      // (nrow*ncol)
} csv_table;

static inline int csv_read(const char* path, csv_table* t)
{
    memset(t, 0, sizeof(*t));
    FILE* fp = fopen(path, "r");
    if (!fp) return -1;
    char* line = NULL;
    size_t cap = 0;
    if (getline(&line, &cap, fp) <= 0) { fclose(fp); free(line); return -1; }
    line[strcspn(line, "\r\n")] = 0;
    for (char* s = line; s; s = strchr(s, ',') ? strchr(s, ',') + 1 : NULL) t->ncol++;
    t->name = calloc((size_t)t->ncol, sizeof(char*));
    int c = 0;
    for (char* tok = strtok(line, ","); tok; tok = strtok(NULL, ",")) t->name[c++] = strdup(tok);
    int rcap = 0;
    while (getline(&line, &cap, fp) > 0) {
        if (t->nrow == rcap) {
            rcap = rcap ? 2 * rcap : 256;
            t->v = realloc(t->v, sizeof(double) * (size_t)rcap * (size_t)t->ncol);
        }
        char* s = line;
        for (c = 0; c < t->ncol; c++) {
            t->v[(size_t)t->nrow * t->ncol + c] = strtod(s, &s);
            if (*s == ',') s++;
        }
        t->nrow++;
    }
    free(line);
    fclose(fp);
    return 0;
}

static inline int csv_col(const csv_table* t, const char* name)
{
    for (int c = 0; c < t->ncol; c++)
        if (strcmp(t->name[c], name) == 0) return c;
    return -1;
}

static inline double csv_at(const csv_table* t, int row, int col) { return t->v[(size_t)row * t->ncol + col]; }

static inline void csv_free(csv_table* t)
{
    for (int c = 0; c < t->ncol; c++) free(t->name[c]);
    free(t->name);
    free(t->v);
    memset(t, 0, sizeof(*t));
}

static inline const char* test_data_path(const char* file, char* buf, size_t n)
{
    const char* dir = getenv("PD_TEST_DATA");
    snprintf(buf, n, "%s/%s", dir ? dir : "tests/reference", file);
    return buf;
}

#endif
