/* model_io.h — the model file: magic "PEAKSEGM", format version, payload length, payload (label count and
 * names, feature and training parameters, input standardisation, the networks, label joins; little-endian), FNV-1a 64
 * checksum of the payload. A truncated, corrupt, foreign or newer file is refused with a clear message. */
#ifndef PS_MODEL_IO_H
#define PS_MODEL_IO_H

#include "segmenter.h"

#define PS_MODEL_VERSION 11 /* 2: merge_flat after min_segment; 3: prior_weight after it; 4: label joins last;
                            * 5: split_crease after prior_weight; 6: a network count after the seed, then
                            * that many networks; 7: SDF's clipped share after the AGD sources; 8: GC's disc
                            * radius after it; 9: the anisotropy descriptor (four inputs a network) and
                            * its weight after GC's; 10: the segment price last; 11: the tube descriptor (five inputs a
                            * network) and its weight after the anisotropy's */

/* Writes m atomically. */
int ps_model_write(const ps_model *m, const char *path, ps_error *err);
/* Reads path into *m: format 11; older formats (their networks read fewer descriptors) are refused, naming
 * the version and what to do. Errors: PS_EINPUT naming the file and what is wrong with it. */
int ps_model_read(const char *path, ps_model *m, ps_error *err);

#endif
