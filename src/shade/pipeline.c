/* ss_shade: the whole shading pipeline of the paper's section 4.
 *   1. refine positions 0..L; at K_n take area-weighted normals and carry
 *      them along (ss_normals_apply) to L;
 *   2. limit positions and n_L from the level-L limit stencils; n_S = the
 *      level-L normals under the position limit mask;
 *   3. per approach asked for: the blend function b (weights_levels.c),
 *      then b^p and n_B (blend.c). */
#include "shade_internal.h"

#include <stdlib.h>
#include <string.h>

static void progress(const ss_shade_run *run, const char *stage, int done, int total)
{
    if (run->o.progress) run->o.progress(run->o.progress_user, stage, (double)done / total);
}

static double *alloc_doubles(size_t n)
{
    return malloc((n ? n : 1) * sizeof(double));
}

/* Per-vertex p at level L: the control values through the refinement
 * stencils and the limit mask, clamped to their own range (see shade.h,
 * "Choices"). */
static double *refine_p(ss_shade_run *run)
{
    double *pv = alloc_doubles(run->nv);
    if (!pv) return NULL;
    const double *p0 = run->o.p_vertex;
    double lo = p0[0], hi = p0[0];
    for (uint32_t v = 1; v < run->mesh->num_vertices; v++) {
        if (p0[v] < lo) lo = p0[v];
        if (p0[v] > hi) hi = p0[v];
    }
    ss_shade_scalar_to_limit(run, 0, p0, pv);
    for (uint32_t v = 0; v < run->nv; v++) pv[v] = pv[v] < lo ? lo : pv[v] > hi ? hi : pv[v];
    return pv;
}

/* Step 1 and 2: positions, n_L, n_S into out. */
static ss_result geometry_and_normals(ss_shade_run *run, ss_shade_result *out, int need_nl,
                                      int need_ns, int *step, int steps, ss_error *err)
{
    size_t n3 = 3 * (size_t)run->nv;
    const int threads = run->o.threads, K = run->o.normals_level;
    double *pa = alloc_doubles(n3), *pb = alloc_doubles(n3);
    double *na = need_ns ? alloc_doubles(n3) : NULL, *nb = need_ns ? alloc_doubles(n3) : NULL;
    out->positions = alloc_doubles(n3);
    if (need_nl) out->limit_normals = alloc_doubles(n3);
    if (need_ns) out->subdiv_normals = alloc_doubles(n3);
    ss_result res = SS_OK;
    if (!pa || !pb || !out->positions || (need_ns && (!na || !nb || !out->subdiv_normals)) ||
        (need_nl && !out->limit_normals)) {
        res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %u vertices", run->nv);
        goto done;
    }
    memcpy(pa, run->mesh->positions, 3 * (size_t)run->mesh->num_vertices * sizeof *pa);
    for (int l = 0;; l++) {
        if (need_ns && l == K &&
            ss_shade_area_normals_mt(&run->r.level[l], pa, na, threads) == UINT32_MAX) {
            res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for area normals");
            goto done;
        }
        if (l == run->L) break;
        ss_stencils_apply(&run->r.stencils[l], pa, 3, pb, 3, 3, threads);
        double *t = pa;
        pa = pb, pb = t;
        if (need_ns && l >= K) {
            ss_normals_apply(&run->r.stencils[l], na, nb, run->o.average, threads);
            t = na, na = nb, nb = t;
        }
        progress(run, "refine", ++*step, steps);
    }
    uint32_t degenerate = 0;
    ss_limit_evaluate(&run->ls, pa, out->positions, NULL, NULL, need_nl ? out->limit_normals : NULL,
                      &degenerate, threads);
    if (need_ns) {
        ss_normals_apply(&run->ls.position, na, out->subdiv_normals, run->o.average, threads);
        uint32_t zero = 0, first = SS_NONE;
        for (uint32_t v = 0; v < run->nv; v++) {
            const double *n = out->subdiv_normals + 3 * (size_t)v;
            if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) {
                if (!zero++) first = v;
            }
        }
        if (zero)
            ss_warn(run->warnings,
                    "%u subdivided normals are zero (first at vertex %u of level %d)", zero, first,
                    run->L);
        degenerate += zero;
    }
    if (need_nl && degenerate)
        ss_warn(run->warnings, "%u vertices of level %d have a zero limit or subdivided normal",
                degenerate, run->L);
    out->num_degenerate = degenerate;
    progress(run, "limit", ++*step, steps);
