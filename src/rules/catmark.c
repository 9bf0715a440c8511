/* Catmull-Clark rules [CC78] with boundaries as OpenSubdiv specifies them
 * (sdc/catmarkScheme.h; boundary edges are infinitely sharp creases, and
 * under SS_BOUNDARY_CORNER a boundary vertex with one face is a sharp
 * corner).  Formulas only; see rules.h for the neighbourhood conventions. */
#include "rules.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void ss_mask_clear(ss_mask *m, int ne, int nf)
{
    m->vertex = 0.0;
    m->num_edges = ne;
    m->num_faces = nf;
    for (int i = 0; i < ne; i++) m->edge[i] = 0.0;
    for (int i = 0; i < nf; i++) m->face[i] = 0.0;
}

void ss_catmark_vertex_mask(const ss_hood *h, ss_mask *m)
{
    int k = h->num_edges;
    if (h->sharp_corner) {              /* corner: the vertex stays */
        ss_mask_clear(m, 0, 0);
        m->vertex = 1.0;
    } else if (h->boundary) {           /* crease rule: cubic B-spline curve */
        ss_mask_clear(m, k, 0);
        m->vertex = 0.75;
        m->edge[0] = 0.125;
        m->edge[k - 1] = 0.125;
    } else {                            /* smooth: (k-2)/k v + 1/k^2 (sum e_i + sum F_i) */
        ss_mask_clear(m, k, k);
        double kk = (double)k;
        m->vertex = (kk - 2.0) / kk;
        double w = 1.0 / (kk * kk);
        for (int i = 0; i < k; i++) m->edge[i] = m->face[i] = w;
    }
}

void ss_catmark_edge_mask(int boundary, double vertex[2], double face[2])
{
    if (boundary) {
        vertex[0] = vertex[1] = 0.5;
        face[0] = face[1] = 0.0;
    } else {
        vertex[0] = vertex[1] = 0.25;
        face[0] = face[1] = 0.25;
    }
}

/* Corner tangents: along the two edges (OpenSubdiv's corner tangent masks). */
static void corner_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges;
    ss_mask_clear(pos, 0, 0);
    pos->vertex = 1.0;
    ss_mask_clear(tu, k, 0);
    ss_mask_clear(tv, k, 0);
    tu->vertex = -1.0;
    tu->edge[0] = 1.0;
    tv->vertex = -1.0;
    tv->edge[1] = 1.0;
}

/* Boundary (crease) vertex: the limit of the boundary curve is the cubic
 * B-spline's 1/6, 2/3, 1/6; the cross tangent is the uniform B-spline one for
 * the regular valence 3 and Biermann, Levin, Zorin (2000) "Piecewise smooth
 * subdivision surfaces with normal control" otherwise, as OpenSubdiv uses. */
static void crease_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges, nf = h->num_faces;
    ss_mask_clear(pos, k, 0);
    pos->vertex = 2.0 / 3.0;
    pos->edge[0] = pos->edge[k - 1] = 1.0 / 6.0;

    ss_mask_clear(tu, k, nf);
    tu->edge[0] = 0.5;
    tu->edge[k - 1] = -0.5;

    ss_mask_clear(tv, k, nf);
    int interior = k - 2; /* interior edges between the two boundary edges */
    if (interior == 1) {
        tv->vertex = -4.0 / 6.0;
        tv->edge[0] = -1.0 / 6.0;
        tv->edge[1] = 4.0 / 6.0;
        tv->edge[2] = -1.0 / 6.0;
        tv->face[0] = 1.0 / 6.0;
        tv->face[1] = 1.0 / 6.0;
    } else if (interior > 1) {
        double n = (double)(interior + 1);
        double theta = M_PI / n;
        double c = cos(theta), s = sin(theta);
        double denom = 1.0 / (n * (3.0 + c));
        double r = (c + 1.0) / s;
        tv->vertex = 4.0 * r * (c - 1.0) * denom;
        tv->edge[0] = tv->edge[k - 1] = -r * (1.0 + 2.0 * c) * denom;
        tv->face[0] = s * denom;
        for (int i = 1; i < interior + 1; i++) {
            double si = sin(i * theta), si1 = sin((i + 1) * theta);
            tv->edge[i] = 4.0 * si * denom;
            tv->face[i] = (si + si1) * denom;
        }
    } else { /* one face: average of the two boundary edges */
        tv->vertex = -6.0;
        tv->edge[0] = 3.0;
        tv->edge[1] = 3.0;
    }
}

/* Interior vertex: position n/(n+5) v + 4/(n(n+5)) sum e_i + 1/(n(n+5)) sum d_i
 * (d_i diagonal vertices) [Halstead, Kass, DeRose 1993]; tangents from the
 * eigenvectors of the subdominant eigenvalue lambda (Stam 1998). */
static void smooth_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges;
    ss_mask_clear(pos, k, k);
    ss_mask_clear(tu, k, k);
    ss_mask_clear(tv, k, k);
    if (k == 4) {
        pos->vertex = 4.0 / 9.0;
        for (int i = 0; i < 4; i++) {
            pos->edge[i] = 1.0 / 9.0;
            pos->face[i] = 1.0 / 36.0;
        }
        static const double e1[4] = { 4, 0, -4, 0 }, f1[4] = { 1, -1, -1, 1 };
        static const double e2[4] = { 0, 4, 0, -4 }, f2[4] = { 1, 1, -1, -1 };
        for (int i = 0; i < 4; i++) {
            tu->edge[i] = e1[i];
            tu->face[i] = f1[i];
            tv->edge[i] = e2[i];
            tv->face[i] = f2[i];
        }
        return;
    }
    double n = (double)k;
    double fw = 1.0 / (n * (n + 5.0));
    double ew = 4.0 * fw;
    pos->vertex = 1.0 - n * (ew + fw);
    for (int i = 0; i < k; i++) {
        pos->edge[i] = ew;
        pos->face[i] = fw;
    }
    double theta = 2.0 * M_PI / n;
    double c = cos(theta), ch = cos(0.5 * theta);
    double lambda = 5.0 / 16.0 + (c + ch * sqrt(2.0 * (9.0 + c))) / 16.0;
    double fscale = 1.0 / (4.0 * lambda - 1.0);
    for (int i = 0; i < k; i++) {
        double ci = cos(i * theta), ci1 = cos((i + 1) * theta);
        tu->edge[i] = 4.0 * ci;
        tu->face[i] = fscale * (ci + ci1);
    }
    /* the second tangent is the first rotated by one ring step */
    for (int i = 0; i < k; i++) {
        int j = (i + k - 1) % k;
        tv->edge[i] = tu->edge[j];
        tv->face[i] = tu->face[j];
    }
}

void ss_catmark_limit_masks(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    if (h->sharp_corner || (!h->boundary && h->num_edges == 2))
        corner_limit(h, pos, tu, tv);
    else if (h->boundary)
        crease_limit(h, pos, tu, tv);
    else
        smooth_limit(h, pos, tu, tv);
}
