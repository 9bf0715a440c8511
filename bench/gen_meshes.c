/* gen_meshes - deterministic benchmark inputs, written as plain OBJ so that
 * our benchmark and the OpenSubdiv peer read exactly the same meshes.
 *
 *   gen_meshes OUTDIR
 * writes OUTDIR/catmark_10k.obj, catmark_100k.obj, loop_10k.obj,
 * loop_100k.obj and prints each file's counts and valence histogram.
 *
 * Construction (all integer bookkeeping, no hashing, so the output is the
 * same on every run and machine):
 *   1. base triangle mesh: an icosahedron split 1-to-4 once (80 triangles,
 *      valence 5 and 6), then every tenth triangle split at its centroid
 *      (8 more valence-3 vertices, and neighbours of valence 7 and 8):
 *      96 triangles.
 *   2. Loop input: each base triangle cut into an n x n barycentric grid
 *      (n^2 triangles; new vertices have valence 6).
 *      n = 10 -> 9600 faces, n = 32 -> 98304 faces.
 *   3. Catmull-Clark input: each base triangle cut into 3 quads at its
 *      centroid and edge midpoints (centroids valence 3, base vertices keep
 *      5..8, so also 6 which is extraordinary for quads), then each quad cut
 *      into an n x n grid.  n = 6 -> 10368 faces, n = 19 -> 103968 faces.
 * Every point is pushed onto a bumpy sphere so the surface is generic. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct mesh {
    uint32_t nv, nf, cap_v, cap_f;
    int      fsize;          /* 3 or 4: every face has this many corners */
    double  *p;              /* 3 * nv */
    uint32_t *f;             /* fsize * nf */
} mesh;

static void *xrealloc(void *ptr, size_t n)
{
    void *q = realloc(ptr, n);
    if (!q) {
        fprintf(stderr, "gen_meshes: out of memory\n");
        exit(1);
    }
    return q;
}

static uint32_t add_vertex(mesh *m, const double x[3])
{
    if (m->nv == m->cap_v) {
        m->cap_v = m->cap_v ? 2 * m->cap_v : 64;
        m->p = xrealloc(m->p, sizeof(double) * 3 * m->cap_v);
    }
    memcpy(m->p + 3 * (size_t)m->nv, x, sizeof(double) * 3);
    return m->nv++;
}

static void add_face(mesh *m, const uint32_t *v)
{
    if (m->nf == m->cap_f) {
        m->cap_f = m->cap_f ? 2 * m->cap_f : 64;
        m->f = xrealloc(m->f, sizeof(uint32_t) * (size_t)m->fsize * m->cap_f);
    }
    memcpy(m->f + (size_t)m->fsize * m->nf, v, sizeof(uint32_t) * (size_t)m->fsize);
    m->nf++;
}

static void mesh_free(mesh *m)
{
    free(m->p);
    free(m->f);
    memset(m, 0, sizeof *m);
}

/* The surface every point lands on: a sphere with a gentle bump pattern
 * that has no symmetry the generators could line up with. */
static void to_surface(double x[3])
{
    double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    double u[3] = {x[0] / r, x[1] / r, x[2] / r};
    double s = 1.0 + 0.06 * sin(3.1 * u[0] + 0.4) * sin(4.3 * u[1] + 1.1) * sin(2.7 * u[2] + 0.7);
    for (int k = 0; k < 3; ++k) x[k] = s * u[k];
}

/* Edges of a mesh with fixed face size: for each face corner k, the edge
 * from corner k to corner k+1 and whether it is stored reversed. */
typedef struct edges {
    uint32_t  ne;
    uint32_t *ev;     /* 2 * ne */
    uint32_t *fe;     /* fsize * nf */
    uint8_t  *frev;   /* fsize * nf: 1 when the face runs the edge from ev[1] to ev[0] */
} edges;

static void edges_build(edges *E, const mesh *m)
{
    size_t nc = (size_t)m->fsize * m->nf;
    E->ev = xrealloc(NULL, sizeof(uint32_t) * 2 * nc);
    E->fe = xrealloc(NULL, sizeof(uint32_t) * nc);
    E->frev = xrealloc(NULL, nc);
    E->ne = 0;
    /* Base meshes are small (a few hundred faces): a linear search is fine. */
    for (uint32_t f = 0; f < m->nf; ++f)
        for (int k = 0; k < m->fsize; ++k) {
            uint32_t a = m->f[(size_t)m->fsize * f + (size_t)k];
            uint32_t b = m->f[(size_t)m->fsize * f + (size_t)((k + 1) % m->fsize)];
            uint32_t e = 0;
            while (e < E->ne && !(E->ev[2 * e] == b && E->ev[2 * e + 1] == a)) ++e;
            size_t c = (size_t)m->fsize * f + (size_t)k;
            if (e == E->ne) {
                E->ev[2 * e] = a;
                E->ev[2 * e + 1] = b;
                E->ne++;
                E->frev[c] = 0;
            } else {
                E->frev[c] = 1;
            }
            E->fe[c] = e;
        }
}

