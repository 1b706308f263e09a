/* radix_sort.h — stable LSD radix sort of 64-bit keys carrying a 32-bit payload, used wherever the core
 * needs to group equal keys (edges by their vertex pair). Deterministic and O(n). */
#ifndef PS_RADIX_SORT_H
#define PS_RADIX_SORT_H

#include <stddef.h>
#include <stdint.h>

typedef struct ps_keyval {
    uint64_t key;
    uint32_t val;
} ps_keyval;

/* Sorts a[0..n) by key, using only the low `bits` bits of the key (the rest must be zero).
 * tmp must have room for n entries. */
void ps_radix_sort(ps_keyval *a, ps_keyval *tmp, size_t n, int bits);

#endif
