/* Per-sector shading (shade.h, "Sectors"): where edges still sharp at a
 * level separate a vertex's faces, n_L, n_S, the blend weights and n_B get
 * one value per sector.  Sector data moves like face-varying data with
 * seams at the sharp edges: every level keeps one value per sector, and
 * each child sector's row is its vertex's row of the core's stencils with
 * each source read in the sector its own faces see (resolve_row).
 *
 * Only meshes with sharpness come here.  Wherever a value's whole
 * dependency reads unsplit vertices through unchanged rows and starts from
 * the per-vertex initial value ("untouched"), the per-vertex result of the
 * pipeline is taken as it is, so far from the creases nothing changes by a
 * bit. */
#include "shade_internal.h"
#include "core/alloc.h"
#include "mesh/sharpness.h"
#include "rules/sector.h"

#include <stdlib.h>
#include <string.h>

/* The sectors of one level. */
typedef struct sector_level {
    uint32_t nv, ns;         /* vertices, sectors */
    uint32_t *xoff;          /* nv + 1: vertex v's extra sectors are nv + xoff[v] .. nv + xoff[v+1] */
    uint32_t *corner_sector; /* per corner of the level */
    uint32_t *first;         /* per sector: ring slot of its first face */
    uint32_t *faces;         /* per sector: its number of faces */
    uint32_t *vertex;        /* per sector: its vertex */
    int split;               /* some vertex has two sectors or more */
} sector_level;

static void sector_level_free(sector_level *s)
{
    free(s->xoff);
    free(s->corner_sector);
    free(s->first);
    free(s->faces);
    free(s->vertex);
    memset(s, 0, sizeof *s);
}

/* Interior edge e is still sharp at t: it separates sectors. */
static int edge_separates(const ss_topology *t, uint32_t e)
{
    return t->edge_sharpness && t->edge_sharpness[e] > 0.0f && t->edge_faces[2 * e] != SS_NONE &&
           t->edge_faces[2 * e + 1] != SS_NONE;
}

static uint32_t ring_faces(const ss_topology *t, uint32_t v)
{
    uint32_t k = ss_valence(t, v);
    return (t->vert_flags[v] & SS_VFLAG_BOUNDARY) ? (k ? k - 1 : 0) : k;
}

/* Sector boundaries of v: the ring slots of its separating edges, into
 * cut (room for the valence); returns their number. */
static uint32_t cuts_of(const ss_topology *t, uint32_t v, uint32_t *cut)
{
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v), m = 0;
    for (uint32_t i = 0; i < k; i++)
        if (edge_separates(t, t->vert_edges[rs + i])) cut[m++] = i;
    return m;
}

/* Number of sectors of v given its m cuts. */
static uint32_t sectors_of(const ss_topology *t, uint32_t v, uint32_t m)
{
    if (t->vert_flags[v] & SS_VFLAG_BOUNDARY) return 1 + m;
    return m < 2 ? 1 : m;
}

/* Sector j of the n of v (m cuts): its first ring slot a and its faces. */
static void sector_span(const ss_topology *t, uint32_t v, const uint32_t *cut, uint32_t m, uint32_t n, uint32_t j,
                        uint32_t *a, uint32_t *len)
{
    uint32_t k = ss_valence(t, v), nf = ring_faces(t, v);
    if (n == 1) {
        *a = 0, *len = nf;
    } else if (t->vert_flags[v] & SS_VFLAG_BOUNDARY) { /* [0, c0), [c0, c1), ..., [c_{m-1}, nf) */
        *a = j == 0 ? 0 : cut[j - 1];
        *len = (j < m ? cut[j] : nf) - *a;
    } else { /* the sector holding face 0 first, then on round the ring */
        uint32_t q = cut[0] == 0 ? j : (j + m - 1) % m;
        *a = cut[q];
        *len = (q + 1 < m ? cut[q + 1] : cut[0] + k) - *a;
    }
}

