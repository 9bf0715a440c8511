/* tests/test_fvar.c - face-varying data (texture coordinates) against
 * OpenSubdiv 3.5, and its reading.
 *
 * Oracle: build/tests/osd/osd_fvar (Far::TopologyDescriptor with one
 * FVarChannel, PrimvarRefinerReal<double>::InterpolateFaceVarying and
 * LimitFaceVarying).  Shapes with seams written here: a cube with a UV cross
 * layout, a cylinder with one seam, the cube with creases, a semi-sharp
 * seam and a semi-sharp seam vertex, a grid with boundaries and a seam
 * across it, a grid whose seam ends inside (two darts), and triangle versions
 * for Loop.  For both schemes, both boundary modes, every linear
 * interpolation mode and levels 1..4, every corner of the last level must
 * carry OpenSubdiv's refined UV to 1e-12 and its limit UV to 1e-12, corners
 * matched by position within each face (the face orders agree).  One
 * allowance, checked exactly rather than loosened: OpenSubdiv 3.5's
 * LimitFaceVarying weighs a crease value with the float constants 2/3 and
 * 1/6 (their sum is 1 + 3e-8), subshade with the exact ones; where the
 * limits differ, OpenSubdiv's value must be what its float weights give on
 * subshade's crease (to 1e-12).  Without the oracle those cases are skipped,
 * saying why. */
#include "check.h"
#include "cli_run.h"

#include <subshade/io.h>
#include <subshade/limit.h>
#include <subshade/shade.h>

#include <errno.h>
#include <stdint.h>
#include <unistd.h>

#define TOL 1e-12

static char oracle[1024];
static char tmpdir[256];

static int find_oracle(void)
{
    const char *b = getenv("SS_BUILD");
    snprintf(oracle, sizeof oracle, "%s/tests/osd/osd_fvar", b && *b ? b : "build");
    return access(oracle, X_OK) == 0;
}

static int make_tmpdir(void)
{
    if (tmpdir[0]) return 1;
    const char *t = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/ss_fvar_XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(tmpdir)) {
        tmpdir[0] = 0;
        return 0;
    }
    return 1;
}

/* ---- shapes ------------------------------------------------------------- */

typedef struct shape {
    const char *name;
    int nv, nuv, nf, k;   /* k corners per face (3 or 4) */
    double pos[64 * 3], uv[96 * 2];
    int fv[64 * 4], fuv[64 * 4];
    char tags[256];
} shape;

static void text_add(char **buf, size_t *len, size_t *cap, const char *s)
{
    size_t n = strlen(s);
    if (*len + n + 1 > *cap) {
        *cap = 2 * (*len + n + 1);
        *buf = realloc(*buf, *cap);
    }
    memcpy(*buf + *len, s, n + 1);
    *len += n;
}

/* OBJ text of sh; tri: each quad as two triangles (0 1 2) (0 2 3). */
static char *shape_obj(const shape *sh, int tri)
{
    char *buf = NULL, line[256];
    size_t len = 0, cap = 0;
    text_add(&buf, &len, &cap, "");
    for (int i = 0; i < sh->nv; i++) {
        snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", sh->pos[3 * i], sh->pos[3 * i + 1], sh->pos[3 * i + 2]);
        text_add(&buf, &len, &cap, line);
    }
    for (int i = 0; i < sh->nuv; i++) {
        snprintf(line, sizeof line, "vt %.17g %.17g\n", sh->uv[2 * i], sh->uv[2 * i + 1]);
        text_add(&buf, &len, &cap, line);
    }
    for (int f = 0; f < sh->nf; f++) {
        const int *v = sh->fv + sh->k * f, *t = sh->fuv + sh->k * f;
        if (tri && sh->k == 4) {
            snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\nf %d/%d %d/%d %d/%d\n", v[0] + 1, t[0] + 1, v[1] + 1,
                     t[1] + 1, v[2] + 1, t[2] + 1, v[0] + 1, t[0] + 1, v[2] + 1, t[2] + 1, v[3] + 1, t[3] + 1);
        } else if (sh->k == 4) {
            snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d %d/%d\n", v[0] + 1, t[0] + 1, v[1] + 1, t[1] + 1, v[2] + 1,
                     t[2] + 1, v[3] + 1, t[3] + 1);
        } else {
            snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\n", v[0] + 1, t[0] + 1, v[1] + 1, t[1] + 1, v[2] + 1,
                     t[2] + 1);
        }
        text_add(&buf, &len, &cap, line);
    }
    text_add(&buf, &len, &cap, sh->tags);
    return buf;
}

