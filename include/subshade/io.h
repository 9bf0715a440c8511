/* subshade/io.h - reading OBJ, PLY and OFF meshes; writing OBJ, PLY and glTF 2.0.
 *
 * Readers fill a caller-provided ss_mesh (zero-initialised or freed before
 * the call; on failure it is left empty and nothing needs freeing).  Every
 * parse error is SS_ERR_PARSE (or SS_ERR_LIMIT for counts past the limits
 * in core.h, SS_ERR_NOMEM, SS_ERR_IO) with a message "NAME:LINE: ..." - for
 * binary PLY "NAME: byte OFFSET: ...".  Readers check syntax and limits and
 * record mesh->face_line and mesh->source_name; they do not check topology:
 * run ss_mesh_validate (mesh.h) on the result.
 *
 * What is read:
 *   OBJ  "v x y z [more numbers ignored]"; "f" with a, a/b, a//c, a/b/c,
 *        1-based or negative (relative) indices, any number of corners;
 *        "vt u [v [w]]" and the b of "f a/b[/c]" (1-based, negative
 *        relative to the vt lines so far, 0-based after "OFF 0") become
 *        mesh->uvs / corner_uvs when any face names a vt; an index past the
 *        vt lines is an error naming the line, a face naming vt at some
 *        corners only is an error, faces without vt in a mesh whose other
 *        faces have them get one extra value (0, 0) with a warning (as
 *        Blender's importer does); with no face naming one, vt lines are dropped.
 *        vp s l p and comments are ignored; other statements are ignored
 *        with a warning.  Kept: "vn x y z" with the normal index of a//c and
 *        a/b/c (relative ones too) as mesh->normals / corner_normals (an
 *        index past the vn lines is an error naming the face's line; when some
 *        corners name no normal, the normals are dropped with a warning);
 *        "usemtl", "g" and "o" (the rest of the line; "g" alone is the
 *        default group, SS_NONE) as name tables with per-face indices, and
 *        "mtllib" (the last one).  CRLF, a UTF-8 byte-order
 *        mark and backslash line continuation are accepted.
 *        A first line "OFF 0" (the ssss viewer's dialect) makes face indices
 *        0-based ("OFF 1": 1-based); elsewhere "OFF" is an unknown statement.
 *        Sharpness (kept in mesh->edge_sharpness / vertex_sharpness):
 *          "t crease 2/1/0 v0 v1 s"          edge sharpness (0-based vertices,
 *                                             as OpenSubdiv's shape files;
 *                                             2K/1/0 or 2K/K/0: K vertex pairs
 *                                             with one value or one per pair)
 *          "t corner N/1/0 v.. s" or "N/N/0"  vertex sharpness
 *          "t creasemethod 0/0/1 chaikin|normal"  mesh->crease_method
 *          "t interpolateboundary 1/0/0 N"    mesh->boundary_request: N = 0 none,
 *                                             1 edge and corner, 2 edge only (as
 *                                             OpenSubdiv's regression shapes)
 *          "fs s0 .. s(k-1)"  the next face's edges, read as the ssss viewer
 *                             reads them: value j of a face v0..v(k-1) belongs
 *                             to the edge (v[j-2], v[j-1]), indices mod k (its
 *                             walk starts at the face's last half-edge)
 *          "as N s0 .. s(k-1)"  the same values for the next N faces
 *        Faces not covered get 0; an edge given two values (by its two faces,
 *        or a line and a tag) takes the larger on both sides.  A line with
 *        fewer values than its face has corners leaves the other edges at 0,
 *        extra values wrap round; both with a warning.  Values beyond float
 *        range are infinitely sharp (SS_INFINITELY_SHARP), with a warning.
 *        Other "t" tags are ignored with a warning naming them.
 *        Errors: a negative or non-finite value, more sharpness lines than
 *        faces, a crease on a pair of vertices that is not an edge, bad
 *        creasemethod / interpolateboundary arguments.
 *   PLY  ascii, binary_little_endian, binary_big_endian; element "vertex"
 *        with scalar x y z of any numeric type; element "face" with a list
 *        "vertex_indices" or "vertex_index" of any count/index types; vertex
 *        texture coordinates "s t", "u v" or "texture_u texture_v" (both
 *        given) become mesh->uvs with corner_uvs[c] = face_verts[c]; scalar
 *        nx ny nz (all three) become mesh->normals with corner_normals
 *        equal to face_verts; other elements and properties are skipped.  Header counts are checked
 *        against the file size before anything is allocated.
 *   OFF  "OFF" (also COFF, NOFF, CNOFF, STOFF: the extra per-vertex numbers
 *        are ignored), counts "nv nf [ne]" on the header line or the next,
 *        '#' comments, face lines "k i0 .. i(k-1) [colour ignored]" with
 *        0-based indices.  A file without the OFF keyword that starts with
 *        the counts is accepted.
 *
 * Numbers: non-finite values and coordinates with |x| > 1e15 are parse
 * errors (the same bound as ss_mesh_validate).  Decimal numbers read to
 * exactly the double strtod gives.  A float PLY property holds the nearest
 * float also in ascii files.
 *
 * face_line: the 1-based line of each face's statement (OBJ, OFF, ascii
 * PLY); 0 for binary PLY.  Faces with fewer than 3 corners and indices past
 * the vertex count are kept so that ss_mesh_validate reports them by face
 * and line; OBJ index 0, relative indices before the first vertex and faces
 * past SS_MAX_FACE_SIZE corners are reader errors.  SS_ERR_UNSUPPORTED:
 * binary OFF, 4-D and n-D OFF.
 */
