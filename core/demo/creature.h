/* creature.h — the generated demo category: random four- to eight-legged creatures (body, head, legs,
 * tail, ears) as smooth unions of ellipsoids and capsules, polygonised into closed manifold meshes with a
 * ground-truth segment (part instance) and part type per face. Deterministic for a (seed, index). */
#ifndef PS_CREATURE_H
#define PS_CREATURE_H

#include <stdint.h>

#include "../mesh.h"

enum ps_part { PS_PART_BODY, PS_PART_HEAD, PS_PART_LEG, PS_PART_TAIL, PS_PART_EAR, PS_PART_COUNT };
extern const char *const ps_part_names[PS_PART_COUNT];

typedef struct ps_creature {
    ps_mesh mesh;
    uint32_t *segment; /* per face: part instance, 0..nseg-1, each a connected piece of surface */
    uint32_t *part;    /* per face: enum ps_part */
    size_t nseg;
    int nlegs;
} ps_creature;

/* Builds creature `index` of the category with the given seed, aiming at target_faces triangles
 * (clamped to 5000..30000). */
int ps_creature_make(uint64_t seed, int index, int target_faces, int threads, ps_creature *out, ps_error *err);
void ps_creature_free(ps_creature *c);

#endif
