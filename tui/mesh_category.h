/* mesh_category.h — the meshes train, label and segment take as one category. Where a layout
 * tells a mesh's category, a list spanning several is refused: a PSB tree's data/off/<id>.off belongs to
 * the benchmark's category of that id, a COSEG set's <set>/shapes/<n>.off to its set. A folder of plain
 * meshes says nothing, so the user's word stands. */
#ifndef PS_MESH_CATEGORY_H
#define PS_MESH_CATEGORY_H

#include "mesh_list.h"

/* Expands args (as mesh_list_expand) into out, as one category:
 *   category NULL   every mesh, refused when they span several PSB categories or COSEG sets;
 *   category "all"  every mesh, no check (a dataset of one's own in the PSB layout, whatever its ids);
 *   category NAME   args is one PSB tree; the meshes of that PSB category it holds.
 * cmd names the command in messages. Returns EXIT_OK, or prints why and returns EXIT_USAGE (the
 * arguments) or EXIT_INPUT (unreadable or empty folders, no meshes of NAME); out is then empty. */
int mesh_list_category(char **args, size_t nargs, const char *category, const char *cmd, mesh_list *out);

/* The PSB id of a path .../data/off/<id>.<ext>, or -1 when the path is not laid out so. */
int mesh_psb_id(const char *path);

#endif
