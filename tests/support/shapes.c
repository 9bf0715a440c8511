/* tests/support/shapes.c - the test shapes of shapes.h, built in code.
 *
 * Convex shapes are wound by sst_orient_outward (each face turned so its
 * Newell normal points away from the centre) so the construction need not
 * track winding by hand; the others (grids, disks, tori) are wound
 * counter-clockwise by construction.  Perturbed variants move vertices by
 * sst_noise, a fixed hash, never rand(). */
#include "shapes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

double sst_noise(uint64_t seed, uint64_t i)
{
    uint64_t z = seed * 0x9E3779B97F4A7C15ull + i + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) / 4503599627370496.0 - 1.0; /* 53 bits -> [-1, 1) */
}

static void *grow(void *p, uint32_t *cap, uint32_t need, size_t elem)
{
    if (need <= *cap)
        return p;
    uint32_t c = *cap ? *cap : 16;
    while (c < need)
        c *= 2;
    void *q = realloc(p, (size_t)c * elem);
    if (!q) {
        fprintf(stderr, "shapes: out of memory\n");
        abort();
    }
    *cap = c;
    return q;
}

uint32_t sst_vert(sst_builder *b, double x, double y, double z)
{
    b->pos = grow(b->pos, &b->cap_v, 3 * (b->nv + 1), sizeof(double));
    b->pos[3 * b->nv] = x;
    b->pos[3 * b->nv + 1] = y;
    b->pos[3 * b->nv + 2] = z;
    return b->nv++;
}

void sst_face(sst_builder *b, uint32_t n, const uint32_t *idx)
{
    b->fv = grow(b->fv, &b->cap_c, b->nc + n, sizeof(uint32_t));
    memcpy(b->fv + b->nc, idx, n * sizeof(uint32_t));
    b->nc += n;
    b->fs = grow(b->fs, &b->cap_f, b->nf + 1, sizeof(uint32_t));
    b->fs[b->nf++] = n;
}

void sst_quad(sst_builder *b, uint32_t a, uint32_t c1, uint32_t c2, uint32_t c3)
{
    uint32_t q[4] = {a, c1, c2, c3};
    sst_face(b, 4, q);
}

void sst_tri(sst_builder *b, uint32_t a, uint32_t c1, uint32_t c2)
{
    uint32_t t[3] = {a, c1, c2};
    sst_face(b, 3, t);
}

void sst_finish(sst_builder *b, ss_mesh *m)
{
    ss_error err;
    if (ss_mesh_alloc(m, b->nv, b->nf, b->nc, &err) != SS_OK) {
        fprintf(stderr, "shapes: ss_mesh_alloc: %s\n", err.message);
        abort();
    }
    memcpy(m->positions, b->pos, (size_t)b->nv * 3 * sizeof(double));
    memcpy(m->face_verts, b->fv, (size_t)b->nc * sizeof(uint32_t));
    m->face_start[0] = 0;
    for (uint32_t f = 0; f < b->nf; f++)
        m->face_start[f + 1] = m->face_start[f] + b->fs[f];
    free(b->pos);
    free(b->fv);
    free(b->fs);
    memset(b, 0, sizeof *b);
}

void sst_sharp_edge(ss_mesh *m, uint32_t a, uint32_t b, float s)
{
    size_t nc = m->face_start[m->num_faces];
    if (!m->edge_sharpness && !(m->edge_sharpness = calloc(nc, sizeof *m->edge_sharpness)))
        abort();
    int found = 0;
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f], e = m->face_start[f + 1]; c < e; c++) {
            uint32_t u = m->face_verts[c], w = m->face_verts[c + 1 < e ? c + 1 : m->face_start[f]];
            if ((u == a && w == b) || (u == b && w == a))
                m->edge_sharpness[c] = s, found = 1;
        }
    if (!found) {
        fprintf(stderr, "shapes: (%u,%u) is not an edge\n", a, b);
        abort();
    }
}

void sst_sharp_vertex(ss_mesh *m, uint32_t v, float s)
{
    if (!m->vertex_sharpness && !(m->vertex_sharpness = calloc(m->num_vertices, sizeof *m->vertex_sharpness)))
        abort();
    m->vertex_sharpness[v] = s;
}

/* Turn every face so that its Newell normal points away from (cx,cy,cz):
 * correct winding for shapes star-shaped about that point. */
static void orient_outward(sst_builder *b, double cx, double cy, double cz)
{
    uint32_t start = 0;
    for (uint32_t f = 0; f < b->nf; f++) {
        uint32_t n = b->fs[f], *v = b->fv + start;
        double nx = 0, ny = 0, nz = 0, mx = 0, my = 0, mz = 0;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = b->pos + 3 * v[i], *q = b->pos + 3 * v[(i + 1) % n];
            nx += (p[1] - q[1]) * (p[2] + q[2]);
            ny += (p[2] - q[2]) * (p[0] + q[0]);
            nz += (p[0] - q[0]) * (p[1] + q[1]);
            mx += p[0] / n;
            my += p[1] / n;
            mz += p[2] / n;
        }
        if (nx * (mx - cx) + ny * (my - cy) + nz * (mz - cz) < 0)
            for (uint32_t i = 0, j = n - 1; i < j; i++, j--) {
                uint32_t t = v[i];
                v[i] = v[j];
                v[j] = t;
            }
        start += n;
    }
}

