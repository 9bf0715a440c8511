/* ss_mesh_validate (see subshade/mesh.h).
 *
 * Edges are found by sorting the half-edges (one per face corner) on the
 * key (min vertex, max vertex): a counting sort on the min vertex, then
 * small per-vertex sorts (O(k log k) at a vertex of valence k), so the
 * whole is O(corners log valence) and high valence costs no quadratic loop.
 * On the sorted list:
 *   - a key used by more than two half-edges is a non-manifold edge;
 *   - two half-edges of one key running the same way mean the faces
 *     disagree on orientation (a consistently oriented manifold traverses
 *     each interior edge once in each direction);
 *   - joining, across every interior edge, the two corners at each end
 *     (union-find) groups the corners around each vertex into fans; more
 *     than one fan at a vertex is a non-manifold vertex.
 * The orientation repair labels faces flip/keep by breadth-first search
 * over the face adjacency, per connected component; a contradiction means
 * the component is not orientable (e.g. a Moebius strip).  Of the two
 * consistent orientations a closed component gets the outward one, an open
 * one the one that flips fewer faces. */
#include "validate_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COORD 1e15          /* |x| beyond this is "absurd" (mesh.h) */
#define MAX_UNUSED_LISTED 10    /* unused vertices warned about one by one */

typedef ss_vhalf half;

/* "face 12 (cube.obj:40)", "face 12 (line 40)" or "face 12". */
static const char *face_place(const ss_mesh *m, uint32_t f, char *buf, size_t n)
{
    uint32_t line = m->face_line ? m->face_line[f] : 0;
    if (line && m->source_name) snprintf(buf, n, "face %u (%s:%u)", f, m->source_name, line);
    else if (line) snprintf(buf, n, "face %u (line %u)", f, line);
    else if (m->source_name) snprintf(buf, n, "face %u (%s, face %u)", f, m->source_name, f); /* binary PLY: no lines */
    else snprintf(buf, n, "face %u", f);
    return buf;
}

static uint32_t next_corner(const ss_mesh *m, uint32_t f, uint32_t c)
{
    return c + 1 < m->face_start[f + 1] ? c + 1 : m->face_start[f];
}

static ss_result nomem(ss_error *err)
{
    return ss_error_set(err, SS_ERR_NOMEM, "out of memory validating the mesh");
}

/* ---- 1. faces, indices, coordinates -------------------------------------- */

static ss_result check_faces(const ss_mesh *m, ss_error *err)
{
    const char *src = m->source_name ? m->source_name : "mesh";
    char pl[300];
    if (m->num_vertices == 0 || m->num_faces == 0)
        return ss_error_set(err, SS_ERR_TOPOLOGY, "%s: empty mesh (%u vertices, %u faces)", src,
                            m->num_vertices, m->num_faces);
    if (!m->positions || !m->face_start || !m->face_verts)
        return ss_error_set(err, SS_ERR_ARG, "%s: mesh arrays missing", src);
    if (m->num_vertices > SS_MAX_INDEX || m->num_faces > SS_MAX_INDEX)
        return ss_error_set(err, SS_ERR_LIMIT, "%s: more than %u vertices or faces", src, SS_MAX_INDEX);
    if (m->face_start[0] != 0) return ss_error_set(err, SS_ERR_ARG, "%s: face_start[0] is not 0", src);
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t b = m->face_start[f], e = m->face_start[f + 1];
        if (e < b) return ss_error_set(err, SS_ERR_ARG, "%s: face_start decreases at face %u", src, f);
        if (e - b < 3)
            return ss_error_set(err, SS_ERR_TOPOLOGY, "%s has %u corners (at least 3 needed)",
                                face_place(m, f, pl, sizeof pl), e - b);
        if (e - b > SS_MAX_FACE_SIZE)
            return ss_error_set(err, SS_ERR_LIMIT, "%s has %u corners (limit %u)", face_place(m, f, pl, sizeof pl),
                                e - b, SS_MAX_FACE_SIZE);
    }
    for (uint32_t v = 0; v < m->num_vertices; v++)
        for (int k = 0; k < 3; k++) {
            double x = m->positions[3 * (size_t)v + k];
            if (!isfinite(x)) return ss_error_set(err, SS_ERR_TOPOLOGY, "vertex %u: coordinate %d is not finite", v, k);
            if (fabs(x) > MAX_COORD)
                return ss_error_set(err, SS_ERR_TOPOLOGY, "vertex %u: coordinate %d (%g) is absurd (|x| > 1e15)", v, k, x);
        }
    /* stamp[v] = last face seen using v: a repeat within one face is found
     * in one pass over the corners. */
    uint32_t *stamp = malloc((size_t)m->num_vertices * sizeof *stamp);
    if (!stamp) return nomem(err);
    memset(stamp, 0xff, (size_t)m->num_vertices * sizeof *stamp);
    ss_result r = SS_OK;
    for (uint32_t f = 0; f < m->num_faces && !r; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t v = m->face_verts[c];
            if (v >= m->num_vertices) {
                r = ss_error_set(err, SS_ERR_TOPOLOGY, "%s: corner %u refers to vertex %u (0-based) but the mesh has %u vertices",
                                 face_place(m, f, pl, sizeof pl), c - m->face_start[f], v, m->num_vertices);
                break;
            }
            if (stamp[v] == f) {
                r = ss_error_set(err, SS_ERR_TOPOLOGY, "%s: vertex %u appears twice", face_place(m, f, pl, sizeof pl), v);
                break;
            }
            stamp[v] = f;
            if (m->corner_uvs && (!m->uvs || m->corner_uvs[c] >= m->num_uvs)) {
                r = ss_error_set(err, SS_ERR_TOPOLOGY, "%s: corner %u uses texture coordinate %u (0-based) of %u",
                                 face_place(m, f, pl, sizeof pl), c - m->face_start[f], m->corner_uvs[c], m->num_uvs);
                break;
            }
        }
    free(stamp);
    return r;
}

