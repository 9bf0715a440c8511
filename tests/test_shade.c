/* Subdivision shading (issue 3): the paper's claims as properties.
 *   - A3 and A4: b = 1 at every extraordinary point and n_B = n_S there;
 *     n_B = n_L bit for bit outside the support (A3: 2-ring of faces at
 *     K_w, A4: 3-ring);
 *   - A1: b = 1 at EPs but only C0 (a kink that does not shrink with the
 *     level); A2: b = w_n at an isolated EP (n/(n+5) for Catmull-Clark);
 *   - linear against spherical averaging of normals;
 *   - unit, finite normals on the side the winding gives;
 *   - Theorem 1: n_L's angle/distance quotient at a valence-8 EP grows by
 *     mu/lambda^2 per level, n_S's and n_B's stay bounded;
 *   - bad input: library errors and CLI exit status 2.
 * Shapes are built in code (tests/support/shade_shapes.c). */
#include "check.h"
#include "subshade.h"
#include "subshade/io.h"
#include "support/cli_run.h"
#include "support/shade_shapes.h"

#include <stdint.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define PI 3.14159265358979323846

/* ---- helpers ------------------------------------------------------------ */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static double angle3(const double *a, const double *b)
{
    double c[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    return atan2(sqrt(dot3(c, c)), dot3(a, b));
}

static double dist3(const double *a, const double *b)
{
    double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
    return sqrt(dot3(d, d));
}

static int validated(ss_mesh *m)
{
    ss_error e = { 0 };
    ss_warnings w = { 0 };
    ss_result r = ss_mesh_validate(m, NULL, &w, &e);
    ss_warnings_free(&w);
    CHECK(r == SS_OK, "shape does not validate: %s", e.message);
    return r == SS_OK;
}

static int run_shade(const ss_mesh *m, const ss_shade_options *o, ss_shade_result *r)
{
    ss_error e = { 0 };
    ss_warnings w = { 0 };
    ss_result res = ss_shade(m, o, r, &w, &e);
    ss_warnings_free(&w);
    CHECK(res == SS_OK, "ss_shade failed: %s", e.message);
    return res == SS_OK;
}

/* Topology of levels 0..levels for the same mesh and options. */
static int refiner_for(ss_refiner *r, const ss_mesh *m, ss_scheme s, int levels)
{
    ss_refine_options ro = { 0 };
    ro.scheme = s;
    ro.levels = levels;
    ss_error e = { 0 };
    ss_result res = ss_refiner_build(r, m, &ro, &e);
    CHECK(res == SS_OK, "refiner: %s", e.message);
    return res == SS_OK;
}

static int is_ev(const ss_topology *t, uint32_t v) { return (t->vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0; }

/* The level-L neighbours of v through the result's faces (prev and next
 * corner of every face holding v).  Returns the count (<= cap). */
static int neighbours(const ss_shade_result *r, uint32_t v, uint32_t *out, int cap)
{
    int n = 0;
    for (uint32_t f = 0; f < r->num_faces; f++) {
        uint32_t b = r->face_start[f], k = r->face_start[f + 1] - b;
        for (uint32_t i = 0; i < k; i++) {
            if (r->face_verts[b + i] != v) continue;
            uint32_t c[2] = { r->face_verts[b + (i + 1) % k], r->face_verts[b + (i + k - 1) % k] };
            for (int j = 0; j < 2; j++) {
                int seen = 0;
                for (int q = 0; q < n; q++) seen |= out[q] == c[j];
                if (!seen && n < cap) out[n++] = c[j];
            }
        }
    }
    return n;
}

/* ---- shapes for the EP tests -------------------------------------------- */

typedef struct shape_case {
    const char *name;
    ss_scheme scheme;
    int kind;   /* 0 fan closed, 1 fan open, 2 pole, 3 cube, 4 octahedron,
                   5 fan open shaded with SS_BOUNDARY_EDGE */
    int n;      /* sectors / valence / k */
    int rings;  /* fans and poles */
} shape_case;

static const shape_case ep_cases[] = {
    { "cc fan n=3", SS_SCHEME_CATMARK, 0, 3, 3 },
    { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 3 },
    { "cc fan n=6", SS_SCHEME_CATMARK, 0, 6, 3 },
    { "cc fan n=8", SS_SCHEME_CATMARK, 0, 8, 3 },
    { "cc fan n=12", SS_SCHEME_CATMARK, 0, 12, 3 },
    { "cc boundary fan valence 5", SS_SCHEME_CATMARK, 1, 4, 3 },
    { "cc triangle-ringed pole n=12", SS_SCHEME_CATMARK, 2, 12, 3 },
    { "cc cube (EVs share faces)", SS_SCHEME_CATMARK, 3, 1, 0 },
    { "cc rounded cube k=3", SS_SCHEME_CATMARK, 3, 3, 0 },
    { "loop fan n=3", SS_SCHEME_LOOP, 0, 3, 3 },
    { "loop fan n=4", SS_SCHEME_LOOP, 0, 4, 3 },
    { "loop fan n=5", SS_SCHEME_LOOP, 0, 5, 3 },
    { "loop fan n=8", SS_SCHEME_LOOP, 0, 8, 3 },
    { "loop fan n=12", SS_SCHEME_LOOP, 0, 12, 3 },
    { "loop boundary fan valence 5", SS_SCHEME_LOOP, 1, 4, 3 },
    { "cc boundary fan valence 5, edge rule", SS_SCHEME_CATMARK, 5, 4, 3 },
    { "loop boundary fan valence 5, edge rule", SS_SCHEME_LOOP, 5, 4, 3 },
    { "loop octahedron (EVs share faces)", SS_SCHEME_LOOP, 4, 1, 0 },
    { "loop rounded octahedron k=3", SS_SCHEME_LOOP, 4, 3, 0 },
};
#define NUM_EP_CASES (sizeof ep_cases / sizeof ep_cases[0])

static void build_case(const shape_case *c, ss_mesh *m)
{
    switch (c->kind) {
    case 0: shs_fan(m, c->scheme, c->n, 1, 0.0, c->rings, 0.3); break;
    case 1:
    case 5: shs_fan(m, c->scheme, c->n, 0, 1.5 * PI, c->rings, 0.3); break;
    case 2: shs_pole(m, c->n, c->rings, 0.3); break;
    case 3: shs_cube(m, c->n, c->n == 1 ? 0.3 : 1.0); break;
    default: shs_octahedron(m, c->n, c->n == 1 ? 0.5 : 1.0); break;
    }
}

static ss_shade_options case_options(const shape_case *c, int levels, unsigned fields)
{
    ss_shade_options o = { 0 };
    o.scheme = c->scheme;
    o.boundary = c->kind == 5 ? SS_BOUNDARY_EDGE : SS_BOUNDARY_CORNER;
    o.levels = levels;
    o.fields = fields;
    o.weights_level = SS_SHADE_LEVEL_AUTO;
    return o;
}

/* ---- A3 / A4 at the extraordinary points ----------------------------------- */

SS_TEST(a3_a4_b_is_one_and_nB_is_nS_at_every_extraordinary_point)
{
    for (size_t ci = 0; ci < NUM_EP_CASES; ci++) {
        const shape_case *c = &ep_cases[ci];
        ss_mesh m = { 0 };
        build_case(c, &m);
        if (!validated(&m)) continue;
        ss_shade_options o = case_options(c, 3, SS_FIELD_NS | SS_FIELD_A1 | SS_FIELD_A3 | SS_FIELD_A4);
        ss_shade_result r = { 0 };
        if (!run_shade(&m, &o, &r)) {
            ss_mesh_free(&m);
            continue;
        }
        for (int a = SS_APPROACH_A1; a <= SS_APPROACH_A4; a++) {
            if (a == SS_APPROACH_A2) continue;
            int k = r.weights_level[a];
            ss_refiner ref = { 0 };
            if (!refiner_for(&ref, &m, c->scheme, k)) continue;
            ss_topology_mark_extraordinary(&ref.level[k], c->scheme);
            uint32_t count = 0;
            for (uint32_t v = 0; v < ref.level[k].num_vertices; v++) {
                if (!is_ev(&ref.level[k], v)) continue;
                count++;
                double b = r.weight[a][v];
                double ang = angle3(r.blended[a] + 3 * v, r.subdiv_normals + 3 * v);
                if (a == SS_APPROACH_A1) {
                    CHECK(b == 1.0, "%s A1: b = %.17g at EP %u", c->name, b, v);
                } else {
                    CHECK(fabs(b - 1.0) <= 1e-12, "%s %s: b = %.17g at EP %u (level %d)", c->name,
                          ss_approach_name((ss_approach)a), b, v, k);
                }
                CHECK(ang <= 1e-12, "%s %s: angle(n_B, n_S) = %g at EP %u", c->name,
                      ss_approach_name((ss_approach)a), ang, v);
            }
            CHECK(count > 0, "%s: no extraordinary vertex at level %d", c->name, k);
            ss_refiner_free(&ref);
        }
        /* Cube and octahedron: faces hold several EVs at level 0, so A3
         * must have moved to level 1 (the lowest that separates them). */
        if (c->kind >= 3 && c->n == 1)
            CHECK(r.weights_level[SS_APPROACH_A3] == 1, "%s: A3 auto chose level %d, not 1",
                  c->name, r.weights_level[SS_APPROACH_A3]);
        if (c->kind <= 2)
            CHECK(r.weights_level[SS_APPROACH_A3] == 0, "%s: A3 auto chose level %d, not 0",
                  c->name, r.weights_level[SS_APPROACH_A3]);
        ss_shade_result_free(&r);
        ss_mesh_free(&m);
    }
}

/* ---- support: n_B = n_L exactly outside it -------------------------------- */

/* Mark the faces of level k within `rings` rings of faces around the EVs
 * (ring 1: faces holding an EV; ring j+1: faces sharing a vertex with ring
 * j), carry the marks to the child faces down to level L, and return the
 * level-L vertices that are a corner of a marked face (caller frees). */
static unsigned char *support_vertices(ss_refiner *ref, ss_scheme s, int k, int rings)
{
    ss_topology *t = &ref->level[k];
    ss_topology_mark_extraordinary(t, s);
    unsigned char *face = calloc(t->num_faces + 1, 1), *vert = calloc(t->num_vertices + 1, 1);
    for (uint32_t v = 0; v < t->num_vertices; v++) vert[v] = is_ev(t, v);
    for (int ring = 0; ring < rings; ring++) {
        for (uint32_t f = 0; f < t->num_faces; f++)
            for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++)
                if (vert[t->face_verts[i]]) face[f] = 1;
        for (uint32_t f = 0; f < t->num_faces; f++)
            if (face[f])
                for (uint32_t i = t->face_start[f]; i < t->face_start[f + 1]; i++) vert[t->face_verts[i]] = 1;
    }
    for (int l = k; l < ref->levels; l++) {
        const ss_topology *p = &ref->level[l], *ch = &ref->level[l + 1];
        unsigned char *cf = calloc(ch->num_faces + 1, 1);
        for (uint32_t f = 0; f < p->num_faces; f++) {
            if (!face[f]) continue;
            /* refine.h: Catmull-Clark writes face f's k children at
             * face_start[f]..; Loop writes 4 children at 4f.. */
            uint32_t first = s == SS_SCHEME_CATMARK ? p->face_start[f] : 4 * f;
            uint32_t nch = s == SS_SCHEME_CATMARK ? p->face_start[f + 1] - p->face_start[f] : 4;
            for (uint32_t j = 0; j < nch; j++) cf[first + j] = 1;
        }
        free(face);
        face = cf;
    }
    const ss_topology *L = &ref->level[ref->levels];
    free(vert);
    vert = calloc(L->num_vertices + 1, 1);
    for (uint32_t f = 0; f < L->num_faces; f++)
        if (face[f])
            for (uint32_t i = L->face_start[f]; i < L->face_start[f + 1]; i++) vert[L->face_verts[i]] = 1;
    free(face);
    return vert;
}

static const shape_case support_cases[] = {
    { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 6 },
    { "cc fan n=8", SS_SCHEME_CATMARK, 0, 8, 6 },
    { "cc boundary fan valence 5", SS_SCHEME_CATMARK, 1, 4, 6 },
    { "cc triangle-ringed pole n=12", SS_SCHEME_CATMARK, 2, 12, 6 },
    { "cc rounded cube k=7", SS_SCHEME_CATMARK, 3, 7, 0 },
    { "loop fan n=5", SS_SCHEME_LOOP, 0, 5, 7 },
    { "loop fan n=12", SS_SCHEME_LOOP, 0, 12, 7 },
    { "loop boundary fan valence 5", SS_SCHEME_LOOP, 1, 4, 7 },
    { "loop rounded octahedron k=8", SS_SCHEME_LOOP, 4, 8, 0 },
};

SS_TEST(nB_equals_nL_exactly_outside_the_support)
{
    for (size_t ci = 0; ci < sizeof support_cases / sizeof support_cases[0]; ci++) {
        const shape_case *c = &support_cases[ci];
        ss_mesh m = { 0 };
        build_case(c, &m);
        if (!validated(&m)) continue;
        const int L = 2;
        ss_shade_options o = case_options(c, L, SS_FIELD_NL | SS_FIELD_A3 | SS_FIELD_A4);
        ss_shade_result r = { 0 };
        ss_refiner ref = { 0 };
        if (run_shade(&m, &o, &r) && refiner_for(&ref, &m, c->scheme, L)) {
            static const int ring_of[SS_NUM_APPROACHES] = { 1, 2, 2, 3 };
            for (int a = SS_APPROACH_A3; a <= SS_APPROACH_A4; a++) {
                unsigned char *in = support_vertices(&ref, c->scheme, r.weights_level[a], ring_of[a]);
                uint32_t outside = 0, inside_positive = 0, bad = 0;
                for (uint32_t v = 0; v < r.num_vertices; v++) {
                    if (in[v]) {
                        inside_positive += r.weight[a][v] > 0.0;
                        continue;
                    }
                    outside++;
                    if (r.weight[a][v] != 0.0 || memcmp(r.blended[a] + 3 * v, r.limit_normals + 3 * v, 3 * sizeof(double)))
                        bad++;
                }
                CHECK(bad == 0, "%s %s: %u of %u vertices outside the %d-ring differ from n_L", c->name,
                      ss_approach_name((ss_approach)a), bad, outside, ring_of[a]);
                CHECK(outside > 0 && inside_positive > 0, "%s %s: vacuous (%u outside, %u inside with b > 0)",
                      c->name, ss_approach_name((ss_approach)a), outside, inside_positive);
                /* The support is tight: the (ring-1)-ring alone would not hold it. */
                unsigned char *smaller = support_vertices(&ref, c->scheme, r.weights_level[a], ring_of[a] - 1);
                uint32_t beyond = 0;
                for (uint32_t v = 0; v < r.num_vertices; v++) beyond += !smaller[v] && r.weight[a][v] > 0.0;
                CHECK(beyond > 0, "%s %s: b vanishes outside the %d-ring already", c->name,
                      ss_approach_name((ss_approach)a), ring_of[a] - 1);
                free(smaller);
                free(in);
            }
        }
        ss_refiner_free(&ref);
        ss_shade_result_free(&r);
        ss_mesh_free(&m);
    }
}

/* ---- A1 and A2: the shortcomings the paper describes ------------------- */

/* Along spoke 0 of a flat fan (the x axis) the level-L neighbours of control
 * vertex 1 (at parameter t = 1, the edge of A1's support): the one before and
 * the one after it on the axis. */
static int spoke_neighbours(const ss_shade_result *r, uint32_t *before, uint32_t *after)
{
    uint32_t nb[64];
    int n = neighbours(r, 1, nb, 64);
    *before = *after = SS_NONE;
    const double *p1 = r->positions + 3;
    for (int i = 0; i < n; i++) {
        const double *q = r->positions + 3 * nb[i];
        if (fabs(q[1]) > 1e-9) continue;
        if (q[0] < p1[0]) *before = nb[i];
        else *after = nb[i];
    }
    return *before != SS_NONE && *after != SS_NONE;
}

SS_TEST(a1_is_one_at_eps_but_only_c0_a2_is_c1)
{
    for (int s = 0; s < 2; s++) {
        ss_scheme scheme = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        ss_mesh m = { 0 };
        shs_fan(&m, scheme, 5, 1, 0.0, 3, 0.0);
        if (!validated(&m)) continue;
        double kink[2][3];
        for (int L = 3; L <= 5; L++) {
            ss_shade_options o = { 0 };
            o.scheme = scheme;
            o.levels = L;
            o.fields = SS_FIELD_A1 | SS_FIELD_A2;
            ss_shade_result r = { 0 };
            if (!run_shade(&m, &o, &r)) continue;
            CHECK(r.weight[SS_APPROACH_A1][0] == 1.0, "A1 b at the EP = %g", r.weight[SS_APPROACH_A1][0]);
            uint32_t bf, af;
            if (spoke_neighbours(&r, &bf, &af)) {
                /* Second difference over the parameter step h = 2^-L: O(1)
                 * at a kink, O(h) for a C^1 (here C^2) function. */
                double h = ldexp(1.0, -L);
                for (int a = 0; a < 2; a++) {
                    const double *b = r.weight[a];
                    kink[a][L - 3] = fabs(b[bf] - 2.0 * b[1] + b[af]) / h;
                }
            } else {
                CHECK(0, "%s level %d: spoke neighbours of vertex 1 not found", ss_scheme_name(scheme), L);
            }
            ss_shade_result_free(&r);
        }
        printf("  %s: kink of b at the edge of A1's support, levels 3..5: A1 %.4f %.4f %.4f, A2 %.4f %.4f %.4f\n",
               ss_scheme_name(scheme), kink[0][0], kink[0][1], kink[0][2], kink[1][0], kink[1][1], kink[1][2]);
        for (int i = 0; i < 3; i++) CHECK(fabs(kink[0][i] - 1.0) < 1e-9, "A1 kink %g is not 1", kink[0][i]);
        CHECK(kink[1][2] < 0.3 * kink[1][0], "A2's second difference does not shrink (%g -> %g)", kink[1][0],
              kink[1][2]);
        ss_mesh_free(&m);
    }
}

/* Loop's limit position mask: centre weight 1 - n chi, chi = 1/(3/(8 beta) + n),
 * beta = (5/8 - (3/8 + cos(2 pi/n)/4)^2)/n (Loop 1987). */
static double loop_wn(int n)
{
    double c = 0.375 + 0.25 * cos(2.0 * PI / n), beta = (0.625 - c * c) / n;
    double chi = 1.0 / (3.0 / (8.0 * beta) + n);
    return 1.0 - n * chi;
}

SS_TEST(a2_b_at_an_isolated_ep_is_wn_not_one)
{
    /* Loop's regular valence is 6, so its list has 4 instead. */
    static const int valences[2][5] = { { 3, 5, 6, 8, 12 }, { 3, 4, 5, 8, 12 } };
    for (int s = 0; s < 2; s++)
        for (size_t i = 0; i < 5; i++) {
            int n = valences[s][i];
            ss_scheme scheme = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
            ss_mesh m = { 0 };
            shs_fan(&m, scheme, n, 1, 0.0, 3, 0.3);
            if (!validated(&m)) continue;
            ss_shade_options o = { 0 };
            o.scheme = scheme;
            o.fields = SS_FIELD_A2;
            ss_shade_result r = { 0 };
            if (run_shade(&m, &o, &r)) {
                double want = s ? loop_wn(n) : (double)n / (n + 5);
                double b = r.weight[SS_APPROACH_A2][0];
                CHECK(fabs(b - want) <= 1e-12, "%s n=%d: A2 b at the EP = %.17g, w_n = %.17g",
                      ss_scheme_name(scheme), n, b, want);
                CHECK(b < 0.95, "%s n=%d: A2 b = %g should be short of 1", ss_scheme_name(scheme), n, b);
                /* ... which is the core's own limit self-weight of the EV
                 * (the composition of refinement and limit masks used for
                 * A3's w_n agrees with the level-0 limit mask). */
                ss_refiner ref = { 0 };
                ss_limit_stencils ls = { 0 };
                ss_error e = { 0 };
                if (refiner_for(&ref, &m, scheme, 0) &&
                    ss_limit_stencils_build(&ls, &ref.level[0], scheme, SS_BOUNDARY_CORNER, 1, &e) == SS_OK)
                    CHECK(fabs(ls.self_weight[0] - b) <= 1e-13, "%s n=%d: self_weight %.17g, A2 b %.17g",
                          ss_scheme_name(scheme), n, ls.self_weight[0], b);
                else
                    CHECK(0, "limit stencils: %s", e.message);
                ss_limit_stencils_free(&ls);
                ss_refiner_free(&ref);
            }
            ss_shade_result_free(&r);
            ss_mesh_free(&m);
        }
}

/* ---- averaging ------------------------------------------------------------- */

/* One-row stencil table over n src normals with the given weights. */
static ss_stencils *one_row(uint32_t n, const double *w)
{
    uint32_t rs[2] = { 0, n }, idx[8];
    for (uint32_t i = 0; i < n; i++) idx[i] = i;
    ss_stencils *s = NULL;
    ss_error e;
    if (ss_stencils_create(&s, 1, n, rs, idx, w, &e) != SS_OK) abort();
    return s;
}

SS_TEST(spherical_mean_matches_slerp_and_its_defining_equation)
{
    /* Two points 90 degrees apart, weights 1/4, 3/4: the spherical mean is
     * the slerp at 3/4, 67.5 degrees from the first; the normalised linear
     * mean is atan(3) from it. */
    double w2[2] = { 0.25, 0.75 }, src2[6] = { 1, 0, 0, 0, 1, 0 }, q[3];
    ss_stencils *s = one_row(2, w2);
    ss_normals_apply(s, src2, q, SS_AVERAGE_SPHERICAL, 1);
    CHECK(fabs(angle3(q, src2) - 0.75 * PI / 2) < 1e-13, "spherical: %.17g", angle3(q, src2));
    CHECK(fabs(q[2]) < 1e-15 && fabs(dot3(q, q) - 1) < 1e-15, "not on the great circle");
    ss_normals_apply(s, src2, q, SS_AVERAGE_LINEAR, 1);
    ss_stencils_destroy(s);
    CHECK(fabs(angle3(q, src2) - atan(3.0)) < 1e-13, "linear: %.17g", angle3(q, src2));
    /* Three generic points: sum_i w_i log_q(n_i) = 0 (Buss & Fillmore). */
    double w3[3] = { 0.2, 0.3, 0.5 }, src3[9] = { 1, 0.2, 0.1, -0.1, 1, 0.3, 0.2, 0.4, 1 };
    for (int i = 0; i < 3; i++) {
        double l = sqrt(dot3(src3 + 3 * i, src3 + 3 * i));
        for (int d = 0; d < 3; d++) src3[3 * i + d] /= l;
    }
    s = one_row(3, w3);
    ss_normals_apply(s, src3, q, SS_AVERAGE_SPHERICAL, 1);
    ss_stencils_destroy(s);
    double u[3] = { 0, 0, 0 };
    for (int i = 0; i < 3; i++) {
        const double *x = src3 + 3 * i;
        double th = angle3(q, x), c = dot3(q, x);
        for (int d = 0; d < 3; d++) u[d] += w3[i] * th / sin(th) * (x[d] - c * q[d]);
    }
    CHECK(sqrt(dot3(u, u)) < 1e-14, "weighted log sum %g", sqrt(dot3(u, u)));
}

SS_TEST(linear_and_spherical_averaging_differ_by_a_tiny_angle_on_smooth_meshes)
{
    const shape_case cases[] = {
        { "cc rounded cube k=3", SS_SCHEME_CATMARK, 3, 3, 0 },
        { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 3 },
        { "cc fan n=8", SS_SCHEME_CATMARK, 0, 8, 3 },
        { "loop rounded octahedron k=3", SS_SCHEME_LOOP, 4, 3, 0 },
        { "loop fan n=5", SS_SCHEME_LOOP, 0, 5, 3 },
    };
    for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
        ss_mesh m = { 0 };
        build_case(&cases[ci], &m);
        if (!validated(&m)) continue;
        ss_shade_result lin = { 0 }, sph = { 0 };
        ss_shade_options o = case_options(&cases[ci], 3, SS_FIELD_NS | SS_FIELD_A4);
        int ok = run_shade(&m, &o, &lin);
        o.average = SS_AVERAGE_SPHERICAL;
        ok = run_shade(&m, &o, &sph) && ok;
        if (ok) {
            double worst = 0, worst_b = 0;
            for (uint32_t v = 0; v < lin.num_vertices; v++) {
                double a = angle3(lin.subdiv_normals + 3 * v, sph.subdiv_normals + 3 * v);
                double b = angle3(lin.blended[SS_APPROACH_A4] + 3 * v, sph.blended[SS_APPROACH_A4] + 3 * v);
                if (a > worst) worst = a;
                if (b > worst_b) worst_b = b;
            }
            printf("  %s, L=3: max angle linear vs spherical: n_S %.3e deg, n_B(A4) %.3e deg\n", cases[ci].name,
                   worst * 180 / PI, worst_b * 180 / PI);
            CHECK(worst * 180 / PI < 0.5, "%s: %g degrees", cases[ci].name, worst * 180 / PI);
            CHECK(worst > 0, "%s: spherical averaging changed nothing", cases[ci].name);
        }
        ss_shade_result_free(&lin);
        ss_shade_result_free(&sph);
        ss_mesh_free(&m);
    }
}

