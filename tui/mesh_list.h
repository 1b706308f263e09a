/* mesh_list.h — the meshes a command was given: files as they are, folders expanded. A folder in the PSB
 * layout gives data/off/<id>.off, in COSEG's shapes/<n>.off, otherwise its own mesh files; sorted by
 * number where the names are numbers, else by name. */
#ifndef PS_MESH_LIST_H
#define PS_MESH_LIST_H

#include <stddef.h>

typedef struct mesh_list {
    char **path;
    size_t n;
} mesh_list;

/* Returns 0, or prints "peakseg: PATH: ..." and returns -1 (no meshes, unreadable folder, no memory). */
int mesh_list_expand(char **args, size_t nargs, mesh_list *out);
void mesh_list_free(mesh_list *l);

/* The file name without folder and extension ("data/off/12.off" -> "12"), into out. */
void mesh_list_stem(const char *path, char *out, size_t cap);
/* Returns 0 when no two meshes share a stem, else prints "peakseg: A and B would both write DIR/STEM.seg"
 * and returns -1: outputs are named by stem, so one would overwrite the other (in parallel, whichever
 * finished last). */
int mesh_list_unique_stems(const mesh_list *l, const char *dir);

#endif