/* ---- 2. half-edges sorted by edge ---------------------------------------- */

static int cmp_half(const void *a, const void *b)
{
    const half *x = a, *y = b;
    if (x->key != y->key) return x->key < y->key ? -1 : 1;
    return x->corner < y->corner ? -1 : x->corner > y->corner;
}

/* Half-edges sorted by (key, corner): a counting sort on the smaller vertex
 * (one pass, buckets in vertex order), then each bucket by the larger vertex
 * - insertion sort for the usual handful, qsort for a high-valence vertex so
 * no bucket costs more than k log k. */
static half *build_halves(const ss_mesh *m, size_t nc)
{
    uint32_t nv = m->num_vertices;
    half *h = malloc((nc ? nc : 1) * sizeof *h);
    uint32_t *start = calloc((size_t)nv + 1, sizeof *start);
    if (!h || !start) { free(h); free(start); return NULL; }
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t a = m->face_verts[c], b = m->face_verts[next_corner(m, f, c)];
            start[(a < b ? a : b) + 1]++;
        }
    for (uint32_t v = 0; v < nv; v++) start[v + 1] += start[v];
    for (uint32_t f = 0; f < m->num_faces; f++)
        for (uint32_t c = m->face_start[f]; c < m->face_start[f + 1]; c++) {
            uint32_t a = m->face_verts[c], b = m->face_verts[next_corner(m, f, c)];
            uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
            h[start[lo]++] = (half){ ((uint64_t)lo << 32) | hi, c, f };
        }
    /* start[v] is now the end of bucket v (the beginning of bucket v + 1). */
    for (uint32_t v = 0, b = 0; v < nv; b = start[v++]) {
        uint32_t e = start[v], k = e - b;
        if (k > 16) { qsort(h + b, k, sizeof *h, cmp_half); continue; }
        for (uint32_t i = b + 1; i < e; i++) {
            half x = h[i];
            uint32_t j = i;
            for (; j > b && cmp_half(&h[j - 1], &x) > 0; j--) h[j] = h[j - 1];
            h[j] = x;
        }
    }
    free(start);
    return h;
}

/* Does the half-edge run from the smaller to the larger vertex? */
static int forward(const ss_mesh *m, const half *h)
{
    return m->face_verts[h->corner] < m->face_verts[next_corner(m, h->face, h->corner)];
}

/* Non-manifold edges are fatal unless split is set; returns in *same the
 * number of edges whose two half-edges run the same way (fatal too unless
 * fix is set). */