#ifndef SUBSHADE_IO_H
#define SUBSHADE_IO_H

#include "mesh.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Readers over a memory buffer of len bytes (need not be NUL-terminated;
 * never read past len).  name is used in messages and copied into
 * out->source_name; it may be NULL ("<memory>").  w (may be NULL)
 * receives warnings such as ignored statements. */
ss_result ss_read_obj_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err);
ss_result ss_read_ply_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err);
ss_result ss_read_off_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                             ss_warnings *w, ss_error *err);

/* Pick a reader: content starting with "ply" + newline is PLY whatever the
 * name; otherwise the extension of name (.obj .ply .off, any case); with
 * another or no extension, content starting with an OFF keyword is OFF and
 * anything else OBJ.  Content recognisable as another format (UTF-16 text,
 * STL, glTF/GLB, FBX, COLLADA, gzip or zip) is refused first with
 * SS_ERR_UNSUPPORTED naming the format. */
ss_result ss_read_mesh_memory(const char *buf, size_t len, const char *name, ss_mesh *out,
                              ss_warnings *w, ss_error *err);

/* Read a whole file and dispatch as ss_read_mesh_memory (name = path).
 * SS_ERR_IO names the path and the system's reason. */
ss_result ss_read_mesh(const char *path, ss_mesh *out, ss_warnings *w, ss_error *err);
/* As ss_read_mesh, holding at most max_bytes of file (0: no limit): a
 * larger regular file is refused before it is read, a pipe or device once
 * that much has arrived (SS_ERR_LIMIT naming the path). */
ss_result ss_read_mesh_limited(const char *path, uint64_t max_bytes, ss_mesh *out, ss_warnings *w,
                               ss_error *err);

/* ---- writing ----------------------------------------------------------- */

/* An extra per-vertex property written to PLY (ignored by OBJ): value of
 * vertex v is data[v * stride] (or data_f32[v * stride]).  Exactly one of
 * data / data_f32 is non-NULL.  name must be a PLY identifier (letters,
 * digits, '_', '.', '-') other than x y z nx ny nz. */
typedef struct ss_vertex_property {
    const char   *name;
    const double *data;     /* double values, or NULL */
    const float  *data_f32; /* float values, or NULL */
    size_t        stride;   /* in elements; 0 means 1 (packed) */
} ss_vertex_property;