/* The cube with its six faces laid out as a cross on a 4 x 3 grid of cells. */
static void cube_cross(shape *sh, const char *name, const char *tags)
{
    memset(sh, 0, sizeof *sh);
    sh->name = name;
    static const double p[8][3] = { { -1, -1, -1 }, { 1, -1, -1 }, { 1, 1, -1 }, { -1, 1, -1 },
                                    { -1, -1, 1 },  { 1, -1, 1 },  { 1, 1, 1 },  { -1, 1, 1 } };
    /* faces (0-based vertices) and the grid point (i, j) of each corner */
    static const int f[6][4] = { { 4, 5, 6, 7 }, { 1, 0, 3, 2 }, { 5, 1, 2, 6 },
                                 { 0, 4, 7, 3 }, { 7, 6, 2, 3 }, { 0, 1, 5, 4 } };
    static const int g[6][4][2] = { { { 1, 1 }, { 2, 1 }, { 2, 2 }, { 1, 2 } }, { { 3, 1 }, { 4, 1 }, { 4, 2 }, { 3, 2 } },
                                    { { 2, 1 }, { 3, 1 }, { 3, 2 }, { 2, 2 } }, { { 0, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } },
                                    { { 1, 2 }, { 2, 2 }, { 2, 3 }, { 1, 3 } }, { { 1, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 } } };
    sh->nv = 8, sh->nf = 6, sh->k = 4, sh->nuv = 20;
    memcpy(sh->pos, p, sizeof p);
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 5; i++) {
            sh->uv[2 * (5 * j + i)] = i / 4.0;
            sh->uv[2 * (5 * j + i) + 1] = j / 3.0;
        }
    for (int i = 0; i < 6; i++)
        for (int c = 0; c < 4; c++) {
            sh->fv[4 * i + c] = f[i][c];
            sh->fuv[4 * i + c] = 5 * g[i][c][1] + g[i][c][0];
        }
    snprintf(sh->tags, sizeof sh->tags, "%s", tags);
}

/* An open cylinder of 6 segments and 2 rows, one seam where u wraps. */
static void cylinder(shape *sh)
{
    memset(sh, 0, sizeof *sh);
    sh->name = "cylinder-seam";
    sh->nv = 18, sh->nuv = 21, sh->nf = 12, sh->k = 4;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 7; i++) {
            if (i < 6) {
                double a = 2 * 3.14159265358979323846 * i / 6;
                sh->pos[3 * (6 * j + i)] = cos(a), sh->pos[3 * (6 * j + i) + 1] = sin(a);
                sh->pos[3 * (6 * j + i) + 2] = j * 0.8;
            }
            sh->uv[2 * (7 * j + i)] = i / 6.0, sh->uv[2 * (7 * j + i) + 1] = j / 2.0;
        }
    for (int j = 0, f = 0; j < 2; j++)
        for (int i = 0; i < 6; i++, f++) {
            int a = 6 * j + i, b = 6 * j + (i + 1) % 6;
            int v[4] = { a, b, b + 6, a + 6 }, t[4] = { 7 * j + i, 7 * j + i + 1, 7 * (j + 1) + i + 1, 7 * (j + 1) + i };
            memcpy(sh->fv + 4 * f, v, sizeof v);
            memcpy(sh->fuv + 4 * f, t, sizeof t);
        }
}

/* An n x n grid of quads in the plane (UV = position / n), optionally split
 * along a seam: mode 1 the column line x = 2 from boundary to boundary,
 * mode 2 the faces above y = 2 take a second value at the one vertex (2, 2)
 * (the seam runs from (1, 2) to (3, 2): darts at both ends). */
static void grid(shape *sh, const char *name, int n, int mode)
{
    memset(sh, 0, sizeof *sh);
    sh->name = name;
    int m = n + 1;
    sh->nv = m * m, sh->nf = n * n, sh->k = 4;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
            int v = m * j + i;
            sh->pos[3 * v] = i, sh->pos[3 * v + 1] = j, sh->pos[3 * v + 2] = 0.1 * ((i * 7 + j * 3) % 5);
            sh->uv[2 * v] = (double)i / n, sh->uv[2 * v + 1] = (double)j / n;
        }
    sh->nuv = m * m;
    int extra = sh->nuv; /* second values start here */
    if (mode == 1)
        for (int j = 0; j < m; j++) { /* the right side's copy of column 2, shifted */
            sh->uv[2 * (extra + j)] = 2.0 / n + 0.3, sh->uv[2 * (extra + j) + 1] = (double)j / n + 0.05;
            sh->nuv++;
        }
    if (mode == 2) {
        sh->uv[2 * extra] = 2.0 / n + 0.1, sh->uv[2 * extra + 1] = 2.0 / n + 0.2;
        sh->nuv++;
    }
    for (int j = 0, f = 0; j < n; j++)
        for (int i = 0; i < n; i++, f++) {
            int v[4] = { m * j + i, m * j + i + 1, m * (j + 1) + i + 1, m * (j + 1) + i };
            memcpy(sh->fv + 4 * f, v, sizeof v);
            for (int c = 0; c < 4; c++) {
                int x = v[c] % m, y = v[c] / m, t = v[c];
                if (mode == 1 && x == 2 && i >= 2) t = extra + y;
                if (mode == 2 && x == 2 && y == 2 && j >= 2) t = extra;
                sh->fuv[4 * f + c] = t;
            }
        }
}

