/* mesh.h — the plain triangle mesh every stage of peakseg works on, and the polygon soup readers fill.
 * Invariants: tri holds 3*nt vertex indices < nv; tri_face[t] < nf maps each triangle back to the file's
 * own face (polygons are triangulated), so per-face output is always written for the file's faces. */
#ifndef PS_MESH_H
#define PS_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"

/* What a reader produced, before validation: polygons as an index list with offsets.
 * v: 3*nv coordinates; face k uses fidx[fstart[k] .. fstart[k+1]-1]; fidx may hold any int64 value
 * (readers do not check ranges, the builder does). fline/vline give the 1-based source line of each
 * face/vertex, or are NULL when the reader cannot tell (binary formats, OpenMesh). */
typedef struct ps_polysoup {
    size_t nv;
    double *v;
    size_t nf;
    size_t *fstart; /* nf + 1 */
    int64_t *fidx;
    size_t *vline;
    size_t *fline;
} ps_polysoup;

typedef struct ps_mesh {
    size_t nv;
    double *v; /* 3*nv */
    size_t nt;
    uint32_t *tri;      /* 3*nt, counter-clockwise seen from outside once oriented */
    uint32_t *tri_face; /* nt: index of the file face this triangle came from */
    size_t nf;          /* faces in the file (polygons before triangulation) */
} ps_mesh;

void ps_polysoup_free(ps_polysoup *s);
void ps_mesh_free(ps_mesh *m);

/* Validates a soup and triangulates it into *out.
 * Inputs: s (not modified), path (for messages). Checks: at least one face, every coordinate finite,
 * every face with >= 3 vertices, every index in [0, nv). Quads split along the shorter diagonal,
 * larger polygons by ear clipping in their best-fit plane (fan when clipping fails).
 * Errors: PS_EINPUT with "path:line: ..." (line when the soup knows it), PS_EFAIL on allocation. */
int ps_mesh_from_polysoup(const ps_polysoup *s, const char *path, ps_mesh *out, ps_error *err);

/* Deep copy. */
int ps_mesh_copy(const ps_mesh *src, ps_mesh *dst, ps_error *err);

/* A hash of what the file says: the vertex positions and the vertex and face counts (not the
 * triangulation or the orientation repair, which a later version may do differently), so a labelling made
 * on a mesh can tell whether it still belongs to the file. Never 0. */
uint64_t ps_mesh_fingerprint(const ps_mesh *m);

/* Axis-aligned bounding box: lo[3], hi[3]. Empty meshes give zeros. */
void ps_mesh_bbox(const ps_mesh *m, double lo[3], double hi[3]);

/* Length of the bounding box diagonal (the scale used for tolerances). */
double ps_mesh_diag(const ps_mesh *m);

#endif
