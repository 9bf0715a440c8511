/* tests/test_osd.c - subshade against OpenSubdiv 3.5.
 *
 * For every shape of tests/support/shapes.c, every scheme it suits, both
 * boundary modes and levels 1..4 (and 0 when the control mesh is all quads
 * for Catmull-Clark, all triangles for Loop): the oracle build/tests/osd/osd_oracle
 * (OpenSubdiv's Far::TopologyRefiner + PrimvarRefinerReal<double>) refines
 * the shape written as OBJ, and subshade refines the same mesh
 * (ss_refiner_build, ss_refine_data, ss_limit_stencils_build,
 * ss_limit_eval).  The two vertex orders differ, so vertices are matched
 * by refined position (nearest within 1e-8 of the bounding-box diagonal,
 * ties broken by limit position), then refined positions, limit positions
 * (relative to the diagonal) and unit limit normals must agree to 1e-12.
 * Independently of OpenSubdiv, every limit normal must point to the side the
 * face winding gives (positive dot product with the summed Newell normals
 * of the vertex's faces) and none may be degenerate.
 *
 * Build directory from $SS_BUILD (default "build").  Without the oracle
 * binary every case is skipped, saying why. */
#include "check.h"
#include "support/shapes.h"
#include "support/nm_shapes.h"
#include "support/sharp_shapes.h"

#include <subshade/limit.h>

#include <errno.h>
#include <stdint.h>
#include <unistd.h>

#define TOL 1e-12          /* required agreement */
#define MATCH_TOL 1e-8     /* matching radius, relative to the diagonal */
#define MAX_VERTS 1000000u /* cap levels beyond this many last-level vertices */

static char oracle[1024];
static char tmpdir[256];

typedef struct worst {
    double refined, limit, normal;
    char refined_at[128], limit_at[128], normal_at[128];
    int cases, shapes;
    int refined_only; /* sharp shapes: levels whose limit subshade refuses (sharpness not decayed) */
} worst;
static worst worst_by_scheme[2], worst_sharp[2];
/* Self-tests of the sharp comparison: subshade refines the shape with its
 * sharpness dropped, or with the other creasing method, than OpenSubdiv's. */
enum { TAMPER_NONE, TAMPER_DROP, TAMPER_METHOD };
static int tamper;

static int find_oracle(void)
{
    const char *b = getenv("SS_BUILD");
    snprintf(oracle, sizeof oracle, "%s/tests/osd/osd_oracle", b && *b ? b : "build");
    return access(oracle, X_OK) == 0;
}

static int make_tmpdir(void)
{
    if (tmpdir[0])
        return 1;
    const char *t = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/ss_osd_XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(tmpdir)) {
        tmpdir[0] = 0;
        return 0;
    }
    return 1;
}

#define NEED_ORACLE()                                                                  \
    do {                                                                               \
        if (!find_oracle())                                                            \
            SS_SKIP("OpenSubdiv (libosd-dev) not found: no oracle binary %.120s; "     \
                    "install it and rebuild", oracle);                                 \
        if (!make_tmpdir())                                                            \
            SS_SKIP("cannot create a temporary directory: %s", strerror(errno));      \
    } while (0)

/* ---- oracle output ------------------------------------------------------ */

typedef struct vdata {
    uint32_t n;
    double *p, *l, *nr; /* 3n each: refined, limit, normal */
} vdata;

static void vdata_free(vdata *d)
{
    free(d->p), free(d->l), free(d->nr);
    memset(d, 0, sizeof *d);
}

/* Run the oracle; returns 0 and fills d, or -1 after printing why. */
static int run_oracle(const char *obj, ss_scheme s, ss_boundary b, int level, vdata *d)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' '%s' %s %s %d", oracle, obj, ss_scheme_name(s),
             ss_boundary_name(b), level);
    FILE *f = popen(cmd, "r");
    if (!f) {
        printf("  popen failed: %s\n", strerror(errno));
        return -1;
    }
    unsigned n = 0;
    int ok = fscanf(f, " vertices %u", &n) == 1 && n > 0 && n <= 50000000u;
    if (ok) {
        d->n = n;
        d->p = malloc(3 * sizeof(double) * n);
        d->l = malloc(3 * sizeof(double) * n);
        d->nr = malloc(3 * sizeof(double) * n);
        ok = d->p && d->l && d->nr;
        for (unsigned i = 0; ok && i < n; i++) {
            double *p = d->p + 3 * (size_t)i, *l = d->l + 3 * (size_t)i, *q = d->nr + 3 * (size_t)i;
            ok = fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", p, p + 1, p + 2, l, l + 1,
                        l + 2, q, q + 1, q + 2) == 9;
        }
    }
    int st = pclose(f);
    if (!ok || st != 0) {
        printf("  oracle failed (status %d, output %s): %s\n", st, ok ? "ok" : "unreadable",
               cmd);
        vdata_free(d);
        return -1;
    }
    return 0;
}

/* ---- matching by position ------------------------------------------------- */

typedef struct cellkey {
    int64_t k[3];
    uint32_t idx;
} cellkey;

static int cmp_key3(const int64_t *a, const int64_t *b)
{
    for (int i = 0; i < 3; i++)
        if (a[i] != b[i])
            return a[i] < b[i] ? -1 : 1;
    return 0;
}
static int cmp_cellkey(const void *a, const void *b)
{
    const cellkey *x = a, *y = b;
    int c = cmp_key3(x->k, y->k);
    return c ? c : (x->idx < y->idx ? -1 : x->idx > y->idx);
}