/* An octahedron with a seam along two edges (an open cut from pole to pole). */
static void octahedron(shape *sh)
{
    memset(sh, 0, sizeof *sh);
    sh->name = "octahedron-seam";
    static const double p[6][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
    memcpy(sh->pos, p, sizeof p);
    sh->nv = 6, sh->nf = 8, sh->k = 3;
    /* UVs: equator vertices i = 0..3 at u = i / 4 and a copy of vertex 0 at u = 1; poles per face */
    int nuv = 0;
    for (int i = 0; i <= 4; i++) sh->uv[2 * nuv] = i / 4.0, sh->uv[2 * nuv + 1] = 0.5, nuv++;
    for (int i = 0; i < 4; i++) sh->uv[2 * nuv] = (i + 0.5) / 4, sh->uv[2 * nuv + 1] = 1.0, nuv++; /* north 5..8 */
    for (int i = 0; i < 4; i++) sh->uv[2 * nuv] = (i + 0.5) / 4, sh->uv[2 * nuv + 1] = 0.0, nuv++; /* south 9..12 */
    sh->nuv = nuv;
    for (int i = 0; i < 4; i++) {
        int a = i, b = (i + 1) % 4, ta = i, tb = i + 1;
        int *v = sh->fv + 3 * i, *t = sh->fuv + 3 * i;
        v[0] = a, v[1] = b, v[2] = 4, t[0] = ta, t[1] = tb, t[2] = 5 + i;
        v = sh->fv + 3 * (4 + i), t = sh->fuv + 3 * (4 + i);
        v[0] = b, v[1] = a, v[2] = 5, t[0] = tb, t[1] = ta, t[2] = 9 + i;
    }
}

/* ---- one comparison ------------------------------------------------------ */

typedef struct result {
    int cases, failed, float_crease;
    double worst_uv, worst_limit;
} result;

static ss_fvar_linear all_modes[] = { SS_FVAR_LINEAR_NONE,          SS_FVAR_LINEAR_CORNERS_ONLY,
                                      SS_FVAR_LINEAR_CORNERS_PLUS1, SS_FVAR_LINEAR_CORNERS_PLUS2,
                                      SS_FVAR_LINEAR_BOUNDARIES,    SS_FVAR_LINEAR_ALL };

/* Our level-L corners: positions, UVs, limit UVs (3, 2, 2 per corner). */
typedef struct corners {
    uint32_t nf, nc;
    uint32_t *face_start;
    double *p, *uv, *lim;
} corners;

static void corners_free(corners *c)
{
    free(c->face_start), free(c->p), free(c->uv), free(c->lim);
    memset(c, 0, sizeof *c);
}

static int ours(const char *text, const char *name, ss_scheme s, ss_boundary b, int level, ss_fvar_linear mode,
                corners *out)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_refiner r = { 0 };
    ss_fvar fv = { 0 };
    ss_stencils *ls = NULL;
    double *p = NULL, *uv = NULL;
    int ok = 0;
    memset(out, 0, sizeof *out);
    if (ss_read_obj_memory(text, strlen(text), name, &m, NULL, &err) || ss_mesh_validate(&m, NULL, NULL, &err)) {
        printf("  %s: %s\n", name, err.message);
        goto done;
    }
    ss_refine_options ro = { 0 };
    ro.scheme = s, ro.boundary = b, ro.levels = level;
    if (ss_refiner_build(&r, &m, &ro, &err) || ss_fvar_build(&fv, &r, m.num_uvs, m.corner_uvs, mode, &err) ||
        ss_refine_data(&r, 0, level, m.positions, 3, &p, &err) ||
        ss_fvar_refine_data(&fv, 0, level, m.uvs, 2, &uv, &err) || ss_fvar_limit_stencils(&ls, &fv, &r, &err)) {
        printf("  %s: %s\n", name, err.message);
        goto done;
    }
    const ss_topology *t = &r.level[level];
    const ss_fvar_level *fl = &fv.level[level];
    out->nf = t->num_faces, out->nc = t->face_start[t->num_faces];
    out->face_start = malloc((out->nf + 1) * sizeof *out->face_start);
    out->p = malloc(3 * sizeof(double) * out->nc);
    out->uv = malloc(2 * sizeof(double) * out->nc);
    out->lim = malloc(2 * sizeof(double) * out->nc);
    double *lim = malloc(2 * sizeof(double) * (fl->num_values + 1));
    if (!out->face_start || !out->p || !out->uv || !out->lim || !lim) {
        free(lim);
        goto done;
    }
    ss_stencils_apply(ls, uv, 2, lim, 2, 2, 1);
    memcpy(out->face_start, t->face_start, (out->nf + 1) * sizeof *out->face_start);
    for (uint32_t c = 0; c < out->nc; c++) {
        uint32_t v = t->face_verts[c], x = fl->corner_values[c];
        memcpy(out->p + 3 * c, p + 3 * v, 3 * sizeof(double));
        memcpy(out->uv + 2 * c, uv + 2 * x, 2 * sizeof(double));
        memcpy(out->lim + 2 * c, lim + 2 * x, 2 * sizeof(double));
    }
    free(lim);
    ok = 1;
done:
    if (!ok) corners_free(out);
    ss_stencils_destroy(ls);
    free(p), free(uv);
    ss_fvar_free(&fv);
    ss_refiner_free(&r);
    ss_mesh_free(&m);
    return ok;
}

/* Run the oracle to level `levels`; out[l - 1] gets level l's corners. */
static int theirs(const char *path, ss_scheme s, ss_boundary b, int levels, ss_fvar_linear mode, corners *out)
{
    char cmd[2048];
    memset(out, 0, (size_t)levels * sizeof *out);
    snprintf(cmd, sizeof cmd, "'%s' '%s' %s %s %d %s", oracle, path, ss_scheme_name(s), ss_boundary_name(b), levels,
             ss_fvar_linear_name(mode));
    FILE *f = popen(cmd, "r");
    if (!f) return 0;
    int ok = 1;
    for (int l = 1; ok && l <= levels; l++) {
        unsigned nf = 0, nc = 0;
        int lv = 0;
        corners *o = &out[l - 1];
        ok = fscanf(f, " level %d faces %u corners %u", &lv, &nf, &nc) == 3 && lv == l && nc < 10000000u;
        if (!ok) break;
        o->nf = nf, o->nc = nc;
        o->p = malloc(3 * sizeof(double) * (nc + 1));
        o->uv = malloc(2 * sizeof(double) * (nc + 1));
        o->lim = malloc(2 * sizeof(double) * (nc + 1));
        ok = o->p && o->uv && o->lim;
        for (unsigned c = 0; ok && c < nc; c++) {
            double *p = o->p + 3 * c, *u = o->uv + 2 * c, *q = o->lim + 2 * c;
            ok = fscanf(f, "%lf %lf %lf %lf %lf %lf %lf", p, p + 1, p + 2, u, u + 1, q, q + 1) == 7;
        }
    }
    int st = pclose(f);
    if (!ok || st != 0) {
        printf("  oracle failed (status %d): %s\n", st, cmd);
        for (int l = 0; l < levels; l++) corners_free(&out[l]);
        return 0;
    }
    return 1;
}