static ss_result sector_level_build(const ss_topology *t, sector_level *s)
{
    memset(s, 0, sizeof *s);
    uint32_t nv = t->num_vertices, maxk = 1;
    for (uint32_t v = 0; v < nv; v++)
        if (ss_valence(t, v) > maxk) maxk = ss_valence(t, v);
    uint32_t *cut = malloc((size_t)maxk * sizeof *cut);
    s->nv = nv;
    s->xoff = malloc(((size_t)nv + 1) * sizeof *s->xoff);
    if (!cut || !s->xoff) goto nomem;
    s->xoff[0] = 0;
    for (uint32_t v = 0; v < nv; v++) s->xoff[v + 1] = s->xoff[v] + sectors_of(t, v, cuts_of(t, v, cut)) - 1;
    s->ns = nv + s->xoff[nv];
    s->split = s->ns > nv;
    s->first = malloc((size_t)s->ns * sizeof *s->first);
    s->faces = malloc((size_t)s->ns * sizeof *s->faces);
    s->vertex = malloc((size_t)s->ns * sizeof *s->vertex);
    s->corner_sector = malloc(((size_t)t->face_start[t->num_faces] + 1) * sizeof *s->corner_sector);
    if (!s->first || !s->faces || !s->vertex || !s->corner_sector) goto nomem;
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t rs = t->vert_start[v], k = ss_valence(t, v);
        uint32_t m = cuts_of(t, v, cut), n = sectors_of(t, v, m);
        for (uint32_t j = 0; j < n; j++) {
            uint32_t id = j == 0 ? v : nv + s->xoff[v] + j - 1, a, len;
            sector_span(t, v, cut, m, n, j, &a, &len);
            s->first[id] = a, s->faces[id] = len, s->vertex[id] = v;
            for (uint32_t i = 0; i < len; i++) {
                uint32_t slot = rs + (a + i) % k, f = t->vert_faces[slot];
                s->corner_sector[t->face_start[f] + t->vert_in_face[slot]] = id;
            }
        }
    }
    free(cut);
    return SS_OK;
nomem:
    free(cut);
    sector_level_free(s);
    return SS_ERR_NOMEM;
}

/* v has two sectors or more at the level of s. */
static int split_at(const sector_level *s, uint32_t v)
{
    return s->split && s->xoff[v + 1] > s->xoff[v];
}

/* The sector of corner c of level t. */
static inline uint32_t corner_sector(const sector_level *s, const ss_topology *t, uint32_t c)
{
    return s->split ? s->corner_sector[c] : t->face_verts[c];
}

/* A table in sector space, with its arrays kept for the touched flags. */
typedef struct sector_table {
    ss_stencils *s;
    uint32_t rows, *row_start, *index;
    double *weight;
    uint8_t *modified; /* per row: its entries differ from its vertex's row */
    size_t cap;
} sector_table;

static void sector_table_free(sector_table *t)
{
    ss_stencils_destroy(t->s);
    free(t->row_start);
    free(t->index);
    free(t->weight);
    free(t->modified);
    memset(t, 0, sizeof *t);
}

static int table_push(sector_table *t, uint32_t idx, double w)
{
    size_t n = t->row_start[t->rows];
    if (n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 1024;
        uint32_t *i2 = realloc(t->index, cap * sizeof *i2);
        if (!i2) return -1;
        t->index = i2;
        double *w2 = realloc(t->weight, cap * sizeof *w2);
        if (!w2) return -1;
        t->weight = w2;
        t->cap = cap;
    }
    t->index[n] = idx, t->weight[n] = w;
    t->row_start[t->rows]++;
    return 0;
}

/* Row r of t: source sectors of sl (level st) read through the faces `under`
 * (nu faces of st) that the destination sector covers.  A split source is
 * read in the sectors its corners in those faces lie in (their mean when
 * several); one in none of them (only the smooth part of a rule blended
 * at fractional sharpness can reach one) is left out and the row scaled
 * back to its sum, so no row reads across an edge that still separates.
 * Unsplit sources are read as they are, except that a split destination
 * (strict) leaves out those beyond its own faces too. */
static int in_faces(const ss_topology *st, const uint32_t *under, uint32_t nu, uint32_t u)
{
    for (uint32_t j = 0; j < nu; j++)
        for (uint32_t c = st->face_start[under[j]]; c < st->face_start[under[j] + 1]; c++)
            if (st->face_verts[c] == u) return 1;
    return 0;
}

static int resolve_row(sector_table *tab, const ss_topology *st, const sector_level *sl, const uint32_t *under,
                       uint32_t nu, const uint32_t *idx, const double *w, uint32_t n, uint32_t *found, int strict)
{
    uint32_t r = tab->rows;
    tab->row_start[r + 1] = tab->row_start[r];
    tab->rows++;
    int modified = 0;
    double sum = 0.0, kept = 0.0;
    size_t begin = tab->row_start[r];
    for (uint32_t i = 0; i < n; i++) {
        uint32_t u = idx[i];
        sum += w[i];
        if (!sl->split || sl->xoff[u + 1] == sl->xoff[u]) {
            if (strict && w[i] != 0.0 && !in_faces(st, under, nu, u)) continue; /* beyond the crease */
            kept += w[i];
            if (table_push(tab, u, w[i])) return -1;
            continue;
        }
        uint32_t nd = 0;
        for (uint32_t j = 0; j < nu; j++) {
            uint32_t f = under[j];
            for (uint32_t c = st->face_start[f]; c < st->face_start[f + 1]; c++) {
                if (st->face_verts[c] != u) continue;
                uint32_t sec = sl->corner_sector[c], d = 0;
                while (d < nd && found[d] != sec) d++;
                if (d == nd) found[nd++] = sec;
            }
        }
        modified |= nd != 1 || found[0] != u;
        if (!nd) continue;
        kept += w[i];
        for (uint32_t d = 0; d < nd; d++)
            if (table_push(tab, found[d], w[i] / (double)nd)) return -1;
    }
    if (kept != sum) { /* sources left out: back to the row's sum */
        modified = 1;
        double scale = kept != 0.0 ? sum / kept : 0.0;
        for (size_t e = begin; e < tab->row_start[r + 1]; e++) tab->weight[e] *= scale;
    }
    tab->modified[r] = (uint8_t)modified;
    return 0;
}

