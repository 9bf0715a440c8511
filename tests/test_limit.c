/* Limit evaluation: straight from the topology it gives the same bits as
 * through the stencil tables, and from the parent level (faces-only last
 * level) the same bits as from the full last level; the vertex's own weight w_n is n/(n+5) for
 * interior Catmull-Clark vertices and 2/3 on a boundary; unused vertices stay. */
#include "check.h"
#include "shapes.h"
#include "subshade.h"

/* ss_limit_eval of positions, tangents and normals (o[0..3]) through the
 * tables ls, or (ls NULL) from r's last level. */
static ss_result eval4(const ss_refiner *r, const ss_limit_stencils *ls, const double *p, double *const *o,
                       uint32_t *degenerate, int threads, ss_error *e)
{
    ss_limit_desc d = { .points = p, .position = o[0], .tangent_u = o[1], .tangent_v = o[2], .normal = o[3],
                        .num_degenerate = degenerate, .stencils = ls, .threads = threads };
    return ss_limit_eval(r, &d, e);
}

/* 4-wide data d4 through the position mask (ss_limit_eval's data) into o4,
 * positions into pos (may be NULL); where/mask as in ss_limit_desc. */
static ss_result eval_data(const ss_refiner *r, const ss_limit_stencils *ls, const double *p, double *pos,
                           const double *d4, size_t width, double *o4, const uint8_t *where, uint8_t mask, int threads,
                           ss_error *e)
{
    ss_limit_desc d = { .points = p, .position = pos, .data = d4, .width = width, .data_out = o4, .where = where,
                        .where_mask = mask, .stencils = ls, .threads = threads };
    return ss_limit_eval(r, &d, e);
}

/* With a `where`, the data's limit is the table's at the vertices chosen and
 * data_out is untouched elsewhere, from the parent, the full level and the
 * tables alike. */
static int where_gives_the_bits(const char *name, ss_scheme scheme, ss_boundary boundary, int levels,
                                const ss_refiner *lite, const ss_refiner *full, const ss_limit_stencils *lf,
                                const double *p, const double *d4, const double *t4)
{
    ss_error e;
    size_t nv = lite->level[levels].num_vertices;
    uint8_t *where = malloc(nv + 1);
    double *o = malloc(4 * nv * sizeof(double) + 8);
    for (size_t v = 0; v < nv; v++) where[v] = (uint8_t)(v % 3 == 0 ? 2 : v % 3 == 1 ? 1 : 3);
    int same = 1;
    for (int way = 0; way < 3; way++) {
        for (size_t i = 0; i < 4 * nv; i++) o[i] = -7.0;
        CHECK(eval_data(way == 0 ? lite : full, way == 2 ? lf : NULL, p, NULL, d4, 4, o, where, 2, way + 1, &e) ==
                  SS_OK,
              "%s", e.message);
        for (size_t v = 0; v < nv; v++)
            for (int k = 0; k < 4; k++)
                same &= (where[v] & 2) ? o[4 * v + k] == t4[4 * v + k] : o[4 * v + k] == -7.0;
    }
    CHECK(same, "%s %s %s level %d: the data's limit with a where differs from the table's", name,
          ss_scheme_name(scheme), ss_boundary_name(boundary), levels);
    free(where), free(o);
    return same;
}

static void grid(ss_mesh *m, uint32_t n, int triangles)
{
    ss_error e;
    uint32_t nv = (n + 1) * (n + 1), nf = triangles ? 2 * n * n : n * n;
    if (ss_mesh_alloc(m, nv + 1, nf, triangles ? 6 * n * n : 4 * n * n, &e) != SS_OK) abort(); /* +1: unused */
    for (uint32_t j = 0; j <= n; j++)
        for (uint32_t i = 0; i <= n; i++) {
            double *p = m->positions + 3 * (j * (n + 1) + i);
            p[0] = i, p[1] = j, p[2] = 0.3 * sin(1.7 * i + 2.3 * j);
        }
    m->positions[3 * nv] = 99; /* the unused vertex */
    uint32_t f = 0, c = 0;
    for (uint32_t j = 0; j < n; j++)
        for (uint32_t i = 0; i < n; i++) {
            uint32_t a = j * (n + 1) + i, b = a + 1, d = a + n + 1, cc = d + 1;
            if (triangles) {
                uint32_t t[6] = { a, b, cc, a, cc, d };
                for (int s = 0; s < 2; s++) {
                    m->face_start[f++] = c;
                    for (int k = 0; k < 3; k++) m->face_verts[c++] = t[3 * s + k];
                }
            } else {
                m->face_start[f++] = c;
                m->face_verts[c++] = a, m->face_verts[c++] = b, m->face_verts[c++] = cc, m->face_verts[c++] = d;
            }
        }
    m->face_start[f] = c;
}

