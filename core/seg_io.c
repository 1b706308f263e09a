/* seg_io.c — strict label files: a stray word or a missing line is an error naming the line. */
#include "seg_io.h"
#include "atomic_file.h"
#include "io/read_file.h"
#include "io/text_scan.h"

#include <stdlib.h>

int ps_seg_write(const char *path, const uint32_t *labels, size_t n, ps_error *err)
{
    ps_afile a;
    int rc = ps_afile_open(&a, path, err);
    if (rc)
        return rc;
    for (size_t i = 0; i < n; i++)
        fprintf(a.f, "%u\n", labels[i]);
    return ps_afile_commit(&a, err);
}

int ps_seg_read(const char *path, size_t expect, uint32_t **labels, size_t *nout, ps_error *err)
{
    char *buf;
    size_t len;
    *labels = NULL;
    *nout = 0;
    int rc = ps_read_file(path, &buf, &len, err);
    if (rc)
        return rc;
    size_t cap = expect ? expect : 1024, n = 0;
    uint32_t *l = malloc((cap + 1) * sizeof *l);
    if (!l) {
        free(buf);
        return ps_fail(err, PS_EFAIL, "out of memory");
    }
    ps_scan s;
    ps_scan_init(&s, buf, len, 0);
    ps_scan_skip_bom(&s);
    while (ps_scan_skip_space(&s)) {
        int64_t v;
        size_t line = s.line;
        if (!ps_scan_int(&s, &v) || v < 0 || v > INT32_MAX || ps_scan_skip_blank(&s)) {
            free(buf), free(l);
            return ps_fail(err, PS_EINPUT, "%s:%zu: expected one non-negative integer", path, line);
        }
        if (n == cap) {
            if (expect) {
                free(buf), free(l);
                return ps_fail(err, PS_EINPUT, "%s:%zu: more labels than the mesh's %zu faces", path, line, expect);
            }
            cap *= 2;
            uint32_t *nl = realloc(l, (cap + 1) * sizeof *nl);
            if (!nl) {
                free(buf), free(l);
                return ps_fail(err, PS_EFAIL, "out of memory");
            }
            l = nl;
        }
        l[n++] = (uint32_t)v;
    }
    free(buf);
    if (expect && n != expect) {
        free(l);
        return ps_fail(err, PS_EINPUT, "%s:%zu: %zu labels for a mesh of %zu faces", path, s.line, n, expect);
    }
    if (n == 0) {
        free(l);
        return ps_fail(err, PS_EINPUT, "%s: no labels", path);
    }
    *labels = l;
    *nout = n;
    return PS_OK;
}