static int table_start(sector_table *t, uint32_t rows)
{
    memset(t, 0, sizeof *t);
    t->row_start = malloc(((size_t)rows + 1) * sizeof *t->row_start);
    t->modified = malloc((size_t)rows + 1);
    if (!t->row_start || !t->modified) return -1;
    t->row_start[0] = 0;
    return 0;
}

static int table_finish(sector_table *t, uint32_t num_src)
{
    ss_error e;
    return ss_stencils_create(&t->s, t->rows, num_src, t->row_start, t->index, t->weight, &e) == SS_OK ? 0 : -1;
}

/* Where each row comes from. */
enum { ROWS_SCHEME, ROWS_LINEAR };

/* The refinement from level l (sectors ps) to l+1 (sectors cs) in sector
 * space: the scheme's stencils, or A1's linear interpolation. */
static int build_step(ss_shade_run *run, int l, const sector_level *ps, const sector_level *cs, int kind,
                      sector_table *tab)
{
    const ss_topology *pt = &run->r.level[l], *ct = &run->r.level[l + 1];
    const int cc = run->o.scheme == SS_SCHEME_CATMARK;
    const ss_stencils *st = ss_refiner_stencils(&run->r, l);
    uint32_t maxk = 1, maxn = 4;
    for (uint32_t v = 0; v < ct->num_vertices; v++)
        if (ss_valence(ct, v) > maxk) maxk = ss_valence(ct, v);
    for (uint32_t f = 0; f < pt->num_faces; f++)
        if (pt->face_start[f + 1] - pt->face_start[f] > maxn) maxn = pt->face_start[f + 1] - pt->face_start[f];
    uint32_t *parent = malloc(((size_t)ct->num_faces + 1) * sizeof *parent);
    uint32_t *under = malloc((size_t)maxk * sizeof *under), *found = malloc(((size_t)maxk + 2) * 4 * sizeof *found);
    uint32_t *lidx = malloc((size_t)maxn * sizeof *lidx);
    double *lw = malloc((size_t)maxn * sizeof *lw);
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH];
    int bad = !parent || !under || !found || !lidx || !lw || table_start(tab, cs->ns);
    /* each child face's parent face (refine.h's child face order) */
    for (uint32_t f = 0, g = 0; !bad && f < pt->num_faces; f++) {
        uint32_t k = cc ? pt->face_start[f + 1] - pt->face_start[f] : 4;
        for (uint32_t i = 0; i < k; i++) parent[g++] = f;
    }
    const uint32_t V = pt->num_vertices, F = cc ? pt->num_faces : 0;
    for (uint32_t sct = 0; !bad && sct < cs->ns; sct++) {
        uint32_t c = cs->vertex[sct], rs = ct->vert_start[c], k = ss_valence(ct, c), nu = 0;
        for (uint32_t i = 0; i < cs->faces[sct]; i++) {
            uint32_t pf = parent[ct->vert_faces[rs + (cs->first[sct] + i) % k]], d = 0;
            while (d < nu && under[d] != pf) d++;
            if (d == nu) under[nu++] = pf;
        }
        const uint32_t *idx;
        const double *w;
        uint32_t n;
        if (kind == ROWS_SCHEME) {
            idx = ss_stencils_row(st, c, scratch, &n, &w);
        } else { /* A1: vertex points keep, face points the corners' mean, edge points the ends' */
            n = 0;
            if (c < V) {
                lidx[n] = c, lw[n++] = 1.0;
            } else if (c < V + F) {
                uint32_t f = c - V, b = pt->face_start[f], e = pt->face_start[f + 1];
                for (uint32_t i = b; i < e; i++) lidx[n] = pt->face_verts[i], lw[n++] = 1.0 / (double)(e - b);
            } else {
                uint32_t e = c - V - F;
                for (int i = 0; i < 2; i++) lidx[n] = pt->edge_verts[2 * e + i], lw[n++] = 0.5;
            }
            idx = lidx, w = lw;
        }
        bad = resolve_row(tab, pt, ps, under, nu, idx, w, n, found, split_at(cs, c));
    }
    bad = bad || table_finish(tab, ps->ns);
    free(parent);
    free(under);
    free(found);
    free(lidx);
    free(lw);
    return bad ? -1 : 0;
}