static void compare(const ss_mesh *m, ss_scheme scheme, ss_boundary boundary, int levels)
{
    ss_refine_options o = { 0 };
    o.scheme = scheme, o.boundary = boundary, o.levels = levels;
    ss_refiner r;
    ss_error e = { 0 };
    CHECK(ss_refiner_build(&r, m, &o, &e) == SS_OK, "%s", e.message);
    const ss_topology *t = &r.level[levels];
    double *p = NULL;
    ss_refine_data(&r, 0, levels, m->positions, 3, &p, &e);
    size_t n3 = 3 * (size_t)t->num_vertices;
    double *a[4], *b[4];
    for (int i = 0; i < 4; i++) a[i] = calloc(n3, sizeof(double)), b[i] = calloc(n3, sizeof(double));
    ss_limit_stencils ls;
    CHECK(ss_limit_stencils_build(&ls, t, scheme, boundary, 1, &e) == SS_OK, "%s", e.message);
    uint32_t da = 0, db = 0;
    CHECK(eval4(NULL, &ls, p, a, &da, 1, &e) == SS_OK, "%s", e.message);
    CHECK(eval4(&r, NULL, p, b, &db, 2, &e) == SS_OK, "%s", e.message);
    for (int i = 0; i < 4; i++)
        CHECK(memcmp(a[i], b[i], n3 * sizeof(double)) == 0, "%s %s level %d: output %d differs", ss_scheme_name(scheme),
              ss_boundary_name(boundary), levels, i);
    /* unused vertices have no tangents: theirs are the only degenerate normals */
    uint32_t unused = 0;
    for (uint32_t v = 0; v < t->num_vertices; v++) unused += (t->vert_flags[v] & SS_VFLAG_UNUSED) != 0;
    CHECK(da == unused && db == unused, "degenerate normals %u %u, unused vertices %u", da, db, unused);
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        uint8_t fl = t->vert_flags[v];
        double w = ls.self_weight[v], n = ss_valence(t, v);
        if (fl & SS_VFLAG_UNUSED) {
            CHECK(w == 1.0 && a[0][3 * v] == p[3 * v], "unused vertex %u moved", v);
        } else if ((fl & SS_VFLAG_CORNER) && boundary == SS_BOUNDARY_CORNER) {
            CHECK(w == 1.0, "corner %u weight %g", v, w);
        } else if (fl & SS_VFLAG_BOUNDARY) {
            CHECK(fabs(w - 2.0 / 3.0) < 1e-15, "boundary %u weight %g", v, w);
        } else if (scheme == SS_SCHEME_CATMARK) {
            CHECK(fabs(w - n / (n + 5.0)) < 1e-15, "vertex %u valence %g weight %g", v, n, w);
        }
    }
    ss_limit_stencils_free(&ls);
    for (int i = 0; i < 4; i++) free(a[i]), free(b[i]);
    free(p);
    ss_refiner_free(&r);
}

SS_TEST(direct_evaluation_equals_the_tables_bit_for_bit)
{
    ss_mesh dm = { 0 }, q = { 0 }, tr = { 0 };
    ss_error e;
    CHECK(ss_default_mesh(&dm, &e) == SS_OK, "default mesh");
    grid(&q, 6, 0);
    grid(&tr, 6, 1);
    for (int l = 1; l <= 3; l++) {
        compare(&dm, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, l);
        for (int bnd = 0; bnd < 2; bnd++) {
            compare(&q, SS_SCHEME_CATMARK, (ss_boundary)bnd, l);
            compare(&tr, SS_SCHEME_LOOP, (ss_boundary)bnd, l);
        }
    }
    compare(&q, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 0); /* all quads: level 0 works */
    ss_mesh_free(&dm);
    ss_mesh_free(&q);
    ss_mesh_free(&tr);
}