/* ---- unit, finite, on the winding side ------------------------------------- */

static void check_normal_field(const char *name, const char *field, const ss_shade_result *r, const double *n,
                               const double *ref)
{
    uint32_t bad_len = 0, bad_side = 0, first = SS_NONE;
    for (uint32_t v = 0; v < r->num_vertices; v++) {
        const double *x = n + 3 * v;
        double len = sqrt(dot3(x, x));
        if (!isfinite(len) || fabs(len - 1.0) > 1e-12) {
            if (!bad_len++) first = v;
        } else if (!(dot3(x, ref + 3 * v) > 0.0)) {
            if (!bad_side++) first = v;
        }
    }
    CHECK(bad_len == 0 && bad_side == 0, "%s %s: %u not unit/finite, %u against the winding (first vertex %u)", name,
          field, bad_len, bad_side, first);
}

SS_TEST(normals_are_unit_finite_and_on_the_winding_side)
{
    for (size_t ci = 0; ci < NUM_EP_CASES; ci++) {
        const shape_case *c = &ep_cases[ci];
        ss_mesh m = { 0 };
        build_case(c, &m);
        if (!validated(&m)) continue;
        for (int avg = 0; avg < 2; avg++) {
            ss_shade_options o = case_options(c, 3, SS_FIELD_ALL);
            o.average = (ss_shade_average)avg;
            o.p = 0.5 + avg;
            ss_shade_result r = { 0 };
            if (!run_shade(&m, &o, &r)) continue;
            /* The winding side: the sum of the Newell area vectors of the
             * level-L faces (limit positions) at each vertex. */
            double *ref = calloc(3 * (size_t)r.num_vertices, sizeof(double));
            for (uint32_t f = 0; f < r.num_faces; f++) {
                uint32_t b = r.face_start[f], k = r.face_start[f + 1] - b;
                double a[3] = { 0, 0, 0 };
                for (uint32_t i = 0; i < k; i++) {
                    const double *p = r.positions + 3 * r.face_verts[b + i];
                    const double *q = r.positions + 3 * r.face_verts[b + (i + 1) % k];
                    a[0] += p[1] * q[2] - p[2] * q[1];
                    a[1] += p[2] * q[0] - p[0] * q[2];
                    a[2] += p[0] * q[1] - p[1] * q[0];
                }
                for (uint32_t i = 0; i < k; i++)
                    for (int d = 0; d < 3; d++) ref[3 * r.face_verts[b + i] + d] += a[d];
            }
            CHECK(r.num_degenerate == 0 && r.num_cancelled == 0, "%s: %u degenerate, %u cancelled", c->name,
                  r.num_degenerate, r.num_cancelled);
            check_normal_field(c->name, "n_L", &r, r.limit_normals, ref);
            check_normal_field(c->name, "n_S", &r, r.subdiv_normals, ref);
            for (int a = 0; a < SS_NUM_APPROACHES; a++) {
                check_normal_field(c->name, ss_approach_name((ss_approach)a), &r, r.blended[a], ref);
                uint32_t out_of_range = 0;
                for (uint32_t v = 0; v < r.num_vertices; v++)
                    out_of_range += !(r.weight[a][v] >= 0.0 && r.weight[a][v] <= 1.0);
                CHECK(out_of_range == 0, "%s %s: %u weights outside [0, 1]", c->name,
                      ss_approach_name((ss_approach)a), out_of_range);
            }
            free(ref);
            ss_shade_result_free(&r);
        }
        ss_mesh_free(&m);
    }
}