static double dist(const double *a, const double *b, int n)
{
    double d = 0;
    for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

/* OpenSubdiv's float-weighted limit of a crease value whose exact limit is
 * lim = 2/3 v + 1/6 (a + b). */
static double float_crease(double lim, double v)
{
    double ends = 6.0 * (lim - 2.0 / 3.0 * v);
    return (double)(2.0f / 3.0f) * v + (double)(1.0f / 6.0f) * ends;
}

/* Face centroids of n faces of k corners at positions p, sorted by x with their index. */
typedef struct fkey {
    double c[3];
    uint32_t f;
} fkey;

static int cmp_fkey(const void *a, const void *b)
{
    double x = ((const fkey *)a)->c[0], y = ((const fkey *)b)->c[0];
    return x < y ? -1 : x > y;
}

/* OpenSubdiv's face with the centroid of ours (faces of both have k corners), or -1. */
static long find_face(const fkey *keys, uint32_t n, const double *c)
{
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
        uint32_t mid = (lo + hi) / 2;
        if (keys[mid].c[0] < c[0] - 1e-9) lo = mid + 1;
        else hi = mid;
    }
    for (uint32_t i = lo; i < n && keys[i].c[0] <= c[0] + 1e-9; i++)
        if (dist(keys[i].c, c, 3) <= 1e-9) return keys[i].f;
    return -1;
}

/* Compare our level with OpenSubdiv's: faces matched by centroid, corners by position. */
static int compare_level(const char *what, const corners *a, const corners *o, result *res)
{
    int bad = 0;
    CHECK(a->nf == o->nf && a->nc == o->nc, "%s: %u faces %u corners, OpenSubdiv %u and %u", what, a->nf, a->nc, o->nf,
          o->nc);
    if (a->nf != o->nf || a->nc != o->nc || !a->nf) return 1;
    uint32_t k = a->nc / a->nf;
    fkey *keys = malloc(o->nf * sizeof *keys);
    if (!keys) return 1;
    for (uint32_t f = 0; f < o->nf; f++) {
        keys[f].f = f;
        for (int x = 0; x < 3; x++) {
            double sum = 0;
            for (uint32_t i = 0; i < k; i++) sum += o->p[3 * (k * f + i) + x];
            keys[f].c[x] = sum / k;
        }
    }
    qsort(keys, o->nf, sizeof *keys, cmp_fkey);
    for (uint32_t fc = 0; fc < a->nf && bad < 3; fc++) {
        uint32_t c0 = a->face_start[fc];
        double cen[3] = { 0, 0, 0 };
        for (uint32_t i = 0; i < k; i++)
            for (int x = 0; x < 3; x++) cen[x] += a->p[3 * (c0 + i) + x] / k;
        long of = find_face(keys, o->nf, cen);
        if (of < 0) {
            CHECK(0, "%s: face %u has no OpenSubdiv face at its centroid", what, fc);
            bad++;
            continue;
        }
        uint32_t o0 = (uint32_t)of * k;
        for (uint32_t i = 0; i < k && bad < 3; i++) {
            uint32_t c = c0 + i, j = 0;
            while (j < k && dist(a->p + 3 * c, o->p + 3 * (o0 + j), 3) > 1e-9) j++;
            if (j == k) {
                CHECK(0, "%s: face %u corner %u has no OpenSubdiv corner at its position", what, fc, i);
                bad++;
                continue;
            }
            const double *ou = o->uv + 2 * (o0 + j), *ol = o->lim + 2 * (o0 + j);
            double du = dist(a->uv + 2 * c, ou, 2), dl = dist(a->lim + 2 * c, ol, 2);
            if (du > res->worst_uv) res->worst_uv = du;
            if (dl > TOL) { /* OpenSubdiv's float crease weights on our crease */
                double fl[2] = { float_crease(a->lim[2 * c], a->uv[2 * c]), float_crease(a->lim[2 * c + 1], a->uv[2 * c + 1]) };
                if (dist(fl, ol, 2) <= TOL) {
                    res->float_crease++;
                    dl = 0;
                }
            }
            if (dl > res->worst_limit) res->worst_limit = dl;
            if (du > TOL || dl > TOL) {
                bad++;
                CHECK(0, "%s face %u corner %u: uv (%.17g %.17g) vs OpenSubdiv (%.17g %.17g); limit (%.17g %.17g) vs (%.17g %.17g)",
                      what, fc, i, a->uv[2 * c], a->uv[2 * c + 1], ou[0], ou[1], a->lim[2 * c], a->lim[2 * c + 1], ol[0],
                      ol[1]);
            }
        }
    }
    free(keys);
    return bad;
}

