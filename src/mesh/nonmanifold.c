/* Non-manifold input as OpenSubdiv's Vtr takes it, made manifold by
 * splitting (ss_validate_options.split_nonmanifold in subshade/mesh.h).
 *
 * OpenSubdiv (Far::TopologyRefinerFactory, "sharpen non-manifold
 * features") makes every edge with more than two faces infinitely sharp,
 * and every vertex whose faces do not form one manifold fan (several fans,
 * or a non-manifold edge at it) an infinitely sharp corner - except on an
 * interior non-manifold crease: exactly two non-manifold edges, no boundary
 * edge and more faces than edges (a fin), where the crease rule of those two
 * edges applies.  Infinitely sharp edges cut the masks: an edge point is the
 * midpoint, a corner stays, a crease point sees only its two crease
 * neighbours.  So giving each fan of such a vertex its own copy (the fan's
 * open ends become boundary edges, which are infinitely sharp), marking the
 * non-manifold edges infinitely sharp and the sharpened vertices' copies
 * infinitely sharp corners gives every refined and limit point OpenSubdiv's
 * value; copies of one vertex stay coincident at every level. */
#include "validate_internal.h"

#include <stdlib.h>
#include <string.h>

uint32_t ss_vfind(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) { parent[x] = parent[parent[x]]; x = parent[x]; }
    return x;
}

void ss_vunite(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = ss_vfind(parent, a);
    b = ss_vfind(parent, b);
    if (a != b) parent[a < b ? b : a] = a < b ? a : b;
}

enum { LEAD_NM = 1 };                              /* per corner: its leading edge is non-manifold */
enum { TAG_SEMI = 1, TAG_INF = 2 };                /* per vertex: sharpness tags on its other edges */

typedef struct vstat {
    uint32_t edges, faces;  /* distinct incident edges, corners */
    uint32_t nm_end[2];     /* the far ends of its first two non-manifold edges */
    uint8_t nm, bound, fans, tags; /* counts saturate at 255 (only 0, 1, 2, more matter) */
} vstat;

static void inc8(uint8_t *x) { if (*x < 255) ++*x; }

typedef struct work {
    uint32_t *parent, *newv, *face_of;
    uint8_t *lead;
    vstat *vs;
    uint8_t *ends, *endmask; /* per fan root: open ends seen, which crease neighbours they reach */
    uint8_t *seen;           /* per vertex: its first fan is placed */
} work;

static void work_free(work *k)
{
    free(k->parent), free(k->newv), free(k->face_of), free(k->lead);
    free(k->vs), free(k->ends), free(k->endmask), free(k->seen);
}

/* Does OpenSubdiv keep the crease rule at non-manifold vertex v (a fin's
 * line) instead of sharpening it? */
static int nm_crease(const vstat *s)
{
    return s->nm == 2 && s->bound == 0 && s->faces > s->edges;
}

static ss_result place_error(ss_error *err, ss_result r, const ss_mesh *m, uint32_t v, const char *what)
{
    return ss_error_set(err, r, "%s%svertex %u: %s", m->source_name ? m->source_name : "",
                        m->source_name ? ": " : "", v, what);
}

