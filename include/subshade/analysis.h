/* subshade/analysis.h - the eigenstructure behind the paper's Theorem 1
 * (its Figure 2), the univariate blending profiles (its Figure 3), simple
 * plots of both, and a measured smoothness of every normal field around
 * extraordinary points.
 *
 * Theorem 1 (Bakker, Barendrecht, Kosinka): with lambda the subdominant
 * eigenvalue (multiplicity 2) and mu the next one of the local subdivision
 * matrix, the blended normal field n_B = (1 - b^p) n_L + b^p n_S is C1 at an
 * extraordinary point when mu^(p+1) < lambda^2.  The matrices here are
 * assembled from the library's own refinement stencils (ss_refiner_build on
 * a small star-shaped mesh), never from closed forms, so the analysis checks
 * the masks the library really uses.
 */
#ifndef SUBSHADE_ANALYSIS_H
#define SUBSHADE_ANALYSIS_H

#include "refine.h"
#include "shade.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest valence the analysis accepts (a bigger one is refused with
 * SS_ERR_LIMIT before anything is allocated). */
#define SS_EIGEN_MAX_VALENCE      1000u
/* SS_EIGEN_FULL decomposes the whole (6n+1)^2 or (3n+1)^2 matrix with
 * LAPACK dgeev, up to this valence (its memory and O(n^3) time grow fast). */
#define SS_EIGEN_FULL_MAX_VALENCE 200u
/* SS_EIGEN_AUTO uses the whole matrix up to this valence and above it the
 * block-circulant structure (one small block per rotational Fourier mode
 * and ring), which gives the same spectrum in O(n) memory and time. */
#define SS_EIGEN_AUTO_FULL_VALENCE 64u

/* ---- the star mesh: an extraordinary vertex and its rings ------------- */

/* Slots per sector of the two-ring: Catmull-Clark 6, Loop 3. */
uint32_t ss_eigen_slots(ss_scheme scheme);
/* Points of the two-ring: Catmull-Clark 6n+1, Loop 3n+1. */
uint32_t ss_eigen_size(ss_scheme scheme, uint32_t valence);

/* Build a planar star mesh: vertex 0 of valence `valence` at the origin,
 * surrounded by `rings` rings of faces (quads for Catmull-Clark, triangles
 * for Loop), every other interior vertex regular.  Sector k lies between
 * the rays at angles 2 pi k/n and 2 pi (k+1)/n; its grid point (i, j) sits
 * at i e_k + j e_(k+1).  rings: 3..16 (0 means 4).  z is 0 everywhere (the
 * caller may displace points).  m must be zero-initialised or freed; it is
 * validated before return.
 *
 * slot_vertex (may be NULL) receives ss_eigen_size() vertex indices: the
 * two-ring in matrix order - entry 0 the centre, entry 1 + k*slots + s slot
 * s of sector k, where the slots in grid coordinates (i, j) are
 *   Catmull-Clark: (1,0) (1,1) (2,0) (2,1) (2,2) (1,2)
 *   Loop:          (1,0) (2,0) (1,1)
 * The first slot(s) - (1,0) and for Catmull-Clark (1,1) - form the one-ring. */
ss_result ss_eigen_star_mesh(ss_mesh *m, ss_scheme scheme, uint32_t valence, uint32_t rings,
                             uint32_t *slot_vertex, ss_error *err);

/* ---- the local subdivision matrix and its spectrum ------------------- */

typedef enum ss_eigen_method {
    SS_EIGEN_AUTO = 0,    /* full up to SS_EIGEN_AUTO_FULL_VALENCE, else Fourier blocks */
    SS_EIGEN_FULL = 1,    /* dgeev on the whole matrix, with left and right eigenvectors */
    SS_EIGEN_FOURIER = 2  /* dgeev on one block per rotational mode and ring */
} ss_eigen_method;

typedef struct ss_eigen_options {
    ss_eigen_method method; /* default SS_EIGEN_AUTO; FULL is refused above SS_EIGEN_FULL_MAX_VALENCE */
    uint32_t rings;         /* rings of the star mesh, default 0 = 4 (3..16) */
    ss_boundary boundary;   /* boundary rule of the star mesh, default SS_BOUNDARY_CORNER
                               (the two-ring never sees the boundary) */
    /* Vertex rule of the centre (sharp features, OpenSubdiv's rules), default SS_RULE_SMOOTH:
     *   SS_RULE_DART    a valence-n vertex with one infinitely sharp edge, the crease running
     *                   on through the neighbour (ray 0 of the star tagged to its end): the
     *                   whole (6n+1) or (3n+1) two-ring;
     *   SS_RULE_CREASE  one sector of `valence` = k faces (1 ..
     *                   SS_EIGEN_FULL_MAX_VALENCE) between two infinitely sharp rays, the
     *                   crease vertex rule 1/8 6/8 1/8 at the centre: the sector's two-ring,
     *                   6k+3 (Catmull-Clark) or 3k+3 (Loop) points (sector slots of the star,
     *                   then slots (1,0) and (2,0) of the closing ray), the same as a boundary
     *                   vertex with k faces;
     *   SS_RULE_CORNER  the same sector with the centre infinitely sharp (it stays put).
     * Sharp neighbourhoods have no rotational symmetry: always the full matrix (method FULL
     * or AUTO; FOURIER is refused), modes are -1 and rings 0. */
    ss_vertex_rule rule;
} ss_eigen_options;

