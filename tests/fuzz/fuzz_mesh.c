/* fuzz_mesh.c — libFuzzer target for every mesh reader: the first byte picks the format, the rest is the
 * file. Loads through the default reader (and OpenMesh for OFF), then prepares the shape (topology,
 * orientation, geometry) so those run on whatever the readers accept. Any crash, leak or UB is a bug. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "../../core/shape.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *ext[] = {"off", "obj", "ply", "stl"};
    if (size < 1)
        return 0;
    char path[96];
    snprintf(path, sizeof path, "/dev/shm/peakseg-fuzz-%ld.%s", (long)getpid(), ext[data[0] & 3]);
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    for (int r = 0; r < ((data[0] & 3) == 0 ? 2 : 1); r++) {
        ps_shape s;
        ps_error e;
        ps_error_clear(&e);
        if (ps_shape_load(path, r ? PS_READER_OPENMESH : PS_READER_AUTO, &s, &e) == PS_OK)
            ps_shape_free(&s);
    }
    unlink(path);
    return 0;
}