#define LEVELS 4

static void compare(const shape *sh, int tri, ss_scheme s, ss_boundary b, result *res)
{
    char *text = shape_obj(sh, tri), path[512], name[128];
    snprintf(name, sizeof name, "%s%s", sh->name, tri ? "-tri" : "");
    snprintf(path, sizeof path, "%s/%s.obj", tmpdir, name);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL, "cannot write %s", path);
    if (!f) {
        free(text);
        return;
    }
    fputs(text, f);
    fclose(f);
    for (size_t mi = 0; mi < sizeof all_modes / sizeof *all_modes; mi++) {
        ss_fvar_linear mode = all_modes[mi];
        corners o[LEVELS];
        int ok = theirs(path, s, b, LEVELS, mode, o);
        CHECK(ok, "%s: oracle failed", name);
        if (!ok) continue;
        for (int level = 1; level <= LEVELS; level++) {
            corners a;
            char what[256];
            snprintf(what, sizeof what, "%s %s %s %s level %d", name, ss_scheme_name(s), ss_boundary_name(b),
                     ss_fvar_linear_name(mode), level);
            ok = ours(text, name, s, b, level, mode, &a);
            CHECK(ok, "%s: subshade failed", what);
            if (!ok) continue;
            res->cases++;
            if (compare_level(what, &a, &o[level - 1], res)) res->failed++;
            corners_free(&a);
        }
        for (int l = 0; l < LEVELS; l++) corners_free(&o[l]);
    }
    free(text);
}

static void run_shapes(ss_scheme s, int tri)
{
    static shape shapes[8];
    int n = 0;
    cube_cross(&shapes[n++], "cube-cross", "");
    cube_cross(&shapes[n++], "cube-cross-creases",
               "t crease 2/1/0 4 5 10\nt crease 2/1/0 6 2 2.5\nt crease 2/1/0 7 6 1.5\nt corner 1/1/0 0 1.5\n");
    cube_cross(&shapes[n++], "cube-cross-chaikin",
               "t crease 4/2/0 6 2 2 3 2.5 1.2\nt corner 1/1/0 6 3\nt creasemethod 0/0/1 chaikin\n");
    cylinder(&shapes[n++]);
    grid(&shapes[n++], "grid-seam", 4, 1);
    grid(&shapes[n++], "grid-darts", 4, 2);
    grid(&shapes[n++], "grid-plain", 3, 0);
    if (tri) octahedron(&shapes[n++]);
    result res = { 0 };
    for (int b = 0; b < 2; b++)
        for (int i = 0; i < n; i++) compare(&shapes[i], tri && shapes[i].k == 4, s, (ss_boundary)b, &res);
    printf("  %s: %d cases, %d failed; worst |uv| %.3g, worst |limit| %.3g (%d crease limits at OpenSubdiv's float "
           "weights)\n",
           ss_scheme_name(s), res.cases, res.failed, res.worst_uv, res.worst_limit, res.float_crease);
    CHECK(res.cases > 0, "no case ran");
}

#define NEED_ORACLE()                                                                              \
    do {                                                                                           \
        if (!find_oracle())                                                                        \
            SS_SKIP("OpenSubdiv (libosd-dev) not found: no oracle binary %.120s; install it and "  \
                    "rebuild", oracle);                                                            \
        if (!make_tmpdir()) SS_SKIP("cannot create a temporary directory: %s", strerror(errno));  \
    } while (0)

SS_TEST(catmark_matches_opensubdiv)
{
    NEED_ORACLE();
    run_shapes(SS_SCHEME_CATMARK, 0);
}

SS_TEST(loop_matches_opensubdiv)
{
    NEED_ORACLE();
    run_shapes(SS_SCHEME_LOOP, 1);
}


/* ---- without the oracle --------------------------------------------------- */

/* UVs that are a function of the vertex (no seam) under SS_FVAR_LINEAR_NONE
 * take the vertex's own masks: the same as refining them as vertex data,
 * creases included, and their limit the vertex limit. */
