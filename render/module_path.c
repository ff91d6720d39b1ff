/* module_path.c — beside /proc/self/exe, then the install directory. */
#include "module_path.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void* pdr_module_open(const char* name, const char* install_dir, char* err, size_t errlen)
{
    char exe[PATH_MAX], path[PATH_MAX + 256];
    char tried[PATH_MAX + 1024] = "";
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = 0;
        char* slash = strrchr(exe, '/');
        if (slash) *slash = 0;
        snprintf(path, sizeof path, "%s/%s", exe, name);
        // RTLD_LOCAL: the module's copies of shared code stay its own.
        void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (h) return h;
        snprintf(tried, sizeof tried, "%s (%s)", path, dlerror());
    }
    snprintf(path, sizeof path, "%s/%s", install_dir, name);
    void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (h) return h;
    const char* why = dlerror();
    if (err) snprintf(err, errlen, "cannot load %s: tried %.1500s%s%.1500s (%s)", name, tried, tried[0] ? ", " : "",
                      path, why ? why : "?");
    return NULL;
}
