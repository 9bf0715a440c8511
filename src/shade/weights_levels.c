/* Blend functions b of approaches A1-A4 at level L: initialised at level K_w
 * (weights.c), carried to L and to the limit with the core's stencils.
 * A3's 1/w_n and its choice of level live here. */
#include "shade_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ss_shade_mark_level(ss_shade_run *run, int k)
{
    if (run->marked & (1u << k)) return;
    ss_topology_mark_extraordinary(&run->r.level[k], run->o.scheme);
    run->marked |= 1u << k;
}

ss_result ss_shade_need_scratch(ss_shade_run *run)
{
    if (!run->ls.position) {
        ss_error e;
        ss_result r = ss_limit_stencils_build_refined(&run->ls, &run->r, run->o.threads, &e);
        if (r != SS_OK) return r;
    }
    for (int i = 0; i < 2; i++)
        if (!run->scratch[i] && !(run->scratch[i] = ss_alloc_array((size_t)run->nv + 1, sizeof(double))))
            return SS_ERR_NOMEM;
    return SS_OK;
}

void ss_shade_scalar_to_limit(ss_shade_run *run, int k, const double *init, double *out)
{
    double *a = run->scratch[0], *b = run->scratch[1];
    memcpy(a, init, (size_t)run->r.level[k].num_vertices * sizeof *a);
    for (int l = k; l < run->L; l++) {
        ss_stencils_apply(ss_refiner_stencils(&run->r, l), a, 1, b, 1, 1, run->o.threads);
        double *t = a;
        a = b, b = t;
    }
    ss_stencils_apply(run->ls.position, a, 1, out, 1, 1, run->o.threads);
}

/* A1: linear interpolation from level k to L, no limit mask. */
static void a1_to_level(ss_shade_run *run, int k, const double *init, double *out)
{
    double *a = run->scratch[0], *b = run->scratch[1];
    memcpy(a, init, (size_t)run->r.level[k].num_vertices * sizeof *a);
    for (int l = k; l < run->L; l++) {
        ss_shade_refine_linear(&run->r.level[l], run->o.scheme, a, b,
                               run->r.level[l + 1].num_vertices);
        double *t = a;
        a = b, b = t;
    }
    memcpy(out, a, (size_t)run->nv * sizeof *out);
}

/* Whether level k of refiner r (the run's, or one refined past L) leaves
 * two extraordinary vertices in a face (1, with f, v0, v1), 0 if not, -1
 * out of memory.  With sharpness the vertices are those the sectors weight
 * (ss_shade_blend_ev), their rules read at level L, or at k past L (the
 * level L a run with --levels k would have). */
static int shared_face(ss_shade_run *run, ss_refiner *r, int k, uint32_t *f, uint32_t *v0, uint32_t *v1)
{
    const ss_topology *t = &r->level[k];
    ss_topology_mark_extraordinary(&r->level[k], run->o.scheme);
    if (!run->sharp) return ss_shade_find_shared_face(t, NULL, f, v0, v1);
    uint8_t *ev = malloc((size_t)t->num_vertices + 1);
    const ss_topology *rules = k <= run->L && r == &run->r ? &run->r.level[run->L] : t;
    if (!ev || ss_shade_blend_ev(t, rules, run->o.scheme, run->o.boundary, (int)run->o.sharp_weights, ev)) {
        free(ev);
        return -1;
    }
    int shared = ss_shade_find_shared_face(t, ev, f, v0, v1);
    free(ev);
    return shared;
}

/* Lowest level in [from, to] of refiner r whose faces each hold at most one
 * EV, or -1 (-2 out of memory). */
static int lowest_separated(ss_shade_run *run, ss_refiner *r, int from, int to)
{
    for (int k = from; k <= to; k++) {
        uint32_t f, v0, v1;
        int shared = shared_face(run, r, k, &f, &v0, &v1);
        if (shared < 0) return -2;
        if (!shared) return k;
    }
    return -1;
}

/* The lowest level that separates the EVs, refining past L when needed
 * (Catmull-Clark separates from level 2 on, Loop from level 1: every child
 * face has one parent vertex as a corner and the other new points are
 * regular).  Returns -1 only on failure (err set). */
static int a3_lowest_level(ss_shade_run *run, ss_error *err)
{
    int k = lowest_separated(run, &run->r, 0, run->L);
    if (k == -2) {
        ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for A3's separation check");
        return -1;
    }
    if (k >= 0 || run->L >= SS_MAX_LEVEL) return k;
    ss_refiner extra = { 0 };
    ss_refine_options ro = { run->o.scheme, run->o.boundary, run->L + 2, run->o.threads, 0, 0 };
    if (ro.levels > SS_MAX_LEVEL) ro.levels = SS_MAX_LEVEL;
    ss_result res = ss_refiner_build(&extra, run->mesh, &ro, err);
    if (res == SS_OK) k = lowest_separated(run, &extra, run->L + 1, ro.levels);
    ss_refiner_free(&extra);
    if (k == -2) {
        ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for A3's separation check");
        return -1;
    }
    return k;
}

