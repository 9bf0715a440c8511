/* subshade/shade.h - subdivision shading: subdivided normals n_S, blend
 * weights A1-A4 and blended normals n_B = (1 - b^p) n_L + b^p n_S
 * (Bakker, Barendrecht, Kosinka, "Smooth Blended Subdivision Shading",
 * equation 1 and sections 3-4).
 *
 * One call, ss_shade, takes a validated control mesh and zero-initialisable
 * options and returns every asked-for field at the vertices of the final
 * level L.  Every mask it uses is one of the core's (refine.h stencils from
 * level l to l+1, limit.h position limit stencils at level L); nothing is
 * re-derived here.
 *
 * The fields, per vertex of level L:
 *   positions   limit positions (limit position stencils at level L applied to
 *               the level-L points).
 *   n_L         limit normals: normalise(tangent_u x tangent_v) of the limit
 *               tangent stencils (limit.h), on the side the winding gives.
 *   n_S         subdivided normals: at level K_n the area-weighted vertex
 *               normals (sum of the incident faces' Newell area vectors, so
 *               n-gons and non-planar faces are handled), normalised; refined
 *               level by level to L with the scheme's stencils, then the
 *               level-L position limit stencils are applied; see
 *               ss_shade_average for how one stencil row averages unit vectors.
 *   weight[a]   b^p for approach a, with b the approach's blend function
 *               clamped to [0, 1] (see "Choices" below for p).
 *   blended[a]  n_B = normalise((1 - b^p) n_L + b^p n_S).
 *
 * Blend weights are initialised at level K_w on the level-K_w topology's own
 * extraordinary vertices (ss_topology_mark_extraordinary on that level:
 * boundary extraordinary vertices included, corners never; at K_w >= 1 the
 * face points of Catmull-Clark n-gons (n != 4) are extraordinary too):
 *   A1  1 at EVs, else 0; refined by linear interpolation (vertex point keeps
 *       its parent's weight, edge point = mean of the edge's two ends, face
 *       point = mean of the face's corners); no limit mask: b = 1 at every
 *       EP but b is only C^0 there ([AB08], the paper's A1).
 *   A2  1 at EVs, else 0; refined by the scheme's stencils; limit mask at L.
 *       At an isolated EP b = w_n (n/(n+5) for an interior Catmull-Clark EV),
 *       not 1 (the paper's A2).
 *   A3  1/w_n at each EV, else 0, where w_n is the EV's own weight in its
 *       level-K_w limit position mask; refined by the scheme's stencils; limit
 *       mask at L, so b = 1 with grad b = 0 at every EP.  w_n is read off the
 *       core's stencils, not re-derived: it is the value at the EV of the
 *       level-K_w indicator of the EVs carried through the refinement
 *       stencils K_w..L-1 and the level-L limit stencils (the limit mask of a
 *       level-K_w vertex is exactly that composition; when level K_w itself
 *       suits the limit masks it equals ss_limit_stencils.self_weight there,
 *       and unlike self_weight it also exists on a Catmull-Clark level 0 with
 *       n-gons).  A3 needs every EV's limit mask to hold no other EV: no face
 *       at level K_w may hold two EVs.  If one does, ss_shade fails with
 *       SS_ERR_ARG naming the face, its two EVs and the lowest level that
 *       separates them; with weights_level = SS_SHADE_LEVEL_AUTO it uses that
 *       lowest level and says so in a warning; with a3_level_fallback it
 *       uses it in place of a fixed weights_level that does not work.
 *   A4  1 at EVs and at every vertex of every face around them, else 0;
 *       refined by the scheme's stencils; limit mask at L.  b = 1 on a
 *       neighbourhood of every EP, so n_B = n_S there.
 * Support (where b can be non-zero): A1 the 1-ring of faces of the EVs at
 * K_w, A2 and A3 the 2-ring, A4 the 3-ring.  Outside it b^p is exactly 0 and
 * n_B is bit-for-bit n_L; where b^p is exactly 1, n_B is bit-for-bit n_S.
 *
 * n_S on the support only: when fields asks for approaches but not for NS,
 * n_S is not a result (subdiv_normals is NULL) and ss_shade computes it only
 * where it can reach n_B: the normals are carried into level L, and through
 * the limit mask, only near the weights' support (a margin of whole faces of
 * level L-1 around it; src/shade/support.c proves it sufficient), provided
 * every approach asked for carries its weights with the normals (A2, A3 and
 * A4 with K_w = K_n; not A1), the averaging is linear and K_n < L.  Every
 * other result is bit-for-bit what asking for NS as well gives; only
 * num_degenerate then counts zero n_S where n_S was computed.  Likewise n_L
 * is a result only when NL is asked for (the blends compute it anyway).
 *
 * Choices the paper leaves open (made here, deliberately):
 *   - p per vertex: a per-control-vertex p array (p_vertex) is carried to
 *     level L like any vertex data: the scheme's refinement stencils level by
 *     level, then the level-L position limit stencils, so p varies smoothly
 *     over the surface.  The same refined p serves every approach (A1
 *     included).  All those masks are convex, so the refined p stays within
 *     [min p, max p]; it is clamped to that range against rounding.
 *   - b is clamped to [0, 1] before the power (A3's control weights 1/w_n > 1
 *     never leave the limit function above 1 at an EP, but rounding could).
 *   - spherical averaging (SS_AVERAGE_SPHERICAL) also applies the final limit
 *     mask as a spherical weighted mean, so one mode is used throughout.
 *   - n_B where (1 - b^p) n_L + b^p n_S is shorter than SS_SHADE_CANCEL_EPS
 *     (the two normals nearly opposite; never on a sane mesh): n_B = n_S and
 *     a warning names the first such vertex and the count.
 *   - weights_level auto: the lowest level >= 0 at which the approach can be
 *     initialised: 0 for A1, A2 and A4; for A3 the lowest level whose faces
 *     each hold at most one EV.  Each approach asked for uses its own level;
 *     result.weights_level[a] reports it.
 *   - a vertex whose area normal is zero (an unused vertex) keeps the zero
 *     vector through refinement; ss_shade counts such vertices.
 *
 * Sectors (meshes with sharpness; without any, nothing below runs and every
 * result is what it always was, bit for bit).  Edges still sharp at a level
 * (sharpness > 0 there; open-boundary edges do not count) cut a vertex's
 * faces into sectors: a crease's two sides, a corner's wedges.  The limit
 * surface has one tangent plane per sector, so at level L every field is
 * per sector (num_sectors, sector_vertex, corner_sector in the result):
 *   n_L  the one-sided limit normal of each sector of a split vertex, from
 *        ss_limit_sector_eval (limit.h): a crease sector as the boundary
 *        neighbourhood of its own faces (OpenSubdiv's crease masks seen
 *        from that side), a corner sector along its two bounding sharp
 *        edges.  A vertex that is not split keeps its n_L.
 *   n_S  sector data from level K_n on: each sector's area normal (its own
 *        faces only), refined in sector space level by level, then the
 *        position limit mask per sector.  A sector's row is its vertex's row
 *        of the scheme's stencils (the same weights as the positions), each
 *        source read in the sector its corners in the faces under the
 *        destination sector lie in: face points from the corners' sectors,
 *        a smooth edge point from the sectors holding the edge, a crease
 *        edge point from its side's ends, a crease vertex point from its
 *        own sector and that side's crease neighbours, a corner keeps its
 *        value; the limit mask likewise (a split vertex's sectors take the
 *        one-sided masks).  A source seen in several such sectors (a dart,
 *        or a merge) is their mean.  So nothing is averaged across an edge
 *        still sharp; per-sector data are face-varying data whose seams are
 *        the sharp edges.
 *   weights and n_B  the approaches' weights as sector data too (A1 with
 *        its linear rules, A2-A4 with the scheme's and the limit), from
 *        initial values per sector: a sector counts as extraordinary or
 *        not by sharp_weights (below); A4 sets 1 on every corner's sector
 *        of every face of an extraordinary sector; A3 is 1/w_n with w_n the
 *        sector's own value of the limit of the indicator.  n_B per sector
 *        by equation (1).  p stays per vertex.
 * Semi-sharp edges: sectors exist at every level where the edge's
 * sharpness is still > 0, and merge at the first level where it has
 * decayed to 0, so after ceil(s) levels (uniform creasing).  During the
 * fractional step (0 < s < 1) the rows are OpenSubdiv's blended rows, the
 * same convex combination the positions take: where the child is merged,
 * split sources enter as the mean of their sectors, so the normals blend
 * from the per-side rule to the smooth one exactly as the geometry does
 * and the merge is continuous in s; where a child stays split (Chaikin: an
 * edge below 1 whose halves stay sharp) the blend's smooth part may read
 * the far side only, and those sources are left out, the row rescaled to
 * its sum, so no value crosses an edge that still separates.  Vertices
 * whose whole dependency reads unsplit vertices through unchanged rows
 * keep the per-vertex result bit for bit (so far from creases nothing
 * changes).  num_degenerate and num_cancelled count per vertex as before.
 *
 * Which sharp vertices are extraordinary for the blend (sharp_weights =
 * SS_SHARP_WEIGHTS_THEORY).  Theorem 1 asks b = 1 with grad b = 0 where
 * n_L is not C^1.  Per sector the spline rings behave as the sector's own
 * subdivision matrix: sharp edges decouple the sides (crease and corner
 * points read only crease points), so a sector of n faces is a boundary
 * vertex's neighbourhood with the crease rule (v' = 3/4 v + 1/8 (e_0 + e_n),
 * sharp edge points midpoints) or the corner rule (v' = v).  Its tangent
 * eigenvalues lambda_1 (along the crease, 1/2 from the cubic B-spline) and
 * lambda_2 (across), and mu the next, give a shape operator growing as
 * (mu / (lambda_1 lambda_2))^l; the sector is regular only with the
 * regular spectrum 1, 1/2, 1/2, 1/4 (lambda_1 = lambda_2 = 1/2, mu = 1/4),
 * every other spectrum is an extraordinary point, as the paper counts
 * smooth EVs of either kind (mu above or below lambda^2), except where
 * mu < lambda^2 at a corner (below).  The leading
 * moduli of the sector matrices (its 1-ring; Loop's corner of one face on
 * its 2-ring):
 *   Catmull-Clark crease, n faces: n = 1: 1, 1/2, 1/4 (lambda_2 = 1/4);
 *     n = 2: 1, 1/2, 1/2, 1/4 (regular); n = 3: 1, 0.580, 1/2, 0.410;
 *     n = 4: 1, 0.611, 1/2, 1/2 (lambda_2 > 1/2 from 3 on).
 *   Catmull-Clark corner: n = 1: 1, 1/2, 1/2, 1/4 (regular); n = 2: 1, 1/2,
 *     1/2, 1/2 (a third 1/2); n = 3: 1, 0.580, 1/2, 1/2.
 *   Catmull-Clark dart, valence k: k = 3: 1, 0.462, 0.410, 0.225; k = 4: 1,
 *     1/2, 1/2, 0.320 (mu > lambda^2 even at valence 4); k = 5: 1, 0.550,
 *     0.526, 0.392.
 *   Loop crease: n = 1: 1, 1/2, 1/4; n = 2: 1, 1/2, 3/8; n = 3: 1, 1/2,
 *     1/2, 1/4 (regular); n = 4: 1, 0.552, 1/2, 3/8.
 *   Loop corner: n = 1: 1, 1/2, 1/2, 1/8 (mu = 1/8: no quadratic part, a
 *     flat spot); n = 2: 1, 1/2, 1/2, 3/8; n = 3: 1, 1/2, 1/2, 1/2.
 *   Loop dart: k = 6: 1, 1/2, 1/2, 0.338; k = 5: 1, 0.481, 0.452, 0.255.
 * Hence: a crease sector is extraordinary unless it has 2 faces
 * (Catmull-Clark) or 3 (Loop); a corner sector unless it has one face
 * (Loop's one-triangle corner has mu = 1/8 < lambda^2, so D(n_L) -> 0 and
 * n_L is C^1 there: Theorem 1 asks nothing, and it is the neighbourhood of
 * an open-boundary corner, which is never extraordinary either); every
 * dart is; a vertex
 * sharp only through a vertex sharpness is a corner of all its faces.
 * Smooth vertices and those whose rule the open boundary alone makes keep
 * the valence rule above.  The rule reads the vertex's rule and sectors at
 * level L (a semi-sharp feature that has decayed by then is smooth there:
 * the limit point is the smooth rule's).  The other choices are ssss's, for
 * comparison (ss_sharp_weights).  A3's separation check and its auto level
 * count the same vertices: a vertex sharp at level L is extraordinary when
 * one of its sectors is (so a sharp cube's corners, regular single-face
 * corners, do not block level 0), the others by the valence rule; levels
 * past L (the "needs --levels" advice) read the rules at that level.
 */