ss_result ss_mesh_split_fans(ss_mesh *m, const ss_vhalf *h, size_t nc, int *split, ss_warnings *w, ss_error *err)
{
    uint32_t nv = m->num_vertices;
    work k = { 0 };
    *split = 0;
    k.parent = malloc((nc ? nc : 1) * sizeof *k.parent);
    k.newv = malloc((nc ? nc : 1) * sizeof *k.newv);
    k.face_of = malloc((nc ? nc : 1) * sizeof *k.face_of);
    k.lead = calloc(nc ? nc : 1, 1);
    k.ends = calloc(nc ? nc : 1, 1);
    k.endmask = calloc(nc ? nc : 1, 1);
    k.vs = calloc(nv, sizeof *k.vs);
    k.seen = calloc(nv, 1);
    ss_result r = SS_OK;
    if (!k.parent || !k.newv || !k.face_of || !k.lead || !k.ends || !k.endmask || !k.vs || !k.seen) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory splitting the mesh's non-manifold vertices");
        goto done;
    }
    for (size_t c = 0; c < nc; c++) k.parent[c] = (uint32_t)c;
    for (size_t i = 0; i < nc; i++) k.face_of[h[i].corner] = h[i].face;
    /* Edges one run of equal keys each: two faces join their fans (across
     * a->b in f and b->a in g the corners at a are c_f and next(c_g)). */
    uint32_t nm_edges = 0;
    for (size_t i = 0, j; i < nc; i = j) {
        for (j = i + 1; j < nc && h[j].key == h[i].key; j++) {}
        uint32_t a = (uint32_t)(h[i].key >> 32), b = (uint32_t)h[i].key;
        float tag = 0;
        for (size_t x = i; x < j; x++)
            if (m->edge_sharpness && m->edge_sharpness[h[x].corner] > tag) tag = m->edge_sharpness[h[x].corner];
        uint32_t ends[2] = { a, b };
        for (int s = 0; s < 2; s++) {
            vstat *vs = &k.vs[ends[s]];
            vs->edges++;
            if (j - i == 1) inc8(&vs->bound);
            if (j - i > 2) {
                if (vs->nm < 2) vs->nm_end[vs->nm] = ends[1 - s];
                inc8(&vs->nm);
            } else if (tag > 0) vs->tags |= tag >= SS_INFINITELY_SHARP ? TAG_INF : TAG_SEMI;
        }
        if (j - i == 2) {
            uint32_t cf = h[i].corner, cg = h[i + 1].corner;
            ss_vunite(k.parent, cf, ss_vnext(m, h[i + 1].face, cg));
            ss_vunite(k.parent, ss_vnext(m, h[i].face, cf), cg);
        } else if (j - i > 2) {
            nm_edges++;
            for (size_t x = i; x < j; x++) k.lead[h[x].corner] |= LEAD_NM;
        }
    }
    for (uint32_t c = 0; c < nc; c++) {
        vstat *vs = &k.vs[m->face_verts[c]];
        vs->faces++;
        if (ss_vfind(k.parent, c) == c) inc8(&vs->fans);
    }
    uint32_t nm_verts = 0;
    for (uint32_t v = 0; v < nv; v++) nm_verts += k.vs[v].fans > 1 || k.vs[v].nm > 0;
    if (!nm_edges && !nm_verts) goto done;

    /* A fin's line keeps the crease rule: each copy must then see exactly
     * its two crease edges as its open ends, or its rule would differ. */
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = m->face_verts[c];
        const vstat *vs = &k.vs[v];
        if (!nm_crease(vs) || (vs->tags & TAG_INF)) continue;
        uint32_t f = k.face_of[c], root = ss_vfind(k.parent, c);
        uint32_t nb[2] = { m->face_verts[ss_vnext(m, f, c)], m->face_verts[ss_vprev(m, f, c)] };
        int open[2] = { k.lead[c] & LEAD_NM, k.lead[ss_vprev(m, f, c)] & LEAD_NM };
        for (int s = 0; s < 2; s++)
            if (open[s]) {
                if (k.ends[root] < 255) k.ends[root]++;
                k.endmask[root] |= (uint8_t)((nb[s] == vs->nm_end[0]) | (nb[s] == vs->nm_end[1]) << 1);
            }
    }
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = m->face_verts[c];
        const vstat *vs = &k.vs[v];
        if (!nm_crease(vs) || (vs->tags & TAG_INF) || ss_vfind(k.parent, c) != c) continue;
        if (vs->tags & TAG_SEMI) {
            r = place_error(err, SS_ERR_UNSUPPORTED, m, v,
                            "a non-manifold crease (a fin's line) with semi-sharp edges at it is not supported");
            goto done;
        }
        if (k.ends[c] != 2 || k.endmask[c] != 3) {
            r = place_error(err, SS_ERR_UNSUPPORTED, m, v,
                            "a non-manifold crease whose fans do not each run from one crease edge to the "
                            "other is not supported");
            goto done;
        }
    }

    /* A vertex's first fan (by first corner) keeps its index; the others
     * get new vertices after the last, in the order of their first corner. */
    uint64_t next = nv;
    for (uint32_t c = 0; c < nc; c++) {
        if (ss_vfind(k.parent, c) != c) continue;
        uint32_t v = m->face_verts[c];
        if (!k.seen[v]) { k.seen[v] = 1; k.newv[c] = v; }
        else k.newv[c] = (uint32_t)(next < SS_MAX_INDEX ? next : SS_MAX_INDEX), next++;
    }
    if (next > SS_MAX_INDEX) {
        r = ss_error_set(err, SS_ERR_LIMIT, "splitting the non-manifold vertices would give more than %u vertices",
                         SS_MAX_INDEX);
        goto done;
    }
    uint32_t nv2 = (uint32_t)next;
    double *pos = realloc(m->positions, 3 * (size_t)nv2 * sizeof *pos);
    if (pos) m->positions = pos;
    float *vsh = pos ? realloc(m->vertex_sharpness, (size_t)nv2 * sizeof *vsh) : NULL;
    if (vsh) {
        if (!m->vertex_sharpness) memset(vsh, 0, (size_t)nv * sizeof *vsh);
        m->vertex_sharpness = vsh;
    }
    float *esh = vsh ? (m->edge_sharpness ? m->edge_sharpness : calloc(nc ? nc : 1, sizeof *esh)) : NULL;
    if (!esh) {
        r = ss_error_set(err, SS_ERR_NOMEM, "out of memory splitting the mesh's non-manifold vertices");
        goto done;
    }
    m->edge_sharpness = esh;
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t root = ss_vfind(k.parent, c), v = m->face_verts[c], nvx = k.newv[root];
        if (nvx >= nv && root == c) {
            memcpy(m->positions + 3 * (size_t)nvx, m->positions + 3 * (size_t)v, 3 * sizeof(double));
            vsh[nvx] = vsh[v];
        }
        if (k.lead[c] & LEAD_NM) esh[c] = SS_INFINITELY_SHARP;
    }
    /* Sharpen before renumbering: the stats are per original vertex. */
    for (uint32_t c = 0; c < nc; c++) {
        uint32_t v = m->face_verts[c];
        const vstat *vs = &k.vs[v];
        if ((vs->fans > 1 || vs->nm > 0) && (!nm_crease(vs) || (vs->tags & TAG_INF)))
            vsh[k.newv[ss_vfind(k.parent, c)]] = SS_INFINITELY_SHARP;
    }
    for (uint32_t c = 0; c < nc; c++) m->face_verts[c] = k.newv[ss_vfind(k.parent, c)];
    m->num_vertices = nv2;
    *split = 1;
    ss_warn(w, "non-manifold: %u edges with more than two faces made infinitely sharp, %u vertices split into "
               "one per fan (%u new), sharpened as OpenSubdiv does",
            nm_edges, nm_verts, nv2 - nv);
done:
    work_free(&k);
    return r;
}
