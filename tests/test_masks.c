/* tests/test_masks.c - refinement and limit masks against closed forms.
 *
 * 1. Affine invariance: every refinement stencil row and every limit
 *    position row sums to 1, every tangent row to 0 (1e-12, relative to the
 *    row's L1 norm for tangents), on every test shape, both schemes, both
 *    boundary modes.
 * 2. Catmull-Clark in regular regions is the uniform bicubic B-spline
 *    [Catmull & Clark 1978]: on a 16x16 quad grid with pseudo-random control
 *    points, the limit position at every level-0..3 vertex of the interior
 *    equals S(u,v) = sum P_ij N(u-i) N(v-j) at the vertex's dyadic parameter,
 *    N the centred uniform cubic B-spline written from its piecewise formula
 *    (de Boor, "A Practical Guide to Splines", uniform case), and both limit
 *    tangents are one fixed multiple c of the B-spline's derivative along the
 *    vertex's ring edges 0 and 1 (so cross(tan_u, tan_v) is along the
 *    B-spline normal).
 * 3. Loop in regular regions is the quartic three-direction box spline
 *    M = M_{222} [Loop 1987]: S(x) = sum P_k M(x-k) on the lattice spanned by
 *    (1,0),(0,1),(1,1).  M is evaluated here, independently of any
 *    subdivision mask, as the convolution of two Courant hat functions
 *    (M_{Xi u Xi'} = M_Xi * M_Xi' and M_{111} is the hat; de Boor, Hollig &
 *    Riemenschneider, "Box Splines", 1993, ch. 1), integrated exactly on a
 *    1/8 lattice.  At lattice points this gives the known values
 *    M(0) = 1/2, M(ring) = 1/12 (checked), i.e. limit = 1/2 v + 1/12 sum of
 *    the 6 neighbours.  Tangents: in the equilateral picture of the lattice
 *    the box spline is invariant under the 12 symmetries of the hexagon, so
 *    the gradient of M at a ring point y is parallel to y; M is C^2 with
 *    support the open 2-ring hexagon, so D M vanishes on lattice points other
 *    than the centre and its 6 neighbours; linear precision (sum_k k M(x-k)
 *    = x) fixes the constant: D_xi S(0) = 1/3 sum_k cos(theta_k - phi) P_k
 *    for a unit direction xi at angle phi, theta_k the angle of neighbour k.
 *    So tan_u is a multiple of the derivative along ring edge 0 and tan_v the
 *    same multiple of the derivative along the direction 90 degrees further
 *    (2 e_1 - e_0)/sqrt(3) in lattice terms (e_i the ring edge vectors);
 *    checked at level-0..3 vertices with the convolution's exact derivative.
 */
#include "check.h"
#include "support/shapes.h"

#include <subshade/limit.h>

#define TOL 1e-12

static double row_sum(const ss_stencils *s, uint32_t r, double *l1)
{
    double sum = 0, a = 0;
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH], n;
    const double *wr;
    ss_stencils_row(s, r, scratch, &n, &wr);
    for (uint32_t j = 0; j < n; j++) {
        double w = wr[j];
        sum += w;
        a += fabs(w);
    }
    if (l1)
        *l1 = a;
    return sum;
}

static int row_indices_ok(const ss_stencils *s, uint32_t r)
{
    uint32_t scratch[SS_STENCILS_ROW_SCRATCH], n;
    const uint32_t *ix = ss_stencils_row(s, r, scratch, &n, NULL);
    for (uint32_t j = 0; j < n; j++)
        if (ix[j] >= ss_stencils_num_src(s))
            return 0;
    return 1;
}

