/* subshade/mesh.h - polygon meshes, their validation, and their topology.
 *
 * Ownership: every array in ss_mesh and ss_topology is heap memory owned by
 * the struct and released by ss_mesh_free / ss_topology_free.  Structs are
 * valid when zero-initialised (an empty mesh).
 */
#ifndef SUBSHADE_MESH_H
#define SUBSHADE_MESH_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sharpness at or above this is infinite (OpenSubdiv's Sdc::Crease::SHARPNESS_INFINITE). */
#define SS_INFINITELY_SHARP 10.0f

/* How semi-sharp edge sharpness decays from level to level (Sdc::Options::CreasingMethod):
 * uniform, each child edge s - 1; Chaikin, each child edge from 3/4 s + 1/4 of its
 * neighbour along the crease, minus 1. */
typedef enum ss_crease_method { SS_CREASE_UNIFORM = 0, SS_CREASE_CHAIKIN = 1 } ss_crease_method;

/* "t interpolateboundary 1/0/0 N" as OpenSubdiv's regression shapes read it. */
typedef enum ss_boundary_request {
    SS_BOUNDARY_REQUEST_NONE_GIVEN = 0,
    SS_BOUNDARY_REQUEST_NONE,            /* N = 0: VTX_BOUNDARY_NONE (not supported by subshade) */
    SS_BOUNDARY_REQUEST_EDGE_AND_CORNER, /* N = 1 (or no argument): SS_BOUNDARY_CORNER */
    SS_BOUNDARY_REQUEST_EDGE_ONLY        /* N = 2: SS_BOUNDARY_EDGE */
} ss_boundary_request;

/* A polygon mesh: positions plus faces as index lists.
 * Face f has corners face_verts[face_start[f] .. face_start[f+1]), listed
 * counter-clockwise seen from outside; edge i of face f runs from corner i to
 * corner i+1 (mod size). */
typedef struct ss_mesh {
    uint32_t  num_vertices;
    uint32_t  num_faces;
    double   *positions;        /* 3 * num_vertices, xyz interleaved */
    uint32_t *face_start;       /* num_faces + 1 offsets; face_start[0] == 0 */
    uint32_t *face_verts;       /* face_start[num_faces] vertex indices (0-based) */

    /* Optional data, NULL when absent.  Sharpness follows OpenSubdiv's Sdc: 0 is smooth,
       values in (0, 10) are semi-sharp (they decay by 1 per level), SS_INFINITELY_SHARP (10)
       and above are infinitely sharp. */
    float    *edge_sharpness;   /* per face corner: sharpness of the face edge starting at that
                                   corner (OBJ "fs"/"as" lines, "t crease", --sharpen-angle);
                                   both corners of an interior edge hold the same value */
    float    *vertex_sharpness; /* per vertex ("t corner") */
    uint32_t *face_line;        /* per face: 1-based source line, for messages (0 = unknown) */
    char     *source_name;      /* file name for messages, or NULL */

    /* Face-varying data, NULL when absent: per face corner an index into the value array
       (OBJ "f v/vt/vn"; PLY per-vertex u v / nx ny nz give corner c the index face_verts[c]).
       Every corner indexes a value when the array is present. */
    uint32_t  num_uvs;
    double   *uvs;              /* 2 * num_uvs texture coordinates (u, v) */
    uint32_t *corner_uvs;       /* per corner: index into uvs */
    uint32_t  num_normals;
    double   *normals;          /* 3 * num_normals authored normals, as read (not normalised) */
    uint32_t *corner_normals;   /* per corner: index into normals */

    /* Materials, groups and objects (OBJ "usemtl", "g", "o", "mtllib"); NULL when absent.
       Names are NUL-terminated strings owned by the mesh; a face's entry is SS_NONE when it
       comes before the first statement of its kind. */
    uint32_t  num_materials;
    char    **material_names;   /* num_materials strings (the "usemtl" argument) */
    uint32_t *face_material;    /* per face: index into material_names, or SS_NONE */
    uint32_t  num_groups;
    char    **group_names;      /* num_groups strings (the text after "g" as written) */
    uint32_t *face_group;       /* per face: index into group_names, or SS_NONE */
    uint32_t  num_objects;
    char    **object_names;     /* num_objects strings (the text after "o") */
    uint32_t *face_object;      /* per face: index into object_names, or SS_NONE */
    char     *material_library; /* the "mtllib" argument as written, or NULL */

    /* What the file asks for (OBJ "t creasemethod" / "t interpolateboundary"); zero: nothing. */
    ss_crease_method    crease_method;
    ss_boundary_request boundary_request;
    uint32_t            boundary_request_line; /* its source line (0 = none) */
} ss_mesh;

