// OpenSubdiv 3.5 Far's side of the refinement benchmark (osd_refine.h).
#include "osd_refine.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>


#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace OpenSubdiv;

namespace {

struct Vtx {
    double x, y, z;
    void Clear() { x = y = z = 0.0; }
    void AddWithWeight(Vtx const &s, double w)
    {
        x += w * s.x;
        y += w * s.y;
        z += w * s.z;
    }
};

// Client-side buffers (refined positions, limit outputs) are allocated as
// subshade's ss_alloc_array does (plain malloc), so the comparison is
// library against library, not one allocation strategy against another.
Vtx *alloc_vtx(size_t n)
{
    void *p = std::malloc(n * sizeof(Vtx) + 1);
    if (!p) {
        std::fprintf(stderr, "osd_peer: out of memory\n");
        std::exit(1);
    }
    return static_cast<Vtx *>(p);
}

} // namespace

struct bench_osd {
    std::vector<Vtx> pos;
    std::vector<int> fsize, fverts;
    bool loop;
};

extern "C" bench_osd *bench_osd_create(int num_vertices, const double *xyz, int num_faces, const int *face_sizes,
                                       const int *face_verts, int loop)
{
    bench_osd *o = new (std::nothrow) bench_osd;
    if (!o) return nullptr;
    o->pos.resize((size_t)num_vertices);
    std::memcpy(o->pos.data(), xyz, (size_t)num_vertices * sizeof(Vtx));
    o->fsize.assign(face_sizes, face_sizes + num_faces);
    size_t corners = 0;
    for (int f = 0; f < num_faces; ++f) corners += (size_t)face_sizes[f];
    o->fverts.assign(face_verts, face_verts + corners);
    o->loop = loop != 0;
    return o;
}

extern "C" void bench_osd_free(bench_osd *o) { delete o; }

extern "C" void bench_osd_run(const bench_osd *o, int level, bench_run *out)
{
    Far::TopologyDescriptor desc;
    desc.numVertices = (int)o->pos.size();
    desc.numFaces = (int)o->fsize.size();
    desc.numVertsPerFace = o->fsize.data();
    desc.vertIndicesPerFace = o->fverts.data();

    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options fopts(
        o->loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdc);

    double t0 = bench_now_ms();
    Far::TopologyRefiner *ref = Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(desc, fopts);
    if (!ref) {
        std::fprintf(stderr, "osd_peer: TopologyRefinerFactory::Create failed\n");
        std::exit(1);
    }
    double t1 = bench_now_ms();
    Far::TopologyRefiner::UniformOptions uo(level);
    uo.fullTopologyInLastLevel = true;
    ref->RefineUniform(uo);
    double t2 = bench_now_ms();

    Far::PrimvarRefinerReal<double> pr(*ref);
    Vtx *cur = alloc_vtx(o->pos.size());
    std::memcpy(cur, o->pos.data(), o->pos.size() * sizeof(Vtx));
    for (int l = 1; l <= level; ++l) {
        Vtx *next = alloc_vtx((size_t)ref->GetLevel(l).GetNumVertices());
        pr.Interpolate(l, cur, next);
        std::free(cur);
        cur = next;
    }
    double t3 = bench_now_ms();

    size_t n = (size_t)ref->GetLevel(level).GetNumVertices();
    Vtx *lp = alloc_vtx(n), *tu = alloc_vtx(n), *tv = alloc_vtx(n);
    pr.Limit(cur, lp, tu, tv);
    double t4 = bench_now_ms();

    out->ph[0] = t1 - t0, out->ph[1] = t2 - t1, out->ph[2] = t3 - t2, out->ph[3] = t4 - t3;
    out->sum = out->sumsq = 0.0;
    for (size_t i = 0; i < n; ++i) {
        out->sum += lp[i].x + lp[i].y + lp[i].z;
        out->sumsq += lp[i].x * lp[i].x + lp[i].y * lp[i].y + lp[i].z * lp[i].z;
    }
    out->verts_out = (unsigned long)n;
    out->faces_out = (unsigned long)ref->GetLevel(level).GetNumFaces();
    std::free(cur);
    std::free(lp);
    std::free(tu);
    std::free(tv);
    delete ref;
}
