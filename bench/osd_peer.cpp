// osd_peer - the OpenSubdiv 3.5 Far side of the refinement benchmark.
//
//   osd_peer MESH.obj catmark|loop LEVEL [--budget-ms MS]
//
// The pipeline runs once ("first": cold, paying every first-touch page
// fault); with a budget (default 0 ms: none) it runs at least three more
// times and until the budget is spent, and "min" is each phase's minimum over the
// repeats after the first (run with glibc's
// MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=<huge> so the repeats reuse
// resident memory: compute time without page faults).  Phases, one thread:
//   create  TopologyRefinerFactory<TopologyDescriptor>::Create (level 0 topology)
//   refine  RefineUniform(level, fullTopologyInLastLevel = true)
//   interp  PrimvarRefinerReal<double>::Interpolate of xyz, level by level
//           (two buffers, the coarser freed once the finer one is done;
//           buffers allocated as subshade's ss_alloc_array, see alloc_vtx)
//   limit   PrimvarRefinerReal<double>::Limit: position and two tangents
// Peak memory is ru_maxrss right after the first run; run one row per process.
// Prints one "RESULT key=value ..." line that bench/run.sh parses, and a
// checksum of the limit positions (order-independent) so the two peers can
// be compared.
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "prefault.h"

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
// subshade's ss_alloc_array does - 2 MiB aligned and marked for transparent
// huge pages when large - so the comparison is library against library, not
// one client's allocation strategy against another's.
Vtx *alloc_vtx(size_t n)
{
    size_t bytes = n * sizeof(Vtx) + 1, huge = (size_t)2 << 20;
    void *p = nullptr;
    if (bytes < huge) {
        p = std::malloc(bytes);
    } else {
        bytes = (bytes + huge - 1) & ~(huge - 1);
        if (posix_memalign(&p, huge, bytes) != 0) p = nullptr;
#ifdef MADV_HUGEPAGE
        if (p) madvise(p, bytes, MADV_HUGEPAGE);
#endif
    }
    if (!p) {
        std::fprintf(stderr, "osd_peer: out of memory\n");
        std::exit(1);
    }
    return static_cast<Vtx *>(p);
}

double now_ms()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