SS_TEST(a_flat_mesh_has_every_normal_exactly_up)
{
    for (int s = 0; s < 2; s++) {
        ss_mesh m = { 0 };
        ss_scheme scheme = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        shs_fan(&m, scheme, 7, 1, 0.0, 3, 0.0);
        if (!validated(&m)) continue;
        for (int avg = 0; avg < 2; avg++) {
            ss_shade_options o = { 0 };
            o.scheme = scheme;
            o.fields = SS_FIELD_ALL;
            o.average = (ss_shade_average)avg;
            o.normals_level = 1;
            ss_shade_result r = { 0 };
            if (!run_shade(&m, &o, &r)) continue;
            uint32_t bad = 0;
            for (uint32_t v = 0; v < r.num_vertices; v++) {
                const double *f[6] = { r.limit_normals, r.subdiv_normals, r.blended[0], r.blended[1], r.blended[2],
                                       r.blended[3] };
                for (int i = 0; i < 6; i++)
                    bad += !(f[i][3 * v] == 0.0 && f[i][3 * v + 1] == 0.0 && fabs(f[i][3 * v + 2] - 1.0) <= 1e-15);
            }
            CHECK(bad == 0, "%s %s: %u normals are not exactly (0,0,1)", ss_scheme_name(scheme),
                  avg ? "spherical" : "linear", bad);
            ss_shade_result_free(&r);
        }
        ss_mesh_free(&m);
    }
}