#ifndef SUBSHADE_SHADE_H
#define SUBSHADE_SHADE_H

#include "limit.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The four blending approaches of the paper; index of the per-approach
 * arrays in ss_shade_result. */
typedef enum ss_approach {
    SS_APPROACH_A1 = 0,
    SS_APPROACH_A2 = 1,
    SS_APPROACH_A3 = 2,
    SS_APPROACH_A4 = 3,
    SS_NUM_APPROACHES = 4
} ss_approach;

/* "A1" .. "A4"; "?" for anything else. */
const char *ss_approach_name(ss_approach a);

/* How a stencil row averages unit normals. */
typedef enum ss_shade_average {
    SS_AVERAGE_LINEAR    = 0, /* affine combination, then normalise (the paper's choice) */
    SS_AVERAGE_SPHERICAL = 1  /* weighted spherical mean on S^2 (Buss & Fillmore 2001):
                                 q <- exp_q(sum_i w_i log_q(n_i)) from the normalised linear
                                 mean until the step is below 1e-15 rad (at most 64 rounds) */
} ss_shade_average;

/* Fields ss_shade can compute (bit mask for ss_shade_options.fields). */
enum {
    SS_FIELD_NL = 1u << 0,            /* limit normals n_L */
    SS_FIELD_NS = 1u << 1,            /* subdivided normals n_S */
    SS_FIELD_A1 = 1u << 2,            /* weight and n_B of A1 (computes n_L and n_S; they are
                                         results only when NL, NS are asked for too) */
    SS_FIELD_A2 = 1u << 3,            /* ... of A2 */
    SS_FIELD_A3 = 1u << 4,            /* ... of A3 */
    SS_FIELD_A4 = 1u << 5,            /* ... of A4 */
    SS_FIELD_ALL = 0x3fu
};
#define SS_FIELD_APPROACH(a) (SS_FIELD_A1 << (unsigned)(a))