/* Move every coordinate by up to amp (deterministic). */
static void jitter(sst_builder *b, uint64_t seed, double amp)
{
    for (uint32_t i = 0; i < 3 * b->nv; i++)
        b->pos[i] += amp * sst_noise(seed, i);
}

/* Replace every quad (a,b,c,d) by triangles; the diagonal alternates with
 * `alternate` set, else always a-c. Other faces are kept. */
static void triangulate(sst_builder *b, int alternate)
{
    sst_builder t = {0};
    t.pos = b->pos;
    t.nv = b->nv;
    t.cap_v = b->cap_v;
    uint32_t start = 0;
    for (uint32_t f = 0; f < b->nf; f++) {
        const uint32_t *v = b->fv + start;
        if (b->fs[f] == 4) {
            if (alternate && (f & 1)) {
                sst_tri(&t, v[0], v[1], v[3]);
                sst_tri(&t, v[1], v[2], v[3]);
            } else {
                sst_tri(&t, v[0], v[1], v[2]);
                sst_tri(&t, v[0], v[2], v[3]);
            }
        } else
            sst_face(&t, b->fs[f], v);
        start += b->fs[f];
    }
    free(b->fv);
    free(b->fs);
    *b = t;
}

/* ---- grids -------------------------------------------------------------- */

static void grid_into(sst_builder *b, int nx, int ny, int triangles)
{
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++)
            sst_vert(b, i, j, 0);
    const uint32_t w = (uint32_t)nx + 1;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            uint32_t a = (uint32_t)j * w + (uint32_t)i, c = a + 1, d = a + w + 1, e = a + w;
            if (triangles) {
                sst_tri(b, a, c, d);
                sst_tri(b, a, d, e);
            } else
                sst_quad(b, a, c, d, e);
        }
}

void sst_grid(ss_mesh *m, int nx, int ny, int triangles)
{
    sst_builder b = {0};
    grid_into(&b, nx, ny, triangles);
    sst_finish(&b, m);
}

/* Bend a flat grid into a non-planar sheet. */
static void wave(sst_builder *b, double amp)
{
    for (uint32_t i = 0; i < b->nv; i++) {
        double *p = b->pos + 3 * i;
        p[2] += amp * (sin(0.9 * p[0]) * cos(0.7 * p[1]) + 0.1 * p[0]);
    }
}

static void quad_grid_5x4(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 5, 4, 0);
    wave(&b, 0.5);
    sst_finish(&b, m);
}

static void quad_grid_8x8_jitter(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 8, 8, 0);
    jitter(&b, 11, 0.2);
    sst_finish(&b, m);
}

static void quad_grid_1x1(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 1, 1, 0);
    b.pos[2] = 0.3; /* one corner lifted: a non-planar single quad */
    sst_finish(&b, m);
}

static void tri_grid_6x5(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 6, 5, 1);
    wave(&b, 0.4);
    sst_finish(&b, m);
}

static void tri_grid_7x7_jitter(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 7, 7, 1);
    jitter(&b, 12, 0.2);
    sst_finish(&b, m);
}

/* Triangle grid with alternating diagonals: interior valences 4 and 8. */
static void tri_grid_alt_6x6(ss_mesh *m)
{
    sst_builder b = {0};
    grid_into(&b, 6, 6, 0);
    triangulate(&b, 1);
    wave(&b, 0.3);
    sst_finish(&b, m);
}

/* Quad grid with three quads split by a diagonal: the diagonal's two ends
 * get valence 5 and share an edge (adjacent extraordinary vertices). */
static void grid_diag_split(ss_mesh *m)
{
    sst_builder b = {0};
    const int n = 6;
    const uint32_t w = n + 1;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++)
            sst_vert(&b, i, j, 0.1 * sst_noise(13, (uint64_t)(j * w + i)));
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * w + i), c = a + 1, d = a + w + 1, e = a + w;
            if ((i == 2 && j == 2) || (i == 3 && j == 3))
                sst_tri(&b, a, c, d), sst_tri(&b, a, d, e);
            else if (i == 4 && j == 1)
                sst_tri(&b, a, c, e), sst_tri(&b, c, d, e);
            else
                sst_quad(&b, a, c, d, e);
        }
    sst_finish(&b, m);
}

/* Quad grid whose cell (2,2) is split into two quads (a,b,c,v), (a,v,c,d)
 * by an inner vertex v: an interior vertex of valence 2 next to two of
 * valence 5. */
