/* mesh_write.h — writing a triangle mesh as OFF, OBJ, PLY (ASCII) or binary STL, atomically.
 * Coordinates are written with 17 significant digits so text formats round-trip exactly. */
#ifndef PS_MESH_WRITE_H
#define PS_MESH_WRITE_H

#include "../mesh.h"
#include "mesh_load.h"

/* Writes m (triangles) to path in the format its extension names. Errors: PS_EUSAGE for an unknown
 * extension, PS_EFAIL when the file cannot be written. */
int ps_mesh_write(const ps_mesh *m, const char *path, ps_error *err);

#endif