/* ---- Theorem 1 numerically ----------------------------------------------- */

/* Largest angle between the EP's normal and its level-L neighbours' normals
 * divided by the distance of their limit positions. */
static double quotient(const ss_shade_result *r, const double *n, uint32_t ep)
{
    uint32_t nb[256];
    int k = neighbours(r, ep, nb, 256);
    double q = 0;
    for (int i = 0; i < k; i++) {
        double d = dist3(r->positions + 3 * ep, r->positions + 3 * nb[i]);
        double a = angle3(n + 3 * ep, n + 3 * nb[i]) / d;
        if (a > q) q = a;
    }
    return q;
}

SS_TEST(theorem1_nL_diverges_by_mu_over_lambda_squared_nS_and_nB_stay_bounded)
{
    const int n = 8, L0 = 3, L1 = 7;
    /* Catmull-Clark's subdominant eigenvalue (Doo-Sabin / Stam closed form)
     * lambda = (5 + cos(2pi/n) + cos(pi/n) sqrt(2 (9 + cos(2pi/n)))) / 16 and
     * the subsubdominant one, the same expression at frequency 2:
     * mu = (5 + cos(4pi/n) + cos(2pi/n) sqrt(2 (9 + cos(4pi/n)))) / 16
     * (for n = 8: 1/2). */
    double c1 = cos(2 * PI / n), c2 = cos(4 * PI / n);
    double lambda = (5 + c1 + cos(PI / n) * sqrt(2 * (9 + c1))) / 16;
    double mu = (5 + c2 + c1 * sqrt(2 * (9 + c2))) / 16;
    double ratio = mu / (lambda * lambda);
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, n, 1, 0.0, 2, 0.5);
    if (!validated(&m)) return;
    double q[4][L1 + 1], slope[L1 + 1];
    const char *names[4] = { "n_L", "n_S", "n_B A3", "n_B A4" };
    for (int L = L0; L <= L1; L++) {
        ss_shade_options o = { 0 };
        o.levels = L;
        o.fields = SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A3 | SS_FIELD_A4;
        o.threads = 4;
        ss_shade_result r = { 0 };
        if (!run_shade(&m, &o, &r)) return;
        q[0][L] = quotient(&r, r.limit_normals, 0);
        q[1][L] = quotient(&r, r.subdiv_normals, 0);
        q[2][L] = quotient(&r, r.blended[SS_APPROACH_A3], 0);
        q[3][L] = quotient(&r, r.blended[SS_APPROACH_A4], 0);
        /* grad b = 0 at the EP: A3's (1 - b) / distance over the EP's
         * neighbours shrinks with the level (by about mu / lambda). */
        uint32_t nb[64];
        int k = neighbours(&r, 0, nb, 64);
        slope[L] = 0;
        for (int i = 0; i < k; i++) {
            double d = dist3(r.positions, r.positions + 3 * nb[i]);
            double sl = (1.0 - r.weight[SS_APPROACH_A3][nb[i]]) / d;
            if (sl > slope[L]) slope[L] = sl;
        }
        ss_shade_result_free(&r);
    }
    printf("  CC n=8: lambda %.6f, mu %.6f, mu/lambda^2 %.6f\n", lambda, mu, ratio);
    for (int f = 0; f < 4; f++) {
        printf("  %-7s angle/distance, levels %d..%d:", names[f], L0, L1);
        for (int L = L0; L <= L1; L++) printf(" %.5g", q[f][L]);
        printf("   factors:");
        for (int L = L0 + 1; L <= L1; L++) printf(" %.4f", q[f][L] / q[f][L - 1]);
        printf("\n");
    }
    printf("  A3 (1 - b)/distance at the EP, levels %d..%d:", L0, L1);
    for (int L = L0; L <= L1; L++) printf(" %.5g", slope[L]);
    printf("   (mu/lambda = %.4f)\n", mu / lambda);
    for (int L = L0 + 1; L <= L1; L++)
        CHECK(slope[L] < slope[L - 1] && slope[L] > 0, "A3 slope does not shrink at level %d", L);
    CHECK(slope[L1] < 0.6 * slope[L0], "A3 slope %g -> %g: gradient does not vanish", slope[L0], slope[L1]);
    /* n_L: grows every level, the factor rising towards mu/lambda^2. */
    for (int L = L0 + 1; L <= L1; L++) {
        double fac = q[0][L] / q[0][L - 1];
        CHECK(fac > 1.0, "n_L quotient does not grow from level %d to %d (factor %g)", L - 1, L, fac);
        CHECK(fac < ratio + 0.02, "n_L factor %g above mu/lambda^2 = %g", fac, ratio);
        if (L > L0 + 1)
            CHECK(fac >= q[0][L - 1] / q[0][L - 2] - 1e-3, "n_L factor falls at level %d", L);
    }
    CHECK(fabs(q[0][L1] / q[0][L1 - 1] - ratio) < 0.08, "last n_L factor %g far from mu/lambda^2 = %g",
          q[0][L1] / q[0][L1 - 1], ratio);
    /* n_S and n_B: bounded - no growth beyond a few percent per level, and
     * far below n_L at the finest level. */
    for (int f = 1; f < 4; f++) {
        for (int L = L0 + 1; L <= L1; L++)
            CHECK(q[f][L] / q[f][L - 1] < 1.05, "%s grows from level %d to %d (factor %g)", names[f], L - 1, L,
                  q[f][L] / q[f][L - 1]);
        CHECK(q[f][L1] < 0.5 * q[0][L1], "%s at level %d (%g) is not well below n_L (%g)", names[f], L1, q[f][L1],
              q[0][L1]);
    }
    ss_mesh_free(&m);
}

