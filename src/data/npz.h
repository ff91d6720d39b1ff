/* npz — numpy's .npz (numpy.load): a zip archive of one .npy array per
 * column, "<name>.npy", float64 in the host's byte order, shape (n,),
 * stored uncompressed (the data are doubles: deflate would cost seconds
 * for a few per cent).  Each entry's CRC-32 is zlib's; ZIP64 records are
 * added where a size or offset passes 4 GiB.  One pass, no seeking, so
 * fp may be a pipe or the temporary file of afile.h.
 */
#ifndef PD_NPZ_H
#define PD_NPZ_H

#include <stdio.h>

/* 0 or a negative errno. */
int pd_npz_write(FILE* fp, int ncol, const char* const* name, const double* const* col, long n);

#endif
