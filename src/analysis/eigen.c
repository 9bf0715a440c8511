/* eigen.c - the local subdivision matrix of the two-ring of a valence-n
 * vertex, read from the library's own refinement stencils, and its spectrum.
 *
 * The star mesh (star.c) is refined once.  The child two-ring of the centre
 * sits at the same combinatorial positions as the parent two-ring (grid
 * coordinates double under refinement), so child slot (i, j) of sector k is:
 *   Catmull-Clark  (1,0) edge point of centre-(1,0)   (1,1) face point of face (0,0)
 *                  (2,0) vertex point of (1,0)        (2,1) edge point of (1,0)-(1,1)
 *                  (2,2) vertex point of (1,1)        (1,2) edge point of (0,1)-(1,1)
 *   Loop           (1,0) edge point of centre-(1,0)   (2,0) vertex point of (1,0)
 *                  (1,1) edge point of (1,0)-(0,1)
 * where (0,1) of sector k is (1,0) of sector k+1.  Row r of S holds the
 * stencil of child slot r restricted to the parent two-ring.
 *
 * Spectrum: S is block lower-triangular, S = [S11 0; S21 S22] (centre and
 * one-ring children depend on the centre and one-ring only), and block
 * circulant in the sectors, so its eigenvalues are those of one small block
 * per rotational Fourier mode m and ring (Doo-Sabin / Ball-Storry analysis).
 * SS_EIGEN_FULL decomposes S itself with dgeev and recovers mode and ring by
 * projecting each right eigenvector on the rotational Fourier modes;
 * SS_EIGEN_FOURIER decomposes the blocks, which scales to n = 1000. */
#include "subshade/analysis.h"
#include "analysis/eigen_internal.h"
#include "analysis/lapack.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

static uint32_t find_edge(const ss_topology *t, uint32_t a, uint32_t b)
{
    for (uint32_t i = t->vert_start[a]; i < t->vert_start[a + 1]; i++)
        if (ss_edge_other(t, t->vert_edges[i], a) == b) return t->vert_edges[i];
    return SS_NONE;
}

/* The face around centre c that holds both a and b. */
static uint32_t find_face(const ss_topology *t, uint32_t c, uint32_t a, uint32_t b)
{
    for (uint32_t i = t->vert_start[c]; i < t->vert_start[c + 1]; i++) {
        uint32_t f = t->vert_faces[i];
        if (f == SS_NONE) continue;
        int has_a = 0, has_b = 0;
        for (uint32_t q = t->face_start[f]; q < t->face_start[f + 1]; q++) {
            has_a |= t->face_verts[q] == a;
            has_b |= t->face_verts[q] == b;
        }
        if (has_a && has_b) return f;
    }
    return SS_NONE;
}

uint32_t ss_eig_child_slots(const ss_topology *t, ss_scheme scheme, uint32_t n,
                            const uint32_t *sv, uint32_t *child)
{
    uint32_t ns = ss_eigen_slots(scheme), V = t->num_vertices, F = t->num_faces;
    uint32_t edge_base = scheme == SS_SCHEME_CATMARK ? V + F : V;
    child[0] = 0;
    for (uint32_t k = 0; k < n; k++) {
        const uint32_t *s = sv + 1 + k * ns;
        uint32_t next10 = sv[1 + ((k + 1) % n) * ns]; /* (0,1) of sector k */
        for (uint32_t q = 0; q < ns; q++) {
            uint32_t e = SS_NONE, c = SS_NONE;
            if (scheme == SS_SCHEME_CATMARK) {
                switch (q) {
                case 0: e = find_edge(t, 0, s[0]); break;
                case 1: { uint32_t f = find_face(t, 0, s[0], s[1]);
                          if (f != SS_NONE) c = V + f; } break;
                case 2: c = s[0]; break;
                case 3: e = find_edge(t, s[0], s[1]); break;
                case 4: c = s[1]; break;
                default: e = find_edge(t, next10, s[1]); break;
                }
            } else {
                switch (q) {
                case 0: e = find_edge(t, 0, s[0]); break;
                case 1: c = s[0]; break;
                default: e = find_edge(t, s[0], next10); break;
                }
            }
            if (c == SS_NONE && e != SS_NONE) c = edge_base + e;
            if (c == SS_NONE) return 1 + k * ns + q + 1;
            child[1 + k * ns + q] = c;
        }
    }
    return 0;
}

