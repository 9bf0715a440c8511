/* smoothness.c - Theorem 1 measured: around each extraordinary point, the
 * discrete normal derivative of every normal field per level and its growth.
 *
 * At level l the EV's one-ring neighbours lie at distance ~ lambda^l from
 * the extraordinary point.  The paper's appendix ([PR04, Theorem 3.1]) has
 * the shape operator of the level-l spline ring behave as (mu/lambda^2)^l,
 * so for n_L the ratio angle / distance grows by mu/lambda^2 per level when
 * the mesh excites the mu eigenvector; n_S and n_B with b = 1, grad b = 0 at
 * the EP (A3, A4) stay bounded. */
#include "subshade/analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* D of a field that is constant up to rounding (angles of 1e-16 rad over unit distances) */
#define SMOOTH_D_FLOOR 1e-12

static const char *const field_names[SS_SMOOTH_NUM_FIELDS] = { "n_L", "n_S", "A1", "A2", "A3", "A4" };

const char *ss_smooth_field_name(ss_smooth_field f)
{
    return (unsigned)f < SS_SMOOTH_NUM_FIELDS ? field_names[f] : "?";
}

void ss_smooth_free(ss_smooth_result *res)
{
    if (!res) return;
    free(res->points);
    memset(res, 0, sizeof *res);
}