done:
    free(pa), free(pb), free(na), free(nb);
    return res;
}

static ss_result copy_faces(const ss_topology *t, ss_shade_result *out, ss_error *err)
{
    size_t nc = t->face_start[t->num_faces];
    out->num_faces = t->num_faces;
    out->face_start = malloc(((size_t)t->num_faces + 1) * sizeof *out->face_start);
    out->face_verts = malloc((nc ? nc : 1) * sizeof *out->face_verts);
    if (!out->face_start || !out->face_verts)
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %u faces", t->num_faces);
    memcpy(out->face_start, t->face_start, ((size_t)t->num_faces + 1) * sizeof *out->face_start);
    memcpy(out->face_verts, t->face_verts, nc * sizeof *out->face_verts);
    return SS_OK;
}

static ss_result run_pipeline(ss_shade_run *run, ss_shade_result *out, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    ss_refine_options ro = { o->scheme, o->boundary, run->L, o->threads };
    ss_result res = ss_refiner_build(&run->r, run->mesh, &ro, err);
    if (res != SS_OK) return res;
    const ss_topology *top = &run->r.level[run->L];
    res = ss_limit_stencils_build(&run->ls, top, o->scheme, o->boundary, err);
    if (res != SS_OK) return res;
    run->nv = top->num_vertices;
    run->scratch[0] = alloc_doubles(run->nv);
    run->scratch[1] = alloc_doubles(run->nv);
    if (!run->scratch[0] || !run->scratch[1])
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %u vertices", run->nv);
    out->num_vertices = run->nv;

    unsigned blends = (o->fields >> 2) & 0xfu;
    int need_nl = (o->fields & SS_FIELD_NL) || blends, need_ns = (o->fields & SS_FIELD_NS) || blends;
    int nblend = 0;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) nblend += (blends >> a) & 1;
    int step = 0, steps = run->L + 1 + nblend;
    res = geometry_and_normals(run, out, need_nl, need_ns, &step, steps, err);
    if (res != SS_OK) return res;

    double *pv = NULL, *raw = NULL;
    if (blends && o->p_vertex && !(pv = refine_p(run)))
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for per-vertex p");
    if (blends && !(raw = alloc_doubles(run->nv))) {
        free(pv);
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for weights");
    }
    for (int a = 0; a < SS_NUM_APPROACHES && res == SS_OK; a++) {
        if (!((blends >> a) & 1)) continue;
        res = ss_shade_weights(run, (ss_approach)a, raw, &out->weights_level[a], err);
        if (res != SS_OK) break;
        out->weight[a] = alloc_doubles(run->nv);
        out->blended[a] = alloc_doubles(3 * (size_t)run->nv);
        if (!out->weight[a] || !out->blended[a]) {
            res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the %s blend",
                               ss_approach_name((ss_approach)a));
            break;
        }
        uint32_t first = SS_NONE;
        uint32_t c = ss_shade_blend(run->nv, raw, pv, o->p, out->limit_normals,
                                    out->subdiv_normals, out->weight[a], out->blended[a], &first,
                                    o->threads);
        if (c)
            ss_warn(run->warnings,
                    "%s: at %u vertices n_L and n_S nearly cancel; n_B falls back to n_S there "
                    "(first: vertex %u of level %d)",
                    ss_approach_name((ss_approach)a), c, first, run->L);
        out->num_cancelled += c;
        progress(run, "blend", ++step, steps);
    }
    free(pv);
    free(raw);
    if (res != SS_OK) return res;

    ss_shade_mark_level(run, 0);
    for (uint32_t v = 0; v < run->r.level[0].num_vertices; v++)
        out->num_extraordinary += (run->r.level[0].vert_flags[v] & SS_VFLAG_EXTRAORDINARY) != 0;
    return copy_faces(top, out, err);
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
    res = run_pipeline(&run, out, err);
    free(run.scratch[0]);
    free(run.scratch[1]);
    ss_limit_stencils_free(&run.ls);
    ss_refiner_free(&run.r);
    if (res != SS_OK) ss_shade_result_free(out);
    return res;
}