SS_TEST(no_seam_equals_vertex_data)
{
    shape sh;
    grid(&sh, "grid-plain", 3, 0);
    snprintf(sh.tags, sizeof sh.tags, "t crease 2/1/0 5 6 1.5\nt corner 1/1/0 10 2\n");
    char *text = shape_obj(&sh, 0);
    for (int s = 0; s < 2; s++) {
        ss_mesh m0 = { 0 }, m = { 0 };
        ss_error err = { 0 };
        CHECK(ss_read_obj_memory(text, strlen(text), "grid", &m0, NULL, &err) == SS_OK, "%s", err.message);
        if (s == 1) CHECK(ss_mesh_triangulate(&m, &m0, &err) == SS_OK, "%s", err.message);
        else ss_mesh_copy(&m, &m0, &err);
        ss_refiner r = { 0 };
        ss_fvar fv = { 0 };
        ss_refine_options ro = { 0 };
        ro.scheme = (ss_scheme)s, ro.levels = 3;
        CHECK(ss_refiner_build(&r, &m, &ro, &err) == SS_OK, "%s", err.message);
        CHECK(ss_fvar_build(&fv, &r, m.num_uvs, m.corner_uvs, SS_FVAR_LINEAR_NONE, &err) == SS_OK, "%s", err.message);
        double *vu = malloc(2 * sizeof(double) * m.num_vertices), *a = NULL, *b = NULL;
        for (uint32_t c = 0; c < m.face_start[m.num_faces]; c++)
            memcpy(vu + 2 * m.face_verts[c], m.uvs + 2 * m.corner_uvs[c], 2 * sizeof(double));
        CHECK(ss_refine_data(&r, 0, 3, vu, 2, &a, &err) == SS_OK, "%s", err.message);
        CHECK(ss_fvar_refine_data(&fv, 0, 3, m.uvs, 2, &b, &err) == SS_OK, "%s", err.message);
        ss_stencils *ls = NULL;
        CHECK(ss_fvar_limit_stencils(&ls, &fv, &r, &err) == SS_OK, "%s", err.message);
        const ss_topology *t = &r.level[3];
        uint32_t nvl = fv.level[3].num_values;
        double *lb = malloc(2 * sizeof(double) * nvl), *la = malloc(2 * sizeof(double) * t->num_vertices);
        double *pa = malloc(3 * sizeof(double) * t->num_vertices), *p3 = NULL;
        CHECK(ss_refine_data(&r, 0, 3, m.positions, 3, &p3, &err) == SS_OK, "%s", err.message);
        ss_stencils_apply(ls, b, 2, lb, 2, 2, 1);
        ss_limit_desc d = { 0 };
        d.points = p3, d.position = pa, d.data = a, d.width = 2, d.data_out = la;
        CHECK(ss_limit_eval(&r, &d, &err) == SS_OK, "%s", err.message);
        CHECK(nvl == t->num_vertices, "%u values for %u vertices", nvl, t->num_vertices);
        double worst = 0, worst_lim = 0;
        for (uint32_t c = 0; c < t->face_start[t->num_faces]; c++) {
            uint32_t v = t->face_verts[c], x = fv.level[3].corner_values[c];
            worst = fmax(worst, fmax(fabs(a[2 * v] - b[2 * x]), fabs(a[2 * v + 1] - b[2 * x + 1])));
            worst_lim = fmax(worst_lim, fmax(fabs(la[2 * v] - lb[2 * x]), fabs(la[2 * v + 1] - lb[2 * x + 1])));
        }
        CHECK(worst <= 1e-14 && worst_lim <= 1e-14, "%s: refined %.3g, limit %.3g apart", ss_scheme_name((ss_scheme)s),
              worst, worst_lim);
        free(vu), free(a), free(b), free(lb), free(la), free(pa), free(p3);
        ss_stencils_destroy(ls);
        ss_fvar_free(&fv);
        ss_refiner_free(&r);
        ss_mesh_free(&m);
        ss_mesh_free(&m0);
    }
    free(text);
}

/* A value index past the values is refused, naming the corner. */
SS_TEST(build_refuses_bad_index)
{
    shape sh;
    grid(&sh, "g", 1, 0);
    char *text = shape_obj(&sh, 0);
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), "g", &m, NULL, &err) == SS_OK, "%s", err.message);
    ss_refiner r = { 0 };
    CHECK(ss_refiner_build(&r, &m, NULL, &err) == SS_OK, "%s", err.message);
    ss_fvar fv = { 0 };
    m.corner_uvs[2] = m.num_uvs;
    CHECK(ss_fvar_build(&fv, &r, m.num_uvs, m.corner_uvs, SS_FVAR_LINEAR_ALL, &err) == SS_ERR_ARG, "accepted");
    CHECK(strstr(err.message, "corner 2") != NULL, "message: %s", err.message);
    ss_refiner_free(&r);
    ss_mesh_free(&m);
    free(text);
}

SS_TEST(linear_names)
{
    for (int i = 0; i <= SS_FVAR_LINEAR_BOUNDARIES; i++) {
        ss_fvar_linear l;
        CHECK(ss_fvar_linear_parse(ss_fvar_linear_name((ss_fvar_linear)i), &l) == 0 && (int)l == i, "mode %d", i);
    }
    ss_fvar_linear l;
    CHECK(ss_fvar_linear_parse("smooth", &l) == -1, "unknown name accepted");
}

static int read_obj_text(const char *text, ss_mesh *m, ss_warnings *w, ss_error *err)
{
    memset(m, 0, sizeof *m);
    return (int)ss_read_obj_memory(text, strlen(text), "t.obj", m, w, err);
}