long maxrss_kb()
{
    rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

// page faults so far: after the first repeat a warm run should take none
long minor_faults()
{
    rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

// Minimal reader for the benchmark's own OBJ files: "v x y z" and "f i j k ..."
// (a/b/c and negative indices accepted); everything else is skipped.
bool read_obj(const char *path, std::vector<Vtx> &pos, std::vector<int> &fsize,
              std::vector<int> &fverts)
{
    FILE *fp = std::fopen(path, "r");
    if (!fp) return false;
    char line[4096];
    while (std::fgets(line, sizeof line, fp)) {
        if (line[0] == 'v' && line[1] == ' ') {
            Vtx v;
            if (std::sscanf(line + 2, "%lf %lf %lf", &v.x, &v.y, &v.z) != 3) {
                std::fclose(fp);
                return false;
            }
            pos.push_back(v);
        } else if (line[0] == 'f' && line[1] == ' ') {
            char *p = line + 2;
            int n = 0;
            for (;;) {
                char *end;
                long i = std::strtol(p, &end, 10);
                if (end == p) break;
                if (i < 0) i = (long)pos.size() + i + 1;
                fverts.push_back((int)i - 1);
                ++n;
                p = end;
                while (*p && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') ++p;
            }
            fsize.push_back(n);
        }
    }
    std::fclose(fp);
    return !pos.empty() && !fsize.empty();
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 4) {
        std::fprintf(stderr, "usage: osd_peer MESH.obj catmark|loop LEVEL [--budget-ms MS]\n");
        return 2;
    }
    const char *path = argv[1];
    bool loop = std::strcmp(argv[2], "loop") == 0;
    int level = std::atoi(argv[3]);
    double budget = 0.0;
    size_t prefault_mb = 0;
    for (int a = 4; a + 1 < argc; ++a) {
        if (std::strcmp(argv[a], "--budget-ms") == 0) budget = std::atof(argv[a + 1]);
        if (std::strcmp(argv[a], "--prefault-mb") == 0) prefault_mb = (size_t)std::atol(argv[a + 1]);
    }

    std::vector<Vtx> pos;
    std::vector<int> fsize, fverts;
    if (!read_obj(path, pos, fsize, fverts)) {
        std::fprintf(stderr, "osd_peer: cannot read %s\n", path);
        return 2;
    }
    bench_prefault(prefault_mb);
    long base_kb = maxrss_kb();

    Far::TopologyDescriptor desc;
    desc.numVertices = (int)pos.size();
    desc.numFaces = (int)fsize.size();
    desc.numVertsPerFace = fsize.data();
    desc.vertIndicesPerFace = fverts.data();

    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options fopts(
        loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdc);

    double first[4] = {0, 0, 0, 0}, best[4] = {1e300, 1e300, 1e300, 1e300};
    long peak_kb = 0;
    double sum = 0.0, sumsq = 0.0;
    long nverts = 0, nfaces = 0;
    int reps = 0;
    long faults0 = 0;
    double start = now_ms();
    do {
        if (reps == 1) faults0 = minor_faults();
        double t0 = now_ms();
        Far::TopologyRefiner *ref =
            Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(desc, fopts);
        if (!ref) {
            std::fprintf(stderr, "osd_peer: TopologyRefinerFactory::Create failed\n");
            return 1;
        }
        double t1 = now_ms();
        Far::TopologyRefiner::UniformOptions uo(level);
        uo.fullTopologyInLastLevel = true;
        ref->RefineUniform(uo);
        double t2 = now_ms();

        Far::PrimvarRefinerReal<double> pr(*ref);
        Vtx *cur = alloc_vtx(pos.size());
        std::memcpy(cur, pos.data(), pos.size() * sizeof(Vtx));
        for (int l = 1; l <= level; ++l) {
            Vtx *next = alloc_vtx((size_t)ref->GetLevel(l).GetNumVertices());
            pr.Interpolate(l, cur, next);
            std::free(cur);
            cur = next;
        }
        double t3 = now_ms();

        size_t n = (size_t)ref->GetLevel(level).GetNumVertices();
        Vtx *lp = alloc_vtx(n), *tu = alloc_vtx(n), *tv = alloc_vtx(n);
        pr.Limit(cur, lp, tu, tv);
        double t4 = now_ms();

        double ph[4] = {t1 - t0, t2 - t1, t3 - t2, t4 - t3};
        for (int k = 0; k < 4; ++k) {
            if (reps == 0) first[k] = ph[k];
            else best[k] = std::min(best[k], ph[k]);
        }
        if (reps == 0) {
            for (size_t i = 0; i < n; ++i) {
                sum += lp[i].x + lp[i].y + lp[i].z;
                sumsq += lp[i].x * lp[i].x + lp[i].y * lp[i].y + lp[i].z * lp[i].z;
            }
            nverts = (long)n;
            nfaces = ref->GetLevel(level).GetNumFaces();
        }
        std::free(cur);
        std::free(lp);
        std::free(tu);
        std::free(tv);
        delete ref;
        if (reps == 0) peak_kb = maxrss_kb();
        ++reps;
    } while (budget > 0 && (reps < 4 || now_ms() - start < budget) && reps < 50);
    long warm_faults = reps > 1 ? minor_faults() - faults0 : 0;

    if (reps == 1)
        for (int k = 0; k < 4; ++k) best[k] = first[k];
    std::printf("RESULT peer=osd threads=1 mesh=%s scheme=%s level=%d verts_out=%ld faces_out=%ld "
                "first_create_ms=%.3f first_refine_ms=%.3f first_interp_ms=%.3f first_limit_ms=%.3f "
                "first_total_ms=%.3f min_create_ms=%.3f min_refine_ms=%.3f min_interp_ms=%.3f "
                "min_limit_ms=%.3f min_total_ms=%.3f peak_kb=%ld base_kb=%ld reps=%d warm_faults=%ld "
                "checksum=%.12e sumsq=%.12e\n",
                path, loop ? "loop" : "catmark", level, nverts, nfaces, first[0], first[1], first[2],
                first[3], first[0] + first[1] + first[2] + first[3], best[0], best[1], best[2],
                best[3], best[0] + best[1] + best[2] + best[3], peak_kb, base_kb, reps, warm_faults, sum, sumsq);
    return 0;
}