static double dist3(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* match[i] = oracle vertex for our vertex i, or UINT32_MAX.  Candidates are
 * the unmatched oracle vertices within tol of our refined position (grid of
 * cells of size 4 tol, so at most 2 cells per axis are looked at); among them
 * the one nearest in refined + limit position wins, so coincident refined
 * vertices are told apart by their limits.  Returns the number of ties. */
static uint32_t match_vertices(const vdata *ours, const vdata *osd, double tol, uint32_t *match)
{
    const double h = 4 * tol;
    cellkey *keys = malloc(sizeof *keys * osd->n);
    uint8_t *used = calloc(osd->n, 1);
    if (!keys || !used) {
        fprintf(stderr, "out of memory\n");
        abort();
    }
    for (uint32_t i = 0; i < osd->n; i++) {
        for (int c = 0; c < 3; c++)
            keys[i].k[c] = (int64_t)floor(osd->p[3 * (size_t)i + c] / h);
        keys[i].idx = i;
    }
    qsort(keys, osd->n, sizeof *keys, cmp_cellkey);
    uint32_t ties = 0;
    for (uint32_t i = 0; i < ours->n; i++) {
        const double *p = ours->p + 3 * (size_t)i, *l = ours->l + 3 * (size_t)i;
        int64_t lo[3], hi[3];
        for (int c = 0; c < 3; c++) {
            lo[c] = (int64_t)floor((p[c] - tol) / h);
            hi[c] = (int64_t)floor((p[c] + tol) / h);
        }
        uint32_t best = UINT32_MAX, cands = 0;
        double bestd = INFINITY;
        int64_t q[3];
        for (q[0] = lo[0]; q[0] <= hi[0]; q[0]++)
            for (q[1] = lo[1]; q[1] <= hi[1]; q[1]++)
                for (q[2] = lo[2]; q[2] <= hi[2]; q[2]++) {
                    size_t a = 0, b = osd->n; /* first key >= q */
                    while (a < b) {
                        size_t mid = a + (b - a) / 2;
                        if (cmp_key3(keys[mid].k, q) < 0)
                            a = mid + 1;
                        else
                            b = mid;
                    }
                    for (; a < osd->n && cmp_key3(keys[a].k, q) == 0; a++) {
                        uint32_t j = keys[a].idx;
                        if (used[j])
                            continue;
                        double dp = dist3(p, osd->p + 3 * (size_t)j);
                        if (dp > tol)
                            continue;
                        cands++;
                        double dd = dp + dist3(l, osd->l + 3 * (size_t)j);
                        if (dd < bestd)
                            bestd = dd, best = j;
                    }
                }
        if (cands > 1)
            ties++;
        match[i] = best;
        if (best != UINT32_MAX)
            used[best] = 1;
    }
    free(keys);
    free(used);
    return ties;
}

/* ---- one shape, scheme and boundary mode ---------------------------------- */

static double bbox_diagonal(const ss_mesh *m)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < m->num_vertices; v++)
        for (int c = 0; c < 3; c++) {
            double x = m->positions[3 * (size_t)v + c];
            lo[c] = x < lo[c] ? x : lo[c];
            hi[c] = x > hi[c] ? x : hi[c];
        }
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* Largest level <= 4 whose vertex count stays within MAX_VERTS, from the
 * level-1 counts (Catmull-Clark: V' = V+E+F, E' = 2E+4F, F' = 4F on quads;
 * Loop: V' = V+E, E' = 2E+3F, F' = 4F). */
static int max_level(const ss_topology *t1, ss_scheme s)
{
    uint64_t V = t1->num_vertices, E = t1->num_edges, F = t1->num_faces;
    int L = 1;
    while (L < 4) {
        uint64_t V2 = s == SS_SCHEME_CATMARK ? V + E + F : V + E;
        uint64_t E2 = 2 * E + (s == SS_SCHEME_CATMARK ? 4 : 3) * F;
        if (V2 > MAX_VERTS)
            break;
        V = V2, E = E2, F = 4 * F, L++;
    }
    return L;
}

/* Summed Newell normals of the faces around v at topology t. */
static void face_normal_sum(const ss_topology *t, const double *pts, uint32_t v, double out[3])
{
    out[0] = out[1] = out[2] = 0;
    for (uint32_t k = t->vert_start[v]; k < t->vert_start[v + 1]; k++) {
        uint32_t f = t->vert_faces[k];
        if (f == SS_NONE)
            continue;
        uint32_t a = t->face_start[f], n = t->face_start[f + 1] - a;
        for (uint32_t i = 0; i < n; i++) {
            const double *p = pts + 3 * (size_t)t->face_verts[a + i];
            const double *q = pts + 3 * (size_t)t->face_verts[a + (i + 1) % n];
            out[0] += (p[1] - q[1]) * (p[2] + q[2]);
            out[1] += (p[2] - q[2]) * (p[0] + q[0]);
            out[2] += (p[0] - q[0]) * (p[1] + q[1]);
        }
    }
}

static void note_worst(worst *w, double e, double *slot, char *at, const char *shape,
                       ss_boundary b, int level)
{
    (void)w;
    if (e > *slot) {
        *slot = e;
        snprintf(at, 128, "%s %s level %d", shape, ss_boundary_name(b), level);
    }
}

/* Compares one shape; returns the number of failed (level) comparisons.
 * The oracle runs with boundary mode osd_b (normally b; different only in
 * the self-test that shows a wrong rule is caught).  quiet: no messages and
 * no worst-error bookkeeping. */
static int compare_shape_in(const ss_test_shape *sh, ss_scheme s, ss_boundary b, ss_boundary osd_b,
                            int quiet, worst *w);
static int compare_shape(const ss_test_shape *sh, ss_scheme s, ss_boundary b, ss_boundary osd_b,
                         int quiet)
{
    return compare_shape_in(sh, s, b, osd_b, quiet, &worst_by_scheme[s]);
}

/* w: where the worst errors go; for the sharp shapes (w in worst_sharp) a
 * level whose limit subshade refuses as not yet supported (SS_ERR_UNSUPPORTED:
 * crease or corner masks needed) has its refined positions compared only. */
static int compare_shape_in(const ss_test_shape *sh, ss_scheme s, ss_boundary b, ss_boundary osd_b,
                            int quiet, worst *w)
{
    const int sharp = w == &worst_sharp[s];
    ss_mesh m = {0};
    sh->build(&m);
    ss_error err = {0};
    int fails = 0;
    char obj[512];
    snprintf(obj, sizeof obj, "%s/%s.obj", tmpdir, sh->name);
    if (sst_write_obj(&m, obj) != 0) {
        printf("  cannot write %s\n", obj);
        ss_mesh_free(&m);
        return 1;
    }
    if (tamper == TAMPER_DROP)
        ss_mesh_drop_sharpness(&m);
    else if (tamper == TAMPER_METHOD)
        m.crease_method = m.crease_method == SS_CREASE_CHAIKIN ? SS_CREASE_UNIFORM : SS_CREASE_CHAIKIN;
    const double diag = bbox_diagonal(&m);
    ss_refine_options o = {0};
    o.scheme = s;
    o.boundary = b;
    o.levels = 1;
    ss_refiner r = {0};
    if (ss_mesh_validate(&m, NULL, NULL, &err) != SS_OK ||
        ss_refiner_build(&r, &m, &o, &err) != SS_OK) {
        printf("  %s %s %s: refiner failed: %s\n", sh->name, ss_scheme_name(s),
               ss_boundary_name(b), err.message);
        ss_mesh_free(&m);
        return 1;
    }
    o.levels = max_level(&r.level[1], s);
    ss_refiner_free(&r);
    memset(&r, 0, sizeof r);
    if (ss_refiner_build(&r, &m, &o, &err) != SS_OK) {
        printf("  %s: refiner level %d failed: %s\n", sh->name, o.levels, err.message);
        ss_mesh_free(&m);
        return 1;
    }
    /* Level 0 too where the control mesh suits the limit masks (all quads
     * for Catmull-Clark, all triangles for Loop). */
    const int first = s == SS_SCHEME_CATMARK ? !r.level[0].all_quads : !r.level[0].all_triangles;
    for (int level = first; level <= o.levels; level++) {
        vdata osd = {0}, ours = {0};
        if (run_oracle(obj, s, osd_b, level, &osd) != 0) {
            /* A missing oracle was ruled out up front; this is a real failure. */
            fails++;
            break;
        }
        const ss_topology *t = &r.level[level];
        double *pts = NULL;
        ss_limit_stencils ls = {0};
        uint32_t ndeg = 0;
        ss_result lr = SS_ERR_ARG;
        if (ss_refine_data(&r, 0, level, m.positions, 3, &pts, &err) != SS_OK ||
            ((lr = ss_limit_stencils_build(&ls, t, s, b, 1, &err)) != SS_OK &&
             !(sharp && lr == SS_ERR_UNSUPPORTED))) {
            printf("  %s %s %s level %d: %s\n", sh->name, ss_scheme_name(s),
                   ss_boundary_name(b), level, err.message);
            free(pts);
            vdata_free(&osd);
            fails++;
            continue;
        }
        ours.n = t->num_vertices;
        ours.p = pts;
        ours.l = malloc(3 * sizeof(double) * ours.n);
        ours.nr = malloc(3 * sizeof(double) * ours.n);
        if (!ours.l || !ours.nr)
            abort();
        const int has_limit = lr == SS_OK;
        if (has_limit) {
            ss_limit_desc ld = { .points = pts, .position = ours.l, .normal = ours.nr, .num_degenerate = &ndeg,
                                 .stencils = &ls };
            if (ss_limit_eval(NULL, &ld, &err) != SS_OK) abort();
        } else { /* refined positions only: the matcher's tie-break then uses them */
            memcpy(ours.l, pts, 3 * sizeof(double) * ours.n);
            memcpy(osd.l, osd.p, 3 * sizeof(double) * osd.n);
            memset(ours.nr, 0, 3 * sizeof(double) * ours.n);
            memset(osd.nr, 0, 3 * sizeof(double) * osd.n);
            w->refined_only += !quiet;
        }

        double er = 0, el = 0, en = 0;
        uint32_t unmatched = 0, wrong_side = 0, ties = 0;
        if (ours.n != osd.n) {
            printf("  %s %s %s level %d: %u vertices, OpenSubdiv %u\n", sh->name,
                   ss_scheme_name(s), ss_boundary_name(b), level, ours.n, osd.n);
            fails++;
        } else {
            uint32_t *match = malloc(sizeof *match * ours.n);
            if (!match)
                abort();
            ties = match_vertices(&ours, &osd, MATCH_TOL * diag, match);
            for (uint32_t i = 0; i < ours.n; i++) {
                double fn[3];
                face_normal_sum(t, pts, i, fn);
                const double *n = ours.nr + 3 * (size_t)i;
                /* Interior valence 2 (grid_valence2) is exempt: there OpenSubdiv's
                 * corner-like tangents (which subshade follows) give a normal that
                 * flips from level to level, so no side is defined. */
                int v2 = ss_valence(t, i) == 2 && !(t->vert_flags[i] & SS_VFLAG_BOUNDARY);
                /* At a crease the normal is one side's (the side the ring order gives, as in
                 * OpenSubdiv) and may point away from the summed face normals: the sharp
                 * shapes rely on the agreement with OpenSubdiv alone there. */
                if (has_limit && !v2 && !sharp && n[0] * fn[0] + n[1] * fn[1] + n[2] * fn[2] <= 0)
                    wrong_side++;
                uint32_t j = match[i];
                if (j == UINT32_MAX) {
                    unmatched++;
                    continue;
                }
                double a = dist3(ours.p + 3 * (size_t)i, osd.p + 3 * (size_t)j) / diag;
                double c = dist3(ours.l + 3 * (size_t)i, osd.l + 3 * (size_t)j) / diag;
                double d = dist3(n, osd.nr + 3 * (size_t)j);
                er = a > er ? a : er;
                el = c > el ? c : el;
                en = d > en ? d : en;
            }
            free(match);
            int bad = unmatched || wrong_side || ndeg || !(er <= TOL) || !(el <= TOL) ||
                      !(en <= TOL);
            if (bad && !quiet) {
                printf("  MISMATCH %s %s %s level %d: refined %.3g limit %.3g normal %.3g, "
                       "%u unmatched, %u wrong-side normals, %u degenerate, %u ties\n",
                       sh->name, ss_scheme_name(s), ss_boundary_name(b), level, er, el, en,
                       unmatched, wrong_side, ndeg, ties);
                fails++;
            }
            fails += bad && quiet;
            if (!quiet) {
                note_worst(w, er, &w->refined, w->refined_at, sh->name, b, level);
                note_worst(w, el, &w->limit, w->limit_at, sh->name, b, level);
                note_worst(w, en, &w->normal, w->normal_at, sh->name, b, level);
                w->cases++;
            }
        }
        ss_limit_stencils_free(&ls);
        vdata_free(&ours);
        vdata_free(&osd);
    }
    ss_refiner_free(&r);
    remove(obj);
    ss_mesh_free(&m);
    return fails;
}

static void run_scheme_mode(ss_scheme s, ss_boundary b, int *failed, int *ran)
{
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        const ss_test_shape *sh = &ss_test_shapes[i];
        if (!(sh->schemes & (1u << s)))
            continue;
        (*ran)++;
        if (b == SS_BOUNDARY_CORNER)
            worst_by_scheme[s].shapes++;
        if (compare_shape(sh, s, b, b, 0))
            (*failed)++;
    }
}

