/* cli/render_cli.h - what `subshade render`, `compare` and `demo` share:
 * the picture options parsed into an ss_render_options, and building an
 * ss_scene from a shading result (normal fields, weights, wire, EV marks).
 *
 * Options (after the shading options of cli/shade_opts.h):
 *   --wire control|refined  draw the control net or the level-L edges over the image
 *   --sharp-color R,G,B|none  colour of the wire's sharp edges: the control net's tagged ones
 *                           (--wire control), the level-L edges still sharp (--wire refined)
 *                           (default 0.9,0.35,0; none: the wire colour)
 *   --view AZ,EL|NAME       azimuth and elevation in degrees (default 30,20), or a named view
 *   --up AXIS               world axis shown upwards (default y)
 *   --target X,Y,Z[,R]      frame a sphere around a point
 *   --focus-vertex N        frame a control vertex's limit point and its ring
 *   --shininess S           highlight exponent of the shaded mode (default 48)
 *   --zoom Z                magnification, default 1
 *   --size WxH              image (or cell) size in pixels
 *   --samples N             samples per pixel, a square number (default 4)
 *   --stripes N             isophote / reflection bands (default: reflection 16, isophotes
 *                           from the visible range of n.l)
 *   --stripe-dir X,Y,Z      reflection lines' direction, camera coordinates (default 0,1,0)
 *   --light-dir X,Y,Z       isophote light, camera coordinates (default 0.3,0.45,1)
 *   --color R,G,B           material colour, sRGB 0..1 (default 0.78,0.78,0.76)
 *   --range LO,HI           colour-map range of weights / angle images
 *   --no-colorbar           no colour bar on weights / angle images
 *   --ortho                 orthographic camera (default perspective)
 *   --fov DEG               perspective field of view (default 30)
 *   --threads N             threads for shading and rendering (default: all processors
 *                           for rendering, 1 for shading)
 */
#ifndef SS_CLI_RENDER_CLI_H
#define SS_CLI_RENDER_CLI_H
#include "cli.h"
#include "shade_opts.h"

enum { SS_WIRE_NONE = 0, SS_WIRE_CONTROL = 1, SS_WIRE_REFINED = 2 };

typedef struct ss_render_cli {
    ss_render_options ro;   /* picture options (size, camera, stripes, ...) */
    int wire;               /* SS_WIRE_*; default none */
    long threads;           /* --threads, 0 when not given */
    int weights_level_given;/* --weights-level was on the command line */
    long focus_vertex;      /* --focus-vertex, -1 when not given */
} ss_render_cli;

extern const char ss_render_cli_help[];
/* The shading options' help without --threads, which ss_render_cli_help lists. */
const char *ss_render_cli_shade_help(void);

void ss_render_cli_init(ss_render_cli *c);

/* As ss_shade_cli_parse: 1 consumed, 0 not a picture option, -1 bad value
 * (message printed).  Call it before ss_shade_cli_parse; --threads and
 * --weights-level are noted here and left (return 0) for the shading parser. */
int ss_render_cli_parse(ss_render_cli *c, const char *cmd, int argc, char **argv, int *i);

/* Apply what both parsers saw: --threads to the shading options too. */
void ss_render_cli_apply(ss_render_cli *c, ss_shade_cli *sc);

/* Resolve --focus-vertex once the level-L result is known: the target is
 * the vertex's limit point, the radius its ring's; SS_EXIT_OK or the exit
 * status after printing why (index out of range). */
int ss_render_cli_frame(ss_render_cli *c, const char *cmd, const ss_mesh *control, const ss_shade_result *r);

/* A field chosen by name: SS_SHADE_CLI_NL, SS_SHADE_CLI_NS or an ss_approach;
 * -100 when the name is not nL, nS, A1 .. A4. */
int ss_cli_field_parse(const char *name);
/* --against FIELD at argv[*i] (the angle mode's second field): consumes the
 * value into *against; SS_EXIT_OK, or the exit status after printing why. */
int ss_cli_against_option(const char *cmd, int argc, char **argv, int *i, int *against);
/* The SS_FIELD_* bit of a field. */
unsigned ss_cli_field_bit(int field);
/* The field's normals in r (NULL if not computed). */
const double *ss_cli_field_normals(const ss_shade_result *r, int field);
/* Label with markup: "n_L", "n_S", "A_4" (static string). */
const char *ss_cli_field_label(int field);

/* Everything a scene borrows, owned here. */
typedef struct ss_scene_build {
    ss_scene scene;
    double *scalars;        /* owned constant weights for nL / nS */
    uint32_t num_scalars;   /* entries allocated in scalars */
    ss_topology wire_top;   /* edges of the wire overlay */
    uint8_t *wire_sharp;    /* per wire edge: sharp in the control mesh (NULL: none is) */
    ss_topology ev_top;     /* control topology for EV marks */
    double *mark_points;
    char **mark_labels;
    uint32_t num_marks;
} ss_scene_build;

/* Fill b->scene from the level-L result: normals of `field`, normals2 of
 * `field2` (or NULL when field2 < -2), scalars = b^p of `field` (0 for nL,
 * 1 for nS), per sector (the scene's corner_normals = r->corner_sector) when
 * the result splits vertices along sharp edges, the wire overlay of kind
 * `wire` (control: edges with sharpness > 0, boundary aside, flagged
 * sharp; refined: the level-L edges still sharp there, from a refiner of
 * control, flagged), and with marks the control mesh's extraordinary vertices
 * labelled with their valence and its tagged darts, creases and corners
 * (level-0 vertex rules; boundary-only creases aside) labelled "dart",
 * "crease", "corner" (after the valence, "5, crease", when also
 * extraordinary); vertex i of the control mesh is vertex i of every level.
 * b must be zero-initialised.  Returns SS_OK or an error (err filled). */
ss_result ss_scene_build_make(ss_scene_build *b, const ss_mesh *control, const ss_shade_result *r,
                              int field, int field2, int wire, int marks, ss_error *err);
/* Swap the normal / scalar fields of an existing build (same geometry). */
ss_result ss_scene_build_fields(ss_scene_build *b, const ss_shade_result *r, int field, int field2,
                                ss_error *err);
void ss_scene_build_free(ss_scene_build *b);

/* Largest angle in degrees between two per-vertex normal fields (nv
 * vertices, or sectors of a result that splits them), rounded up to a 1-2-5
 * step; 1 when they agree everywhere.  Gives the cells of a sheet one
 * colour-map range. */
double ss_cli_angle_range(const double *n1, const double *n2, uint32_t nv);

/* Copy s into buf escaping the text markup characters _ ^ \ (file names in
 * titles). */
void ss_cli_escape_markup(const char *s, char *buf, size_t n);
#endif
