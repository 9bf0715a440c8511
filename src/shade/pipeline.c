/* ss_shade: the paper's section 4, top to bottom.
 *   Initialisation: the refiner, each approach's K_w (A3's separation check
 *     first, so a bad request fails before the heavy work), and a plan: the
 *     fields, the bundle (the area normals of level K_n with every blend
 *     weight and p that starts there, carried together) and whether it is
 *     carried only where the weights can reach (support.c).
 *   Subdivision: positions 0..L; from K_n the bundle through the same
 *     stencils.
 *   Limit positions and normals: positions and n_L from the level-L limit
 *     masks, n_S and the bundled scalars through the position mask.
 *   Blending: per approach its b (weights_levels.c unless bundled), b^p and
 *     n_B (blend.c).
 *   Sectors (meshes with sharpness only): the same fields again per sector
 *     where sharp edges separate a vertex's faces (sectors.c). */
#include "shade_internal.h"
#include "normals_input.h"
#include "core/alloc.h"
#include "mesh/sharpness.h"

#include <stdlib.h>
#include <string.h>

static void progress(const ss_shade_run *run, const char *stage, int done, int total)
{
    if (run->o.progress) run->o.progress(run->o.progress_user, stage, (double)done / total);
}

static double *alloc_doubles(size_t n)
{
    return ss_alloc_array(n ? n : 1, sizeof(double));
}

static ss_result no_memory(ss_error *err, const char *what)
{
    return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %s", what);
}

/* Scalar channels carried along with the normals from level K_n. */
enum { CH_INDICATOR, CH_A4, CH_P, CH_COUNT };

/* What the run computes, decided once from the options and the K_w. */
typedef struct plan {
    unsigned approaches;     /* bit a: approach a asked for */
    int nl, ns;              /* n_L, n_S computed (results or inputs of a blend) */
    int on[CH_COUNT];        /* channel in the bundle */
    int slot[CH_COUNT];      /* its component (3 + i) */
    size_t width;            /* 3 + number of channels */
    int sparse;              /* the last step and the limit of the bundle only on the
                                weights' support (n_S is then not a result) */
    double *limit[CH_COUNT]; /* nv doubles: each channel's limit at L */
    const double *ns_rows;   /* n_S for the blends: out->subdiv_normals, or (n_S not a
                                result) read in place in the bundle's limits (lim) */
    size_t ns_stride;
    double *lim;             /* the bundle's limits, kept for ns */
    double *pv;              /* per-vertex p at L, kept for the sectors */
} plan;

/* The range of the control p values (p_vertex): refined p is clamped to it. */
static void p_range(const ss_shade_run *run, double *lo, double *hi)
{
    const double *p0 = run->o.p_vertex;
    *lo = *hi = p0[0];
    for (uint32_t v = 1; v < run->mesh->num_vertices; v++) {
        if (p0[v] < *lo) *lo = p0[v];
        if (p0[v] > *hi) *hi = p0[v];
    }
}

static void make_plan(const ss_shade_run *run, const ss_shade_result *out, plan *pl)
{
    const ss_shade_options *o = &run->o;
    const unsigned mask = (o->fields >> 2) & 0xfu;
    const int K = o->normals_level;
    pl->approaches = mask;
    pl->nl = (o->fields & SS_FIELD_NL) || mask;
    pl->ns = (o->fields & SS_FIELD_NS) || mask;
    /* the EV indicator (A2, and A3's w_n), A4's weights, and p when K_n = 0 */
    pl->on[CH_INDICATOR] = (((mask >> SS_APPROACH_A2) & 1) && out->weights_level[SS_APPROACH_A2] == K) ||
                           (((mask >> SS_APPROACH_A3) & 1) && out->weights_level[SS_APPROACH_A3] == K);
    pl->on[CH_A4] = ((mask >> SS_APPROACH_A4) & 1) && out->weights_level[SS_APPROACH_A4] == K;
    pl->on[CH_P] = mask && o->p_vertex && K == 0;
    pl->width = 3;
    for (int c = 0; c < CH_COUNT; c++)
        if (pl->on[c]) pl->slot[c] = (int)pl->width++;
    /* The support needs every approach's weights in the bundle (A1 is
     * refined linearly, apart), linear averaging and a refined level L. */
    pl->sparse = mask && !(o->fields & SS_FIELD_NS) && o->average == SS_AVERAGE_LINEAR && K < run->L && !run->sharp;
    for (int a = 0; a < SS_NUM_APPROACHES; a++)
        if (((mask >> a) & 1) &&
            (a == SS_APPROACH_A1 || (a == SS_APPROACH_A4 ? !pl->on[CH_A4] : out->weights_level[a] != K)))
            pl->sparse = 0;
}