/* The sharp shapes: refined positions at every level, limit positions and
 * normals wherever subshade evaluates them (where sharpness that needs
 * crease or corner limit masks has decayed). */
static void run_sharp(ss_scheme s, ss_boundary b, int *failed, int *ran)
{
    for (size_t i = 0; i < ss_sharp_num_shapes; i++) {
        const ss_test_shape *sh = &ss_sharp_shapes[i];
        if (!(sh->schemes & (1u << s)))
            continue;
        (*ran)++;
        if (b == SS_BOUNDARY_CORNER)
            worst_sharp[s].shapes++;
        if (compare_shape_in(sh, s, b, b, 0, &worst_sharp[s]))
            (*failed)++;
    }
}

#define OSD_SHARP_CASE(fn, scheme, boundary, min_shapes)                                  \
    SS_TEST(fn)                                                                        \
    {                                                                                  \
        NEED_ORACLE();                                                                 \
        int failed = 0, ran = 0;                                                       \
        run_sharp(scheme, boundary, &failed, &ran);                                    \
        CHECK(failed == 0, "%d of %d sharp shapes disagree with OpenSubdiv", failed, ran); \
        CHECK(ran >= min_shapes, "only %d sharp shapes suit this scheme", ran);         \
    }

#define OSD_CASE(fn, scheme, boundary)                                               \
    SS_TEST(fn)                                                                        \
    {                                                                                  \
        if (!find_oracle())                                                            \
            SS_SKIP("OpenSubdiv (libosd-dev) not found: no oracle binary %.120s; "          \
                    "install it and rebuild", oracle);  \
        if (!make_tmpdir())                                                            \
            SS_SKIP("cannot create a temporary directory: %s", strerror(errno));      \
        int failed = 0, ran = 0;                                                       \
        run_scheme_mode(scheme, boundary, &failed, &ran);                              \
        CHECK(failed == 0, "%d of %d shapes disagree with OpenSubdiv", failed, ran);    \
        CHECK(ran >= 25, "only %d shapes suit this scheme", ran);                      \
    }
