/* sdf.c — rays are cast in local, centred float coordinates (Embree is single precision, and PSB-like
 * meshes far from the origin would otherwise lose bits). Work is split in fixed chunks of triangles and
 * every triangle's value depends only on its own rays, so any thread count gives the same output. */
#include "sdf.h"
#include "../parallel.h"
#include "../vec3.h"

#if defined(__has_include)
#if __has_include(<embree4/rtcore.h>)
#include <embree4/rtcore.h>
#else
#include <embree3/rtcore.h>
#endif
#else
#include <embree3/rtcore.h>
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ps_sdf_cone_dirs(double cone_deg, int n, double *dirs)
{
    double half = cone_deg * M_PI / 360.0, c0 = cos(half);
    double golden = M_PI * (3.0 - sqrt(5.0));
    for (int i = 0; i < n; i++) {
        double z = 1.0 - (i + 0.5) / n * (1.0 - c0); /* uniform in z = cos(theta): uniform solid angle */
        double r = sqrt(fmax(0.0, 1.0 - z * z)), phi = golden * i;
        dirs[3 * i] = r * cos(phi);
        dirs[3 * i + 1] = r * sin(phi);
        dirs[3 * i + 2] = z;
    }
}

static void sort_pairs(double *a, double *b, int n)
{
    for (int i = 1; i < n; i++) { /* n <= a few hundred: insertion sort */
        double x = a[i], y = b[i];
        int j = i - 1;
        for (; j >= 0 && a[j] > x; j--) {
            a[j + 1] = a[j];
            b[j + 1] = b[j];
        }
        a[j + 1] = x;
        b[j + 1] = y;
    }
}

static double median_sorted(const double *a, int n) { return n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]); }

double ps_sdf_combine(double *len, double *cosw, int n)
{
    if (n <= 0)
        return NAN;
    sort_pairs(len, cosw, n);
    double med = median_sorted(len, n);
    double dev[512];
    int m = n < 512 ? n : 512;
    for (int i = 0; i < m; i++)
        dev[i] = fabs(len[i] - med);
    for (int i = 1; i < m; i++) { /* sort deviations */
        double x = dev[i];
        int j = i - 1;
        for (; j >= 0 && dev[j] > x; j--)
            dev[j + 1] = dev[j];
        dev[j + 1] = x;
    }
    double mad = median_sorted(dev, m);
    double sw = 0, s = 0;
    for (int i = 0; i < n; i++) {
        if (fabs(len[i] - med) <= 1.5 * mad) {
            s += cosw[i] * len[i];
            sw += cosw[i];
        }
    }
    return sw > 0 ? s / sw : med;
}

typedef struct sdf_job {
    const ps_shape *s;
    RTCScene scene;
    const double *dirs;
    int nrays;
    double origin[3];
    double tnear;
    double *out, *aniso; /* the SDF (or NULL) and the rays' anisotropy (or NULL) per triangle */
} sdf_job;

double ps_sdf_anisotropy(const double *len, const double *dir, int n)
{
    /* q = length x cos(theta): the thickness a ray measures along the inward normal. Constant on a slab
     * (t / cos * cos) and on a sphere up to a polar factor; on a tube it runs from d along the axis to
     * d cos^2 across. Its second azimuthal moment, less the rays' own (their azimuths are not balanced once
     * some are dropped), weighted by sin^2 theta since near-axial rays carry no azimuth */
    double sq = 0, cq = 0, s1 = 0, c1 = 0, wq = 0, w1 = 0;
    for (int i = 0; i < n; i++) {
        double x = dir[3 * i], y = dir[3 * i + 1], z = dir[3 * i + 2], r2 = x * x + y * y;
        if (r2 <= 0)
            continue;
        double c2 = (x * x - y * y) / r2, s2 = 2 * x * y / r2, q = len[i] * z, w = r2;
        cq += w * q * c2, sq += w * q * s2, wq += w * q;
        c1 += w * c2, s1 += w * s2, w1 += w;
    }
    if (!(wq > 0) || !(w1 > 0))
        return NAN;
    double a = cq / wq - c1 / w1, b = sq / wq - s1 / w1;
    return sqrt(a * a + b * b);
}