/* ---- options: threads, p ---------------------------------------------------- */

static int same_doubles(const double *a, const double *b, size_t n)
{
    if (!a || !b) return a == b;
    return memcmp(a, b, n * sizeof *a) == 0;
}

static int same_result(const ss_shade_result *a, const ss_shade_result *b)
{
    size_t n = a->num_vertices;
    int same = a->num_vertices == b->num_vertices && same_doubles(a->positions, b->positions, 3 * n) &&
               same_doubles(a->limit_normals, b->limit_normals, 3 * n) &&
               same_doubles(a->subdiv_normals, b->subdiv_normals, 3 * n);
    for (int k = 0; k < SS_NUM_APPROACHES && same; k++)
        same = same_doubles(a->weight[k], b->weight[k], n) && same_doubles(a->blended[k], b->blended[k], 3 * n);
    return same;
}

SS_TEST(results_are_bit_identical_for_any_thread_count)
{
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 5, 1, 0.0, 8, 0.3);
    if (!validated(&m)) return;
    for (int avg = 0; avg < 2; avg++) {
        ss_shade_options o = { 0 };
        o.levels = 4;
        o.fields = SS_FIELD_ALL;
        o.weights_level = SS_SHADE_LEVEL_AUTO;
        o.average = (ss_shade_average)avg;
        ss_shade_result one = { 0 }, many = { 0 };
        o.threads = 1;
        int ok = run_shade(&m, &o, &one);
        o.threads = 3;
        ok = run_shade(&m, &o, &many) && ok;
        CHECK(ok && one.num_vertices > 3 * 4096, "mesh too small to split (%u vertices)", one.num_vertices);
        CHECK(ok && same_result(&one, &many), "%s: 1 and 3 threads differ", avg ? "spherical" : "linear");
        ss_shade_result_free(&one);
        ss_shade_result_free(&many);
    }
    ss_mesh_free(&m);
}

/* With approaches asked for but not NS, n_S is carried into level L and
 * through the limit mask only near the weights' support (shade.h, "n_S on
 * the support only"; the margin is argued in src/shade/support.c).  Every
 * result must still be bit-for-bit the full computation's: a margin one
 * face too thin changes n_B at the support's rim.  Shapes with much surface
 * outside the support (so that the shortcut skips something), both schemes,
 * boundaries under both rules, an EV of valence 12 on a triangle-ringed
 * pole, EVs of valence 3 and 4 on closed meshes, levels 1 to 3, K_n = K_w =
 * 1, a per-vertex p (a wider bundle), A2 and A3 too, 1 and 2 threads, with
 * and without n_L asked for (one approach alone without n_L blends in
 * place). */
SS_TEST(nS_on_the_support_only_gives_the_bits_of_nS_everywhere)
{
    static const struct {
        shape_case c;
        unsigned fields;
        int levels, k, per_vertex_p;
    } runs[] = {
        { { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 7 }, SS_FIELD_A4, 3, 0, 0 },
        { { "cc fan n=8", SS_SCHEME_CATMARK, 0, 8, 7 }, SS_FIELD_A2 | SS_FIELD_A4, 2, 0, 1 },
        { { "cc boundary fan", SS_SCHEME_CATMARK, 1, 4, 7 }, SS_FIELD_A4, 3, 0, 0 },
        { { "cc boundary fan, edge rule", SS_SCHEME_CATMARK, 5, 4, 7 }, SS_FIELD_A3 | SS_FIELD_A4, 2, 0, 0 },
        { { "cc pole n=12", SS_SCHEME_CATMARK, 2, 12, 7 }, SS_FIELD_A4, 3, 1, 0 },
        { { "cc rounded cube k=8", SS_SCHEME_CATMARK, 3, 8, 0 }, SS_FIELD_A4, 1, 0, 0 },
        { { "cc rounded cube k=8", SS_SCHEME_CATMARK, 3, 8, 0 }, SS_FIELD_A2, 2, 1, 1 },
        { { "loop fan n=7", SS_SCHEME_LOOP, 0, 7, 7 }, SS_FIELD_A4, 3, 0, 0 },
        { { "loop boundary fan", SS_SCHEME_LOOP, 1, 4, 7 }, SS_FIELD_A2 | SS_FIELD_A3 | SS_FIELD_A4, 2, 0, 1 },
        { { "loop boundary fan, edge rule", SS_SCHEME_LOOP, 5, 4, 7 }, SS_FIELD_A4, 3, 1, 0 },
        { { "loop rounded octahedron k=8", SS_SCHEME_LOOP, 4, 8, 0 }, SS_FIELD_A4, 2, 0, 0 },
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        ss_mesh m = { 0 };
        build_case(&runs[i].c, &m);
        if (!validated(&m)) continue;
        double *pv = NULL;
        ss_shade_options o = case_options(&runs[i].c, runs[i].levels, runs[i].fields);
        o.weights_level = o.normals_level = runs[i].k;
        if (runs[i].per_vertex_p) {
            pv = malloc(m.num_vertices * sizeof *pv);
            for (uint32_t v = 0; v < m.num_vertices; v++) pv[v] = 0.5 + (v % 7) * 0.5;
            o.p_vertex = pv;
        }
        for (int variant = 0; variant < 4; variant++) {
            int threads = 1 + variant % 2, with_nl = variant / 2;
            o.threads = threads;
            ss_shade_result part = { 0 }, full = { 0 };
            o.fields = runs[i].fields | (with_nl ? SS_FIELD_NL : 0);
            int ok = run_shade(&m, &o, &part);
            o.fields = runs[i].fields | SS_FIELD_NL | SS_FIELD_NS;
            ok = run_shade(&m, &o, &full) && ok;
            if (!ok) { /* run_shade has failed the test */
                ss_shade_result_free(&part);
                ss_shade_result_free(&full);
                continue;
            }
            size_t n = full.num_vertices;
            uint32_t outside = 0;
            for (int a = 0; a < SS_NUM_APPROACHES; a++)
                for (size_t v = 0; full.weight[a] && v < n; v++) outside += full.weight[a][v] == 0.0;
            CHECK(outside > n / 4, "%s: only %u of %zu weights are 0: nothing to skip", runs[i].c.name, outside, n);
            CHECK(part.subdiv_normals == NULL && full.subdiv_normals != NULL, "%s: n_S returned %s",
                  runs[i].c.name, part.subdiv_normals ? "without NS" : "missing with NS");
            CHECK(!part.limit_normals == !with_nl, "%s: n_L %s", runs[i].c.name,
                  with_nl ? "missing with NL" : "returned without NL");
            int same = part.num_vertices == n && same_doubles(part.positions, full.positions, 3 * n) &&
                       (!with_nl || same_doubles(part.limit_normals, full.limit_normals, 3 * n)) &&
                       part.num_cancelled == full.num_cancelled;
            for (int a = 0; a < SS_NUM_APPROACHES && same; a++)
                same = same_doubles(part.weight[a], full.weight[a], n) &&
                       same_doubles(part.blended[a], full.blended[a], 3 * n);
            CHECK(same, "%s, L = %d, K = %d, %d threads%s: results differ from the full computation",
                  runs[i].c.name, runs[i].levels, runs[i].k, threads, with_nl ? ", with n_L" : "");
            ss_shade_result_free(&part);
            ss_shade_result_free(&full);
        }
        free(pv);
        ss_mesh_free(&m);
    }
}

/* At two threads, when the support is found, the last level's faces are
 * written beside it, in shares taken by whichever thread is free
 * (pipeline.c, faces_beside_support).  They must be the faces of the
 * refiner's full last level (ss_child_topology_*, another code path).  The
 * shade run comes first on each shape, so that no block freed in this
 * process holds those faces from an earlier run and hides a share left
 * unwritten.  Open and closed, both schemes, levels 1 to 3. */