OSD_CASE(osd_catmark_edge, SS_SCHEME_CATMARK, SS_BOUNDARY_EDGE)
OSD_CASE(osd_catmark_corner, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER)
OSD_CASE(osd_loop_edge, SS_SCHEME_LOOP, SS_BOUNDARY_EDGE)
OSD_CASE(osd_loop_corner, SS_SCHEME_LOOP, SS_BOUNDARY_CORNER)
OSD_SHARP_CASE(osd_sharp_catmark_edge, SS_SCHEME_CATMARK, SS_BOUNDARY_EDGE, 25)
OSD_SHARP_CASE(osd_sharp_catmark_corner, SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 25)
OSD_SHARP_CASE(osd_sharp_loop_edge, SS_SCHEME_LOOP, SS_BOUNDARY_EDGE, 12)
OSD_SHARP_CASE(osd_sharp_loop_corner, SS_SCHEME_LOOP, SS_BOUNDARY_CORNER, 12)

/* ---- non-manifold shapes -------------------------------------------------- */

/* subshade splits a non-manifold vertex into one coincident vertex per fan
 * (ss_validate_options.split_nonmanifold), so its levels have more vertices
 * than OpenSubdiv's: every subshade vertex must equal some OpenSubdiv vertex
 * (nearest in refined + limit position), refined and limit positions to TOL,
 * and every OpenSubdiv vertex must be met.  drop: the self-test, subshade
 * refines with the split's sharpening dropped.  Returns failed levels. */