SS_TEST(every_mask_row_sums_to_one_tangents_to_zero)
{
    double worst_ref = 0, worst_pos = 0, worst_tan = 0;
    size_t rows = 0;
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        const ss_test_shape *sh = &ss_test_shapes[i];
        ss_mesh m = {0};
        sh->build(&m);
        for (int s = 0; s < 2; s++) {
            if (!(sh->schemes & (1u << s)))
                continue;
            for (int b = 0; b < 2; b++) {
                ss_refine_options o = {0};
                o.scheme = (ss_scheme)s;
                o.boundary = (ss_boundary)b;
                o.levels = 2;
                ss_refiner r = {0};
                ss_error err = {0};
                if (ss_refiner_build(&r, &m, &o, &err) != SS_OK) {
                    CHECK(0, "%s: %s", sh->name, err.message);
                    continue;
                }
                for (int l = 0; l < r.levels; l++) {
                    const ss_stencils *st = ss_refiner_stencils(&r, l);
                    CHECK(ss_stencils_num_rows(st) == r.level[l + 1].num_vertices &&
                              ss_stencils_num_src(st) == r.level[l].num_vertices,
                          "%s level %d: stencil table %u x %u", sh->name, l, ss_stencils_num_rows(st),
                          ss_stencils_num_src(st));
                    for (uint32_t row = 0; row < ss_stencils_num_rows(st); row++, rows++) {
                        double e = fabs(row_sum(st, row, NULL) - 1);
                        worst_ref = e > worst_ref ? e : worst_ref;
                        CHECK(e <= TOL && row_indices_ok(st, row),
                              "%s %s level %d row %u: sum - 1 = %.3g", sh->name,
                              ss_scheme_name((ss_scheme)s), l, row, e);
                    }
                }
                for (int l = 1; l <= r.levels; l++) {
                    ss_limit_stencils ls = {0};
                    if (ss_limit_stencils_build(&ls, &r.level[l], (ss_scheme)s, (ss_boundary)b, 1,
                                                &err) != SS_OK) {
                        CHECK(0, "%s level %d limit: %s", sh->name, l, err.message);
                        continue;
                    }
                    for (uint32_t v = 0; v < ss_stencils_num_rows(ls.position); v++) {
                        double l1u, l1v;
                        double ep = fabs(row_sum(ls.position, v, NULL) - 1);
                        double eu = fabs(row_sum(ls.tangent_u, v, &l1u)) / (l1u > 1 ? l1u : 1);
                        double ev = fabs(row_sum(ls.tangent_v, v, &l1v)) / (l1v > 1 ? l1v : 1);
                        worst_pos = ep > worst_pos ? ep : worst_pos;
                        worst_tan = eu > worst_tan ? eu : worst_tan;
                        worst_tan = ev > worst_tan ? ev : worst_tan;
                        CHECK(ep <= TOL && eu <= TOL && ev <= TOL && l1u > 0 && l1v > 0 &&
                                  row_indices_ok(ls.position, v),
                              "%s %s %s level %d vertex %u: position sum - 1 = %.3g, tangent "
                              "sums %.3g %.3g (L1 %.3g %.3g)",
                              sh->name, ss_scheme_name((ss_scheme)s),
                              ss_boundary_name((ss_boundary)b), l, v, ep, eu, ev, l1u, l1v);
                    }
                    ss_limit_stencils_free(&ls);
                }
                ss_refiner_free(&r);
            }
        }
        ss_mesh_free(&m);
    }
    printf("  %zu refinement rows: worst |sum-1| %.3g; limit rows: worst position %.3g, "
           "tangent %.3g\n", rows, worst_ref, worst_pos, worst_tan);
}

/* ---- shared helpers for the regular-grid checks ----------------------- */

static void cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static double norm(const double *a) { return sqrt(dot(a, a)); }

/* |t - c d| / |t| for the best c = t.d / d.d; returns c. */
static double fit_multiple(const double *t, const double *d, double *rel_err)
{
    double c = dot(t, d) / dot(d, d), r[3];
    for (int i = 0; i < 3; i++)
        r[i] = t[i] - c * d[i];
    *rel_err = norm(r) / norm(t);
    return c;
}

typedef struct regular_check {
    double pos, tan, mult, normal; /* worst errors */
    double c_ref;                  /* the mask's tangent multiple (first vertex seen) */
    int vertices;
} regular_check;

/* Compare one vertex: lim/tu/tv/nrm ours, S/D0/D1 expected (D0, D1 the
 * derivatives the two tangents must be multiples of), Sn expected normal
 * direction. */
