/* subshade/render.h - a software renderer for judging shading: shaded,
 * isophote, reflection-line, weight, angle and extraordinary-vertex images,
 * labelled comparison sheets, PNG files and text set with FreeType.
 *
 * There is no GPU and no display on the machines subshade targets, so it
 * draws its own pictures.  The renderer knows nothing about subdivision: it
 * draws an ss_scene (positions, polygons, per-vertex normals and optional
 * extra fields) that the caller fills, usually from the shading pipeline.
 *
 * Overview
 *   ss_scene sc = {0};  ... point sc's arrays at your data ...
 *   ss_render_options o = {0};           defaults: 1024x1024, 4 samples, shaded
 *   ss_image img = {0};
 *   if (ss_render(&sc, &o, &img, &err) == SS_OK) ss_png_write(&img, "a.png", &err);
 *   ss_image_free(&img);
 *
 * Conventions
 *   - Camera coordinates: x to the right of the image, y up, z towards the
 *     viewer.  Light and stripe directions are given in camera coordinates so
 *     that a picture looks lit the same way from every --view.
 *   - Images are 8-bit sRGB, rows top to bottom, 3 bytes per pixel.  All
 *     lighting and the averaging of samples happen in linear light; colours
 *     given in options are sRGB values in [0, 1].
 *   - Rendering is deterministic: the bytes depend on the scene and the
 *     options only, never on the thread count or timing.
 *   - Every function returning ss_result fills err (may be NULL) with a
 *     message on failure; output structs are then left empty.
 */
#ifndef SUBSHADE_RENDER_H
#define SUBSHADE_RENDER_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- images ------------------------------------------------------------ */

/* An RGB8 image.  rgb holds 3 * width * height bytes (sRGB), row y starts at
 * rgb + 3 * width * y.  Owned by the struct: free with ss_image_free.  Valid
 * when zero-initialised (empty). */
typedef struct ss_image {
    uint32_t width, height;
    uint8_t *rgb;
} ss_image;

/* Largest width or height of any image (SS_ERR_LIMIT beyond). */
#define SS_IMAGE_MAX_SIZE 16384u

/* Allocate a width x height image filled with the sRGB colour fill[3]
 * (fill may be NULL: white).  img must be empty or freed; sizes 1 ..
 * SS_IMAGE_MAX_SIZE. */
ss_result ss_image_alloc(ss_image *img, uint32_t width, uint32_t height, const uint8_t *fill,
                         ss_error *err);
/* Release the pixels and zero the struct; img may be NULL. */
void ss_image_free(ss_image *img);

/* ---- PNG (libpng) -------------------------------------------------------- */

/* Write img as an 8-bit RGB PNG tagged sRGB.  The file is written to a
 * temporary name in the same directory and renamed over path only when it is
 * complete, so path is never left half-written.  Errors name the path. */
ss_result ss_png_write(const ss_image *img, const char *path, ss_error *err);
/* Read any PNG (palette, grey, 16-bit and alpha are converted; alpha is
 * dropped) into img as RGB8.  img must be empty or freed. */
ss_result ss_png_read(ss_image *img, const char *path, ss_error *err);

/* ---- text (FreeType) ------------------------------------------------------ */

/* Font used when a font_path argument or option is NULL (package
 * fonts-dejavu-core).  If it is missing, text functions fail with SS_ERR_IO
 * and a message naming the file and the package. */
#define SS_FONT_DEFAULT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

/* Text is UTF-8.  Markup: "_x" or "_{xy}" sets x / xy as a subscript, "^x"
 * or "^{xy}" as a superscript (so "n_L", "A_4, p = 1" and "b^p" read as in
 * the paper); "\\_" and "\\^" give the literal characters.  size_px is the
 * em size in pixels (1 .. 1000). */

/* Width of the text in pixels and its ascent/descent above/below the baseline
 * (any output pointer may be NULL). */
ss_result ss_text_measure(const char *text, double size_px, const char *font_path,
                          int *width, int *ascent, int *descent, ss_error *err);
/* Draw text with its baseline starting at pixel (x, y), anti-aliased, in sRGB
 * colour rgb[3]; clipped to the image. */
ss_result ss_text_draw(ss_image *img, int x, int y, const char *text, double size_px,
                       const uint8_t rgb[3], const char *font_path, ss_error *err);

/* ---- scenes ------------------------------------------------------------- */

