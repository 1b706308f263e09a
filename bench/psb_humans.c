/* psb_humans.c — how well the PSB's own human segmentations agree: for every mesh, the most typical human
 * segmentation (lowest mean 1 - RI to the others) and <id>_0.seg, each scored as a prediction against all
 * of the mesh's human segmentations; means per category and over categories. Checks peakseg's Rand index
 * against the reference figures (0.064 and 0.081 on the 13 shared categories). usage: psb_humans ROOT */
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "../core/metrics.h"
#include "../core/seg_io.h"

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: psb_humans ROOT\n");
        return 2;
    }
    static const struct { const char *name; int first; } cats[] = {
        {"Human", 1}, {"Cup", 21}, {"Glasses", 41}, {"Airplane", 61}, {"Ant", 81}, {"Chair", 101}, {"Octopus", 121},
        {"Table", 141}, {"Teddy", 161}, {"Hand", 181}, {"Plier", 201}, {"Fish", 221}, {"Bird", 241},
        {"Armadillo", 281}, {"Bust", 301}, {"Mech", 321}, {"Bearing", 341}, {"Vase", 361}, {"Fourleg", 381}};
    double all_typ = 0, all_first = 0;
    int ncat = 0;
    for (size_t c = 0; c < sizeof cats / sizeof cats[0]; c++) {
        double typ = 0, first = 0;
        int nm = 0;
        for (int id = cats[c].first; id < cats[c].first + 20; id++) {
            uint32_t *seg[64];
            size_t n = 0, nf = 0;
            int k = 0;
            for (int j = 0; j < 64; j++) {
                char p[1024];
                snprintf(p, sizeof p, "%s/data/seg/Benchmark/%d/%d_%d.seg", argv[1], id, id, j);
                struct stat st;
                if (stat(p, &st) != 0)
                    continue;
                ps_error e;
                if (ps_seg_read(p, nf, &seg[k], &n, &e)) {
                    fprintf(stderr, "%s\n", e.msg);
                    return 3;
                }
                nf = n;
                k++;
            }
            if (k < 2)
                continue;
            double best = 1e9, mean0 = 0;
            for (int i = 0; i < k; i++) {
                double m = 0; /* mean over all k, itself included (it scores 0 against itself) */
                for (int j = 0; j < k; j++)
                    m += i == j ? 0 : ps_rand_index(nf, seg[i], seg[j]);
                m /= k;
                if (m < best)
                    best = m;
                if (i == 0)
                    mean0 = m;
            }
            typ += best, first += mean0, nm++;
            for (int i = 0; i < k; i++)
                free(seg[i]);
        }
        if (!nm)
            continue;
        printf("%-10s %2d meshes  typical %.4f  _0 %.4f\n", cats[c].name, nm, typ / nm, first / nm);
        all_typ += typ / nm, all_first += first / nm, ncat++;
    }
    printf("mean over %d categories: typical %.4f, _0 %.4f\n", ncat, all_typ / ncat, all_first / ncat);
    return 0;
}