static void check_vertex(regular_check *rc, const char *what, int level, uint32_t v,
                         const double *lim, const double *tu, const double *tv,
                         const double *nrm, const double *S, const double *D0,
                         const double *D1, const double *Sn, double scale)
{
    double d[3] = {lim[0] - S[0], lim[1] - S[1], lim[2] - S[2]};
    double ep = norm(d) / scale, eu, ev;
    double cu = fit_multiple(tu, D0, &eu), cv = fit_multiple(tv, D1, &ev);
    if (rc->vertices == 0)
        rc->c_ref = cu;
    double em = fmax(fabs(cu - rc->c_ref), fabs(cv - rc->c_ref)) / fabs(rc->c_ref);
    double n[3] = {Sn[0], Sn[1], Sn[2]}, ln = norm(n);
    for (int i = 0; i < 3; i++)
        n[i] = nrm[i] - n[i] / ln;
    double en = norm(n);
    rc->pos = fmax(rc->pos, ep);
    rc->tan = fmax(rc->tan, fmax(eu, ev));
    rc->mult = fmax(rc->mult, em);
    rc->normal = fmax(rc->normal, en);
    rc->vertices++;
    CHECK(ep <= TOL && eu <= TOL && ev <= TOL && em <= TOL && en <= TOL && rc->c_ref > 0,
          "%s level %d vertex %u: position %.3g, tangent directions %.3g %.3g, multiples %.17g "
          "%.17g (first %.17g), normal %.3g",
          what, level, v, ep, eu, ev, cu, cv, rc->c_ref, en);
}

/* ---- Catmull-Clark: uniform bicubic B-spline -------------------------- */

/* Centred uniform cubic B-spline N(t), support (-2, 2), and N'(t). */
static double bspline(double t)
{
    double a = fabs(t);
    if (a < 1)
        return 2.0 / 3.0 - a * a + 0.5 * a * a * a;
    if (a < 2)
        return (2 - a) * (2 - a) * (2 - a) / 6.0;
    return 0;
}
static double bspline_d(double t)
{
    double a = fabs(t), s = t < 0 ? -1 : 1;
    if (a < 1)
        return -2 * t + 1.5 * t * a;
    if (a < 2)
        return -s * 0.5 * (2 - a) * (2 - a);
    return 0;
}

enum { GRID = 16 };

SS_TEST(bspline_basis_is_a_partition_of_unity)
{
    for (int k = 0; k < 16; k++) {
        double t = k / 16.0, s = 0, ds = 0, lin = 0;
        for (int i = -3; i <= 3; i++) {
            s += bspline(t - i);
            ds += bspline_d(t - i);
            lin += i * bspline(t - i);
        }
        CHECK(fabs(s - 1) < 1e-15 && fabs(ds) < 1e-15 && fabs(lin - t) < 1e-15,
              "t=%g: sum %.17g, derivative sum %.3g, linear %.17g", t, s, ds, lin);
    }
    CHECK(fabs(bspline(0) - 2.0 / 3) < 1e-16 && fabs(bspline(1) - 1.0 / 6) < 1e-16,
          "N(0)=%g N(1)=%g", bspline(0), bspline(1));
}

static void cc_control(int i, int j, double *p)
{
    uint64_t k = (uint64_t)(j * (GRID + 1) + i);
    p[0] = i + 0.15 * sst_noise(201, k);
    p[1] = j + 0.15 * sst_noise(202, k);
    p[2] = 0.8 * sst_noise(203, k) + 0.3 * sin(0.7 * i) * cos(0.5 * j);
}