/* What the renderer draws.  Every pointer is borrowed (the caller keeps the
 * memory alive during ss_render and frees it afterwards).  Zero-initialise and
 * fill the fields you have; NULL means absent.
 *
 * Polygons use the ss_mesh layout: face f has corners face_verts[face_start[f]
 * .. face_start[f+1]), at least 3; polygons are split into a fan of triangles
 * around their first corner.  Orientation does not matter for lighting
 * (two-sided), but normals are flipped on faces seen from the back side of
 * their winding, so give them on the side the winding implies. */
typedef struct ss_scene {
    uint32_t        num_vertices;
    const double   *positions;   /* 3 * num_vertices, xyz; required */
    uint32_t        num_faces;
    const uint32_t *face_start;  /* num_faces + 1 offsets, face_start[0] == 0; required */
    const uint32_t *face_verts;  /* face_start[num_faces] indices < num_vertices; required */

    const double   *normals;     /* 3 * num_vertices unit normals, interpolated per pixel and
                                    renormalised; NULL: flat shading with each triangle's
                                    geometric normal */
    const double   *normals2;    /* 3 * num_vertices second normal field; required by
                                    SS_RENDER_ANGLE (angle between normals and normals2) */
    const double   *scalars;     /* num_vertices values; required by SS_RENDER_WEIGHTS
                                    (e.g. b^p), interpolated per pixel */

    /* Per-corner fields (split normals: one value per sector where sharp edges
     * separate a vertex's faces, so creases render crisp).  When corner_normals
     * is given, normals, normals2 and scalars above hold num_normals entries
     * instead of num_vertices (3 * num_normals doubles for the normal fields)
     * and corner c of face_verts uses entry corner_normals[c] (face_start[num_faces]
     * indices < num_normals); positions stay per vertex.  NULL: every field is
     * per vertex, entry face_verts[c]. */
    uint32_t        num_normals;
    const uint32_t *corner_normals;

    /* Wire overlay, drawn in every mode when num_wire_edges > 0.  Either
     * wire_edges (2 * num_wire_edges vertex indices) into wire_vertices
     * (3 * num_wire_vertices xyz; NULL: into positions above), or, when
     * wire_edges is NULL, wire_points holding 6 * num_wire_edges doubles (the
     * two end points of each edge). */
    uint32_t        num_wire_edges;
    const uint32_t *wire_edges;
    uint32_t        num_wire_vertices;
    const double   *wire_vertices;
    const double   *wire_points;
    /* Per wire edge: nonzero draws it in the options' wire_sharp_color instead of
     * wire_color (sharp edges: a control net's, or a refined level's still sharp there);
     * NULL: every edge in wire_color. */
    const uint8_t  *wire_sharp;

    /* Marked points (SS_RENDER_EV; also drawn in other modes when given):
     * a dot at each visible point with an optional text label beside it. */
    uint32_t            num_marks;
    const double       *mark_points; /* 3 * num_marks xyz */
    const char * const *mark_labels; /* num_marks UTF-8 strings (entries may be NULL); may be NULL */
} ss_scene;

/* Largest number of triangles after fan splitting (SS_ERR_LIMIT beyond). */
#define SS_RENDER_MAX_TRIANGLES (1u << 30)

/* ---- camera ---------------------------------------------------------------- */

/* A camera, independent of the image size so that one camera can draw every
 * cell of a comparison sheet.  A point p maps to camera coordinates
 *   c = (dot(p - eye, right), dot(p - eye, up), dot(p - eye, back))
 * at distance d = -c.z in front of the eye, and to normalised screen
 * coordinates s = scale * (c.x, c.y) / d (perspective) or scale * (c.x, c.y)
 * (orthographic), where s in [-1, 1] spans the smaller side of the viewport. */
/* The world axis a camera shows upwards (--up): Y-up data (OBJ, glTF) needs
 * none, Blender's Z-up data SS_UP_Z. */
typedef enum ss_up_axis {
    SS_UP_Y = 0, SS_UP_Z, SS_UP_X, SS_UP_NEG_X, SS_UP_NEG_Y, SS_UP_NEG_Z, SS_UP_AXIS_COUNT
} ss_up_axis;