static int compare_nm(const ss_test_shape *sh, ss_scheme s, ss_boundary b, int drop, int quiet, double *worst_err)
{
    ss_mesh m = {0};
    sh->build(&m);
    ss_error err = {0};
    char obj[512];
    snprintf(obj, sizeof obj, "%s/%s.obj", tmpdir, sh->name);
    if (sst_write_obj(&m, obj) != 0) {
        printf("  cannot write %s\n", obj);
        ss_mesh_free(&m);
        return 1;
    }
    const double diag = bbox_diagonal(&m);
    const uint32_t nv0 = m.num_vertices;
    ss_validate_options vo = {0};
    vo.split_nonmanifold = 1;
    ss_refine_options o = {0};
    o.scheme = s;
    o.boundary = b;
    o.levels = 4;
    ss_refiner r = {0};
    int fails = 0;
    if (ss_mesh_validate(&m, &vo, NULL, &err) != SS_OK || (drop && (ss_mesh_drop_sharpness(&m), 0)) ||
        ss_refiner_build(&r, &m, &o, &err) != SS_OK) {
        printf("  %s %s %s: %s\n", sh->name, ss_scheme_name(s), ss_boundary_name(b), err.message);
        ss_mesh_free(&m);
        return 1;
    }
    if (!quiet && m.num_vertices == nv0) {
        printf("  %s: the split made no copies\n", sh->name);
        fails++;
    }
    for (int level = 1; level <= o.levels; level++) {
        vdata osd = {0};
        if (run_oracle(obj, s, b, level, &osd) != 0) {
            fails++;
            break;
        }
        const ss_topology *t = &r.level[level];
        double *pts = NULL, *lim = malloc(3 * sizeof(double) * t->num_vertices);
        double *nrm = malloc(3 * sizeof(double) * t->num_vertices);
        uint8_t *met = calloc(osd.n, 1);
        ss_limit_stencils ls = {0};
        if (!lim || !nrm || !met) abort();
        if (ss_refine_data(&r, 0, level, m.positions, 3, &pts, &err) != SS_OK ||
            ss_limit_stencils_build(&ls, t, s, b, 1, &err) != SS_OK) {
            printf("  %s level %d: %s\n", sh->name, level, err.message);
            fails++;
        } else {
            ss_limit_desc ld = { .points = pts, .position = lim, .normal = nrm, .stencils = &ls };
            if (ss_limit_eval(NULL, &ld, &err) != SS_OK) abort();
            double er = 0, el = 0;
            uint32_t unmet = 0;
            for (uint32_t i = 0; i < t->num_vertices; i++) {
                uint32_t best = UINT32_MAX;
                double bestd = INFINITY;
                for (uint32_t j = 0; j < osd.n; j++) {
                    double d = dist3(pts + 3 * (size_t)i, osd.p + 3 * (size_t)j) +
                               dist3(lim + 3 * (size_t)i, osd.l + 3 * (size_t)j);
                    if (d < bestd) bestd = d, best = j;
                }
                met[best] = 1;
                double a = dist3(pts + 3 * (size_t)i, osd.p + 3 * (size_t)best) / diag;
                double c = dist3(lim + 3 * (size_t)i, osd.l + 3 * (size_t)best) / diag;
                er = a > er ? a : er;
                el = c > el ? c : el;
            }
            for (uint32_t j = 0; j < osd.n; j++) unmet += !met[j];
            if (er > *worst_err) *worst_err = er;
            if (el > *worst_err) *worst_err = el;
            if (!(er <= TOL) || !(el <= TOL) || unmet) {
                if (!quiet)
                    printf("  MISMATCH %s %s %s level %d: refined %.3g limit %.3g, %u of %u OpenSubdiv vertices "
                           "unmet (%u subshade vertices)\n",
                           sh->name, ss_scheme_name(s), ss_boundary_name(b), level, er, el, unmet, osd.n,
                           t->num_vertices);
                fails++;
            }
        }
        ss_limit_stencils_free(&ls);
        free(pts), free(lim), free(nrm), free(met);
        vdata_free(&osd);
    }
    ss_refiner_free(&r);
    remove(obj);
    ss_mesh_free(&m);
    return fails;
}

#define OSD_NM_CASE(fn, scheme, min_shapes)                                                      \
    SS_TEST(fn)                                                                                  \
    {                                                                                            \
        NEED_ORACLE();                                                                           \
        int failed = 0, ran = 0;                                                                 \
        double worst_err = 0;                                                                    \
        for (int bi = 0; bi < 2; bi++)                                                           \
            for (size_t i = 0; i < ss_nm_num_shapes; i++) {                                      \
                if (!(ss_nm_shapes[i].schemes & (1u << scheme))) continue;                       \
                ran++;                                                                           \
                failed += compare_nm(&ss_nm_shapes[i], scheme, bi ? SS_BOUNDARY_CORNER : SS_BOUNDARY_EDGE, \
                                     0, 0, &worst_err) != 0;                                     \
            }                                                                                    \
        printf("non-manifold %s: %d shape x boundary cases, levels 1-4, worst refined/limit %.3g\n", \
               ss_scheme_name(scheme), ran, worst_err);                                          \
        CHECK(failed == 0, "%d of %d non-manifold cases disagree with OpenSubdiv", failed, ran); \
        CHECK(ran >= 2 * min_shapes, "only %d non-manifold cases", ran);                         \
    }