double ss_eigen_ratio(double lambda, double mu, double p)
{
    return pow(fabs(mu), p + 1.0) / (lambda * lambda);
}

double ss_eigen_p_crit(double lambda, double mu)
{
    if (!(mu > 0.0 && mu < lambda && lambda < 1.0)) return NAN;
    double p = 2.0 * log(lambda) / log(mu) - 1.0;
    /* mu <= lambda^2 makes every p > 0 work; rounding may land just below 0 */
    return p > 0.0 ? p : 0.0;
}

double ss_eigen_closed_form(ss_scheme scheme, uint32_t n, uint32_t k)
{
    double c2 = cos(TWO_PI * k / n);
    if (scheme == SS_SCHEME_LOOP) return 0.375 + 0.25 * c2;
    return (5.0 + c2 + cos(0.5 * TWO_PI * k / n) * sqrt(2.0 * (9.0 + c2))) / 16.0;
}

void ss_eigen_free(ss_eigen_result *res)
{
    if (!res) return;
    free(res->matrix);
    free(res->values);
    free(res->left_dominant);
    memset(res, 0, sizeof *res);
}

int ss_eig_cmp_values(const void *pa, const void *pb)
{
    const ss_eigenvalue *a = pa, *b = pb;
    double ma = hypot(a->re, a->im), mb = hypot(b->re, b->im);
    if (ma > mb) return -1;
    if (ma < mb) return 1;
    if (a->re > b->re) return -1;
    if (a->re < b->re) return 1;
    return (a->im < b->im) - (a->im > b->im);
}

/* Mode and ring of an eigenvector given by its real and imaginary parts
 * (vi may be NULL): the mode whose DFT over the sectors carries at least
 * 90% of the energy (m and n-m folded together), and ring 1 when the centre
 * and one-ring part is not negligible. */
static void classify(const double *vr, const double *vi, ss_scheme scheme, uint32_t n,
                     const double *cs, const double *sn, double *energy, int *mode, int *ring)
{
    uint32_t ns = ss_eigen_slots(scheme), inner = scheme == SS_SCHEME_CATMARK ? 2 : 1;
    uint32_t N = ns * n + 1, half = n / 2;
    double total = 0.0, in = 0.0;
    for (uint32_t i = 0; i < N; i++) {
        double e = vr[i] * vr[i] + (vi ? vi[i] * vi[i] : 0.0);
        total += e;
        if (i == 0 || (i - 1) % ns < inner) in += e;
    }
    *ring = in > 1e-16 * total ? 1 : 2;
    for (uint32_t m = 0; m <= half; m++) energy[m] = 0.0;
    energy[0] = vr[0] * vr[0] + (vi ? vi[0] * vi[0] : 0.0);
    for (uint32_t q = 0; q < ns; q++)
        for (uint32_t m = 0; m < n; m++) {
            double re = 0.0, im = 0.0; /* DFT of the complex sequence v_(k,q) */
            for (uint32_t k = 0; k < n; k++) {
                uint32_t a = (uint32_t)((uint64_t)m * k % n); /* angle -2 pi a / n */
                double xr = vr[1 + k * ns + q], xi = vi ? vi[1 + k * ns + q] : 0.0;
                re += xr * cs[a] + xi * sn[a];
                im += xi * cs[a] - xr * sn[a];
            }
            uint32_t f = m <= half ? m : n - m;
            energy[f] += (re * re + im * im) / n;
        }
    int best = 0;
    for (uint32_t m = 1; m <= half; m++)
        if (energy[m] > energy[best]) best = (int)m;
    *mode = energy[best] >= 0.9 * total ? best : -1;
}

