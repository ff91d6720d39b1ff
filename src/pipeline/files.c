#include "pipeline/files.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/afile.h"
#include "pd_error.h"

int pd_outdir_prepare(const char* dir, char* err, size_t errlen)
{
    struct stat st;
    if (!dir[0]) {
        snprintf(err, errlen, "output directory: [output] dir = '': empty path");
        return PD_ERR_INPUT;
    }
    if (stat(dir, &st) == 0 && !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "output directory '%s' exists and is not a directory", dir);
        return PD_ERR_INPUT;
    }
    int r = pdr_mkdirs(dir);
    if (r < 0) {
        snprintf(err, errlen, "output directory '%s' cannot be created: %s", dir, strerror(-r));
        return PD_ERR_INPUT;
    }
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "output directory '%s' is not a directory", dir);
        return PD_ERR_INPUT;
    }
    // access(W_OK) is not enough for root or read-only mounts: try a file.
    char probe[4096];
    char path[4096];
    snprintf(path, sizeof path, "%s/.probe", dir);
    if (pdr_afile_tmpname(path, probe, sizeof probe) < 0) {
        snprintf(err, errlen, "output directory '%s': path too long", dir);
        return PD_ERR_INPUT;
    }
    int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0666);
    if (fd < 0) {
        snprintf(err, errlen, "output directory '%s' is not writable: %s", dir, strerror(errno));
        return PD_ERR_INPUT;
    }
    close(fd);
    unlink(probe);
    return 0;
}