#define SS_SHADE_DEFAULT_LEVELS 3   /* L when ss_shade_options.levels is 0 */
#define SS_SHADE_NO_REFINEMENT  (-1) /* ss_shade_options.levels: L = 0 (shade the control mesh) */
#define SS_SHADE_LEVEL_AUTO     (-1) /* ss_shade_options.weights_level: see "Choices" */
#define SS_SHADE_CANCEL_EPS     1e-9 /* see "Choices": n_B fallback threshold */

/* Which vertices of a sharp feature count as extraordinary for the blend
 * weights (ss_shade_options.sharp_weights; see "Sectors" above).  The last
 * three are ssss's choices, for comparison. */
typedef enum ss_sharp_weights {
    SS_SHARP_WEIGHTS_THEORY   = 0, /* Theorem 1 per sector (the default) */
    SS_SHARP_WEIGHTS_REGULAR  = 1, /* "sharp is regular": crease, corner and dart vertices by the
                                      interior valence rule, as if smooth (what the per-vertex
                                      weights do) */
    SS_SHARP_WEIGHTS_BOUNDARY = 2, /* "sharp is boundary": by the boundary valence rule on the
                                      whole vertex's valence (Catmull-Clark: not 3, Loop: not 4),
                                      ssss's own "not correct" variant */
    SS_SHARP_WEIGHTS_ZERO     = 3  /* "sharp is 0": never, and their initial weights are 0 in
                                      every approach (A4's rings of EVs included) */
} ss_sharp_weights;

