/* mlp.c — forward and backward passes for the three weight layers. One sample's prediction runs over
 * contiguous outputs (from a transposed copy of the weights); training runs a whole mini-batch through
 * mlp_gemm's blocked products. Both keep every sum in the textbook order, so the CPU changes only speed. */
#include "mlp.h"

#include "mlp_gemm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ps_mlp_train_params_default(ps_mlp_train_params *p)
{
    p->epochs = 60;
    p->batch = 64;
    p->lr = 3e-3;
    p->l2 = 1e-4;
    p->seed = 1;
    p->cancel = NULL, p->cancel_ctx = NULL;
}

static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double uniform(uint64_t *s) { return (double)(next(s) >> 11) * 0x1.0p-53; }

void ps_mlp_free(ps_mlp *m)
{
    if (!m)
        return;
    free(m->mu), free(m->sd), free(m->w), free(m->wt);
    memset(m, 0, sizeof *m);
}

int ps_mlp_copy(ps_mlp *dst, const ps_mlp *src, ps_error *err)
{
    memset(dst, 0, sizeof *dst);
    if (!src->w)
        return PS_OK;
    *dst = *src;
    dst->w = malloc(src->nw * sizeof *dst->w), dst->wt = malloc(src->nw * sizeof *dst->wt);
    dst->mu = malloc((size_t)src->in * sizeof *dst->mu), dst->sd = malloc((size_t)src->in * sizeof *dst->sd);
    if (!dst->w || !dst->wt || !dst->mu || !dst->sd) {
        ps_mlp_free(dst);
        return ps_fail(err, PS_EFAIL, "out of memory for a network");
    }
    memcpy(dst->w, src->w, src->nw * sizeof *dst->w), memcpy(dst->wt, src->wt, src->nw * sizeof *dst->wt);
    memcpy(dst->mu, src->mu, (size_t)src->in * sizeof *dst->mu), memcpy(dst->sd, src->sd, (size_t)src->in * sizeof *dst->sd);
    return PS_OK;
}

int ps_mlp_init(ps_mlp *m, int in, int hidden, int out, uint64_t seed, ps_error *err)
{
    memset(m, 0, sizeof *m);
    if (in < 1 || hidden < 1 || out < 2 || in > 4096 || hidden > 4096 || out > 4096)
        return ps_fail(err, PS_EUSAGE, "bad network shape %d -> %d -> %d -> %d (at least 2 classes)", in, hidden, hidden, out);
    m->in = in, m->hidden = hidden, m->out = out;
    m->nw = (size_t)hidden * in + hidden + (size_t)hidden * hidden + hidden + (size_t)out * hidden + out;
    m->w = malloc(m->nw * sizeof *m->w), m->wt = malloc(m->nw * sizeof *m->wt);
    m->mu = calloc((size_t)in, sizeof *m->mu), m->sd = malloc((size_t)in * sizeof *m->sd);
    if (!m->w || !m->wt || !m->mu || !m->sd) {
        ps_mlp_free(m);
        return ps_fail(err, PS_EFAIL, "out of memory for a network");
    }
    for (int i = 0; i < in; i++)
        m->sd[i] = 1;
    uint64_t s = seed;
    int fan[3][2] = {{in, hidden}, {hidden, hidden}, {hidden, out}};
    double *w = m->w;
    for (int l = 0; l < 3; l++) {
        double lim = sqrt(6.0 / (fan[l][0] + fan[l][1]));
        for (int k = 0; k < fan[l][0] * fan[l][1]; k++)
            *w++ = (2 * uniform(&s) - 1) * lim;
        for (int k = 0; k < fan[l][1]; k++)
            *w++ = 0;
    }
    ps_mlp_sync(m);
    return PS_OK;
}

/* pointers into the flat weight vector */
typedef struct layers {
    double *W1, *b1, *W2, *b2, *W3, *b3;
} layers;