static void grid_valence2(ss_mesh *m)
{
    sst_builder b = {0};
    const int n = 5;
    const uint32_t w = n + 1;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++)
            sst_vert(&b, i, j, 0.2 * cos(0.9 * i) * sin(0.7 * j));
    uint32_t v = sst_vert(&b, 2.6, 2.4, 0.3);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * w + i), c = a + 1, d = a + w + 1, e = a + w;
            if (i == 2 && j == 2) {
                sst_quad(&b, a, c, d, v);
                sst_quad(&b, a, v, d, e);
            } else
                sst_quad(&b, a, c, d, e);
        }
    sst_finish(&b, m);
}

/* Quad grid with two pairs of neighbouring quads merged into hexagons: the
 * merged edge's ends become interior valence-3 vertices sharing a face. */
static void grid_hexagon_merge(ss_mesh *m)
{
    sst_builder b = {0};
    const int n = 6;
    const uint32_t w = n + 1;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++)
            sst_vert(&b, i, j, 0.3 * sin(0.8 * i) * sin(0.6 * j));
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * w + i), c = a + 1, d = a + w + 1, e = a + w;
            if (j == 2 && i == 1) { /* cells (1,2),(2,2) -> one hexagon */
                uint32_t h[6] = {a, c, c + 1, d + 1, d, e};
                sst_face(&b, 6, h);
            } else if (j == 2 && i == 2)
                continue;
            else if (i == 4 && j == 3) { /* cells (4,3),(4,4) stacked -> hexagon */
                uint32_t h[6] = {a, c, d, d + w, e + w, e};
                sst_face(&b, 6, h);
            } else if (i == 4 && j == 4)
                continue;
            else
                sst_quad(&b, a, c, d, e);
        }
    sst_finish(&b, m);
}

/* ---- convex solids -------------------------------------------------------- */

static void cube_into(sst_builder *b)
{
    for (int v = 0; v < 8; v++)
        sst_vert(b, (v & 1) ? 1 : -1, (v & 2) ? 1 : -1, (v & 4) ? 1 : -1);
    sst_quad(b, 0, 2, 3, 1);
    sst_quad(b, 4, 5, 7, 6);
    sst_quad(b, 0, 1, 5, 4);
    sst_quad(b, 2, 6, 7, 3);
    sst_quad(b, 0, 4, 6, 2);
    sst_quad(b, 1, 3, 7, 5);
    orient_outward(b, 0, 0, 0);
}

static void cube(ss_mesh *m)
{
    sst_builder b = {0};
    cube_into(&b);
    sst_finish(&b, m);
}

static void cube_jitter(ss_mesh *m)
{
    sst_builder b = {0};
    cube_into(&b);
    jitter(&b, 21, 0.25);
    sst_finish(&b, m);
}

/* Cube with each face split into four triangles around its centre
 * (valences 4 and 6): a closed all-triangle mesh for Loop. */
static void cube_tri4(ss_mesh *m)
{
    sst_builder b = {0};
    cube_into(&b);
    sst_builder t = {0};
    for (uint32_t i = 0; i < b.nv; i++)
        sst_vert(&t, b.pos[3 * i], b.pos[3 * i + 1], b.pos[3 * i + 2]);
    for (uint32_t f = 0; f < b.nf; f++) {
        const uint32_t *v = b.fv + 4 * f;
        double c[3] = {0, 0, 0};
        for (int k = 0; k < 4; k++)
            for (int d = 0; d < 3; d++)
                c[d] += 0.25 * b.pos[3 * v[k] + d];
        uint32_t ci = sst_vert(&t, c[0], c[1], c[2]);
        for (int k = 0; k < 4; k++)
            sst_tri(&t, v[k], v[(k + 1) % 4], ci);
    }
    sst_builder tmp = b;
    free(tmp.pos), free(tmp.fv), free(tmp.fs);
    jitter(&t, 22, 0.05);
    sst_finish(&t, m);
}

/* Prism over a regular n-gon, both caps n-gons. */
static void prism_into(sst_builder *b, int n, int split_bottom)
{
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n;
        sst_vert(b, cos(a), sin(a), -0.7);
    }
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n;
        sst_vert(b, cos(a), sin(a), 0.7);
    }
    uint32_t cap[16] = {0};
    for (int i = 0; i < n; i++)
        cap[i] = (uint32_t)(n + i);
    sst_face(b, (uint32_t)n, cap);
    if (split_bottom) { /* a quad and an (n-2)-gon */
        uint32_t q[4] = {0, 1, 2, 3}, r[16] = {0};
        sst_face(b, 4, q);
        int k = 0;
        for (int i = 3; i <= n; i++)
            r[k++] = (uint32_t)(i % n);
        sst_face(b, (uint32_t)k, r);
    } else {
        for (int i = 0; i < n; i++)
            cap[i] = (uint32_t)i;
        sst_face(b, (uint32_t)n, cap);
    }
    for (int i = 0; i < n; i++) {
        uint32_t j = (uint32_t)((i + 1) % n);
        sst_quad(b, (uint32_t)i, j, (uint32_t)n + j, (uint32_t)(n + i));
    }
    orient_outward(b, 0, 0, 0);
}

static void prism_5(ss_mesh *m)
{
    sst_builder b = {0};
    prism_into(&b, 5, 0);
    sst_finish(&b, m);
}