OSD_NM_CASE(osd_nonmanifold_catmark, SS_SCHEME_CATMARK, 7)
OSD_NM_CASE(osd_nonmanifold_loop, SS_SCHEME_LOOP, 6)

/* Without the split's sharpening the comparison must fail. */
SS_TEST(osd_nonmanifold_comparison_catches_unsharpened_splits)
{
    NEED_ORACLE();
    const char *names[] = {"nm_cubes_vertex", "nm_cubes_edge", "nm_fin", "nm_book3_grid_tri"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const ss_test_shape *sh = NULL;
        for (size_t j = 0; j < ss_nm_num_shapes; j++)
            if (!strcmp(ss_nm_shapes[j].name, names[i])) sh = &ss_nm_shapes[j];
        CHECK(sh != NULL, "no shape %s", names[i]);
        if (!sh) continue;
        double w = 0;
        ss_scheme s = (sh->schemes & SST_LOOP) ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK;
        CHECK(compare_nm(sh, s, SS_BOUNDARY_CORNER, 1, 1, &w) > 0, "%s passed without the sharpening", names[i]);
    }
}

/* The shapes themselves: valid, closed ones wound outward (positive signed
 * volume), Loop shapes all triangles, plate tori of the genus they claim. */
SS_TEST(shapes_valid)
{
    CHECK(ss_test_num_shapes >= 30, "only %zu shapes", ss_test_num_shapes);
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        const ss_test_shape *sh = &ss_test_shapes[i];
        ss_mesh m = {0};
        ss_warnings w = {0};
        ss_error err = {0};
        sh->build(&m);
        ss_result res = ss_mesh_validate(&m, NULL, &w, &err);
        CHECK(res == SS_OK, "%s: %s", sh->name, err.message);
        CHECK(w.count == 0, "%s: %zu warnings, first: %s", sh->name, w.count,
              w.count ? w.lines[0] : "");
        ss_warnings_free(&w);
        ss_topology t = {0};
        if (res == SS_OK && ss_topology_build(&t, &m, &err) == SS_OK) {
            uint32_t nb = 0;
            for (uint32_t v = 0; v < t.num_vertices; v++)
                nb += (t.vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
            CHECK(sh->closed == (nb == 0), "%s: closed=%d but %u boundary vertices", sh->name,
                  sh->closed, nb);
            if (sh->schemes & SST_LOOP)
                CHECK(t.all_triangles, "%s is listed for Loop but has non-triangles", sh->name);
            int g = -1;
            if (sscanf(sh->name, "plate_torus_g%d", &g) == 1 || !strncmp(sh->name, "torus", 5)) {
                if (g < 0)
                    g = 1;
                long chi = (long)t.num_vertices - (long)t.num_edges + (long)t.num_faces;
                CHECK(chi == 2 - 2 * g, "%s: Euler characteristic %ld, genus %d wants %d",
                      sh->name, chi, g, 2 - 2 * g);
            }
        } else
            CHECK(0, "%s: topology: %s", sh->name, err.message);
        ss_topology_free(&t);
        if (sh->closed) { /* signed volume by the divergence theorem over fan triangles */
            double vol = 0;
            for (uint32_t f = 0; f < m.num_faces; f++) {
                uint32_t a = m.face_start[f], n = m.face_start[f + 1] - a;
                const double *p0 = m.positions + 3 * (size_t)m.face_verts[a];
                for (uint32_t k = 1; k + 1 < n; k++) {
                    const double *p1 = m.positions + 3 * (size_t)m.face_verts[a + k];
                    const double *p2 = m.positions + 3 * (size_t)m.face_verts[a + k + 1];
                    vol += (p0[0] * (p1[1] * p2[2] - p1[2] * p2[1]) -
                            p0[1] * (p1[0] * p2[2] - p1[2] * p2[0]) +
                            p0[2] * (p1[0] * p2[1] - p1[1] * p2[0])) / 6;
                }
            }
            CHECK(vol > 0, "%s: signed volume %g (faces wound inward)", sh->name, vol);
        }
        ss_mesh_free(&m);
    }
}

/* The matcher must pair permuted copies exactly and tell coincident points
 * apart by their limits (so the comparison cannot pass by mismatching). */
SS_TEST(matcher_pairs_permuted_and_coincident_points)
{
    enum { N = 200 };
    vdata a = {0}, b = {0};
    a.n = b.n = N;
    a.p = malloc(3 * sizeof(double) * N), a.l = malloc(3 * sizeof(double) * N);
    b.p = malloc(3 * sizeof(double) * N), b.l = malloc(3 * sizeof(double) * N);
    uint32_t *match = malloc(sizeof *match * N);
    if (!a.p || !a.l || !b.p || !b.l || !match)
        abort();
    for (uint32_t i = 0; i < N; i++) {
        uint32_t src = i / 2; /* pairs of coincident refined points */
        uint32_t j = (i * 73u) % N; /* 73 is prime to 200: a permutation */
        for (int c = 0; c < 3; c++) {
            double p = sst_noise(5, 3 * src + (uint32_t)c), l = p + 0.01 * (i & 1) + 0.1;
            a.p[3 * i + c] = p;
            a.l[3 * i + c] = l;
            b.p[3 * j + c] = p + 1e-14;
            b.l[3 * j + c] = l;
        }
    }
    match_vertices(&a, &b, 1e-9, match);
    for (uint32_t i = 0; i < N; i++)
        CHECK(match[i] == (i * 73u) % N, "vertex %u matched to %u", i, match[i]);
    free(match);
    vdata_free(&a);
    vdata_free(&b);
}

