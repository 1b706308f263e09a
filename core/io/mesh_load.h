/* mesh_load.h — loading a mesh file (OFF, OBJ, PLY, STL) into a validated ps_mesh.
 * OFF goes through peakseg's native reader by default, everything through OpenMesh on request; either
 * way the file is checked first and the result validated, so a bad file is an error, never a crash. */
#ifndef PS_MESH_LOAD_H
#define PS_MESH_LOAD_H

#include "../mesh.h"

typedef enum ps_reader {
    PS_READER_AUTO = 0,  /* native for OFF, OpenMesh for the rest */
    PS_READER_NATIVE,    /* OFF only */
    PS_READER_OPENMESH,
} ps_reader;

typedef enum ps_format { PS_FMT_UNKNOWN = 0, PS_FMT_OFF, PS_FMT_OBJ, PS_FMT_PLY, PS_FMT_STL } ps_format;

/* The format an extension names (case-insensitive), or PS_FMT_UNKNOWN. */
ps_format ps_format_from_path(const char *path);
const char *ps_format_name(ps_format f);

/* Loads path into *out. reader selects the parser (see ps_reader); *used, when not NULL, receives the
 * reader that actually ran. Errors: PS_EINPUT with "path[:line]: ..." for unreadable, malformed or
 * unsupported files; PS_EFAIL on allocation failure. */
int ps_mesh_load(const char *path, ps_reader reader, ps_reader *used, ps_mesh *out, ps_error *err);

#endif
