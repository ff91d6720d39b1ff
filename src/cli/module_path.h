/* module_path — find and open pendulum's loadable module.
 *
 * The light `pendulum` binary links only libc, libpng, json-c, nettle and
 * zlib; the commands and decoders that need SUNDIALS, Cairo/Pango, OSMesa,
 * libav*, librsvg or poppler live in one shared module loaded on first use.
 * It is looked for beside the running executable (/proc/self/exe: the build
 * tree), then at rel_dir relative to the executable's parent directory (an
 * installed tree, even moved or staged with DESTDIR), then in the
 * configured install directory.  One open per
 * process: dlopen() returns the same handle every time.
 */
#ifndef PDR_MODULE_PATH_H
#define PDR_MODULE_PATH_H

#include <stddef.h>

/* dlopen()'s handle of the module, or NULL with the places tried in err. */
void* pdr_module_open(const char* name, const char* rel_dir, const char* install_dir, char* err,
                      size_t errlen);

#endif
