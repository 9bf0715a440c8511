/* ss_shade: the whole shading pipeline of the paper's section 4.
 *   1. resolve each approach's K_w (A3's separation check first, so a bad
 *      request fails before the heavy work);
 *   2. refine positions 0..L; at K_n take area-weighted normals and carry
 *      them to L together with every blend weight and p that starts at the
 *      same level (one bundle, one pass per level);
 *   3. limit positions and n_L from the level-L limit stencils; n_S and the
 *      bundled scalars through the position limit mask;
 *   4. per approach: the blend function b (weights_levels.c; bundled ones
 *      are already there), then b^p and n_B (blend.c).
 * When n_S is not a result, steps 2 and 3 carry the bundle into level L and
 * through the limit mask only where b can be non-zero (support.c; unless
 * that is most of level L, when finding it would cost more); with one
 * of A2 or A4 asked for alone, steps 3 and 4 are one pass that blends in
 * place on n_L (limit_direct). */
#include "shade_internal.h"
#include "core/alloc.h"
#include "limit/limit_masks.h"
#include "refine/refiner_internal.h"
#include "core/parallel.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

static void progress(const ss_shade_run *run, const char *stage, int done, int total)
{
    if (run->o.progress) run->o.progress(run->o.progress_user, stage, (double)done / total);
}

/* Large arrays come from the core's huge-page friendly allocator: first
 * touch of fresh memory is a large share of this pipeline's time. */
static double *alloc_doubles(size_t n)
{
    return ss_alloc_array(n ? n : 1, sizeof(double));
}

/* Below one row in this many, level L's bundle and its limit ask for small
 * pages (ss_alloc_prefer_small_pages): first touch of whole huge pages
 * around scattered rows would cost more than the rows. */
#define SPARSE_PAGES 4

/* Scalar channels carried along with the normals from level K_n. */
enum { CH_INDICATOR, CH_A4, CH_P, CH_COUNT };

typedef struct bundle {
    int on[CH_COUNT];        /* channel present */
    int slot[CH_COUNT];      /* its component (3 + i) */
    double *limit[CH_COUNT]; /* nv doubles: the channel's limit at L */
    size_t width;            /* 3 + number of channels */
    int sparse;              /* carry the bundle into level L only where b can be
                                non-zero (support.c); n_S is then not a result */
    int direct;              /* sparse, one approach (A2 or A4) asked for alone: its
                                index (n_L goes straight into its n_B, which the
                                finish blends in place), else -1 */
} bundle;

/* Level-K_n initial values of channel c: w (t->num_vertices doubles). */
static void channel_init(const ss_shade_run *run, const ss_topology *t, int c, double *w)
{
    if (c == CH_P) memcpy(w, run->o.p_vertex, (size_t)t->num_vertices * sizeof *w);
    else ss_shade_init_weights(t, c == CH_A4 ? SS_APPROACH_A4 : SS_APPROACH_A2, w);
}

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

/* The warnings of step 3 (zero n_S) and step 4 (n_B fallbacks), shared by
 * the general and the direct path. */
static void warn_zero_ns(ss_shade_run *run, uint32_t count, uint32_t first)
{
    if (count)
        ss_warn(run->warnings, "%u subdivided normals are zero (first at vertex %u of level %d)", count, first,
                run->L);
}

static void warn_cancelled(ss_shade_run *run, int a, uint32_t count, uint32_t first)
{
    if (count)
        ss_warn(run->warnings,
                "%s: at %u vertices n_L and n_S nearly cancel; n_B falls back to n_S there "
                "(first: vertex %u of level %d)",
                ss_approach_name((ss_approach)a), count, first, run->L);
}

/* Steps 3 and 4 of a direct run (bundle.direct): the limit pass hands
 * each vertex's bundle limit to ss_shade_direct_sink, which blends n_B in
 * place on n_L (no stored limit of the bundle); the warnings of the
 * general path. */