static void prism_7_split(ss_mesh *m)
{
    sst_builder b = {0};
    prism_into(&b, 7, 1);
    jitter(&b, 31, 0.05);
    sst_finish(&b, m);
}

static void prism_8(ss_mesh *m)
{
    sst_builder b = {0};
    prism_into(&b, 8, 0);
    jitter(&b, 32, 0.08);
    sst_finish(&b, m);
}

static void prism_10(ss_mesh *m)
{
    sst_builder b = {0};
    prism_into(&b, 10, 0);
    sst_finish(&b, m);
}

static void prism_10_split_jitter(ss_mesh *m)
{
    sst_builder b = {0};
    prism_into(&b, 10, 1);
    jitter(&b, 33, 0.1);
    sst_finish(&b, m);
}

/* Closed quad surface with two valence-n poles: top fan of quads
 * (c, s_i, m_i, s_{i+1}) and a bottom fan rotated by half a step
 * (c', m_i, s_{i+1}, m_{i+1}), so every ring vertex has valence 3 and is
 * adjacent to a pole (n = 3 is the cube). */
static void quad_bipyramid(ss_mesh *m, int n, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t c = sst_vert(&b, 0, 0, 1), c2 = sst_vert(&b, 0, 0, -1);
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n, h = 2 * PI * (i + 0.5) / n;
        sst_vert(&b, cos(a), sin(a), 0.25);
        sst_vert(&b, cos(h), sin(h), -0.25);
    }
#define S(i) (2u + 2u * (uint32_t)((i) % n))
#define M(i) (3u + 2u * (uint32_t)((i) % n))
    for (int i = 0; i < n; i++) {
        sst_quad(&b, c, S(i), M(i), S(i + 1));
        sst_quad(&b, c2, M(i), S(i + 1), M(i + 1));
    }
#undef S
#undef M
    orient_outward(&b, 0, 0, 0);
    if (seed)
        jitter(&b, seed, 0.05);
    sst_finish(&b, m);
}
/* Every valence 3..16 (odd ones jittered). */
#define VALENCES(X) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15) X(16)
#define QB(n) static void quad_bipyramid_##n(ss_mesh *m) { quad_bipyramid(m, n, (n & 1) ? 40 + n : 0); }
VALENCES(QB)
QB(64)
#undef QB

/* Closed triangle bipyramid: two valence-n poles, equator valence 4. */
static void tri_bipyramid(ss_mesh *m, int n, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t top = sst_vert(&b, 0, 0, 1.2), bot = sst_vert(&b, 0, 0, -0.9);
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n;
        sst_vert(&b, cos(a), sin(a), 0.1 * cos(3 * a));
    }
    for (int i = 0; i < n; i++) {
        uint32_t p = 2u + (uint32_t)i, q = 2u + (uint32_t)((i + 1) % n);
        sst_tri(&b, top, p, q);
        sst_tri(&b, bot, q, p);
    }
    orient_outward(&b, 0, 0, 0);
    if (seed)
        jitter(&b, seed, 0.03);
    sst_finish(&b, m);
}
#define TB(n) static void tri_bipyramid_##n(ss_mesh *m) { tri_bipyramid(m, n, (n & 1) ? 0 : 50 + n); }
VALENCES(TB)
#undef TB
static void tri_bipyramid_64(ss_mesh *m) { tri_bipyramid(m, 64, 0); }

static void tetrahedron(ss_mesh *m)
{
    sst_builder b = {0};
    sst_vert(&b, 1, 1, 1);
    sst_vert(&b, 1, -1, -1);
    sst_vert(&b, -1, 1, -1);
    sst_vert(&b, -1, -1, 1);
    sst_tri(&b, 0, 1, 2);
    sst_tri(&b, 0, 1, 3);
    sst_tri(&b, 0, 2, 3);
    sst_tri(&b, 1, 2, 3);
    orient_outward(&b, 0, 0, 0);
    sst_finish(&b, m);
}

static void octahedron(ss_mesh *m)
{
    sst_builder b = {0};
    static const double p[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 6; i++)
        sst_vert(&b, p[i][0], p[i][1], p[i][2]);
    for (int x = 0; x < 2; x++)
        for (int y = 2; y < 4; y++)
            for (int z = 4; z < 6; z++)
                sst_tri(&b, (uint32_t)x, (uint32_t)y, (uint32_t)z);
    orient_outward(&b, 0, 0, 0);
    jitter(&b, 61, 0.05);
    sst_finish(&b, m);
}

