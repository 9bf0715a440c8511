/* Edge and vertex sharpness of a level-0 mesh: lookups, OpenSubdiv's vertex
 * rules, sharpening by dihedral angle (see subshade/mesh.h). */
#include "mesh/sharpness.h"
#include "rules/crease.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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

/* " (face F, NAME:LINE)" for messages. */
static void face_place(const ss_mesh *m, uint32_t f, char *buf, size_t n)
{
    if (m->face_line && m->face_line[f])
        snprintf(buf, n, " (face %u, %s:%u)", f, m->source_name ? m->source_name : "mesh", m->face_line[f]);
    else
        snprintf(buf, n, " (face %u)", f);
}

ss_result ss_sharpness_unsupported(const ss_topology *t, const ss_mesh *m, ss_boundary boundary, ss_error *err)
{
    const char *why = "sharp and semi-sharp features are not yet applied by subshade's refinement rules; "
                      "drop them (--ignore-sharpness, ss_mesh_drop_sharpness) to refine the smooth surface";
    if (m->edge_sharpness)
        for (uint32_t e = 0; e < t->num_edges; e++) {
            float s = ss_edge_sharpness(t, m, e);
            if (!ss_crease_is_sharp(s) || is_boundary_edge(t, e)) continue;
            char where[160];
            face_place(m, t->edge_faces[2 * e], where, sizeof where);
            return ss_error_set(err, SS_ERR_UNSUPPORTED, "edge (%u,%u)%s has sharpness %g: %s", t->edge_verts[2 * e],
                                t->edge_verts[2 * e + 1], where, (double)s, why);
        }
    if (m->vertex_sharpness)
        for (uint32_t v = 0; v < t->num_vertices; v++) {
            uint8_t fl = t->vert_flags[v];
            if (!ss_crease_is_sharp(m->vertex_sharpness[v]) || (fl & SS_VFLAG_UNUSED) ||
                ((fl & SS_VFLAG_CORNER) && ss_crease_is_infinite(ss_crease_corner_vertex(0.0f, boundary))))
                continue;
            return ss_error_set(err, SS_ERR_UNSUPPORTED, "%s: vertex %u has corner sharpness %g: %s",
                                m->source_name ? m->source_name : "mesh", v, (double)m->vertex_sharpness[v], why);
        }
    return SS_OK;
}