/* Progress report: stage is a static string ("refine", "normals", "weights",
 * "limit", "blend"), fraction in [0, 1] of the whole run. */
typedef void (*ss_shade_progress_fn)(void *user, const char *stage, double fraction);

/* Where n_S starts at level K_n. */
typedef enum ss_normals_from {
    SS_NORMALS_FROM_AREA  = 0, /* the area-weighted vertex normals of level K_n (the paper's) */
    SS_NORMALS_FROM_INPUT = 1  /* the mesh's authored normals (mesh->normals, corner_normals; OBJ
                                  vn, PLY nx ny nz) at level 0: K_n must be 0 (SS_ERR_ARG else,
                                  and when the mesh has none).  Each is normalised; a vertex
                                  whose corners name different normals (split normals) starts
                                  from the normalised sum of its corners' unit normals, and one
                                  where that sum has no direction from its area normal.  n_L,
                                  positions and weights are unchanged. */
} ss_normals_from;

/* Options; valid when zero-initialised (the paper's recommended A4, p = 1). */
typedef struct ss_shade_options {
    ss_scheme        scheme;        /* default SS_SCHEME_CATMARK */
    ss_boundary      boundary;      /* default SS_BOUNDARY_CORNER */
    int              levels;        /* L; default 0 = SS_SHADE_DEFAULT_LEVELS (3); 1..SS_MAX_LEVEL
                                       as given; SS_SHADE_NO_REFINEMENT for L = 0 */
    int              normals_level; /* K_n in 0..L; default 0 (the control mesh) */
    int              weights_level; /* K_w in 0..L, or SS_SHADE_LEVEL_AUTO; default 0 */
    ss_shade_average average;       /* default SS_AVERAGE_LINEAR */
    unsigned         fields;        /* SS_FIELD_* mask; default 0 = NL | NS | A4 */
    double           p;             /* global exponent p > 0, finite; default 0 = 1.0 */
    const double    *p_vertex;      /* default NULL (every vertex uses p); else one p > 0 per
                                       control vertex (mesh->num_vertices values, caller-owned,
                                       read during the call only), carried to level L by the
                                       scheme's masks (see "Choices") */
    int              threads;       /* default 0 = the calling thread only; results are
                                       bit-identical for any count */
    ss_shade_progress_fn progress;  /* default NULL: no reports */
    void            *progress_user; /* default NULL: passed to progress */
    ss_sharp_weights sharp_weights; /* default SS_SHARP_WEIGHTS_THEORY; read only on meshes with
                                       sharpness */
    ss_fvar_linear   uv_linear;     /* how the mesh's texture coordinates (corner_uvs) are refined
                                       to level L (refine.h); default SS_FVAR_LINEAR_ALL, as
                                       OpenSubdiv's */
    int              a3_level_fallback; /* A3 when weights_level (a level, not auto) leaves two
                                       EVs in a face: default 0 fails (SS_ERR_ARG); 1 uses the
                                       lowest higher level that separates them, silently; 2 the
                                       same with a warning naming both levels */
    ss_normals_from  normals_from;  /* default SS_NORMALS_FROM_AREA; see ss_normals_from */
} ss_shade_options;