static void frame(const double *n, double *u, double *w)
{
    /* Duff et al. 2017: a continuous orthonormal basis without branches on the hot path */
    double sign = copysign(1.0, n[2]);
    double a = -1.0 / (sign + n[2]), b = n[0] * n[1] * a;
    u[0] = 1.0 + sign * n[0] * n[0] * a, u[1] = sign * b, u[2] = -sign * n[0];
    w[0] = b, w[1] = sign + n[1] * n[1] * a, w[2] = -n[1];
}

static void sdf_range(void *ctx, size_t begin, size_t end, int worker)
{
    (void)worker;
    sdf_job *j = ctx;
    const ps_geometry *g = &j->s->geom;
    double len[512], cw[512], rd[3 * 512];
#if RTC_VERSION_MAJOR < 4
    struct RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
#endif
    for (size_t t = begin; t < end; t++) {
        if (g->area[t] == 0.0) {
            if (j->out)
                j->out[t] = NAN;
            if (j->aniso)
                j->aniso[t] = NAN;
            continue;
        }
        double axis[3] = {-g->normal[3 * t], -g->normal[3 * t + 1], -g->normal[3 * t + 2]}, u[3], w[3];
        frame(axis, u, w);
        int nv = 0;
        for (int r = 0; r < j->nrays; r++) {
            const double *d = j->dirs + 3 * r;
            double dir[3];
            for (int k = 0; k < 3; k++)
                dir[k] = d[0] * u[k] + d[1] * w[k] + d[2] * axis[k];
            struct RTCRayHit rh;
            memset(&rh, 0, sizeof rh);
            rh.ray.org_x = (float)(g->centroid[3 * t] - j->origin[0]);
            rh.ray.org_y = (float)(g->centroid[3 * t + 1] - j->origin[1]);
            rh.ray.org_z = (float)(g->centroid[3 * t + 2] - j->origin[2]);
            rh.ray.dir_x = (float)dir[0];
            rh.ray.dir_y = (float)dir[1];
            rh.ray.dir_z = (float)dir[2];
            rh.ray.tnear = (float)j->tnear;
            rh.ray.tfar = INFINITY;
            rh.ray.mask = 0xFFFFFFFFu;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
#if RTC_VERSION_MAJOR < 4
            rtcIntersect1(j->scene, &ictx, &rh);
#else
            rtcIntersect1(j->scene, &rh, NULL);
#endif
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
                continue;
            const double *hn = g->normal + 3 * (size_t)rh.hit.primID;
            /* from inside, the far wall is seen from its back: its outward normal runs with the ray */
            if (v3_dot(hn, dir) <= 0.0 || rh.hit.primID == t)
                continue;
            /* the distance to the hit triangle's plane in double, not Embree's float tfar: that one is
             * off by about 1e-7 of the ray origin's coordinates, and its last bits change with the
             * kernels Embree picks */
            const double *v0 = j->s->mesh.v + 3 * (size_t)j->s->mesh.tri[3 * (size_t)rh.hit.primID];
            double rel[3] = {v0[0] - g->centroid[3 * t], v0[1] - g->centroid[3 * t + 1], v0[2] - g->centroid[3 * t + 2]};
            len[nv] = v3_dot(hn, rel) / v3_dot(hn, dir);
            cw[nv] = d[2];
            if (j->aniso) /* the directions matter only to the anisotropy */
                memcpy(rd + 3 * nv, d, 3 * sizeof *d);
            nv++;
        }
        /* every valid ray: SDF's outlier cut (1.5 MAD) would drop a tube's long axial rays, the signal
         * (computed first: the SDF's combine reorders len) */
        if (j->aniso)
            j->aniso[t] = ps_sdf_anisotropy(len, rd, nv);
        if (j->out)
            j->out[t] = ps_sdf_combine(len, cw, nv);
    }
}

static void embree_error(void *user, enum RTCError code, const char *str)
{
    ps_error *err = user;
    if (err && err->code == PS_OK)
        ps_fail(err, PS_EFAIL, "Embree error %d: %s", (int)code, str ? str : "");
}

int ps_sdf_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err)
{
    return ps_sdf_pair_compute(s, p, raw, NULL, err);
}

