/* eigen_rules.c - the local subdivision matrices of sharp neighbourhoods
 * (OpenSubdiv's dart, crease and corner vertex rules) and their spectra, so
 * Theorem 1's condition can be read per rule.
 *
 * The star mesh of star.c gets infinitely sharp tags - ray 0 for a dart,
 * rays 0 and k (and the centre for a corner) for a sector of k faces - and
 * is refined once with the library's stencils, as for the smooth rule.  An
 * infinitely sharp crease decouples its sectors (crease points follow the
 * curve rule, the points inside a sector only see that sector and its two
 * rays), so the rows of one sector's two-ring close on themselves: that
 * block is the crease (or corner) matrix, and a weight outside it is an
 * error.  Sharp neighbourhoods have no rotational symmetry, so the whole
 * matrix is decomposed with dgeev. */
#include "subshade/analysis.h"
#include "analysis/eigen_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

static const char *rule_name(ss_vertex_rule r)
{
    return r == SS_RULE_DART ? "dart" : r == SS_RULE_CREASE ? "crease" : r == SS_RULE_CORNER ? "corner" : "smooth";
}

/* Is position p on ray j of an n-star (angle 2 pi j / n, the centre included)? */
static int on_ray(const double *p, uint32_t n, uint32_t j)
{
    double c = cos(TWO_PI * j / n), s = sin(TWO_PI * j / n);
    double len = hypot(p[0], p[1]);
    return fabs(p[0] * s - p[1] * c) <= 1e-9 * (1 + len) && p[0] * c + p[1] * s >= -1e-9;
}

/* Tag every edge along the given rays infinitely sharp (per face corner). */
static ss_result tag_rays(ss_mesh *m, uint32_t n, const uint32_t *rays, int nrays, ss_error *err)
{
    uint32_t nc = m->face_start[m->num_faces];
    m->edge_sharpness = calloc(nc ? nc : 1, sizeof *m->edge_sharpness);
    if (!m->edge_sharpness) return ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory");
    for (uint32_t f = 0; f < m->num_faces; f++) {
        uint32_t s = m->face_start[f], e = m->face_start[f + 1];
        for (uint32_t c = s; c < e; c++) {
            const double *a = m->positions + 3 * (size_t)m->face_verts[c];
            const double *b = m->positions + 3 * (size_t)m->face_verts[c + 1 < e ? c + 1 : s];
            for (int r = 0; r < nrays; r++)
                if (on_ray(a, n, rays[r]) && on_ray(b, n, rays[r])) m->edge_sharpness[c] = SS_INFINITELY_SHARP;
        }
    }
    return SS_OK;
}

/* Eigenvalues and the dominant left eigenvector of the N x N row-major S. */
static ss_result decompose(ss_eigen_result *res, ss_error *err)
{
    uint32_t N = res->size;
    double *wr = malloc(N * sizeof *wr), *wi = malloc(N * sizeof *wi);
    char what[32];
    snprintf(what, sizeof what, "%s rule", rule_name(res->rule));
    ss_result r = wr && wi ? ss_eig_decompose(res, wr, wi, NULL, what, err)
                           : ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory for a %u x %u matrix", N, N);
    for (uint32_t i = 0; r == SS_OK && i < N; i++) res->values[i] = (ss_eigenvalue){ wr[i], wi[i], -1, 0 };
    free(wr);
    free(wi);
    return r;
}