static void icosahedron(ss_mesh *m)
{
    sst_builder b = {0};
    const double g = (1 + sqrt(5.0)) / 2;
    for (int s = 0; s < 4; s++) {
        double u = (s & 1) ? 1 : -1, w = (s & 2) ? g : -g;
        sst_vert(&b, 0, u, w);
        sst_vert(&b, u, w, 0);
        sst_vert(&b, w, 0, u);
    }
    /* Faces: every triple of mutually adjacent vertices (edge length 2). */
    for (uint32_t i = 0; i < 12; i++)
        for (uint32_t j = i + 1; j < 12; j++)
            for (uint32_t k = j + 1; k < 12; k++) {
                const double *a = b.pos + 3 * i, *c = b.pos + 3 * j, *d = b.pos + 3 * k;
                double ac = 0, ad = 0, cd = 0;
                for (int t = 0; t < 3; t++) {
                    ac += (a[t] - c[t]) * (a[t] - c[t]);
                    ad += (a[t] - d[t]) * (a[t] - d[t]);
                    cd += (c[t] - d[t]) * (c[t] - d[t]);
                }
                if (fabs(ac - 4) < 1e-9 && fabs(ad - 4) < 1e-9 && fabs(cd - 4) < 1e-9)
                    sst_tri(&b, i, j, k);
            }
    orient_outward(&b, 0, 0, 0);
    sst_finish(&b, m);
}

/* UV sphere whose poles are rings of n triangles (a triangle-ringed pole of
 * valence n in an otherwise quad mesh); `rings` latitude rings. */
static void uv_sphere(ss_mesh *m, int n, int rings, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t north = sst_vert(&b, 0, 0, 1), south = sst_vert(&b, 0, 0, -1);
    for (int r = 1; r <= rings; r++) {
        double t = PI * r / (rings + 1);
        for (int i = 0; i < n; i++) {
            double a = 2 * PI * i / n;
            sst_vert(&b, sin(t) * cos(a), sin(t) * sin(a), cos(t));
        }
    }
#define R(r, i) (2u + (uint32_t)((r) - 1) * (uint32_t)n + (uint32_t)((i) % n))
    for (int i = 0; i < n; i++) {
        sst_tri(&b, north, R(1, i), R(1, i + 1));
        sst_tri(&b, south, R(rings, i), R(rings, i + 1));
        for (int r = 1; r < rings; r++)
            sst_quad(&b, R(r, i), R(r + 1, i), R(r + 1, i + 1), R(r, i + 1));
    }
#undef R
    orient_outward(&b, 0, 0, 0);
    if (seed)
        jitter(&b, seed, 0.04);
    sst_finish(&b, m);
}
static void uv_sphere_pole5(ss_mesh *m) { uv_sphere(m, 5, 3, 0); }
static void uv_sphere_pole8(ss_mesh *m) { uv_sphere(m, 8, 4, 71); }
static void uv_sphere_pole13(ss_mesh *m) { uv_sphere(m, 13, 3, 72); }
/* Fully triangulated (alternating diagonals): poles of valence 6 and 10
 * among valences 5 and 7, all triangles. */
static void uv_sphere_tri(ss_mesh *m)
{
    ss_mesh q = {0};
    uv_sphere(&q, 10, 4, 73);
    sst_builder b = {0};
    for (uint32_t v = 0; v < q.num_vertices; v++)
        sst_vert(&b, q.positions[3 * v], q.positions[3 * v + 1], q.positions[3 * v + 2]);
    for (uint32_t f = 0; f < q.num_faces; f++)
        sst_face(&b, q.face_start[f + 1] - q.face_start[f], q.face_verts + q.face_start[f]);
    ss_mesh_free(&q);
    triangulate(&b, 1);
    sst_finish(&b, m);
}

/* ---- open disks ------------------------------------------------------------- */

/* Disk of n quads (c, s_i, m_i, s_{i+1}) around an interior vertex of
 * valence n; the boundary alternates regular boundary vertices s_i and
 * corners m_i (one face each). */
static void quad_fan(ss_mesh *m, int n, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t c = sst_vert(&b, 0, 0, 0.2);
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n, h = 2 * PI * (i + 0.5) / n;
        sst_vert(&b, cos(a), sin(a), 0.1 * sin(2 * a));
        sst_vert(&b, 1.3 * cos(h), 1.3 * sin(h), 0.1 * cos(3 * h));
    }
    for (int i = 0; i < n; i++)
        sst_quad(&b, c, 1u + 2u * (uint32_t)i, 2u + 2u * (uint32_t)i,
                 1u + 2u * (uint32_t)((i + 1) % n));
    if (seed)
        jitter(&b, seed, 0.02);
    sst_finish(&b, m);
}
static void quad_fan_3(ss_mesh *m) { quad_fan(m, 3, 81); }
static void quad_fan_5(ss_mesh *m) { quad_fan(m, 5, 0); }
static void quad_fan_7(ss_mesh *m) { quad_fan(m, 7, 82); }
static void quad_fan_10(ss_mesh *m) { quad_fan(m, 10, 0); }
static void quad_fan_13(ss_mesh *m) { quad_fan(m, 13, 83); }
static void quad_fan_16(ss_mesh *m) { quad_fan(m, 16, 0); }
static void quad_fan_64(ss_mesh *m) { quad_fan(m, 64, 0); }