static double angle_between(const double *a, const double *b)
{
    double c[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

/* Spectrum cache: one ss_eigen_result per interior valence met. */
typedef struct eigen_cache {
    uint32_t count, cap;
    ss_eigen_result *r;
} eigen_cache;

/* The valence's eigenstructure in *out (NULL when there is none to give);
 * out of memory is an error, not a missing value. */
static ss_result cache_get(eigen_cache *c, ss_scheme scheme, uint32_t valence, const ss_eigen_result **out,
                           ss_error *err)
{
    *out = NULL;
    for (uint32_t i = 0; i < c->count; i++)
        if (c->r[i].valence == valence) return *out = &c->r[i], SS_OK;
    if (valence < 3 || valence > SS_EIGEN_MAX_VALENCE) return SS_OK;
    if (c->count == c->cap) {
        uint32_t cap = c->cap ? 2 * c->cap : 8;
        ss_eigen_result *n = realloc(c->r, cap * sizeof *n);
        if (!n) return ss_error_set(err, SS_ERR_NOMEM, "smoothness: out of memory for the eigenstructures");
        c->r = n;
        c->cap = cap;
    }
    ss_eigen_result *e = &c->r[c->count];
    memset(e, 0, sizeof *e);
    ss_error e2 = { 0 };
    ss_result r = ss_eigen_analyze(e, scheme, valence, NULL, &e2);
    if (r == SS_ERR_NOMEM) return ss_error_set(err, r, "smoothness: valence %u: %s", valence, e2.message);
    if (r != SS_OK) return SS_OK;
    c->count++;
    *out = e;
    return SS_OK;
}

static void cache_free(eigen_cache *c)
{
    for (uint32_t i = 0; i < c->count; i++) ss_eigen_free(&c->r[i]);
    free(c->r);
}

/* Faces at level l (Catmull-Clark: one quad per corner at level 1, then
 * x4; Loop: x4 per level), as a double so it cannot overflow. */
static double faces_at(const ss_mesh *m, ss_scheme scheme, int l)
{
    double f = scheme == SS_SCHEME_LOOP || l == 0 ? m->num_faces : m->face_start[m->num_faces];
    for (int i = scheme == SS_SCHEME_LOOP ? 0 : 1; i < l; i++) f *= 4.0;
    return f;
}

/* Deepest level <= to whose shading fits max_bytes (estimate: refinement
 * plus about 25 doubles of fields per vertex, i.e. ~3x the refiner) and
 * max_faces. */
static int fit_levels(const ss_mesh *mesh, ss_scheme scheme, int to, uint64_t max_bytes,
                      uint64_t max_faces)
{
    for (; to > 0; to--) {
        ss_refine_options ro = { 0 };
        ro.scheme = scheme;
        ro.levels = to;
        if (max_bytes && ss_refine_estimate_bytes(mesh, &ro) > max_bytes / 3) continue;
        if (max_faces && faces_at(mesh, scheme, to) > (double)max_faces) continue;
        break;
    }
    return to;
}

/* Sectors of the extraordinary points' level-l rings where sharp edges split
 * them: ring face i of point p is face[start[p] + i] of level l, in sector
 * sector[start[p] + i]; nsec[p] sectors (1: not split).  dsec holds the
 * per-sector D of the fallback below. */
typedef struct sector_rings {
    uint32_t *start;   /* num_points + 1 */
    uint32_t *face, *sector, *nsec;
    uint32_t *sharp_nb; /* start[p] + i, i < nsharp[p]: far ends of p's sharp ring edges */
    uint32_t *nsharp;
    double   *dsec;    /* start[num_points] * SS_SMOOTH_NUM_FIELDS */
    int       valid;   /* filled for the level being measured */
} sector_rings;

static void rings_free(sector_rings *g)
{
    free(g->start); free(g->face); free(g->sector); free(g->nsec); free(g->dsec);
    free(g->sharp_nb); free(g->nsharp);
    memset(g, 0, sizeof *g);
}

/* Does a sharp edge (sharpness > 0, boundary aside) of the control mesh end at an
 * extraordinary point?  Only then can a level's ring be split. */
static int sharp_at_points(const ss_topology *t, const ss_mesh *m, const ss_smooth_result *res)
{
    if (!m->edge_sharpness) return 0;
    for (uint32_t p = 0; p < res->num_points; p++) {
        uint32_t v = res->points[p].vertex;
        for (uint32_t i = t->vert_start[v]; i < t->vert_start[v + 1]; i++) {
            uint32_t e = t->vert_edges[i];
            if (t->edge_faces[2 * (size_t)e] != SS_NONE && t->edge_faces[2 * (size_t)e + 1] != SS_NONE &&
                ss_edge_sharpness(t, m, e) > 0)
                return 1;
        }
    }
    return 0;
}

/* The points' rings at level l and their sectors, from a refinement of the mesh to
 * level l (built and freed here, before the level is shaded). */
static ss_result rings_at_level(sector_rings *g, const ss_mesh *mesh, const ss_shade_options *so, int l,
                                ss_smooth_result *res, ss_error *err)
{
    ss_refine_options ro = { 0 };
    ro.scheme = so->scheme;
    ro.boundary = so->boundary;
    ro.levels = l;
    ro.threads = so->threads;
    ss_refiner ref = { 0 };
    ss_result r = ss_refiner_build(&ref, mesh, &ro, err);
    if (r != SS_OK) return r;
    const ss_topology *t = &ref.level[l];
    for (uint32_t p = 0; p < res->num_points; p++) {
        uint32_t v = res->points[p].vertex, n = t->vert_start[v + 1] - t->vert_start[v];
        uint32_t *face = g->face + g->start[p], *sec = g->sector + g->start[p], id = 0, nsharp = 0;
        int boundary = n > 0 && t->vert_faces[t->vert_start[v] + n - 1] == SS_NONE;
        for (uint32_t i = 0; i < n && g->start[p] + i < g->start[p + 1]; i++) {
            uint32_t e = t->vert_edges[t->vert_start[v] + i];
            int sharp = t->edge_sharpness && t->edge_sharpness[e] > 0 && t->edge_faces[2 * (size_t)e] != SS_NONE &&
                        t->edge_faces[2 * (size_t)e + 1] != SS_NONE;
            if (sharp) g->sharp_nb[g->start[p] + nsharp++] = ss_edge_other(t, e, v);
            if (sharp && i > 0) id++;
            face[i] = t->vert_faces[t->vert_start[v] + i];
            sec[i] = id;
        }
        /* around an interior vertex the faces after the last sharp edge close sector 0 */
        uint32_t count = id + 1;
        if (!boundary && nsharp > 0 && id > 0 && !(t->edge_sharpness[t->vert_edges[t->vert_start[v]]] > 0)) {
            for (uint32_t i = 0; i < n; i++)
                if (sec[i] == id) sec[i] = 0;
            count = id;
        }
        g->nsec[p] = (boundary ? nsharp + 1 : nsharp) >= 2 ? count : 1;
        g->nsharp[p] = nsharp;
    }
    ss_refiner_free(&ref);
    g->valid = 1;
    return SS_OK;
}

/* Update every point's D for level index li from one shading result.  Pairs are
 * taken within faces, so with per-sector fields (corner_sector) no difference is
 * measured across a sharp edge: corner c of face f holds the value of its sector.
 * Without them (g valid), a split point's one value is measured in the sector of
 * its ring it fits best, the others having no value of their own, and not against
 * the neighbours along its sharp edges (their one value may be the other side's). */
static void measure_level(const ss_shade_result *sr, const uint32_t *ev_slot, uint32_t nv0,
                          const int *have, ss_smooth_result *res, int li, sector_rings *g)
{
    const double *fields[SS_SMOOTH_NUM_FIELDS] = {
        sr->limit_normals, sr->subdiv_normals, sr->blended[0], sr->blended[1], sr->blended[2],
        sr->blended[3]
    };
    const uint32_t *cs = sr->corner_sector;
    int fallback = g->valid && !cs;
    for (uint32_t p = 0; p < res->num_points; p++)
        for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) res->points[p].deriv[f][li] = 0.0;
    if (fallback)
        for (size_t i = 0; i < (size_t)g->start[res->num_points] * SS_SMOOTH_NUM_FIELDS; i++) g->dsec[i] = 0.0;
    for (uint32_t f = 0; f < sr->num_faces; f++) {
        uint32_t s = sr->face_start[f], k = sr->face_start[f + 1] - s;
        for (uint32_t i = 0; i < k; i++) {
            uint32_t v = sr->face_verts[s + i];
            if (v >= nv0 || ev_slot[v] == SS_NONE) continue;
            uint32_t pi = ev_slot[v];
            ss_smooth_point *pt = &res->points[pi];
            double *dst = NULL; /* this face's sector's D (fallback), else the point's */
            if (fallback && g->nsec[pi] > 1) {
                for (uint32_t j = g->start[pi]; j < g->start[pi + 1]; j++)
                    if (g->face[j] == f) dst = g->dsec + ((size_t)g->start[pi] + g->sector[j]) * SS_SMOOTH_NUM_FIELDS;
                if (!dst) g->nsec[pi] = 0; /* not the refiner's ring: measure it unsplit */
            }
            uint32_t ci[2] = { s + (i + 1) % k, s + (i + k - 1) % k };
            for (int q = 0; q < 2; q++) {
                uint32_t nb = sr->face_verts[ci[q]];
                int skip = 0;
                for (uint32_t j = 0; dst && j < g->nsharp[pi]; j++) skip |= g->sharp_nb[g->start[pi] + j] == nb;
                const double *a = sr->positions + 3 * (size_t)v, *b = sr->positions + 3 * (size_t)nb;
                double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                (a[2] - b[2]) * (a[2] - b[2]));
                if (!(d > 0.0)) continue;
                size_t ea = cs ? cs[s + i] : v, eb = cs ? cs[ci[q]] : nb;
                for (int fi = 0; fi < SS_SMOOTH_NUM_FIELDS; fi++) {
                    if (!have[fi] || !fields[fi]) continue;
                    double gr = angle_between(fields[fi] + 3 * ea, fields[fi] + 3 * eb) / d;
                    if (gr > pt->deriv[fi][li]) pt->deriv[fi][li] = gr;
                    if (dst && !skip && gr > dst[fi]) dst[fi] = gr;
                }
            }
        }
    }
    if (!fallback) return;
    for (uint32_t p = 0; p < res->num_points; p++) {
        if (g->nsec[p] <= 1) continue;
        for (int fi = 0; fi < SS_SMOOTH_NUM_FIELDS; fi++) {
            double best = INFINITY;
            for (uint32_t sct = 0; sct < g->nsec[p]; sct++)
                best = fmin(best, g->dsec[((size_t)g->start[p] + sct) * SS_SMOOTH_NUM_FIELDS + fi]);
            res->points[p].deriv[fi][li] = best;
        }
    }
}

