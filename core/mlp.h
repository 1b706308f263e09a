/* mlp.h — the 4-layer perceptron of the method (input -> 64 -> 64 -> K, ReLU, softmax), trained by
 * mini-batch Adam on cross-entropy, in plain C. Inputs are standardised with the training set's mean and
 * spread, kept in the model. Deterministic for a seed (one thread, fixed order). */
#ifndef PS_MLP_H
#define PS_MLP_H

#include <stddef.h>
#include <stdint.h>

#include "ps_error.h"

typedef struct ps_mlp {
    int in, hidden, out;
    double *mu, *sd; /* in: input standardisation */
    double *w;       /* all weights and biases, layer by layer: W1 b1 W2 b2 W3 b3 (W[out][in]) */
    size_t nw;
    double *wt;      /* derived from w: W1, W2, W3 transposed (W[in][out]), what the forward pass reads */
} ps_mlp;

typedef struct ps_mlp_train_params {
    int epochs;      /* default 60 */
    int batch;       /* default 64 */
    double lr;       /* Adam step, default 3e-3 */
    double l2;       /* weight decay, default 1e-4 */
    uint64_t seed;   /* initialisation and shuffling */
    /* polled after each epoch (NULL: never), possibly from a worker thread: non-zero stops the training
     * with PS_EFAIL "cancelled" and leaves the network unusable. Never changes what a finished training gives. */
    int (*cancel)(void *ctx);
    void *cancel_ctx;
} ps_mlp_train_params;

void ps_mlp_train_params_default(ps_mlp_train_params *p);

/* A network with Glorot-uniform weights from seed. Errors: PS_EUSAGE, PS_EFAIL. */
int ps_mlp_init(ps_mlp *m, int in, int hidden, int out, uint64_t seed, ps_error *err);
void ps_mlp_free(ps_mlp *m);
/* A deep copy of src into dst (dst's old contents are not freed). Errors: PS_EFAIL. */
int ps_mlp_copy(ps_mlp *dst, const ps_mlp *src, ps_error *err);

/* Rebuilds m->wt from m->w: needed after writing m->w directly (a model read from disk); init and
 * training keep it current themselves. */
void ps_mlp_sync(ps_mlp *m);

/* Trains on n rows x[n*in] with targets: hard labels y (target == NULL) or soft rows target[n*out]
 * (y == NULL); weight[n] per row or NULL. Also sets the standardisation from x. */
int ps_mlp_train(ps_mlp *m, const double *x, const uint32_t *y, const double *target, const double *weight, size_t n,
                 const ps_mlp_train_params *p, ps_error *err);

/* Class probabilities prob[out] of one input row. */
void ps_mlp_predict(const ps_mlp *m, const double *x, double *prob);

/* prob[n*out] for rows x[n*in], in blocks through the mini-batch products: bit for bit n calls of
 * ps_mlp_predict, several times faster. Errors: PS_EFAIL (memory). */
int ps_mlp_predict_rows(const ps_mlp *m, const double *x, size_t n, double *prob, ps_error *err);

#endif
