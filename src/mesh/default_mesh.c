/* The built-in default mesh: a closed, lathe-like shape with extraordinary
 * vertices of valence 3, 5 and 6 and a triangle-ringed pole, so the main job
 * shows every feature without an input file. */
#include "subshade/mesh.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Layout: pole P (index 0) over six triangles to ring T (1..6), side quads
 * T -> M (7..12) -> B (13..18), one M-B quad split into two triangles (its
 * corners get valence 5), and the bottom hexagon B closed by three quads
 * around a valence-3 centre C (19). */
ss_result ss_default_mesh(ss_mesh *m, ss_error *err)
{
    enum { NV = 20, NT = 6, NQ = 6 + 5 + 3, NS = 2 };
    uint32_t nf = NT + NQ + NS, nc = 3 * NT + 4 * NQ + 3 * NS;
    ss_result r = ss_mesh_alloc(m, NV, nf, nc, err);
    if (r != SS_OK) return r;
    static const double ring_r[3] = { 0.75, 1.0, 0.8 }, ring_z[3] = { 0.75, 0.0, -0.7 };
    double *p = m->positions;
    p[0] = 0.0, p[1] = 0.0, p[2] = 1.25;
    for (int ring = 0; ring < 3; ring++)
        for (int i = 0; i < 6; i++) {
            /* a slight twist and squash per ring keep the shape generic (not symmetric) */
            double a = 2.0 * M_PI * i / 6.0 + 0.12 * ring;
            double *q = p + 3 * (1 + 6 * ring + i);
            q[0] = ring_r[ring] * cos(a) * (1.0 + 0.15 * ring);
            q[1] = ring_r[ring] * sin(a);
            q[2] = ring_z[ring] + 0.05 * cos(3.0 * a);
        }
    p[3 * 19 + 0] = 0.1, p[3 * 19 + 1] = 0.0, p[3 * 19 + 2] = -1.0;
    uint32_t *fs = m->face_start, *fv = m->face_verts, f = 0, c = 0;
#define T(i) (1u + (uint32_t)((i) % 6))
#define M(i) (7u + (uint32_t)((i) % 6))
#define B(i) (13u + (uint32_t)((i) % 6))
    for (int i = 0; i < 6; i++) { /* pole fan, counter-clockwise seen from outside */
        fs[f++] = c;
        fv[c++] = 0, fv[c++] = T(i), fv[c++] = T(i + 1);
    }
    for (int i = 0; i < 6; i++) {
        fs[f++] = c;
        fv[c++] = T(i), fv[c++] = M(i), fv[c++] = M(i + 1), fv[c++] = T(i + 1);
    }
    for (int i = 1; i < 6; i++) {
        fs[f++] = c;
        fv[c++] = M(i), fv[c++] = B(i), fv[c++] = B(i + 1), fv[c++] = M(i + 1);
    }
    fs[f++] = c; /* quad M0 B0 B1 M1 split along M0-B1 */
    fv[c++] = M(0), fv[c++] = B(0), fv[c++] = B(1);
    fs[f++] = c;
    fv[c++] = M(0), fv[c++] = B(1), fv[c++] = M(1);
    for (int i = 0; i < 6; i += 2) { /* bottom: three quads around C */
        fs[f++] = c;
        fv[c++] = 19, fv[c++] = B(i + 2), fv[c++] = B(i + 1), fv[c++] = B(i);
    }
#undef T
#undef M
#undef B
    fs[f] = c;
    return SS_OK;
}
