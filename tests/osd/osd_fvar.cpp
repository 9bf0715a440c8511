// tests/osd/osd_fvar.cpp - the OpenSubdiv 3.5 reference for face-varying data
// (texture coordinates) that tests/test_fvar.c compares subshade against.
//
// Usage: osd_fvar MESH.obj catmark|loop edge|corner LEVEL MODE
// MESH.obj: "v x y z", "vt u v", "f v/vt ..." (1-based, positive; every
// corner names a vt), and the shape tags osd_oracle reads ("t crease",
// "t corner", "t creasemethod").  MODE is the face-varying linear
// interpolation: none, corners-only, corners-plus1, corners-plus2,
// boundaries, all (Sdc::Options::FVarLinearInterpolation).
//
// For every level L = 1..LEVEL: refines uniformly to L with full topology in
// the last level, carries positions with Far::PrimvarRefinerReal<double>::
// Interpolate and the UVs, one Far::TopologyDescriptor::FVarChannel, with
// InterpolateFaceVarying, then takes LimitFaceVarying of level L's UVs.
// Output on stdout, per level: a line "level L faces F corners C", then per
// corner of level L's faces, in face order, one line
//   px py pz  u v  lu lv
// (the corner vertex's refined position, the corner's refined and limit UV),
// all %.17g.  Exit status 2 on bad arguments or input, 1 if OpenSubdiv
// rejects the mesh.
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace OpenSubdiv;

namespace {

template <int N> struct Val {
    double p[N];
    void Clear()
    {
        for (double &x : p)
            x = 0.0;
    }
    void AddWithWeight(Val const &src, double w)
    {
        for (int i = 0; i < N; ++i)
            p[i] += w * src.p[i];
    }
};

struct Mesh {
    std::vector<double> pos, uv;
    std::vector<int> sizes, verts, uvidx;
    std::vector<int> crease_pairs, corner_verts;
    std::vector<float> crease_w, corner_w;
    bool chaikin = false;
};

bool tag_line(std::istringstream &ls, Mesh &m)
{
    std::string name, counts;
    int n[3];
    char a, b;
    if (!(ls >> name >> counts))
        return false;
    std::istringstream cs(counts);
    if (!(cs >> n[0] >> a >> n[1] >> b >> n[2]) || a != '/' || b != '/' || n[0] < 0 || n[1] < 0 || n[2] < 0)
        return false;
    std::vector<int> iv((size_t)n[0]);
    std::vector<float> fv((size_t)n[1]);
    std::vector<std::string> sv((size_t)n[2]);
    for (int &x : iv)
        if (!(ls >> x) || x < 0)
            return false;
    for (float &x : fv)
        if (!(ls >> x))
            return false;
    for (std::string &x : sv)
        if (!(ls >> x))
            return false;
    if (name == "crease") {
        if (iv.size() < 2 || iv.size() % 2 || !(fv.size() == 1 || fv.size() == iv.size() / 2))
            return false;
        for (size_t i = 0; i < iv.size(); i += 2) {
            m.crease_pairs.push_back(iv[i]);
            m.crease_pairs.push_back(iv[i + 1]);
            m.crease_w.push_back(fv[fv.size() == 1 ? 0 : i / 2]);
        }
    } else if (name == "corner") {
        if (iv.empty() || !(fv.size() == 1 || fv.size() == iv.size()))
            return false;
        for (size_t i = 0; i < iv.size(); ++i) {
            m.corner_verts.push_back(iv[i]);
            m.corner_w.push_back(fv[fv.size() == 1 ? 0 : i]);
        }
    } else if (name == "creasemethod") {
        if (sv.size() != 1)
            return false;
        m.chaikin = sv[0] == "chaikin";
    }
    return true;
}

bool read_mesh(const char *path, Mesh &m)
{
    std::ifstream in(path);
    if (!in)
        return false;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        if (!(ls >> tag))
            continue;
        if (tag == "v" || tag == "vt") {
            double x[3];
            int n = tag == "v" ? 3 : 2;
            for (int i = 0; i < n; ++i)
                if (!(ls >> x[i]))
                    return false;
            for (int i = 0; i < n; ++i)
                (tag == "v" ? m.pos : m.uv).push_back(x[i]);
        } else if (tag == "f") {
            std::string tok;
            int n = 0;
            while (ls >> tok) {
                int v = 0, t = 0;
                if (std::sscanf(tok.c_str(), "%d/%d", &v, &t) != 2 || v < 1 || t < 1)
                    return false;
                m.verts.push_back(v - 1);
                m.uvidx.push_back(t - 1);
                ++n;
            }
            if (n < 3)
                return false;
            m.sizes.push_back(n);
        } else if (tag == "t" && !tag_line(ls, m))
            return false;
    }
    for (int v : m.verts)
        if (v >= (int)(m.pos.size() / 3))
            return false;
    for (int t : m.uvidx)
        if (t >= (int)(m.uv.size() / 2))
            return false;
    return true;
}