/* The rule of vertex v of level t (boundary edges sharp, as the rules read it). */
static ss_vertex_rule rule_at(const ss_topology *t, uint32_t v, ss_boundary boundary, float *buf)
{
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v);
    for (uint32_t i = 0; i < k; i++) buf[i] = ss_level_edge(t, t->vert_edges[rs + i]);
    return ss_crease_rule_of(ss_level_vertex(t, v, boundary), (int)k, buf);
}

/* Sharpness, not the boundary, decides v's rule at t. */
static int is_sharp_vertex(const ss_topology *t, uint32_t v)
{
    if (t->vertex_sharpness && t->vertex_sharpness[v] > 0.0f) return 1;
    uint32_t rs = t->vert_start[v], k = ss_valence(t, v);
    for (uint32_t i = 0; i < k; i++)
        if (edge_separates(t, t->vert_edges[rs + i])) return 1;
    return 0;
}

/* The limit at level L in sector space: each unsplit vertex's limit
 * position row, each sector of a split one its one-sided mask (limit.h),
 * read through the sector's own faces. */
static int build_limit(ss_shade_run *run, const sector_level *s, sector_table *tab, float *buf)
{
    const ss_topology *t = &run->r.level[run->L];
    uint32_t maxk = 1;
    for (uint32_t v = 0; v < t->num_vertices; v++)
        if (ss_valence(t, v) > maxk) maxk = ss_valence(t, v);
    size_t room = SS_LIMIT_SECTOR_ROOM(maxk);
    uint32_t *under = malloc((size_t)maxk * sizeof *under), *found = malloc(room * 4 * sizeof *found);
    uint32_t *idx = malloc(room * sizeof *idx), scratch[SS_STENCILS_ROW_SCRATCH];
    double *w = malloc(room * sizeof *w), *ms = malloc(6 * ((size_t)maxk + 1) * sizeof *ms);
    int bad = !under || !found || !idx || !w || !ms || table_start(tab, s->ns);
    for (uint32_t sc = 0; !bad && sc < s->ns; sc++) {
        uint32_t v = s->vertex[sc], rs = t->vert_start[v], k = ss_valence(t, v), nu = s->faces[sc], n;
        for (uint32_t i = 0; i < nu; i++) under[i] = t->vert_faces[rs + (s->first[sc] + i) % k];
        const uint32_t *ri = idx;
        const double *rw = w;
        if (s->split && s->xoff[v + 1] > s->xoff[v]) {
            ss_limit_sector sec = { v, s->first[sc], s->faces[sc], rule_at(t, v, run->o.boundary, buf) == SS_RULE_CORNER };
            n = ss_limit_sector_masks(t, run->o.scheme, &sec, idx, w, NULL, NULL, ms);
        } else {
            ri = ss_stencils_row(run->ls.position, v, scratch, &n, &rw);
        }
        bad = resolve_row(tab, t, s, under, nu, ri, rw, n, found, split_at(s, v));
    }
    bad = bad || table_finish(tab, s->ns);
    free(under);
    free(found);
    free(idx);
    free(w);
    free(ms);
    return bad ? -1 : 0;
}

/* touched of the rows of tab from touched of its sources. */
static void propagate(const sector_table *tab, const uint8_t *src, uint8_t *dst)
{
    for (uint32_t r = 0; r < tab->rows; r++) {
        uint8_t t = tab->modified[r];
        for (uint32_t e = tab->row_start[r]; e < tab->row_start[r + 1] && !t; e++) t = src[tab->index[e]];
        dst[r] = t;
    }
}

/* Everything the pass keeps between its steps. */
typedef struct sector_pass {
    ss_shade_run *run;
    int K0;                 /* the lowest level any field starts at */
    sector_level *lev;      /* K0 .. L */
    sector_table *step;     /* K0 .. L-1: the scheme's rows */
    sector_table *linear;   /* K0 .. L-1: A1's rows (when A1 is asked for) */
    sector_table limit;     /* at L */
    uint8_t *ev;            /* per sector of L: extraordinary for the blend */
    uint8_t *zero;          /* per sector of L: no weight at all (sharp is 0) */
    float *buf;
} sector_pass;

static sector_level *lev_at(sector_pass *sp, int l) { return &sp->lev[l - sp->K0]; }

/* A field in sector space from level k to L: init (ns of level k) and its
 * touched flags through the steps and, with_limit, the limit; out and
 * touched_out: ns of level L. */
