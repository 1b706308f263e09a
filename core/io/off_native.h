/* off_native.h — peakseg's own ASCII OFF reader (the PSB's format), faster than OpenMesh's and strict:
 * declared counts must be met, sizes are bounded by the file's length before anything is allocated. */
#ifndef PS_OFF_NATIVE_H
#define PS_OFF_NATIVE_H

#include <stddef.h>

#include "../mesh.h"

/* Parses buf (len bytes, NUL-terminated) as [ST][C][N][4]OFF text into *out, with line numbers.
 * Returns PS_EINPUT "path:line: ..." on malformed input; *binary is set (and nothing parsed) when the
 * header says "OFF BINARY", which the caller hands to OpenMesh. */
int ps_off_parse(const char *buf, size_t len, const char *path, ps_polysoup *out, int *binary, ps_error *err);
/* Whether buf opens as ps_off_parse expects a header: the keyword after any byte-order mark, blank space and
 * '#' comments (a header-less OFF, counts first, is not recognised). For a file named without an extension. */
int ps_off_sniff(const char *buf, size_t len);

#endif