static ss_result limit_direct(ss_shade_run *run, ss_shade_result *out, const bundle *bd, const double *points,
                              const double *ncur, size_t stride, const uint8_t *need, uint32_t *degenerate,
                              ss_error *err)
{
    const int a = bd->direct;
    ss_shade_direct d = { bd->width, bd->slot[a == SS_APPROACH_A4 ? CH_A4 : CH_INDICATOR],
                          bd->on[CH_P] ? bd->slot[CH_P] : -1, run->o.p, run->o.p, run->o.p,
                          out->blended[a], out->weight[a], 0, SS_NONE, 0, SS_NONE };
    if (bd->on[CH_P]) p_range(run, &d.p_lo, &d.p_hi);
    ss_result res = ss_limit_refined_data_sink(&run->r, points, out->positions, out->blended[a], degenerate, ncur,
                                               bd->width, need, SS_SHADE_NEED_LIMIT, stride, ss_shade_direct_sink,
                                               &d, run->o.threads, err);
    if (res != SS_OK) return res;
    warn_zero_ns(run, d.zero, d.first_zero);
    *degenerate += d.zero;
    warn_cancelled(run, a, d.cancelled, d.first_cancel);
    out->num_cancelled += d.cancelled;
    return SS_OK;
}

/* At two threads, level L's faces are written beside the support.  The
 * support's short passes share out poorly (loop_10k/3: 0.97 ms on one
 * thread, 0.85 on two), the step into level L waits for it, and nothing
 * but the result reads level L's faces (1.0 ms on one thread, 0.54 on
 * two): so one thread finds the support alone while the other writes the
 * faces (deferred by the refiner for this), and takes the rest of them once
 * done.  The default shade run at two threads, in one process, both ways
 * alternating: loop_10k/3 14.4 -> 14.1 ms, loop_100k/3 133.6 -> 130.5;
 * catmark_10k/3 (no support: a quarter of level 2 are seeds) and
 * catmark_100k/3 unchanged within the noise.  Only the distances go beside
 * the faces; the marking after them runs on both threads, so that a large
 * support (catmark_100k/3: distances 14-17 ms, marking 9-10 ms on one
 * thread, faces about 14) does not make its thread the long side: two
 * threads, same process, alternating, marking on both threads against
 * beside the faces: catmark_100k/3 334.6 against 350.2 ms and 343.9
 * against 353.0, loop_100k/3 140.7 against 142.3 and 134.2 against 136.0,
 * loop_10k/3 the same (14.30 against 14.41, 14.65 against 14.61).  Not with
 * more threads: there the distances alone could be the longer side, and
 * that is not measured. */
#define FACE_CHUNKS 15 /* with the support: 16 items, 8 blocks per thread */

/* Whether that will happen, from the options alone (before the refiner is
 * built): the support is found (bd->sparse) when every approach asked for
 * is A2 or A4 with its weights in the bundle (K_w = K_n < L), n_S is not a
 * result and the averaging is linear.  Then nothing reads level L's faces
 * before the support: not the weights (level K_w), not the area normals
 * (level K_n), not A3's search for a separating level. */
static int faces_beside_support(const ss_shade_options *o, int L)
{
    const unsigned mask = (o->fields >> 2) & 0xfu, a24 = (1u << SS_APPROACH_A2) | (1u << SS_APPROACH_A4);
    const int kw = o->weights_level == SS_SHADE_LEVEL_AUTO ? 0 : o->weights_level;
    return o->threads == 2 && mask && !(mask & ~a24) && !(o->fields & SS_FIELD_NS) &&
           o->average == SS_AVERAGE_LINEAR && o->normals_level < L && kw == o->normals_level;
}

typedef struct beside_ctx {
    ss_shade_run *run;
    const ss_topology *parent; /* level L - 1 */
    const double *bundle;
    size_t width;
    const int *slots;
    int nslots;
    ss_shade_support sup; /* item 0's result */
    ss_result res;
} beside_ctx;

