/* src/shade/shade_internal.h - helpers shared by the shading files (not
 * public). */
#ifndef SS_SHADE_INTERNAL_H
#define SS_SHADE_INTERNAL_H

#include "subshade/shade.h"

#include <math.h>

/* Per-vertex loops are split over threads with ss_parallel_for. */
#include "core/parallel.h"

/* Scale v (3 doubles) to unit length; a zero or non-finite length gives
 * 0,0,0 and returns 0, else returns 1. */
static inline int ss_shade_normalize3(double *v)
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0) || !isfinite(len)) {
        v[0] = v[1] = v[2] = 0.0;
        return 0;
    }
    v[0] /= len, v[1] /= len, v[2] /= len;
    return 1;
}

/* Linear averaging's last step for a normal: scale to unit length (one
 * division per row), or to 0 when there is no direction.  Every path that
 * finishes a linearly averaged n_S uses it, so all give the same bits. */
static inline void ss_shade_normalize_linear(double *a)
{
    double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double inv = len > 0.0 && isfinite(len) ? 1.0 / len : 0.0;
    a[0] *= inv, a[1] *= inv, a[2] *= inv;
}

/* b = clamp(raw, 0, 1) of equation (1). */
static inline double ss_shade_clamp01(double raw)
{
    return raw < 0.0 ? 0.0 : raw > 1.0 ? 1.0 : raw;
}

/* One vertex of equation (1): b = clamp(raw, 0, 1), beta = b^p, o = n_B
 * from nL = l and nS = s (o may be l itself).  Where beta is 0 or 1 the
 * result is l or s bit for bit and s is not read when beta is 0.  Returns
 * beta; *cancel = 1 when the blend nearly cancels (o = s then). */
static inline double ss_shade_blend_one(double raw, double p, const double *l, const double *s, double *o,
                                        int *cancel)
{
    double b = ss_shade_clamp01(raw);
    /* pow(b, 1) is b (the exact result is representable and pow errs by
     * under one ulp): skip the call for the default p */
    double beta = (b == 0.0 || b == 1.0 || p == 1.0) ? b : pow(b, p);
    *cancel = 0;
    if (beta == 0.0) {
        if (o != l) o[0] = l[0], o[1] = l[1], o[2] = l[2];
        return beta;
    }
    if (beta == 1.0) {
        o[0] = s[0], o[1] = s[1], o[2] = s[2];
        return beta;
    }
    double m[3] = { (1.0 - beta) * l[0] + beta * s[0], (1.0 - beta) * l[1] + beta * s[1],
                    (1.0 - beta) * l[2] + beta * s[2] };
    double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (!(len >= SS_SHADE_CANCEL_EPS) || !isfinite(len)) {
        /* n_L and n_S nearly opposite: no meaningful blend; n_S is the
         * smoother of the two (the caller warns). */
        *cancel = 1;
        o[0] = s[0], o[1] = s[1], o[2] = s[2];
        return beta;
    }
    o[0] = m[0] / len, o[1] = m[1] / len, o[2] = m[2] / len;
    return beta;
}

/* ---- options.c ------------------------------------------------------------ */

/* Copy in (NULL: zero) to o with defaults resolved and every limit checked. */
ss_result ss_shade_resolve_options(const ss_mesh *mesh, const ss_shade_options *in,
                                   ss_shade_options *o, ss_error *err);

/* ---- normals_area.c ------------------------------------------------------ */

/* ss_area_normals with a thread count; returns UINT32_MAX when its scratch
 * array cannot be allocated (normals then untouched). */
uint32_t ss_shade_area_normals_mt(const ss_topology *t, const double *points, double *normals,
                                  int threads);

/* ---- normals_refine.c ---------------------------------------------------- */

/* Carry a bundle of `width` (3..8) doubles per vertex through s: the first
 * three are a unit normal (averaged as ss_normals_apply does), the rest
 * scalars carried by the plain affine combination.  One pass over the
 * table for normals and blend weights together. */
#define SS_SHADE_MAX_BUNDLE 8
void ss_shade_apply_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                           ss_shade_average average, int threads);
/* ss_shade_apply_bundle, and in the same pass over the rows positions
 * (3 per vertex) from psrc into pdst, bit for bit as ss_stencils_apply.
 * interleaved: one output row of 3 + width doubles per vertex, its position
 * then its bundle (dst == pdst + 3), else pdst and dst are separate
 * arrays (3 and width doubles per row).  need (or NULL: every row): the
 * bundle only at rows with SS_SHADE_NEED_ROW, the others' dst left
 * untouched. */