SS_TEST(last_level_faces_written_beside_the_support_are_the_refiners)
{
    static const struct {
        shape_case c;
        int levels;
    } runs[] = {
        { { "cc fan n=6, 9 rings", SS_SCHEME_CATMARK, 0, 6, 9 }, 3 },
        { { "cc open fan n=5, 9 rings", SS_SCHEME_CATMARK, 1, 5, 9 }, 1 },
        { { "loop fan n=9, 9 rings", SS_SCHEME_LOOP, 0, 9, 9 }, 3 },
        { { "loop open fan n=7, 9 rings", SS_SCHEME_LOOP, 1, 7, 9 }, 2 },
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        ss_mesh m = { 0 };
        build_case(&runs[i].c, &m);
        if (!validated(&m)) continue;
        ss_shade_options o = case_options(&runs[i].c, runs[i].levels, SS_FIELD_A4);
        o.threads = 2;
        ss_shade_result res = { 0 };
        ss_refiner r = { 0 };
        ss_refine_options ro = { o.scheme, o.boundary, runs[i].levels, 1, 0, 0 };
        ss_error err;
        if (run_shade(&m, &o, &res) && ss_refiner_build(&r, &m, &ro, &err) == SS_OK) {
            const ss_topology *t = &r.level[runs[i].levels];
            uint32_t zero = 0;
            for (uint32_t v = 0; v < res.num_vertices; v++) zero += res.weight[SS_APPROACH_A4][v] == 0.0;
            CHECK(zero > res.num_vertices / 4, "%s: only %u of %u weights are 0: no support to find", runs[i].c.name,
                  zero, res.num_vertices);
            int same = res.num_faces == t->num_faces &&
                       !memcmp(res.face_start, t->face_start, (t->num_faces + 1) * sizeof *t->face_start) &&
                       !memcmp(res.face_verts, t->face_verts, t->face_start[t->num_faces] * sizeof *t->face_verts);
            CHECK(same, "%s, L = %d: the level-L faces differ from the refiner's", runs[i].c.name, runs[i].levels);
        } else {
            CHECK(0, "%s: shade or refiner failed", runs[i].c.name);
        }
        ss_refiner_free(&r);
        ss_shade_result_free(&res);
        ss_mesh_free(&m);
    }
}

/* A dense last level with a 4-wide bundle (n_S and one weight: A2 or A4
 * alone, with or without n_L and n_S) keeps each vertex's position and
 * bundle in one row (pipeline.c, "interleaved"); a 5-wide bundle (A2 and
 * A4 together) keeps separate arrays.  Every component is computed by the
 * same operations either way, so A4's weights and n_B, the positions, n_L
 * and n_S must agree bit for bit.  Shapes whose weights cover every
 * vertex (the cube and octahedron, all of whose vertices are
 * extraordinary) or most of them (small fans, boundaries under both
 * rules), levels 1 to 3, 1 and 2 threads. */
SS_TEST(a_dense_last_level_in_one_row_per_vertex_gives_the_bits_of_separate_arrays)
{
    static const shape_case cases[] = {
        { "cc cube", SS_SCHEME_CATMARK, 3, 1, 0 },
        { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 2 },
        { "cc boundary fan, edge rule", SS_SCHEME_CATMARK, 5, 4, 2 },
        { "loop octahedron", SS_SCHEME_LOOP, 4, 1, 0 },
        { "loop fan n=7", SS_SCHEME_LOOP, 0, 7, 2 },
        { "loop boundary fan", SS_SCHEME_LOOP, 1, 4, 2 },
    };
    static const unsigned extra[] = { 0, SS_FIELD_NL, SS_FIELD_NL | SS_FIELD_NS };
    int compared = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        build_case(&cases[i], &m);
        if (!validated(&m)) continue;
        for (int levels = 1; levels <= 3; levels++)
            for (int variant = 0; variant < 6; variant++) {
                ss_shade_options o = case_options(&cases[i], levels, 0);
                o.weights_level = 0;
                o.threads = 1 + variant % 2;
                unsigned f = extra[variant / 2];
                ss_shade_result one = { 0 }, two = { 0 };
                o.fields = f | SS_FIELD_A4;
                int ok = run_shade(&m, &o, &one);
                o.fields = f | SS_FIELD_A2 | SS_FIELD_A4;
                ok = run_shade(&m, &o, &two) && ok;
                size_t n = one.num_vertices;
                int same = ok && n == two.num_vertices && same_doubles(one.positions, two.positions, 3 * n) &&
                           same_doubles(one.limit_normals, two.limit_normals, 3 * n) &&
                           same_doubles(one.subdiv_normals, two.subdiv_normals, 3 * n) &&
                           same_doubles(one.weight[SS_APPROACH_A4], two.weight[SS_APPROACH_A4], n) &&
                           same_doubles(one.blended[SS_APPROACH_A4], two.blended[SS_APPROACH_A4], 3 * n);
                CHECK(same, "%s, L = %d, %d threads, fields %#x: A4 alone and A2 with A4 differ", cases[i].name,
                      levels, o.threads, f | SS_FIELD_A4);
                compared += same;
                ss_shade_result_free(&one);
                ss_shade_result_free(&two);
            }
        ss_mesh_free(&m);
    }
    CHECK(compared == 6 * 3 * 6, "%d of %d comparisons made", compared, 6 * 3 * 6);
}

/* Linear averaging's last step as shade.h states it: scale to unit length
 * (one division, then three products), 0,0,0 without a direction. */
static void normalize_linear(double *a)
{
    double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double inv = len > 0.0 && isfinite(len) ? 1.0 / len : 0.0;
    a[0] *= inv, a[1] *= inv, a[2] *= inv;
}

/* The pipeline against its public layers composed by hand, bit for bit:
 * positions and n_L from ss_refine_data and ss_limit_eval,
 * n_S from ss_area_normals at level 0, ss_normals_apply at every step and
 * the limit position table (ss_limit_stencils_build_refined,
 * ss_stencils_apply), normalised as linear averaging finishes it.  The
 * layers here read stored rows (keep_last_stencils) through tables; the
 * pipeline generates the last step's rows as it goes, carries n_S with
 * A4's weight in one bundle and (4 wide, every vertex) in one row with the
 * positions, and takes the limits in one pass.  Levels 1 to 3, 1 and 2
 * threads. */
SS_TEST(pipeline_equals_its_layers_composed_by_hand)
{
    static const shape_case cases[] = {
        { "cc fan n=5", SS_SCHEME_CATMARK, 0, 5, 3 },
        { "cc boundary fan", SS_SCHEME_CATMARK, 1, 4, 3 },
        { "loop fan n=7", SS_SCHEME_LOOP, 0, 7, 3 },
        { "loop octahedron", SS_SCHEME_LOOP, 4, 1, 0 },
    };
    int compared = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ss_mesh m = { 0 };
        build_case(&cases[i], &m);
        if (!validated(&m)) continue;
        for (int levels = 1; levels <= 3; levels++) {
            ss_error e = { 0 };
            ss_refine_options ro = { 0 };
            ro.scheme = cases[i].scheme;
            ro.levels = levels;
            ro.faces_only_last_level = 1;
            ro.keep_last_stencils = 1;
            ss_refiner r;
            if (ss_refiner_build(&r, &m, &ro, &e) != SS_OK) {
                CHECK(0, "%s: refiner: %s", cases[i].name, e.message);
                continue;
            }
            size_t n = r.level[levels].num_vertices;
            double *pts = NULL, *pos = malloc(3 * n * sizeof *pos), *nl = malloc(3 * n * sizeof *nl),
                   *ns = malloc(3 * n * sizeof *ns), *cur = malloc(3 * n * sizeof *cur),
                   *next = malloc(3 * n * sizeof *next);
            int ok = ss_refine_data(&r, 0, levels, m.positions, 3, &pts, &e) == SS_OK &&
                     ss_limit_eval(&r, &(ss_limit_desc){ .points = pts, .position = pos, .normal = nl }, &e) == SS_OK;
            ss_area_normals(&r.level[0], m.positions, cur);
            for (int l = 0; l < levels; l++) {
                ss_normals_apply(ss_refiner_stencils(&r, l), cur, next, SS_AVERAGE_LINEAR, 1);
                double *t = cur;
                cur = next, next = t;
            }
            ss_limit_stencils ls;
            ok = ok && ss_limit_stencils_build_refined(&ls, &r, 1, &e) == SS_OK;
            CHECK(ok, "%s, L = %d: the layers failed: %s", cases[i].name, levels, e.message);
            if (ok) {
                ss_stencils_apply(ls.position, cur, 3, ns, 3, 3, 1);
                for (size_t v = 0; v < n; v++) normalize_linear(ns + 3 * v);
                ss_limit_stencils_free(&ls);
                for (int threads = 1; threads <= 2; threads++) {
                    ss_shade_options o = case_options(&cases[i], levels, SS_FIELD_NL | SS_FIELD_NS | SS_FIELD_A4);
                    o.weights_level = 0;
                    o.threads = threads;
                    ss_shade_result sr = { 0 };
                    if (!run_shade(&m, &o, &sr)) continue;
                    int same = sr.num_vertices == n && same_doubles(sr.positions, pos, 3 * n) &&
                               same_doubles(sr.limit_normals, nl, 3 * n) && same_doubles(sr.subdiv_normals, ns, 3 * n);
                    CHECK(same, "%s, L = %d, %d threads: positions, n_L or n_S differ from the layers'",
                          cases[i].name, levels, threads);
                    compared += same;
                    ss_shade_result_free(&sr);
                }
            }
            free(pts), free(pos), free(nl), free(ns), free(cur), free(next);
            ss_refiner_free(&r);
        }
        ss_mesh_free(&m);
    }
    CHECK(compared == 4 * 3 * 2, "%d of %d comparisons made", compared, 4 * 3 * 2);
}