typedef struct ss_eigenvalue {
    double re, im; /* the eigenvalue (im is 0 up to rounding for both schemes) */
    int mode;      /* rotational Fourier mode 0..n/2 of its eigenvector; -1 when the
                      eigenvector mixes modes (an eigenvalue shared by several modes) */
    int ring;      /* 1: its eigenvector reaches the centre and one-ring block;
                      2: it lives on the outer ring only (the block S22 of
                      S = [S11 0; S21 S22]).  FOURIER reports the block exactly;
                      FULL infers it from the right eigenvector, so an eigenvalue
                      both blocks share (Catmull-Clark's 1/8) may show 1 there */
} ss_eigenvalue;

typedef struct ss_eigen_result {
    ss_scheme scheme;
    uint32_t  valence;        /* as asked: the valence, or k for a crease or corner sector */
    uint32_t  size;           /* 6n+1 or 3n+1 */
    ss_eigen_method method;   /* FULL or FOURIER: what was used */
    double   *matrix;         /* size*size, row-major, S[r*size + c] = weight of parent slot c
                                 in child slot r (slot order as ss_eigen_star_mesh); NULL for FOURIER */
    ss_eigenvalue *values;    /* size entries, sorted by modulus, largest first */
    double   *left_dominant;  /* size entries: left eigenvector for eigenvalue 1 scaled to sum 1
                                 (the limit position mask); NULL for FOURIER */
    ss_vertex_rule rule;      /* the options' rule */
    double    lambda;         /* subdominant eigenvalue */
    double    lambda2;        /* the second eigenvalue of the tangent plane: lambda for the
                                 smooth rule (multiplicity 2); for the sharp rules the second
                                 largest below 1 counting multiplicity (a crease sector of k
                                 faces: 1/2 from the crease curve and the cross-crease value) */
    uint32_t  lambda_multiplicity;
    int       lambda_index;   /* first of its entries in values */
    int       lambda_mode, lambda_ring; /* shared by its copies; mode -1 / ring 0 when mixed */
    double    mu;             /* next distinct eigenvalue (by modulus) below lambda; for the
                                 sharp rules the third largest below 1 counting multiplicity
                                 (lambda2 and mu of a sharp rule are moduli: a dart's may be a
                                 complex pair) */
    uint32_t  mu_multiplicity;
    int       mu_index;
    int       mu_mode, mu_ring;
    double    max_outside;    /* largest |weight| a child two-ring row puts outside the
                                 parent two-ring (0 for a correct rule set) */
} ss_eigen_result;

/* Assemble the local subdivision matrix of the two-ring of a valence-n
 * vertex from the library's own refinement stencils and decompose it.
 * valence: 3..SS_EIGEN_MAX_VALENCE (SS_ERR_ARG below 3, SS_ERR_LIMIT above);
 * with opts->rule crease or corner it is the sector's face count k, 1..
 * SS_EIGEN_FULL_MAX_VALENCE, and a dart's valence is at most that too.
 * opts may be NULL.  res must be zero-initialised or freed; all its arrays
 * are malloc'd and released by ss_eigen_free.  Fails with SS_ERR_SCHEME if a
 * child row reaches outside the parent two-ring. */
ss_result ss_eigen_analyze(ss_eigen_result *res, ss_scheme scheme, uint32_t valence,
                           const ss_eigen_options *opts, ss_error *err);
void      ss_eigen_free(ss_eigen_result *res);

/* Theorem 1's ratio mu^(p+1) / lambda^2 (the condition holds when < 1).  For the
 * sharp rules pass lambda2: the shape operator of the level-l rings grows as
 * (mu / lambda2^2)^l in the tangent direction scaled by lambda2 <= lambda, so n_L
 * is C1 there without blending when mu <= lambda2^2 (ratio at p = 0 at most 1),
 * and the vertex is extraordinary for the blend (needs b = 1) when mu > lambda2^2. */