static ss_result check_edges(const ss_mesh *m, const half *h, size_t nc, int fix, int split, size_t *same,
                             ss_error *err)
{
    char p1[300], p2[300], p3[300];
    *same = 0;
    for (size_t i = 0, j; i < nc; i = j) {
        for (j = i + 1; j < nc && h[j].key == h[i].key; j++) {}
        uint32_t a = (uint32_t)(h[i].key >> 32), b = (uint32_t)h[i].key;
        if (j - i > 2 && !split)
            return ss_error_set(err, SS_ERR_TOPOLOGY, "edge (%u,%u) is used by %zu faces (non-manifold): %s, %s, %s%s",
                                a, b, j - i, face_place(m, h[i].face, p1, sizeof p1),
                                face_place(m, h[i + 1].face, p2, sizeof p2), face_place(m, h[i + 2].face, p3, sizeof p3),
                                j - i > 3 ? ", ..." : "");
        if (j - i == 2 && forward(m, &h[i]) == forward(m, &h[i + 1])) {
            if (!fix) {
                uint32_t from = m->face_verts[h[i].corner], to = from == a ? b : a;
                return ss_error_set(err, SS_ERR_TOPOLOGY,
                                    "edge (%u,%u): %s and %s both run %u->%u (inconsistent orientation; "
                                    "the fix-orientation option flips faces to repair this)",
                                    a, b, face_place(m, h[i].face, p1, sizeof p1),
                                    face_place(m, h[i + 1].face, p2, sizeof p2), from, to);
            }
            ++*same;
        }
    }
    return SS_OK;
}

/* ---- 3. orientation repair ----------------------------------------------- */

/* Reverse face f's corners (v0 v1 .. vk-1 -> v0 vk-1 .. v1).  New edge j runs
 * new[j] -> new[j+1] = old[k-j] -> old[k-j-1], old edge k-1-j reversed, so
 * the per-corner edge sharpness moves with it. */
static void flip_face(ss_mesh *m, uint32_t f)
{
    uint32_t b = m->face_start[f], k = m->face_start[f + 1] - b;
    uint32_t *v = m->face_verts + b;
    for (uint32_t i = 1, j = k - 1; i < j; i++, j--) { uint32_t t = v[i]; v[i] = v[j]; v[j] = t; }
    if (m->edge_sharpness) {
        float *s = m->edge_sharpness + b;
        for (uint32_t i = 0, j = k - 1; i < j; i++, j--) { float t = s[i]; s[i] = s[j]; s[j] = t; }
    }
    uint32_t *corner_data[2] = { m->corner_uvs, m->corner_normals }; /* these follow the vertices */
    for (int d = 0; d < 2; d++)
        for (uint32_t *c = corner_data[d] ? corner_data[d] + b : NULL, i = 1, j = k - 1; c && i < j; i++, j--) {
            uint32_t t = c[i]; c[i] = c[j]; c[j] = t;
        }
}

/* Does the edge whose run of sorted half-edges starts at i have exactly two
 * faces (h[i - 1] belongs to another edge)? */
static int two_faces(const half *h, size_t nc, size_t i)
{
    return i + 1 < nc && h[i].key == h[i + 1].key && (i + 2 >= nc || h[i + 2].key != h[i].key) &&
           (i == 0 || h[i - 1].key != h[i].key);
}

typedef struct adj { uint32_t face, corner; uint8_t same; } adj; /* corner: in the face we come from */

/* Six times the volume enclosed by the faces list[0..n) with face f
 * reversed when label[f] is 1 - the divergence theorem with each polygon
 * fanned from its first corner: sum of det(p0, pi, pi+1).  0 when the
 * component has a boundary (a face with fewer neighbours than edges). */
static double component_volume(const ss_mesh *m, const uint32_t *list, size_t n, const uint8_t *label,
                               const uint32_t *adj_start)
{
    double vol = 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t f = list[i], b = m->face_start[f], k = m->face_start[f + 1] - b;
        if (adj_start[f + 1] - adj_start[f] != k) return 0;
        const double *p0 = m->positions + 3 * (size_t)m->face_verts[b];
        double fv = 0;
        for (uint32_t j = 1; j + 1 < k; j++) {
            const double *p = m->positions + 3 * (size_t)m->face_verts[b + j];
            const double *q = m->positions + 3 * (size_t)m->face_verts[b + j + 1];
            fv += p0[0] * (p[1] * q[2] - p[2] * q[1]) - p0[1] * (p[0] * q[2] - p[2] * q[0]) +
                  p0[2] * (p[0] * q[1] - p[1] * q[0]);
        }
        vol += label[f] ? -fv : fv;
    }
    return vol;
}