/* The comparison must catch a wrong rule: subshade with the edge-only
 * boundary rule against OpenSubdiv with corners kept sharp differs on an
 * open grid (corners) but not on a closed cube. */
SS_TEST(osd_comparison_catches_a_wrong_boundary_rule)
{
    if (!find_oracle())
        SS_SKIP("OpenSubdiv (libosd-dev) not found: no oracle binary %.120s; "
                "install it and rebuild", oracle);
    if (!make_tmpdir())
        SS_SKIP("cannot create a temporary directory: %s", strerror(errno));
    const ss_test_shape *grid = NULL, *cube = NULL;
    for (size_t i = 0; i < ss_test_num_shapes; i++) {
        if (!strcmp(ss_test_shapes[i].name, "quad_grid_5x4"))
            grid = &ss_test_shapes[i];
        if (!strcmp(ss_test_shapes[i].name, "cube"))
            cube = &ss_test_shapes[i];
    }
    CHECK(grid && cube, "shapes quad_grid_5x4 and cube not in the table");
    if (!grid || !cube)
        return;
    int f = compare_shape(grid, SS_SCHEME_CATMARK, SS_BOUNDARY_EDGE, SS_BOUNDARY_CORNER, 1);
    CHECK(f > 0, "edge-only rule against OpenSubdiv's corner rule passed on an open grid");
    f = compare_shape(cube, SS_SCHEME_CATMARK, SS_BOUNDARY_EDGE, SS_BOUNDARY_CORNER, 1);
    CHECK(f == 0, "the boundary rule changed a closed cube (%d levels differ)", f);
}

/* ---- the oracle takes OpenSubdiv's sharpness tags ------------------------ */

/* Run the oracle on m written with its tags. */
static int oracle_on(const ss_mesh *m, const char *name, ss_scheme s, ss_boundary b, int level, vdata *d)
{
    char obj[512];
    snprintf(obj, sizeof obj, "%s/%s.obj", tmpdir, name);
    if (sst_write_obj(m, obj) != 0) {
        printf("  cannot write %s\n", obj);
        return -1;
    }
    int r = run_oracle(obj, s, b, level, d);
    remove(obj);
    return r;
}

static const ss_test_shape *shape_named(const char *name)
{
    for (size_t i = 0; i < ss_test_num_shapes; i++)
        if (!strcmp(ss_test_shapes[i].name, name))
            return &ss_test_shapes[i];
    return NULL;
}

/* Points off the cube [-1,1]^3's surface (max-norm not 1). */
static uint32_t off_cube(const double *p, uint32_t n)
{
    uint32_t off = 0;
    for (uint32_t i = 0; i < n; i++) {
        double m = 0;
        for (int c = 0; c < 3; c++)
            m = fabs(p[3 * (size_t)i + c]) > m ? fabs(p[3 * (size_t)i + c]) : m;
        off += fabs(m - 1) > 1e-12;
    }
    return off;
}


/* Every edge of a cube infinitely sharp: OpenSubdiv keeps every refined and
 * limit point on the cube's faces (each face is bounded by straight creases
 * between corners); without the tags none stays. */
SS_TEST(oracle_takes_crease_tags)
{
    NEED_ORACLE();
    const ss_test_shape *cube = shape_named("cube");
    CHECK(cube != NULL, "no cube shape");
    if (!cube)
        return;
    ss_mesh m = {0};
    cube->build(&m);
    uint32_t bound = 0;
    for (uint32_t i = 0; i < 3 * m.num_vertices; i++)
        bound += fabs(fabs(m.positions[i]) - 1) > 0;
    CHECK(bound == 0, "the cube shape is not [-1,1]^3");
    vdata smooth = {0}, sharp = {0};
    if (oracle_on(&m, "cube_smooth", SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 3, &smooth) == 0) {
        CHECK(off_cube(smooth.p, smooth.n) > smooth.n / 2, "the smooth cube stays on its faces");
    } else
        CHECK(0, "oracle failed on the smooth cube");
    for (uint32_t f = 0; f < m.num_faces; f++)
        for (uint32_t c = m.face_start[f]; c < m.face_start[f + 1]; c++) {
            uint32_t d = c + 1 < m.face_start[f + 1] ? c + 1 : m.face_start[f];
            sst_sharp_edge(&m, m.face_verts[c], m.face_verts[d], SS_INFINITELY_SHARP);
        }
    if (oracle_on(&m, "cube_sharp", SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 3, &sharp) == 0) {
        CHECK(off_cube(sharp.p, sharp.n) == 0, "%u refined points off the sharp cube", off_cube(sharp.p, sharp.n));
        CHECK(off_cube(sharp.l, sharp.n) == 0, "%u limit points off the sharp cube", off_cube(sharp.l, sharp.n));
    } else
        CHECK(0, "oracle failed on the sharp cube");
    vdata_free(&smooth);
    vdata_free(&sharp);
    ss_mesh_free(&m);
}

/* An infinitely sharp corner tag keeps its vertex in place at the limit;
 * untagged, the limit moves away. */
SS_TEST(oracle_takes_corner_tags)
{
    NEED_ORACLE();
    ss_mesh m = {0};
    sst_grid(&m, 4, 4, 0);
    const uint32_t v = 2 * 5 + 2; /* the middle vertex (2, 2) */
    m.positions[3 * v + 2] = 1.0;
    const double want[3] = {2, 2, 1};
    for (int tagged = 0; tagged < 2; tagged++) {
        if (tagged)
            sst_sharp_vertex(&m, v, SS_INFINITELY_SHARP);
        vdata d = {0};
        if (oracle_on(&m, "corner", SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 2, &d) != 0) {
            CHECK(0, "oracle failed (tagged %d)", tagged);
            continue;
        }
        int fixed = 0;
        for (uint32_t i = 0; i < d.n; i++)
            fixed += dist3(d.l + 3 * (size_t)i, want) < 1e-14;
        CHECK(fixed == tagged, "tagged %d: %d limit points at the tagged vertex", tagged, fixed);
        vdata_free(&d);
    }
    ss_mesh_free(&m);
}