/* Growth factors, flags and the eigenvalue each growth implies. */
static ss_result conclude(ss_smooth_result *res, eigen_cache *cache, ss_error *err)
{
    int nl = res->to - res->from + 1;
    for (uint32_t p = 0; p < res->num_points; p++) {
        ss_smooth_point *pt = &res->points[p];
        const ss_eigen_result *e = NULL;
        if (!pt->boundary) {
            ss_result r = cache_get(cache, res->scheme, pt->valence, &e, err);
            if (r != SS_OK) return r;
        }
        pt->lambda = e ? e->lambda : NAN;
        pt->mu = e ? e->mu : NAN;
        pt->expected = e ? e->mu / (e->lambda * e->lambda) : NAN;
        for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) {
            pt->growth[f][0] = NAN;
            /* below the floor D is rounding (a flat sector): its ratios mean nothing */
            for (int i = 1; i < nl; i++)
                pt->growth[f][i] = pt->deriv[f][i - 1] > SMOOTH_D_FLOOR ? pt->deriv[f][i] / pt->deriv[f][i - 1] : NAN;
            for (int i = nl; i <= SS_MAX_LEVEL; i++) pt->deriv[f][i] = pt->growth[f][i] = NAN;
            double last = pt->growth[f][nl - 1];
            pt->not_c1[f] = res->have[f] && last > 1.0 + res->tol;
            double prev = nl >= 3 ? pt->growth[f][nl - 2] : NAN;
            pt->rising[f] = res->have[f] && isfinite(prev) && last > prev * 1.005;
            pt->falling[f] = res->have[f] && isfinite(prev) && last < prev * 0.995;
            pt->implied[f] = pt->nearest[f] = NAN;
            pt->nearest_mode[f] = -1;
            pt->other_eigenvalue[f] = 0;
            if (!e || !res->have[f] || !isfinite(last)) continue;
            pt->implied[f] = last * e->lambda * e->lambda;
            uint32_t best = 0;
            for (uint32_t i = 1; i < e->size; i++)
                if (fabs(e->values[i].re - pt->implied[f]) < fabs(e->values[best].re - pt->implied[f]))
                    best = i;
            pt->nearest[f] = e->values[best].re;
            pt->nearest_mode[f] = e->values[best].mode;
            /* Only meaningful where growth is expected (n_L) or observed. */
            /* a settled rate needs two factors to compare (three levels) */
            if (nl >= 3 && (f == SS_SMOOTH_NL || pt->not_c1[f]) && !pt->rising[f] && !pt->falling[f] &&
                fabs(pt->nearest[f] - e->mu) > 1e-9)
                pt->other_eigenvalue[f] = 1;
        }
    }
    return SS_OK;
}