static layers split(const ps_mlp *m, double *w)
{
    layers L;
    int I = m->in, H = m->hidden;
    L.W1 = w, L.b1 = L.W1 + (size_t)H * I;
    L.W2 = L.b1 + H, L.b2 = L.W2 + (size_t)H * H;
    L.W3 = L.b2 + H, L.b3 = L.W3 + (size_t)m->out * H;
    return L;
}

void ps_mlp_sync(ps_mlp *m)
{
    int I = m->in, H = m->hidden, O = m->out;
    layers L = split(m, m->w), T = split(m, m->wt);
    for (int j = 0; j < H; j++) {
        for (int i = 0; i < I; i++)
            T.W1[(size_t)i * H + j] = L.W1[(size_t)j * I + i];
        for (int i = 0; i < H; i++)
            T.W2[(size_t)i * H + j] = L.W2[(size_t)j * H + i];
        T.b1[j] = L.b1[j], T.b2[j] = L.b2[j];
    }
    for (int o = 0; o < O; o++) {
        for (int i = 0; i < H; i++)
            T.W3[(size_t)i * O + o] = L.W3[(size_t)o * H + i];
        T.b3[o] = L.b3[o];
    }
}

/* acc[n] += w[n] * s: each output's sum takes its inputs in increasing order, as a dot product would,
 * so the result is bit for bit the same while the loop runs over contiguous outputs (vectorised) */
static void axpy(double *restrict acc, const double *restrict w, double s, int n)
{
    for (int j = 0; j < n; j++)
        acc[j] += w[j] * s;
}

/* p[O] logits to probabilities. Logits that are not finite (a model whose weights overflow: training keeps
 * them small, but a file can hold any finite weight) give the uniform row, so no NaN reaches the energy,
 * where a NaN once sent the self-prior's assignment into an endless loop. Finite rows are unchanged. */
static void softmax_row(double *p, int O)
{
    double mx = -INFINITY, s = 0;
    int finite = 1;
    for (int o = 0; o < O; o++) {
        finite &= isfinite(p[o]) != 0;
        mx = p[o] > mx ? p[o] : mx;
    }
    if (!finite) {
        for (int o = 0; o < O; o++)
            p[o] = 1.0 / O;
        return;
    }
    for (int o = 0; o < O; o++)
        s += (p[o] = exp(p[o] - mx));
    for (int o = 0; o < O; o++)
        p[o] /= s;
}

/* forward: h1, h2 (post-ReLU), p (softmax) for standardised input z, from the transposed weights T.
 * Inputs the ReLU zeroed are skipped: adding w * 0 leaves a sum as it was, so nothing changes but time. */
static void forward(const ps_mlp *m, const layers *T, const double *z, double *h1, double *h2, double *p)
{
    int I = m->in, H = m->hidden, O = m->out;
    memcpy(h1, T->b1, (size_t)H * sizeof *h1);
    for (int i = 0; i < I; i++)
        axpy(h1, T->W1 + (size_t)i * H, z[i], H);
    memcpy(h2, T->b2, (size_t)H * sizeof *h2);
    for (int i = 0; i < H; i++) {
        h1[i] = h1[i] > 0 ? h1[i] : 0;
        if (h1[i] > 0)
            axpy(h2, T->W2 + (size_t)i * H, h1[i], H);
    }
    memcpy(p, T->b3, (size_t)O * sizeof *p);
    for (int i = 0; i < H; i++) {
        h2[i] = h2[i] > 0 ? h2[i] : 0;
        if (h2[i] > 0)
            axpy(p, T->W3 + (size_t)i * O, h2[i], O);
    }
    softmax_row(p, O);
}

void ps_mlp_predict(const ps_mlp *m, const double *x, double *prob)
{
    double z[4096], h1[4096], h2[4096];
    for (int i = 0; i < m->in; i++)
        z[i] = (x[i] - m->mu[i]) / m->sd[i];
    layers T = split(m, m->wt);
    forward(m, &T, z, h1, h2, prob);
}

