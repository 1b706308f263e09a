/* test_psb.c — on the real benchmark when ../shared/data/psb is present (skipped otherwise): every PSB
 * mesh of a category loads through both OFF readers with the same result, is closed and manifold as the
 * benchmark promises, and every human segmentation has one line per face. */
#include "testlib.h"

#include <string.h>
#include <sys/stat.h>

#include "../core/seg_io.h"
#include "../core/shape.h"

int main(void)
{
    const char *shared = getenv("SHARED");
    char arch[1024], dir[256], cmd[2048];
    snprintf(arch, sizeof arch, "%s/data/psb/Ant.tar.xz", shared ? shared : "../shared");
    struct stat st;
    if (stat(arch, &st) != 0) {
        printf("SKIP: %s not found (the PSB data lives in ../shared/data/psb)\n", arch);
        return 77;
    }
    snprintf(dir, sizeof dir, "/tmp/peakseg-psb.XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    snprintf(cmd, sizeof cmd, "tar -xJf '%s' -C '%s'", arch, dir);
    if (system(cmd) != 0) {
        printf("cannot extract %s\n", arch);
        return 1;
    }
    int meshes = 0, segs = 0;
    for (int id = 81; id <= 100; id++) {
        char path[512];
        snprintf(path, sizeof path, "%s/data/off/%d.off", dir, id);
        ps_mesh a, b;
        ps_error e;
        ps_error_clear(&e);
        int rc = ps_mesh_load(path, PS_READER_NATIVE, NULL, &a, &e);
        CHECK_OK(rc, &e);
        if (rc)
            continue;
        CHECK_OK(ps_mesh_load(path, PS_READER_OPENMESH, NULL, &b, &e), &e);
        CHECK(a.nt == b.nt && a.nv == b.nv);
        if (a.nt == b.nt && a.nv == b.nv) {
            CHECK(memcmp(a.tri, b.tri, 3 * a.nt * sizeof *a.tri) == 0);
            double worst = 0;
            for (size_t i = 0; i < 3 * a.nv; i++)
                worst = fmax(worst, fabs(a.v[i] - b.v[i]) / (1 + fabs(a.v[i])));
            CHECK(worst < 1e-6); /* OpenMesh reads single precision */
        }
        ps_mesh_free(&b);
        size_t nf = a.nf;
        ps_shape s;
        CHECK_OK(ps_shape_from_mesh(&a, &s, &e), &e);
        CHECK(s.topo.n_boundary_edges == 0 && s.topo.n_nonmanifold_edges == 0 && s.topo.ncomp == 1);
        ps_shape_free(&s);
        meshes++;
        for (int k = 0; k < 40; k++) {
            snprintf(path, sizeof path, "%s/data/seg/Benchmark/%d/%d_%d.seg", dir, id, id, k);
            if (stat(path, &st) != 0)
                continue;
            uint32_t *l;
            size_t n;
            CHECK_OK(ps_seg_read(path, nf, &l, &n, &e), &e);
            free(l);
            segs++;
        }
    }
    printf("%d Ant meshes, %d human segmentations checked\n", meshes, segs);
    CHECK(meshes == 20 && segs >= 100);
    if (tl_remove_tree(dir) != 0)
        return 1;
    TEST_END();
}