/* Item 0: the support's distances on this thread (the marking comes after,
 * on every thread); items 1..FACE_CHUNKS: a share of level L's faces each. */
static void beside_range(void *vctx, uint32_t begin, uint32_t end)
{
    beside_ctx *x = vctx;
    const uint32_t F = x->parent->num_faces;
    for (uint32_t i = begin; i < end; i++) {
        if (i == 0) {
            x->res = ss_shade_support_find(&x->sup, x->parent, x->run->o.scheme, x->bundle, x->width, x->slots,
                                           x->nslots, x->run->nv, 1, SS_SUPPORT_AUTO);
            continue;
        }
        uint32_t c = i - 1, f0 = (uint32_t)((uint64_t)F * c / FACE_CHUNKS);
        uint32_t f1 = (uint32_t)((uint64_t)F * (c + 1) / FACE_CHUNKS);
        ss_refiner_write_last_faces(&x->run->r, f0, f1);
    }
}

/* Steps 2 and 3: positions, n_L, n_S into out and the bundle's limits. */
static ss_result geometry_and_normals(ss_shade_run *run, ss_shade_result *out, int need_nl,
                                      int need_ns, bundle *bd, int *step, int steps,
                                      ss_error *err)
{
    const size_t n3 = 3 * (size_t)run->nv, W = bd->width;
    const int threads = run->o.threads, K = run->o.normals_level, L = run->L;
    const int direct = bd->direct;
    out->positions = alloc_doubles(n3);
    /* n_L, and the level-K scratch for area normals and initial weights:
     * in direct mode n_B's and b^p's own arrays; else n_L's and n_S's
     * (free until the end) and each channel's limit array */
    double *nl_out = NULL, *kbuf = NULL;
    if (direct >= 0) {
        nl_out = out->blended[direct] = alloc_doubles(n3);
        out->weight[direct] = alloc_doubles(run->nv);
        kbuf = alloc_doubles(3 * (size_t)run->r.level[K].num_vertices);
    } else {
        if (need_nl) nl_out = out->limit_normals = alloc_doubles(n3);
        if (need_ns) kbuf = out->subdiv_normals = alloc_doubles(n3);
    }
    /* Positions alternate between pa and out->positions, started so that
     * level L ends in pa (the limit reads pa and writes out->positions).
     * The normal bundle alternates between nbig (level L) and nsmall (at
     * most level L-1), started so that level L lands in nbig.  pa and nbig
     * are one block, so that a dense level L can hold each vertex's
     * position and bundle in one row instead (interleaved, below); nbig
     * starts on a cache line, as its own block would (a 4-wide row
     * across two lines costs a second miss). */
    const size_t pa_len = (n3 + 7) & ~(size_t)7;
    double *pa = alloc_doubles(pa_len + (need_ns ? W * (size_t)run->nv : 0)), *nbig = NULL, *nsmall = NULL;
    uint8_t *need = NULL; /* sparse: ss_shade_support_need of level L (NULL: every vertex) */
    uint32_t rows = run->nv; /* sparse: its rows that need the bundle */
    size_t stride = SS_LIMIT_SEPARATE; /* level L's layout for the limit */
    if (need_ns) {
        nbig = pa ? pa + pa_len : NULL;
        nsmall = alloc_doubles(K < L ? W * run->r.level[L - 1].num_vertices : 1);
    }
    int ok = pa && out->positions && (!need_nl || nl_out) && (!need_ns || (nsmall && kbuf)) &&
             (direct < 0 || out->weight[direct]);
    for (int c = 0; c < CH_COUNT && direct < 0; c++)
        if (bd->on[c] && !(bd->limit[c] = alloc_doubles(run->nv))) ok = 0;
    ss_result res = SS_OK;
    if (!ok) {
        res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %u vertices", run->nv);
        goto done;
    }
    double *pcur = (L % 2) ? out->positions : pa, *pnext = (L % 2) ? pa : out->positions;
    memcpy(pcur, run->mesh->positions, 3 * (size_t)run->mesh->num_vertices * sizeof *pcur);
    double *ncur = (L - K) % 2 ? nsmall : nbig, *nnext = (L - K) % 2 ? nbig : nsmall;
    for (int l = 0;; l++) {
        if (need_ns && l == K) {
            /* Area normals and the channels' initial values, one after
             * the other in scratch, interleaved into ncur. */
            const ss_topology *t = &run->r.level[l];
            double *an = kbuf;
            if (ss_shade_area_normals_mt(t, pcur, an, threads) == UINT32_MAX) {
                res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for area normals");
                goto done;
            }
            for (uint32_t v = 0; v < t->num_vertices; v++)
                for (int d = 0; d < 3; d++) ncur[W * v + d] = an[3 * (size_t)v + d];
            for (int c = 0; c < CH_COUNT; c++) {
                if (!bd->on[c]) continue;
                double *w = direct >= 0 ? kbuf : bd->limit[c];
                channel_init(run, t, c, w);
                for (uint32_t v = 0; v < t->num_vertices; v++) ncur[W * v + bd->slot[c]] = w[v];
            }
        }
        if (l == L) break;
        if (need_ns && l >= K) { /* positions and the bundle in one pass over the rows */
            if (bd->sparse && l == L - 1) {
                int slots[CH_COUNT], ns = 0;
                for (int c = 0; c < CH_COUNT; c++)
                    if (bd->on[c] && c != CH_P) slots[ns++] = bd->slot[c];
                ss_result sr;
                if (run->faces_pending) {
                    beside_ctx x = { run, &run->r.level[l], ncur, W, slots, ns, { 0 }, SS_OK };
                    ss_parallel_for(1 + FACE_CHUNKS, threads, 1, beside_range, &x);
                    run->faces_pending = 0;
                    sr = x.res;
                    if (sr == SS_OK) ss_shade_support_mark(&x.sup, &need, &rows, threads);
                } else {
                    sr = ss_shade_support_need(&run->r.level[l], run->o.scheme, ncur, W, slots, ns, run->nv, &need,
                                               &rows, threads);
                }
                if (sr != SS_OK) {
                    res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the weights' support");
                    goto done;
                }
                /* a small support writes level L's bundle (and its limit)
                 * in scattered places: do not fault in the rest */
                if (rows < run->nv / SPARSE_PAGES) ss_alloc_prefer_small_pages(nnext, W * run->nv * sizeof *nnext);
            }
            /* A dense level L of 4-wide bundles: each vertex's position and
             * bundle in one 7-double row, so that the limit's gathers fetch
             * one cache line or two per mask entry instead of two or three
             * (the level-L rows of pa and nbig hold level L - 2, no longer
             * read).  The default shade run on catmark_10k/3, in one
             * process, alternating: 74.6 -> 71.0 ms at one thread, 43.0 ->
             * 40.6 at two.  Only level L: interleaving the coarser levels
             * too measured slower (76.5 -> 76.2 ms against 72.7 at one
             * thread, 43.8 -> 46.5 against 42.9 at two). */
            int interleaved = l == L - 1 && !need && W == 4 && run->o.average == SS_AVERAGE_LINEAR;
            if (interleaved) {
                assert(pnext == pa && nnext == nbig);
                nnext = pa + 3, stride = SS_LIMIT_INTERLEAVED4;
            }
            ss_shade_apply_bundle_and_positions(&run->r.stencils[l], ncur, nnext, W, run->o.average, pcur, pnext,
                                                interleaved, need, threads);
            double *t = ncur;
            ncur = nnext, nnext = t;
        } else {
            ss_stencils_apply(&run->r.stencils[l], pcur, 3, pnext, 3, 3, threads);
        }
        double *t = pcur;
        pcur = pnext, pnext = t;
        progress(run, "refine", ++*step, steps);
    }
    uint32_t degenerate = 0;
    double *scalars[SS_SHADE_MAX_BUNDLE - 3];
    for (int c = 0; c < CH_COUNT; c++)
        if (bd->on[c]) scalars[bd->slot[c] - 3] = bd->limit[c];
    if (run->o.average == SS_AVERAGE_LINEAR) {
        /* One pass, no tables: limit positions, n_L and the bundle's limit
         * (the position mask; bit-identical to the table path). */
        if (direct >= 0) { /* need may be NULL: the support is most of level L */
            res = limit_direct(run, out, bd, pcur, ncur, stride, need, &degenerate, err);
            if (res != SS_OK) goto done;
        } else {
            double *lim = need_ns ? alloc_doubles(W * run->nv) : NULL;
            if (lim && rows < run->nv / SPARSE_PAGES) ss_alloc_prefer_small_pages(lim, W * run->nv * sizeof *lim);
            if (need_ns && !lim) {
                res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for %u vertices", run->nv);
                goto done;
            }
            if (need || stride != SS_LIMIT_SEPARATE)
                res = ss_limit_refined_data_where(&run->r, pcur, out->positions, NULL, NULL, nl_out, &degenerate,
                                                  ncur, W, lim, need, SS_SHADE_NEED_LIMIT, stride, threads, err);
            else
                res = ss_limit_evaluate_refined_data(&run->r, pcur, out->positions, NULL, NULL, nl_out, &degenerate,
                                                     need_ns ? ncur : NULL, W, lim, threads, err);
            if (res == SS_OK && need_ns)
                ss_shade_split_bundle(lim, W, run->nv, out->subdiv_normals, scalars, need, threads);
            free(lim);
            if (res != SS_OK) goto done;
        }
    } else {
        /* spherical averaging of the bundle needs the rows: the tables */
        if (ss_shade_need_scratch(run) != SS_OK) {
            res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the limit stencils");
            goto done;
        }
        ss_limit_evaluate(&run->ls, pcur, out->positions, NULL, NULL, nl_out, &degenerate, threads);
        if (need_ns)
            ss_shade_apply_bundle_split(&run->ls.position, ncur, W, out->subdiv_normals, scalars,
                                        run->o.average, threads);
    }
    if (need_ns && direct < 0) {
        uint32_t first, zero = ss_shade_count_zero_normals(out->subdiv_normals, run->nv, need, &first, threads);
        warn_zero_ns(run, zero, first);
        degenerate += zero;
    }
    if (need_nl && degenerate)
        ss_warn(run->warnings, "%u vertices of level %d have a zero limit or subdivided normal",
                degenerate, L);
    out->num_degenerate = degenerate;
    progress(run, "limit", ++*step, steps);
done:
    free(pa); /* and nbig */
    free(nsmall);
    free(need);
    if (direct >= 0) free(kbuf);
    return res;
}

