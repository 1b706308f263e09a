/* mesh_load.c — the reader dispatch: pick the format, pre-validate, parse, compare what was read with what
 * the file declared, then build the mesh. OpenMesh silently drops faces or returns fewer than declared on
 * bad files, so its results are only accepted when the counts agree with peakseg's own pre-scan. */
#include "mesh_load.h"
#include "off_native.h"
#include "openmesh_shim.h"
#include "prescan.h"
#include "read_file.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <strings.h>

ps_format ps_format_from_path(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return PS_FMT_UNKNOWN;
    if (strcasecmp(dot, ".off") == 0)
        return PS_FMT_OFF;
    if (strcasecmp(dot, ".obj") == 0)
        return PS_FMT_OBJ;
    if (strcasecmp(dot, ".ply") == 0)
        return PS_FMT_PLY;
    if (strcasecmp(dot, ".stl") == 0)
        return PS_FMT_STL;
    return PS_FMT_UNKNOWN;
}

const char *ps_format_name(ps_format f)
{
    static const char *names[] = {"unknown", "OFF", "OBJ", "PLY", "STL"};
    return names[f];
}

/* The layout OpenMesh reads the same way peakseg does: "[ST][C][N][4]OFF" alone on line 1, the three counts
 * alone on line 2 (OpenMesh takes a missing edge count from the next line and reads every vertex shifted:
 * found by the fuzzer, a face of 66 million corners and 24 GB), no comments. */
static int off_canonical(const char *buf, size_t len)
{
    size_t i = 0;
    while (i < len && strchr("STCN4n", buf[i]) && buf[i])
        i++;
    if (i + 3 > len || memcmp(buf + i, "OFF", 3) != 0)
        return 0;
    i += 3;
    if (i < len && buf[i] == '\r')
        i++;
    if (i >= len || buf[i] != '\n')
        return 0;
    i++;
    for (int k = 0; k < 3; k++) {
        while (i < len && (buf[i] == ' ' || buf[i] == '\t'))
            i++;
        size_t d = i;
        while (i < len && buf[i] >= '0' && buf[i] <= '9')
            i++;
        if (i == d)
            return 0;
    }
    while (i < len && (buf[i] == ' ' || buf[i] == '\t' || buf[i] == '\r'))
        i++;
    if (i >= len || buf[i] != '\n')
        return 0;
    return memchr(buf, '#', len) == NULL;
}

static int parse_off(const char *buf, size_t len, const char *path, ps_polysoup *soup, ps_error *err)
{
    int binary = 0;
    int rc = ps_off_parse(buf, len, path, soup, &binary, err);
    if (rc == PS_OK && binary)
        return ps_fail(err, PS_EINPUT, "%s:1: binary OFF is not supported; convert it to ASCII OFF, PLY or STL", path);
    return rc;
}

typedef int (*prescan_fn)(const char *, size_t, const char *, ps_declared *, ps_error *);
static const prescan_fn prescan[] = {[PS_FMT_OBJ] = ps_prescan_obj, [PS_FMT_PLY] = ps_prescan_ply, [PS_FMT_STL] = ps_prescan_stl};

static int load_openmesh(const char *path, const ps_declared *d, ps_format fmt, ps_polysoup *soup, ps_error *err)
{
    memset(soup, 0, sizeof *soup);
    char msg[256] = "";
    if (ps_openmesh_read(path, &soup->nv, &soup->v, &soup->nf, &soup->fstart, &soup->fidx, msg, sizeof msg) != 0)
        return ps_fail(err, PS_EINPUT, "%s: %s", path, msg);
    /* STL vertices are merged by OpenMesh, so only faces can be compared there. */
    int nv_ok = fmt == PS_FMT_STL ? soup->nv <= d->nv : soup->nv == d->nv;
    if (soup->nf != d->nf || !nv_ok) {
        int rc = ps_fail(err, PS_EINPUT, "%s: the file declares %zu vertices and %zu faces but OpenMesh read %zu and %zu "
                                         "(malformed or unsupported content)",
                         path, d->nv, d->nf, soup->nv, soup->nf);
        ps_polysoup_free(soup);
        return rc;
    }
    if (d->corners && soup->fstart[soup->nf] != d->corners) {
        int rc = ps_fail(err, PS_EINPUT, "%s: the file's faces hold %zu corners but OpenMesh read %zu", path, d->corners,
                         soup->fstart[soup->nf]);
        ps_polysoup_free(soup);
        return rc;
    }
    return PS_OK;
}