/* "y", "z", "x", "-x", "-y", "-z"; NULL if out of range. */
const char *ss_up_axis_name(ss_up_axis a);
/* Parse a name above ("+y" etc. too); SS_ERR_ARG naming the word and the choices. */
ss_result ss_up_axis_parse(const char *name, ss_up_axis *out, ss_error *err);
/* The frame of an up axis: columns m[0..2] (right, up, front) are world
 * vectors; views are given in it, so azimuth 0, elevation 0 looks at the
 * front (along -front) with `up` upwards.  Y: the identity; Z: right +X,
 * up +Z, front -Y (Blender's front view); X: right -Y, front +Z; -X: right
 * +Y, front +Z; -Y: right +X, front -Z; -Z: right +X, front +Y. */
void ss_up_frame(ss_up_axis a, double m[3][3]);

/* Named views (front, back, left, right, top, bottom) as azimuth and
 * elevation in degrees in the up axis's frame: front 0,0; back 180,0; right
 * 90,0; left -90,0; top 0,90; bottom 0,-90.  SS_ERR_ARG for other names. */
ss_result ss_view_named(const char *name, double *az_deg, double *el_deg, ss_error *err);

typedef struct ss_camera {
    double eye[3];              /* eye position (orthographic: a point behind the scene) */
    double right[3], up[3], back[3]; /* orthonormal basis; the view looks along -back */
    double scale;               /* see above */
    double near_dist;           /* geometry closer than this to the eye plane is not drawn */
    double scene_radius;        /* radius of the fitted bounding sphere (for depth biases) */
    int    ortho;               /* 1: orthographic */
} ss_camera;

/* ---- reusable working memory ------------------------------------------- */

/* Working memory of ss_render: 8 bytes per sample (12 in isophote,
 * reflection and angle modes), 40 per vertex, about 20 per triangle (32 with
 * corner_normals), 12 per pixel (and 12 per corner_normals entry).  By default each
 * ss_render call allocates and frees its own; an animation, a viewer or a
 * sheet of many cells can pass one ss_render_buffers in every call instead,
 * so that the memory (and its first-touch page faults) and the worker
 * threads are set up once.  One
 * buffers object must not be used by two ss_render calls at the same time. */
typedef struct ss_render_buffers ss_render_buffers;
/* A new, empty set (NULL when out of memory); free with ss_render_buffers_free. */
ss_render_buffers *ss_render_buffers_new(void);
/* Release everything; b may be NULL. */
void ss_render_buffers_free(ss_render_buffers *b);

/* ---- render options --------------------------------------------------------- */

typedef enum ss_render_mode {
    SS_RENDER_SHADED = 0,   /* Blinn-Phong, key and fill light, neutral material */
    SS_RENDER_ISOPHOTES,    /* bands of n.l */
    SS_RENDER_REFLECTION,   /* reflection lines (zebra) */
    SS_RENDER_WEIGHTS,      /* scene scalars (b^p) in a viridis-like map with a colour bar */
    SS_RENDER_ANGLE,        /* angle in degrees between normals and normals2, colour bar */
    SS_RENDER_EV,           /* shaded, with marked points (extraordinary vertices) and labels */
    SS_RENDER_MODE_COUNT
} ss_render_mode;

/* "shaded", "isophotes", "reflection", "weights", "angle", "ev"; NULL if out of range. */
const char *ss_render_mode_name(ss_render_mode m);
/* Parse one of the names above; SS_ERR_ARG naming the word and the choices. */
ss_result ss_render_mode_parse(const char *name, ss_render_mode *out, ss_error *err);

#define SS_RENDER_MAX_SAMPLES 64u          /* samples per pixel */
#define SS_RENDER_MAX_TOTAL_SAMPLES (1u << 27) /* width * height * samples */
#define SS_RENDER_MAX_THREADS 64u
#define SS_RENDER_MAX_STRIPES 1000u