/* The bundle at level K_n: area normals, then each channel's initial
 * values (weights.c, or the control p). */
static ss_result init_bundle(ss_shade_run *run, const plan *pl, const double *points, double *bundle, ss_error *err)
{
    const ss_topology *t = &run->r.level[run->o.normals_level];
    const size_t W = pl->width;
    double *an = alloc_doubles(3 * (size_t)t->num_vertices);
    if (!an || ss_shade_area_normals_mt(t, points, an, run->o.threads) == UINT32_MAX) {
        free(an);
        return no_memory(err, "area normals");
    }
    if (run->o.normals_level == 0 && ss_shade_input_normals(run->mesh, &run->o, an)) {
        free(an);
        return no_memory(err, "input normals");
    }
    for (uint32_t v = 0; v < t->num_vertices; v++)
        for (int d = 0; d < 3; d++) bundle[W * v + d] = an[3 * (size_t)v + d];
    for (int c = 0; c < CH_COUNT; c++) {
        if (!pl->on[c]) continue;
        if (c == CH_P) memcpy(an, run->o.p_vertex, (size_t)t->num_vertices * sizeof *an);
        else ss_shade_init_weights(t, c == CH_A4 ? SS_APPROACH_A4 : SS_APPROACH_A2, an);
        for (uint32_t v = 0; v < t->num_vertices; v++) bundle[W * v + pl->slot[c]] = an[v];
    }
    free(an);
    return SS_OK;
}

/* Subdivision: positions from level 0 to L into *points (level L's), the
 * bundle from K_n to L into *bundle (NULL without n_S), both through one
 * pass of each step's stencils.  Sparse, the last step carries the bundle
 * apart, only at the rows the support needs (*need, support.c; NULL when
 * that is most of level L). */
static ss_result subdivide(ss_shade_run *run, const plan *pl, double *spare, double **points, double **bundle,
                           uint8_t **need, int *step, int steps, ss_error *err)
{
    const int K = run->o.normals_level, L = run->L, threads = run->o.threads;
    const size_t W = pl->width;
    /* two buffers of each, started so that level L ends in pa and nbig */
    double *pa = alloc_doubles(3 * (size_t)run->nv), *nbig = NULL, *nsmall = NULL;
    if (pl->ns) {
        nbig = alloc_doubles(W * run->nv);
        nsmall = alloc_doubles(K < L ? W * run->r.level[L - 1].num_vertices : 1);
    }
    *points = pa, *bundle = nbig;
    if (!pa || (pl->ns && (!nbig || !nsmall))) {
        free(nsmall);
        return no_memory(err, "the refined levels");
    }
    double *pcur = L % 2 ? spare : pa, *pnext = L % 2 ? pa : spare;
    double *ncur = (L - K) % 2 ? nsmall : nbig, *nnext = (L - K) % 2 ? nbig : nsmall;
    memcpy(pcur, run->mesh->positions, 3 * (size_t)run->mesh->num_vertices * sizeof *pcur);
    ss_result res = SS_OK;
    for (int l = 0;; l++) {
        if (pl->ns && l == K && (res = init_bundle(run, pl, pcur, ncur, err)) != SS_OK) break;
        if (l == L) break;
        const ss_stencils *s = ss_refiner_stencils(&run->r, l);
        const int with_bundle = pl->ns && l >= K;
        if (with_bundle && pl->sparse && l == L - 1) {
            int slots[CH_COUNT], n = 0;
            for (int c = 0; c < CH_COUNT; c++)
                if (pl->on[c] && c != CH_P) slots[n++] = pl->slot[c];
            if (ss_shade_support_need(&run->r.level[l], run->o.scheme, ncur, W, slots, n, run->nv, need,
                                      threads) != SS_OK) {
                res = no_memory(err, "the weights' support");
                break;
            }
        }
        if (with_bundle && !*need) { /* both in one pass: each row made once */
            const ss_stencils_data both[2] = { { pcur, 3, pnext, 3, 3 }, { ncur, W, nnext, W, W } };
            ss_stencils_apply_each(s, both, 2, threads);
            ss_shade_finish_bundle(s, ncur, nnext, W, run->o.average, NULL, threads);
        } else {
            ss_stencils_apply(s, pcur, 3, pnext, 3, 3, threads);
            if (with_bundle) ss_shade_carry_bundle(s, ncur, nnext, W, run->o.average, *need, threads);
        }
        if (with_bundle) {
            double *t = ncur;
            ncur = nnext, nnext = t;
        }
        double *t = pcur;
        pcur = pnext, pnext = t;
        progress(run, "refine", ++*step, steps);
    }
    free(nsmall);
    return res;
}

