/* fuzz_model.c — libFuzzer target for the model reader and what a model it accepts drives. The input is a
 * model's payload: the target frames it with the magic, this version and a valid checksum, so mutations
 * reach the fields behind the checksum (which only catches accidents). A model that reads is then used to
 * segment a small generated box, with its own parameters. Any crash, leak or UB is a bug. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../shapes.h"

#include "../../core/hash.h"
#include "../../core/io/mesh_write.h"
#include "../../core/model_io.h"
#include "../../core/segmenter.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char mesh[96];
    if (!mesh[0]) { /* a 2 x 1 x 1 box, 4 grid cells a unit: 320 triangles */
        snprintf(mesh, sizeof mesh, "/dev/shm/peakseg-fuzz-box-%ld.off", (long)getpid());
        ps_mesh box;
        ps_error e;
        shape_box_grid(&box, 2, 1, 1, 4);
        ps_mesh_write(&box, mesh, &e);
        ps_mesh_free(&box);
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