/* S, dS/du, dS/dv of the bicubic B-spline over cc_control at (u, v). */
static void cc_eval(double u, double v, double *S, double *Su, double *Sv)
{
    for (int c = 0; c < 3; c++)
        S[c] = Su[c] = Sv[c] = 0;
    for (int j = (int)floor(v) - 2; j <= (int)floor(v) + 2; j++)
        for (int i = (int)floor(u) - 2; i <= (int)floor(u) + 2; i++) {
            double p[3];
            cc_control(i, j, p);
            double nu = bspline(u - i), nv = bspline(v - j);
            double du = bspline_d(u - i), dv = bspline_d(v - j);
            for (int c = 0; c < 3; c++) {
                S[c] += p[c] * nu * nv;
                Su[c] += p[c] * du * nv;
                Sv[c] += p[c] * nu * dv;
            }
        }
}

/* Parameters of every level-`level` vertex: the level-0 (i, j) refined as
 * data.  In the regular interior these must be dyadic; returns 0 if not. */
static int dyadic(double x, int level, double *exact)
{
    double s = ldexp(1.0, level);
    *exact = round(x * s) / s;
    return fabs(x - *exact) <= 1e-12;
}

/* Loop control points and box-spline evaluation, defined below. */
static void loop_control(int i, int j, double *p);
static void loop_eval(double x1, double x2, double *S, double *S1, double *S2);

/* Which levels to check: control mesh (all quads / all triangles) and 1..3. */
enum { LEVELS = 3 };

static void regular_grid_test(ss_scheme scheme)
{
    ss_mesh m = {0};
    sst_grid(&m, GRID, GRID, scheme == SS_SCHEME_LOOP);
    double *param = malloc(sizeof(double) * 2 * m.num_vertices);
    if (!param)
        abort();
    for (int j = 0; j <= GRID; j++)
        for (int i = 0; i <= GRID; i++) {
            uint32_t v = (uint32_t)(j * (GRID + 1) + i);
            param[2 * v] = i;
            param[2 * v + 1] = j;
            if (scheme == SS_SCHEME_CATMARK)
                cc_control(i, j, m.positions + 3 * v);
        }
    if (scheme == SS_SCHEME_LOOP)
        for (uint32_t v = 0; v < m.num_vertices; v++)
            loop_control((int)param[2 * v], (int)param[2 * v + 1], m.positions + 3 * v);

    ss_refine_options o = {0};
    o.scheme = scheme;
    o.levels = LEVELS;
    ss_refiner r = {0};
    ss_error err = {0};
    if (ss_refiner_build(&r, &m, &o, &err) != SS_OK) {
        CHECK(0, "refiner: %s", err.message);
        ss_mesh_free(&m);
        free(param);
        return;
    }
    regular_check rc = {0};
    const char *what = scheme == SS_SCHEME_CATMARK ? "catmark grid" : "loop grid";
    for (int l = 0; l <= LEVELS; l++) {
        const ss_topology *t = &r.level[l];
        double *pts = NULL, *uv = NULL;
        ss_limit_stencils ls = {0};
        if (ss_refine_data(&r, 0, l, m.positions, 3, &pts, &err) != SS_OK ||
            ss_refine_data(&r, 0, l, param, 2, &uv, &err) != SS_OK ||
            ss_limit_stencils_build(&ls, t, scheme, SS_BOUNDARY_CORNER, 1, &err) != SS_OK) {
            CHECK(0, "level %d: %s", l, err.message);
            free(pts), free(uv);
            continue;
        }
        const size_t n = t->num_vertices;
        double *lim = malloc(sizeof(double) * 3 * n), *tu = malloc(sizeof(double) * 3 * n);
        double *tv = malloc(sizeof(double) * 3 * n), *nr = malloc(sizeof(double) * 3 * n);
        if (!lim || !tu || !tv || !nr)
            abort();
        ss_limit_desc ld = { .points = pts, .position = lim, .tangent_u = tu, .tangent_v = tv, .normal = nr,
                             .stencils = &ls };
        CHECK(ss_limit_eval(NULL, &ld, &err) == SS_OK, "%s", err.message);
        int checked = 0;
        for (uint32_t v = 0; v < n; v++) {
            double u0 = uv[2 * v], v0 = uv[2 * v + 1];
            if (u0 < 4 || u0 > GRID - 4 || v0 < 4 || v0 > GRID - 4)
                continue; /* far from the boundary only */
            double eu, ev;
            int ok = dyadic(u0, l, &eu) && dyadic(v0, l, &ev);
            CHECK(ok, "%s level %d vertex %u: parameter (%.17g, %.17g) is not dyadic", what, l,
                  v, u0, v0);
            if (!ok)
                continue;
            /* ring edges 0 and 1: their parameter-space vectors */
            uint32_t k0 = t->vert_start[v];
            CHECK(ss_valence(t, v) == (scheme == SS_SCHEME_CATMARK ? 4u : 6u),
                  "%s level %d vertex %u: valence %u in the regular region", what, l, v,
                  ss_valence(t, v));
            double d[2][2];
            for (int e = 0; e < 2; e++) {
                uint32_t w = ss_edge_other(t, t->vert_edges[k0 + (uint32_t)e], v);
                d[e][0] = uv[2 * w] - u0;
                d[e][1] = uv[2 * w + 1] - v0;
            }
            double S[3], Su[3], Sv[3], D0[3], D1[3], Sn[3];
            if (scheme == SS_SCHEME_CATMARK)
                cc_eval(eu, ev, S, Su, Sv);
            else
                loop_eval(eu, ev, S, Su, Sv);
            for (int c = 0; c < 3; c++) {
                D0[c] = d[0][0] * Su[c] + d[0][1] * Sv[c];
                double De1 = d[1][0] * Su[c] + d[1][1] * Sv[c];
                /* Catmull-Clark: ring edge 1 is ring edge 0 turned by 90 degrees;
                 * Loop: the direction 90 degrees from edge 0 is (2 e_1 - e_0)/sqrt 3 */
                D1[c] = scheme == SS_SCHEME_CATMARK ? De1 : (2 * De1 - D0[c]) / sqrt(3.0);
            }
            cross(Su, Sv, Sn);
            check_vertex(&rc, what, l, v, lim + 3 * v, tu + 3 * v, tv + 3 * v, nr + 3 * v, S,
                         D0, D1, Sn, GRID);
            checked++;
        }
        const int side = (GRID - 8) * (1 << l) + 1;
        CHECK(checked == side * side, "%s level %d: %d interior vertices checked, want %d",
              what, l, checked, side * side);
        free(lim), free(tu), free(tv), free(nr), free(pts), free(uv);
        ss_limit_stencils_free(&ls);
    }
    printf("  %s: %d vertices, levels 0..%d: worst position %.3g (relative to %d), tangent "
           "direction %.3g, tangent multiple spread %.3g (multiple %.17g), normal %.3g\n",
           what, rc.vertices, LEVELS, rc.pos, GRID, rc.tan, rc.mult, rc.c_ref, rc.normal);
    ss_refiner_free(&r);
    ss_mesh_free(&m);
    free(param);
}