/* Eigenvalues wr, wi of res->matrix (row-major, res->size square), its right
 * eigenvectors in LAPACK's column layout when vr is not NULL, and
 * res->left_dominant: the left eigenvector of eigenvalue 1 scaled to sum 1
 * (the limit mask).  what names the matrix in messages. */
ss_result ss_eig_decompose(ss_eigen_result *res, double *wr, double *wi, double *vr, const char *what,
                           ss_error *err)
{
    uint32_t N = res->size;
    size_t NN = (size_t)N * N;
    double *a = malloc(NN * sizeof *a), *vl = malloc(NN * sizeof *vl);
    ss_result r = SS_OK;
    if (!a || !vl) {
        r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory for a %u x %u matrix", N, N);
        goto done;
    }
    for (uint32_t i = 0; i < N; i++)
        for (uint32_t j = 0; j < N; j++) a[(size_t)j * N + i] = res->matrix[(size_t)i * N + j];
    int info = ss_lapack_eig((int)N, a, wr, wi, vl, vr);
    if (info != 0) {
        r = info == -1000 ? ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory for LAPACK's workspace, %s", what)
                          : ss_error_set(err, SS_ERR_UNSUPPORTED, "eigen: LAPACK dgeev failed (info %d) for %s", info,
                                         what);
        goto done;
    }
    /* Left eigenvector of the eigenvalue closest to 1. */
    uint32_t one = 0;
    for (uint32_t i = 1; i < N; i++)
        if (hypot(wr[i] - 1.0, wi[i]) < hypot(wr[one] - 1.0, wi[one])) one = i;
    double sum = 0.0;
    for (uint32_t i = 0; i < N; i++) sum += vl[(size_t)one * N + i];
    if (fabs(sum) < 1e-300 || fabs(wi[one]) > 0.0) {
        r = ss_error_set(err, SS_ERR_SCHEME, "eigen: %s: no real eigenvalue 1", what);
        goto done;
    }
    for (uint32_t i = 0; i < N; i++) res->left_dominant[i] = vl[(size_t)one * N + i] / sum;
done:
    free(a);
    free(vl);
    return r;
}

/* Whole-matrix decomposition. */
static ss_result full_eig(ss_eigen_result *res, ss_error *err)
{
    uint32_t N = res->size, n = res->valence;
    size_t NN = (size_t)N * N;
    double *vr = malloc(NN * sizeof *vr), *wr = malloc(N * sizeof *wr), *wi = malloc(N * sizeof *wi),
           *energy = malloc((n / 2 + 1) * sizeof *energy), *cs = malloc(n * sizeof *cs), *sn = malloc(n * sizeof *sn);
    ss_result r = SS_OK;
    char what[32];
    snprintf(what, sizeof what, "valence %u", n);
    if (!vr || !wr || !wi || !energy || !cs || !sn) {
        r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory for a %u x %u matrix", N, N);
        goto done;
    }
    for (uint32_t k = 0; k < n; k++) {
        cs[k] = cos(TWO_PI * k / n);
        sn[k] = sin(TWO_PI * k / n);
    }
    if ((r = ss_eig_decompose(res, wr, wi, vr, what, err)) != SS_OK) goto done;

    for (uint32_t i = 0; i < N; i++) {
        ss_eigenvalue *v = &res->values[i];
        v->re = wr[i];
        v->im = wi[i];
        /* complex pairs: columns i (real part) and i+1 (imaginary part) */
        const double *re = vr + (size_t)i * N, *im = NULL;
        if (wi[i] > 0.0 && i + 1 < N) im = vr + (size_t)(i + 1) * N;
        else if (wi[i] < 0.0 && i > 0) { re = vr + (size_t)(i - 1) * N; im = re + N; }
        classify(re, im, res->scheme, n, cs, sn, energy, &v->mode, &v->ring);
    }
done:
    free(vr); free(wr); free(wi); free(energy); free(cs); free(sn);
    return r;
}