static ss_result fix_orientation(ss_mesh *m, const half *h, size_t nc, ss_warnings *w, ss_error *err)
{
    uint32_t nf = m->num_faces;
    uint32_t *start = calloc((size_t)nf + 1, sizeof *start);
    uint32_t *queue = malloc((size_t)nf * sizeof *queue);
    uint8_t *label = malloc(nf);
    adj *nb = malloc((nc ? nc : 1) * sizeof *nb);
    ss_result r = SS_OK;
    if (!start || !queue || !label || !nb) { r = nomem(err); goto done; }
    /* Adjacency in CSR form: every interior edge links its two faces (a
     * non-manifold edge links none: orientation does not cross it). */
    for (size_t i = 0; i + 1 < nc; i++)
        if (two_faces(h, nc, i)) { start[h[i].face + 1]++; start[h[i + 1].face + 1]++; i++; }
    for (uint32_t f = 0; f < nf; f++) start[f + 1] += start[f];
    for (size_t i = 0; i + 1 < nc; i++)
        if (two_faces(h, nc, i)) {
            uint8_t same = forward(m, &h[i]) == forward(m, &h[i + 1]);
            nb[start[h[i].face]++] = (adj){ h[i + 1].face, h[i].corner, same };
            nb[start[h[i + 1].face]++] = (adj){ h[i].face, h[i + 1].corner, same };
            i++;
        }
    for (uint32_t f = nf; f > 0; f--) start[f] = start[f - 1];
    start[0] = 0;
    memset(label, 0xff, nf); /* 0xff unvisited, 0 keep, 1 flip */
    size_t flipped = 0, components_changed = 0;
    for (uint32_t seed = 0; seed < nf; seed++) {
        if (label[seed] != 0xff) continue;
        size_t head = 0, tail = 0, nflip = 0;
        label[seed] = 0;
        queue[tail++] = seed;
        while (head < tail) {
            uint32_t f = queue[head++];
            for (uint32_t i = start[f]; i < start[f + 1]; i++) {
                uint8_t want = label[f] ^ nb[i].same;
                uint32_t g = nb[i].face;
                if (label[g] == 0xff) { label[g] = want; nflip += want; queue[tail++] = g; continue; }
                if (label[g] != want) {
                    uint32_t a = m->face_verts[nb[i].corner], b = m->face_verts[next_corner(m, f, nb[i].corner)];
                    char p1[300], p2[300];
                    r = ss_error_set(err, SS_ERR_TOPOLOGY,
                                     "the surface is not orientable (like a Moebius strip): no choice of face "
                                     "orientations agrees across edge (%u,%u) between %s and %s",
                                     a < b ? a : b, a < b ? b : a, face_place(m, f, p1, sizeof p1),
                                     face_place(m, g, p2, sizeof p2));
                    goto done;
                }
            }
        }
        /* A closed component faces outward (positive enclosed volume),
         * also when it was consistent but inward; an open one keeps the
         * orientation of the majority so that the fewest faces change. */
        int invert = 2 * nflip > tail;
        double vol = component_volume(m, queue, tail, label, start);
        if (vol != 0) invert = vol < 0;
        size_t changed = invert ? tail - nflip : nflip;
        for (size_t i = 0; i < tail; i++)
            if (label[queue[i]] ^ invert) flip_face(m, queue[i]);
        flipped += changed;
        components_changed += changed > 0;
    }
    if (flipped)
        ss_warn(w, "orientation repaired: %zu face%s flipped in %zu connected component%s", flipped,
                flipped == 1 ? "" : "s", components_changed, components_changed == 1 ? "" : "s");
done:
    free(start);
    free(queue);
    free(label);
    free(nb);
    return r;
}

/* ---- 4. vertex fans ------------------------------------------------------ */


/* The face holding corner c: the last f with face_start[f] <= c. */
static uint32_t face_of_corner(const ss_mesh *m, uint32_t c)
{
    uint32_t lo = 0, hi = m->num_faces;
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (m->face_start[mid] <= c) lo = mid; else hi = mid;
    }
    return lo;
}