/* Limit positions and normals: out->positions, n_L, n_S and the channels'
 * limits (pl->limit) from level L's points and bundle, which are freed as
 * soon as they are read.  With the support the bundle's limit is taken
 * only where b can be non-zero. */
static ss_result limit(ss_shade_run *run, ss_shade_result *out, plan *pl, double *points, double *bundle,
                       const uint8_t *need, ss_error *err)
{
    const size_t W = pl->width, n3 = 3 * (size_t)run->nv;
    const int linear = run->o.average == SS_AVERAGE_LINEAR;
    double *lim = pl->ns ? alloc_doubles(W * run->nv) : NULL;
    if (pl->nl) out->limit_normals = alloc_doubles(n3);
    if ((pl->ns && !lim) || (pl->nl && !out->limit_normals)) {
        free(points);
        free(bundle);
        free(lim);
        return no_memory(err, "the limit");
    }
    uint32_t degenerate = 0, first_zero = UINT32_MAX;
    ss_limit_desc d = { .points = points, .position = out->positions, .normal = out->limit_normals,
                        .num_degenerate = &degenerate, .threads = run->o.threads };
    if (pl->ns && linear) /* the bundle in the same pass, through the position mask */
        d.data = bundle, d.width = W, d.data_out = lim, d.where = need, d.where_mask = SS_SHADE_NEED_LIMIT;
    ss_result res = ss_limit_eval(&run->r, &d, err);
    if (res == SS_OK && pl->ns && !linear) { /* the spherical mean needs the rows: the tables */
        if (ss_shade_need_scratch(run) != SS_OK) res = no_memory(err, "the limit stencils");
        else ss_shade_carry_bundle(run->ls.position, bundle, lim, W, run->o.average, NULL, run->o.threads);
    }
    free(points);
    free(bundle);
    if (res == SS_OK && pl->ns) {
        /* n_S as a result gets its own array; else the blends read it in lim */
        double *scalars[SS_SHADE_MAX_BUNDLE - 3];
        int ok = !(run->o.fields & SS_FIELD_NS) || (out->subdiv_normals = alloc_doubles(n3)) != NULL;
        for (int c = 0; c < CH_COUNT; c++)
            if (pl->on[c] && !(scalars[pl->slot[c] - 3] = pl->limit[c] = alloc_doubles(run->nv))) ok = 0;
        if (ok) {
            ss_shade_split_bundle(lim, W, run->nv, out->subdiv_normals, scalars, need, linear, run->o.threads);
            pl->ns_rows = out->subdiv_normals ? out->subdiv_normals : lim;
            pl->ns_stride = out->subdiv_normals ? 3 : W;
            if (!out->subdiv_normals) pl->lim = lim, lim = NULL;
            uint32_t first, zero = ss_shade_count_zero_normals(pl->ns_rows, pl->ns_stride, run->nv, need, &first,
                                                               run->o.threads);
            if (zero)
                ss_warn(run->warnings, "%u subdivided normals are zero (first at vertex %u of level %d)", zero,
                        first, run->L);
            degenerate += zero;
            if (zero) first_zero = first;
        } else {
            res = no_memory(err, "the limit");
        }
    }
    free(lim);
    if (res != SS_OK) return res;
    if (pl->nl && degenerate) {
        /* say where: the first vertex whose n_L or n_S is zero */
        for (uint32_t v = 0; v < run->nv && v < first_zero; v++) {
            const double *n = out->limit_normals + 3 * (size_t)v;
            if (n[0] == 0 && n[1] == 0 && n[2] == 0) first_zero = v;
        }
        const double *q = first_zero < run->nv ? out->positions + 3 * (size_t)first_zero : NULL;
        ss_warn(run->warnings, "%u %s of level %d %s a zero limit or subdivided normal; the first is vertex %u at "
                "(%g, %g, %g)", degenerate, degenerate == 1 ? "vertex" : "vertices", run->L,
                degenerate == 1 ? "has" : "have", first_zero, q ? q[0] : 0, q ? q[1] : 0, q ? q[2] : 0);
    }
    out->num_degenerate = degenerate;
    return SS_OK;
}