/* Block decomposition.  rows: the centre row (row 0) and the rows of sector
 * 0 (rows 1..ns), each N wide.  For mode m the block is
 *   B_m[s][t] = sum_j S[(0,s),(j,t)] w^(m j),  w = exp(2 pi i / n),
 * with the centre added for m = 0.  Modes m and n-m are complex conjugates,
 * handled together by the real 2q x 2q form [Re -Im; Im Re]. */
static ss_result fourier_eig(ss_eigen_result *res, const double *rows, ss_error *err)
{
    uint32_t n = res->valence, N = res->size, ns = ss_eigen_slots(res->scheme);
    uint32_t inner = res->scheme == SS_SCHEME_CATMARK ? 2 : 1;
    uint32_t out = 0;
    /* The split needs S12 = 0: inner children ignore outer parents. */
    for (uint32_t r = 0; r <= inner; r++)
        for (uint32_t c = 1; c < N; c++)
            if ((c - 1) % ns >= inner && fabs(rows[(size_t)r * N + c]) > SS_EIGEN_ZERO)
                return ss_error_set(err, SS_ERR_SCHEME,
                                    "eigen: valence %u: one-ring child %u depends on the outer ring",
                                    n, r);
    double a[2 * 8 * 8], wr[16], wi[16];
    for (uint32_t m = 0; m <= n / 2; m++) {
        int complex_pair = m != 0 && 2 * m != n;
        for (int part = 0; part < 2; part++) { /* 0: inner (with centre at m = 0), 1: outer */
            uint32_t s0 = part ? inner : 0, s1 = part ? ns : inner;
            int withc = m == 0 && part == 0;
            uint32_t q = s1 - s0 + (withc ? 1u : 0u);
            uint32_t dim = complex_pair ? 2 * q : q;
            double br[8][8], bi[8][8];
            memset(br, 0, sizeof br);
            memset(bi, 0, sizeof bi);
            uint32_t o = withc ? 1 : 0;
            if (withc) {
                br[0][0] = rows[0];
                for (uint32_t t = s0; t < s1; t++) {
                    for (uint32_t j = 0; j < n; j++) br[0][o + t - s0] += rows[1 + j * ns + t];
                    br[o + t - s0][0] = rows[(size_t)(1 + t) * N];
                }
            }
            for (uint32_t s = s0; s < s1; s++)
                for (uint32_t t = s0; t < s1; t++)
                    for (uint32_t j = 0; j < n; j++) {
                        double w = rows[(size_t)(1 + s) * N + 1 + j * ns + t];
                        double ang = TWO_PI * (double)((uint64_t)m * j % n) / n;
                        br[o + s - s0][o + t - s0] += w * cos(ang);
                        bi[o + s - s0][o + t - s0] += w * sin(ang);
                    }
            memset(a, 0, sizeof a);
            for (uint32_t i = 0; i < q; i++)
                for (uint32_t j = 0; j < q; j++) {
                    a[(size_t)j * dim + i] = br[i][j];
                    if (complex_pair) {
                        a[(size_t)(j + q) * dim + i] = -bi[i][j];
                        a[(size_t)j * dim + i + q] = bi[i][j];
                        a[(size_t)(j + q) * dim + i + q] = br[i][j];
                    }
                }
            int info = ss_lapack_eig((int)dim, a, wr, wi, NULL, NULL);
            if (info == -1000)
                return ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory for LAPACK's workspace, valence %u mode %u",
                                    n, m);
            if (info != 0)
                return ss_error_set(err, SS_ERR_UNSUPPORTED,
                                    "eigen: LAPACK dgeev failed (info %d), valence %u mode %u",
                                    info, n, m);
            for (uint32_t i = 0; i < dim && out < N; i++, out++) {
                res->values[out].re = wr[i];
                res->values[out].im = wi[i];
                res->values[out].mode = (int)m;
                res->values[out].ring = part ? 2 : 1;
            }
        }
    }
    if (out != N)
        return ss_error_set(err, SS_ERR_SCHEME, "eigen: valence %u: %u eigenvalues for size %u",
                            n, out, N);
    return SS_OK;
}