/* Allocate arrays for nv vertices, nf faces, nc corners (face_start[nf] = nc
 * is set; the rest is zero).  *m is overwritten without being freed: pass a
 * zero-initialised or freed mesh.  Fails with SS_ERR_LIMIT past SS_MAX_INDEX. */
ss_result ss_mesh_alloc(ss_mesh *m, uint32_t nv, uint32_t nf, uint32_t nc, ss_error *err);
void      ss_mesh_free(ss_mesh *m);
/* Deep copy; dst must be zero-initialised or freed. */
ss_result ss_mesh_copy(ss_mesh *dst, const ss_mesh *src, ss_error *err);

/* The built-in default mesh (used by `subshade demo`): a small closed mesh
 * with extraordinary vertices of valence 3, 5 and 6 (Catmull-Clark) and a
 * triangle-ringed pole of valence 6.  m must be zero-initialised or freed;
 * free with ss_mesh_free. */
ss_result ss_default_mesh(ss_mesh *m, ss_error *err);

/* Split every polygon of src into a fan of triangles from its first corner
 * (for Loop subdivision of meshes that are not all triangles; a fan of a
 * strongly non-convex polygon can fold, so prefer triangulating such input in
 * a modeller).  Positions, sharpness (new diagonals get 0), source lines,
 * the corners' uvs and normals and the faces' materials, groups and objects
 * are carried over.  dst must be zero-initialised or freed. */
ss_result ss_mesh_triangulate(ss_mesh *dst, const ss_mesh *src, ss_error *err);

/* Merge coincident vertices, for meshes exported split at UV seams or as separate patches:
 * vertices closer than tolerance times the bounding box diagonal become one (chains of close
 * vertices too), which takes the position and place of the lowest-numbered; the others are
 * removed and face_verts renumbered (vertex order otherwise kept).  Tolerance 0 merges equal
 * positions only.  Corner data (uvs, normals, edge sharpness) keep their values, so a seam stays
 * a seam in the texture coordinates and the authored normals; a merged vertex keeps the largest
 * vertex sharpness.  m must have passed ss_mesh_validate; validate the result again (welding
 * can make it non-manifold).  *merged (may be NULL) gets the number of vertices removed.
 * SS_ERR_TOPOLOGY (naming the face and its line) when two corners of one face would merge,
 * with m unchanged; SS_ERR_ARG for a negative or non-finite tolerance; SS_ERR_NOMEM. */
ss_result ss_mesh_weld(ss_mesh *m, double tolerance, uint32_t *merged, ss_error *err);
/* How many vertices ss_mesh_weld would remove, counting only vertices with mask[v] != 0
 * (mask may be NULL: all; the tolerance is relative to the whole mesh's box); SS_NONE when out
 * of memory. */
uint32_t ss_mesh_coincident(const ss_mesh *m, double tolerance, const uint8_t *mask);

/* ---- validation (cgltf_validate style: a separate step) -------------- */

typedef struct ss_validate_options {
    int fix_orientation; /* default 0: inconsistent orientation is an error; 1: flip faces
                            component by component so orientation agrees, with a warning: a
                            closed component is turned outward (positive enclosed volume), an
                            open one keeps the orientation most of its faces have; a
                            non-orientable component still fails */
    int split_nonmanifold; /* default 0: non-manifold edges and vertices are errors.  1: take them
                            as OpenSubdiv 3.5 does and make the mesh manifold: an edge with more
                            than two faces becomes infinitely sharp; every vertex whose faces
                            form several fans (joined across edges with two faces), or that has
                            a non-manifold edge, becomes one vertex per fan - the fan with the
                            first corner (in corner order) keeps the index, the others are
                            appended after the last vertex in the order of their fans' first
                            corners, with the same position, vertex sharpness and data - and
                            all its copies become infinitely sharp corners, as OpenSubdiv
                            sharpens them; except on a fin's line (exactly two non-manifold
                            edges, no boundary edge, more faces than edges) where OpenSubdiv
                            keeps the crease rule: the copies then have those two edges as
                            their open ends, which are infinitely sharp.  Refined and limit
                            positions are then OpenSubdiv's, with one coincident vertex per
                            fan where OpenSubdiv has one.  Refused (SS_ERR_UNSUPPORTED, naming
                            the vertex): a fin's line with semi-sharp edges at it, or whose
                            fans do not each run from one of its two edges to the other.
                            m->edge_sharpness and m->vertex_sharpness are allocated when
                            needed; corner-indexed data (UVs, normals) is unchanged. */
} ss_validate_options;

