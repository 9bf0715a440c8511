/* Shapes for the shading tests (see shade_shapes.h). */
#include "shade_shapes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SHS_PI 3.14159265358979323846

typedef struct shs_b {
    double *pos;
    uint32_t nv, cap_v;
    uint32_t *fv, nc, cap_c;
    uint32_t *fs, nf, cap_f;
} shs_b;

static void *grow(void *p, uint32_t *cap, uint32_t need, size_t size)
{
    if (need <= *cap) return p;
    uint32_t c = *cap ? *cap : 64;
    while (c < need) c *= 2;
    void *q = realloc(p, (size_t)c * size);
    if (!q) abort();
    *cap = c;
    return q;
}

static uint32_t vert(shs_b *b, double x, double y, double z)
{
    b->pos = grow(b->pos, &b->cap_v, b->nv + 1, 3 * sizeof(double));
    b->pos[3 * b->nv] = x, b->pos[3 * b->nv + 1] = y, b->pos[3 * b->nv + 2] = z;
    return b->nv++;
}

static void face(shs_b *b, uint32_t n, const uint32_t *idx)
{
    b->fv = grow(b->fv, &b->cap_c, b->nc + n, sizeof(uint32_t));
    b->fs = grow(b->fs, &b->cap_f, b->nf + 1, sizeof(uint32_t));
    memcpy(b->fv + b->nc, idx, n * sizeof *idx);
    b->nc += n;
    b->fs[b->nf++] = n;
}

static void quad(shs_b *b, uint32_t a, uint32_t c, uint32_t d, uint32_t e)
{
    uint32_t q[4] = { a, c, d, e };
    face(b, 4, q);
}

static void tri(shs_b *b, uint32_t a, uint32_t c, uint32_t d)
{
    uint32_t t[3] = { a, c, d };
    face(b, 3, t);
}

static void finish(shs_b *b, ss_mesh *m)
{
    if (ss_mesh_alloc(m, b->nv, b->nf, b->nc, NULL) != SS_OK) abort();
    memcpy(m->positions, b->pos, 3 * (size_t)b->nv * sizeof(double));
    memcpy(m->face_verts, b->fv, (size_t)b->nc * sizeof(uint32_t));
    m->face_start[0] = 0;
    for (uint32_t f = 0; f < b->nf; f++) m->face_start[f + 1] = m->face_start[f] + b->fs[f];
    free(b->pos), free(b->fv), free(b->fs);
    memset(b, 0, sizeof *b);
}

/* A smooth height without rotational symmetry about the origin (so every
 * Fourier component of the subdivision matrix is excited). */
static double height(double x, double y)
{
    return 0.35 * sin(1.1 * x + 0.3) * cos(0.8 * y - 0.2) + 0.12 * x * y + 0.07 * x * x - 0.05 * y;
}