/* What to write: all pointers belong to the caller and are only read. */
typedef struct ss_write_mesh {
    uint32_t        num_vertices;
    const double   *positions;      /* 3 * num_vertices, xyz interleaved; required */
    const double   *normals;        /* 3 * num_vertices or NULL: OBJ "vn" + "f i//i", PLY nx ny nz */
    uint32_t        num_faces;
    const uint32_t *face_start;     /* num_faces + 1 offsets (as ss_mesh) */
    const uint32_t *face_verts;     /* face_start[num_faces] 0-based vertex indices */
    size_t          num_properties; /* entries in properties (0 when NULL) */
    const ss_vertex_property *properties;

    /* Per-corner normals (split normals where sharp edges separate sectors, or authored ones):
       when corner_normals is given, normals holds 3 * num_normals values and corner c of
       face_verts uses normals[3 * corner_normals[c]]; OBJ writes one "vn" per entry and
       "f v//vn", PLY writes one vertex per distinct (vertex, normal, uv) of the corners with a
       uint "vertex_index" property naming the unsplit vertex.  NULL: normals are per vertex. */
    uint32_t        num_normals;
    const uint32_t *corner_normals;
    /* Properties indexed like normals (per sector: a blend weight on each side of a crease)
       rather than per vertex; their data has num_normals entries.  Requires corner_normals. */
    size_t          num_normal_properties;
    const ss_vertex_property *normal_properties;

    /* Texture coordinates, face-varying: corner c uses uvs[2 * corner_uvs[c]].  OBJ "vt" and
       "f v/vt/vn", PLY "s t" on the split vertices.  NULL when absent. */
    uint32_t        num_uvs;
    const double   *uvs;            /* 2 * num_uvs */
    const uint32_t *corner_uvs;

    /* Materials and groups, as ss_mesh holds them (OBJ "mtllib", "usemtl", "g", "o"; PLY has no
       place for them).  Per-face arrays may be NULL; entries SS_NONE for none. */
    const char         *material_library;
    uint32_t            num_materials;
    const char * const *material_names;
    const uint32_t     *face_material;
    uint32_t            num_groups;
    const char * const *group_names;
    const uint32_t     *face_group;
    uint32_t            num_objects;
    const char * const *object_names;
    const uint32_t     *face_object;
} ss_write_mesh;

/* Valid when zero-initialised. */
typedef struct ss_write_options {
    int ascii;            /* default 0: PLY binary_little_endian; 1: PLY ascii (OBJ is always text) */
    int double_precision; /* default 0: PLY float32 values; 1: float64.  OBJ prints %.17g,
                             which round-trips every double exactly */
    int precision;        /* default 0: OBJ %.17g, ascii PLY %.9g (float) / %.17g (double), each
                             reading back exactly; 1..17: significant digits for OBJ and ascii PLY
                             (smaller files, not exact) */
    int triangles;        /* default 0: faces as they are; 1: faces of more than 3 corners as
                             triangles, a quad cut along its shorter diagonal, a larger polygon
                             as a fan from its first corner (its corners keep their normals, uvs
                             and the face's material) */
    int no_fsync;         /* default 0: the file's data reach the disk before it is renamed into
                             place (a crash leaves the old file or the new, never an empty one);
                             1: skip that fsync (faster; for scratch files) */
    /* Provenance, both NULL by default (then OBJ and PLY come out as without them).  generator
       names the program ("subshade 0.1.0"): OBJ "# generator: ...", PLY "comment generator:
       ...", glTF asset.generator (which is "subshade SS_VERSION_STRING" when NULL).
       command_line: how the file was made: OBJ "# command: ...", PLY "comment command: ...",
       glTF asset.extras.command.  Control characters become spaces in OBJ and PLY. */
    const char *generator;
    const char *command_line;
} ss_write_options;

/* Describe mesh m for writing: positions, faces, its UVs, authored normals
 * (per corner), materials, groups and objects; no properties.  Nothing is
 * allocated. */
ss_write_mesh ss_write_mesh_of(const ss_mesh *m);

/* Whether path can be written, checked before any work: SS_ERR_IO naming
 * path when it is a directory, or in a missing or unwritable directory
 * (where a symbolic link at path points), or when its file name is over 255
 * bytes. */
ss_result ss_output_check(const char *path, ss_error *err);