static int carry(sector_pass *sp, int k, double *init, uint8_t *touched, size_t width, int normals, int linear_rows,
                 int with_limit, double **out, uint8_t **touched_out)
{
    ss_shade_run *run = sp->run;
    double *cur = init;
    uint8_t *tc = touched;
    for (int l = k; l <= run->L; l++) {
        if (l == run->L && !with_limit) break;
        const sector_table *tab = l < run->L ? &(linear_rows ? sp->linear : sp->step)[l - sp->K0] : &sp->limit;
        double *next = ss_alloc_array((size_t)tab->rows * width + 1, sizeof *next);
        uint8_t *tn = malloc((size_t)tab->rows + 1);
        if (!next || !tn) {
            free(next);
            free(tn);
            if (cur != init) free(cur);
            if (tc != touched) free(tc);
            return -1;
        }
        if (normals) ss_shade_carry_bundle(tab->s, cur, next, width, run->o.average, NULL, run->o.threads);
        else ss_stencils_apply(tab->s, cur, width, next, width, width, run->o.threads);
        propagate(tab, tc, tn);
        if (cur != init) free(cur);
        if (tc != touched) free(tc);
        cur = next, tc = tn;
    }
    if (cur == init) { /* no step: a copy */
        uint32_t ns = lev_at(sp, run->L)->ns;
        double *c = malloc((size_t)ns * width * sizeof *c + 1);
        uint8_t *t2 = malloc((size_t)ns + 1);
        if (!c || !t2) {
            free(c);
            free(t2);
            return -1;
        }
        memcpy(c, init, (size_t)ns * width * sizeof *c);
        memcpy(t2, touched, ns);
        cur = c, tc = t2;
    }
    *out = cur, *touched_out = tc;
    return 0;
}

/* Per-sector area normals at level k (sum of the sector's faces' Newell
 * vectors, normalised); unsplit vertices keep the pipeline's area normal. */
static int sector_area_normals(sector_pass *sp, int k, const double *points, double *out, uint8_t *touched)
{
    ss_shade_run *run = sp->run;
    const ss_topology *t = &run->r.level[k];
    const sector_level *s = lev_at(sp, k);
    if (ss_shade_area_normals_mt(t, points, out, run->o.threads) == UINT32_MAX) return -1;
    memset(touched, 0, s->ns);
    for (uint32_t sc = 0; sc < s->ns; sc++) {
        uint32_t v = s->vertex[sc];
        if (!s->split || s->xoff[v + 1] == s->xoff[v]) continue;
        uint32_t rs = t->vert_start[v], kv = ss_valence(t, v);
        double a[3] = { 0, 0, 0 };
        for (uint32_t i = 0; i < s->faces[sc]; i++) {
            uint32_t f = t->vert_faces[rs + (s->first[sc] + i) % kv], b = t->face_start[f];
            uint32_t n = t->face_start[f + 1] - b;
            for (uint32_t j = 0; j < n; j++) {
                const double *p = points + 3 * (size_t)t->face_verts[b + j];
                const double *q = points + 3 * (size_t)t->face_verts[b + (j + 1) % n];
                a[0] += 0.5 * (p[1] * q[2] - p[2] * q[1]);
                a[1] += 0.5 * (p[2] * q[0] - p[0] * q[2]);
                a[2] += 0.5 * (p[0] * q[1] - p[1] * q[0]);
            }
        }
        ss_shade_normalize3(a);
        memcpy(out + 3 * (size_t)sc, a, sizeof a);
        touched[sc] = 1;
    }
    return 0;
}

/* The sector of vertex v at level L holding ring slot `slot` (vertex points
 * keep their ring, so a level-k sector descends to the one holding its
 * first slot). */
static uint32_t sector_at_L(sector_pass *sp, uint32_t v, uint32_t slot)
{
    const sector_level *s = lev_at(sp, sp->run->L);
    const ss_topology *t = &sp->run->r.level[sp->run->L];
    if (!s->split || s->xoff[v + 1] == s->xoff[v]) return v;
    uint32_t k = ss_valence(t, v);
    for (uint32_t j = 0; j <= s->xoff[v + 1] - s->xoff[v]; j++) {
        uint32_t id = j == 0 ? v : s->nv + s->xoff[v] + j - 1;
        if ((slot + k - s->first[id]) % k < s->faces[id]) return id;
    }
    return v;
}

/* Which sectors of level L count as extraordinary for the blend
 * (rules/sector.h), smooth vertices by level k's valence flags. */
