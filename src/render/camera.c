/* Cameras: fitting to a scene and world-to-camera transforms. */
#include "render_internal.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void rs_cam_to_view(const ss_camera *cam, const double p[3], double c[3])
{
    double d[3] = { p[0] - cam->eye[0], p[1] - cam->eye[1], p[2] - cam->eye[2] };
    rs_dir_to_view(cam, d, c);
}

void rs_dir_to_view(const ss_camera *cam, const double d[3], double c[3])
{
    c[0] = d[0] * cam->right[0] + d[1] * cam->right[1] + d[2] * cam->right[2];
    c[1] = d[0] * cam->up[0] + d[1] * cam->up[1] + d[2] * cam->up[2];
    c[2] = d[0] * cam->back[0] + d[1] * cam->back[1] + d[2] * cam->back[2];
}

const char *ss_up_axis_name(ss_up_axis a)
{
    static const char *const names[] = { "y", "z", "x", "-x", "-y", "-z" };
    return (unsigned)a < SS_UP_AXIS_COUNT ? names[a] : NULL;
}

ss_result ss_up_axis_parse(const char *name, ss_up_axis *out, ss_error *err)
{
    const char *n = name && name[0] == '+' ? name + 1 : name;
    for (int a = 0; n && a < SS_UP_AXIS_COUNT; a++)
        if (!strcmp(n, ss_up_axis_name((ss_up_axis)a))) {
            *out = (ss_up_axis)a;
            return SS_OK;
        }
    return ss_error_set(err, SS_ERR_ARG, "up axis '%s' must be x, y, z, -x, -y or -z", name ? name : "");
}

void ss_up_frame(ss_up_axis a, double m[3][3])
{
    /* Columns right, up, front; each frame is a rotation (right = up x front). */
    static const double frames[SS_UP_AXIS_COUNT][3][3] = {
        { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },
        { { 1, 0, 0 }, { 0, 0, 1 }, { 0, -1, 0 } },
        { { 0, -1, 0 }, { 1, 0, 0 }, { 0, 0, 1 } },
        { { 0, 1, 0 }, { -1, 0, 0 }, { 0, 0, 1 } },
        { { 1, 0, 0 }, { 0, -1, 0 }, { 0, 0, -1 } },
        { { 1, 0, 0 }, { 0, 0, -1 }, { 0, 1, 0 } },
    };
    memcpy(m, frames[(unsigned)a < SS_UP_AXIS_COUNT ? a : 0], sizeof frames[0]);
}

ss_result ss_view_named(const char *name, double *az_deg, double *el_deg, ss_error *err)
{
    static const struct { const char *name; double az, el; } views[] = {
        { "front", 0, 0 }, { "back", 180, 0 }, { "right", 90, 0 },
        { "left", -90, 0 }, { "top", 0, 90 }, { "bottom", 0, -90 },
    };
    for (size_t i = 0; name && i < sizeof views / sizeof views[0]; i++)
        if (!strcmp(name, views[i].name)) {
            *az_deg = views[i].az;
            *el_deg = views[i].el;
            return SS_OK;
        }
    return ss_error_set(err, SS_ERR_ARG, "view '%s' must be front, back, left, right, top or bottom",
                        name ? name : "");
}