SS_TEST(catmark_regular_limit_is_bicubic_bspline)
{
    regular_grid_test(SS_SCHEME_CATMARK);
}

/* ---- Loop: quartic three-direction box spline -------------------------- */

/* Courant hat on the three-direction lattice, lattice coordinates:
 * 1 at 0, 0 at the other lattice points, linear on each triangle. */
static double hat(double y1, double y2)
{
    double m = fmax(fabs(y1), fmax(fabs(y2), fabs(y1 - y2)));
    return m < 1 ? 1 - m : 0;
}
/* Its gradient at a point inside a triangle (not on an edge). */
static void hat_grad(double y1, double y2, double *g)
{
    double a = fabs(y1), b = fabs(y2), c = fabs(y1 - y2);
    g[0] = g[1] = 0;
    if (fmax(a, fmax(b, c)) >= 1)
        return;
    if (a >= b && a >= c)
        g[0] = y1 < 0 ? 1 : -1;
    else if (b >= c)
        g[1] = y2 < 0 ? 1 : -1;
    else {
        double s = y1 - y2 < 0 ? 1 : -1;
        g[0] = s;
        g[1] = -s;
    }
}

enum { NF = 8 };               /* the evaluation lattice is (1/NF) Z^2; levels <= 3 */
enum { TB = 2 * NF };          /* table half-width: M's support is |z| < 2 */
static double Mtab[2 * TB + 1][2 * TB + 1], Mg1[2 * TB + 1][2 * TB + 1],
    Mg2[2 * TB + 1][2 * TB + 1];