/* Per-vertex p at level L: the control values through the refinement
 * stencils and the limit mask (carried: already done in the bundle),
 * clamped to their own range (see shade.h, "Choices"). */
static double *refine_p(ss_shade_run *run, const double *carried)
{
    double *pv = alloc_doubles(run->nv);
    if (!pv) return NULL;
    const double *p0 = run->o.p_vertex;
    double lo, hi;
    p_range(run, &lo, &hi);
    if (carried) {
        memcpy(pv, carried, (size_t)run->nv * sizeof *pv);
    } else if (ss_shade_need_scratch(run) == SS_OK) {
        ss_shade_scalar_to_limit(run, 0, p0, pv);
    } else {
        free(pv);
        return NULL;
    }
    for (uint32_t v = 0; v < run->nv; v++) pv[v] = pv[v] < lo ? lo : pv[v] > hi ? hi : pv[v];
    return pv;
}

/* The level-L faces: taken over from the refiner (mesh.h: each topology
 * array is its own heap block owned by the struct), which is freed right
 * after, so they are not copied. */
static void take_faces(ss_topology *t, ss_shade_result *out)
{
    out->num_faces = t->num_faces;
    out->face_start = t->face_start;
    out->face_verts = t->face_verts;
    t->face_start = NULL;
    t->face_verts = NULL;
}