/* Two quads back to back: every area normal is n + (-n) = 0, so every
 * subdivided normal is zero.  The count and the first vertex named must
 * be the same whether one thread scans the level or two split it. */
SS_TEST(zero_subdivided_normals_are_counted_and_named_for_any_thread_count)
{
    const char *dir = cli_tmpdir();
    if (!dir) SS_SKIP("no temporary directory");
    const char *obj = cli_write_file(dir, "back_to_back.obj",
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 4 3 2 1\n");
    char path[600], out[700], args[2048], want[200];
    snprintf(path, sizeof path, "%s", obj);
    snprintf(out, sizeof out, "%s/out.ply", dir);
    /* level 7: 32768 quads, 32770 vertices (a sphere's V = F + 2): more
     * than one chunk of the parallel scan */
    snprintf(want, sizeof want, "32770 subdivided normals are zero (first at vertex 0 of level 7)");
    for (int threads = 1; threads <= 2; threads++) {
        cli_result r;
        snprintf(args, sizeof args, "shade '%s' -o '%s' --levels 7 --threads %d", path, out, threads);
        cli_run(&r, args);
        CHECK(r.status == 0, "%d threads: status %d: %s", threads, r.status, r.err);
        CHECK(strstr(r.err, want) != NULL, "%d threads: no '%s' in: %s", threads, want, r.err);
    }
}

SS_TEST(p_is_the_exponent_of_b_and_a_constant_p_array_equals_global_p)
{
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 6, 1, 0.0, 4, 0.3);
    if (!validated(&m)) return;
    ss_shade_options o = { 0 };
    o.fields = SS_FIELD_A2 | SS_FIELD_A3 | SS_FIELD_A4;
    ss_shade_result r1 = { 0 }, r2 = { 0 }, rv = { 0 }, rmix = { 0 };
    int ok = run_shade(&m, &o, &r1);
    o.p = 2.5;
    ok = run_shade(&m, &o, &r2) && ok;
    double *pv = malloc(m.num_vertices * sizeof *pv);
    for (uint32_t v = 0; v < m.num_vertices; v++) pv[v] = 2.5;
    o.p = 7.0; /* ignored where p_vertex gives every vertex's p */
    o.p_vertex = pv;
    ok = run_shade(&m, &o, &rv) && ok;
    /* p = 0.5 at the EV, 3 everywhere else: b^p between the two powers. */
    for (uint32_t v = 0; v < m.num_vertices; v++) pv[v] = v == 0 ? 0.5 : 3.0;
    ok = run_shade(&m, &o, &rmix) && ok;
    if (ok) {
        uint32_t bad = 0, bad_mix = 0;
        for (int a = SS_APPROACH_A2; a <= SS_APPROACH_A4; a++)
            for (uint32_t v = 0; v < r1.num_vertices; v++) {
                double b = r1.weight[a][v];
                bad += fabs(r2.weight[a][v] - pow(b, 2.5)) > 1e-15;
                bad += rv.weight[a][v] != r2.weight[a][v];
                double lo = pow(b, 3.0), hi = pow(b, 0.5), x = rmix.weight[a][v];
                bad_mix += !(x >= lo - 1e-15 && x <= hi + 1e-15);
            }
        CHECK(bad == 0, "%u weights are not b^p or differ between p = 2.5 and a p array of 2.5", bad);
        CHECK(bad_mix == 0, "%u weights with a varying p lie outside [b^3, b^0.5]", bad_mix);
        CHECK(same_doubles(rv.blended[SS_APPROACH_A4], r2.blended[SS_APPROACH_A4], 3 * (size_t)r2.num_vertices),
              "n_B differs between p = 2.5 and a p array of 2.5");
    }
    free(pv);
    ss_shade_result_free(&r1);
    ss_shade_result_free(&r2);
    ss_shade_result_free(&rv);
    ss_shade_result_free(&rmix);
    ss_mesh_free(&m);
}

/* ---- bad input ------------------------------------------------------------- */

static void expect_error(const ss_mesh *m, const ss_shade_options *o, const char *what, const char *needle)
{
    ss_shade_result r = { 0 };
    ss_error e = { 0 };
    ss_result res = ss_shade(m, o, &r, NULL, &e);
    CHECK(res == SS_ERR_ARG, "%s: result %d (%s), want SS_ERR_ARG", what, (int)res, e.message);
    CHECK(strstr(e.message, needle) != NULL, "%s: message '%s' lacks '%s'", what, e.message, needle);
    CHECK(r.positions == NULL && r.num_vertices == 0, "%s: result not left empty", what);
}

SS_TEST(library_rejects_bad_options_with_named_errors)
{
    ss_mesh m = { 0 }, cube = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 5, 1, 0.0, 3, 0.3);
    shs_cube(&cube, 1, 0.3);
    if (!validated(&m) || !validated(&cube)) return;
    ss_shade_options o = { 0 };
    o.p = -1;
    expect_error(&m, &o, "p < 0", "p = -1");
    o.p = NAN;
    expect_error(&m, &o, "p nan", "positive and finite");
    o.p = INFINITY;
    expect_error(&m, &o, "p inf", "positive and finite");
    o.p = 1;
    double *pv = malloc(m.num_vertices * sizeof *pv);
    for (uint32_t v = 0; v < m.num_vertices; v++) pv[v] = 1.0;
    pv[3] = 0.0;
    o.p_vertex = pv;
    expect_error(&m, &o, "p_vertex 0", "vertex 3");
    pv[3] = NAN;
    expect_error(&m, &o, "p_vertex nan", "vertex 3");
    free(pv);
    o.p_vertex = NULL;
    o.levels = 3;
    o.normals_level = 4;
    expect_error(&m, &o, "normals level above L", "normals level 4");
    o.normals_level = 0;
    o.weights_level = 5;
    expect_error(&m, &o, "weights level above L", "weights level 5");
    o.weights_level = 0;
    o.levels = SS_MAX_LEVEL + 1;
    expect_error(&m, &o, "levels too high", "levels 13");
    o.levels = 2;
    o.fields = 1u << 9;
    expect_error(&m, &o, "unknown field", "field");
    o.fields = SS_FIELD_A3;
    expect_error(&cube, &o, "A3 without separation", "lowest weights level that works is 1");
    o.levels = SS_SHADE_NO_REFINEMENT;
    expect_error(&cube, &o, "A3 without separation, no levels",
                 "the lowest weights level that works is 1, which needs --levels 1");
    /* auto: uses level 1 and says so. */
    o.levels = 2;
    o.weights_level = SS_SHADE_LEVEL_AUTO;
    ss_shade_result r = { 0 };
    ss_warnings w = { 0 };
    ss_error e = { 0 };
    CHECK(ss_shade(&cube, &o, &r, &w, &e) == SS_OK, "A3 auto: %s", e.message);
    CHECK(r.weights_level[SS_APPROACH_A3] == 1, "A3 auto level %d", r.weights_level[SS_APPROACH_A3]);
    int said = 0;
    for (size_t i = 0; i < w.count; i++) said |= strstr(w.lines[i], "auto uses level 1") != NULL;
    CHECK(said, "no warning names the auto level");
    ss_warnings_free(&w);
    ss_shade_result_free(&r);
    /* a3_level_fallback: level 0 does not separate the cube's EVs; 1 takes
     * level 1 silently, 2 says so, anything else is refused. */
    o.weights_level = 0;
    for (int fb = 1; fb <= 2; fb++) {
        o.a3_level_fallback = fb;
        CHECK(ss_shade(&cube, &o, &r, &w, &e) == SS_OK, "A3 fallback %d: %s", fb, e.message);
        CHECK(r.weights_level[SS_APPROACH_A3] == 1, "A3 fallback %d: level %d", fb, r.weights_level[SS_APPROACH_A3]);
        said = 0;
        for (size_t i = 0; i < w.count; i++) said |= strstr(w.lines[i], "weights level 0 leaves") != NULL;
        CHECK(said == (fb == 2), "A3 fallback %d: warned %d", fb, said);
        ss_warnings_free(&w);
        ss_shade_result_free(&r);
    }
    o.a3_level_fallback = 3;
    expect_error(&cube, &o, "a3_level_fallback 3", "a3_level_fallback 3");
    o.a3_level_fallback = 0;
    ss_mesh_free(&m);
    ss_mesh_free(&cube);
}

/* ---- the command ------------------------------------------------------------- */

static int count_lines(const char *path, const char *prefix)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[512];
    int n = 0;
    size_t k = strlen(prefix);
    while (fgets(line, sizeof line, f)) n += strncmp(line, prefix, k) == 0;
    fclose(f);
    return n;
}