void shs_fan(ss_mesh *m, ss_scheme scheme, int sectors, int closed, double open_angle, int rings,
             double wobble)
{
    shs_b b = { 0 };
    int S = sectors, R = rings;
    int spokes = closed ? S : S + 1;
    double total = closed ? 2.0 * SHS_PI : open_angle;
    /* idx[s][a][b]: sector s grid point (a, b) = a dir_s + b dir_(s+1);
     * (a, 0) lies on spoke s, (0, b) on spoke s+1. */
    uint32_t *spoke = malloc(sizeof(uint32_t) * (size_t)spokes * (R + 1));
    uint32_t *inner = malloc(sizeof(uint32_t) * (size_t)S * (R + 1) * (R + 1));
    if (!spoke || !inner) abort();
    uint32_t c = vert(&b, 0, 0, wobble * height(0, 0));
    for (int s = 0; s < spokes; s++) {
        spoke[s * (R + 1)] = c;
        double ang = total * s / S;
        for (int a = 1; a <= R; a++) {
            double x = a * cos(ang), y = a * sin(ang);
            spoke[s * (R + 1) + a] = vert(&b, x, y, wobble * height(x, y));
        }
    }
#define SPOKE(s, a) spoke[((s) % spokes) * (R + 1) + (a)]
#define IN(s, a, bb) inner[((size_t)(s) * (R + 1) + (a)) * (R + 1) + (bb)]
    for (int s = 0; s < S; s++) {
        double a0 = total * s / S, a1 = total * (s + 1) / S;
        for (int a = 0; a <= R; a++)
            for (int bb = 0; bb <= R; bb++) {
                if (scheme == SS_SCHEME_LOOP && a + bb > R) continue;
                if (bb == 0) IN(s, a, bb) = SPOKE(s, a);
                else if (a == 0) IN(s, a, bb) = SPOKE(s + 1, bb);
                else {
                    double x = a * cos(a0) + bb * cos(a1), y = a * sin(a0) + bb * sin(a1);
                    IN(s, a, bb) = vert(&b, x, y, wobble * height(x, y));
                }
            }
        for (int a = 0; a < R; a++)
            for (int bb = 0; bb < R; bb++) {
                if (scheme == SS_SCHEME_CATMARK) {
                    quad(&b, IN(s, a, bb), IN(s, a + 1, bb), IN(s, a + 1, bb + 1), IN(s, a, bb + 1));
                } else if (a + bb < R) {
                    tri(&b, IN(s, a, bb), IN(s, a + 1, bb), IN(s, a, bb + 1));
                    if (a + bb + 2 <= R)
                        tri(&b, IN(s, a + 1, bb), IN(s, a + 1, bb + 1), IN(s, a, bb + 1));
                }
            }
    }
#undef SPOKE
#undef IN
    free(spoke), free(inner);
    finish(&b, m);
}

void shs_pole(ss_mesh *m, int n, int rings, double wobble)
{
    shs_b b = { 0 };
    uint32_t *ring = malloc(sizeof(uint32_t) * (size_t)n * (rings + 1));
    if (!ring) abort();
    uint32_t c = vert(&b, 0, 0, wobble * height(0, 0));
    for (int r = 1; r <= rings + 1; r++)
        for (int i = 0; i < n; i++) {
            /* A slight twist per ring keeps the mesh generic. */
            double ang = 2.0 * SHS_PI * (i + 0.1 * r) / n, x = r * cos(ang), y = r * sin(ang);
            ring[(r - 1) * n + i] = vert(&b, x, y, wobble * height(x, y));
        }
    for (int i = 0; i < n; i++) tri(&b, c, ring[i], ring[(i + 1) % n]);
    for (int r = 0; r < rings; r++)
        for (int i = 0; i < n; i++) {
            int j = (i + 1) % n;
            quad(&b, ring[r * n + i], ring[(r + 1) * n + i], ring[(r + 1) * n + j], ring[r * n + j]);
        }
    free(ring);
    finish(&b, m);
}

/* Lattice points of a closed polyhedron surface, deduplicated by integer
 * coordinates in [-k, k]^3. */
typedef struct lattice {
    int k;
    uint32_t *id;
    shs_b *b;
    double round;
    int l1; /* 1: octahedron (|x|+|y|+|z| = k), 0: cube (max = k) */
} lattice;

static uint32_t lat_vert(lattice *L, int x, int y, int z)
{
    int w = 2 * L->k + 1;
    uint32_t *slot = &L->id[((size_t)(x + L->k) * w + (y + L->k)) * w + (z + L->k)];
    if (*slot != UINT32_MAX) return *slot;
    double p[3] = { (double)x / L->k, (double)y / L->k, (double)z / L->k };
    double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int i = 0; i < 3; i++) p[i] = (1.0 - L->round) * p[i] + L->round * p[i] / r;
    return *slot = vert(L->b, p[0], p[1], p[2]);
}

/* Add a face given lattice corners, wound so its normal points away from
 * the origin (both shapes are star-shaped about it). */