/* Step 4 for the approaches asked for.  The raw blend function is built
 * in out->weight[a] and turned into b^p in place; a bundled channel's
 * buffer is handed over instead of copied when nothing else needs it. */
static ss_result blends(ss_shade_run *run, ss_shade_result *out, unsigned mask, bundle *bd,
                        int *step, int steps, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    double *pv = NULL;
    if (o->p_vertex && !(pv = refine_p(run, bd->on[CH_P] ? bd->limit[CH_P] : NULL)))
        return ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for per-vertex p");
    const int K = o->normals_level;
    const int a3_uses_indicator = ((mask >> SS_APPROACH_A3) & 1) && bd->on[CH_INDICATOR] &&
                                  out->weights_level[SS_APPROACH_A3] == K;
    ss_result res = SS_OK;
    for (int a = 0; a < SS_NUM_APPROACHES && res == SS_OK; a++) {
        if (!((mask >> a) & 1)) continue;
        int ch = -1;
        if ((a == SS_APPROACH_A2 || a == SS_APPROACH_A3) && bd->on[CH_INDICATOR] &&
            out->weights_level[a] == K)
            ch = CH_INDICATOR;
        if (a == SS_APPROACH_A4 && bd->on[CH_A4]) ch = CH_A4;
        if (ch >= 0 && a != SS_APPROACH_A3 && !(ch == CH_INDICATOR && a3_uses_indicator)) {
            out->weight[a] = bd->limit[ch];
            bd->limit[ch] = NULL;
        } else {
            if (!(out->weight[a] = alloc_doubles(run->nv))) {
                res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for weights");
                break;
            }
            res = ss_shade_weights(run, (ss_approach)a, out->weights_level[a],
                                   ch >= 0 ? bd->limit[ch] : NULL, out->weight[a], err);
            if (res != SS_OK) break;
        }
        if (!(out->blended[a] = alloc_doubles(3 * (size_t)run->nv))) {
            res = ss_error_set(err, SS_ERR_NOMEM, "shade: out of memory for the %s blend",
                               ss_approach_name((ss_approach)a));
            break;
        }
        uint32_t first = SS_NONE;
        uint32_t c = ss_shade_blend(run->nv, out->weight[a], pv, o->p, out->limit_normals,
                                    out->subdiv_normals, out->weight[a], out->blended[a], &first,
                                    o->threads);
        warn_cancelled(run, a, c, first);
        out->num_cancelled += c;
        progress(run, "blend", ++*step, steps);
    }
    free(pv);
    return res;
}

