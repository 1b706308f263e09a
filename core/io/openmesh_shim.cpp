// openmesh_shim.cpp — the only file that includes OpenMesh. A recording BaseImporter keeps exactly what
// the reader saw, in order; OpenMesh's own ImporterT would instead duplicate vertices at complex edges
// and append such faces out of file order. Any exception (bad_alloc on absurd counts, parse errors)
// becomes an error return.
#include "openmesh_shim.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/IOInstances.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

namespace {

using namespace OpenMesh;

class Recorder : public IO::BaseImporter {
  public:
    std::vector<double> pts;
    std::vector<size_t> fstart{0};
    std::vector<int64_t> idx;

    VertexHandle add_vertex(const Vec3f &p) override { return push(p[0], p[1], p[2]); }
    VertexHandle add_vertex(const Vec3d &p) override { return push(p[0], p[1], p[2]); }
    VertexHandle add_vertex() override { return push(0, 0, 0); }
    HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
    FaceHandle add_face(const VHandles &h) override
    {
        for (const VertexHandle &vh : h)
            idx.push_back(vh.idx());
        fstart.push_back(idx.size());
        return FaceHandle(int(fstart.size() - 2));
    }
    FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f> &) override {}
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f> &) override {}
    void set_face_texindex(FaceHandle, int) override {}
    void set_point(VertexHandle vh, const Vec3f &p) override
    {
        if (vh.is_valid() && size_t(vh.idx()) < pts.size() / 3)
            for (int k = 0; k < 3; k++)
                pts[3 * size_t(vh.idx()) + k] = p[k];
    }
    void set_halfedge(VertexHandle, HalfedgeHandle) override {}
    void set_normal(VertexHandle, const Vec3f &) override {}
    void set_normal(VertexHandle, const Vec3d &) override {}
    void set_color(VertexHandle, const Vec3uc &) override {}
    void set_color(VertexHandle, const Vec4uc &) override {}
    void set_color(VertexHandle, const Vec3f &) override {}
    void set_color(VertexHandle, const Vec4f &) override {}
    void set_texcoord(VertexHandle, const Vec2f &) override {}
    void set_status(VertexHandle, const Attributes::StatusInfo &) override {}
    void set_next(HalfedgeHandle, HalfedgeHandle) override {}
    void set_face(HalfedgeHandle, FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HalfedgeHandle, const Vec2f &) override {}
    void set_texcoord(VertexHandle, const Vec3f &) override {}
    void set_texcoord(HalfedgeHandle, const Vec3f &) override {}
    void set_status(HalfedgeHandle, const Attributes::StatusInfo &) override {}
    void set_color(EdgeHandle, const Vec3uc &) override {}
    void set_color(EdgeHandle, const Vec4uc &) override {}
    void set_color(EdgeHandle, const Vec3f &) override {}
    void set_color(EdgeHandle, const Vec4f &) override {}
    void set_status(EdgeHandle, const Attributes::StatusInfo &) override {}
    void set_normal(FaceHandle, const Vec3f &) override {}
    void set_normal(FaceHandle, const Vec3d &) override {}
    void set_color(FaceHandle, const Vec3uc &) override {}
    void set_color(FaceHandle, const Vec4uc &) override {}
    void set_color(FaceHandle, const Vec3f &) override {}
    void set_color(FaceHandle, const Vec4f &) override {}
    void set_status(FaceHandle, const Attributes::StatusInfo &) override {}
    void add_texture_information(int, std::string) override {}
    size_t n_vertices() const override { return pts.size() / 3; }
    size_t n_faces() const override { return fstart.size() - 1; }
    size_t n_edges() const override { return 0; }

  private:
    VertexHandle push(double x, double y, double z)
    {
        pts.push_back(x);
        pts.push_back(y);
        pts.push_back(z);
        return VertexHandle(int(pts.size() / 3 - 1));
    }
};

template <class T> T *copy_out(const std::vector<T> &a)
{
    T *p = static_cast<T *>(std::malloc(a.size() * sizeof(T) + 1));
    if (p && !a.empty())
        std::memcpy(p, a.data(), a.size() * sizeof(T));
    return p;
}

} // namespace

extern "C" int ps_openmesh_read(const char *path, size_t *nv, double **v, size_t *nf, size_t **fstart,
                                int64_t **fidx, char *msg, size_t msglen)
{
    *nv = *nf = 0;
    *v = nullptr;
    *fstart = nullptr;
    *fidx = nullptr;
    try {
        omerr().disable();
        omout().disable();
        omlog().disable();
        Recorder rec;
        IO::Options opt;
        if (!IO::IOManager().read(path, rec, opt)) {
            std::snprintf(msg, msglen, "OpenMesh could not read the file");
            return 1;
        }
        double *pv = copy_out(rec.pts);
        size_t *ps = copy_out(rec.fstart);
        int64_t *pi = copy_out(rec.idx);
        if (!pv || !ps || !pi) {
            std::free(pv);
            std::free(ps);
            std::free(pi);
            std::snprintf(msg, msglen, "out of memory");
            return 1;
        }
        *nv = rec.pts.size() / 3;
        *nf = rec.fstart.size() - 1;
        *v = pv;
        *fstart = ps;
        *fidx = pi;
        return 0;
    } catch (const std::bad_alloc &) {
        std::snprintf(msg, msglen, "OpenMesh ran out of memory (absurd counts in the file?)");
    } catch (const std::exception &e) {
        std::snprintf(msg, msglen, "OpenMesh failed: %s", e.what());
    } catch (...) {
        std::snprintf(msg, msglen, "OpenMesh failed with an unknown exception");
    }
    return 1;
}
