/* launcher — the `pendulum` executable as CI runs it: light.
 *
 * `pendulum --version` and `pendulum compare` (PNG files, hashes, reports)
 * run here on libc, libpng, json-c and nettle alone; every other command,
 * and compare's video, SVG and PDF decoders, are in the module
 * (pendulum-full.so, src/cli/main.c and all of render/), loaded on demand
 * (src/cli/module_path.h).  So the loader maps a handful of libraries instead
 * of some 150, which is most of a short command's time.  Exit codes are the
 * module's (main.c); 2 when the module cannot be loaded. */
#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_compare.h"
#include "cli/module_path.h"
#include "data/build_id.h"
#include "pd_config.h"

int main(int argc, char** argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V"))) {
        printf("pendulum %s (build %s)\n", PD_VERSION, pd_build_id());
        return fflush(stdout) == 0 ? 0 : 2;
    }
    if (argc >= 2 && !strcmp(argv[1], "compare")) {
        setvbuf(stdout, NULL, _IOLBF, 0);
        signal(SIGXFSZ, SIG_IGN);  // as pd_main: past the size limit a write fails (EFBIG)
        pd_cli cli = { .cmd = "compare", .out = stdout, .err = stderr };
        return pd_cmd_compare(&cli, argc - 1, argv + 1);
    }
    // Loading the module takes a while; a SIGINT (TERM, HUP) meanwhile must
    // reach the module's handler, not be lost (SIGINT is ignored in
    // background jobs) or kill the process: it stays pending until pd_main
    // has installed its handlers.
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGHUP);
    sigprocmask(SIG_BLOCK, &block, NULL);
    char err[1024];
    void* h = pdr_module_open(PD_MODULE_NAME, PD_MODULE_DIR_REL, PD_MODULE_DIR, err, sizeof err);
    int (*full_main)(int, char**) = h ? (int (*)(int, char**))dlsym(h, "pd_main") : NULL;
    if (!full_main) {
        fprintf(stderr, "pendulum: %s\n", h ? "the module has no pd_main" : err);
        return PD_EXIT_INPUT;
    }
    return full_main(argc, argv);
}
