/* files_util — small file checks shared by the media tests. */
#ifndef PD_TEST_FILES_UTIL_H
#define PD_TEST_FILES_UTIL_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static inline int file_size(const char* path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (int)sb.st_size : -1;
}

/* 1 if both files exist and hold the same bytes. */
static inline int same_file(const char* a, const char* b)
{
    FILE* fa = fopen(a, "rb");
    FILE* fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) same = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* Entries of dir whose name contains part (0 if dir is missing). */
static inline int count_matching(const char* dir, const char* part)
{
    DIR* d = opendir(dir);
    int n = 0;
    struct dirent* de;
    while (d && (de = readdir(d)))
        if (strstr(de->d_name, part)) n++;
    if (d) closedir(d);
    return n;
}

/* A whole file, malloc'd and NUL-terminated; NULL if unreadable.  *len
 * (if not NULL) gets its size. */
static inline char* read_whole_file(const char* path, size_t* len)
{
    FILE* f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char* b = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[n] = 0;
        if (len) *len = (size_t)n;
    }
    return b;
}

#endif