static void classify(sector_pass *sp, int k)
{
    ss_shade_run *run = sp->run;
    const ss_topology *t = &run->r.level[run->L], *tk = &run->r.level[k];
    const sector_level *s = lev_at(sp, run->L);
    const int cc = run->o.scheme == SS_SCHEME_CATMARK;
    for (uint32_t sc = 0; sc < s->ns; sc++) {
        uint32_t v = s->vertex[sc];
        int smooth_ev = v < tk->num_vertices && (tk->vert_flags[v] & SS_VFLAG_EXTRAORDINARY);
        if (!is_sharp_vertex(t, v)) {
            sp->ev[sc] = (uint8_t)smooth_ev, sp->zero[sc] = 0;
            continue;
        }
        ss_vertex_rule rule = rule_at(t, v, run->o.boundary, sp->buf);
        sp->ev[sc] = (uint8_t)ss_sector_is_extraordinary(cc, (ss_sector_ev_rule)run->o.sharp_weights, rule,
                                                         (int)s->faces[sc], (int)ss_valence(t, v), smooth_ev);
        sp->zero[sc] = run->o.sharp_weights == SS_SHARP_WEIGHTS_ZERO;
    }
}

int ss_shade_blend_ev(const ss_topology *tk, const ss_topology *tr, ss_scheme scheme, ss_boundary boundary,
                      int how, uint8_t *ev)
{
    uint32_t maxk = 1;
    for (uint32_t v = 0; v < tr->num_vertices; v++)
        if (ss_valence(tr, v) > maxk) maxk = ss_valence(tr, v);
    uint32_t *cut = malloc((size_t)maxk * sizeof *cut);
    float *buf = malloc((size_t)maxk * sizeof *buf);
    if (!cut || !buf) {
        free(cut);
        free(buf);
        return -1;
    }
    const int cc = scheme == SS_SCHEME_CATMARK;
    for (uint32_t v = 0; v < tk->num_vertices; v++) {
        int smooth_ev = (tk->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
        if (v >= tr->num_vertices || !is_sharp_vertex(tr, v)) { /* as classify */
            ev[v] = (uint8_t)smooth_ev;
            continue;
        }
        ss_vertex_rule rule = rule_at(tr, v, boundary, buf);
        uint32_t m = cuts_of(tr, v, cut), n = sectors_of(tr, v, m), any = 0;
        for (uint32_t j = 0; j < n && !any; j++) {
            uint32_t a, len;
            sector_span(tr, v, cut, m, n, j, &a, &len);
            any = (uint32_t)ss_sector_is_extraordinary(cc, (ss_sector_ev_rule)how, rule, (int)len,
                                                       (int)ss_valence(tr, v), smooth_ev);
        }
        ev[v] = (uint8_t)(any != 0);
    }
    free(cut);
    free(buf);
    return 0;
}

/* Level-k initial weights of approach a in sector space (A3: the EV
 * indicator) and whether each differs from the per-vertex one (std). */
static int init_weights(sector_pass *sp, int k, ss_approach a, const double *std, double *w, uint8_t *touched)
{
    const ss_topology *t = &sp->run->r.level[k];
    const sector_level *s = lev_at(sp, k);
    uint8_t *ev = malloc((size_t)s->ns + 1);
    if (!ev) return -1;
    for (uint32_t sc = 0; sc < s->ns; sc++) {
        uint32_t L = sector_at_L(sp, s->vertex[sc], s->first[sc]);
        ev[sc] = sp->ev[L];
        w[sc] = ev[sc] ? 1.0 : 0.0;
    }
    if (a == SS_APPROACH_A4) /* every corner of every face of an extraordinary sector */
        for (uint32_t f = 0; f < t->num_faces; f++) {
            uint32_t b = t->face_start[f], e = t->face_start[f + 1], any = 0;
            for (uint32_t i = b; i < e && !any; i++) any = ev[corner_sector(s, t, i)];
            if (!any) continue;
            for (uint32_t i = b; i < e; i++) w[corner_sector(s, t, i)] = 1.0;
        }
    for (uint32_t sc = 0; sc < s->ns; sc++) {
        uint32_t v = s->vertex[sc];
        if (sp->zero[sector_at_L(sp, v, s->first[sc])]) w[sc] = 0.0;
        touched[sc] = (uint8_t)((s->split && s->xoff[v + 1] > s->xoff[v]) || w[sc] != std[v]);
    }
    free(ev);
    return 0;
}

/* Raw blend function of approach a at the sectors of L (initialised at
 * level k) and its touched flags. */
static int sector_weights(sector_pass *sp, ss_approach a, int k, double **raw, uint8_t **touched)
{
    ss_shade_run *run = sp->run;
    const sector_level *s = lev_at(sp, k);
    const ss_topology *t = &run->r.level[k];
    classify(sp, k);
    double *std = malloc(((size_t)t->num_vertices + 1) * sizeof *std);
    double *w = malloc(((size_t)s->ns + 1) * sizeof *w);
    uint8_t *tw = malloc((size_t)s->ns + 1);
    int bad = !std || !w || !tw;
    if (!bad) {
        ss_shade_init_weights(t, a == SS_APPROACH_A3 ? SS_APPROACH_A2 : a, std);
        bad = init_weights(sp, k, a, std, w, tw);
    }
    if (!bad && a == SS_APPROACH_A3) { /* 1/w_n, w_n read off the indicator's limit */
        double *ind = NULL;
        uint8_t *ti = NULL;
        bad = carry(sp, k, w, tw, 1, 0, 0, 1, &ind, &ti);
        for (uint32_t sc = 0; !bad && sc < s->ns; sc++) {
            if (w[sc] == 0.0) continue;
            uint32_t L = sector_at_L(sp, s->vertex[sc], s->first[sc]);
            w[sc] = ind[L] > 1e-12 ? 1.0 / ind[L] : 0.0;
            tw[sc] |= ti[L];
        }
        free(ind);
        free(ti);
    }
    if (!bad) bad = carry(sp, k, w, tw, 1, 0, a == SS_APPROACH_A1, a != SS_APPROACH_A1, raw, touched);
    free(std);
    free(w);
    free(tw);
    return bad;
}

ss_result ss_shade_sectors(ss_shade_run *run, ss_shade_result *out, const double *ns_rows, size_t ns_stride,
                           const double *pv, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    const int L = run->L;
    const unsigned mask = (o->fields >> 2) & 0xfu;
    const int want_ns = (o->fields & SS_FIELD_NS) || mask, want_nl = (o->fields & SS_FIELD_NL) || mask;
    sector_pass sp;
    memset(&sp, 0, sizeof sp);
    sp.run = run;
    sp.K0 = want_ns ? o->normals_level : L;
    for (int a = 0; a < SS_NUM_APPROACHES; a++)
        if (((mask >> a) & 1) && out->weights_level[a] < sp.K0) sp.K0 = out->weights_level[a];
    const int nl = L - sp.K0 + 1;
    uint32_t maxk = 1;
    for (int l = sp.K0; l <= L; l++)
        for (uint32_t v = 0; v < run->r.level[l].num_vertices; v++)
            if (ss_valence(&run->r.level[l], v) > maxk) maxk = ss_valence(&run->r.level[l], v);
    sp.lev = calloc((size_t)nl, sizeof *sp.lev);
    sp.step = calloc((size_t)nl, sizeof *sp.step);
    sp.linear = calloc((size_t)nl, sizeof *sp.linear);
    sp.buf = malloc((size_t)maxk * sizeof *sp.buf);
    double *pk = NULL, *pL = NULL, *area = NULL, *nS = NULL, *nL = NULL, *raw = NULL, *wsec = NULL, *bsec = NULL;
    uint8_t *tarea = NULL, *tns = NULL, *tw = NULL;
    ss_result res = SS_ERR_NOMEM;
    ss_error e2;
    if (!sp.lev || !sp.step || !sp.linear || !sp.buf) goto done;
    for (int l = sp.K0; l <= L; l++)
        if (sector_level_build(&run->r.level[l], lev_at(&sp, l)) != SS_OK) goto done;
    if (ss_shade_need_scratch(run) != SS_OK) goto done;
    for (int l = sp.K0; l < L; l++) {
        if (build_step(run, l, lev_at(&sp, l), lev_at(&sp, l + 1), ROWS_SCHEME, &sp.step[l - sp.K0])) goto done;
        if (((mask >> SS_APPROACH_A1) & 1) &&
            build_step(run, l, lev_at(&sp, l), lev_at(&sp, l + 1), ROWS_LINEAR, &sp.linear[l - sp.K0]))
            goto done;
    }
    const sector_level *sL = lev_at(&sp, L);
    const uint32_t ns = sL->ns;
    if (build_limit(run, sL, &sp.limit, sp.buf)) goto done;
    sp.ev = malloc((size_t)ns + 1);
    sp.zero = malloc((size_t)ns + 1);
    if (!sp.ev || !sp.zero) goto done;

    /* n_L: one-sided at the sectors of split vertices */
    const ss_topology *tL = &run->r.level[L];
    if (want_nl) {
        if (ss_refine_data(&run->r, 0, L, run->mesh->positions, 3, &pL, &e2) != SS_OK) goto done;
        size_t room = SS_LIMIT_SECTOR_ROOM(maxk);
        uint32_t *idx = malloc(room * sizeof *idx);
        double *w = malloc(3 * room * sizeof *w), *ms = malloc(6 * ((size_t)maxk + 1) * sizeof *ms);
        nL = malloc(3 * (size_t)ns * sizeof *nL + 1);
        int bad = !idx || !w || !ms || !nL;
        for (uint32_t sc = 0; !bad && sc < ns; sc++) {
            uint32_t v = sL->vertex[sc];
            if (!split_at(sL, v)) {
                memcpy(nL + 3 * (size_t)sc, out->limit_normals + 3 * (size_t)v, 3 * sizeof *nL);
                continue;
            }
            ss_limit_sector sec = { v, sL->first[sc], sL->faces[sc],
                                    rule_at(tL, v, o->boundary, sp.buf) == SS_RULE_CORNER };
            ss_limit_sector_eval(tL, o->scheme, &sec, pL, NULL, NULL, NULL, nL + 3 * (size_t)sc, idx, w, ms);
        }
        free(idx);
        free(w);
        free(ms);
        if (bad) goto done;
    }

    /* n_S: area normals of level K_n per sector, refined and limited in sector space */
    if (want_ns) {
        const int K = o->normals_level;
        const sector_level *sk = lev_at(&sp, K);
        if (ss_refine_data(&run->r, 0, K, run->mesh->positions, 3, &pk, &e2) != SS_OK) goto done;
        area = malloc(3 * ((size_t)sk->ns + (size_t)run->r.level[K].num_vertices) * sizeof *area + 1);
        tarea = malloc((size_t)sk->ns + 1);
        if (!area || !tarea || sector_area_normals(&sp, K, pk, area, tarea)) goto done;
        if (carry(&sp, K, area, tarea, 3, 1, 0, 1, &nS, &tns)) goto done;
        for (uint32_t sc = 0; sc < ns; sc++)
            if (!tns[sc]) memcpy(nS + 3 * (size_t)sc, ns_rows + ns_stride * sL->vertex[sc], 3 * sizeof *nS);
    }

    /* weights and n_B per sector */
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        if (!((mask >> a) & 1)) continue;
        if (sector_weights(&sp, (ss_approach)a, out->weights_level[a], &raw, &tw)) goto done;
        wsec = malloc((size_t)ns * sizeof *wsec + 1);
        bsec = malloc(3 * (size_t)ns * sizeof *bsec + 1);
        if (!wsec || !bsec) goto done;
        for (uint32_t sc = 0; sc < ns; sc++) {
            uint32_t v = sL->vertex[sc];
            if (!tw[sc] && !tns[sc] && !split_at(sL, v)) { /* the per-vertex result, as it is */
                wsec[sc] = out->weight[a][v];
                memcpy(bsec + 3 * (size_t)sc, out->blended[a] + 3 * (size_t)v, 3 * sizeof *bsec);
                continue;
            }
            int cancel;
            double p = pv ? pv[v] : o->p;
            double beta = ss_shade_blend_one(raw[sc], p, nL + 3 * (size_t)sc, nS + 3 * (size_t)sc,
                                             bsec + 3 * (size_t)sc, &cancel);
            wsec[sc] = tw[sc] ? beta : out->weight[a][v];
        }
        free(out->weight[a]);
        free(out->blended[a]);
        out->weight[a] = wsec, out->blended[a] = bsec;
        wsec = bsec = NULL;
        free(raw);
        free(tw);
        raw = NULL, tw = NULL;
    }
    if (want_nl) {
        free(out->limit_normals);
        out->limit_normals = nL;
        nL = NULL;
    }
    if (want_ns) {
        free(out->subdiv_normals); /* the caller's n_S rows are not this array unless it is a result */
        out->subdiv_normals = nS;
        nS = NULL;
    }
    out->num_sectors = ns;
    if (sL->split) {
        size_t nc = tL->face_start[tL->num_faces];
        out->sector_vertex = malloc((size_t)ns * sizeof *out->sector_vertex);
        out->corner_sector = malloc(nc * sizeof *out->corner_sector + 1);
        if (!out->sector_vertex || !out->corner_sector) goto done;
        memcpy(out->sector_vertex, sL->vertex, (size_t)ns * sizeof *sL->vertex);
        memcpy(out->corner_sector, sL->corner_sector, nc * sizeof *sL->corner_sector);
    }
    res = SS_OK;
done:
    if (res != SS_OK) res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the sectors");
    for (int i = 0; sp.lev && i < nl; i++) {
        sector_level_free(&sp.lev[i]);
        if (sp.step) sector_table_free(&sp.step[i]);
        if (sp.linear) sector_table_free(&sp.linear[i]);
    }
    sector_table_free(&sp.limit);
    free(sp.lev);
    free(sp.step);
    free(sp.linear);
    free(sp.buf);
    free(sp.ev);
    free(sp.zero);
    free(pk);
    free(pL);
    free(area);
    free(tarea);
    free(nS);
    free(nL);
    free(tns);
    free(raw);
    free(tw);
    free(wsec);
    free(bsec);
    return res;
}