static ss_result run_pipeline(ss_shade_run *run, ss_shade_result *out, bundle *bd, ss_error *err)
{
    const ss_shade_options *o = &run->o;
    unsigned mask = (o->fields >> 2) & 0xfu;
    int need_nl = (o->fields & SS_FIELD_NL) || mask, need_ns = (o->fields & SS_FIELD_NS) || mask;
    const int K = o->normals_level;
    /* Level L needs its rings only for area normals taken there (K_n = L);
     * weights read faces and flags, and the limit tables come off level
     * L - 1 (ss_limit_stencils_build_refined): so keep only L's faces.
     * The step into L generates its rows (refine.h) instead of storing
     * them, also where the bundle goes through every row: fetched ahead
     * (normals_refine.c), generating them costs the bundle pass what
     * storing them cost the refiner, and saves 40 bytes a vertex
     * (catmark_10k/3, default run: peak 146 -> 125 MB; where the bundle
     * goes through few rows, catmark_100k/3: 1320 -> 1115 MB). */
    ss_refine_options ro = { o->scheme, o->boundary, run->L, o->threads, K < run->L, 0 };
    run->faces_pending = faces_beside_support(o, run->L);
    ss_result res = ss_refiner_build_faces_later(&run->r, run->mesh, &ro, run->faces_pending, err);
    if (res != SS_OK) return res;
    const ss_topology *top = &run->r.level[run->L];
    /* A level L that cannot carry limit masks fails here, before any work */
    if (o->scheme == SS_SCHEME_CATMARK ? !top->all_quads : !top->all_triangles)
        return ss_error_set(err, SS_ERR_SCHEME,
                            o->scheme == SS_SCHEME_CATMARK
                                ? "shade: Catmull-Clark limit masks need an all-quad level: use 1 or more levels"
                                : "shade: Loop limit masks need an all-triangle level");
    run->nv = top->num_vertices;
    out->num_vertices = run->nv;

    int nblend = 0;
    for (int a = 0; a < SS_NUM_APPROACHES; a++) {
        if (!((mask >> a) & 1)) continue;
        nblend++;
        res = ss_shade_weights_level(run, (ss_approach)a, &out->weights_level[a], err);
        if (res != SS_OK) return res;
    }
    /* Bundle what starts at K_n: the EV indicator (A2, and A3's w_n), A4's
     * weights, and p when K_n = 0. */
    bd->on[CH_INDICATOR] = (((mask >> SS_APPROACH_A2) & 1) && out->weights_level[SS_APPROACH_A2] == K) ||
                           (((mask >> SS_APPROACH_A3) & 1) && out->weights_level[SS_APPROACH_A3] == K);
    bd->on[CH_A4] = ((mask >> SS_APPROACH_A4) & 1) && out->weights_level[SS_APPROACH_A4] == K;
    bd->on[CH_P] = mask && o->p_vertex && K == 0;
    bd->width = 3;
    for (int c = 0; c < CH_COUNT; c++)
        if (bd->on[c]) bd->slot[c] = (int)bd->width++;
    /* n_S only where b can be non-zero: when n_S is not asked for, every
     * approach asked for has its weights in the bundle (A1 never does:
     * linear refinement), the averaging is linear and level L is refined. */
    bd->sparse = mask && !(o->fields & SS_FIELD_NS) && o->average == SS_AVERAGE_LINEAR && K < run->L;
    for (int a = 0; a < SS_NUM_APPROACHES && bd->sparse; a++) {
        if (!((mask >> a) & 1)) continue;
        if (a == SS_APPROACH_A1 || (a == SS_APPROACH_A4 ? !bd->on[CH_A4] : out->weights_level[a] != K))
            bd->sparse = 0;
    }
    /* faces_beside_support promised this: the support branch writes level
     * L's faces */
    assert(!run->faces_pending || bd->sparse);
    /* One approach alone, without n_L: blend in place (A3 builds its weights
     * in a pass of its own, and a per-vertex p must be in the bundle). */
    bd->direct = -1;
    if (bd->sparse && !(o->fields & SS_FIELD_NL) && (!o->p_vertex || bd->on[CH_P]) &&
        (mask == 1u << SS_APPROACH_A2 || mask == 1u << SS_APPROACH_A4))
        bd->direct = mask == 1u << SS_APPROACH_A2 ? SS_APPROACH_A2 : SS_APPROACH_A4;

    int step = 0, steps = run->L + 1 + nblend;
    res = geometry_and_normals(run, out, need_nl, need_ns, bd, &step, steps, err);
    if (res == SS_OK && mask && bd->direct < 0) res = blends(run, out, mask, bd, &step, steps, err);
    if (res == SS_OK && bd->direct >= 0) progress(run, "blend", ++step, steps);
    if (res != SS_OK) return res;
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
    take_faces(&run->r.level[run->L], out);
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
    bundle bd;
    memset(&bd, 0, sizeof bd);
    res = run_pipeline(&run, out, &bd, err);
    for (int c = 0; c < CH_COUNT; c++) free(bd.limit[c]);
    free(run.scratch[0]);
    free(run.scratch[1]);
    ss_limit_stencils_free(&run.ls);
    ss_refiner_free(&run.r);
    if (res != SS_OK) ss_shade_result_free(out);
    return res;
}