static ss_result check_fans(const ss_mesh *m, const half *h, size_t nc, ss_error *err)
{
    uint32_t *parent = malloc((nc ? nc : 1) * sizeof *parent);
    uint32_t *fans = calloc(m->num_vertices, sizeof *fans);
    ss_result r = SS_OK;
    if (!parent || !fans) { r = nomem(err); goto done; }
    for (size_t c = 0; c < nc; c++) parent[c] = (uint32_t)c;
    /* Across an interior edge a->b (in f) / b->a (in g), the corners at a
     * are c_f and next(c_g); at b, next(c_f) and c_g. */
    for (size_t i = 0; i + 1 < nc; i++)
        if (h[i].key == h[i + 1].key) {
            uint32_t cf = h[i].corner, cg = h[i + 1].corner;
            ss_vunite(parent, cf, next_corner(m, h[i + 1].face, cg));
            ss_vunite(parent, next_corner(m, h[i].face, cf), cg);
            i++;
        }
    /* Unions only join corners of one vertex: roots per vertex = fans.
     * fans[v] holds 1 + the root corner of v's first fan. */
    for (uint32_t c = 0; c < nc; c++)
        if (ss_vfind(parent, c) == c) {
            uint32_t v = m->face_verts[c];
            if (!fans[v]) { fans[v] = c + 1; continue; }
            char p1[300], p2[300];
            r = ss_error_set(err, SS_ERR_TOPOLOGY,
                             "vertex %u is non-manifold: its faces form two or more separate fans "
                             "(%s and %s meet only at it)", v,
                             face_place(m, face_of_corner(m, fans[v] - 1), p1, sizeof p1),
                             face_place(m, face_of_corner(m, c), p2, sizeof p2));
            goto done;
        }
done:
    free(parent);
    free(fans);
    return r;
}

/* ---- 5. unused vertices -------------------------------------------------- */

static ss_result warn_unused(const ss_mesh *m, size_t nc, ss_warnings *w, ss_error *err)
{
    if (!w) return SS_OK;
    uint8_t *used = calloc(m->num_vertices, 1);
    if (!used) return nomem(err);
    for (size_t c = 0; c < nc; c++) used[m->face_verts[c]] = 1;
    size_t unused = 0;
    for (uint32_t v = 0; v < m->num_vertices; v++)
        if (!used[v] && ++unused <= MAX_UNUSED_LISTED) ss_warn(w, "vertex %u is unused (kept)", v);
    if (unused > MAX_UNUSED_LISTED) ss_warn(w, "%zu unused vertices in all (kept)", unused);
    free(used);
    return SS_OK;
}

ss_result ss_mesh_validate(ss_mesh *m, const ss_validate_options *opts, ss_warnings *w, ss_error *err)
{
    int fix = opts && opts->fix_orientation;
    ss_result r = check_faces(m, err);
    if (r) return r;
    size_t nc = m->face_start[m->num_faces];
    half *h = build_halves(m, nc);
    if (!h) return nomem(err);
    size_t same = 0;
    int split = opts && opts->split_nonmanifold, changed = 0;
    r = check_edges(m, h, nc, fix, split, &same, err);
    if (!r && fix) { /* also when consistent: a closed component may face inward */
        r = fix_orientation(m, h, nc, w, err);
        free(h);
        h = r ? NULL : build_halves(m, nc);
        if (!r && !h) r = nomem(err);
        if (!r) r = check_edges(m, h, nc, 0, split, &same, err);
    }
    if (!r && split) r = ss_mesh_split_fans(m, h, nc, &changed, w, err);
    if (!r && changed) { /* the split mesh must pass as manifold */
        free(h);
        h = build_halves(m, nc);
        if (!h) r = nomem(err);
        if (!r) r = check_edges(m, h, nc, 0, 0, &same, err);
    }
    if (!r) r = check_fans(m, h, nc, err);
    if (!r) r = warn_unused(m, nc, w, err);
    free(h);
    /* every error names the file: messages about vertices and edges have no place of their own */
    if (r && err && m->source_name && !strstr(err->message, m->source_name)) {
        char msg[sizeof err->message];
        memcpy(msg, err->message, sizeof msg);
        ss_error_set(err, r, "%s: %s", m->source_name, msg);
    }
    return r;
}
