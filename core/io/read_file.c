/* read_file.c — whole-file reads with clear errors (directories, permissions, vanishing files). */
#include "read_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int ps_read_file(const char *path, char **buf, size_t *len, ps_error *err)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return ps_fail(err, PS_EINPUT, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return ps_fail(err, PS_EINPUT, "%s: not a regular file", path);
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