static ss_result a3_level(ss_shade_run *run, int *level, ss_error *err)
{
    int want = run->o.weights_level;
    if (want != SS_SHADE_LEVEL_AUTO) {
        uint32_t f, v0, v1;
        ss_shade_mark_level(run, want);
        int shared = shared_face(run, &run->r, want, &f, &v0, &v1);
        if (shared < 0) return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for A3's separation check");
        if (!shared) {
            *level = want;
            return SS_OK;
        }
        ss_error tmp = { SS_OK, "" };
        int low = a3_lowest_level(run, &tmp);
        if (low < 0 && tmp.code == SS_ERR_NOMEM) return ss_error_set(err, SS_ERR_NOMEM, "%s", tmp.message);
        if (run->o.a3_level_fallback && low > want && low <= run->L) {
            ss_shade_mark_level(run, low);
            if (run->o.a3_level_fallback > 1)
                ss_warn(run->warnings, "A3: weights level %d leaves extraordinary vertices %u and %u "
                        "in face %u; A3 uses level %d, the lowest that separates them", want, v0, v1,
                        f, low);
            *level = low;
            return SS_OK;
        }
        char line[64] = "";
        if (want == 0 && run->mesh->face_line && run->mesh->face_line[f])
            snprintf(line, sizeof line, " (%s:%u)",
                     run->mesh->source_name ? run->mesh->source_name : "line",
                     run->mesh->face_line[f]);
        char fix[160];
        if (low < 0) snprintf(fix, sizeof fix, "no level up to %d separates them", run->L + 2);
        else if (low > run->L)
            snprintf(fix, sizeof fix,
                     "the lowest weights level that works is %d, which needs --levels %d or more",
                     low, low);
        else
            snprintf(fix, sizeof fix,
                     "the lowest weights level that works is %d (--weights-level %d or auto)", low,
                     low);
        return ss_error_set(err, SS_ERR_ARG,
                            "shade: A3 needs separated extraordinary vertices, but face %u%s of "
                            "level %d holds extraordinary vertices %u and %u; %s",
                            f, line, want, v0, v1, fix);
    }
    int low = a3_lowest_level(run, err);
    if (low < 0 && err && err->code != SS_OK) return err->code;
    if (low < 0 || low > run->L)
        return ss_error_set(err, SS_ERR_ARG,
                            "shade: A3 with weights level auto: the extraordinary vertices are "
                            "first separated at level %d, above levels %d (raise --levels)",
                            low < 0 ? run->L + 2 : low, run->L);
    ss_shade_mark_level(run, low);
    ss_warn(run->warnings,
            "A3: weights level auto uses level %d, the lowest at which no face holds two "
            "extraordinary vertices", low);
    *level = low;
    return SS_OK;
}

ss_result ss_shade_weights_level(ss_shade_run *run, ss_approach a, int *level, ss_error *err)
{
    int k = run->o.weights_level == SS_SHADE_LEVEL_AUTO ? 0 : run->o.weights_level;
    if (a == SS_APPROACH_A3) {
        ss_result res = a3_level(run, &k, err);
        if (res != SS_OK) return res;
    }
    ss_shade_mark_level(run, k);
    *level = k;
    return SS_OK;
}

ss_result ss_shade_weights(ss_shade_run *run, ss_approach a, int k, const double *carried,
                           double *out, ss_error *err)
{
    const ss_topology *t = &run->r.level[k];
    if (carried && a != SS_APPROACH_A3) {
        memcpy(out, carried, (size_t)run->nv * sizeof *out);
        return SS_OK;
    }
    if (ss_shade_need_scratch(run) != SS_OK)
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for weights");
    double *init = ss_alloc_array((size_t)t->num_vertices + 1, sizeof *init);
    if (!init) return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for weights");
    if (a == SS_APPROACH_A1) {
        ss_shade_init_weights(t, a, init);
        a1_to_level(run, k, init, out);
    } else if (a == SS_APPROACH_A3) {
        /* w_n of each EV: the value at the EV of the limit of the EVs'
         * indicator (A2's initial weights).  The indicators of separated
         * EVs do not reach each other's limit masks, so the sum is fine. */
        ss_shade_init_weights(t, SS_APPROACH_A2, init);
        if (carried) memcpy(out, carried, (size_t)run->nv * sizeof *out);
        else ss_shade_scalar_to_limit(run, k, init, out);
        for (uint32_t v = 0; v < t->num_vertices; v++) {
            if (init[v] == 0.0) continue;
            double wn = out[v];
            if (!(wn > 1e-12) || !isfinite(wn)) {
                free(init);
                return ss_error_set(err, SS_ERR_ARG,
                                    "shade: A3: extraordinary vertex %u of level %d has limit "
                                    "self-weight %g; 1/w_n is undefined", v, k, wn);
            }
            init[v] = 1.0 / wn;
        }
        ss_shade_scalar_to_limit(run, k, init, out);
    } else {
        ss_shade_init_weights(t, a, init);
        ss_shade_scalar_to_limit(run, k, init, out);
    }
    free(init);
    return SS_OK;
}