SS_TEST(limit_needs_quads_or_triangles)
{
    ss_mesh dm = { 0 };
    ss_error e = { 0 };
    ss_default_mesh(&dm, &e);
    ss_refiner r;
    ss_refine_options o = { 0 };
    CHECK(ss_refiner_build(&r, &dm, &o, &e) == SS_OK, "%s", e.message);
    double out[3 * 64];
    ss_limit_desc d = { .points = dm.positions, .position = out };
    ss_result res = ss_limit_eval(&r, &d, &e);
    CHECK(res == SS_ERR_SCHEME && strstr(e.message, "all-quad"), "got %d: %s", (int)res, e.message);
    ss_refiner_free(&r);
    ss_mesh_free(&dm);
}

/* Whether two tables offer the same rows (indices and weights). */
static int same_rows(const ss_stencils *a, const ss_stencils *b)
{
    if (ss_stencils_num_rows(a) != ss_stencils_num_rows(b) || ss_stencils_num_src(a) != ss_stencils_num_src(b))
        return 0;
    uint32_t sa[SS_STENCILS_ROW_SCRATCH], sb[SS_STENCILS_ROW_SCRATCH];
    for (uint32_t r = 0; r < ss_stencils_num_rows(a); r++) {
        uint32_t na, nb;
        const double *wa, *wb;
        const uint32_t *xa = ss_stencils_row(a, r, sa, &na, &wa), *xb = ss_stencils_row(b, r, sb, &nb, &wb);
        if (na != nb || memcmp(xa, xb, na * sizeof *xa) != 0 || memcmp(wa, wb, na * sizeof *wa) != 0) return 0;
    }
    return 1;
}

/* Arrays of widths 3, 4, 1 and 5 (strided) through s in one
 * ss_stencils_apply_each on two threads: each gets the bits of its own
 * ss_stencils_apply on one. */
static int each_gives_the_bits(const ss_stencils *s, const double *p)
{
    enum { N = 4 };
    const size_t width[N] = { 3, 4, 1, 5 }, stride[N] = { 3, 4, 2, 6 };
    const size_t ns = ss_stencils_num_src(s), nr = ss_stencils_num_rows(s);
    double *src[N], *one[N], *each[N];
    ss_stencils_data d[N];
    int same = 1;
    for (int a = 0; a < N; a++) {
        src[a] = malloc(stride[a] * ns * sizeof(double));
        one[a] = calloc(stride[a] * nr, sizeof(double)), each[a] = calloc(stride[a] * nr, sizeof(double));
        for (size_t v = 0; v < ns; v++)
            for (size_t c = 0; c < stride[a]; c++) src[a][stride[a] * v + c] = p[3 * v + c % 3] * (double)(a + c + 1);
        ss_stencils_apply(s, src[a], stride[a], one[a], stride[a], width[a], 1);
        d[a] = (ss_stencils_data){ src[a], stride[a], each[a], stride[a], width[a] };
    }
    ss_stencils_apply_each(s, d, N, 2);
    for (int a = 0; a < N; a++) {
        same &= memcmp(one[a], each[a], stride[a] * nr * sizeof(double)) == 0;
        free(src[a]), free(one[a]), free(each[a]);
    }
    return same;
}

/* One shape, scheme, boundary rule and level: the faces-only last level has
 * the full level's faces and flags, and its limit (from the parent's rings)
 * is bit-identical to the direct evaluation on the full level. */