static void edges_free(edges *E)
{
    free(E->ev);
    free(E->fe);
    free(E->frev);
}

/* Icosahedron split 1-to-4 once, then every tenth triangle split at its
 * centroid. */
static void base_mesh(mesh *out)
{
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    const double iv[12][3] = {
        {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
        {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const uint32_t it[20][3] = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    mesh ico = {0};
    ico.fsize = 3;
    for (int i = 0; i < 12; ++i) {
        double x[3] = {iv[i][0], iv[i][1], iv[i][2]};
        to_surface(x);
        add_vertex(&ico, x);
    }
    for (int i = 0; i < 20; ++i) add_face(&ico, it[i]);

    edges E;
    edges_build(&E, &ico);
    mesh m4 = {0};
    m4.fsize = 3;
    for (uint32_t v = 0; v < ico.nv; ++v) add_vertex(&m4, ico.p + 3 * (size_t)v);
    for (uint32_t e = 0; e < E.ne; ++e) {
        const double *a = ico.p + 3 * (size_t)E.ev[2 * e], *b = ico.p + 3 * (size_t)E.ev[2 * e + 1];
        double x[3] = {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
        to_surface(x);
        add_vertex(&m4, x);
    }
    for (uint32_t f = 0; f < ico.nf; ++f) {
        const uint32_t *c = ico.f + 3 * (size_t)f;
        uint32_t m0 = ico.nv + E.fe[3 * f], m1 = ico.nv + E.fe[3 * f + 1],
                 m2 = ico.nv + E.fe[3 * f + 2];
        uint32_t t0[3] = {c[0], m0, m2}, t1[3] = {c[1], m1, m0}, t2[3] = {c[2], m2, m1},
                 t3[3] = {m0, m1, m2};
        add_face(&m4, t0);
        add_face(&m4, t1);
        add_face(&m4, t2);
        add_face(&m4, t3);
    }
    edges_free(&E);
    mesh_free(&ico);

    memset(out, 0, sizeof *out);
    out->fsize = 3;
    for (uint32_t v = 0; v < m4.nv; ++v) add_vertex(out, m4.p + 3 * (size_t)v);
    for (uint32_t f = 0; f < m4.nf; ++f) {
        const uint32_t *c = m4.f + 3 * (size_t)f;
        if (f % 10 != 3) {
            add_face(out, c);
            continue;
        }
        double g[3];
        for (int k = 0; k < 3; ++k)
            g[k] = m4.p[3 * (size_t)c[0] + (size_t)k] + m4.p[3 * (size_t)c[1] + (size_t)k] +
                   m4.p[3 * (size_t)c[2] + (size_t)k];
        to_surface(g);
        uint32_t gi = add_vertex(out, g);
        uint32_t t0[3] = {c[0], c[1], gi}, t1[3] = {c[1], c[2], gi}, t2[3] = {c[2], c[0], gi};
        add_face(out, t0);
        add_face(out, t1);
        add_face(out, t2);
    }
    mesh_free(&m4);
}

/* Base triangle -> 3 quads at centroid and edge midpoints. */
static void tris_to_quads(mesh *out, const mesh *tri)
{
    edges E;
    edges_build(&E, tri);
    memset(out, 0, sizeof *out);
    out->fsize = 4;
    for (uint32_t v = 0; v < tri->nv; ++v) add_vertex(out, tri->p + 3 * (size_t)v);
    for (uint32_t e = 0; e < E.ne; ++e) {
        const double *a = tri->p + 3 * (size_t)E.ev[2 * e], *b = tri->p + 3 * (size_t)E.ev[2 * e + 1];
        double x[3] = {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
        to_surface(x);
        add_vertex(out, x);
    }
    for (uint32_t f = 0; f < tri->nf; ++f) {
        const uint32_t *c = tri->f + 3 * (size_t)f;
        double g[3];
        for (int k = 0; k < 3; ++k)
            g[k] = tri->p[3 * (size_t)c[0] + (size_t)k] + tri->p[3 * (size_t)c[1] + (size_t)k] +
                   tri->p[3 * (size_t)c[2] + (size_t)k];
        to_surface(g);
        uint32_t gi = add_vertex(out, g);
        uint32_t m[3];
        for (int k = 0; k < 3; ++k) m[k] = tri->nv + E.fe[3 * f + (size_t)k];
        /* corner k: (c_k, mid of edge k, centroid, mid of edge k-1) */
        for (int k = 0; k < 3; ++k) {
            uint32_t q[4] = {c[k], m[k], gi, m[(k + 2) % 3]};
            add_face(out, q);
        }
    }
    edges_free(&E);
}

/* Grid refinement of every face into n x n pieces.  Vertex numbering:
 * base vertices, then n-1 points per base edge (from ev[0] towards ev[1]),
 * then the interior points of each face. */
typedef struct grid {
    const mesh  *base;
    const edges *E;
    int          n;
    uint32_t     interior_per_face;
} grid;

static uint32_t edge_point(const grid *g, uint32_t f, int corner, int k)
{
    /* Point k of n along the face's edge at `corner`, counted from that corner. */
    size_t c = (size_t)g->base->fsize * f + (size_t)corner;
    uint32_t e = g->E->fe[c];
    int kk = g->E->frev[c] ? g->n - k : k;
    if (kk == 0) return g->E->ev[2 * e];
    if (kk == g->n) return g->E->ev[2 * e + 1];
    return g->base->nv + e * (uint32_t)(g->n - 1) + (uint32_t)(kk - 1);
}

static void edge_points(mesh *out, const grid *g)
{
    for (uint32_t e = 0; e < g->E->ne; ++e) {
        const double *a = g->base->p + 3 * (size_t)g->E->ev[2 * e];
        const double *b = g->base->p + 3 * (size_t)g->E->ev[2 * e + 1];
        for (int k = 1; k < g->n; ++k) {
            double s = (double)k / g->n, x[3];
            for (int d = 0; d < 3; ++d) x[d] = (1 - s) * a[d] + s * b[d];
            to_surface(x);
            add_vertex(out, x);
        }
    }
}

/* Triangle grid: point (i, j) = a + i/n (b - a) + j/n (c - a). */
static uint32_t tri_point(const grid *g, uint32_t f, int i, int j, uint32_t interior0)
{
    int n = g->n, w = n - i - j;
    const uint32_t *c = g->base->f + 3 * (size_t)f;
    if (i == 0 && j == 0) return c[0];
    if (w == 0 && j == 0) return c[1];
    if (w == 0 && i == 0) return c[2];
    if (j == 0) return edge_point(g, f, 0, i);     /* edge a -> b */
    if (w == 0) return edge_point(g, f, 1, j);     /* edge b -> c */
    if (i == 0) return edge_point(g, f, 2, n - j); /* edge c -> a */
    /* interior: rows i = 1..n-2, j = 1..n-1-i */
    uint32_t before = 0;
    for (int r = 1; r < i; ++r) before += (uint32_t)(n - 1 - r);
    return interior0 + f * g->interior_per_face + before + (uint32_t)(j - 1);
}

static void refine_tris(mesh *out, const mesh *base, int n)
{
    edges E;
    edges_build(&E, base);
    grid g = {base, &E, n, (uint32_t)((n - 1) * (n - 2) / 2)};
    memset(out, 0, sizeof *out);
    out->fsize = 3;
    for (uint32_t v = 0; v < base->nv; ++v) add_vertex(out, base->p + 3 * (size_t)v);
    edge_points(out, &g);
    uint32_t interior0 = out->nv;
    for (uint32_t f = 0; f < base->nf; ++f) {
        const uint32_t *c = base->f + 3 * (size_t)f;
        const double *a = base->p + 3 * (size_t)c[0], *b = base->p + 3 * (size_t)c[1],
                     *cc = base->p + 3 * (size_t)c[2];
        for (int i = 1; i <= n - 2; ++i)
            for (int j = 1; j <= n - 1 - i; ++j) {
                double s = (double)i / n, t = (double)j / n, x[3];
                for (int d = 0; d < 3; ++d) x[d] = a[d] + s * (b[d] - a[d]) + t * (cc[d] - a[d]);
                to_surface(x);
                add_vertex(out, x);
            }
    }
    for (uint32_t f = 0; f < base->nf; ++f)
        for (int i = 0; i < n; ++i)
            for (int j = 0; i + j < n; ++j) {
                uint32_t up[3] = {tri_point(&g, f, i, j, interior0), tri_point(&g, f, i + 1, j, interior0),
                                  tri_point(&g, f, i, j + 1, interior0)};
                add_face(out, up);
                if (i + j <= n - 2) {
                    uint32_t dn[3] = {tri_point(&g, f, i + 1, j, interior0),
                                      tri_point(&g, f, i + 1, j + 1, interior0),
                                      tri_point(&g, f, i, j + 1, interior0)};
                    add_face(out, dn);
                }
            }
    edges_free(&E);
}

/* Quad grid: point (i, j) = bilinear, i along q0 -> q1, j along q0 -> q3. */
static uint32_t quad_point(const grid *g, uint32_t f, int i, int j, uint32_t interior0)
{
    int n = g->n;
    const uint32_t *q = g->base->f + 4 * (size_t)f;
    if (i == 0 && j == 0) return q[0];
    if (i == n && j == 0) return q[1];
    if (i == n && j == n) return q[2];
    if (i == 0 && j == n) return q[3];
    if (j == 0) return edge_point(g, f, 0, i);     /* q0 -> q1 */
    if (i == n) return edge_point(g, f, 1, j);     /* q1 -> q2 */
    if (j == n) return edge_point(g, f, 2, n - i); /* q2 -> q3 */
    if (i == 0) return edge_point(g, f, 3, n - j); /* q3 -> q0 */
    return interior0 + f * g->interior_per_face + (uint32_t)((i - 1) * (n - 1) + (j - 1));
}

static void refine_quads(mesh *out, const mesh *base, int n)
{
    edges E;
    edges_build(&E, base);
    grid g = {base, &E, n, (uint32_t)((n - 1) * (n - 1))};
    memset(out, 0, sizeof *out);
    out->fsize = 4;
    for (uint32_t v = 0; v < base->nv; ++v) add_vertex(out, base->p + 3 * (size_t)v);
    edge_points(out, &g);
    uint32_t interior0 = out->nv;
    for (uint32_t f = 0; f < base->nf; ++f) {
        const uint32_t *q = base->f + 4 * (size_t)f;
        for (int i = 1; i < n; ++i)
            for (int j = 1; j < n; ++j) {
                double s = (double)i / n, t = (double)j / n, x[3];
                for (int d = 0; d < 3; ++d)
                    x[d] = (1 - s) * (1 - t) * base->p[3 * (size_t)q[0] + (size_t)d] +
                           s * (1 - t) * base->p[3 * (size_t)q[1] + (size_t)d] +
                           s * t * base->p[3 * (size_t)q[2] + (size_t)d] +
                           (1 - s) * t * base->p[3 * (size_t)q[3] + (size_t)d];
                to_surface(x);
                add_vertex(out, x);
            }
    }
    for (uint32_t f = 0; f < base->nf; ++f)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                uint32_t c[4] = {quad_point(&g, f, i, j, interior0), quad_point(&g, f, i + 1, j, interior0),
                                 quad_point(&g, f, i + 1, j + 1, interior0),
                                 quad_point(&g, f, i, j + 1, interior0)};
                add_face(out, c);
            }
    edges_free(&E);
}

/* Closed manifold meshes: valence = number of incident faces. */
static void print_stats(const char *name, const mesh *m)
{
    uint32_t *val = calloc(m->nv, sizeof *val);
    uint32_t hist[32] = {0};
    if (!val) exit(1);
    for (size_t c = 0; c < (size_t)m->fsize * m->nf; ++c) val[m->f[c]]++;
    for (uint32_t v = 0; v < m->nv; ++v) hist[val[v] < 31 ? val[v] : 31]++;
    printf("%-16s %7u vertices %7u faces  valence:", name, m->nv, m->nf);
    for (int k = 0; k < 32; ++k)
        if (hist[k]) printf(" %d:%u", k, hist[k]);
    printf("\n");
    free(val);
}

static int write_obj(const char *dir, const char *name, const mesh *m)
{
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/%s.obj", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "w");
    if (!fp) {
        fprintf(stderr, "gen_meshes: cannot write %s: %s\n", tmp, strerror(errno));
        return 1;
    }
    fprintf(fp, "# subshade benchmark input %s (bench/gen_meshes.c)\n", name);
    for (uint32_t v = 0; v < m->nv; ++v)
        fprintf(fp, "v %.17g %.17g %.17g\n", m->p[3 * (size_t)v], m->p[3 * (size_t)v + 1],
                m->p[3 * (size_t)v + 2]);
    for (uint32_t f = 0; f < m->nf; ++f) {
        fputc('f', fp);
        for (int k = 0; k < m->fsize; ++k) fprintf(fp, " %u", m->f[(size_t)m->fsize * f + (size_t)k] + 1);
        fputc('\n', fp);
    }
    if (fclose(fp) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "gen_meshes: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    print_stats(name, m);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gen_meshes OUTDIR\n");
        return 2;
    }
    mesh base, quads, out;
    base_mesh(&base);
    tris_to_quads(&quads, &base);
    print_stats("base-triangles", &base);
    print_stats("base-quads", &quads);
    int rc = 0;
    static const struct { const char *name; int loop, n; } jobs[] = {
        {"loop_10k", 1, 10}, {"loop_100k", 1, 32}, {"catmark_10k", 0, 6}, {"catmark_100k", 0, 19}};
    for (size_t j = 0; j < sizeof jobs / sizeof jobs[0]; ++j) {
        if (jobs[j].loop)
            refine_tris(&out, &base, jobs[j].n);
        else
            refine_quads(&out, &quads, jobs[j].n);
        rc |= write_obj(argv[1], jobs[j].name, &out);
        mesh_free(&out);
    }
    mesh_free(&base);
    mesh_free(&quads);
    return rc;
}