static void relu(double *v, size_t n);
static void softmax_rows(double *p, size_t n, int O)
{
    for (size_t r = 0; r < n; r++, p += O)
        softmax_row(p, O);
}

int ps_mlp_predict_rows(const ps_mlp *m, const double *x, size_t n, double *prob, ps_error *err)
{
    enum { BR = 64 };
    int I = m->in, H = m->hidden, O = m->out;
    double *z = malloc((size_t)BR * I * sizeof *z), *h1 = malloc((size_t)BR * H * sizeof *h1);
    double *h2 = malloc((size_t)BR * H * sizeof *h2);
    if (!z || !h1 || !h2) {
        free(z), free(h1), free(h2);
        return ps_fail(err, PS_EFAIL, "out of memory predicting");
    }
    layers T = split(m, m->wt);
    ps_gemm gk = ps_gemm_pick();
    for (size_t r0 = 0; r0 < n; r0 += BR) {
        int nb = (int)(n - r0 < BR ? n - r0 : BR);
        for (int r = 0; r < nb; r++)
            for (int i = 0; i < I; i++)
                z[(size_t)r * I + i] = (x[(r0 + r) * I + i] - m->mu[i]) / m->sd[i];
        gk.mm(z, nb, I, T.W1, H, T.b1, h1);
        relu(h1, (size_t)nb * H);
        gk.mm(h1, nb, H, T.W2, H, T.b2, h2);
        relu(h2, (size_t)nb * H);
        gk.mm(h2, nb, H, T.W3, O, T.b3, prob + r0 * O);
        softmax_rows(prob + r0 * O, (size_t)nb, O);
    }
    free(z), free(h1), free(h2);
    return PS_OK;
}

static void relu(double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        v[i] = v[i] > 0 ? v[i] : 0;
}

/* g = 0 where the unit's activation is 0: the ReLU passes no gradient there */
static void relu_mask(double *restrict g, const double *restrict h, size_t n)
{
    for (size_t i = 0; i < n; i++)
        g[i] = h[i] > 0 ? g[i] : 0;
}