ss_result ss_eig_rule_analyze(ss_eigen_result *res, ss_scheme scheme, uint32_t size,
                              const ss_eigen_options *o, ss_error *err)
{
    ss_vertex_rule rule = o->rule;
    const char *rn = rule_name(rule);
    if (rule != SS_RULE_DART && rule != SS_RULE_CREASE && rule != SS_RULE_CORNER)
        return ss_error_set(err, SS_ERR_ARG, "eigen: unknown vertex rule %d", (int)rule);
    if (o->method == SS_EIGEN_FOURIER)
        return ss_error_set(err, SS_ERR_ARG, "eigen: the %s rule has no rotational symmetry: use the full "
                            "matrix (method auto or full)", rn);
    uint32_t lo = rule == SS_RULE_DART ? 3u : 1u;
    if (size < lo)
        return ss_error_set(err, SS_ERR_ARG, "eigen: %s rule: %s %u is below %u", rn,
                            rule == SS_RULE_DART ? "valence" : "faces in the sector", size, lo);
    if (size > SS_EIGEN_FULL_MAX_VALENCE)
        return ss_error_set(err, SS_ERR_LIMIT, "eigen: %s rule: %u %s exceed %u, the largest for the full "
                            "matrix", rn, size, rule == SS_RULE_DART ? "edges" : "faces", SS_EIGEN_FULL_MAX_VALENCE);
    /* A sector of k faces lives in a star with two faces more on the other side. */
    uint32_t n = rule == SS_RULE_DART ? size : size + 2, ns = ss_eigen_slots(scheme);
    uint32_t Nstar = ss_eigen_size(scheme, n);
    uint32_t N = rule == SS_RULE_DART ? Nstar : 1 + ns * size + 2;
    res->scheme = scheme;
    res->valence = size;
    res->size = N;
    res->method = SS_EIGEN_FULL;
    res->rule = rule;

    ss_mesh mesh = { 0 };
    ss_refiner ref = { 0 };
    uint32_t *sv = malloc(Nstar * sizeof *sv), *child = malloc(Nstar * sizeof *child), *sub = malloc(N * sizeof *sub);
    uint32_t *slot_of = NULL;
    ss_result r = SS_OK;
    if (!sv || !child || !sub) { r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory"); goto done; }
    if ((r = ss_eigen_star_mesh(&mesh, scheme, n, o->rings, sv, err)) != SS_OK) goto done;
    uint32_t rays[2] = { 0, size };
    if ((r = tag_rays(&mesh, n, rays, rule == SS_RULE_DART ? 1 : 2, err)) != SS_OK) goto done;
    if (rule == SS_RULE_CORNER) {
        mesh.vertex_sharpness = calloc(mesh.num_vertices, sizeof *mesh.vertex_sharpness);
        if (!mesh.vertex_sharpness) { r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory"); goto done; }
        mesh.vertex_sharpness[0] = SS_INFINITELY_SHARP; /* the centre */
    }
    ss_refine_options ro = { 0 };
    ro.scheme = scheme;
    ro.boundary = o->boundary;
    ro.levels = 1;
    if ((r = ss_refiner_build(&ref, &mesh, &ro, err)) != SS_OK) goto done;
    const ss_topology *t0 = &ref.level[0];
    uint32_t bad = ss_eig_child_slots(t0, scheme, n, sv, child);
    if (bad) {
        r = ss_error_set(err, SS_ERR_TOPOLOGY, "eigen: %s rule: cannot locate child slot %u", rn, bad - 1);
        goto done;
    }
    /* The slots kept: all of them (dart), or the sector's and the closing ray's (1,0), (2,0). */
    uint32_t m = 0;
    if (rule == SS_RULE_DART) {
        for (uint32_t i = 0; i < N; i++) sub[m++] = i;
    } else {
        sub[m++] = 0;
        for (uint32_t i = 1; i <= ns * size; i++) sub[m++] = i;
        uint32_t ray20 = scheme == SS_SCHEME_CATMARK ? 2u : 1u; /* slot (2,0) */
        sub[m++] = 1 + size * ns;
        sub[m++] = 1 + size * ns + ray20;
    }
    slot_of = malloc(t0->num_vertices * sizeof *slot_of);
    res->matrix = calloc((size_t)N * N, sizeof *res->matrix);
    res->values = calloc(N, sizeof *res->values);
    res->left_dominant = calloc(N, sizeof *res->left_dominant);
    if (!slot_of || !res->matrix || !res->values || !res->left_dominant) {
        r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory");
        goto done;
    }
    for (uint32_t v = 0; v < t0->num_vertices; v++) slot_of[v] = SS_NONE;
    for (uint32_t i = 0; i < N; i++) slot_of[sv[sub[i]]] = i;

    const ss_stencils *st = ss_refiner_stencils(&ref, 0);
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH];
    for (uint32_t i = 0; i < N; i++) {
        uint32_t cr = child[sub[i]], cnt;
        if (cr >= ss_stencils_num_rows(st)) {
            r = ss_error_set(err, SS_ERR_TOPOLOGY, "eigen: child vertex %u out of range", cr);
            goto done;
        }
        const double *w;
        const uint32_t *ix = ss_stencils_row(st, cr, scratch, &cnt, &w);
        for (uint32_t j = 0; j < cnt; j++) {
            uint32_t col = ix[j] < t0->num_vertices ? slot_of[ix[j]] : SS_NONE;
            if (col == SS_NONE) {
                if (fabs(w[j]) > res->max_outside) res->max_outside = fabs(w[j]);
                if (fabs(w[j]) > SS_EIGEN_ZERO) {
                    r = ss_error_set(err, SS_ERR_SCHEME, "eigen: %s rule: child slot %u has weight %g on "
                                     "vertex %u outside the neighbourhood", rn, i, w[j], ix[j]);
                    goto done;
                }
                continue;
            }
            res->matrix[(size_t)i * N + col] += w[j];
        }
    }
    if ((r = decompose(res, err)) != SS_OK) goto done;
    qsort(res->values, N, sizeof *res->values, ss_eig_cmp_values);
    if (fabs(res->values[0].re - 1.0) > 1e-9 || ss_eig_run_length(res->values, 0, N) != 1) {
        r = ss_error_set(err, SS_ERR_SCHEME, "eigen: %s rule: dominant eigenvalue %.17g, expected a simple 1",
                         rn, res->values[0].re);
        goto done;
    }
    /* The tangent plane's two eigenvalues and the next, counting multiplicity. */
    res->lambda_index = 1;
    res->lambda = res->values[1].re;
    res->lambda_multiplicity = ss_eig_run_length(res->values, 1, N);
    res->lambda2 = hypot(res->values[2].re, res->values[2].im);
    uint32_t first = 3;
    while (first > 1 && hypot(res->values[first - 1].re - res->values[3].re,
                              res->values[first - 1].im - res->values[3].im) < SS_EIGEN_SAME)
        first--;
    res->mu_index = 3;
    res->mu = hypot(res->values[3].re, res->values[3].im); /* a dart's may be complex */
    res->mu_multiplicity = ss_eig_run_length(res->values, first, N);
    res->lambda_mode = res->mu_mode = -1;
    res->lambda_ring = res->mu_ring = 0;
done:
    free(sv);
    free(child);
    free(sub);
    free(slot_of);
    ss_refiner_free(&ref);
    ss_mesh_free(&mesh);
    if (r != SS_OK) ss_eigen_free(res);
    return r;
}
