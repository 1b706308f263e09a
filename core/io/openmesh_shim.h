/* openmesh_shim.h — the C face of OpenMesh's file readers (OFF, OBJ, PLY, STL, OM).
 * The C++ side records the vertices and faces OpenMesh parses, in file order, with no topology of its
 * own (so a non-manifold edge is not split); every exception is caught and returned as an error. */
#ifndef PS_OPENMESH_SHIM_H
#define PS_OPENMESH_SHIM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Reads path with OpenMesh into plain arrays (malloc'd, caller frees):
 * v: 3*nv doubles; faces k: fidx[fstart[k] .. fstart[k+1]-1] (fstart has nf+1 entries).
 * Returns 0 on success, otherwise non-zero with a message in msg (never throws, never prints:
 * OpenMesh's own logging is silenced). The caller validates counts, ranges and finiteness. */
int ps_openmesh_read(const char *path, size_t *nv, double **v, size_t *nf, size_t **fstart, int64_t **fidx,
                     char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif
