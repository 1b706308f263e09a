/* fuzz_session.c — libFuzzer target for a labelling session as `peakseg label --session` reopens it. The
 * input is session.txt, a NUL byte, then one labelling (blobs/1.lab) without its checksum, which the target
 * appends so mutations reach the fields behind it. A session that opens is saved again (to a fixed point)
 * and closed. Any crash, leak or UB is a bug. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../core/hash.h"
#include "../../tui/label/session.h"

static void put(const char *path, const uint8_t *p, size_t n, int checksum)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return;
    fwrite(p, 1, n, f);
    if (checksum) {
        uint64_t h = ps_fnv1a64(PS_FNV1A_INIT, p, n);
        fwrite(&h, 8, 1, f);
    }
    fclose(f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char dir[96], path[160];
    snprintf(dir, sizeof dir, "/dev/shm/peakseg-fuzz-session-%ld", (long)getpid());
    const uint8_t *nul = memchr(data, 0, size);
    size_t tlen = nul ? (size_t)(nul - data) : size;
    lb_session s;
    lb_doc d;
    int resumed;
    ps_error e;
    ps_error_clear(&e);
    /* a first open makes the folders (and, given no session, fails asking for meshes) */
    if (lb_session_open(&s, &d, dir, NULL, 0, NULL, &resumed, &e) == PS_OK)
        lb_doc_free(&d), lb_session_close(&s);
    snprintf(path, sizeof path, "%s/session.txt", dir);
    put(path, data, tlen, 0);
    snprintf(path, sizeof path, "%s/blobs/1.lab", dir);
    if (nul)
        put(path, nul + 1, size - tlen - 1, 1);
    else
        unlink(path);
    if (lb_session_open(&s, &d, dir, NULL, 0, NULL, &resumed, &e) == PS_OK) {
        lb_session_save(&s, &d, &e);
        lb_doc_free(&d);
        lb_session_close(&s);
    }
    snprintf(path, sizeof path, "%s/session.txt", dir);
    unlink(path);
    return 0;
}
