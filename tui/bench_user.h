/* bench_user.h — the benchmark's simulated user at the decision graph: it moves the box corner over a grid
 * and keeps the box whose preview agrees best with its intent, on the joint graph, a shape's own graph, or
 * both in turn (the refinement). It sees only the training shapes' intents (ps_patch_rand). */
#ifndef PS_BENCH_USER_H
#define PS_BENCH_USER_H

#include "../core/patch_rand.h"
#include "../core/segmenter.h"

/* The user's box on decision graph d over rows of shapes s0..s1-1 of j (their intents are the patch-level
 * scorers pr[s0..s1-1]): every corner of a grid x grid grid tried (in parallel, picked as the serial loop
 * would, ties to the first corner in row order), the best kept in *sel and counted in *moves. Returns the
 * best preview's mean 1 - RI (INFINITY when out of memory or no box has 2..40 centres). lab[d->n]: scratch. */
double bench_user_search(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, size_t s0, size_t s1, int grid,
                         int threads, uint32_t *lab, ps_selection *sel, int *moves);

/* The same on a decision graph d over all of j's rows, scoring only the ns shapes shapes[] (pr[t] the intent of
 * shapes[t]): the workstation's fit to the references painted for some of its shapes (key f). */
double bench_user_search_shapes(const ps_dpc *d, const ps_joint *j, ps_patch_rand *pr, const size_t *shapes, size_t ns,
                                int grid, int threads, uint32_t *lab, ps_selection *sel, int *moves);

/* After the joint box (labels lab[j->n], soft rows P[j->n * k]), each of the nt training shapes is redrawn
 * on its own graph (dp), as the workstation's per-shape mode does: its clusters take the joint label most
 * of their area has (with means, also the category's nearest label mean is tried), the best box or the
 * joint labelling kept per shape, and a redrawn shape's rows of lab and P replaced. *preview gets the kept
 * previews' mean 1 - RI, *moves the boxes tried. One shape per task: the same for any thread count. */
int bench_user_refine(const ps_prepared *sh, const ps_joint *j, ps_patch_rand *pr, const ps_dpc_params *dp, size_t k,
                      int grid, int means, int nt, int threads, uint32_t *lab, double *P, double *preview, int *moves,
                      ps_error *err);

#endif
