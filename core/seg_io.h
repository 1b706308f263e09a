/* seg_io.h — PSB-style per-face label files: one non-negative integer per line, one line per face of
 * the mesh file, in file order. Used for segmentations (.seg) and for label files alike. */
#ifndef PS_SEG_IO_H
#define PS_SEG_IO_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"

/* Writes n labels atomically. */
int ps_seg_write(const char *path, const uint32_t *labels, size_t n, ps_error *err);

/* Reads a label file into *labels (malloc'd) and *n. expect > 0 requires exactly that many lines.
 * Errors: PS_EINPUT "path:line: ..." for non-integers, negative values or a wrong line count. */
int ps_seg_read(const char *path, size_t expect, uint32_t **labels, size_t *n, ps_error *err);

#endif
