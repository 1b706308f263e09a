/* ensemble.c — networks move by value: a ps_mlp owns its arrays, so the move is a struct copy and the
 * source's slot cleared, nothing reallocated. */
#include "ensemble.h"

#include <string.h>

int ps_model_adopt(ps_model *m, ps_model *from, ps_error *err)
{
    int have = m->params.nets, add = from->params.nets;
    if (from->k != m->k)
        return ps_fail(err, PS_EUSAGE, "cannot adopt networks of %u labels into a model of %u", from->k, m->k);
    if (add < 1 || have < 1 || have + add > PS_MAX_NETS)
        return ps_fail(err, PS_EUSAGE, "an ensemble of %d and %d networks (at most %d)", have, add, PS_MAX_NETS);
    for (int i = 0; i < add; i++) {
        const ps_mlp *a = &from->mlp[i], *b = &m->mlp[0];
        if (a->in != b->in || a->hidden != b->hidden || a->out != b->out || !a->w)
            return ps_fail(err, PS_EUSAGE, "network %d has %d inputs, %d hidden and %d outputs, the model's %d, %d, %d", i,
                           a->in, a->hidden, a->out, b->in, b->hidden, b->out);
    }
    for (int i = 0; i < add; i++) {
        m->mlp[have + i] = from->mlp[i];
        memset(&from->mlp[i], 0, sizeof from->mlp[i]);
    }
    m->params.nets = have + add;
    from->params.nets = 0;
    return PS_OK;
}