SS_TEST(obj_reads_vt)
{
    ss_mesh m;
    ss_error err = { 0 };
    ss_warnings w = { 0 };
    const char *text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                       "vt 0 0\nvt 0.5 0\nvt 0.5 1 0\nvt 0 1\nvt 1 0\nvt 1\n"
                       "vn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf 2/-4/1 5/-2/1 6/-1/1 3/-3/1\n";
    CHECK(read_obj_text(text, &m, &w, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_uvs == 6 && m.uvs && m.corner_uvs, "%u uvs", m.num_uvs);
    static const uint32_t want[8] = { 0, 1, 2, 3, 2, 4, 5, 3 };
    for (int c = 0; m.corner_uvs && c < 8; c++) CHECK(m.corner_uvs[c] == want[c], "corner %d: %u", c, m.corner_uvs[c]);
    CHECK(m.uvs && m.uvs[2 * 5] == 1.0 && m.uvs[2 * 5 + 1] == 0.0, "vt with one coordinate");
    CHECK(w.count == 0 && m.corner_normals, "%zu warnings", w.count);
    ss_mesh_free(&m);
    ss_warnings_free(&w);

    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n", &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(!m.uvs && !m.corner_uvs && m.num_uvs == 0, "vt lines without use kept");
    ss_mesh_free(&m);
}

SS_TEST(obj_vt_errors_name_the_line)
{
    ss_mesh m;
    ss_error err = { 0 };
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n\nf 1/1 2/2 3/3\n", &m, NULL, &err) == SS_ERR_PARSE,
          "index past the vt lines accepted");
    CHECK(strstr(err.message, "t.obj:7") != NULL, "message: %s", err.message);
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/0 3/1\n", &m, NULL, &err) == SS_ERR_PARSE, "vt 0");
    CHECK(strstr(err.message, "t.obj:5") != NULL, "message: %s", err.message);
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/-2 3/1\n", &m, NULL, &err) == SS_ERR_PARSE,
          "relative vt before the first");
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3/1\n", &m, NULL, &err) == SS_ERR_PARSE,
          "face with vt at some corners");
    CHECK(strstr(err.message, "t.obj:5") != NULL, "message: %s", err.message);
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 nan\nf 1/1 2/1 3/1\n", &m, NULL, &err) == SS_ERR_PARSE,
          "non-finite vt");
    CHECK(read_obj_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0 0 0\nf 1/1 2/1 3/1\n", &m, NULL, &err) == SS_ERR_PARSE,
          "vt with 4 coordinates");
}

SS_TEST(obj_faces_without_vt_warn)
{
    ss_mesh m;
    ss_error err = { 0 };
    ss_warnings w = { 0 };
    const char *text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nvt 0.25 0.5\nvt 1 0\nvt 1 1\n"
                       "f 1/1 2/2 3/3\nf 2 5 3\n";
    CHECK(read_obj_text(text, &m, &w, &err) == SS_OK, "%s", err.message);
    CHECK(m.num_uvs == 4, "%u uvs", m.num_uvs);
    CHECK(m.corner_uvs && m.corner_uvs[3] == 3 && m.corner_uvs[4] == 3 && m.corner_uvs[5] == 3, "missing corners");
    CHECK(m.uvs && m.uvs[6] == 0.0 && m.uvs[7] == 0.0, "extra value not (0, 0)");
    CHECK(w.count == 1 && strstr(w.lines[0], "t.obj:10") && strstr(w.lines[0], "(0, 0)"), "warning: %s",
          w.count ? w.lines[0] : "none");
    ss_mesh_free(&m);
    ss_warnings_free(&w);
}

