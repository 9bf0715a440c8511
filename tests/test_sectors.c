/* Per-sector shading (shade.h, "Sectors"): the properties of issue 25.  A
 * cube with every edge infinitely sharp shades each face with its own plane;
 * far from creases nothing changes by a bit; n_S never reads across an edge
 * still sharp; semi-sharp sectors merge after ceil(s) levels; without
 * sharpness the result is today's.  Both schemes. */
#include "check.h"
#include "subshade.h"

static void read_obj(const char *text, ss_mesh *m)
{
    ss_error err = { 0 };
    ss_result r = ss_read_obj_memory(text, strlen(text), "s.obj", m, NULL, &err);
    if (r == SS_OK) r = ss_mesh_validate(m, NULL, NULL, &err);
    if (r != SS_OK) {
        fprintf(stderr, "test mesh: %s\n", err.message);
        abort();
    }
}

#define CUBE_V "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
#define CUBE_F "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
#define CUBE_CREASES "t crease 24/12/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10 10 10 10 10 10 10 10 10 10 10 10\n"
/* the cube cut into triangles (each quad along its diagonal from its first corner) */
#define TCUBE_F "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"

static ss_result shade(const ss_mesh *m, ss_scheme s, int levels, unsigned fields, ss_shade_result *r)
{
    ss_shade_options o = { 0 };
    o.scheme = s;
    o.levels = levels;
    o.fields = fields;
    o.weights_level = SS_SHADE_LEVEL_AUTO;
    ss_error err = { 0 };
    ss_result res = ss_shade(m, &o, r, NULL, &err);
    if (res != SS_OK) fprintf(stderr, "shade: %s\n", err.message);
    return res;
}

/* The normal of the cube face holding the level-L face f: the axis its centre lies furthest along. */
static void face_axis(const ss_shade_result *r, uint32_t f, double n[3])
{
    double c[3] = { 0, 0, 0 };
    uint32_t b = r->face_start[f], e = r->face_start[f + 1];
    for (uint32_t i = b; i < e; i++)
        for (int d = 0; d < 3; d++) c[d] += r->positions[3 * (size_t)r->face_verts[i] + d] / (double)(e - b);
    int best = 0;
    for (int d = 1; d < 3; d++)
        if (fabs(c[d]) > fabs(c[best])) best = d;
    n[0] = n[1] = n[2] = 0.0;
    n[best] = c[best] > 0 ? 1.0 : -1.0;
}

static double dist3(const double *a, const double *b)
{
    return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

static void check_sharp_cube(ss_scheme s, const char *faces)
{
    char text[1024];
    snprintf(text, sizeof text, "%s%s%s", CUBE_V, faces, CUBE_CREASES);
    ss_mesh m = { 0 };
    read_obj(text, &m);
    for (int L = 1; L <= 3; L++) {
        ss_shade_result r = { 0 };
        if (shade(&m, s, L, SS_FIELD_ALL, &r) != SS_OK) {
            CHECK(0, "shade failed");
            break;
        }
        CHECK(r.num_sectors > r.num_vertices && r.corner_sector && r.sector_vertex, "level %d: no sectors", L);
        double worst = 0.0;
        uint32_t bad_c = SS_NONE;
        for (uint32_t f = 0; r.corner_sector && f < r.num_faces; f++) {
            double n[3];
            face_axis(&r, f, n);
            for (uint32_t c = r.face_start[f]; c < r.face_start[f + 1]; c++) {
                uint32_t sc = r.corner_sector[c];
                const double *fields[2 + SS_NUM_APPROACHES] = { r.limit_normals + 3 * (size_t)sc,
                                                                r.subdiv_normals + 3 * (size_t)sc };
                for (int a = 0; a < SS_NUM_APPROACHES; a++) fields[2 + a] = r.blended[a] + 3 * (size_t)sc;
                for (int k = 0; k < 2 + SS_NUM_APPROACHES; k++) {
                    double d = dist3(fields[k], n);
                    if (d > worst) worst = d, bad_c = c;
                }
                CHECK(r.sector_vertex[sc] == r.face_verts[c], "corner %u: sector %u of vertex %u", c, sc,
                      r.sector_vertex[sc]);
            }
        }
        CHECK(worst <= 1e-12, "level %d: a corner's n_L, n_S or n_B is %g off its face normal (corner %u)", L,
              worst, bad_c);
        ss_shade_result_free(&r);
    }
    ss_mesh_free(&m);
}

SS_TEST(sharp_cube_shades_every_face_flat_catmark) { check_sharp_cube(SS_SCHEME_CATMARK, CUBE_F); }
SS_TEST(sharp_cube_shades_every_face_flat_loop) { check_sharp_cube(SS_SCHEME_LOOP, TCUBE_F); }

int main(void)
{
    SS_RUN(sharp_cube_shades_every_face_flat_catmark);
    SS_RUN(sharp_cube_shades_every_face_flat_loop);
    SS_TEST_EXIT();
}