/* Disk of n triangles around an interior vertex of valence n. */
static void tri_fan(ss_mesh *m, int n, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t c = sst_vert(&b, 0, 0, 0.3);
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n;
        sst_vert(&b, cos(a), sin(a), 0.1 * sin(3 * a));
    }
    for (int i = 0; i < n; i++)
        sst_tri(&b, c, 1u + (uint32_t)i, 1u + (uint32_t)((i + 1) % n));
    if (seed)
        jitter(&b, seed, 0.01);
    sst_finish(&b, m);
}
static void tri_fan_4(ss_mesh *m) { tri_fan(m, 4, 91); }
static void tri_fan_7(ss_mesh *m) { tri_fan(m, 7, 0); }
static void tri_fan_12(ss_mesh *m) { tri_fan(m, 12, 92); }
static void tri_fan_64(ss_mesh *m) { tri_fan(m, 64, 0); }

/* Half disk: k faces around a boundary vertex (boundary valence k + 1),
 * quads (c, s_i, m_i, s_{i+1}) or triangles (c, s_i, s_{i+1}). */
static void half_fan(ss_mesh *m, int k, int triangles, uint64_t seed)
{
    sst_builder b = {0};
    uint32_t c = sst_vert(&b, 0, 0, 0);
    const double span = PI * (0.4 + 0.25 * k) / (1 + 0.25 * k); /* opening angle < 2 pi */
    for (int i = 0; i <= k; i++) {
        double a = span * i / k;
        sst_vert(&b, cos(a), sin(a), 0.15 * sin(2.0 * a));
        if (!triangles && i < k) {
            double h = span * (i + 0.5) / k;
            sst_vert(&b, 1.4 * cos(h), 1.4 * sin(h), 0.1);
        }
    }
    for (int i = 0; i < k; i++) {
        if (triangles)
            sst_tri(&b, c, 1u + (uint32_t)i, 2u + (uint32_t)i);
        else
            sst_quad(&b, c, 1u + 2u * (uint32_t)i, 2u + 2u * (uint32_t)i, 3u + 2u * (uint32_t)i);
    }
    if (seed)
        jitter(&b, seed, 0.02);
    sst_finish(&b, m);
}
static void half_fan_quad_3(ss_mesh *m) { half_fan(m, 3, 0, 101); }
static void half_fan_quad_4(ss_mesh *m) { half_fan(m, 4, 0, 0); }
static void half_fan_quad_6(ss_mesh *m) { half_fan(m, 6, 0, 102); }
static void half_fan_tri_1(ss_mesh *m) { half_fan(m, 1, 1, 0); }
static void half_fan_tri_2(ss_mesh *m) { half_fan(m, 2, 1, 103); }
static void half_fan_tri_4(ss_mesh *m) { half_fan(m, 4, 1, 0); }
static void half_fan_tri_6(ss_mesh *m) { half_fan(m, 6, 1, 104); }

/* A regular n-gon ringed by n quads: an open disk with one n-gon face. */
static void ngon_ring(ss_mesh *m, int n, uint64_t seed)
{
    sst_builder b = {0};
    for (int i = 0; i < n; i++) {
        double a = 2 * PI * i / n;
        sst_vert(&b, cos(a), sin(a), 0.2);
        sst_vert(&b, 2 * cos(a), 2 * sin(a), 0.2 * cos(2 * a));
    }
    uint32_t in[16] = {0};
    for (int i = 0; i < n; i++)
        in[i] = 2u * (uint32_t)i;
    sst_face(&b, (uint32_t)n, in);
    for (int i = 0; i < n; i++) {
        uint32_t j = (uint32_t)((i + 1) % n);
        sst_quad(&b, 2u * (uint32_t)i, 2u * (uint32_t)i + 1, 2u * j + 1, 2u * j);
    }
    if (seed)
        jitter(&b, seed, 0.05);
    sst_finish(&b, m);
}
static void ngon_ring_3(ss_mesh *m) { ngon_ring(m, 3, 0); }
static void ngon_ring_6(ss_mesh *m) { ngon_ring(m, 6, 111); }
static void ngon_ring_9(ss_mesh *m) { ngon_ring(m, 9, 0); }
static void single_decagon(ss_mesh *m)
{
    sst_builder b = {0};
    uint32_t v[10];
    for (int i = 0; i < 10; i++) {
        double a = 2 * PI * i / 10;
        v[i] = sst_vert(&b, cos(a), sin(a), 0.3 * cos(2 * a));
    }
    sst_face(&b, 10, v);
    sst_finish(&b, m);
}

/* ---- tori ----------------------------------------------------------------- */

/* Parametric torus of nu x nv quads (all valence 4); triangulated with one
 * diagonal direction it is the regular three-direction lattice (valence 6). */
static void torus_into(sst_builder *b, int nu, int nv)
{
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nu; i++) {
            double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
            sst_vert(b, (2 + 0.7 * cos(v)) * cos(u), (2 + 0.7 * cos(v)) * sin(u), 0.7 * sin(v));
        }
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nu; i++) {
            uint32_t i1 = (uint32_t)((i + 1) % nu), j1 = (uint32_t)((j + 1) % nv);
            uint32_t ui = (uint32_t)i, uj = (uint32_t)j, w = (uint32_t)nu;
            sst_quad(b, uj * w + ui, uj * w + i1, j1 * w + i1, j1 * w + ui);
        }
}

