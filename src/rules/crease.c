/* Sharpness semantics of OpenSubdiv's Sdc (see crease.h). */
#include "crease.h"

float ss_crease_corner_vertex(float tagged, ss_boundary boundary)
{
    return boundary == SS_BOUNDARY_CORNER ? SS_INFINITELY_SHARP : tagged;
}

ss_vertex_rule ss_crease_vertex_rule(float vertex_sharpness, int sharp_edges)
{
    if (ss_crease_is_sharp(vertex_sharpness) || sharp_edges > 2) return SS_RULE_CORNER;
    static const ss_vertex_rule by_count[3] = { SS_RULE_SMOOTH, SS_RULE_DART, SS_RULE_CREASE };
    return by_count[sharp_edges < 0 ? 0 : sharp_edges];
}

ss_vertex_rule ss_crease_rule_of(float vertex_sharpness, int k, const float *edges)
{
    int n = 0;
    for (int i = 0; i < k; i++) n += ss_crease_is_sharp(edges[i]);
    return ss_crease_vertex_rule(vertex_sharpness, n);
}

float ss_crease_decrement(float s)
{
    if (!ss_crease_is_sharp(s)) return 0.0f;
    if (ss_crease_is_infinite(s)) return SS_INFINITELY_SHARP;
    return s > 1.0f ? s - 1.0f : 0.0f;
}

float ss_crease_child_edge(ss_crease_method method, float s, int k, const float *around)
{
    if (method == SS_CREASE_UNIFORM || k < 2) return ss_crease_decrement(s);
    if (!ss_crease_is_sharp(s)) return 0.0f;
    if (ss_crease_is_infinite(s)) return SS_INFINITELY_SHARP;
    float sum = 0.0f;
    int n = 0;
    for (int i = 0; i < k; i++)
        if (ss_crease_is_sharp(around[i]) && !ss_crease_is_infinite(around[i])) sum += around[i], n++;
    if (n > 1) s = 0.75f * s + 0.25f * ((sum - s) / (float)(n - 1)); /* Chaikin's 3/4, 1/4 */
    s -= 1.0f;
    return s > 0.0f ? s : 0.0f;
}

/* The weight of the parent's rule where sharpness decays to 0 in this step:
 * the mean of the decaying values, at most 1 (Sdc's
 * ComputeFractionalWeightAtVertex). */
static float fraction(const ss_crease_hood *c, int k)
{
    int n = 0;
    float w = 0.0f;
    if (ss_crease_is_sharp(c->vertex) && !ss_crease_is_sharp(c->child_vertex)) n = 1, w = c->vertex;
    for (int i = 0; i < k; i++)
        if (ss_crease_is_sharp(c->edge[i]) && !ss_crease_is_sharp(c->child_edge[i])) n++, w += c->edge[i];
    if (!n) return 0.0f;
    w /= (float)n;
    return w > 1.0f ? 1.0f : w;
}

void ss_crease_ends(int k, const float *edges, int *a, int *b)
{
    *a = 0, *b = k - 1;
    while (*a < k - 1 && !ss_crease_is_sharp(edges[*a])) ++*a;
    while (*b > 0 && !ss_crease_is_sharp(edges[*b])) --*b;
}

/* The mask of one rule over the full layout (k edges, h's faces). */
static void rule_mask(int cc, const ss_hood *h, ss_vertex_rule r, const float *edges, ss_mask *m)
{
    int k = h->num_edges;
    if (r == SS_RULE_SMOOTH || r == SS_RULE_DART) {
        ss_hood smooth = *h; /* only interior vertices have fewer than two sharp edges */
        if (cc) ss_catmark_vertex_mask(&smooth, m);
        else ss_loop_vertex_mask(&smooth, m);
        return;
    }
    ss_mask_clear(m, k, cc ? h->num_faces : 0);
    if (r == SS_RULE_CORNER) {
        m->vertex = 1.0;
        return;
    }
    int a, b;
    ss_crease_ends(k, edges, &a, &b);
    m->vertex = 0.75;
    m->edge[a] = 0.125;
    m->edge[b] = 0.125;
}