static int faces_only_matches(const ss_mesh *m, const char *name, ss_scheme scheme, ss_boundary boundary, int levels)
{
    ss_refine_options o = { 0 };
    o.scheme = scheme, o.boundary = boundary, o.levels = levels;
    ss_refiner full, lite;
    ss_error e = { 0 };
    int bad = 0;
    if (ss_refiner_build(&full, m, &o, &e) != SS_OK) return 0; /* shape does not suit: other tests say so */
    o.faces_only_last_level = 1;
    o.threads = 2;
    CHECK(ss_refiner_build(&lite, m, &o, &e) == SS_OK, "%s: %s", name, e.message);
    const ss_topology *a = &full.level[levels], *b = &lite.level[levels];
    CHECK(b->num_vertices == a->num_vertices && b->num_faces == a->num_faces && b->num_edges == 0 &&
              b->vert_start == NULL && b->all_quads == a->all_quads && b->all_triangles == a->all_triangles,
          "%s level %d: counts", name, levels);
    bad |= memcmp(a->face_start, b->face_start, (a->num_faces + 1) * sizeof(uint32_t)) != 0;
    bad |= memcmp(a->face_verts, b->face_verts, a->face_start[a->num_faces] * sizeof(uint32_t)) != 0;
    bad |= memcmp(a->vert_flags, b->vert_flags, a->num_vertices) != 0;
    CHECK(!bad, "%s %s %s level %d: faces or flags differ", name, ss_scheme_name(scheme), ss_boundary_name(boundary),
          levels);
    double *p = NULL, *pl = NULL;
    ss_refine_data(&full, 0, levels, m->positions, 3, &p, &e);
    /* the step into the faces-only level may keep no index array (rows
     * generated from the parent): the same rows, the same refined data */
    int rows_same = same_rows(ss_refiner_stencils(&full, levels - 1), ss_refiner_stencils(&lite, levels - 1));
    CHECK(rows_same, "%s %s %s level %d: generated stencil rows differ", name, ss_scheme_name(scheme),
          ss_boundary_name(boundary), levels);
    CHECK(ss_refine_data(&lite, 0, levels, m->positions, 3, &pl, &e) == SS_OK &&
              memcmp(p, pl, 3 * (size_t)a->num_vertices * sizeof(double)) == 0,
          "%s %s %s level %d: refined data differs", name, ss_scheme_name(scheme), ss_boundary_name(boundary),
          levels);
    bad |= !rows_same;
    free(pl);
    /* several arrays in one pass, through stored and generated rows */
    double *pp = NULL;
    CHECK(ss_refine_data(&full, 0, levels - 1, m->positions, 3, &pp, &e) == SS_OK, "%s", e.message);
    int each_same = each_gives_the_bits(ss_refiner_stencils(&full, levels - 1), pp) &&
                    each_gives_the_bits(ss_refiner_stencils(&lite, levels - 1), pp);
    CHECK(each_same, "%s %s %s level %d: arrays applied together differ from each alone", name,
          ss_scheme_name(scheme), ss_boundary_name(boundary), levels);
    bad |= !each_same;
    free(pp);
    size_t n3 = 3 * (size_t)a->num_vertices;
    double *x[4], *y[4];
    for (int i = 0; i < 4; i++) x[i] = calloc(n3 + 1, sizeof(double)), y[i] = calloc(n3 + 1, sizeof(double));
    uint32_t dx = 0, dy = 0;
    CHECK(eval4(&full, NULL, p, x, &dx, 1, &e) == SS_OK, "%s", e.message);
    CHECK(eval4(&lite, NULL, p, y, &dy, 2, &e) == SS_OK, "%s", e.message);
    for (int i = 0; i < 4; i++) {
        int differs = memcmp(x[i], y[i], n3 * sizeof(double)) != 0;
        CHECK(!differs, "%s %s %s level %d: output %d differs", name, ss_scheme_name(scheme),
              ss_boundary_name(boundary), levels, i);
        bad |= differs;
    }
    CHECK(dx == dy, "%s: degenerate %u vs %u", name, dx, dy);
    /* tables read off the parent: the same rows, so the same bits */
    ss_limit_stencils lf, lp;
    CHECK(ss_limit_stencils_build(&lf, a, scheme, boundary, 1, &e) == SS_OK, "%s", e.message);
    CHECK(ss_limit_stencils_build_refined(&lp, &lite, 2, &e) == SS_OK, "%s", e.message);
    int same = same_rows(lf.position, lp.position) && same_rows(lf.tangent_u, lp.tangent_u) &&
               same_rows(lf.tangent_v, lp.tangent_v) &&
               memcmp(lf.self_weight, lp.self_weight, a->num_vertices * sizeof(double)) == 0;
    CHECK(eval4(NULL, &lp, p, y, &dy, 1, &e) == SS_OK, "%s", e.message);
    for (int i = 0; i < 4; i++) same &= memcmp(x[i], y[i], n3 * sizeof(double)) == 0;
    CHECK(same, "%s %s %s level %d: tables from the parent differ", name, ss_scheme_name(scheme),
          ss_boundary_name(boundary), levels);
    bad |= !same;
    /* other data through the position mask in the same pass: as the table, bit for bit */
    size_t nv = a->num_vertices;
    double *d4 = malloc(4 * nv * sizeof(double) + 8), *t4 = malloc(4 * nv * sizeof(double) + 8),
           *o4 = malloc(4 * nv * sizeof(double) + 8), *f4 = malloc(4 * nv * sizeof(double) + 8);
    for (size_t v = 0; v < nv; v++) {
        for (int k = 0; k < 3; k++) d4[4 * v + k] = p[3 * v + k];
        d4[4 * v + 3] = p[3 * v] * p[3 * v + 1] - 0.25;
    }
    ss_stencils_apply(lf.position, d4, 4, t4, 4, 4, 1);
    CHECK(eval_data(&lite, NULL, p, y[0], d4, 4, o4, NULL, 0, 2, &e) == SS_OK, "%s", e.message);
    CHECK(eval_data(&full, NULL, p, NULL, d4, 4, f4, NULL, 0, 1, &e) == SS_OK, "%s", e.message);
    same = memcmp(t4, o4, 4 * nv * sizeof(double)) == 0 && memcmp(t4, f4, 4 * nv * sizeof(double)) == 0 &&
           memcmp(x[0], y[0], n3 * sizeof(double)) == 0;
    CHECK(same, "%s %s %s level %d: data through the limit mask differs from the table's", name,
          ss_scheme_name(scheme), ss_boundary_name(boundary), levels);
    bad |= !same;
    CHECK(eval_data(&lite, NULL, p, NULL, d4, 17, o4, NULL, 0, 1, &e) == SS_ERR_ARG, "width 17 accepted");
    CHECK(eval_data(&lite, NULL, p, NULL, d4, 4, NULL, NULL, 0, 1, &e) == SS_ERR_ARG, "no data_out accepted");
    bad |= !where_gives_the_bits(name, scheme, boundary, levels, &lite, &full, &lf, p, d4, t4);
    free(d4), free(t4), free(o4), free(f4);
    ss_limit_stencils_free(&lf);
    ss_limit_stencils_free(&lp);
    /* a faces-only level has no rings: ring walkers refuse it by name */
    ss_limit_stencils ls;
    ss_result r = ss_limit_stencils_build(&ls, b, scheme, boundary, 1, &e);
    CHECK(r == SS_ERR_ARG && strstr(e.message, "faces only"), "%s: stencils on a faces-only level: %d %s", name,
          (int)r, e.message);
    for (int i = 0; i < 4; i++) free(x[i]), free(y[i]);
    free(p);
    ss_refiner_free(&full);
    ss_refiner_free(&lite);
    return !bad;
}