static void torus_quad(ss_mesh *m)
{
    sst_builder b = {0};
    torus_into(&b, 8, 6);
    jitter(&b, 121, 0.05);
    sst_finish(&b, m);
}

static void torus_tri_alt(ss_mesh *m)
{
    sst_builder b = {0};
    torus_into(&b, 8, 6);
    triangulate(&b, 1);
    sst_finish(&b, m);
}

static void torus_tri(ss_mesh *m)
{
    sst_builder b = {0};
    torus_into(&b, 9, 6);
    triangulate(&b, 0);
    jitter(&b, 122, 0.04);
    sst_finish(&b, m);
}

/* Closed plate of thickness 1 over a (2g+1) x 3 grid of unit cells with g
 * one-cell holes at (2i+1, 1): a genus-g quad surface (valences 3, 4, 5). */
static void plate_torus_into(sst_builder *b, int g)
{
    const int W = 2 * g + 1, H = 3;
    const uint32_t w = (uint32_t)W + 1, top = 0, bot = w * (uint32_t)(H + 1);
    for (int s = 0; s < 2; s++)
        for (int j = 0; j <= H; j++)
            for (int i = 0; i <= W; i++)
                sst_vert(b, i, j, s ? -0.5 : 0.5);
#define SOLID(i, j) ((i) >= 0 && (i) < W && (j) >= 0 && (j) < H && !((j) == 1 && ((i) & 1)))
#define V(i, j) ((uint32_t)(j) * w + (uint32_t)(i))
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            if (!SOLID(i, j))
                continue;
            uint32_t c[4] = {V(i, j), V(i + 1, j), V(i + 1, j + 1), V(i, j + 1)};
            sst_quad(b, top + c[0], top + c[1], top + c[2], top + c[3]);
            sst_quad(b, bot + c[3], bot + c[2], bot + c[1], bot + c[0]);
            /* walls on the cell's edges p->q (counter-clockwise) facing a non-solid cell */
            static const int di[4] = {0, 1, 0, -1}, dj[4] = {-1, 0, 1, 0};
            for (int e = 0; e < 4; e++) {
                if (SOLID(i + di[e], j + dj[e]))
                    continue;
                uint32_t p = c[e], q = c[(e + 1) % 4];
                sst_quad(b, top + q, top + p, bot + p, bot + q);
            }
        }
#undef SOLID
#undef V
}

static void plate_torus(ss_mesh *m, int g, int triangles, uint64_t seed)
{
    sst_builder b = {0};
    plate_torus_into(&b, g);
    if (triangles)
        triangulate(&b, 1);
    jitter(&b, seed, 0.1);
    sst_finish(&b, m);
}
static void plate_torus_g1(ss_mesh *m) { plate_torus(m, 1, 0, 131); }
static void plate_torus_g2(ss_mesh *m) { plate_torus(m, 2, 0, 132); }
static void plate_torus_g3(ss_mesh *m) { plate_torus(m, 3, 0, 133); }
static void plate_torus_g1_tri(ss_mesh *m) { plate_torus(m, 1, 1, 134); }
static void plate_torus_g2_tri(ss_mesh *m) { plate_torus(m, 2, 1, 135); }
static void plate_torus_g3_tri(ss_mesh *m) { plate_torus(m, 3, 1, 136); }

/* ---- the table --------------------------------------------------------------- */