ss_result ss_smooth_measure(const ss_mesh *mesh, const ss_smooth_options *opts,
                            ss_smooth_result *res, ss_warnings *w, ss_error *err)
{
    ss_smooth_options o = { 0 };
    if (opts) o = *opts;
    memset(res, 0, sizeof *res);
    if (o.from == 0) o.from = 3;
    if (o.to == 0) o.to = 7;
    if (o.tol == 0.0) o.tol = 0.05;
    if (o.from < 1 || o.from >= SS_MAX_LEVEL)
        return ss_error_set(err, SS_ERR_ARG, "smoothness: from level %d outside 1..%d", o.from,
                            SS_MAX_LEVEL - 1);
    if (o.to <= o.from || o.to > SS_MAX_LEVEL)
        return ss_error_set(err, SS_ERR_ARG, "smoothness: to level %d outside %d..%d", o.to,
                            o.from + 1, SS_MAX_LEVEL);
    if (!(o.tol > 0.0) || !isfinite(o.tol))
        return ss_error_set(err, SS_ERR_ARG, "smoothness: tolerance %g is not positive", o.tol);

    /* The shading options ss_shade would refuse, checked up front so that a
     * mesh without extraordinary vertices gets the same answer. */
    if (o.shade.p != 0.0 && !(o.shade.p > 0.0 && isfinite(o.shade.p)))
        return ss_error_set(err, SS_ERR_ARG, "smoothness: p = %g is not positive and finite", o.shade.p);
    if (o.shade.normals_level < 0 || o.shade.normals_level > o.from)
        return ss_error_set(err, SS_ERR_ARG, "smoothness: normals level %d outside 0..%d (the first "
                            "level measured)", o.shade.normals_level, o.from);
    if (o.shade.weights_level != SS_SHADE_LEVEL_AUTO &&
        (o.shade.weights_level < 0 || o.shade.weights_level > o.from))
        return ss_error_set(err, SS_ERR_ARG, "smoothness: weights level %d outside 0..%d (the first "
                            "level measured) or auto", o.shade.weights_level, o.from);
    ss_scheme scheme = o.shade.scheme;
    int fit = fit_levels(mesh, scheme, o.to, o.max_bytes, o.max_faces);
    if (fit < o.to) {
        if (fit <= o.from)
            return ss_error_set(err, SS_ERR_LIMIT, "smoothness: level %d of this mesh needs more "
                                "memory or faces than allowed; try a lower --from", o.from + 1);
        if (o.max_faces)
            ss_warn(w, "smoothness: level %d would exceed the memory or the face budget (%llu "
                    "faces); measuring levels %d..%d", o.to, (unsigned long long)o.max_faces, o.from, fit);
        else
            ss_warn(w, "smoothness: level %d would not fit in memory; measuring levels %d..%d",
                    o.to, o.from, fit);
        o.to = fit;
    }
    res->from = o.from;
    res->to = o.to;
    res->tol = o.tol;
    res->scheme = scheme;

    ss_topology t = { 0 };
    ss_result r = ss_topology_build(&t, mesh, err);
    if (r != SS_OK) return r;
    ss_topology_mark_extraordinary(&t, scheme);
    uint32_t nv0 = t.num_vertices, count = 0;
    for (uint32_t v = 0; v < nv0; v++) count += (t.vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
    if (count == 0) {
        ss_topology_free(&t);
        return SS_OK;
    }
    eigen_cache cache = { 0 };
    sector_rings rings = { 0 };
    uint32_t *ev_slot = malloc(nv0 * sizeof *ev_slot);
    res->points = calloc(count, sizeof *res->points);
    if (!ev_slot || !res->points) {
        r = ss_error_set(err, SS_ERR_NOMEM, "smoothness: out of memory");
        goto done;
    }
    res->num_points = count;
    count = 0;
    for (uint32_t v = 0; v < nv0; v++) {
        ev_slot[v] = SS_NONE;
        if (!(t.vert_flags[v] & SS_VFLAG_EXTRAORDINARY)) continue;
        ev_slot[v] = count;
        res->points[count].vertex = v;
        res->points[count].valence = ss_valence(&t, v);
        res->points[count].boundary = (t.vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
        count++;
    }

    /* Rings split by sharp edges: their sectors, level by level. */
    if (sharp_at_points(&t, mesh, res)) {
        rings.start = malloc(((size_t)count + 1) * sizeof *rings.start);
        rings.nsec = calloc(count, sizeof *rings.nsec);
        if (!rings.start || !rings.nsec) {
            r = ss_error_set(err, SS_ERR_NOMEM, "smoothness: out of memory");
            goto done;
        }
        rings.start[0] = 0;
        for (uint32_t p = 0; p < count; p++) rings.start[p + 1] = rings.start[p] + res->points[p].valence;
        size_t total = rings.start[count] ? rings.start[count] : 1;
        rings.face = malloc(total * sizeof *rings.face);
        rings.sector = malloc(total * sizeof *rings.sector);
        rings.dsec = malloc(total * SS_SMOOTH_NUM_FIELDS * sizeof *rings.dsec);
        rings.sharp_nb = malloc(total * sizeof *rings.sharp_nb);
        rings.nsharp = calloc(count, sizeof *rings.nsharp);
        if (!rings.face || !rings.sector || !rings.dsec || !rings.sharp_nb || !rings.nsharp) {
            r = ss_error_set(err, SS_ERR_NOMEM, "smoothness: out of memory");
            goto done;
        }
    }

    for (int f = 0; f < SS_SMOOTH_NUM_FIELDS; f++) res->have[f] = 1;
    for (int l = o.from; l <= o.to; l++) {
        ss_shade_options so = o.shade;
        so.levels = l;
        so.fields = SS_FIELD_ALL;
        if (!res->have[SS_SMOOTH_A3]) so.fields &= ~(unsigned)SS_FIELD_A3;
        if (rings.start && (r = rings_at_level(&rings, mesh, &so, l, res, err)) != SS_OK) goto done;
        ss_shade_result sr = { 0 };
        ss_error e2 = { 0 };
        r = ss_shade(mesh, &so, &sr, NULL, &e2);
        if (r == SS_ERR_ARG && res->have[SS_SMOOTH_A3] && strstr(e2.message, "A3")) {
            /* A3 needs separated EVs; measure everything else and say why */
            ss_warn(w, "smoothness: A3 not measured: %s", e2.message);
            res->have[SS_SMOOTH_A3] = 0;
            so.fields &= ~(unsigned)SS_FIELD_A3;
            r = ss_shade(mesh, &so, &sr, NULL, &e2);
        }
        if (r != SS_OK) {
            ss_error_set(err, r, "smoothness: shading level %d: %s", l, e2.message);
            goto done;
        }
        measure_level(&sr, ev_slot, nv0, res->have, res, l - o.from, &rings);
        ss_shade_result_free(&sr);
    }
    for (uint32_t p = 0; p < res->num_points; p++)
        res->points[p].sectors = rings.nsec && rings.nsec[p] > 1 ? rings.nsec[p] : 1;
    r = conclude(res, &cache, err);
done:
    rings_free(&rings);
    free(ev_slot);
    cache_free(&cache);
    ss_topology_free(&t);
    if (r != SS_OK) ss_smooth_free(res);
    return r;
}