SS_TEST(faces_only_last_level_gives_the_same_limit_bit_for_bit)
{
    size_t runs = 0, ok = 0;
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        const ss_test_shape *sh = &ss_test_shapes[i];
        ss_mesh m = { 0 };
        sh->build(&m);
        for (int s = 0; s < 2; s++) {
            ss_scheme scheme = s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
            if (!(sh->schemes & (1u << scheme))) continue;
            for (int bnd = 0; bnd < 2; bnd++)
                for (int l = 1; l <= 3; l++, runs++)
                    ok += (size_t)faces_only_matches(&m, sh->name, scheme, (ss_boundary)bnd, l);
        }
        ss_mesh_free(&m);
    }
    CHECK(runs > 600 && ok == runs, "%zu of %zu runs matched", ok, runs);
    printf("  faces-only last level (rows generated from the parent): %zu of %zu runs (shape x scheme x boundary "
           "x level 1-3) bit-identical\n", ok, runs);
    /* level 0 (no parent): the call falls back to the direct evaluation */
    ss_mesh q = { 0 };
    grid(&q, 3, 0);
    ss_refine_options o = { 0 };
    o.faces_only_last_level = 1;
    ss_refiner r;
    ss_error e = { 0 };
    CHECK(ss_refiner_build(&r, &q, &o, &e) == SS_OK && r.level[0].vert_start != NULL, "level 0 stays full");
    double *out = calloc(3 * (size_t)q.num_vertices, sizeof(double));
    ss_limit_desc d = { .points = q.positions, .position = out };
    CHECK(ss_limit_eval(&r, &d, &e) == SS_OK, "%s", e.message);
    free(out);
    ss_refiner_free(&r);
    ss_mesh_free(&q);
}

/* A bipyramid over an n-ring: apexes 0 (top) and n + 1 (bottom) of valence
 * n.  At level 1 their rows have 2n + 1 layout entries: more than 65535 for
 * n > 32767. */
