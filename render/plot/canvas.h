/* canvas — a Cairo drawing target that becomes a PNG, SVG or PDF file.
 *
 * User units are pixels in every format: a PNG is width x height pixels, a
 * vector page measures width*72/dpi x height*72/dpi points and the canvas
 * scales it, so one drawing routine serves all three.  Pages start white.
 * Output is byte-for-byte reproducible: no dates in PDFs, and SVG ids that
 * cairo numbers process-wide ("surface57") renumbered from 1 per file.  The
 * file is written under a temporary name and renamed by pdr_canvas_close()
 * (render/io/afile.h); pdr_canvas_abort() leaves nothing behind.  A PDF canvas
 * can hold several pages, each with its own size.
 */
#ifndef PDR_CANVAS_H
#define PDR_CANVAS_H

#include <cairo.h>
#include <stddef.h>

typedef enum pdr_format { PDR_FORMAT_PNG, PDR_FORMAT_SVG, PDR_FORMAT_PDF } pdr_format;

typedef struct pdr_canvas pdr_canvas;

/* "png", "svg", "pdf". */
const char* pdr_format_ext(pdr_format fmt);

/* Returns 0, -EINVAL (size or dpi out of range), -ENOMEM or a negative errno
 * from creating the file; err names the path. */
int  pdr_canvas_open(pdr_canvas** c, const char* path, pdr_format fmt, double width,
                     double height, double dpi, char* err, size_t errlen);
/* Names the program in the file: PNG tEXt "Software", PDF /Creator (SVG
 * has no such field).  Call before drawing; the text is copied. */
int  pdr_canvas_set_software(pdr_canvas* c, const char* software);
/* The page's context, user units = px.  Valid until the next page or close. */
cairo_t* pdr_canvas_cairo(pdr_canvas* c);
/* Ends the page and starts a white one of the given size (PDF only: -ENOTSUP). */
int  pdr_canvas_new_page(pdr_canvas* c, double width, double height);
/* Finishes the file and renames it into place; frees c in every case.
 * Returns 0, -EIO (a cairo error) or a negative errno; err names the path. */
int  pdr_canvas_close(pdr_canvas* c, char* err, size_t errlen);
void pdr_canvas_abort(pdr_canvas* c);

#endif
