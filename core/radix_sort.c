/* radix_sort.c — 16-bit digits, as many passes as the key width needs. */
#include "radix_sort.h"

#include <string.h>

void ps_radix_sort(ps_keyval *a, ps_keyval *tmp, size_t n, int bits)
{
    static const int D = 16;
    size_t count[1 << 16];
    ps_keyval *src = a, *dst = tmp;
    for (int shift = 0; shift < bits; shift += D) {
        memset(count, 0, sizeof count);
        for (size_t i = 0; i < n; i++)
            count[(src[i].key >> shift) & 0xFFFF]++;
        size_t sum = 0;
        for (size_t d = 0; d < (1u << D); d++) {
            size_t c = count[d];
            count[d] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; i++)
            dst[count[(src[i].key >> shift) & 0xFFFF]++] = src[i];
        ps_keyval *t = src;
        src = dst;
        dst = t;
    }
    if (src != a)
        memcpy(a, src, n * sizeof *a);
}