int ps_mlp_train(ps_mlp *m, const double *x, const uint32_t *y, const double *target, const double *weight, size_t n,
                 const ps_mlp_train_params *p, ps_error *err)
{
    int I = m->in, H = m->hidden, O = m->out;
    if (n == 0)
        return ps_fail(err, PS_EUSAGE, "no training rows");
    if ((y == NULL) == (target == NULL))
        return ps_fail(err, PS_EUSAGE, "give either hard labels or soft targets");
    if (p->batch < 1 || p->batch > 1 << 16)
        return ps_fail(err, PS_EUSAGE, "batch size %d out of range 1..65536", p->batch);
    for (int i = 0; i < I; i++) { /* standardisation from the data */
        double s = 0, s2 = 0;
        for (size_t r = 0; r < n; r++)
            s += x[r * I + i];
        double mu = s / (double)n;
        for (size_t r = 0; r < n; r++)
            s2 += (x[r * I + i] - mu) * (x[r * I + i] - mu);
        m->mu[i] = mu;
        m->sd[i] = sqrt(s2 / (double)n) > 1e-12 ? sqrt(s2 / (double)n) : 1.0;
    }
    size_t nw = m->nw, B = (size_t)p->batch;
    double *g = calloc(nw, sizeof *g), *mom = calloc(nw, sizeof *mom), *vel = calloc(nw, sizeof *vel);
    /* the batch's activations and gradients, row-major, one row per sample */
    double *z = malloc(B * I * sizeof *z), *h1 = malloc(B * H * sizeof *h1), *h2 = malloc(B * H * sizeof *h2);
    double *pr = malloc(B * O * sizeof *pr), *d2 = malloc(B * H * sizeof *d2), *d1 = malloc(B * H * sizeof *d1);
    size_t *ord = malloc(n * sizeof *ord);
    if (!g || !mom || !vel || !z || !h1 || !h2 || !pr || !d2 || !d1 || !ord) {
        free(g), free(mom), free(vel), free(z), free(h1), free(h2), free(pr), free(d2), free(d1), free(ord);
        return ps_fail(err, PS_EFAIL, "out of memory training a network");
    }
    layers L = split(m, m->w), G = split(m, g), T = split(m, m->wt);
    ps_gemm gk = ps_gemm_pick();
    uint64_t s = p->seed ^ 0xA5A5A5A5ull;
    for (size_t r = 0; r < n; r++)
        ord[r] = r;
    double b1t = 1, b2t = 1;
    for (int ep = 0; ep < p->epochs; ep++) {
        for (size_t r = n - 1; r > 0; r--) { /* Fisher-Yates with the seeded stream */
            size_t k = (size_t)(next(&s) % (r + 1)), t = ord[r];
            ord[r] = ord[k], ord[k] = t;
        }
        for (size_t b0 = 0; b0 < n; b0 += B) {
            int nb = (int)(b0 + B < n ? B : n - b0);
            double wsum = 0;
            for (int bi = 0; bi < nb; bi++) {
                size_t r = ord[b0 + bi];
                for (int i = 0; i < I; i++)
                    z[(size_t)bi * I + i] = (x[r * I + i] - m->mu[i]) / m->sd[i];
            }
            gk.mm(z, nb, I, T.W1, H, T.b1, h1);
            relu(h1, (size_t)nb * H);
            gk.mm(h1, nb, H, T.W2, H, T.b2, h2);
            relu(h2, (size_t)nb * H);
            gk.mm(h2, nb, H, T.W3, O, T.b3, pr);
            for (int bi = 0; bi < nb; bi++) {
                size_t r = ord[b0 + bi];
                double wr = weight ? weight[r] : 1.0, *q = pr + (size_t)bi * O, mx = -INFINITY, sum = 0;
                wsum += wr;
                for (int o = 0; o < O; o++)
                    mx = q[o] > mx ? q[o] : mx;
                for (int o = 0; o < O; o++)
                    sum += (q[o] = exp(q[o] - mx));
                for (int o = 0; o < O; o++) { /* softmax + cross-entropy: dL/dlogit = p - target */
                    double po = q[o] / sum;
                    q[o] = wr * (po - (target ? target[r * O + o] : (uint32_t)o == y[r] ? 1.0 : 0.0));
                }
            }
            /* pr now holds the logits' gradients; back through the layers */
            gk.mm(pr, nb, O, L.W3, H, NULL, d2);
            relu_mask(d2, h2, (size_t)nb * H);
            gk.mm(d2, nb, H, L.W2, H, NULL, d1);
            relu_mask(d1, h1, (size_t)nb * H);
            gk.mmt(pr, nb, O, h2, H, G.W3, G.b3);
            gk.mmt(d2, nb, H, h1, H, G.W2, G.b2);
            gk.mmt(d1, nb, H, z, I, G.W1, G.b1);
            b1t *= PS_ADAM_B1, b2t *= PS_ADAM_B2;
            gk.adam(m->w, g, mom, vel, nw, wsum > 0 ? wsum : 1, p->l2, p->lr, 1 - b1t, 1 - b2t);
            ps_mlp_sync(m);
        }
        if (p->cancel && p->cancel(p->cancel_ctx)) {
            free(g), free(mom), free(vel), free(z), free(h1), free(h2), free(pr), free(d2), free(d1), free(ord);
            return ps_fail(err, PS_EFAIL, "cancelled");
        }
    }
    free(g), free(mom), free(vel), free(z), free(h1), free(h2), free(pr), free(d2), free(d1), free(ord);
    return PS_OK;
}