static int mtab_ready;

/* M(z) = (hat * hat)(z) and its gradient (grad hat) * hat, for z on the
 * (1/NF) lattice: the integrand is quadratic (value) / linear (gradient) on
 * each triangle of the (1/NF) three-direction triangulation, so the
 * edge-midpoint rule (value) and the centroid rule (gradient) are exact. */
static void mtab_build(void)
{
    if (mtab_ready)
        return;
    const double area = 0.5 / (NF * NF);
    for (int za = -TB; za <= TB; za++)
        for (int zb = -TB; zb <= TB; zb++) {
            double z1 = (double)za / NF, z2 = (double)zb / NF, val = 0, g1 = 0, g2 = 0;
            for (int a = -NF; a < NF; a++)
                for (int b = -NF; b < NF; b++)
                    for (int tri = 0; tri < 2; tri++) {
                        double p[3][2] = {{a, b}, {a + 1, b + 1}, {a + 1, b}};
                        if (tri)
                            p[2][0] = a, p[2][1] = b + 1;
                        for (int k = 0; k < 3; k++)
                            p[k][0] /= NF, p[k][1] /= NF;
                        double s = 0, cx = 0, cy = 0;
                        for (int k = 0; k < 3; k++) {
                            double mx = 0.5 * (p[k][0] + p[(k + 1) % 3][0]);
                            double my = 0.5 * (p[k][1] + p[(k + 1) % 3][1]);
                            s += hat(mx, my) * hat(z1 - mx, z2 - my);
                            cx += p[k][0] / 3;
                            cy += p[k][1] / 3;
                        }
                        val += area * s / 3;
                        double g[2];
                        hat_grad(z1 - cx, z2 - cy, g);
                        double h = hat(cx, cy);
                        g1 += area * h * g[0];
                        g2 += area * h * g[1];
                    }
            Mtab[za + TB][zb + TB] = val;
            Mg1[za + TB][zb + TB] = g1;
            Mg2[za + TB][zb + TB] = g2;
        }
    mtab_ready = 1;
}

/* M and its gradient at z = (a/NF, b/NF); zero outside the table. */
static double Mat(int a, int b, double *g)
{
    if (a < -TB || a > TB || b < -TB || b > TB) {
        if (g)
            g[0] = g[1] = 0;
        return 0;
    }
    if (g) {
        g[0] = Mg1[a + TB][b + TB];
        g[1] = Mg2[a + TB][b + TB];
    }
    return Mtab[a + TB][b + TB];
}

static void loop_control(int i, int j, double *p)
{
    uint64_t k = (uint64_t)(j * (GRID + 1) + i);
    /* the lattice drawn equilateral, then jittered */
    p[0] = i - 0.5 * j + 0.12 * sst_noise(301, k);
    p[1] = 0.8660254037844386 * j + 0.12 * sst_noise(302, k);
    p[2] = 0.7 * sst_noise(303, k) + 0.3 * sin(0.6 * i) * cos(0.4 * j);
}

/* S = sum P_k M(x - k) and its lattice-coordinate partial derivatives at a
 * point x of the (1/NF) lattice. */
static void loop_eval(double x1, double x2, double *S, double *S1, double *S2)
{
    mtab_build();
    int a = (int)lround(x1 * NF), b = (int)lround(x2 * NF);
    for (int c = 0; c < 3; c++)
        S[c] = S1[c] = S2[c] = 0;
    for (int j = (int)floor(x2) - 2; j <= (int)floor(x2) + 3; j++)
        for (int i = (int)floor(x1) - 2; i <= (int)floor(x1) + 3; i++) {
            double g[2], p[3];
            double w = Mat(a - NF * i, b - NF * j, g);
            if (w == 0 && g[0] == 0 && g[1] == 0)
                continue;
            loop_control(i, j, p);
            for (int c = 0; c < 3; c++) {
                S[c] += w * p[c];
                S1[c] += g[0] * p[c];
                S2[c] += g[1] * p[c];
            }
        }
}