double ss_eigen_ratio(double lambda, double mu, double p);
/* p_crit = 2 ln(lambda) / ln(mu) - 1: the ratio is < 1 exactly for p > p_crit
 * (0 < mu < lambda < 1); clamped to 0 when every p > 0 works (mu <= lambda^2).
 * Returns NAN outside that range. */
double ss_eigen_p_crit(double lambda, double mu);

/* Closed forms, for tests and comparisons only (the analysis never uses
 * them): Stam's subdominant eigenvalue of Catmull-Clark for rotational mode
 * k, (5 + cos(2 pi k/n) + cos(pi k/n) sqrt(2 (9 + cos(2 pi k/n)))) / 16, and
 * Loop's 3/8 + cos(2 pi k/n)/4.  k = 1 gives lambda. */
double ss_eigen_closed_form(ss_scheme scheme, uint32_t valence, uint32_t k);

/* ---- Figure 3: univariate blending profiles --------------------------- */

typedef enum ss_profile_kind {
    SS_PROFILE_A3 = 0, /* control values 0..0, 1/w, 0..0 (w = 2/3, the cubic B-spline's limit weight) */
    SS_PROFILE_A4 = 1  /* control values 0..0, 1, 1, 1, 0..0 */
} ss_profile_kind;

/* The uniform cubic B-spline with the profile's control values at the
 * integers (the middle one at 0), clamped to [0, 1], raised to p > 0.
 * Both equal 1 at x = 0 with zero slope; A3 vanishes for |x| >= 2, A4 for
 * |x| >= 3. */
double ss_profile_eval(ss_profile_kind kind, double p, double x);
/* Control value at integer i (i.e. before smoothing). */
double ss_profile_control(ss_profile_kind kind, int i);

/* ---- plots: SVG and PNG --------------------------------------------- */

#define SS_PLOT_MAX_SERIES 16
#define SS_PLOT_MAX_PANELS 2

typedef struct ss_plot_series {
    const double *x, *y;  /* count points each (caller-owned, must outlive the write) */
    uint32_t count;
    uint32_t rgb;         /* colour 0xRRGGBB */
    double   width;       /* line width in pixels, 0 = 2 */
    int      dashed;      /* 0 solid, 1 dashed */
    int      markers;     /* 1: draw a dot at every point */
    const char *label;    /* legend text, NULL = not in the legend */
} ss_plot_series;

typedef struct ss_plot_panel {
    const char *title;    /* may be NULL */
    const char *xlabel, *ylabel; /* may be NULL */
    double xmin, xmax, ymin, ymax; /* axis ranges; xmin == xmax (e.g. all 0) = automatic */
    double hline;         /* draw a grey horizontal reference line at this y ... */
    int    has_hline;     /* ... when non-zero */
    const char *hline_label; /* may be NULL */
    int    legend;        /* legend corner inside the axes: 0 top right (default), 1 bottom
                             right, 2 top left, 3 bottom left */
    uint32_t num_series;
    ss_plot_series series[SS_PLOT_MAX_SERIES];
} ss_plot_panel;

typedef struct ss_plot {
    uint32_t width, height;   /* pixels, 0 = 1000 x 450 */
    uint32_t num_panels;      /* 1..SS_PLOT_MAX_PANELS, side by side */
    ss_plot_panel panel[SS_PLOT_MAX_PANELS];
} ss_plot;

/* Write the plot as SVG text or as an RGB PNG (chosen by the path's
 * extension, ".svg" or ".png", case-insensitive; anything else is
 * SS_ERR_ARG).  The file is written to a temporary name and renamed, so it
 * is never left half-written.  PNG text uses FreeType with the DejaVu Sans
 * font when it is installed; without the font the PNG has no text (a
 * warning is added to w, which may be NULL). */
ss_result ss_plot_write(const ss_plot *plot, const char *path, ss_warnings *w, ss_error *err);

/* ---- measured smoothness of normal fields ----------------------------- */

/* The normal fields measured, in this order. */
typedef enum ss_smooth_field {
    SS_SMOOTH_NL = 0,  /* limit normals n_L */
    SS_SMOOTH_NS = 1,  /* subdivided normals n_S */
    SS_SMOOTH_A1 = 2,  /* blended normals n_B of A1 .. A4 */
    SS_SMOOTH_A2 = 3,
    SS_SMOOTH_A3 = 4,
    SS_SMOOTH_A4 = 5,
    SS_SMOOTH_NUM_FIELDS = 6
} ss_smooth_field;

/* "n_L", "n_S", "A1" .. "A4". */
const char *ss_smooth_field_name(ss_smooth_field f);