ss_result ss_camera_fit(const ss_scene *sc, const ss_render_options *opts, ss_camera *cam,
                        ss_error *err)
{
    static const ss_render_options defaults;
    const ss_render_options *o = opts ? opts : &defaults;
    if (!sc || !cam) return ss_error_set(err, SS_ERR_ARG, "ss_camera_fit: scene or camera is NULL");
    if (sc->num_vertices == 0 || !sc->positions)
        return ss_error_set(err, SS_ERR_ARG, "scene has no vertex positions");
    double az = o->view_given ? o->view_az_deg : 30.0;
    double el = o->view_given ? o->view_el_deg : 20.0;
    double zoom = o->zoom == 0 ? 1.0 : o->zoom;
    double fov = o->fov_deg == 0 ? 30.0 : o->fov_deg;
    if (!isfinite(az) || !isfinite(el) || el < -90 || el > 90)
        return ss_error_set(err, SS_ERR_ARG, "view %g,%g: azimuth must be finite and elevation in "
                            "-90 .. 90 degrees", az, el);
    if (!isfinite(zoom) || zoom <= 0 || zoom > 1e6)
        return ss_error_set(err, SS_ERR_ARG, "zoom %g must be in (0, 1e6]", zoom);
    if (!isfinite(fov) || fov <= 0.1 || fov >= 170)
        return ss_error_set(err, SS_ERR_ARG, "field of view %g must be in (0.1, 170) degrees", fov);

    /* Bounding box centre, then the farthest vertex: a sphere that holds the
     * scene whatever the view, so every cell of a sheet fits alike. */
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (uint32_t v = 0; v < sc->num_vertices; v++)
        for (int i = 0; i < 3; i++) {
            double x = sc->positions[3 * (size_t)v + i];
            if (!isfinite(x))
                return ss_error_set(err, SS_ERR_ARG, "vertex %u has a non-finite coordinate", v);
            if (x < lo[i]) lo[i] = x;
            if (x > hi[i]) hi[i] = x;
        }
    double ctr[3], r2 = 0;
    for (int i = 0; i < 3; i++) ctr[i] = 0.5 * (lo[i] + hi[i]);
    for (uint32_t v = 0; v < sc->num_vertices; v++) {
        const double *p = sc->positions + 3 * (size_t)v;
        double d2 = (p[0] - ctr[0]) * (p[0] - ctr[0]) + (p[1] - ctr[1]) * (p[1] - ctr[1]) +
                    (p[2] - ctr[2]) * (p[2] - ctr[2]);
        if (d2 > r2) r2 = d2;
    }
    double R = sqrt(r2);
    if (!(R > 0)) R = 1; /* a single point: any scale will do */
    double scene_R = R, off = 0; /* off: the target's distance from the scene's centre */
    if (o->target_given) {
        double tr = o->target_radius == 0 ? R : o->target_radius;
        if (!isfinite(o->target[0]) || !isfinite(o->target[1]) || !isfinite(o->target[2]) ||
            !isfinite(tr) || tr <= 0)
            return ss_error_set(err, SS_ERR_ARG, "target %g,%g,%g with radius %g: the point must be "
                                "finite and the radius above 0", o->target[0], o->target[1],
                                o->target[2], tr);
        double d2 = 0;
        for (int i = 0; i < 3; i++) {
            d2 += (o->target[i] - ctr[i]) * (o->target[i] - ctr[i]);
            ctr[i] = o->target[i];
        }
        off = sqrt(d2);
        R = tr;
    }
    if ((unsigned)o->up_axis >= SS_UP_AXIS_COUNT)
        return ss_error_set(err, SS_ERR_ARG, "unknown up axis %d", (int)o->up_axis);

    double a = az * PI / 180, e = el * PI / 180;
    /* back points from the scene to the eye; right = (cos az, 0, -sin az) is
     * perpendicular to back for every elevation, so the poles need no special
     * case; up = back x right. */
    double back[3] = { cos(e) * sin(a), sin(e), cos(e) * cos(a) };
    double right[3] = { cos(a), 0, -sin(a) };
    double up[3] = { back[1] * right[2] - back[2] * right[1], back[2] * right[0] - back[0] * right[2],
                     back[0] * right[1] - back[1] * right[0] };
    if (o->up_axis != SS_UP_Y) {
        /* The view is given in the up axis's frame: rotate the basis to world. */
        double m[3][3];
        ss_up_frame(o->up_axis, m);
        double *vs[3] = { back, right, up };
        for (int k = 0; k < 3; k++) {
            double w[3];
            for (int i = 0; i < 3; i++) w[i] = m[0][i] * vs[k][0] + m[1][i] * vs[k][1] + m[2][i] * vs[k][2];
            memcpy(vs[k], w, sizeof w);
        }
    }
    double half = 0.5 * fov * PI / 180;
    /* Perspective: at distance R / sin(half) the sphere's silhouette cone has
     * half-angle `half`, i.e. it projects to |x/d| = tan(half).  Orthographic:
     * 3 radii of the scene behind whatever is framed. */
    double dist = o->ortho ? off + 3 * scene_R : R / sin(half);
    for (int i = 0; i < 3; i++) {
        cam->eye[i] = ctr[i] + dist * back[i];
        cam->right[i] = right[i];
        cam->up[i] = up[i];
        cam->back[i] = back[i];
    }
    cam->ortho = o->ortho ? 1 : 0;
    cam->scale = 0.92 * zoom / (o->ortho ? R : tan(half));
    /* Orthographic: the eye sits 3R back, every vertex is 2R or more in front. */
    cam->near_dist = o->ortho ? 0 : 1e-3 * R;
    cam->scene_radius = R;
    return SS_OK;
}
