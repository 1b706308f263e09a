/* fuzz_keys.c — libFuzzer target for the workstation's keystroke scripts (--keys): any input parses
 * completely or is refused with a message; every key of a script that parses has a name (--record's) that
 * parses back to that same key, alone. Any crash, leak, UB or failed round trip is a bug. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../tui/label/keys.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    lb_keys k;
    char msg[200];
    if (lb_keys_parse((const char *)data, size, &k, msg, sizeof msg) != 0) {
        if (!msg[0])
            abort(); /* refused without saying why */
        return 0;
    }
    for (size_t i = 0; i < k.n; i++) {
        char name[64];
        lb_key_name(k.k[i], name, sizeof name);
        lb_keys one;
        if (lb_keys_parse(name, strlen(name), &one, msg, sizeof msg) != 0 || one.n != 1 ||
            one.k[0].code != k.k[i].code ||
            (k.k[i].code == LB_K_RESIZE && (one.k[0].w != k.k[i].w || one.k[0].h != k.k[i].h)))
            abort();
        lb_keys_free(&one);
    }
    lb_keys_free(&k);
    return 0;
}
