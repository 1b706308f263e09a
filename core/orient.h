/* orient.h — making triangle winding consistent per component and outward (positive signed volume),
 * which SDF rays, dihedral signs and shading all rely on. Changes m->tri in place and keeps topo valid. */
#ifndef PS_ORIENT_H
#define PS_ORIENT_H

#include "topology.h"

typedef struct ps_orient_report {
    size_t tris_flipped;        /* triangles whose winding changed in total */
    size_t comps_inverted;      /* components turned inside out (negative volume) and flipped back */
    size_t comps_nonorientable; /* components with no consistent winding (Moebius-like); left as found */
    size_t comps_open;          /* components with boundary, whose outside is a guess (volume about the centroid) */
} ps_orient_report;

/* Orients m's triangles consistently over the dual graph of each component, then flips components
 * whose signed volume (about their centroid) is negative. topo->tri_edge is updated to match. */
int ps_orient(ps_mesh *m, ps_topology *topo, ps_orient_report *rep, ps_error *err);

#endif