/* The evaluator itself: the known lattice values, partition of unity, linear
 * precision and the gradient's sums, at every point of the 1/8 lattice. */
SS_TEST(box_spline_evaluator_matches_known_values)
{
    mtab_build();
    CHECK(fabs(Mat(0, 0, NULL) - 0.5) < 1e-15, "M(0) = %.17g, want 1/2", Mat(0, 0, NULL));
    static const int ring[6][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1}, {0, -1}};
    for (int k = 0; k < 6; k++) {
        double g[2];
        double v = Mat(NF * ring[k][0], NF * ring[k][1], g);
        CHECK(fabs(v - 1.0 / 12) < 1e-15, "M(ring %d) = %.17g, want 1/12", k, v);
        /* gradient at ring point k: D_xi M(y) = -1/3 y.xi in the equilateral metric;
         * in lattice coordinates d/dx1 = xi (1,0), d/dx2 = xi (-1/2, sqrt3/2) */
        double y[2] = {ring[k][0] - 0.5 * ring[k][1], 0.8660254037844386 * ring[k][1]};
        double w1 = -y[0] / 3, w2 = -(-0.5 * y[0] + 0.8660254037844386 * y[1]) / 3;
        CHECK(fabs(g[0] - w1) < 1e-15 && fabs(g[1] - w2) < 1e-15,
              "grad M(ring %d) = (%.17g, %.17g), want (%.17g, %.17g)", k, g[0], g[1], w1, w2);
    }
    /* second ring and beyond: zero (support is the open 2-ring hexagon) */
    CHECK(Mat(2 * NF, 0, NULL) == 0 && Mat(2 * NF, NF, NULL) == 0 && Mat(NF, -NF, NULL) == 0,
          "M on the 2-ring: %g %g %g", Mat(2 * NF, 0, NULL), Mat(2 * NF, NF, NULL),
          Mat(NF, -NF, NULL));
    double worst = 0;
    for (int a = 0; a < NF; a++)
        for (int b = 0; b < NF; b++) {
            double s = 0, s1 = 0, s2 = 0, l1 = 0, l2 = 0, g11 = 0, g12 = 0, g21 = 0, g22 = 0;
            for (int i = -3; i <= 3; i++)
                for (int j = -3; j <= 3; j++) {
                    double g[2], w = Mat(a - NF * i, b - NF * j, g);
                    s += w;
                    s1 += g[0];
                    s2 += g[1];
                    l1 += i * w;
                    l2 += j * w;
                    g11 += i * g[0];
                    g12 += i * g[1];
                    g21 += j * g[0];
                    g22 += j * g[1];
                }
            double x1 = (double)a / NF, x2 = (double)b / NF;
            double e = fmax(fmax(fabs(s - 1), fmax(fabs(s1), fabs(s2))),
                            fmax(fmax(fabs(l1 - x1), fabs(l2 - x2)),
                                 fmax(fmax(fabs(g11 - 1), fabs(g22 - 1)),
                                      fmax(fabs(g12), fabs(g21)))));
            worst = fmax(worst, e);
            CHECK(e < 1e-14, "x = (%g, %g): partition %.17g, linear (%.17g, %.17g)", x1, x2, s,
                  l1, l2);
        }
    printf("  box spline evaluator: worst reproduction error %.3g\n", worst);
}

SS_TEST(loop_regular_limit_is_quartic_box_spline)
{
    regular_grid_test(SS_SCHEME_LOOP);
}

int main(void)
{
    SS_RUN(every_mask_row_sums_to_one_tangents_to_zero);
    SS_RUN(bspline_basis_is_a_partition_of_unity);
    SS_RUN(catmark_regular_limit_is_bicubic_bspline);
    SS_RUN(box_spline_evaluator_matches_known_values);
    SS_RUN(loop_regular_limit_is_quartic_box_spline);
    SS_TEST_EXIT();
}