typedef struct ss_smooth_options {
    ss_shade_options shade; /* every shading option; `levels` is ignored (each level from..to
                               is shaded in turn) and `fields` too (every field is measured);
                               a progress callback is called for each level's run in turn;
                               default zero = the shading defaults */
    int      from;          /* first level, default 0 = 3; 1..SS_MAX_LEVEL-1 */
    int      to;            /* last level, default 0 = 7; from+1..SS_MAX_LEVEL */
    double   tol;           /* growth factor above 1 + tol at the last level flags a field as
                               not C1; default 0 = 0.05 */
    uint64_t max_bytes;     /* default 0 = no limit; else `to` is lowered (with a warning) to
                               the deepest level whose estimated memory fits */
    uint64_t max_faces;     /* default 0 = no limit; else `to` is lowered likewise to the deepest
                               level with at most this many faces */
} ss_smooth_options;

/* One extraordinary point (the limit of control vertex `vertex`). */
typedef struct ss_smooth_point {
    uint32_t vertex;        /* control-mesh vertex index (the same index at every level) */
    uint32_t valence;
    int      boundary;      /* 1: a boundary EV (no eigen comparison: lambda etc. are NAN) */
    uint32_t sectors;       /* sectors its level-`to` ring splits into along edges still sharp
                               there (boundary aside); 1 when none splits it.  D is measured
                               within faces, so never across a sharp edge: with the shading's
                               per-sector fields (ss_shade_result corner_sector) every sector
                               uses its own values; without them the point's one value is
                               measured in the sector it fits best.  The eigen prediction
                               (lambda, mu) is the smooth rule's of the valence either way */
    double   lambda, mu;    /* of the valence's interior two-ring matrix (ss_eigen_analyze) */
    double   expected;      /* mu / lambda^2: the predicted growth factor of n_L */
    /* Per field f and level l (index l - from): the discrete normal derivative
     * D_l = max over the level-l one-ring neighbours j of angle(N_v, N_j) / |P_v - P_j|
     * (radians per unit length, limit positions P), and growth[f][i] = D_i / D_(i-1)
     * (growth[f][0] is NAN). */
    double   deriv[SS_SMOOTH_NUM_FIELDS][SS_MAX_LEVEL + 1];
    double   growth[SS_SMOOTH_NUM_FIELDS][SS_MAX_LEVEL + 1];
    int      not_c1[SS_SMOOTH_NUM_FIELDS]; /* growth at the last level > 1 + tol */
    int      rising[SS_SMOOTH_NUM_FIELDS]; /* the growth factor still rises at the last level
                                              (by more than 0.5%): not yet at its limit rate */
    int      falling[SS_SMOOTH_NUM_FIELDS]; /* it falls by more than 0.5% at the last level: a
                                               flagged field may settle at <= 1 deeper */
    /* Eigenvalue the last growth factor implies (factor * lambda^2) and the
     * nearest eigenvalue of the matrix: when the field grows but not at the
     * mu/lambda^2 rate, other_mode says which mode governs it (-1 mixed). */
    double   implied[SS_SMOOTH_NUM_FIELDS];
    double   nearest[SS_SMOOTH_NUM_FIELDS];
    int      nearest_mode[SS_SMOOTH_NUM_FIELDS];
    int      other_eigenvalue[SS_SMOOTH_NUM_FIELDS]; /* 1: n_L, or a field that grows, settled
                                                        (neither rising nor falling, at least three
                                                        levels) at a rate whose eigenvalue is not
                                                        mu: a symmetric mesh hides the mu mode */
} ss_smooth_point;

typedef struct ss_smooth_result {
    int      from, to;        /* the levels measured (to may be lowered, see max_bytes) */
    double   tol;
    ss_scheme scheme;
    int      have[SS_SMOOTH_NUM_FIELDS]; /* 0: field not computed (e.g. A3 needs separated EVs) */
    uint32_t num_points;
    ss_smooth_point *points;  /* malloc'd, num_points entries, control vertex order */
} ss_smooth_result;

/* Measure every field around every extraordinary point of mesh (which must
 * have passed ss_mesh_validate): shade it at each level from..to with
 * ss_shade and take D_l and the growth factors.  A mesh without
 * extraordinary vertices is not an error: num_points is 0.  opts may be
 * NULL.  res must be zero-initialised or freed (ss_smooth_free).  Warnings
 * (w may be NULL): a field that could not be computed and why, a lowered
 * `to`. */
ss_result ss_smooth_measure(const ss_mesh *mesh, const ss_smooth_options *opts,
                            ss_smooth_result *res, ss_warnings *w, ss_error *err);
void      ss_smooth_free(ss_smooth_result *res);

#ifdef __cplusplus
}
#endif
#endif