/* Check a mesh before topology is built.  Fatal (returns an error naming the
 * face, edge or vertex): empty mesh, face with fewer than 3 corners or more
 * than SS_MAX_FACE_SIZE, index out of range (a vertex, or a texture
 * coordinate where corner_uvs is given), a vertex repeated within a face,
 * non-finite or absurd (|x| > 1e15) coordinates, an edge used by more than two
 * faces and a non-manifold vertex (its faces form two or more fans) unless
 * split_nonmanifold, an edge used twice in the same direction (inconsistent
 * orientation, unless fix_orientation; faces are flipped across edges with
 * two faces only, before any split).  Warnings (w may be NULL): unused
 * vertices (kept), the split.  opts may be NULL (defaults).  May modify m
 * only when fix_orientation or split_nonmanifold is set.  A mesh that passes
 * is manifold: every ss_topology has one fan per vertex, so the ring order
 * below holds at every vertex. */
ss_result ss_mesh_validate(ss_mesh *m, const ss_validate_options *opts,
                           ss_warnings *w, ss_error *err);

/* ---- topology ---------------------------------------------------------- */

/* Vertex flags. */
enum {
    SS_VFLAG_BOUNDARY      = 1u << 0, /* on an open boundary */
    SS_VFLAG_CORNER        = 1u << 1, /* boundary vertex with exactly one face */
    SS_VFLAG_EXTRAORDINARY = 1u << 2, /* valence irregular for the scheme (see ss_topology_mark_extraordinary) */
    SS_VFLAG_UNUSED        = 1u << 3  /* no face uses it */
};

/* Edges, ordered vertex rings and flags, built once from a validated mesh.
 *
 * Ring order (as OpenSubdiv's Vtr): around vertex v the k edges and the faces
 * are listed counter-clockwise; ring edge i is the edge leaving v along face
 * i's winding (v -> next corner of face i), and face i lies between ring edges
 * i and i+1.  Interior vertex: k faces.  Boundary vertex: k-1 faces, ring edge
 * 0 is the leading boundary edge, ring edge k-1 the trailing one, and face
 * slot k-1 holds SS_NONE.  A non-manifold vertex (several fans, or an edge
 * with more than two faces) has no ring: ss_topology_build refuses it, and
 * ss_mesh_validate with split_nonmanifold gives each fan its own vertex,
 * whose ring is that fan's in the order above (a fan cut open at a
 * non-manifold edge is a boundary vertex whose leading and trailing edges
 * are the cut, infinitely sharp).
 *
 * A refiner's last level built with faces_only_last_level (refine.h) holds
 * only the counts, face_start, face_verts, vert_flags and the all_* flags:
 * num_edges is 0 and the edge and ring arrays are NULL. */
typedef struct ss_topology {
    uint32_t  num_vertices, num_faces, num_edges;
    uint32_t *face_start;     /* num_faces + 1 (copy of the mesh's) */
    uint32_t *face_verts;     /* face_start[num_faces] (copy of the mesh's) */
    uint32_t *face_edges;     /* per corner: edge from corner i to corner i+1 */
    uint32_t *edge_verts;     /* 2 * num_edges: the two end vertices (in no particular order) */
    uint32_t *edge_faces;     /* 2 * num_edges: side 0 is the face that runs edge_verts[0] ->
                                 edge_verts[1] along its winding, side 1 the face running back;
                                 SS_NONE where the edge is on the boundary */
    uint32_t *vert_start;     /* num_vertices + 1 offsets into the ring arrays */
    uint32_t *vert_edges;     /* ring edges, vert_start[num_vertices] entries */
    uint32_t *vert_faces;     /* ring faces, same offsets; SS_NONE in a boundary's last slot */
    uint16_t *vert_in_face;   /* for ring face i: the corner index of v in that face */
    uint8_t  *vert_flags;     /* SS_VFLAG_* */
    uint32_t *edge_corners;   /* 2 * num_edges: per side of an edge (as edge_faces), the corner
                                 (index into face_verts) of that face's half-edge, SS_NONE on
                                 the boundary; may be NULL (refined levels), then refinement
                                 derives it from face_edges */
    int       all_quads;      /* every face has 4 corners */
    int       all_triangles;  /* every face has 3 corners */

    /* Sharpness carried to this level (OpenSubdiv's Sdc: semi-sharp values decay by 1 per
       level, by crease_method); NULL where the level has none left, and on a faces-only level
       (its limit reads the parent's).  Level 0 takes the mesh's tags (boundary edges count as
       infinitely sharp wherever they are read). */
    float    *edge_sharpness;   /* per edge */
    float    *vertex_sharpness; /* per vertex */
    ss_crease_method crease_method;
} ss_topology;