uint32_t ss_eig_run_length(const ss_eigenvalue *v, uint32_t from, uint32_t N)
{
    uint32_t c = 1;
    while (from + c < N &&
           hypot(v[from + c].re - v[from].re, v[from + c].im - v[from].im) < SS_EIGEN_SAME)
        c++;
    return c;
}

/* Mode and ring of a repeated eigenvalue: shared by all its copies, else -1
 * (mode) or 0 (ring: the copies come from both blocks). */
static void summarise(const ss_eigenvalue *v, int from, uint32_t count, int *mode, int *ring)
{
    *mode = v[from].mode;
    *ring = v[from].ring;
    for (uint32_t i = 1; i < count; i++) {
        if (v[from + (int)i].mode != *mode) *mode = -1;
        if (v[from + (int)i].ring != *ring) *ring = 0;
    }
}

ss_result ss_eigen_analyze(ss_eigen_result *res, ss_scheme scheme, uint32_t valence,
                           const ss_eigen_options *opts, ss_error *err)
{
    ss_eigen_options o = { 0 };
    if (opts) o = *opts;
    memset(res, 0, sizeof *res);
    if (scheme != SS_SCHEME_CATMARK && scheme != SS_SCHEME_LOOP)
        return ss_error_set(err, SS_ERR_ARG, "eigen: unknown scheme %d", (int)scheme);
    if (o.rule != SS_RULE_SMOOTH) return ss_eig_rule_analyze(res, scheme, valence, &o, err);
    if (valence < 3)
        return ss_error_set(err, SS_ERR_ARG, "eigen: valence %u is below 3", valence);
    if (valence > SS_EIGEN_MAX_VALENCE)
        return ss_error_set(err, SS_ERR_LIMIT, "eigen: valence %u exceeds the limit %u",
                            valence, SS_EIGEN_MAX_VALENCE);
    ss_eigen_method method = o.method;
    if (method == SS_EIGEN_AUTO)
        method = valence <= SS_EIGEN_AUTO_FULL_VALENCE ? SS_EIGEN_FULL : SS_EIGEN_FOURIER;
    if (method == SS_EIGEN_FULL && valence > SS_EIGEN_FULL_MAX_VALENCE)
        return ss_error_set(err, SS_ERR_LIMIT,
                            "eigen: valence %u is above %u, the largest for the full matrix",
                            valence, SS_EIGEN_FULL_MAX_VALENCE);
    if (method != SS_EIGEN_FULL && method != SS_EIGEN_FOURIER)
        return ss_error_set(err, SS_ERR_ARG, "eigen: unknown method %d", (int)method);

    uint32_t N = ss_eigen_size(scheme, valence), ns = ss_eigen_slots(scheme);
    res->scheme = scheme;
    res->valence = valence;
    res->size = N;
    res->method = method;

    ss_mesh mesh = { 0 };
    ss_refiner ref = { 0 };
    uint32_t *sv = malloc(N * sizeof *sv), *child = malloc(N * sizeof *child), *slot_of = NULL;
    double *rows = NULL;
    ss_result r = SS_OK;
    if (!sv || !child) { r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory"); goto done; }
    r = ss_eigen_star_mesh(&mesh, scheme, valence, o.rings, sv, err);
    if (r != SS_OK) goto done;
    ss_refine_options ro = { 0 };
    ro.scheme = scheme;
    ro.boundary = o.boundary;
    ro.levels = 1;
    r = ss_refiner_build(&ref, &mesh, &ro, err);
    if (r != SS_OK) goto done;
    const ss_topology *t0 = &ref.level[0];
    uint32_t bad = ss_eig_child_slots(t0, scheme, valence, sv, child);
    if (bad) {
        r = ss_error_set(err, SS_ERR_TOPOLOGY, "eigen: valence %u: cannot locate child slot %u",
                         valence, bad - 1);
        goto done;
    }
    slot_of = malloc(t0->num_vertices * sizeof *slot_of);
    /* full: all N rows; Fourier: the centre and sector-0 rows only */
    uint32_t keep = method == SS_EIGEN_FULL ? N : 1 + ns;
    rows = calloc((size_t)keep * N, sizeof *rows);
    res->values = calloc(N, sizeof *res->values);
    if (method == SS_EIGEN_FULL) res->left_dominant = calloc(N, sizeof *res->left_dominant);
    if (!slot_of || !rows || !res->values || (method == SS_EIGEN_FULL && !res->left_dominant)) {
        r = ss_error_set(err, SS_ERR_NOMEM, "eigen: out of memory");
        goto done;
    }
    for (uint32_t v = 0; v < t0->num_vertices; v++) slot_of[v] = SS_NONE;
    for (uint32_t i = 0; i < N; i++) slot_of[sv[i]] = i;

    const ss_stencils *st = ss_refiner_stencils(&ref, 0);
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH];
    for (uint32_t i = 0; i < N; i++) {
        uint32_t cr = child[i];
        if (cr >= ss_stencils_num_rows(st)) {
            r = ss_error_set(err, SS_ERR_TOPOLOGY, "eigen: child vertex %u out of range", cr);
            goto done;
        }
        uint32_t n;
        const double *wr;
        const uint32_t *ix = ss_stencils_row(st, cr, scratch, &n, &wr);
        for (uint32_t j = 0; j < n; j++) {
            double w = wr[j];
            uint32_t src = ix[j], col = src < t0->num_vertices ? slot_of[src] : SS_NONE;
            if (col == SS_NONE) {
                if (fabs(w) > res->max_outside) res->max_outside = fabs(w);
                if (fabs(w) > SS_EIGEN_ZERO) {
                    r = ss_error_set(err, SS_ERR_SCHEME,
                                     "eigen: valence %u: child slot %u (vertex %u) has weight %g "
                                     "on vertex %u outside the two-ring", valence, i, cr, w, src);
                    goto done;
                }
                continue;
            }
            if (i < keep) rows[(size_t)i * N + col] += w;
        }
    }

    if (method == SS_EIGEN_FULL) {
        res->matrix = rows;
        rows = NULL;
        r = full_eig(res, err);
    } else {
        r = fourier_eig(res, rows, err);
    }
    if (r != SS_OK) goto done;

    qsort(res->values, N, sizeof *res->values, ss_eig_cmp_values);
    uint32_t i = ss_eig_run_length(res->values, 0, N); /* the eigenvalue 1 */
    if (fabs(res->values[0].re - 1.0) > 1e-9 || i != 1) {
        r = ss_error_set(err, SS_ERR_SCHEME, "eigen: valence %u: dominant eigenvalue %.17g "
                         "(multiplicity %u), expected a simple 1", valence, res->values[0].re, i);
        goto done;
    }
    if (i >= N) { r = ss_error_set(err, SS_ERR_SCHEME, "eigen: no subdominant eigenvalue"); goto done; }
    res->lambda_index = (int)i;
    res->lambda = res->values[i].re;
    res->lambda_multiplicity = ss_eig_run_length(res->values, i, N);
    i += res->lambda_multiplicity;
    if (i >= N) { r = ss_error_set(err, SS_ERR_SCHEME, "eigen: no eigenvalue below lambda"); goto done; }
    res->mu_index = (int)i;
    res->mu = res->values[i].re;
    res->mu_multiplicity = ss_eig_run_length(res->values, i, N);
    summarise(res->values, res->lambda_index, res->lambda_multiplicity, &res->lambda_mode,
              &res->lambda_ring);
    summarise(res->values, res->mu_index, res->mu_multiplicity, &res->mu_mode, &res->mu_ring);
    res->lambda2 = res->lambda;

done:
    free(sv);
    free(child);
    free(slot_of);
    free(rows);
    ss_refiner_free(&ref);
    ss_mesh_free(&mesh);
    if (r != SS_OK) ss_eigen_free(res);
    return r;
}