/* Options of ss_render and ss_camera_fit; valid when zero-initialised (every
 * field's default is given).  Shading modes, computed from the interpolated,
 * renormalised normal n (flipped towards the viewer on back-facing
 * triangles).  Band modes (isophotes, reflection) are evaluated at every
 * sample; the smooth modes (shaded, weights, angle, ev) once per triangle
 * present in a pixel, at the centroid of that triangle's samples there,
 * weighted by their number (as multisampling does; a pixel inside one
 * triangle costs one evaluation at its centre):
 *   shaded      key light from the upper left, weaker fill light from the
 *               right, ambient term, Blinn-Phong highlight (exponent
 *               `shininess`, default 48) on a neutral material of colour `color`.
 *   isophotes   s = stripes * (n.l + 1) / 2 for the unit light direction l;
 *               bands alternate where floor(s) changes, so a full sphere shows
 *               `stripes` bands and the half facing l shows stripes / 2.
 *               With stripes 0 the count is ss_render_auto_stripes of the
 *               range of (n.l + 1) / 2 over the visible samples: about 12
 *               bands whatever the view (16 on a sphere from the default
 *               view, many more on a close-up of a nearly flat region).
 *   reflection  r = v - 2 (v.n) n reflects the view ray v about n; with the
 *               lines' direction d and two unit vectors e1, e2 completing an
 *               orthonormal frame, phi = atan2(r.e2, r.e1) is the angle of r
 *               around d and s = stripes * phi / (2 pi); bands alternate where
 *               floor(s) changes, i.e. an environment of `stripes` / 2 bright
 *               lines parallel to d around the scene.
 *   weights     the scalar through the colour map over [scalar_min, scalar_max]
 *               (default [0, 1]), lit by a headlight (0.55 + 0.45 n.e, e towards
 *               the eye) so the shape stays readable.
 *   angle       atan2(|n1 x n2|, n1.n2) in degrees between the two
 *               interpolated normal fields, through the colour map over [scalar_min, scalar_max]
 *               (default [0, largest visible angle rounded up to 1, 2 or 5 times a
 *               power of ten]), lit like weights.
 *   ev          shaded, plus the scene's marks.
 * Band edges are anti-aliased with a box filter whose width is the
 * screen-space derivative of s, measured from neighbouring samples, so thin
 * bands fade to grey instead of aliasing. */
typedef struct ss_render_options {
    uint32_t width, height;     /* image size in pixels; default 0 = 1024 each */
    uint32_t samples;           /* samples per pixel on a square grid: 1, 4, 9, ... 64;
                                   default 0 = 4 */
    ss_render_mode mode;        /* default SS_RENDER_SHADED */
    uint32_t threads;           /* default 0 = the number of online processors (at most
                                   SS_RENDER_MAX_THREADS) */

    const ss_camera *camera;    /* default NULL: fitted with ss_camera_fit from the fields below */
    int    ortho;               /* default 0: perspective; 1: orthographic */
    int    view_given;          /* default 0: azimuth 30, elevation 20 degrees;
                                   1: use view_az_deg / view_el_deg */
    double view_az_deg;         /* azimuth: rotation of the eye about +y from +z towards +x */
    double view_el_deg;         /* elevation above the xz plane, -90 .. 90 */
    double zoom;                /* default 0 = 1; 2 shows the scene twice as large */
    double fov_deg;             /* perspective field of view across the smaller image side;
                                   default 0 = 30 degrees */
    ss_up_axis up_axis;         /* the world axis shown upwards; default SS_UP_Y.  Azimuth
                                   and elevation are measured in the frame of ss_up_frame */
    int    target_given;        /* default 0: frame the scene's bounding sphere; 1: frame the
                                   sphere of radius target_radius around target */
    double target[3];           /* world point at the image centre (with target_given) */
    double target_radius;       /* radius framed around target; 0 = the scene's radius */

    double color[3];            /* material colour, sRGB in [0, 1]; default all 0 = (0.78, 0.78, 0.76) */
    double background[3];       /* sRGB; default all 0 = white (give 1e-3 for black) */
    double light_dir[3];        /* isophote light, camera coordinates; default 0 = (0.3, 0.45, 1) */
    uint32_t stripes;           /* isophote / reflection bands; default 0: reflection 16,
                                   isophotes chosen from the visible range of n.l (below) */
    double shininess;           /* Blinn-Phong exponent of the shaded modes; default 0 = 48
                                   (1 .. 10000) */
    double stripe_dir[3];       /* reflection lines' direction, camera coordinates;
                                   default 0 = (0, 1, 0) (vertical lines) */
    double scalar_min, scalar_max; /* colour-map range; default both 0 (see the modes above) */
    int    no_colorbar;         /* default 0: weights and angle images get a colour bar on the
                                   right (the camera is fitted to the rest of the image) */
    const char *colorbar_title; /* default NULL: "b^p" (weights), "angle (°)" (angle) */

    double wire_width;          /* wire line width in pixels; default 0 = 1.0 (scaled by
                                   height / 1024 when the image is larger) */
    double wire_color[3];       /* sRGB; default 0 = (0.08, 0.08, 0.1), in isophote and reflection
                                   modes (0.15, 0.45, 0.95), visible on white and black bands */
    double wire_sharp_color[3]; /* scene wire edges flagged in wire_sharp; sRGB;
                                   default 0 = (0.9, 0.35, 0.0) (orange) */
    double mark_radius;         /* dot radius in pixels; default 0 = height / 160, at least 2.5 */
    const char *font_path;      /* labels' font; default NULL = SS_FONT_DEFAULT */
    ss_render_buffers *buffers; /* default NULL: working memory per call; see above */
} ss_render_options;

