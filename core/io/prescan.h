/* prescan.h — structural checks run on a file before OpenMesh parses it: OpenMesh reports success on
 * truncated or garbage files and allocates whatever a header claims, so peakseg first establishes what
 * the file declares (vertex and face counts, polygon sizes) and that it can hold it. */
#ifndef PS_PRESCAN_H
#define PS_PRESCAN_H

#include <stddef.h>
#include <stdint.h>

#include "../ps_error.h"

typedef struct ps_declared {
    size_t nv;       /* vertices the file declares (STL: 3 per facet, before OpenMesh merges them) */
    size_t nf;       /* faces the file declares */
    size_t corners;  /* sum of polygon sizes, where known (0 = unknown) */
    int binary;
} ps_declared;

/* Each returns PS_OK with *d filled, or PS_EINPUT "path[:line]: ...". buf is NUL-terminated. */
int ps_prescan_obj(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err);
int ps_prescan_ply(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err);
int ps_prescan_stl(const char *buf, size_t len, const char *path, ps_declared *d, ps_error *err);

#endif
