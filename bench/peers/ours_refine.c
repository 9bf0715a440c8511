/* subshade's side of the refinement benchmark (ours_refine.h). */
#include "ours_refine.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void die(const char *what, const ss_error *err)
{
    fprintf(stderr, "bench: %s: %s\n", what, err ? err->message : "failed");
    exit(1);
}

/* Two passes over the file: count, then fill. */
void bench_read_obj(const char *path, ss_mesh *m)
{
    FILE *fp = fopen(path, "r");
    char line[4096];
    uint32_t nv = 0, nf = 0, nc = 0;
    if (!fp) {
        fprintf(stderr, "bench: cannot read %s\n", path);
        exit(2);
    }
    for (int pass = 0; pass < 2; ++pass) {
        uint32_t v = 0, f = 0, c = 0;
        rewind(fp);
        while (fgets(line, sizeof line, fp)) {
            if (line[0] == 'v' && line[1] == ' ') {
                if (pass == 1 &&
                    sscanf(line + 2, "%lf %lf %lf", &m->positions[3 * (size_t)v],
                           &m->positions[3 * (size_t)v + 1], &m->positions[3 * (size_t)v + 2]) != 3) {
                    fprintf(stderr, "bench: %s: bad vertex line\n", path);
                    exit(2);
                }
                ++v;
            } else if (line[0] == 'f' && line[1] == ' ') {
                char *p = line + 2;
                if (pass == 1) m->face_start[f] = c;
                for (;;) {
                    char *end;
                    long i = strtol(p, &end, 10);
                    if (end == p) break;
                    if (i < 0) i += (long)v + 1;
                    if (pass == 1) {
                        if (i < 1 || i > (long)nv) {
                            fprintf(stderr, "bench: %s: index out of range\n", path);
                            exit(2);
                        }
                        m->face_verts[c] = (uint32_t)(i - 1);
                    }
                    ++c;
                    p = end;
                    while (*p && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') ++p;
                }
                ++f;
            }
        }
        if (pass == 0) {
            ss_error err;
            nv = v;
            nf = f;
            nc = c;
            if (ss_mesh_alloc(m, nv, nf, nc, &err) != SS_OK) die("ss_mesh_alloc", &err);
        } else {
            m->face_start[nf] = nc;
        }
    }
    fclose(fp);
}

void bench_ours_run(const ss_mesh *m, int loop, int level, int threads, bench_limit_path path, bench_run *out)
{
    ss_refine_options ro;
    memset(&ro, 0, sizeof ro);
    ro.scheme = loop ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
    ro.boundary = SS_BOUNDARY_CORNER;
    ro.levels = level;
    ro.threads = threads;
    ro.faces_only_last_level = path == BENCH_LIMIT_FACES;

    ss_error err;
    ss_refiner r;
    ss_limit_stencils ls;
    double *pts = NULL;
    memset(&r, 0, sizeof r);
    memset(&ls, 0, sizeof ls);

    double t0 = bench_now_ms();
    if (ss_refiner_build(&r, m, &ro, &err) != SS_OK) die("ss_refiner_build", &err);
    double t1 = bench_now_ms();
    if (ss_refine_data(&r, 0, level, m->positions, 3, &pts, &err) != SS_OK) die("ss_refine_data", &err);
    double t2 = bench_now_ms();
    const ss_topology *top = &r.level[level];
    if (path == BENCH_LIMIT_TABLES && ss_limit_stencils_build(&ls, top, ro.scheme, ro.boundary, threads, &err) != SS_OK)
        die("ss_limit_stencils_build", &err);
    double t3 = bench_now_ms();
    size_t n = top->num_vertices;
    /* outputs allocated as the manual recommends (core.h) */
    double *lp = ss_alloc_array(3 * n, sizeof(double)), *tu = ss_alloc_array(3 * n, sizeof(double)),
           *tv = ss_alloc_array(3 * n, sizeof(double));
    if (!lp || !tu || !tv) die("malloc", NULL);
    /* tables, or straight from the last level (faces-only or full) */
    ss_limit_desc ld = { .points = pts, .position = lp, .tangent_u = tu, .tangent_v = tv,
                         .stencils = path == BENCH_LIMIT_TABLES ? &ls : NULL, .threads = threads };
    if (ss_limit_eval(&r, &ld, &err) != SS_OK) die("ss_limit_eval", &err);
    double t4 = bench_now_ms();

    out->ph[0] = t1 - t0, out->ph[1] = t2 - t1, out->ph[2] = t3 - t2, out->ph[3] = t4 - t3;
    out->sum = out->sumsq = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double *q = lp + 3 * i;
        out->sum += q[0] + q[1] + q[2];
        out->sumsq += q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    }
    out->verts_out = (unsigned long)n;
    out->faces_out = top->num_faces;
    free(lp);
    free(tu);
    free(tv);
    free(pts);
    ss_limit_stencils_free(&ls);
    ss_refiner_free(&r);
}