bool parse_mode(const char *s, Sdc::Options::FVarLinearInterpolation &out)
{
    static const struct {
        const char *name;
        Sdc::Options::FVarLinearInterpolation mode;
    } modes[] = {{"none", Sdc::Options::FVAR_LINEAR_NONE},
                 {"corners-only", Sdc::Options::FVAR_LINEAR_CORNERS_ONLY},
                 {"corners-plus1", Sdc::Options::FVAR_LINEAR_CORNERS_PLUS1},
                 {"corners-plus2", Sdc::Options::FVAR_LINEAR_CORNERS_PLUS2},
                 {"boundaries", Sdc::Options::FVAR_LINEAR_BOUNDARIES},
                 {"all", Sdc::Options::FVAR_LINEAR_ALL}};
    for (auto const &m : modes)
        if (!std::strcmp(s, m.name)) {
            out = m.mode;
            return true;
        }
    return false;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 6) {
        std::fprintf(stderr, "usage: osd_fvar MESH.obj catmark|loop edge|corner LEVEL MODE\n");
        return 2;
    }
    Sdc::SchemeType scheme = !std::strcmp(argv[2], "loop") ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
    Sdc::Options opts;
    opts.SetVtxBoundaryInterpolation(!std::strcmp(argv[3], "edge") ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                                   : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    opts.SetTriangleSubdivision(Sdc::Options::TRI_SUB_CATMARK);
    Sdc::Options::FVarLinearInterpolation fvmode;
    long level = std::strtol(argv[4], nullptr, 10);
    if (level < 1 || level > 8 || !parse_mode(argv[5], fvmode)) {
        std::fprintf(stderr, "osd_fvar: bad level or mode\n");
        return 2;
    }
    opts.SetFVarLinearInterpolation(fvmode);
    Mesh m;
    if (!read_mesh(argv[1], m)) {
        std::fprintf(stderr, "osd_fvar: cannot read %s\n", argv[1]);
        return 2;
    }
    opts.SetCreasingMethod(m.chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);

    Far::TopologyDescriptor desc;
    desc.numVertices = (int)(m.pos.size() / 3);
    desc.numFaces = (int)m.sizes.size();
    desc.numVertsPerFace = m.sizes.data();
    desc.vertIndicesPerFace = m.verts.data();
    desc.numCreases = (int)m.crease_w.size();
    desc.creaseVertexIndexPairs = m.crease_pairs.data();
    desc.creaseWeights = m.crease_w.data();
    desc.numCorners = (int)m.corner_w.size();
    desc.cornerVertexIndices = m.corner_verts.data();
    desc.cornerWeights = m.corner_w.data();
    Far::TopologyDescriptor::FVarChannel channel;
    channel.numValues = (int)(m.uv.size() / 2);
    channel.valueIndices = m.uvidx.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;

    typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
    for (int lv = 1; lv <= level; ++lv) { /* one refiner per level: LimitFaceVarying takes the last */
        Far::TopologyRefiner *refiner = Factory::Create(desc, Factory::Options(scheme, opts));
        if (!refiner) {
            std::fprintf(stderr, "osd_fvar: OpenSubdiv rejected %s\n", argv[1]);
            return 1;
        }
        Far::TopologyRefiner::UniformOptions uopts(lv);
        uopts.fullTopologyInLastLevel = true;
        refiner->RefineUniform(uopts);

        std::vector<Val<3>> pos((size_t)desc.numVertices);
        for (size_t i = 0; i < pos.size(); ++i)
            for (int c = 0; c < 3; ++c)
                pos[i].p[c] = m.pos[3 * i + (size_t)c];
        std::vector<Val<2>> uv((size_t)channel.numValues);
        for (size_t i = 0; i < uv.size(); ++i)
            for (int c = 0; c < 2; ++c)
                uv[i].p[c] = m.uv[2 * i + (size_t)c];
        Far::PrimvarRefinerReal<double> primvar(*refiner);
        for (int l = 1; l <= lv; ++l) {
            std::vector<Val<3>> np((size_t)refiner->GetLevel(l).GetNumVertices());
            std::vector<Val<2>> nu((size_t)refiner->GetLevel(l).GetNumFVarValues(0));
            Val<3> *ps = pos.data(), *pd = np.data();
            Val<2> *us = uv.data(), *ud = nu.data();
            primvar.Interpolate(l, ps, pd);
            primvar.InterpolateFaceVarying(l, us, ud, 0);
            pos.swap(np);
            uv.swap(nu);
        }
        std::vector<Val<2>> lim(uv.size());
        Val<2> *ls = uv.data(), *ld = lim.data();
        primvar.LimitFaceVarying(ls, ld, 0);

        Far::TopologyLevel const &last = refiner->GetLevel(lv);
        int corners = 0;
        for (int f = 0; f < last.GetNumFaces(); ++f)
            corners += last.GetFaceVertices(f).size();
        std::printf("level %d faces %d corners %d\n", lv, last.GetNumFaces(), corners);
        for (int f = 0; f < last.GetNumFaces(); ++f) {
            Far::ConstIndexArray fv = last.GetFaceVertices(f), fu = last.GetFaceFVarValues(f, 0);
            for (int i = 0; i < fv.size(); ++i) {
                const double *p = pos[(size_t)fv[i]].p, *u = uv[(size_t)fu[i]].p, *q = lim[(size_t)fu[i]].p;
                std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p[0], p[1], p[2], u[0], u[1], q[0], q[1]);
            }
        }
        delete refiner;
    }
    return 0;
}
