/* envinfo.c — the component list and render/io's own libraries. */
#define _GNU_SOURCE
#include "io/envinfo.h"

#include <errno.h>
#include <limits.h>
#include <link.h>
#include <libdeflate.h>
#include <png.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

int pdr_env_add(pdr_env* e, const char* key, const char* fmt, ...)
{
    int i = 0;
    while (i < e->n && strcmp(e->key[i], key) != 0) i++;
    if (i == e->n) {
        if (e->n >= PDR_ENV_MAX) return -ENOSPC;
        snprintf(e->key[i], sizeof e->key[i], "%s", key);
        e->n++;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->value[i], sizeof e->value[i], fmt, ap);
    va_end(ap);
    // One line each: the manifest holds one component a line.
    for (char* p = e->value[i]; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f) *p = ' ';
    return 0;
}

const char* pdr_env_get(const pdr_env* e, const char* key)
{
    for (int i = 0; i < e->n; i++)
        if (strcmp(e->key[i], key) == 0) return e->value[i];
    return NULL;
}

void pdr_io_env(pdr_env* e)
{
    pdr_env_add(e, "libpng", "%s", png_get_libpng_ver(NULL));
    pdr_env_add(e, "zlib", "%s", zlibVersion());
    // libdeflate has no run-time version call.
    pdr_env_add(e, "libdeflate (compile-time)", "%s", LIBDEFLATE_VERSION_STRING);
}

typedef struct lib_find {
    const char* prefix;   // file name prefix looked for
    char*       out;      // its resolved file name (outlen)
    int         outlen;
    int         found;
} lib_find;

static int on_object(struct dl_phdr_info* info, size_t size, void* user)
{
    (void)size;
    lib_find* f = user;
    const char* path = info->dlpi_name;
    if (!path || !path[0]) return 0;
    const char* base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (strncmp(base, f->prefix, strlen(f->prefix)) != 0) return 0;
    // The soname is a link to the versioned file: name the file itself.
    char real[PATH_MAX];
    const char* name = realpath(path, real) ? real : path;
    const char* rb = strrchr(name, '/');
    snprintf(f->out, (size_t)f->outlen, "%s", rb ? rb + 1 : name);
    f->found = 1;
    return 1;
}

int pdr_env_loaded_lib(const char* prefix, char* out, int outlen)
{
    lib_find f = { prefix, out, outlen, 0 };
    if (outlen > 0) out[0] = 0;
    dl_iterate_phdr(on_object, &f);
    return f.found ? 0 : -ENOENT;
}
