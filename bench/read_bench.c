/* read_bench.c — time to load one mesh file with each OFF reader (best of N runs), to decide which reader
 * is the default. usage: read_bench MESH.off [RUNS] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "../core/io/mesh_load.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: read_bench MESH.off [RUNS]\n");
        return 2;
    }
    int runs = argc > 2 ? atoi(argv[2]) : 10;
    const char *names[] = {"native", "openmesh"};
    ps_reader readers[] = {PS_READER_NATIVE, PS_READER_OPENMESH};
    for (int r = 0; r < 2; r++) {
        double best = 1e9;
        size_t nt = 0;
        for (int i = 0; i < runs; i++) {
            ps_mesh m;
            ps_error e;
            ps_error_clear(&e);
            double t0 = now();
            if (ps_mesh_load(argv[1], readers[r], NULL, &m, &e)) {
                fprintf(stderr, "%s\n", e.msg);
                return 3;
            }
            double t = now() - t0;
            best = t < best ? t : best;
            nt = m.nt;
            ps_mesh_free(&m);
        }
        printf("%-9s %8.2f ms  (%zu triangles, best of %d)\n", names[r], 1e3 * best, nt, runs);
    }
    return 0;
}