SS_TEST(ply_reads_uv)
{
    static const char *const names[3][2] = { { "s", "t" }, { "u", "v" }, { "texture_u", "texture_v" } };
    for (int i = 0; i < 3; i++) {
        char text[1024];
        snprintf(text, sizeof text,
                 "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                 "property float %s\nproperty double %s\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0 0 0\n1 0 0 0.5 0.25\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n",
                 names[i][0], names[i][1]);
        ss_mesh m = { 0 };
        ss_error err = { 0 };
        CHECK(ss_read_ply_memory(text, strlen(text), "t.ply", &m, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(m.num_uvs == 4 && m.uvs && m.corner_uvs, "%s %s: %u uvs", names[i][0], names[i][1], m.num_uvs);
        CHECK(m.uvs && m.uvs[2] == 0.5 && m.uvs[3] == 0.25, "values");
        for (uint32_t c = 0; m.corner_uvs && c < 4; c++) CHECK(m.corner_uvs[c] == m.face_verts[c], "corner %u", c);
        ss_mesh_free(&m);
    }
    const char *one = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float u\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0 0\n1 0 0 1\n0 1 0 0\n3 0 1 2\n";
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_ply_memory(one, strlen(one), "t.ply", &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(!m.uvs && !m.corner_uvs, "u alone read as texture coordinates");
    ss_mesh_free(&m);
}

/* Fan triangulation keeps every corner's UV. */
SS_TEST(triangulate_carries_uvs)
{
    shape sh;
    cube_cross(&sh, "c", "");
    char *text = shape_obj(&sh, 0);
    ss_mesh m = { 0 }, t = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), "c", &m, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_mesh_triangulate(&t, &m, &err) == SS_OK, "%s", err.message);
    CHECK(t.num_uvs == m.num_uvs && t.corner_uvs && t.uvs, "uvs not carried");
    for (uint32_t f = 0; t.corner_uvs && f < m.num_faces; f++) {
        const uint32_t *src = m.corner_uvs + 4 * f, *a = t.corner_uvs + 6 * f;
        uint32_t want[6] = { src[0], src[1], src[2], src[0], src[2], src[3] };
        for (int i = 0; i < 6; i++) CHECK(a[i] == want[i], "face %u corner %d", f, i);
    }
    ss_mesh_free(&m);
    ss_mesh_free(&t);
    free(text);
}

/* ss_shade's level-L UVs are the mesh's, refined by the same rules on the same levels. */
SS_TEST(shade_carries_uvs)
{
    shape sh;
    cube_cross(&sh, "cube", "t crease 2/1/0 6 2 2.5\n");
    char *text = shape_obj(&sh, 0);
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    CHECK(ss_read_obj_memory(text, strlen(text), "cube", &m, NULL, &err) == SS_OK, "%s", err.message);
    for (int mode = 0; mode <= SS_FVAR_LINEAR_BOUNDARIES; mode++) {
        ss_shade_options o = { 0 };
        o.levels = 2;
        o.uv_linear = (ss_fvar_linear)mode;
        ss_shade_result res = { 0 };
        CHECK(ss_shade(&m, &o, &res, NULL, &err) == SS_OK, "%s", err.message);
        ss_refiner r = { 0 };
        ss_fvar fv = { 0 };
        ss_refine_options ro = { 0 };
        ro.levels = 2;
        double *uv = NULL;
        CHECK(ss_refiner_build(&r, &m, &ro, &err) == SS_OK, "%s", err.message);
        CHECK(ss_fvar_build(&fv, &r, m.num_uvs, m.corner_uvs, o.uv_linear, &err) == SS_OK, "%s", err.message);
        CHECK(ss_fvar_refine_data(&fv, 0, 2, m.uvs, 2, &uv, &err) == SS_OK, "%s", err.message);
        const ss_topology *t = &r.level[2];
        CHECK(res.uvs && res.corner_uvs && res.num_uvs == fv.level[2].num_values, "%s: %u uvs, want %u",
              ss_fvar_linear_name(o.uv_linear), res.num_uvs, fv.level[2].num_values);
        CHECK(res.num_faces == t->num_faces, "faces");
        uint32_t bad = 0;
        for (uint32_t c = 0; res.corner_uvs && uv && c < t->face_start[t->num_faces]; c++) {
            const double *a = res.uvs + 2 * res.corner_uvs[c], *b = uv + 2 * fv.level[2].corner_values[c];
            bad += res.face_verts[c] != t->face_verts[c] || a[0] != b[0] || a[1] != b[1];
        }
        CHECK(bad == 0, "%s: %u corners differ", ss_fvar_linear_name(o.uv_linear), bad);
        free(uv);
        ss_fvar_free(&fv);
        ss_refiner_free(&r);
        ss_shade_result_free(&res);
    }
    ss_shade_options o = { 0 };
    o.uv_linear = (ss_fvar_linear)17;
    ss_shade_result res = { 0 };
    CHECK(ss_shade(&m, &o, &res, NULL, &err) == SS_ERR_ARG, "unknown uv_linear accepted");
    free(m.uvs), free(m.corner_uvs); /* without UVs: none in the result */
    m.uvs = NULL, m.corner_uvs = NULL, m.num_uvs = 0;
    memset(&o, 0, sizeof o);
    CHECK(ss_shade(&m, &o, &res, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(!res.uvs && !res.corner_uvs && res.num_uvs == 0, "UVs out of none");
    ss_shade_result_free(&res);
    ss_mesh_free(&m);
    free(text);
}

/* The commands take meshes with UVs, and --uv-linear names its modes. */
SS_TEST(cli_uv_linear)
{
    shape sh;
    cube_cross(&sh, "cube", "");
    char *text = shape_obj(&sh, 0);
    const char *dir = cli_tmpdir();
    const char *in = cli_write_file(dir, "cube.obj", text);
    char args[1400];
    cli_result r;
    for (int mode = 0; mode <= SS_FVAR_LINEAR_BOUNDARIES; mode++) {
        snprintf(args, sizeof args, "subdivide '%s' -o '%s/o.obj' --limit --uv-linear %s", in, dir,
                 ss_fvar_linear_name((ss_fvar_linear)mode));
        CHECK(cli_run(&r, args) >= 0 && r.status == 0, "%s: status %d: %s", args, r.status, r.err);
        snprintf(args, sizeof args, "shade '%s' -o '%s/o.ply' --levels 1 --uv-linear %s", in, dir,
                 ss_fvar_linear_name((ss_fvar_linear)mode));
        CHECK(cli_run(&r, args) >= 0 && r.status == 0, "%s: status %d: %s", args, r.status, r.err);
    }
    snprintf(args, sizeof args, "info '%s'", in);
    CHECK(cli_run(&r, args) >= 0 && r.status == 0 && strstr(r.out, "texture coordinates: 20 values"), "info: %s",
          r.out);
    snprintf(args, sizeof args, "info --json '%s'", in);
    CHECK(cli_run(&r, args) >= 0 && r.status == 0 && strstr(r.out, "\"texture_coordinates\": 20"), "info: %s", r.out);
    snprintf(args, sizeof args, "subdivide '%s' -o '%s/o.obj' --uv-linear smooth", in, dir);
    CHECK(cli_run(&r, args) >= 0 && r.status == 2 && strstr(r.err, "--uv-linear"), "status %d: %s", r.status, r.err);
    snprintf(args, sizeof args, "shade '%s' -o '%s/o.ply' --uv-linear", in, dir);
    CHECK(cli_run(&r, args) >= 0 && r.status == 2, "status %d: %s", r.status, r.err);
    free(text);
}

int main(void)
{
    SS_RUN(shade_carries_uvs);
    SS_RUN(cli_uv_linear);
    SS_RUN(no_seam_equals_vertex_data);
    SS_RUN(build_refuses_bad_index);
    SS_RUN(linear_names);
    SS_RUN(obj_reads_vt);
    SS_RUN(obj_vt_errors_name_the_line);
    SS_RUN(obj_faces_without_vt_warn);
    SS_RUN(ply_reads_uv);
    SS_RUN(triangulate_carries_uvs);
    SS_RUN(catmark_matches_opensubdiv);
    SS_RUN(loop_matches_opensubdiv);
    if (tmpdir[0]) {
        char cmd[300];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
        if (system(cmd)) fprintf(stderr, "could not remove %s\n", tmpdir);
    }
    SS_TEST_EXIT();
}
