/* module_path.c — beside /proc/self/exe, then <exe>/../<libdir>/pendulum,
 * then the configured install directory. */
#include "cli/module_path.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static void* try_open(const char* path, char* tried, size_t size)
{
    // RTLD_LOCAL: the module's copies of shared code stay its own.
    void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        size_t k = strlen(tried);
        const char* why = dlerror();
        snprintf(tried + k, size - k, "%s%.1000s (%.300s)", k ? ", " : "", path, why ? why : "?");
    }
    return h;
}

void* pdr_module_open(const char* name, const char* rel_dir, const char* install_dir, char* err,
                      size_t errlen)
{
    char exe[PATH_MAX], path[PATH_MAX + 256];
    char tried[4096] = "";
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = 0;
        char* slash = strrchr(exe, '/');
        if (slash) *slash = 0;
        snprintf(path, sizeof path, "%s/%s", exe, name);
        void* h = try_open(path, tried, sizeof tried);
        if (h) return h;
        // An installed tree, moved or staged with DESTDIR: <bin>/../<libdir>/pendulum.
        snprintf(path, sizeof path, "%s/../%s/%s", exe, rel_dir, name);
        h = try_open(path, tried, sizeof tried);
        if (h) return h;
    }
    snprintf(path, sizeof path, "%s/%s", install_dir, name);
    void* h = try_open(path, tried, sizeof tried);
    if (h) return h;
    if (err) snprintf(err, errlen, "cannot load %s: tried %.3000s", name, tried);
    return NULL;
}