static void lat_face(lattice *L, int n, const int (*c)[3])
{
    uint32_t idx[4];
    double cen[3] = { 0, 0, 0 }, nrm[3] = { 0, 0, 0 };
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) cen[d] += c[i][d];
    for (int i = 0; i < n; i++) {
        const int *p = c[i], *q = c[(i + 1) % n];
        nrm[0] += (double)p[1] * q[2] - (double)p[2] * q[1];
        nrm[1] += (double)p[2] * q[0] - (double)p[0] * q[2];
        nrm[2] += (double)p[0] * q[1] - (double)p[1] * q[0];
    }
    int flip = nrm[0] * cen[0] + nrm[1] * cen[1] + nrm[2] * cen[2] < 0;
    for (int i = 0; i < n; i++) {
        const int *p = c[flip ? n - 1 - i : i];
        idx[i] = lat_vert(L, p[0], p[1], p[2]);
    }
    face(L->b, (uint32_t)n, idx);
}

static void lattice_init(lattice *L, shs_b *b, int k, double round, int l1)
{
    int w = 2 * k + 1;
    L->k = k, L->b = b, L->round = round, L->l1 = l1;
    L->id = malloc(sizeof(uint32_t) * (size_t)w * w * w);
    if (!L->id) abort();
    memset(L->id, 0xff, sizeof(uint32_t) * (size_t)w * w * w);
}

void shs_cube(ss_mesh *m, int k, double round)
{
    shs_b b = { 0 };
    lattice L;
    lattice_init(&L, &b, k, round, 0);
    for (int axis = 0; axis < 3; axis++)
        for (int sign = -1; sign <= 1; sign += 2) {
            int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int i = 0; i < k; i++)
                for (int j = 0; j < k; j++) {
                    /* Lattice step 2 over [-k, k]: k cells per side. */
                    int c[4][3];
                    int du[4] = { 0, 2, 2, 0 }, dv[4] = { 0, 0, 2, 2 };
                    for (int q = 0; q < 4; q++) {
                        c[q][axis] = sign * k;
                        c[q][u] = -k + 2 * i + du[q];
                        c[q][v] = -k + 2 * j + dv[q];
                    }
                    lat_face(&L, 4, (const int (*)[3])c);
                }
        }
    free(L.id);
    finish(&b, m);
}

void shs_octahedron(ss_mesh *m, int k, double round)
{
    shs_b b = { 0 };
    lattice L;
    lattice_init(&L, &b, k, round, 1);
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
            for (int sz = -1; sz <= 1; sz += 2)
                for (int a = 0; a < k; a++)
                    for (int bb = 0; a + bb < k; bb++) {
                        int cidx = k - a - bb; /* a + bb + c = k */
                        int t1[3][3] = { { sx * a, sy * bb, sz * cidx },
                                         { sx * (a + 1), sy * bb, sz * (cidx - 1) },
                                         { sx * a, sy * (bb + 1), sz * (cidx - 1) } };
                        lat_face(&L, 3, (const int (*)[3])t1);
                        if (cidx >= 2) {
                            int t2[3][3] = { { sx * (a + 1), sy * bb, sz * (cidx - 1) },
                                             { sx * (a + 1), sy * (bb + 1), sz * (cidx - 2) },
                                             { sx * a, sy * (bb + 1), sz * (cidx - 1) } };
                            lat_face(&L, 3, (const int (*)[3])t2);
                        }
                    }
    free(L.id);
    finish(&b, m);
}

int shs_write_obj(const ss_mesh *m, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    for (uint32_t v = 0; v < m->num_vertices; v++)
        fprintf(f, "v %.17g %.17g %.17g\n", m->positions[3 * v], m->positions[3 * v + 1],
                m->positions[3 * v + 2]);
    for (uint32_t fc = 0; fc < m->num_faces; fc++) {
        fputc('f', f);
        for (uint32_t i = m->face_start[fc]; i < m->face_start[fc + 1]; i++)
            fprintf(f, " %u", m->face_verts[i] + 1);
        fputc('\n', f);
    }
    return fclose(f) == 0 ? 0 : -1;
}