int ps_sdf_aniso_compute(const ps_shape *s, const ps_feature_params *p, double *raw, ps_error *err)
{
    return ps_sdf_pair_compute(s, p, NULL, raw, err);
}

int ps_sdf_pair_compute(const ps_shape *s, const ps_feature_params *p, double *raw, double *aniso, ps_error *err)
{
    const ps_mesh *m = &s->mesh;
    int nrays = p->sdf_rays;
    if (nrays < 1 || nrays > 512)
        return ps_fail(err, PS_EUSAGE, "SDF ray count must be 1..512 (got %d)", nrays);
    if (!(p->sdf_cone_deg > 0 && p->sdf_cone_deg < 180))
        return ps_fail(err, PS_EUSAGE, "SDF cone angle must be in (0, 180) degrees (got %g)", p->sdf_cone_deg);
    char cfg[64];
    /* Embree's BVH and triangle layout change with the instruction set it picks: its AVX2 kernels gave
     * other features than its SSE2, SSE4.2 and AVX ones (which agree). Capped at SSE4.2, the machine's
     * instruction set does not change the features, for a few per cent of the ray casting's time. */
#if defined(__x86_64__) || defined(__i386__)
    snprintf(cfg, sizeof cfg, "threads=%d,max_isa=sse4.2", p->threads > 0 ? p->threads : 1);
#else
    snprintf(cfg, sizeof cfg, "threads=%d", p->threads > 0 ? p->threads : 1);
#endif
    RTCDevice dev = rtcNewDevice(cfg);
    if (!dev)
        return ps_fail(err, PS_EFAIL, "Embree: cannot create a device (error %d)", (int)rtcGetDeviceError(NULL));
    ps_error eerr;
    ps_error_clear(&eerr);
    rtcSetDeviceErrorFunction(dev, embree_error, &eerr);
    double lo[3], hi[3];
    ps_mesh_bbox(m, lo, hi);
    sdf_job j = {.s = s, .nrays = nrays, .out = raw, .aniso = aniso};
    for (int k = 0; k < 3; k++)
        j.origin[k] = 0.5 * (lo[k] + hi[k]);
    j.tnear = 1e-6 * ps_mesh_diag(m);
    RTCScene scene = rtcNewScene(dev);
    RTCGeometry geo = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *vb = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m->nv);
    unsigned *ib = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m->nt);
    double *dirs = malloc(3 * (size_t)nrays * sizeof *dirs);
    if (!vb || !ib || !dirs || eerr.code) {
        free(dirs);
        rtcReleaseGeometry(geo);
        rtcReleaseScene(scene);
        rtcReleaseDevice(dev);
        return eerr.code ? ps_fail(err, eerr.code, "%s", eerr.msg) : ps_fail(err, PS_EFAIL, "Embree: out of memory");
    }
    for (size_t i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++)
            vb[3 * i + k] = (float)(m->v[3 * i + k] - j.origin[k]);
    memcpy(ib, m->tri, 3 * m->nt * sizeof *ib);
    rtcCommitGeometry(geo);
    rtcAttachGeometry(scene, geo);
    rtcReleaseGeometry(geo);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    rtcCommitScene(scene);
    ps_sdf_cone_dirs(p->sdf_cone_deg, nrays, dirs);
    j.scene = scene;
    j.dirs = dirs;
    if (!eerr.code)
        ps_parallel_for(p->threads, m->nt, 256, sdf_range, &j);
    free(dirs);
    rtcReleaseScene(scene);
    rtcReleaseDevice(dev);
    if (eerr.code)
        return ps_fail(err, eerr.code, "%s", eerr.msg);
    return PS_OK;
}

void ps_sdf_normalize(const ps_shape *s, const ps_feature_params *p, double *vals)
{
    /* the range clipped to the middle of the area: a few faces (rays caught at once, SDF near 0, on PSB's
     * cups and hands) no longer set an end of the scale, and a table's narrow band of values keeps its
     * contrast (BENCHMARKS.md) */
    if (p->sdf_clip <= 0 || ps_normalize_quantile(s, vals, p->sdf_clip) != 0)
        ps_normalize_minmax(s, p, vals);
    for (size_t i = 0; i < s->mesh.nt; i++)
        vals[i] = log(4.0 * vals[i] + 1.0) / log(5.0);
}
