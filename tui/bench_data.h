/* bench_data.h — where a benchmark's shapes and their human segmentations are: PSB's layout
 * (data/off/<id>.off, data/seg/Benchmark/<id>/<id>_<k>.seg) or COSEG's (shapes/<id>.off, gt/<id>.seg), and
 * the simulated user's intent among them. Ids are the files' own numbers; nothing here trains or scores. */
#ifndef PS_BENCH_DATA_H
#define PS_BENCH_DATA_H

#include <stddef.h>
#include <stdint.h>

#include "psb_categories.h"
#include "../core/segmenter.h"

typedef struct bench_human {
    uint32_t *seg[64];
    int n;
    const uint32_t *intent; /* the simulated user's intended segmentation: one of seg, or own */
    uint32_t *own;          /* COSEG: its one labelling split into connected segments, as PSB's humans are */
} bench_human;

/* Where a category's meshes and human segmentations are: PSB's data/off/<id>.off and
 * data/seg/Benchmark/<id>/<id>_<k>.seg, or COSEG's shapes/<id>.off and gt/<id>.seg (one human each). */
typedef struct bench_layout {
    const char *root;
    int coseg;
    int sets; /* bench coseg: root holds the sets, each category is root/<name> */
} bench_layout;

/* The mesh file of id under L. */
void bench_mesh_path(const bench_layout *L, int id, char *p, size_t n);
/* The humans of shapes ids[n] (sh[i] prepared from id i), on `threads` workers: each shape's
 * segmentations, and its intent (the most typical one, or the first with intent_first; COSEG: its
 * labelling's connected segments). Errors (PS_EINPUT naming the file) as one shape at a time would give. */
int bench_load_humans(const bench_layout *L, const int *ids, const ps_prepared *sh, size_t n, int intent_first,
                      int threads, bench_human *hum, ps_error *err);
void bench_free_humans(bench_human *h);
/* One shape's humans, as bench_load_humans loads each (sh the mesh of id, loaded). */
int bench_human_load(const bench_layout *L, int id, const ps_shape *sh, int intent_first, bench_human *h, ps_error *err);
/* A folder category's meshes: the (at most) 20 smallest ids among its <id>.off files, ascending. */
void bench_folder_ids(const bench_layout *L, int ids[20], int *nids);
/* 1 when dir is a COSEG set: dir/shapes, and no PSB data/off beside it. */
int bench_is_coseg(const char *dir);
/* bench coseg ROOT: each folder of root that is a COSEG set, by name (root itself when it is one: then
 * *in_folders is 0), as categories without the paper's numbers. Returns an exit code, with the message
 * printed. */
int bench_coseg_sets(const char *root, psb_category **out, size_t *n, int *in_folders);
void bench_free_sets(psb_category *sets, size_t n);

#endif
