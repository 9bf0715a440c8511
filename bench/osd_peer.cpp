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
// create, refine, interp and limit: see peers/osd_refine.h.
// Peak memory is ru_maxrss right after the first run; run one row per process.
// Prints one "RESULT key=value ..." line that bench/run.sh parses, and a
// checksum of the limit positions (order-independent) so the two peers can
// be compared.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "peers/osd_refine.h"
#include "prefault.h"

namespace {

// Minimal reader for the benchmark's own OBJ files: "v x y z" and "f i j k ..."
// (a/b/c and negative indices accepted); everything else is skipped.
bool read_obj(const char *path, std::vector<double> &pos, std::vector<int> &fsize,
              std::vector<int> &fverts)
{
    FILE *fp = std::fopen(path, "r");
    if (!fp) return false;
    char line[4096];
    while (std::fgets(line, sizeof line, fp)) {
        if (line[0] == 'v' && line[1] == ' ') {
            double x, y, z;
            if (std::sscanf(line + 2, "%lf %lf %lf", &x, &y, &z) != 3) {
                std::fclose(fp);
                return false;
            }
            pos.push_back(x), pos.push_back(y), pos.push_back(z);
        } else if (line[0] == 'f' && line[1] == ' ') {
            char *p = line + 2;
            int n = 0;
            for (;;) {
                char *end;
                long i = std::strtol(p, &end, 10);
                if (end == p) break;
                if (i < 0) i = (long)(pos.size() / 3) + i + 1;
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

    std::vector<double> pos;
    std::vector<int> fsize, fverts;
    if (!read_obj(path, pos, fsize, fverts)) {
        std::fprintf(stderr, "osd_peer: cannot read %s\n", path);
        return 2;
    }
    bench_osd *peer = bench_osd_create((int)(pos.size() / 3), pos.data(), (int)fsize.size(), fsize.data(),
                                       fverts.data(), loop);
    if (!peer) {
        std::fprintf(stderr, "osd_peer: out of memory\n");
        return 1;
    }
    // the peer keeps its own copy: free the reader's (the peak as before the split)
    std::vector<double>().swap(pos);
    std::vector<int>().swap(fsize);
    std::vector<int>().swap(fverts);
    bench_prefault(prefault_mb);
    long base_kb = bench_maxrss_kb();

    double first[4] = {0, 0, 0, 0}, best[4] = {1e300, 1e300, 1e300, 1e300};
    long peak_kb = 0;
    bench_run first_run = {};
    int reps = 0;
    long faults0 = 0;
    double start = bench_now_ms();
    do {
        if (reps == 1) faults0 = bench_minor_faults();
        bench_run run;
        bench_osd_run(peer, level, &run);
        for (int k = 0; k < 4; ++k) {
            if (reps == 0) first[k] = run.ph[k];
            else best[k] = std::min(best[k], run.ph[k]);
        }
        if (reps == 0) {
            first_run = run;
            peak_kb = bench_maxrss_kb();
        }
        ++reps;
    } while (budget > 0 && (reps < 4 || bench_now_ms() - start < budget) && reps < 50);
    long warm_faults = reps > 1 ? bench_minor_faults() - faults0 : 0;
    bench_osd_free(peer);

    if (reps == 1)
        for (int k = 0; k < 4; ++k) best[k] = first[k];
    std::printf("RESULT peer=osd threads=1 mesh=%s scheme=%s level=%d verts_out=%lu faces_out=%lu "
                "first_create_ms=%.3f first_refine_ms=%.3f first_interp_ms=%.3f first_limit_ms=%.3f "
                "first_total_ms=%.3f min_create_ms=%.3f min_refine_ms=%.3f min_interp_ms=%.3f "
                "min_limit_ms=%.3f min_total_ms=%.3f peak_kb=%ld base_kb=%ld reps=%d warm_faults=%ld "
                "checksum=%.12e sumsq=%.12e\n",
                path, loop ? "loop" : "catmark", level, first_run.verts_out, first_run.faces_out, first[0],
                first[1], first[2], first[3], first[0] + first[1] + first[2] + first[3], best[0], best[1],
                best[2], best[3], best[0] + best[1] + best[2] + best[3], peak_kb, base_kb, reps, warm_faults,
                first_run.sum, first_run.sumsq);
    return 0;
}
