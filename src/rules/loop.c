/* Loop rules [Loo87] with boundaries as OpenSubdiv specifies them
 * (sdc/loopScheme.h).  Formulas only; see rules.h for conventions. */
#include "rules.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void clear(ss_mask *m, int ne)
{
    m->vertex = 0.0;
    m->num_edges = ne;
    m->num_faces = 0;
    for (int i = 0; i < ne; i++) m->edge[i] = 0.0;
}

/* Loop's beta for valence k: (5/8 - (3/8 + 1/4 cos(2 pi/k))^2) / k. */
static double loop_beta(int k)
{
    double c = 0.375 + 0.25 * cos(2.0 * M_PI / (double)k);
    return (0.625 - c * c) / (double)k;
}

void ss_loop_vertex_mask(const ss_hood *h, ss_mask *m)
{
    int k = h->num_edges;
    if (h->sharp_corner) {
        clear(m, 0);
        m->vertex = 1.0;
    } else if (h->boundary) {
        clear(m, k);
        m->vertex = 0.75;
        m->edge[0] = m->edge[k - 1] = 0.125;
    } else {
        clear(m, k);
        double w = (k == 6) ? 0.0625 : loop_beta(k);
        m->vertex = (k == 6) ? 0.625 : 1.0 - w * (double)k;
        for (int i = 0; i < k; i++) m->edge[i] = w;
    }
}

void ss_loop_edge_mask(int boundary, double vertex[2], double opposite[2])
{
    if (boundary) {
        vertex[0] = vertex[1] = 0.5;
        opposite[0] = opposite[1] = 0.0;
    } else {
        vertex[0] = vertex[1] = 0.375;
        opposite[0] = opposite[1] = 0.125;
    }
}

static void corner_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges;
    clear(pos, 0);
    pos->vertex = 1.0;
    clear(tu, k);
    clear(tv, k);
    tu->vertex = -3.0;
    tu->edge[0] = 3.0;
    tv->vertex = -3.0;
    tv->edge[1] = 3.0;
}

/* Boundary vertex: the boundary curve is a cubic B-spline (1/6, 2/3, 1/6);
 * the cross tangent follows OpenSubdiv's choice of the half-disk formula
 * (Loop, Schaefer) with the regular valence-4 and low-valence special cases,
 * oriented into the surface. */
static void crease_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges;
    clear(pos, k);
    pos->vertex = 4.0 / 6.0;
    pos->edge[0] = pos->edge[k - 1] = 1.0 / 6.0;

    clear(tu, k);
    tu->edge[0] = 1.5;
    tu->edge[k - 1] = -1.5;

    clear(tv, k);
    int interior = k - 2;
    if (interior == 2) {
        const double r3 = 1.73205080756887729352;
        tv->vertex = -r3;
        tv->edge[0] = tv->edge[k - 1] = -0.5 * r3;
        tv->edge[1] = tv->edge[2] = r3;
    } else if (interior > 2) {
        double theta = M_PI / (double)(interior + 1);
        tv->edge[0] = tv->edge[k - 1] = -3.0 * sin(theta);
        double coef = -6.0 * (cos(theta) - 1.0);
        for (int i = 1; i <= interior; i++) tv->edge[i] = coef * sin(i * theta);
    } else if (interior == 1) {
        tv->vertex = -3.0;
        tv->edge[1] = 3.0;
    } else {
        tv->vertex = -6.0;
        tv->edge[0] = tv->edge[1] = 3.0;
    }
}

/* Interior vertex: position (1 - k chi) v + chi sum e_i with
 * chi = 1 / (k + 3 / (8 beta)); tangents sum cos(2 pi i/k) e_i and
 * sum sin(2 pi i/k) e_i [Loo87; Hoppe et al. 1994]. */
static void smooth_limit(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    int k = h->num_edges;
    clear(pos, k);
    clear(tu, k);
    clear(tv, k);
    if (k == 6) {
        const double r3h = 0.5 * 1.73205080756887729352;
        static const double c6[6] = { 1.0, 0.5, -0.5, -1.0, -0.5, 0.5 };
        static const double s6[6] = { 0.0, 1.0, 1.0, 0.0, -1.0, -1.0 };
        pos->vertex = 0.5;
        for (int i = 0; i < 6; i++) {
            pos->edge[i] = 1.0 / 12.0;
            tu->edge[i] = c6[i];
            tv->edge[i] = s6[i] * r3h;
        }
        return;
    }
    double chi = 1.0 / ((double)k + 3.0 / (8.0 * loop_beta(k)));
    pos->vertex = 1.0 - chi * (double)k;
    double alpha = 2.0 * M_PI / (double)k;
    for (int i = 0; i < k; i++) {
        pos->edge[i] = chi;
        tu->edge[i] = cos(alpha * i);
        tv->edge[i] = sin(alpha * i);
    }
}

void ss_loop_limit_masks(const ss_hood *h, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    if (h->sharp_corner || (!h->boundary && h->num_edges == 2))
        corner_limit(h, pos, tu, tv);
    else if (h->boundary)
        crease_limit(h, pos, tu, tv);
    else
        smooth_limit(h, pos, tu, tv);
}
