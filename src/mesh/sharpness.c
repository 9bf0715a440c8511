/* Edge and vertex sharpness of a level-0 mesh: lookups, OpenSubdiv's vertex
 * rules, sharpening by dihedral angle (see subshade/mesh.h). */
#include "mesh/sharpness.h"
#include "rules/crease.h"
#include "mesh/topology_internal.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int is_boundary_edge(const ss_topology *t, uint32_t e)
{
    return t->edge_faces[2 * e] == SS_NONE || t->edge_faces[2 * e + 1] == SS_NONE;
}

float ss_edge_sharpness(const ss_topology *t, const ss_mesh *m, uint32_t e)
{
    assert(t->edge_corners && "ss_edge_sharpness needs the level-0 topology of m");
    if (!m->edge_sharpness) return 0.0f;
    float s = 0.0f;
    for (int side = 0; side < 2; side++) {
        uint32_t c = t->edge_corners[2 * e + side];
        if (c != SS_NONE && m->edge_sharpness[c] > s) s = m->edge_sharpness[c];
    }
    return s;
}

static float vertex_tag(const ss_mesh *m, uint32_t v)
{
    return m->vertex_sharpness ? m->vertex_sharpness[v] : 0.0f;
}

ss_vertex_rule ss_vertex_rule_at(const ss_topology *t, const ss_mesh *m, ss_boundary boundary, uint32_t v)
{
    uint8_t fl = t->vert_flags[v];
    if (fl & SS_VFLAG_UNUSED) return SS_RULE_SMOOTH;
    float vs = vertex_tag(m, v);
    if (fl & SS_VFLAG_CORNER) vs = ss_crease_corner_vertex(vs, boundary);
    int sharp = 0;
    for (uint32_t i = t->vert_start[v]; i < t->vert_start[v + 1]; i++) {
        uint32_t e = t->vert_edges[i];
        float s = is_boundary_edge(t, e) ? ss_crease_boundary_edge() : ss_edge_sharpness(t, m, e);
        sharp += ss_crease_is_sharp(s);
    }
    return ss_crease_vertex_rule(vs, sharp);
}