void ss_shade_apply_bundle_and_positions(const ss_stencils *s, const double *src, double *dst, size_t width,
                                         ss_shade_average average, const double *psrc, double *pdst,
                                         int interleaved, const uint8_t *need, int threads);
/* The same, writing the normals (3 per row) and each scalar component k
 * (scalars[k - 3], one per row) to separate arrays. */
void ss_shade_apply_bundle_split(const ss_stencils *s, const double *src, size_t width,
                                 double *normals, double *const *scalars,
                                 ss_shade_average average, int threads);

/* The limits of a bundle computed elsewhere (src: width doubles per row,
 * e.g. by ss_limit_evaluate_refined_data), finished as
 * ss_shade_apply_bundle_split finishes linear averaging: normals normalised
 * (3 per row), scalars split out.  rows rows.  need (or NULL: every row):
 * rows without SS_SHADE_NEED_LIMIT get scalars 0 and their normals left
 * untouched (src is not read there). */
void ss_shade_split_bundle(const double *src, size_t width, uint32_t rows, double *normals,
                           double *const *scalars, const uint8_t *need, int threads);

/* Vertices whose normal (3 per row) is exactly zero, and the smallest of
 * them in *first (SS_NONE when none); the same for any thread count.  need
 * (or NULL): only rows with SS_SHADE_NEED_LIMIT are counted. */
uint32_t ss_shade_count_zero_normals(const double *normals, uint32_t rows, const uint8_t *need, uint32_t *first,
                                     int threads);

/* ---- support.c ----------------------------------------------------------- */

/* Bits of ss_shade_support_need's per-row array. */
#define SS_SHADE_NEED_ROW   1u /* the bundle's level-L row is read by some limit below */
#define SS_SHADE_NEED_LIMIT 2u /* b may be non-zero here: the bundle's limit is wanted */

/* For each of the child_count vertices of level L (refine.h's child ranges
 * of the refinement of parent, level L-1 with full topology): which of the
 * bundle's row and limit the blend can need, given the bundle at level L-1
 * (width doubles per vertex; the weight channels at slots[0..nslots-1]).
 * On SS_OK *need is an ss_alloc_array'd array (caller frees) and *rows the
 * number of rows with SS_SHADE_NEED_ROW; or *need is NULL (and *rows =
 * child_count) when a quarter or more of the parent's vertices carry a
 * weight: the support is then most of level L, and the caller computes
 * everywhere.  SS_ERR_NOMEM when out of memory (*need NULL).  The margin
 * and its proof are in support.c. */
ss_result ss_shade_support_need(const ss_topology *parent, ss_scheme scheme, const double *bundle, size_t width,
                                const int *slots, int nslots, uint32_t child_count, uint8_t **need,
                                uint32_t *rows, int threads);

/* The same, with the quarter rule (AUTO) or always finding the support
 * (FIND: for tests). */
typedef enum ss_shade_support_method { SS_SUPPORT_AUTO, SS_SUPPORT_FIND } ss_shade_support_method;
ss_result ss_shade_support_need_by(const ss_topology *parent, ss_scheme scheme, const double *bundle, size_t width,
                                   const int *slots, int nslots, uint32_t child_count, uint8_t **need,
                                   uint32_t *rows, int threads, ss_shade_support_method method);

/* The same in two steps, so that the first can run on one thread beside
 * other work (pipeline.c) and the marking on every thread: find computes
 * each parent vertex's face distance d from the weights (or finds the level
 * dense: then c->need stays NULL), mark turns d into the need array and
 * frees the rest.  After find returns SS_OK, call mark exactly once (it
 * hands *need to the caller); on an error find has freed everything. */
typedef struct ss_shade_support {
    const ss_topology *t; /* the parent level */
    const double *bundle;
    size_t width;
    const int *slots;
    int nslots;
    uint8_t *vd;         /* d per parent vertex */
    const uint8_t *prev; /* during a round: d before it (vd is written) */
    uint8_t round;
    int cc;              /* Catmull-Clark: face children too */
    uint8_t *need;       /* child_count bytes, or NULL (dense) */
    uint32_t seeds;      /* parent vertices with a weight (summed under an atomic) */
    uint32_t rows;       /* rows with SS_SHADE_NEED_ROW (summed under an atomic; every
                            row while need is NULL) */
} ss_shade_support;
ss_result ss_shade_support_find(ss_shade_support *c, const ss_topology *parent, ss_scheme scheme,
                                const double *bundle, size_t width, const int *slots, int nslots,
                                uint32_t child_count, int threads, ss_shade_support_method method);
void ss_shade_support_mark(ss_shade_support *c, uint8_t **need, uint32_t *rows, int threads);

/* ---- weights.c ---------------------------------------------------------- */