SS_TEST(cli_shade_writes_fields_and_exits_2_on_bad_input)
{
    const char *dir = cli_tmpdir();
    if (!dir) SS_SKIP("no temporary directory");
    char fan[512], cube[512], out[600], args[2048];
    ss_mesh m = { 0 };
    shs_fan(&m, SS_SCHEME_CATMARK, 5, 1, 0.0, 3, 0.3);
    snprintf(fan, sizeof fan, "%s/fan.obj", dir);
    CHECK(shs_write_obj(&m, fan) == 0, "cannot write %s", fan);
    uint32_t nv0 = m.num_vertices;
    ss_mesh_free(&m);
    shs_cube(&m, 1, 0.3);
    snprintf(cube, sizeof cube, "%s/cube.obj", dir);
    CHECK(shs_write_obj(&m, cube) == 0, "cannot write %s", cube);
    ss_mesh_free(&m);
    cli_result r;

    /* Success: OBJ with as many vn as v lines; PLY with the documented
     * properties. */
    snprintf(out, sizeof out, "%s/out.obj", dir);
    snprintf(args, sizeof args, "shade '%s' -o '%s' --levels 2", fan, out);
    cli_run(&r, args);
    CHECK(r.status == 0, "shade OBJ: status %d: %s", r.status, r.err);
    int nv = count_lines(out, "v "), nvn = count_lines(out, "vn ");
    CHECK(nv > 0 && nv == nvn, "OBJ: %d v lines, %d vn lines", nv, nvn);
    snprintf(out, sizeof out, "%s/out.ply", dir);
    snprintf(args, sizeof args, "shade '%s' -o '%s' --levels 2 --all-fields --ascii --normals A3", fan, out);
    cli_run(&r, args);
    CHECK(r.status == 0, "shade PLY: status %d: %s", r.status, r.err);
    static const char *const props[] = { "property float weight", "property float nl_x", "property float ns_z",
                                         "property float a1_weight", "property float a3_y", "property float a4_weight" };
    for (size_t i = 0; i < sizeof props / sizeof props[0]; i++)
        CHECK(count_lines(out, props[i]) == 1, "PLY header lacks '%s'", props[i]);

    /* p-file accepted. */
    char pf_text[256];
    snprintf(pf_text, sizeof pf_text, "# p per vertex\n0 2.0\n%u 0.5   # last vertex\n\n", nv0 - 1);
    const char *pf = cli_write_file(dir, "ok.p", pf_text);
    snprintf(args, sizeof args, "shade '%s' -o '%s/p.obj' --levels 1 --p-file '%s'", fan, dir, pf);
    cli_run(&r, args);
    CHECK(r.status == 0, "p-file: status %d: %s", r.status, r.err);

    /* Bad input: exit status 2 and a message naming the problem. */
    struct bad { const char *extra; const char *needle; } bads[] = {
        { "--p 0", "--p must be a positive" },
        { "--p -1", "--p must be a positive" },
        { "--p nan", "--p must be a positive" },
        { "--p inf", "--p must be a positive" },
        { "--levels 2 --normals-level 3", "--normals-level 3 is above --levels 2" },
        { "--levels 2 --weights-level 4", "--weights-level 4 is above --levels 2" },
        { "--normals A5", "--normals must be" },
        { "--average cubic", "--average must be" },
        { "--weights-level x", "--weights-level must be" },
    };
    for (size_t i = 0; i < sizeof bads / sizeof bads[0]; i++) {
        snprintf(args, sizeof args, "shade '%s' -o '%s/bad.obj' %s", fan, dir, bads[i].extra);
        cli_run(&r, args);
        CHECK(r.status == 2, "'%s': status %d", bads[i].extra, r.status);
        CHECK(strstr(r.err, bads[i].needle) != NULL, "'%s': stderr '%s' lacks '%s'", bads[i].extra, r.err,
              bads[i].needle);
    }
    /* A3 takes the lowest level that separates the cube's EVs by itself,
     * silently; a level the user chose that does not work is named in a
     * warning; no level up to L working is still a refusal. */
    snprintf(args, sizeof args, "shade '%s' -o '%s/a3.obj' --normals A3 --levels 2", cube, dir);
    cli_run(&r, args);
    CHECK(r.status == 0 && !strstr(r.err, "A3"), "A3 at its own level: status %d: %s", r.status, r.err);
    snprintf(args, sizeof args, "shade '%s' -o '%s/a3.ply' --all-fields --levels 2 --weights-level 0", cube, dir);
    cli_run(&r, args);
    CHECK(r.status == 0 && strstr(r.err, "subshade shade: warning: A3: weights level 0 leaves") &&
          strstr(r.err, "A3 uses level 1"), "A3 at a level asked for: status %d: %s", r.status, r.err);
    snprintf(args, sizeof args, "shade '%s' -o '%s/bad.obj' --normals A3 --levels 0", cube, dir);
    cli_run(&r, args);
    CHECK(r.status == 2 && strstr(r.err, "lowest weights level that works is 1, which needs --levels 1"),
          "A3 without separation: status %d: %s", r.status, r.err);
    snprintf(args, sizeof args, "shade '%s' -o '%s/auto.obj' --normals A3 --levels 2 --weights-level auto", cube, dir);
    cli_run(&r, args);
    CHECK(r.status == 0 && strstr(r.err, "auto uses level 1"), "A3 auto: status %d: %s", r.status, r.err);

    struct badp { const char *text; const char *needle; } badps[] = {
        { "0 1\nx 2\n", "bad1.p:2: expected 'vertex_index p'" },
        { "# c\n\n1\n", "bad2.p:3: missing p" },
        { "1 0\n", "bad3.p:1: p = 0 for vertex 1 must be positive" },
        { "1 2 3\n", "bad4.p:1: unexpected" },
        { "99999 2\n", "bad5.p:1: vertex 99999 out of range" },
        { "1 2\n1 3\n", "bad6.p:2: vertex 1 already given on line 1" },
        { "2 nan\n", "bad7.p:1: p = nan" },
    };
    for (size_t i = 0; i < sizeof badps / sizeof badps[0]; i++) {
        char name[32];
        snprintf(name, sizeof name, "bad%zu.p", i + 1);
        const char *path = cli_write_file(dir, name, badps[i].text);
        snprintf(args, sizeof args, "shade '%s' -o '%s/bad.obj' --p-file '%s'", fan, dir, path);
        cli_run(&r, args);
        CHECK(r.status == 2, "p-file %s: status %d", name, r.status);
        CHECK(strstr(r.err, badps[i].needle) != NULL, "p-file %s: stderr '%s' lacks '%s'", name, r.err,
              badps[i].needle);
    }
    snprintf(args, sizeof args, "shade '%s' -o '%s/bad.obj' --p-file '%s/missing.p'", fan, dir, dir);
    cli_run(&r, args);
    CHECK(r.status == 2 && strstr(r.err, "missing.p"), "missing p-file: status %d: %s", r.status, r.err);
    /* Nothing half-written under the failing runs' output name. */
    char bad_out[600];
    snprintf(bad_out, sizeof bad_out, "%s/bad.obj", dir);
    struct stat st;
    CHECK(stat(bad_out, &st) != 0, "a failing run left %s behind", bad_out);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    CHECK(system(args) == 0, "cannot clean %s", dir);
}

int main(void)
{
    SS_RUN(a3_a4_b_is_one_and_nB_is_nS_at_every_extraordinary_point);
    SS_RUN(nB_equals_nL_exactly_outside_the_support);
    SS_RUN(a1_is_one_at_eps_but_only_c0_a2_is_c1);
    SS_RUN(a2_b_at_an_isolated_ep_is_wn_not_one);
    SS_RUN(spherical_mean_matches_slerp_and_its_defining_equation);
    SS_RUN(linear_and_spherical_averaging_differ_by_a_tiny_angle_on_smooth_meshes);
    SS_RUN(normals_are_unit_finite_and_on_the_winding_side);
    SS_RUN(a_flat_mesh_has_every_normal_exactly_up);
    SS_RUN(theorem1_nL_diverges_by_mu_over_lambda_squared_nS_and_nB_stay_bounded);
    SS_RUN(results_are_bit_identical_for_any_thread_count);
    SS_RUN(nS_on_the_support_only_gives_the_bits_of_nS_everywhere);
    SS_RUN(last_level_faces_written_beside_the_support_are_the_refiners);
    SS_RUN(a_dense_last_level_in_one_row_per_vertex_gives_the_bits_of_separate_arrays);
    SS_RUN(pipeline_equals_its_layers_composed_by_hand);
    SS_RUN(zero_subdivided_normals_are_counted_and_named_for_any_thread_count);
    SS_RUN(p_is_the_exponent_of_b_and_a_constant_p_array_equals_global_p);
    SS_RUN(library_rejects_bad_options_with_named_errors);
    SS_RUN(cli_shade_writes_fields_and_exits_2_on_bad_input);
    SS_TEST_EXIT();
}