/* Newell's area vector of face f. */
static void face_normal(const ss_mesh *m, uint32_t f, double n[3])
{
    uint32_t b = m->face_start[f], k = m->face_start[f + 1] - b;
    n[0] = n[1] = n[2] = 0.0;
    for (uint32_t i = 0; i < k; i++) {
        const double *p = m->positions + 3 * (size_t)m->face_verts[b + i];
        const double *q = m->positions + 3 * (size_t)m->face_verts[b + (i + 1) % k];
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
}

ss_result ss_mesh_sharpen_angle(ss_mesh *m, const ss_topology *t, double degrees, uint32_t *marked, ss_error *err)
{
    if (marked) *marked = 0;
    if (!(degrees >= 0.0 && degrees <= 180.0))
        return ss_error_set(err, SS_ERR_ARG, "sharpen angle must be between 0 and 180 degrees (got %g)", degrees);
    assert(t->edge_corners && "ss_mesh_sharpen_angle needs the level-0 topology of m");
    size_t nc = m->face_start[m->num_faces];
    if (!m->edge_sharpness && !(m->edge_sharpness = calloc(nc ? nc : 1, sizeof *m->edge_sharpness)))
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for the sharpness of %zu corners", nc);
    const double limit = cos(degrees * M_PI / 180.0);
    uint32_t count = 0;
    for (uint32_t e = 0; e < t->num_edges; e++) {
        if (is_boundary_edge(t, e)) continue; /* already infinitely sharp */
        double a[3], b[3];
        face_normal(m, t->edge_faces[2 * e], a);
        face_normal(m, t->edge_faces[2 * e + 1], b);
        double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        if (!(la > 0.0 && lb > 0.0)) continue; /* a degenerate face has no angle */
        /* the dihedral angle exceeds `degrees` where the normals' cosine is below cos(degrees) */
        if ((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb) >= limit) continue;
        for (int side = 0; side < 2; side++) {
            float *s = &m->edge_sharpness[t->edge_corners[2 * e + side]];
            if (*s < SS_INFINITELY_SHARP) *s = SS_INFINITELY_SHARP;
        }
        count++;
    }
    if (marked) *marked = count;
    return SS_OK;
}

void ss_mesh_drop_sharpness(ss_mesh *m)
{
    free(m->edge_sharpness);
    free(m->vertex_sharpness);
    m->edge_sharpness = NULL;
    m->vertex_sharpness = NULL;
    m->crease_method = SS_CREASE_UNIFORM;
}

ss_result ss_topology_take_sharpness(ss_topology *t, const ss_mesh *m, ss_error *err)
{
    t->crease_method = m->crease_method;
    int edges = 0, verts = 0;
    for (uint32_t e = 0; m->edge_sharpness && e < t->num_edges && !edges; e++)
        edges = !is_boundary_edge(t, e) && ss_crease_is_sharp(ss_edge_sharpness(t, m, e));
    for (uint32_t v = 0; m->vertex_sharpness && v < t->num_vertices && !verts; v++)
        verts = ss_crease_is_sharp(m->vertex_sharpness[v]);
    if (edges && !(t->edge_sharpness = malloc(((size_t)t->num_edges + 1) * sizeof *t->edge_sharpness)))
        return ss_error_set(err, SS_ERR_NOMEM, "out of memory for the sharpness of %u edges", t->num_edges);
    for (uint32_t e = 0; edges && e < t->num_edges; e++) t->edge_sharpness[e] = ss_edge_sharpness(t, m, e);
    if (verts) {
        if (!(t->vertex_sharpness = malloc(((size_t)t->num_vertices + 1) * sizeof *t->vertex_sharpness)))
            return ss_error_set(err, SS_ERR_NOMEM, "out of memory for the sharpness of %u vertices", t->num_vertices);
        memcpy(t->vertex_sharpness, m->vertex_sharpness, (size_t)t->num_vertices * sizeof *t->vertex_sharpness);
    }
    return SS_OK;
}

float ss_level_edge(const ss_topology *t, uint32_t e)
{
    if (is_boundary_edge(t, e)) return ss_crease_boundary_edge();
    return t->edge_sharpness ? t->edge_sharpness[e] : 0.0f;
}

float ss_level_vertex(const ss_topology *t, uint32_t v, ss_boundary boundary)
{
    float s = t->vertex_sharpness ? t->vertex_sharpness[v] : 0.0f;
    return (t->vert_flags[v] & SS_VFLAG_CORNER) ? ss_crease_corner_vertex(s, boundary) : s;
}

/* The sharpness of v's ring edges into out (valence entries). */
static uint32_t ring_sharpness(const ss_topology *t, uint32_t v, float *out)
{
    uint32_t rs = t->vert_start[v], k = t->vert_start[v + 1] - rs;
    for (uint32_t i = 0; i < k; i++) out[i] = ss_level_edge(t, t->vert_edges[rs + i]);
    return k;
}

void ss_level_crease_hood(const ss_topology *t, uint32_t v, ss_boundary boundary, float *buf, ss_crease_hood *c)
{
    uint32_t k = ring_sharpness(t, v, buf);
    for (uint32_t i = 0; i < k; i++) buf[k + i] = ss_crease_child_edge(t->crease_method, buf[i], (int)k, buf);
    c->vertex = ss_level_vertex(t, v, boundary);
    c->child_vertex = ss_crease_decrement(c->vertex);
    c->edge = buf;
    c->child_edge = buf + k;
}

/* The child half of edge e at its end x. */
static float child_half(const ss_topology *t, uint32_t e, uint32_t x, float *scratch)
{
    uint32_t k = ring_sharpness(t, x, scratch);
    return ss_crease_child_edge(t->crease_method, ss_level_edge(t, e), (int)k, scratch);
}

ss_vertex_rule ss_level_edge_child_rule(const ss_topology *t, uint32_t e, float *scratch)
{
    int n = ss_crease_is_sharp(child_half(t, e, t->edge_verts[2 * e], scratch)) +
            ss_crease_is_sharp(child_half(t, e, t->edge_verts[2 * e + 1], scratch));
    return ss_crease_vertex_rule(0.0f, n);
}

/* The child edge from child vertex a to child vertex b, or SS_NONE. */
static uint32_t child_edge_between(const ss_topology *c, uint32_t a, uint32_t b)
{
    for (uint32_t i = c->vert_start[b]; i < c->vert_start[b + 1]; i++)
        if (ss_edge_other(c, c->vert_edges[i], b) == a) return c->vert_edges[i];
    return SS_NONE;
}

/* The rule of a vertex against the one its topology alone gives (boundary
 * creases, corners kept sharp): sharpness needs crease or corner limit masks
 * where they differ and the rule is not a dart (darts take smooth masks). */
static int needs_sharp_limit(ss_vertex_rule rule, uint8_t flags, ss_boundary boundary)
{
    ss_vertex_rule plain = !(flags & SS_VFLAG_BOUNDARY) ? SS_RULE_SMOOTH
                           : ((flags & SS_VFLAG_CORNER) && boundary == SS_BOUNDARY_CORNER) ? SS_RULE_CORNER
                                                                                         : SS_RULE_CREASE;
    return rule != plain && rule != SS_RULE_DART;
}

ss_result ss_level_child_sharpness(const ss_topology *t, uint32_t edge_row0, ss_topology *child,
                                   ss_error *err)
{
    child->crease_method = t->crease_method;
    if (!ss_level_is_sharp(t)) return SS_OK;
    float *scratch = malloc((2 * (size_t)ss_topology_max_valence(t, 1) + 1) * sizeof *scratch);
    if (!scratch) return ss_error_set(err, SS_ERR_NOMEM, "out of memory carrying sharpness down a level");
    ss_result r = SS_OK;
    if (!child->vert_start) goto done; /* faces only: its limit reads the sharpness off t */
    for (uint32_t v = 0; t->vertex_sharpness && v < t->num_vertices; v++) {
        float s = ss_crease_decrement(t->vertex_sharpness[v]);
        if (!ss_crease_is_sharp(s)) continue;
        if (!child->vertex_sharpness &&
            !(child->vertex_sharpness = calloc((size_t)child->num_vertices + 1, sizeof *child->vertex_sharpness))) {
            r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for the sharpness of %u vertices", child->num_vertices);
            goto done;
        }
        child->vertex_sharpness[v] = s;
    }
    for (uint32_t e = 0; t->edge_sharpness && e < t->num_edges; e++) {
        if (is_boundary_edge(t, e) || !ss_crease_is_sharp(t->edge_sharpness[e])) continue;
        for (int end = 0; end < 2; end++) {
            uint32_t x = t->edge_verts[2 * e + end];
            float s = child_half(t, e, x, scratch);
            if (!ss_crease_is_sharp(s)) continue;
            if (!child->edge_sharpness &&
                !(child->edge_sharpness = calloc((size_t)child->num_edges + 1, sizeof *child->edge_sharpness))) {
                r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for the sharpness of %u edges", child->num_edges);
                goto done;
            }
            uint32_t ce = child_edge_between(child, x, edge_row0 + e);
            assert(ce != SS_NONE && "a child half of every parent edge");
            child->edge_sharpness[ce] = s;
        }
    }
done:
    free(scratch);
    return r;
}

int ss_level_sharp_limit(const ss_topology *t, uint32_t v, ss_boundary boundary, float *buf, ss_vertex_rule *rule,
                         int *a, int *b)
{
    uint8_t fl = t->vert_flags[v];
    if ((fl & SS_VFLAG_UNUSED) || !ss_level_is_sharp(t)) return 0;
    uint32_t k = ring_sharpness(t, v, buf);
    *rule = ss_crease_rule_of(ss_level_vertex(t, v, boundary), (int)k, buf);
    if (!needs_sharp_limit(*rule, fl, boundary)) return 0;
    ss_crease_ends((int)k, buf, a, b);
    return 1;
}

int ss_level_child_sharp_limit(const ss_topology *t, int cc, ss_boundary boundary, uint32_t cv, const uint8_t *flags,
                               float *buf, ss_vertex_rule *rule, int *a, int *b)
{
    uint32_t nv = t->num_vertices, ev0 = nv + (cc ? t->num_faces : 0);
    if (!ss_level_is_sharp(t) || (flags[cv] & SS_VFLAG_UNUSED) || (cv >= nv && cv < ev0)) return 0;
    if (cv < nv) { /* a vertex point: its ring is its parent's, edge for edge */
        ss_crease_hood c;
        ss_level_crease_hood(t, cv, boundary, buf, &c);
        int k = (int)ss_valence(t, cv);
        *rule = ss_crease_rule_of(c.child_vertex, k, c.child_edge);
        if (!needs_sharp_limit(*rule, flags[cv], boundary)) return 0;
        ss_crease_ends(k, c.child_edge, a, b);
        return 1;
    }
    /* an edge point: a crease where both halves stay sharp; they are its ring edges 1 and
     * k/2 + 1 (child_topology.c), a boundary edge point's what the boundary gives */
    uint32_t e = cv - ev0;
    if (is_boundary_edge(t, e) || ss_level_edge_child_rule(t, e, buf) != SS_RULE_CREASE) return 0;
    *rule = SS_RULE_CREASE;
    *a = 1, *b = cc ? 3 : 4;
    return 1;
}