#define BOTH (SST_CATMARK | SST_LOOP)
const ss_test_shape ss_test_shapes[] = {
    {"cube", SST_CATMARK, 1, cube},
    {"cube_jitter", SST_CATMARK, 1, cube_jitter},
    {"cube_tri4", BOTH, 1, cube_tri4},
    {"quad_1x1", SST_CATMARK, 0, quad_grid_1x1},
    {"quad_grid_5x4", SST_CATMARK, 0, quad_grid_5x4},
    {"quad_grid_8x8_jitter", SST_CATMARK, 0, quad_grid_8x8_jitter},
    {"tri_grid_6x5", BOTH, 0, tri_grid_6x5},
    {"tri_grid_7x7_jitter", BOTH, 0, tri_grid_7x7_jitter},
    {"tri_grid_alt_6x6", BOTH, 0, tri_grid_alt_6x6},
    {"grid_diag_split", SST_CATMARK, 0, grid_diag_split},
    {"grid_valence2", SST_CATMARK, 0, grid_valence2},
    {"grid_hexagon_merge", SST_CATMARK, 0, grid_hexagon_merge},
    {"prism_5", SST_CATMARK, 1, prism_5},
    {"prism_7_split", SST_CATMARK, 1, prism_7_split},
    {"prism_8", SST_CATMARK, 1, prism_8},
    {"prism_10", SST_CATMARK, 1, prism_10},
    {"prism_10_split_jitter", SST_CATMARK, 1, prism_10_split_jitter},
    {"ngon_ring_3", SST_CATMARK, 0, ngon_ring_3},
    {"ngon_ring_6", SST_CATMARK, 0, ngon_ring_6},
    {"ngon_ring_9", SST_CATMARK, 0, ngon_ring_9},
    {"single_decagon", SST_CATMARK, 0, single_decagon},
#define QB(n) {"quad_bipyramid_" #n, SST_CATMARK, 1, quad_bipyramid_##n},
    VALENCES(QB)
#undef QB
    {"quad_bipyramid_64", SST_CATMARK, 1, quad_bipyramid_64},
    {"quad_fan_3", SST_CATMARK, 0, quad_fan_3},
    {"quad_fan_5", SST_CATMARK, 0, quad_fan_5},
    {"quad_fan_7", SST_CATMARK, 0, quad_fan_7},
    {"quad_fan_10", SST_CATMARK, 0, quad_fan_10},
    {"quad_fan_13", SST_CATMARK, 0, quad_fan_13},
    {"quad_fan_16", SST_CATMARK, 0, quad_fan_16},
    {"quad_fan_64", SST_CATMARK, 0, quad_fan_64},
    {"tri_fan_4", BOTH, 0, tri_fan_4},
    {"tri_fan_7", BOTH, 0, tri_fan_7},
    {"tri_fan_12", BOTH, 0, tri_fan_12},
    {"tri_fan_64", BOTH, 0, tri_fan_64},
#define TB(n) {"tri_bipyramid_" #n, BOTH, 1, tri_bipyramid_##n},
    VALENCES(TB)
#undef TB
    {"tri_bipyramid_64", BOTH, 1, tri_bipyramid_64},
    {"tetrahedron", BOTH, 1, tetrahedron},
    {"octahedron", BOTH, 1, octahedron},
    {"icosahedron", BOTH, 1, icosahedron},
    {"half_fan_quad_3", SST_CATMARK, 0, half_fan_quad_3},
    {"half_fan_quad_4", SST_CATMARK, 0, half_fan_quad_4},
    {"half_fan_quad_6", SST_CATMARK, 0, half_fan_quad_6},
    {"half_fan_tri_1", BOTH, 0, half_fan_tri_1},
    {"half_fan_tri_2", BOTH, 0, half_fan_tri_2},
    {"half_fan_tri_4", BOTH, 0, half_fan_tri_4},
    {"half_fan_tri_6", BOTH, 0, half_fan_tri_6},
    {"uv_sphere_pole5", SST_CATMARK, 1, uv_sphere_pole5},
    {"uv_sphere_pole8", SST_CATMARK, 1, uv_sphere_pole8},
    {"uv_sphere_pole13", SST_CATMARK, 1, uv_sphere_pole13},
    {"uv_sphere_tri", BOTH, 1, uv_sphere_tri},
    {"torus_quad", SST_CATMARK, 1, torus_quad},
    {"torus_tri", BOTH, 1, torus_tri},
    {"torus_tri_alt", BOTH, 1, torus_tri_alt},
    {"plate_torus_g1", SST_CATMARK, 1, plate_torus_g1},
    {"plate_torus_g2", SST_CATMARK, 1, plate_torus_g2},
    {"plate_torus_g3", SST_CATMARK, 1, plate_torus_g3},
    {"plate_torus_g1_tri", BOTH, 1, plate_torus_g1_tri},
    {"plate_torus_g2_tri", BOTH, 1, plate_torus_g2_tri},
    {"plate_torus_g3_tri", BOTH, 1, plate_torus_g3_tri},
};
const size_t ss_test_num_shapes = sizeof ss_test_shapes / sizeof ss_test_shapes[0];

/* ---- OBJ writer --------------------------------------------------------- */

int sst_write_obj(const ss_mesh *m, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (uint32_t v = 0; v < m->num_vertices; v++) {
        const double *p = m->positions + 3 * (size_t)v;
        fprintf(f, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    for (uint32_t fc = 0; fc < m->num_faces; fc++) {
        fputc('f', f);
        for (uint32_t c = m->face_start[fc]; c < m->face_start[fc + 1]; c++)
            fprintf(f, " %u", m->face_verts[c] + 1u);
        fputc('\n', f);
    }
    /* sharpness as OpenSubdiv's shape files tag it (0-based vertices); an
     * interior edge is written from both faces, which OpenSubdiv takes once */
    for (uint32_t fc = 0; m->edge_sharpness && fc < m->num_faces; fc++)
        for (uint32_t c = m->face_start[fc], e = m->face_start[fc + 1]; c < e; c++)
            if (m->edge_sharpness[c] > 0)
                fprintf(f, "t crease 2/1/0 %u %u %.9g\n", m->face_verts[c], m->face_verts[c + 1 < e ? c + 1 : m->face_start[fc]],
                        (double)m->edge_sharpness[c]);
    for (uint32_t v = 0; m->vertex_sharpness && v < m->num_vertices; v++)
        if (m->vertex_sharpness[v] > 0) fprintf(f, "t corner 1/1/0 %u %.9g\n", v, (double)m->vertex_sharpness[v]);
    if (m->crease_method == SS_CREASE_CHAIKIN) fprintf(f, "t creasemethod 0/0/1 chaikin\n");
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return -1;
    return 0;
}
