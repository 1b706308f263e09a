// sdf_vs_cgal.cpp — CGAL 5.5's sdf_values and peakseg's SDF on the same mesh in one run, same cone and ray
// count: wall time of each and the Pearson correlation of their raw values. Built only when CGAL is
// installed; not part of the library. usage: sdf_vs_cgal MESH.off [RAYS] [THREADS]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/mesh_segmentation.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

extern "C" {
#include "../core/features/sdf.h"
}

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

static double now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: sdf_vs_cgal MESH.off [RAYS] [THREADS]\n");
        return 2;
    }
    int rays = argc > 2 ? std::atoi(argv[2]) : 30, threads = argc > 3 ? std::atoi(argv[3]) : 1;
    Mesh mesh;
    std::ifstream in(argv[1]);
    if (!in || !CGAL::IO::read_OFF(in, mesh)) {
        std::fprintf(stderr, "%s: CGAL cannot read it\n", argv[1]);
        return 3;
    }
    typedef Mesh::Property_map<Mesh::Face_index, double> Sdf;
    Sdf sdf = mesh.add_property_map<Mesh::Face_index, double>("f:sdf").first;
    double t0 = now();
    CGAL::sdf_values(mesh, sdf, 2.0 / 3.0 * CGAL_PI, rays, false);
    double t_cgal = now() - t0;

    ps_shape s;
    ps_error e;
    ps_error_clear(&e);
    double t1 = now();
    if (ps_shape_load(argv[1], PS_READER_AUTO, &s, &e) != 0) {
        std::fprintf(stderr, "%s\n", e.msg);
        return 3;
    }
    double t_load = now() - t1;
    ps_feature_params p;
    ps_feature_params_default(&p);
    p.sdf_rays = rays;
    p.threads = threads;
    std::vector<double> ours(s.mesh.nt);
    double t2 = now();
    if (ps_sdf_compute(&s, &p, ours.data(), &e) != 0) {
        std::fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    double t_ours = now() - t2;
    // Pearson correlation over faces both define (CGAL's face i is the file's face i for a triangle OFF)
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    size_t n = 0, i = 0;
    for (Mesh::Face_index f : mesh.faces()) {
        double a = sdf[f], b = ours[i++];
        if (!std::isfinite(b) || a <= 0)
            continue;
        sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b, n++;
    }
    double cov = sab / n - (sa / n) * (sb / n), va = saa / n - (sa / n) * (sa / n), vb = sbb / n - (sb / n) * (sb / n);
    std::printf("mesh %s: %zu faces, %d rays, 120 degree cone\n", argv[1], (size_t)mesh.number_of_faces(), rays);
    std::printf("CGAL sdf_values (1 thread): %.3f s\n", t_cgal);
    std::printf("peakseg SDF (%d thread%s):   %.3f s (load + topology + orientation: %.3f s)\n", threads,
                threads == 1 ? "" : "s", t_ours, t_load);
    std::printf("speed-up: %.1fx; correlation of raw values: %.3f over %zu faces\n", t_cgal / t_ours,
                cov / std::sqrt(va * vb), n);
    ps_shape_free(&s);
    return 0;
}