/* Per-vertex p at level L: the control values through the refinement
 * stencils and the limit mask (carried: already done in the bundle),
 * clamped to their own range (see shade.h, "Choices"). */
static double *refine_p(ss_shade_run *run, const double *carried)
{
    double *pv = alloc_doubles(run->nv);
    if (!pv) return NULL;
    double lo, hi;
    p_range(run, &lo, &hi);
    if (carried) {
        memcpy(pv, carried, (size_t)run->nv * sizeof *pv);
    } else if (ss_shade_need_scratch(run) == SS_OK) {
        ss_shade_scalar_to_limit(run, 0, run->o.p_vertex, pv);
    } else {
        free(pv);
        return NULL;
    }
    for (uint32_t v = 0; v < run->nv; v++) pv[v] = pv[v] < lo ? lo : pv[v] > hi ? hi : pv[v];
    return pv;
}

/* Blending, for the approaches asked for.  The raw blend function is built
 * in out->weight[a] and turned into b^p in place; a bundled channel's
 * buffer is handed over instead of copied when nothing else needs it. */
static ss_result blends(ss_shade_run *run, ss_shade_result *out, plan *pl, int *step, int steps, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    const unsigned mask = pl->approaches;
    double *pv = NULL;
    if (o->p_vertex && !(pv = refine_p(run, pl->on[CH_P] ? pl->limit[CH_P] : NULL)))
        return no_memory(err, "per-vertex p");
    const int K = o->normals_level;
    const int a3_uses_indicator = ((mask >> SS_APPROACH_A3) & 1) && pl->on[CH_INDICATOR] &&
                                  out->weights_level[SS_APPROACH_A3] == K;
    ss_result res = SS_OK;
    for (int a = 0; a < SS_NUM_APPROACHES && res == SS_OK; a++) {
        if (!((mask >> a) & 1)) continue;
        int ch = -1;
        if ((a == SS_APPROACH_A2 || a == SS_APPROACH_A3) && pl->on[CH_INDICATOR] && out->weights_level[a] == K)
            ch = CH_INDICATOR;
        if (a == SS_APPROACH_A4 && pl->on[CH_A4]) ch = CH_A4;
        if (ch >= 0 && a != SS_APPROACH_A3 && !(ch == CH_INDICATOR && a3_uses_indicator)) {
            out->weight[a] = pl->limit[ch];
            pl->limit[ch] = NULL;
        } else {
            if (!(out->weight[a] = alloc_doubles(run->nv))) {
                res = no_memory(err, "weights");
                break;
            }
            res = ss_shade_weights(run, (ss_approach)a, out->weights_level[a], ch >= 0 ? pl->limit[ch] : NULL,
                                   out->weight[a], err);
            if (res != SS_OK) break;
        }
        if (!(out->blended[a] = alloc_doubles(3 * (size_t)run->nv))) {
            res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the %s blend",
                               ss_approach_name((ss_approach)a));
            break;
        }
        uint32_t first = SS_NONE;
        uint32_t c = ss_shade_blend(run->nv, out->weight[a], pv, o->p, out->limit_normals, pl->ns_rows, pl->ns_stride,
                                    out->weight[a], out->blended[a], &first, o->threads);
        if (c)
            ss_warn(run->warnings,
                    "%s: at %u vertices n_L and n_S nearly cancel; n_B falls back to n_S there "
                    "(first: vertex %u of level %d)",
                    ss_approach_name((ss_approach)a), c, first, run->L);
        out->num_cancelled += c;
        progress(run, "blend", ++*step, steps);
    }
    pl->pv = pv; /* the sectors' blends read it too */
    return res;
}