/* Chaikin's rule changes the surface where the sharpness varies along a
 * crease, and only there: with equal values it is the uniform rule. */
SS_TEST(oracle_takes_the_creasing_method)
{
    NEED_ORACLE();
    for (int uneven = 0; uneven < 2; uneven++) {
        ss_mesh m = {0};
        sst_grid(&m, 4, 4, 0);
        for (uint32_t i = 0; i < m.num_vertices; i++)
            m.positions[3 * i + 2] = sst_noise(7, i);
        for (uint32_t i = 0; i < 4; i++) /* the row j = 2 */
            sst_sharp_edge(&m, 2 * 5 + i, 2 * 5 + i + 1, uneven ? 0.5f + 1.0f * (float)i : 2.0f);
        vdata a = {0}, b = {0};
        int ok = oracle_on(&m, "uniform", SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 3, &a) == 0;
        m.crease_method = SS_CREASE_CHAIKIN;
        ok = ok && oracle_on(&m, "chaikin", SS_SCHEME_CATMARK, SS_BOUNDARY_CORNER, 3, &b) == 0;
        CHECK(ok && a.n == b.n, "oracle failed (uneven %d)", uneven);
        double diff = 0;
        for (uint32_t i = 0; ok && a.n == b.n && i < a.n; i++) {
            double dp = dist3(a.p + 3 * (size_t)i, b.p + 3 * (size_t)i);
            diff = dp > diff ? dp : diff;
        }
        if (uneven)
            CHECK(diff > 1e-6, "Chaikin equals uniform on uneven sharpness (%g)", diff);
        else
            CHECK(diff == 0, "Chaikin differs from uniform on even sharpness (%g)", diff);
        vdata_free(&a);
        vdata_free(&b);
        ss_mesh_free(&m);
    }
}

/* The sharp comparison must catch sharpness ignored or creased by the wrong
 * method (quiet runs: nothing is counted). */
SS_TEST(osd_sharp_comparison_catches_wrong_sharpness)
{
    NEED_ORACLE();
    const char *names[] = {"grid_crease_0.5", "grid_crease_inf", "cube_vertex_corners", "tri_grid_crease_1.5",
                           "grid_uneven_chaikin", "cube_face_loop_chaikin", "tri_grid_chaikin"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const ss_test_shape *sh = NULL;
        for (size_t j = 0; j < ss_sharp_num_shapes; j++)
            if (!strcmp(ss_sharp_shapes[j].name, names[i]))
                sh = &ss_sharp_shapes[j];
        CHECK(sh != NULL, "no sharp shape %s", names[i]);
        if (!sh)
            continue;
        ss_scheme s = (sh->schemes & SST_CATMARK) && strncmp(names[i], "tri_", 4) ? SS_SCHEME_CATMARK : SS_SCHEME_LOOP;
        tamper = i < 4 ? TAMPER_DROP : TAMPER_METHOD;
        int f = compare_shape_in(sh, s, SS_BOUNDARY_CORNER, SS_BOUNDARY_CORNER, 1, &worst_sharp[s]);
        tamper = TAMPER_NONE;
        CHECK(f > 0, "%s: %s passed", names[i], i < 4 ? "dropping the sharpness" : "the other creasing method");
    }
}

static void report_worst(void)
{
    for (int s = 0; s < 4; s++) {
        const worst *w = s < 2 ? &worst_by_scheme[s] : &worst_sharp[s - 2];
        if (s >= 2 && w->cases)
            printf("sharp shapes, %d of the comparisons refined positions only (limit refused): ", w->refined_only);
        if (!w->cases)
            continue;
        printf("worst %s over %d shapes, %d comparisons (shape x boundary x level): refined %.3g (%s), limit %.3g (%s), "
               "normal %.3g (%s)\n",
               ss_scheme_name((ss_scheme)(s & 1)), w->shapes, w->cases, w->refined, w->refined_at, w->limit,
               w->limit_at, w->normal, w->normal_at);
    }
}

int main(void)
{
    SS_RUN(shapes_valid);
    SS_RUN(matcher_pairs_permuted_and_coincident_points);
    SS_RUN(osd_catmark_edge);
    SS_RUN(osd_catmark_corner);
    SS_RUN(osd_loop_edge);
    SS_RUN(osd_loop_corner);
    SS_RUN(osd_comparison_catches_a_wrong_boundary_rule);
    SS_RUN(osd_sharp_catmark_edge);
    SS_RUN(osd_sharp_catmark_corner);
    SS_RUN(osd_sharp_loop_edge);
    SS_RUN(osd_sharp_loop_corner);
    SS_RUN(osd_sharp_comparison_catches_wrong_sharpness);
    SS_RUN(osd_nonmanifold_catmark);
    SS_RUN(osd_nonmanifold_loop);
    SS_RUN(osd_nonmanifold_comparison_catches_unsharpened_splits);
    SS_RUN(oracle_takes_crease_tags);
    SS_RUN(oracle_takes_corner_tags);
    SS_RUN(oracle_takes_the_creasing_method);
    report_worst();
    if (tmpdir[0])
        rmdir(tmpdir);
    SS_TEST_EXIT();
}
