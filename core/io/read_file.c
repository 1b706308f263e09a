/* read_file.c — whole-file reads with clear errors (directories, permissions, vanishing files); pipes and
 * devices are read to their end. */
#include "read_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A pipe, FIFO or character device (`eval <(zcat p.seg.gz) …`): read to its end in doubling chunks, up
 * to a cap, since nothing says how long it is. */
#define STREAM_CAP ((size_t)1 << 30)

static int read_stream(FILE *f, const char *path, char **buf, size_t *len, ps_error *err)
{
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap + 1);
    while (b) {
        n += fread(b + n, 1, cap - n, f);
        if (n < cap || ferror(f))
            break;
        if (cap >= STREAM_CAP) {
            free(b);
            return ps_fail(err, PS_EINPUT, "%s: more than the %zu MiB a stream may hold", path, STREAM_CAP >> 20);
        }
        char *nb = realloc(b, 2 * cap + 1);
        if (!nb)
            break;
        b = nb, cap *= 2;
    }
    if (!b || !feof(f)) {
        int bad = b && ferror(f);
        free(b);
        return bad ? ps_fail(err, PS_EINPUT, "%s: read error after %zu bytes", path, n)
                   : ps_fail(err, PS_EFAIL, "%s: out of memory after %zu bytes", path, n);
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return PS_OK;
}

int ps_read_file(const char *path, char **buf, size_t *len, ps_error *err)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return ps_fail(err, PS_EINPUT, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || S_ISDIR(st.st_mode)) {
        fclose(f);
        return ps_fail(err, PS_EINPUT, "%s: is a directory, not a file", path);
    }
    if (!S_ISREG(st.st_mode)) {
        int rc = read_stream(f, path, buf, len, err);
        fclose(f);
        return rc;
    }
    size_t n = (size_t)st.st_size;
    char *b = malloc(n + 1);
    if (!b) {
        fclose(f);
        return ps_fail(err, PS_EFAIL, "%s: out of memory reading %zu bytes", path, n);
    }
    size_t got = fread(b, 1, n, f);
    int bad = ferror(f);
    fclose(f);
    if (bad || got != n) {
        free(b);
        return ps_fail(err, PS_EINPUT, "%s: read error after %zu of %zu bytes", path, got, n);
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return PS_OK;
}
