// tests/osd/osd_oracle.cpp - the OpenSubdiv 3.5 reference that tests/test_osd.c
// compares subshade against.
//
// Usage: osd_oracle MESH.obj catmark|loop edge|corner LEVEL
// MESH.obj is a plain OBJ: "v x y z" and "f i j k ..." lines (1-based,
// positive indices, optionally "i/t/n" forms whose first number is used),
// and OpenSubdiv's shape tags with 0-based vertices: "t crease 2K/1/0 or
// 2K/K/0 v0 v1 .. s..", "t corner N/1/0 or N/N/0 v.. s..", "t creasemethod
// 0/0/1 chaikin|normal" (passed on as Far::TopologyDescriptor's crease and
// corner arrays and Sdc::Options::SetCreasingMethod); other lines and tags
// are ignored.
//
// Refines uniformly to LEVEL (0 = no refinement) with Far::TopologyRefiner (full topology in the
// last level, as Limit needs), interpolates positions level by level with
// Far::PrimvarRefinerReal<double>::Interpolate, then evaluates the limit
// position and both limit tangents of every last-level vertex with Limit.
// Output on stdout: a line "vertices N", then per last-level vertex one line
//   px py pz  lx ly lz  nx ny nz
// (refined position, limit position, normalize(tan1 x tan2)), all %.17g.
// Exit status 2 on bad arguments or input, 1 if OpenSubdiv rejects the mesh.
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace OpenSubdiv;

namespace {

// The primvar type PrimvarRefiner needs: Clear and AddWithWeight.
struct Point {
    double p[3];
    void Clear() { p[0] = p[1] = p[2] = 0.0; }
    void AddWithWeight(Point const &src, double w)
    {
        p[0] += w * src.p[0];
        p[1] += w * src.p[1];
        p[2] += w * src.p[2];
    }
};

struct ObjMesh {
    std::vector<double> pos;
    std::vector<int> face_sizes;
    std::vector<int> face_verts;
    std::vector<int> crease_pairs, corner_verts;
    std::vector<float> crease_weights, corner_weights;
    bool chaikin = false;
};

// "t NAME ni/nf/ns ints.. floats.. strings..": crease, corner, creasemethod.
bool read_tag(std::istringstream &ls, ObjMesh &m)
{
    std::string name, counts;
    int n[3];
    char s1, s2;
    if (!(ls >> name >> counts))
        return false;
    std::istringstream cs(counts);
    if (!(cs >> n[0] >> s1 >> n[1] >> s2 >> n[2]) || s1 != '/' || s2 != '/' || n[0] < 0 || n[1] < 0 || n[2] < 0)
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
            m.crease_weights.push_back(fv[fv.size() == 1 ? 0 : i / 2]);
        }
    } else if (name == "corner") {
        if (iv.empty() || !(fv.size() == 1 || fv.size() == iv.size()))
            return false;
        for (size_t i = 0; i < iv.size(); ++i) {
            m.corner_verts.push_back(iv[i]);
            m.corner_weights.push_back(fv[fv.size() == 1 ? 0 : i]);
        }
    } else if (name == "creasemethod") {
        if (sv.size() != 1 || (sv[0] != "chaikin" && sv[0] != "normal"))
            return false;
        m.chaikin = sv[0] == "chaikin";
    }
    return true;
}