int ps_mesh_load(const char *path, ps_reader reader, ps_reader *used, ps_mesh *out, ps_error *err)
{
    memset(out, 0, sizeof *out);
    ps_format fmt = ps_format_from_path(path);
    char *buf = NULL;
    size_t len;
    int rc;
    /* A path without a known extension (/dev/stdin, <(zcat m.off.gz)) is read if its content is OFF, which
     * peakseg parses itself. The other formats go by extension only: OpenMesh opens the path again, by
     * extension, and a pipe cannot be read twice. */
    if (fmt == PS_FMT_UNKNOWN) {
        if (reader == PS_READER_OPENMESH)
            return ps_fail(err, PS_EINPUT, "%s: unknown mesh extension (expected .off, .obj, .ply or .stl)", path);
        if ((rc = ps_read_file(path, &buf, &len, err)))
            return rc;
        if (!ps_off_sniff(buf, len)) {
            free(buf);
            return ps_fail(err, PS_EINPUT, "%s: unknown mesh extension (expected .off, .obj, .ply or .stl), and the "
                                           "content is not OFF, the one format read without one", path);
        }
        fmt = PS_FMT_OFF;
    }
    if (reader == PS_READER_NATIVE && fmt != PS_FMT_OFF)
        return ps_fail(err, PS_EUSAGE, "%s: the native reader reads OFF only", path);
    if (reader == PS_READER_AUTO)
        reader = fmt == PS_FMT_OFF ? PS_READER_NATIVE : PS_READER_OPENMESH;
    if (used)
        *used = reader;
    struct stat st;
    if (reader == PS_READER_OPENMESH && stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
        return ps_fail(err, PS_EINPUT, "%s: not a regular file: OpenMesh opens the file again after our checks, and a "
                                       "pipe can be read only once (an OFF, read natively, can come from a pipe)", path);
    if (!buf && (rc = ps_read_file(path, &buf, &len, err)))
        return rc;
    ps_polysoup soup;
    ps_declared d = {0};
    switch (fmt) {
    case PS_FMT_OFF:
        rc = parse_off(buf, len, path, &soup, err);
        if (rc == PS_OK && reader == PS_READER_OPENMESH && !off_canonical(buf, len)) {
            ps_polysoup_free(&soup);
            rc = ps_fail(err, PS_EINPUT, "%s: OpenMesh's OFF reader needs the keyword alone on the first line, the three "
                                         "counts alone on the second and no '#' comments (it misreads other layouts); "
                                         "use the native reader", path);
        }
        if (rc == PS_OK && reader == PS_READER_OPENMESH) {
            /* validate completely (ranges, finiteness) with line numbers before OpenMesh sees it */
            ps_mesh check;
            rc = ps_mesh_from_polysoup(&soup, path, &check, err);
            ps_mesh_free(&check);
            for (size_t i = 0; rc == PS_OK && i < 3 * soup.nv; i++)
                if (fabs(soup.v[i]) > FLT_MAX) /* OpenMesh reads floats and hangs on an overflow */
                    rc = ps_fail(err, PS_EINPUT, "%s:%zu: coordinate %g exceeds single precision; use the native reader",
                                 path, soup.vline[i / 3], soup.v[i]);
            if (rc) {
                ps_polysoup_free(&soup);
                break;
            }
            d.nv = soup.nv;
            d.nf = soup.nf;
            d.corners = soup.fstart[soup.nf];
            ps_polysoup_free(&soup);
            rc = load_openmesh(path, &d, fmt, &soup, err);
        }
        break;
    case PS_FMT_OBJ:
    case PS_FMT_PLY:
    case PS_FMT_STL:
        rc = prescan[fmt](buf, len, path, &d, err);
        if (rc == PS_OK)
            rc = load_openmesh(path, &d, fmt, &soup, err);
        break;
    default:
        rc = PS_EINPUT;
    }
    free(buf);
    if (rc)
        return rc;
    rc = ps_mesh_from_polysoup(&soup, path, out, err);
    ps_polysoup_free(&soup);
    return rc;
}