/* The result.  All arrays are malloc'd by ss_shade and owned by the struct;
 * release with ss_shade_result_free.  A field not asked for is NULL. */
typedef struct ss_shade_result {
    ss_scheme  scheme;            /* the options used, defaults resolved */
    ss_boundary boundary;
    int        levels;            /* L */
    int        normals_level;     /* K_n */
    int        weights_level[SS_NUM_APPROACHES]; /* K_w used per approach (-1: not computed) */
    double     p;                 /* global p used */
    uint32_t   num_vertices;      /* vertices of level L */
    uint32_t   num_faces;         /* faces of level L */
    uint32_t  *face_start;        /* num_faces + 1 offsets into face_verts */
    uint32_t  *face_verts;        /* level-L faces, counter-clockwise as the control mesh */
    double    *positions;         /* 3 * num_vertices: limit positions (always computed) */
    double    *limit_normals;     /* 3 * num_vertices: n_L (NL asked; NULL otherwise) */
    double    *subdiv_normals;    /* 3 * num_vertices: n_S (NS asked; NULL otherwise: see
                                     "n_S on the support only" above) */
    double    *weight[SS_NUM_APPROACHES];  /* num_vertices: b^p per approach asked */
    double    *blended[SS_NUM_APPROACHES]; /* 3 * num_vertices: n_B per approach asked */
    /* Sectors: where edges still sharp at level L (sharpness > 0 there, boundary edges
       aside) separate a vertex's faces into several sectors, limit_normals, subdiv_normals,
       weight[a] and blended[a] hold one entry per sector, num_sectors in all.  Entry v <
       num_vertices is vertex v's first sector (the one holding its first ring face); the extra
       sectors follow, sector_vertex[s] naming the vertex of sector s, and corner_sector[c]
       gives the sector of corner c of face_verts.  Both are NULL when no vertex is split
       (num_sectors == num_vertices, corner c then uses face_verts[c]). */
    uint32_t   num_sectors;
    uint32_t  *sector_vertex;     /* num_sectors entries, or NULL */
    uint32_t  *corner_sector;     /* face_start[num_faces] entries, or NULL */
    /* Texture coordinates of level L, face-varying (the control mesh's corner_uvs refined by
       OpenSubdiv's face-varying rules under options.uv_linear: the refined values of level L,
       as ss_fvar_refine_data gives them, not their limit); NULL when the control mesh has
       none.  Level L values are numbered as refine.h's ss_fvar_level says. */
    uint32_t   num_uvs;
    double    *uvs;               /* 2 * num_uvs */
    uint32_t  *corner_uvs;        /* face_start[num_faces] entries */
    /* Per level-L face: the control face it came from (materials and groups follow it). */
    uint32_t  *face_parent;       /* num_faces entries */
    uint32_t   num_extraordinary; /* EVs of the control mesh (level 0) */
    uint32_t   num_degenerate;    /* vertices whose n_L or n_S is the zero vector */
    uint32_t   num_cancelled;     /* n_B fallbacks to n_S, over all approaches */
} ss_shade_result;

