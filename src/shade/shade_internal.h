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

/* ---- uvs.c ---------------------------------------------------------------- */

/* out's texture coordinates of level L: the mesh's corner_uvs refined through r's levels
 * (nothing when the mesh has none). */
ss_result ss_shade_uvs(const ss_refiner *r, const ss_mesh *mesh, ss_fvar_linear linear, ss_shade_result *out,
                       ss_error *err);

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

/* Carry a bundle of `width` (3..SS_SHADE_MAX_BUNDLE) doubles per vertex
 * through s with ss_stencils_apply: the first three are a unit normal,
 * then normalised or replaced by the spherical mean of the row's normals
 * (as ss_normals_apply), the rest scalars carried by the affine
 * combination.  src: ss_stencils_num_src(s) rows, dst: ss_stencils_num_rows(s) rows of width
 * doubles.  need (or NULL: every row): only rows with SS_SHADE_NEED_ROW,
 * the others left untouched. */
#define SS_SHADE_MAX_BUNDLE 8
void ss_shade_carry_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                           ss_shade_average average, const uint8_t *need, int threads);
/* Its second half, for a bundle whose affine combinations are already in
 * dst (ss_stencils_apply_each): the normals finished as above. */
void ss_shade_finish_bundle(const ss_stencils *s, const double *src, double *dst, size_t width,
                            ss_shade_average average, const uint8_t *need, int threads);

/* A bundle's limits (src: width doubles per row) split into normals (3 per
 * row; normalised when `normalise`, as linear averaging finishes; normals
 * NULL: left in src, normalised there) and each scalar component k into
 * scalars[k - 3] (one per row).  need (or NULL: every row): rows without
 * SS_SHADE_NEED_LIMIT get scalars 0 and their normals left untouched (src
 * is not read there). */
void ss_shade_split_bundle(double *src, size_t width, uint32_t rows, double *normals,
                           double *const *scalars, const uint8_t *need, int normalise, int threads);

/* Vertices whose normal (at normals + stride * row) is exactly zero, and
 * the smallest of them in *first (SS_NONE when none); the same for any
 * thread count.  need (or NULL): only rows with SS_SHADE_NEED_LIMIT are
 * counted. */
uint32_t ss_shade_count_zero_normals(const double *normals, size_t stride, uint32_t rows, const uint8_t *need,
                                     uint32_t *first, int threads);

/* ---- support.c ----------------------------------------------------------- */

/* Bits of ss_shade_support_need's per-row array. */
#define SS_SHADE_NEED_ROW   1u /* the bundle's level-L row is read by some limit below */
#define SS_SHADE_NEED_LIMIT 2u /* b may be non-zero here: the bundle's limit is wanted */

/* For each of the child_count vertices of level L (refine.h's child ranges
 * of the refinement of parent, level L-1 with full topology): which of the
 * bundle's row and limit the blend can need, given the bundle at level L-1
 * (width doubles per vertex; the weight channels at slots[0..nslots-1]).
 * On SS_OK *need is an ss_alloc_array'd array (caller frees), or NULL when
 * a quarter or more of the parent's vertices carry a weight: the support is
 * then most of level L, and the caller computes everywhere.  SS_ERR_NOMEM when out of memory (*need NULL).  The margin
 * and its proof are in support.c. */
ss_result ss_shade_support_need(const ss_topology *parent, ss_scheme scheme, const double *bundle, size_t width,
                                const int *slots, int nslots, uint32_t child_count, uint8_t **need, int threads);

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

/* A3's separation: first face of t holding two extraordinary vertices
 * (ev: per vertex of t, nonzero for extraordinary; NULL: the valence rule's
 * flags); returns 1 and fills face, v0, v1 if there is one, 0 if separated. */
int ss_shade_find_shared_face(const ss_topology *t, const uint8_t *ev, uint32_t *face, uint32_t *v0, uint32_t *v1);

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
    int sharp;                /* level 0 carries sharpness: the sector pass runs */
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

/* ---- sectors.c ------------------------------------------------------------ */

/* Per-sector fields (shade.h, "Sectors") for a mesh with sharpness, after
 * the per-vertex pipeline: out holds its per-vertex n_L, weights and n_B
 * (and the K_w used), ns_rows its n_S (vertex v at ns_rows + ns_stride * v),
 * pv the per-vertex p at L (or NULL).  Replaces those fields by per-sector
 * ones and fills num_sectors, sector_vertex and corner_sector.  Needs level
 * L with its rings.  SS_ERR_NOMEM. */
ss_result ss_shade_sectors(ss_shade_run *run, ss_shade_result *out, const double *ns_rows, size_t ns_stride,
                           const double *pv, ss_error *err);

/* Which vertices of level tk count as extraordinary for the blend, as the
 * sectors' weights count them (rules/sector.h): a vertex sharp at level tr
 * (the rules' level, L) when one of its sectors there is, the others by
 * tk's valence flags (set first).  how: an ss_sharp_weights.  ev: one per
 * vertex of tk.  Returns 0, or -1 out of memory. */
int ss_shade_blend_ev(const ss_topology *tk, const ss_topology *tr, ss_scheme scheme, ss_boundary boundary,
                      int how, uint8_t *ev);

/* ---- blend.c -------------------------------------------------------------- */

/* b^p and n_B for n vertices.  raw: the approach's weights at level L (bp may be raw itself);
 * p_vertex: per-vertex p or NULL (then p); nS: vertex v's at nS + ns_stride * v.
 * bp: n doubles out; nB: 3n doubles out.  Returns the number of cancel fallbacks, first one in
 * *first_cancel (untouched when none). */
uint32_t ss_shade_blend(uint32_t n, const double *raw, const double *p_vertex, double p,
                        const double *nL, const double *nS, size_t ns_stride, double *bp, double *nB,
                        uint32_t *first_cancel, int threads);

#endif