/* Build topology from a mesh that passed ss_mesh_validate, with its edge and
 * vertex sharpness and creasing method.  Returns SS_ERR_TOPOLOGY (naming the
 * place) if the mesh is not manifold or not consistently oriented (split a
 * non-manifold mesh first: ss_validate_options.split_nonmanifold).  t must
 * be zero-initialised or freed. */
ss_result ss_topology_build(ss_topology *t, const ss_mesh *m, ss_error *err);
void      ss_topology_free(ss_topology *t);

/* Set or clear SS_VFLAG_EXTRAORDINARY for the scheme (a no-op on a level
 * without rings, a refiner's faces-only last level, whose flags were set for
 * the refiner's scheme when it was built): interior valence other
 * than 4 (Catmull-Clark) or 6 (Loop); boundary valence other than 3
 * (Catmull-Clark) or 4 (Loop); corners (one face) are never extraordinary. */
void ss_topology_mark_extraordinary(ss_topology *t, ss_scheme scheme);

/* Number of edges at v (its valence). */
static inline uint32_t ss_valence(const ss_topology *t, uint32_t v)
{
    return t->vert_start[v + 1] - t->vert_start[v];
}
/* Other end of edge e seen from v. */
static inline uint32_t ss_edge_other(const ss_topology *t, uint32_t e, uint32_t v)
{
    return t->edge_verts[2 * e] == v ? t->edge_verts[2 * e + 1] : t->edge_verts[2 * e];
}

/* ---- sharpness ----------------------------------------------------------
 * The functions below take a topology t built by ss_topology_build from the
 * mesh m itself (level 0: its edge_corners map edges to m's corners). */

/* OpenSubdiv's vertex rules (Sdc::Crease::Rule). */
typedef enum ss_vertex_rule { SS_RULE_SMOOTH = 0, SS_RULE_DART, SS_RULE_CREASE, SS_RULE_CORNER } ss_vertex_rule;

/* The tagged sharpness of edge e (the larger of its two corners' values; 0
 * without m->edge_sharpness).  Boundary edges are not sharpened here. */
float ss_edge_sharpness(const ss_topology *t, const ss_mesh *m, uint32_t e);

/* The rule OpenSubdiv applies at vertex v of level 0: boundary edges count
 * as infinitely sharp, a boundary vertex with one face is an infinitely sharp
 * corner under SS_BOUNDARY_CORNER; then a sharp vertex or more than two sharp
 * edges is a corner, two a crease, one a dart, none smooth.  Unused: smooth. */
ss_vertex_rule ss_vertex_rule_at(const ss_topology *t, const ss_mesh *m, ss_boundary boundary, uint32_t v);

/* Mark every interior edge whose dihedral angle (between the two faces'
 * Newell normals) exceeds `degrees` as infinitely sharp, keeping larger tags
 * (for CAD meshes without tags).  Allocates m->edge_sharpness when absent.
 * *marked (may be NULL) receives the number of edges marked.  Fails with
 * SS_ERR_ARG for degrees outside [0, 180], SS_ERR_NOMEM. */
ss_result ss_mesh_sharpen_angle(ss_mesh *m, const ss_topology *t, double degrees, uint32_t *marked,
                                ss_error *err);

/* Drop all sharpness: frees edge_sharpness and vertex_sharpness and resets
 * crease_method (the boundary request stays). */
void ss_mesh_drop_sharpness(ss_mesh *m);

#ifdef __cplusplus
}
#endif
#endif
