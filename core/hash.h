/* hash.h — FNV-1a 64, the checksum of the model file and the content key of cached features.
 * Not cryptographic: it detects corruption and change, never tampering. */
#ifndef PS_HASH_H
#define PS_HASH_H

#include <stddef.h>
#include <stdint.h>

#define PS_FNV1A_INIT 0xcbf29ce484222325ull

/* Continues hash h over n bytes (start with PS_FNV1A_INIT). */
static inline uint64_t ps_fnv1a64(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

#endif