/* Initial weights of approach a (A1, A2 or A4; A3 is built in pipeline.c
 * from w_n) on topology t whose SS_VFLAG_EXTRAORDINARY flags are set:
 * w has t->num_vertices doubles, caller-allocated. */
void ss_shade_init_weights(const ss_topology *t, ss_approach a, double *w);

/* A1's linear-interpolation refinement of one level: parent is level l's
 * topology, child has child_count vertices (must be level l+1's count).
 * Child ranges as documented in refine.h. */
void ss_shade_refine_linear(const ss_topology *parent, ss_scheme scheme, const double *src,
                            double *dst, uint32_t child_count);

/* A3's separation: first face of t holding two extraordinary vertices;
 * returns 1 and fills face, v0, v1 if there is one, 0 if separated. */
int ss_shade_find_shared_face(const ss_topology *t, uint32_t *face, uint32_t *v0, uint32_t *v1);

/* ---- weights_levels.c ------------------------------------------------------ */

/* State of one ss_shade run shared by the pipeline's files. */
typedef struct ss_shade_run {
    ss_shade_options o;       /* resolved options */
    const ss_mesh *mesh;
    ss_refiner r;             /* levels 0..L */
    ss_limit_stencils ls;     /* of level L, built on first need (ss_shade_need_scratch) */
    int L;
    uint32_t nv;              /* vertices of level L */
    double *scratch[2];       /* nv doubles each */
    unsigned marked;          /* bit k: level k's EV flags are set */
    int faces_pending;        /* level L's faces are not written yet (pipeline.c,
                                 faces_beside_support) */
    ss_warnings *warnings;
} ss_shade_run;

/* Set the EV flags of level k for the run's scheme (once). */
void ss_shade_mark_level(ss_shade_run *run, int k);

/* Allocate run->scratch (nv doubles each) and build run->ls unless done. */
ss_result ss_shade_need_scratch(ss_shade_run *run);

/* Carry a scalar field from level k (init: level-k vertex count values) to
 * the limit at level L: refinement stencils k..L-1, then the level-L
 * position limit stencils.  out: nv doubles.  Needs run->scratch. */
void ss_shade_scalar_to_limit(ss_shade_run *run, int k, const double *init, double *out);

/* K_w of approach a (A3: the separation rules of shade.h, with its error
 * or auto warning); sets the level's EV flags. */
ss_result ss_shade_weights_level(ss_shade_run *run, ss_approach a, int *level, ss_error *err);

/* Raw blend function of approach a at the vertices of level L (before the
 * clamp and the power), initialised at level k: out nv doubles.  carried
 * (or NULL): the limit at L of the approach's level-k initial weights if
 * the pipeline already carried them along with the normals - for A3 that
 * of the EV indicator, from which w_n is read. */
ss_result ss_shade_weights(ss_shade_run *run, ss_approach a, int k, const double *carried,
                           double *out, ss_error *err);

/* ---- blend.c -------------------------------------------------------------- */

/* b^p and n_B for n vertices.  raw: the approach's weights at level L (bp may be raw itself);
 * p_vertex: per-vertex p or NULL (then p).  bp: n doubles out; nB: 3n
 * doubles out.  Returns the number of cancel fallbacks, first one in
 * *first_cancel (untouched when none). */
uint32_t ss_shade_blend(uint32_t n, const double *raw, const double *p_vertex, double p,
                        const double *nL, const double *nS, double *bp, double *nB,
                        uint32_t *first_cancel, int threads);

/* The pipeline's finish when one approach is asked for alone (no n_L, no
 * n_S result), as the consumer of the limit pass (ss_limit_data_sink):
 * from vertex v's bundle limit lim (width doubles; n_S in components 0..2,
 * the approach's raw weight at slot_w, p at slot_p or -1 for the global
 * p), n_B over n_L in place and b^p; where b = 0 (lim NULL: v outside
 * the support) b^p = 0 and n_B stays n_L, and n_S is not looked at.  p
 * from the bundle is clamped to [p_lo, p_hi] as the general path clamps
 * it.  Counts zero n_S (first in first_zero) and cancel fallbacks (first
 * in first_cancel): the counts must start at 0 and the firsts at SS_NONE;
 * the smallest index wins, whatever the threads. */
typedef struct ss_shade_direct {
    size_t width;
    int slot_w, slot_p;
    double p, p_lo, p_hi;
    double *nB, *bp; /* n_L on entry, n_B on return; b^p out */
    uint32_t zero, first_zero, cancelled, first_cancel;
} ss_shade_direct;
void ss_shade_direct_sink(void *ctx, uint32_t v, const double *lim);

#endif