void ss_crease_vertex_mask(int cc, const ss_hood *h, const ss_crease_hood *c, ss_mask *m, ss_mask *child_scratch)
{
    int k = h->num_edges;
    ss_vertex_rule pr = ss_crease_rule_of(c->vertex, k, c->edge);
    rule_mask(cc, h, pr, c->edge, m);
    if (pr == SS_RULE_SMOOTH || pr == SS_RULE_DART) return;
    ss_vertex_rule cr = ss_crease_rule_of(c->child_vertex, k, c->child_edge);
    if (cr == pr) return;
    ss_mask *cm = child_scratch;
    rule_mask(cc, h, cr, c->child_edge, cm);
    double pw = fraction(c, k), cw = 1.0 - pw;
    m->vertex = pw * m->vertex + cw * cm->vertex;
    int ne = m->num_edges > cm->num_edges ? m->num_edges : cm->num_edges;
    int nf = m->num_faces > cm->num_faces ? m->num_faces : cm->num_faces;
    for (int i = 0; i < ne; i++)
        m->edge[i] = pw * (i < m->num_edges ? m->edge[i] : 0.0) + cw * (i < cm->num_edges ? cm->edge[i] : 0.0);
    for (int i = 0; i < nf; i++)
        m->face[i] = pw * (i < m->num_faces ? m->face[i] : 0.0) + cw * (i < cm->num_faces ? cm->face[i] : 0.0);
    m->num_edges = ne;
    m->num_faces = nf;
}

void ss_crease_edge_mask(int cc, float s, ss_vertex_rule child_rule, double vertex[2], double face[2])
{
    if (cc) ss_catmark_edge_mask(0, vertex, face);
    else ss_loop_edge_mask(0, vertex, face);
    if (!ss_crease_is_sharp(s)) return;
    if (child_rule == SS_RULE_CREASE) {
        vertex[0] = vertex[1] = 0.5;
        face[0] = face[1] = 0.0;
        return;
    }
    double pw = s, cw = 1.0 - pw; /* the parent's sharpness, as Sdc takes it */
    for (int i = 0; i < 2; i++) {
        vertex[i] = pw * 0.5 + cw * vertex[i];
        face[i] *= cw;
    }
}

void ss_crease_limit_masks(int cc, const ss_hood *h, ss_vertex_rule rule, int a, int b, ss_mask *pos, ss_mask *tu,
                           ss_mask *tv, ss_mask span[3])
{
    ss_hood sh = *h;
    if (rule == SS_RULE_CORNER) {
        sh.sharp_corner = 1;
        if (cc) ss_catmark_limit_masks(&sh, pos, tu, tv);
        else ss_loop_limit_masks(&sh, pos, tu, tv);
        return;
    }
    /* the span a .. b seen as a boundary vertex's ring: its crease masks */
    sh.num_edges = b - a + 1;
    sh.num_faces = b - a;
    sh.boundary = 1;
    sh.sharp_corner = 0;
    if (cc) ss_catmark_limit_masks(&sh, &span[0], &span[1], &span[2]);
    else ss_loop_limit_masks(&sh, &span[0], &span[1], &span[2]);
    ss_mask *full[3] = { pos, tu, tv };
    int nf = cc ? h->num_faces : 0;
    for (int m = 0; m < 3; m++) {
        ss_mask_clear(full[m], h->num_edges, nf);
        full[m]->vertex = span[m].vertex;
        for (int i = 0; i < span[m].num_edges; i++) full[m]->edge[a + i] = span[m].edge[i];
        for (int i = 0; cc && i < span[m].num_faces; i++) full[m]->face[a + i] = span[m].face[i];
    }
}
