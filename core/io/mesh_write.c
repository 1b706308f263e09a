/* mesh_write.c — one writer per format; STL is binary (float), so it round-trips to float precision only. */
#include "mesh_write.h"
#include "../atomic_file.h"

#include <stdint.h>
#include <string.h>

static void put_off(FILE *f, const ps_mesh *m)
{
    fprintf(f, "OFF\n%zu %zu 0\n", m->nv, m->nt);
    for (size_t i = 0; i < m->nv; i++)
        fprintf(f, "%.17g %.17g %.17g\n", m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]);
    for (size_t t = 0; t < m->nt; t++)
        fprintf(f, "3 %u %u %u\n", m->tri[3 * t], m->tri[3 * t + 1], m->tri[3 * t + 2]);
}

static void put_obj(FILE *f, const ps_mesh *m)
{
    fprintf(f, "# written by peakseg\n");
    for (size_t i = 0; i < m->nv; i++)
        fprintf(f, "v %.17g %.17g %.17g\n", m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]);
    for (size_t t = 0; t < m->nt; t++)
        fprintf(f, "f %u %u %u\n", m->tri[3 * t] + 1, m->tri[3 * t + 1] + 1, m->tri[3 * t + 2] + 1);
}

static void put_ply(FILE *f, const ps_mesh *m)
{
    fprintf(f, "ply\nformat ascii 1.0\ncomment written by peakseg\nelement vertex %zu\nproperty double x\n"
               "property double y\nproperty double z\nelement face %zu\nproperty list uchar int vertex_indices\n"
               "end_header\n",
            m->nv, m->nt);
    for (size_t i = 0; i < m->nv; i++)
        fprintf(f, "%.17g %.17g %.17g\n", m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]);
    for (size_t t = 0; t < m->nt; t++)
        fprintf(f, "3 %u %u %u\n", m->tri[3 * t], m->tri[3 * t + 1], m->tri[3 * t + 2]);
}

static void put_u32(FILE *f, uint32_t x)
{
    unsigned char b[4] = {(unsigned char)x, (unsigned char)(x >> 8), (unsigned char)(x >> 16), (unsigned char)(x >> 24)};
    fwrite(b, 1, 4, f);
}

static void put_f32(FILE *f, double x)
{
    float y = (float)x;
    uint32_t u;
    memcpy(&u, &y, 4);
    put_u32(f, u);
}

static void put_stl(FILE *f, const ps_mesh *m)
{
    char header[80];
    memset(header, ' ', sizeof header);
    memcpy(header, "peakseg binary STL", 18);
    fwrite(header, 1, 80, f);
    put_u32(f, (uint32_t)m->nt);
    for (size_t t = 0; t < m->nt; t++) {
        for (int k = 0; k < 3; k++)
            put_f32(f, 0.0); /* readers recompute normals */
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < 3; k++)
                put_f32(f, m->v[3 * (size_t)m->tri[3 * t + c] + k]);
        fputc(0, f);
        fputc(0, f);
    }
}

int ps_mesh_write(const ps_mesh *m, const char *path, ps_error *err)
{
    ps_format fmt = ps_format_from_path(path);
    if (fmt == PS_FMT_UNKNOWN)
        return ps_fail(err, PS_EUSAGE, "%s: unknown mesh extension (expected .off, .obj, .ply or .stl)", path);
    ps_afile a;
    int rc = ps_afile_open(&a, path, err);
    if (rc)
        return rc;
    switch (fmt) {
    case PS_FMT_OFF: put_off(a.f, m); break;
    case PS_FMT_OBJ: put_obj(a.f, m); break;
    case PS_FMT_PLY: put_ply(a.f, m); break;
    default: put_stl(a.f, m); break;
    }
    return ps_afile_commit(&a, err);
}