/* Run the pipeline on mesh (which must have passed ss_mesh_validate; it is
 * not modified).  opts may be NULL (defaults).  *out must be zero-initialised
 * or freed; on failure it is left zeroed.  warnings (may be NULL) receive
 * notes such as the A3 auto level, degenerate normals and n_B fallbacks.
 * Errors (err names the option, vertex or face): SS_ERR_ARG for levels out
 * of 0..SS_MAX_LEVEL, K_n or K_w above L, p or a p_vertex value <= 0 or not
 * finite, unknown fields bits, A3 without separated EVs; SS_ERR_SCHEME when
 * the mesh does not suit the scheme; SS_ERR_NOMEM. */
ss_result ss_shade(const ss_mesh *mesh, const ss_shade_options *opts, ss_shade_result *out,
                   ss_warnings *warnings, ss_error *err);
void      ss_shade_result_free(ss_shade_result *r);

/* Building blocks, exposed for the renderer and the analysis code. */

/* Area-weighted vertex normals of topology t with points (3 doubles per
 * vertex): normalise(sum of the incident faces' Newell area vectors
 * 1/2 sum_i p_i x p_{i+1}).  normals: caller-allocated, 3 * t->num_vertices.
 * A vertex with a zero sum (unused) gets 0,0,0.  Returns that count. */
uint32_t ss_area_normals(const ss_topology *t, const double *points, double *normals);

/* Carry unit normals through a stencil table: dst row r = the average of its
 * source normals with the row's weights (linear then normalised, or the
 * spherical mean).  src: ss_stencils_num_src(s) * 3 doubles, dst:
 * ss_stencils_num_rows(s) * 3, caller-allocated, not overlapping.  A row averaging to the zero vector
 * gives 0,0,0. */
void ss_normals_apply(const ss_stencils *s, const double *src, double *dst,
                      ss_shade_average average, int threads);

#ifdef __cplusplus
}
#endif
#endif