bool read_obj(const char *path, ObjMesh &m)
{
    std::ifstream in(path);
    if (!in) {
        std::fprintf(stderr, "osd_oracle: cannot open %s\n", path);
        return false;
    }
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        std::istringstream ls(line);
        std::string tag;
        if (!(ls >> tag))
            continue;
        if (tag == "v") {
            double x, y, z;
            if (!(ls >> x >> y >> z)) {
                std::fprintf(stderr, "osd_oracle: %s:%d: bad vertex\n", path, lineno);
                return false;
            }
            m.pos.push_back(x);
            m.pos.push_back(y);
            m.pos.push_back(z);
        } else if (tag == "f") {
            std::string tok;
            int n = 0;
            while (ls >> tok) {
                long idx = std::strtol(tok.c_str(), nullptr, 10);
                if (idx < 1) {
                    std::fprintf(stderr, "osd_oracle: %s:%d: bad index\n", path, lineno);
                    return false;
                }
                m.face_verts.push_back((int)(idx - 1));
                ++n;
            }
            if (n < 3) {
                std::fprintf(stderr, "osd_oracle: %s:%d: face with %d corners\n", path, lineno, n);
                return false;
            }
            m.face_sizes.push_back(n);
        } else if (tag == "t") {
            if (!read_tag(ls, m)) {
                std::fprintf(stderr, "osd_oracle: %s:%d: bad tag\n", path, lineno);
                return false;
            }
        }
    }
    const long nv = (long)(m.pos.size() / 3);
    for (int v : m.face_verts)
        if (v >= nv) {
            std::fprintf(stderr, "osd_oracle: %s: index %d out of range\n", path, v + 1);
            return false;
        }
    for (int v : m.crease_pairs)
        if (v >= nv) {
            std::fprintf(stderr, "osd_oracle: %s: crease vertex %d out of range\n", path, v);
            return false;
        }
    for (int v : m.corner_verts)
        if (v >= nv) {
            std::fprintf(stderr, "osd_oracle: %s: corner vertex %d out of range\n", path, v);
            return false;
        }
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 5) {
        std::fprintf(stderr, "usage: osd_oracle MESH.obj catmark|loop edge|corner LEVEL\n");
        return 2;
    }
    Sdc::SchemeType scheme;
    if (!std::strcmp(argv[2], "catmark"))
        scheme = Sdc::SCHEME_CATMARK;
    else if (!std::strcmp(argv[2], "loop"))
        scheme = Sdc::SCHEME_LOOP;
    else {
        std::fprintf(stderr, "osd_oracle: unknown scheme %s\n", argv[2]);
        return 2;
    }
    Sdc::Options opts;
    if (!std::strcmp(argv[3], "edge"))
        opts.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    else if (!std::strcmp(argv[3], "corner"))
        opts.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    else {
        std::fprintf(stderr, "osd_oracle: unknown boundary %s\n", argv[3]);
        return 2;
    }
    opts.SetTriangleSubdivision(Sdc::Options::TRI_SUB_CATMARK);
    char *end = nullptr;
    long level = std::strtol(argv[4], &end, 10);
    if (!end || *end || level < 0 || level > 10) {
        std::fprintf(stderr, "osd_oracle: level must be 0..10\n");
        return 2;
    }

    ObjMesh m;
    if (!read_obj(argv[1], m))
        return 2;

    Far::TopologyDescriptor desc;
    desc.numVertices = (int)(m.pos.size() / 3);
    desc.numFaces = (int)m.face_sizes.size();
    desc.numVertsPerFace = m.face_sizes.data();
    desc.vertIndicesPerFace = m.face_verts.data();
    desc.numCreases = (int)m.crease_weights.size();
    desc.creaseVertexIndexPairs = m.crease_pairs.data();
    desc.creaseWeights = m.crease_weights.data();
    desc.numCorners = (int)m.corner_weights.size();
    desc.cornerVertexIndices = m.corner_verts.data();
    desc.cornerWeights = m.corner_weights.data();
    opts.SetCreasingMethod(m.chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);

    typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
    Far::TopologyRefiner *refiner =
        Factory::Create(desc, Factory::Options(scheme, opts));
    if (!refiner) {
        std::fprintf(stderr, "osd_oracle: OpenSubdiv rejected %s\n", argv[1]);
        return 1;
    }
    if (level > 0) { /* level 0: the limit of the control mesh itself */
        Far::TopologyRefiner::UniformOptions uopts((int)level);
        uopts.fullTopologyInLastLevel = true;
        refiner->RefineUniform(uopts);
    }

    // All levels' vertices in one buffer, level after level.
    int total = 0;
    for (int l = 0; l <= level; ++l)
        total += refiner->GetLevel(l).GetNumVertices();
    std::vector<Point> verts((size_t)total);
    for (int i = 0; i < desc.numVertices; ++i)
        for (int c = 0; c < 3; ++c)
            verts[(size_t)i].p[c] = m.pos[3 * (size_t)i + c];

    Far::PrimvarRefinerReal<double> primvar(*refiner);
    Point *src = verts.data();
    for (int l = 1; l <= level; ++l) {
        Point *dst = src + refiner->GetLevel(l - 1).GetNumVertices();
        primvar.Interpolate(l, src, dst);
        src = dst;
    }
    const int nlast = refiner->GetLevel((int)level).GetNumVertices();
    std::vector<Point> lim((size_t)nlast), t1((size_t)nlast), t2((size_t)nlast);
    primvar.Limit(src, lim, t1, t2);

    std::printf("vertices %d\n", nlast);
    for (int i = 0; i < nlast; ++i) {
        const double *a = t1[(size_t)i].p, *b = t2[(size_t)i].p;
        double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
        double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0)
            for (double &c : n)
                c /= len;
        const double *p = src[i].p, *q = lim[(size_t)i].p;
        std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p[0], p[1],
                    p[2], q[0], q[1], q[2], n[0], n[1], n[2]);
    }
    delete refiner;
    return 0;
}