/* Fit a camera to the scene's vertices: the bounding sphere (centre of the
 * bounding box, radius of the farthest vertex) seen from (view_az, view_el)
 * fills 92% of the smaller side of the image at zoom 1.  With target_given
 * the sphere of target_radius (0: the scene's) around target is framed
 * instead, and an orthographic eye moves back to stay behind the whole
 * scene.  opts may be NULL (defaults).  Uses ortho, view_*, zoom, fov_deg,
 * up_axis and target* of opts. */
ss_result ss_camera_fit(const ss_scene *scene, const ss_render_options *opts, ss_camera *cam,
                        ss_error *err);

/* The isophote count for stripes 0 when (n.l + 1) / 2 spans lo .. hi on
 * the visible surface: round(12 / (hi - lo)) within 1 .. SS_RENDER_MAX_STRIPES,
 * i.e. about 12 bands across what is seen. */
uint32_t ss_render_auto_stripes(double lo, double hi);
/* The band count ss_render would use with these options: opts->stripes when
 * given, 16 outside isophote mode, else the automatic count, found by
 * rasterising and shading the scene as ss_render does (so a caller can draw
 * several cells with one count, or pass it on).  opts may be NULL. */
ss_result ss_render_stripes(const ss_scene *scene, const ss_render_options *opts, uint32_t *stripes,
                            ss_error *err);

/* Render the scene into *out (must be empty or freed; on success it holds a
 * new width x height image the caller frees with ss_image_free).  opts may be
 * NULL (defaults).  Errors (SS_ERR_ARG unless said otherwise): size 0 or above
 * SS_IMAGE_MAX_SIZE, samples not a square or too many in total (SS_ERR_LIMIT),
 * unknown mode, stripes above SS_RENDER_MAX_STRIPES, zero or
 * non-finite directions, a mode's required field missing, a face with fewer
 * than 3 corners or an index out of range (naming the face), non-finite
 * positions or normals (naming the vertex), too many triangles (SS_ERR_LIMIT),
 * the font missing (SS_ERR_IO; only when labels or a colour bar are drawn).
 * Triangles with a vertex behind the camera's near distance, or projected
 * farther than 2^21 samples from the image (zoom far beyond the scene), are
 * skipped. */
ss_result ss_render(const ss_scene *scene, const ss_render_options *opts, ss_image *out,
                    ss_error *err);

/* ---- colour map ---------------------------------------------------------- */

/* Viridis-like perceptual map: t in [0, 1] (clamped; NaN gives grey) to an
 * sRGB colour rgb[3] in [0, 1]. */
void ss_colormap_viridis(double t, double rgb[3]);

/* ---- comparison sheets --------------------------------------------------- */

typedef struct ss_sheet_options {
    uint32_t columns;        /* cells per row; default 0 = all cells in one row */
    const char *title;       /* title row text (markup as ss_text_draw); default NULL: no title */
    double label_px;         /* label size; default 0 = cell height / 24, at least 14 */
    double title_px;         /* title size; default 0 = 1.3 * label size */
    uint32_t margin;         /* pixels around and between cells; default 0 = label size / 2 */
    const char *font_path;   /* default NULL = SS_FONT_DEFAULT */
} ss_sheet_options;

/* Compose count cells (each an image; sizes may differ, each is centred in a
 * slot as large as the largest) into one white sheet: an optional title row,
 * then rows of `columns` cells, each with its label (markup, may be NULL)
 * centred above it.  out must be empty or freed; the caller frees it.
 * opts may be NULL.  count 1 .. 4096. */
ss_result ss_sheet_compose(const ss_image *cells, const char *const *labels, uint32_t count,
                           const ss_sheet_options *opts, ss_image *out, ss_error *err);
/* The size ss_sheet_compose would give count cells of at most cell_width x
 * cell_height (width, height may be NULL), so a too-large sheet is refused
 * (SS_ERR_LIMIT) before its cells are drawn. */
ss_result ss_sheet_size(uint32_t cell_width, uint32_t cell_height, uint32_t count, const ss_sheet_options *opts,
                        uint32_t *width, uint32_t *height, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