static void bipyramid(ss_mesh *m, uint32_t n)
{
    ss_error e;
    if (ss_mesh_alloc(m, n + 2, 2 * n, 6 * n, &e) != SS_OK) abort();
    m->positions[0] = 0, m->positions[1] = 0, m->positions[2] = 1;
    for (uint32_t i = 0; i < n; i++) {
        double a = 6.283185307179586 * i / n;
        m->positions[3 * (i + 1)] = cos(a), m->positions[3 * (i + 1) + 1] = sin(a);
        m->positions[3 * (i + 1) + 2] = 0.1 * sin(7 * a); /* not symmetric: a generic ring */
    }
    double *bottom = m->positions + 3 * (size_t)(n + 1);
    bottom[0] = 0.05, bottom[1] = 0, bottom[2] = -1;
    uint32_t c = 0, f = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t a = 1 + i, b = 1 + (i + 1) % n;
        m->face_start[f++] = c;
        m->face_verts[c++] = 0, m->face_verts[c++] = a, m->face_verts[c++] = b;
        m->face_start[f++] = c;
        m->face_verts[c++] = n + 1, m->face_verts[c++] = b, m->face_verts[c++] = a;
    }
    m->face_start[f] = c;
}

SS_TEST(valence_beyond_65535_layout_entries_matches_the_closed_form)
{
    const uint32_t n = 33000;
    ss_mesh m = { 0 };
    bipyramid(&m, n);
    ss_error e = { 0 };
    ss_warnings w = { 0 };
    CHECK(ss_mesh_validate(&m, NULL, &w, &e) == SS_OK, "%s", e.message);
    ss_refine_options o = { 0 };
    o.levels = 1;
    o.faces_only_last_level = 1;
    ss_refiner r;
    CHECK(ss_refiner_build(&r, &m, &o, &e) == SS_OK, "%s", e.message);
    double *p = NULL;
    CHECK(ss_refine_data(&r, 0, 1, m.positions, 3, &p, &e) == SS_OK, "%s", e.message);
    size_t nv = r.level[1].num_vertices;
    double *lp = calloc(3 * nv, sizeof(double)), *ln = calloc(3 * nv, sizeof(double));
    ss_limit_desc d = { .points = p, .position = lp, .normal = ln, .threads = 2 };
    CHECK(ss_limit_eval(&r, &d, &e) == SS_OK, "%s", e.message);
    /* Interior valence-n limit position (Halstead et al. 1993):
     * (n^2 v + 4 sum e_i + sum f_i) / (n (n + 5)), with the edge points of
     * the apex's edges and the face points of its faces at level 1. */
    const ss_topology *t0 = &r.level[0];
    uint32_t V = t0->num_vertices, F = t0->num_faces;
    for (int which = 0; which < 2; which++) {
        uint32_t v = which ? n + 1 : 0;
        double sum_e[3] = { 0, 0, 0 }, sum_f[3] = { 0, 0, 0 };
        for (uint32_t j = t0->vert_start[v]; j < t0->vert_start[v + 1]; j++) {
            const double *q = p + 3 * (size_t)(V + F + t0->vert_edges[j]);
            const double *f = p + 3 * (size_t)(V + t0->vert_faces[j]);
            for (int d = 0; d < 3; d++) sum_e[d] += q[d], sum_f[d] += f[d];
        }
        double err_max = 0;
        for (int d = 0; d < 3; d++) {
            double want = ((double)n * n * p[3 * v + d] + 4 * sum_e[d] + sum_f[d]) / ((double)n * (n + 5.0));
            if (fabs(lp[3 * v + d] - want) > err_max) err_max = fabs(lp[3 * v + d] - want);
        }
        CHECK(err_max < 1e-12, "apex %u of valence %u: limit off the closed form by %g", v, n, err_max);
        const double *nn = ln + 3 * (size_t)v;
        double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        CHECK(fabs(len - 1.0) < 1e-12 && nn[2] * (which ? -1 : 1) > 0.99, "apex %u normal %g %g %g", v, nn[0],
              nn[1], nn[2]);
    }
    free(lp), free(ln), free(p);
    ss_refiner_free(&r);
    ss_warnings_free(&w);
    ss_mesh_free(&m);
}

int main(void)
{
    SS_RUN(direct_evaluation_equals_the_tables_bit_for_bit);
    SS_RUN(faces_only_last_level_gives_the_same_limit_bit_for_bit);
    SS_RUN(valence_beyond_65535_layout_entries_matches_the_closed_form);
    SS_RUN(limit_needs_quads_or_triangles);
    SS_TEST_EXIT();
}