/* A file of the caller's own format written under the rules of ss_write_obj
 * below (temporary name, signals, fsync, mode, links).  ss_output_open
 * allocates *o and gives the stream to write in *f; ss_output_close(o, 1,
 * err) syncs (unless no_fsync) and renames it into place, reporting any
 * write error, ss_output_close(o, 0, NULL) removes it; either frees o. */
typedef struct ss_output ss_output;
ss_result ss_output_open(ss_output **o, FILE **f, const char *path, int no_fsync, ss_error *err);
ss_result ss_output_close(ss_output *o, int ok, ss_error *err);

/* Write OBJ / PLY to path.  The file is written to a temporary name in the
 * same directory ("NAME.tmp-PID-XXXXXX", NAME shortened when needed),
 * fsync'ed (unless opts->no_fsync) and renamed over path only when
 * complete; on any failure the temporary file is removed and path is
 * untouched.  While it is written, SIGTERM, SIGINT, SIGHUP, SIGQUIT and
 * SIGXFSZ (those left at their default action) remove the temporary before
 * ending the process; a temporary left by a killed earlier run (its process
 * gone) is removed by the next write of the same path.  A new file gets
 * mode 0666 less the umask; a replaced file keeps its mode.  A symbolic link
 * at path is followed (its target is replaced or made); a device, FIFO or socket is
 * written straight into; a directory is refused.  OBJ writes "s 1" before
 * the faces (importers such as Blender shade faces flat without it).
 * ss_png_write and the plot
 * writers follow the same rules.  opts may be NULL.
 * Errors: SS_ERR_ARG (bad description, e.g. index out of range or a bad
 * property name), SS_ERR_IO (naming the path and the reason). */
ss_result ss_write_obj(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err);
ss_result ss_write_ply(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err);
/* glTF 2.0: ss_write_glb writes the binary container (a JSON chunk and one
 * BIN chunk), ss_write_gltf one self-contained JSON file whose buffer is a
 * base64 data URI; both under the rules of ss_write_obj.  One mesh in one
 * node of one scene.  Vertex attributes, all float32 and per glTF vertex:
 *   POSITION    positions (accessor min/max given)
 *   NORMAL      normals, scaled to unit length (a zero normal stays zero,
 *               which glTF does not allow: validators report it)
 *   TEXCOORD_0  uvs as (u, 1 - v): glTF's v runs downward
 *   _NAME       each of properties and normal_properties: NAME is the
 *               property's name in capitals, '.' and '-' as '_' (weight ->
 *               _WEIGHT); three consecutive properties P_x, P_y, P_z (any
 *               case) make one VEC3 attribute _P, others are SCALAR.
 * With corner_normals or corner_uvs, a glTF vertex is one distinct (vertex,
 * normal, uv) of the corners (unused vertices are dropped); otherwise the
 * vertices are written as given.  Faces become triangle fans (faces of
 * fewer than 3 corners are dropped), one primitive per material used (a
 * material {name, pbrMetallicRoughness with metallic 0, roughness 0.5}),
 * faces without a material last, in a primitive without one; indices are
 * uint16 when every index of the primitive fits below 65535, else uint32.
 * A mesh without triangles becomes one POINTS primitive; one without
 * vertices an asset with no mesh.  The binary data must fit glTF's 32-bit
 * lengths: SS_ERR_LIMIT otherwise (checked before anything is written).
 * The groups, objects and material library are not written.  ascii and
 * double_precision are ignored.  Errors: as ss_write_obj; SS_ERR_ARG also
 * for property names that collide once mapped. */
ss_result ss_write_glb(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                       ss_error *err);
ss_result ss_write_gltf(const char *path, const ss_write_mesh *m, const ss_write_options *opts,
                        ss_error *err);
/* ss_write_obj, ss_write_ply, ss_write_glb or ss_write_gltf by the
 * extension of path (.obj / .ply / .glb / .gltf, any case); another
 * extension is SS_ERR_ARG. */
ss_result ss_write_mesh_file(const char *path, const ss_write_mesh *m,
                             const ss_write_options *opts, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
