/* fuzz_model.c — libFuzzer target for the model reader and what a model it accepts drives. The input is a
 * model's payload: the target frames it with the magic, this version and a valid checksum, so mutations
 * reach the fields behind the checksum (which only catches accidents). A model that reads is then used to
 * segment a small generated box, with its own parameters. Any crash, leak or UB is a bug. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../core/hash.h"
#include "../../core/model_io.h"
#include "../../core/segmenter.h"

/* A 2 x 1 x 1 box, 4 grid cells a unit: 320 triangles */
static void write_box(const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return;
    enum { N = 4 };
    const double L[3] = {2, 1, 1};
    double v[2000][3];
    int nv = 0, tri[1000][3], nt = 0;
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++) {
            int u = (axis + 1) % 3, w = (axis + 2) % 3, nu = (int)(L[u] * N), nw = (int)(L[w] * N), base = nv;
            for (int i = 0; i <= nu; i++)
                for (int j = 0; j <= nw; j++) {
                    v[nv][axis] = side ? L[axis] : 0, v[nv][u] = L[u] * i / nu, v[nv][w] = L[w] * j / nw;
                    nv++;
                }
            for (int i = 0; i < nu; i++)
                for (int j = 0; j < nw; j++) {
                    int a = base + i * (nw + 1) + j, c = a + nw + 1, d = c + 1, e = a + 1;
                    int t1[3] = {a, side ? c : d, side ? d : c}, t2[3] = {a, side ? d : e, side ? e : d};
                    memcpy(tri[nt++], t1, sizeof t1), memcpy(tri[nt++], t2, sizeof t2);
                }
        }
    /* the sides' shared border vertices are duplicates: merge them by position so the box is closed */
    int *id = malloc((size_t)nv * sizeof *id), nu = 0;
    for (int i = 0; i < nv; i++) {
        id[i] = -1;
        for (int k = 0; k < i && id[i] < 0; k++)
            if (!memcmp(v[k], v[i], sizeof v[i]))
                id[i] = id[k];
        if (id[i] < 0)
            id[i] = nu++;
    }
    fprintf(f, "OFF\n%d %d 0\n", nu, nt);
    for (int i = 0, next = 0; i < nv; i++)
        if (id[i] == next)
            fprintf(f, "%.17g %.17g %.17g\n", v[i][0], v[i][1], v[i][2]), next++;
    for (int t = 0; t < nt; t++)
        fprintf(f, "3 %d %d %d\n", id[tri[t][0]], id[tri[t][1]], id[tri[t][2]]);
    free(id);
    fclose(f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char mesh[96];
    if (!mesh[0]) {
        snprintf(mesh, sizeof mesh, "/dev/shm/peakseg-fuzz-box-%ld.off", (long)getpid());
        write_box(mesh);
    }
    char path[96];
    snprintf(path, sizeof path, "/dev/shm/peakseg-fuzz-%ld.psm", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    uint32_t ver = PS_MODEL_VERSION;
    uint64_t len = size, sum = ps_fnv1a64(PS_FNV1A_INIT, data, size);
    fwrite("PEAKSEGM", 1, 8, f), fwrite(&ver, 4, 1, f), fwrite(&len, 8, 1, f);
    fwrite(data, 1, size, f), fwrite(&sum, 8, 1, f);
    fclose(f);
    ps_model m;
    ps_error e;
    ps_error_clear(&e);
    if (ps_model_read(path, &m, &e) == PS_OK) {
        m.params.threads = 1;
        ps_prepared sh;
        if (ps_prepare(mesh, &m.params, &sh, &e) == PS_OK) {
            size_t nf = sh.shape.mesh.nf;
            uint32_t *fl = malloc(2 * nf * sizeof *fl);
            if (fl)
                ps_segment(&m, &sh, NULL, NULL, fl, fl + nf, &e);
            free(fl);
            ps_prepared_free(&sh);
        }
        ps_model_free(&m);
    }
    unlink(path);
    return 0;
}