static ss_result run_pipeline(ss_shade_run *run, ss_shade_result *out, plan *pl, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    const int K = o->normals_level;
    /* Initialisation.  Level L needs its rings only for area normals taken
     * there (K_n = L): the limit reads level L - 1, the weights faces and
     * flags; so level L keeps its faces only, and the step into it
     * generates its rows instead of storing them (refine.h). */
    const int tagged = run->mesh->edge_sharpness || run->mesh->vertex_sharpness; /* sectors need L's rings */
    ss_refine_options ro = { o->scheme, o->boundary, run->L, o->threads, K < run->L && !tagged, 0 };
    ss_result res = ss_refiner_build(&run->r, run->mesh, &ro, err);
    if (res != SS_OK) return res;
    run->sharp = ss_level_is_sharp(&run->r.level[0]);
    const ss_topology *top = &run->r.level[run->L];
    /* a level L that cannot carry limit masks fails here, before any work */
    if (o->scheme == SS_SCHEME_CATMARK ? !top->all_quads : !top->all_triangles)
        return ss_error_set(err, SS_ERR_SCHEME,
                            o->scheme == SS_SCHEME_CATMARK
                                ? "shade: Catmull-Clark limit masks need an all-quad level: use 1 or more levels"
                                : "shade: Loop limit masks need an all-triangle level");
    run->nv = out->num_vertices = out->num_sectors = top->num_vertices;
    int nblend = 0;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        if (!((o->fields >> (2 + a)) & 1)) continue;
        nblend++;
        if ((res = ss_shade_weights_level(run, (ss_approach)a, &out->weights_level[a], err)) != SS_OK) return res;
    }
    make_plan(run, out, pl);
    int step = 0, steps = run->L + 1 + nblend;

    /* Subdivision: level L's points end in points (the limit's input) and
     * out->positions is the other buffer until the limit overwrites it. */
    double *points = NULL, *bundle = NULL;
    uint8_t *need = NULL;
    if (!(out->positions = alloc_doubles(3 * (size_t)run->nv))) return no_memory(err, "positions");
    res = subdivide(run, pl, out->positions, &points, &bundle, &need, &step, steps, err);

    /* Limit positions and normals. */
    if (res == SS_OK) {
        res = limit(run, out, pl, points, bundle, need, err); /* frees points and bundle */
    } else {
        free(points);
        free(bundle);
    }
    free(need);
    if (res != SS_OK) return res;
    progress(run, "limit", ++step, steps);

    /* Blending. */
    if (pl->approaches && (res = blends(run, out, pl, &step, steps, err)) != SS_OK) return res;

    /* Sectors: per-sector fields where sharp edges separate faces. */
    if (run->sharp && (res = ss_shade_sectors(run, out, pl->ns_rows, pl->ns_stride, pl->pv, err)) != SS_OK)
        return res;

    /* n_L and n_S were needed by the blends only: not results */
    if (!(o->fields & SS_FIELD_NL)) {
        free(out->limit_normals);
        out->limit_normals = NULL;
    }
    if (!(o->fields & SS_FIELD_NS)) {
        free(out->subdiv_normals);
        out->subdiv_normals = NULL;
    }
    ss_shade_mark_level(run, 0);
    for (uint32_t v = 0; v < run->r.level[0].num_vertices; v++)
        out->num_extraordinary += (run->r.level[0].vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
    if ((res = ss_shade_uvs(&run->r, run->mesh, o->uv_linear, out, err)) != SS_OK) return res;
    /* the level-L faces are taken over from the refiner, freed right after */
    ss_topology *last = &run->r.level[run->L];
    out->num_faces = last->num_faces;
    out->face_start = last->face_start;
    out->face_verts = last->face_verts;
    last->face_start = NULL;
    last->face_verts = NULL;
    if ((res = ss_refiner_face_parents(&run->r, run->L, &out->face_parent, err)) != SS_OK) return res;
    return SS_OK;
}

ss_result ss_shade(const ss_mesh *mesh, const ss_shade_options *opts, ss_shade_result *out,
                   ss_warnings *warnings, ss_error *err)
{
    if (!out) return ss_error_set(err, SS_ERR_ARG, "shade: no result struct");
    memset(out, 0, sizeof *out);
    ss_shade_run run;
    memset(&run, 0, sizeof run);
    ss_result res = ss_shade_resolve_options(mesh, opts, &run.o, err);
    if (res != SS_OK) return res;
    run.mesh = mesh;
    run.L = run.o.levels;
    run.warnings = warnings;
    out->scheme = run.o.scheme;
    out->boundary = run.o.boundary;
    out->levels = run.L;
    out->normals_level = run.o.normals_level;
    out->p = run.o.p;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) out->weights_level[a] = -1;
    plan pl;
    memset(&pl, 0, sizeof pl);
    res = run_pipeline(&run, out, &pl, err);
    for (int c = 0; c < CH_COUNT; c++) free(pl.limit[c]);
    free(pl.lim);
    free(pl.pv);
    free(run.scratch[0]);
    free(run.scratch[1]);
    ss_limit_stencils_free(&run.ls);
    ss_refiner_free(&run.r);
    if (res != SS_OK) ss_shade_result_free(out);
    return res;
}
