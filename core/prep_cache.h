/* prep_cache.h — prepared shapes cached on disk by content: the key hashes the mesh file's bytes and every
 * parameter the unweighted features and the patches depend on, so an edited mesh or a changed setting never
 * reuses a stale entry, and a reopened category skips features and METIS. The descriptor weights and the
 * patch representative are applied on loading (one entry serves every weighting). Entries carry their own
 * checksum. */
#ifndef PS_PREP_CACHE_H
#define PS_PREP_CACHE_H

#include "segmenter.h"

/* The content key of path under p (0 on read failure, with err set). */
uint64_t ps_prep_key(const char *path, const ps_seg_params *p, ps_error *err);

/* ps_prepare through the cache folder dir (created by the caller): a valid entry "<dir>/<key>.prep" is
 * used (*hit = 1); otherwise the shape is prepared and the entry written atomically (*hit = 0). A corrupt
 * entry is recomputed, never trusted. A failed cache write is not an error (the result is still right). */
int ps_prepare_cached(const char *path, const ps_seg_params *p, const char *dir, ps_prepared *out, int *hit,
                      uint64_t *key, ps_error *err);

/* The same with the key already known (ps_prep_key of this path and p). */
int ps_prepare_cached_key(const char *path, const ps_seg_params *p, const char *dir, uint64_t key, ps_prepared *out,
                          int *hit, ps_error *err);

/* The same, also handing back the face features before the weights (*unweighted, nt * ps_n_descriptors,
 * the caller frees), from which ps_prepared_reweight gives the shape any other weighting. */
int ps_prepare_cached_unweighted(const char *path, const ps_seg_params *p, const char *dir, uint64_t key,
                                 ps_prepared *out, int *hit, double **unweighted, ps_error *err);

/* The patch count of a valid-looking cached entry, or 0 when there is none (reads the header only). */
size_t ps_prep_cache_patches(const char *dir, uint64_t key);

/* ps_dpc_compute through the cache: key names the input (the workstation hashes its shapes' keys; the
 * caller guarantees x is what key stands for), the parameters are hashed in here. */
int ps_dpc_cached(const double *x, size_t n, size_t dim, const ps_dpc_params *dp, uint64_t key, const char *dir,
                  ps_dpc *out, int *hit, ps_error *err);

/* Only the lookup: 1 with *out filled when a valid entry for (key, n, dim, dp) exists, else 0. */
int ps_dpc_cache_read(size_t n, size_t dim, const ps_dpc_params *dp, uint64_t key, const char *dir, ps_dpc *out);

#endif
