/* The mesh writers' exact bytes, through ss_write_obj / ss_write_ply:
 *   - OBJ numbers are printf's "%.17g" of every double, byte for byte
 *     (random bit patterns, every decade, exact ties at the 17th digit,
 *     signed zeros, subnormals, powers of ten and their neighbours);
 *   - ascii float64 PLY the same; binary PLY the little-endian values;
 *   - a face of SS_MAX_FACE_SIZE corners is written whole (with uvs and
 *     normals, the longest OBJ line there is);
 *   - OBJ "s 1" before the faces (Blender imports faces flat without it). */
#include "check.h"
#include "subshade/io.h"
#include "support/cli_run.h"

#include <stdarg.h>
#include <stdint.h>
#include <unistd.h>

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next_u64(void)
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return rng;
}

/* The test values: n doubles, three per vertex. */
static double *test_values(size_t n)
{
    double *v = malloc(n * sizeof *v);
    for (size_t i = 0; v && i < n; i++) {
        uint64_t u = next_u64();
        double x;
        switch (i % 6) {
        case 0: /* any finite bit pattern */
            memcpy(&x, &u, sizeof x);
            if (!isfinite(x)) x = (double)(u >> 11);
            break;
        case 1: /* log-uniform over 1e-8 .. 1e18 */
            x = pow(10, -8 + 26 * (double)(u >> 11) * 0x1p-53);
            break;
        case 2: { /* an exact tie at the 17th significant digit: m / 2^j, m 5^j of 18 digits */
            int j = 3 + (int)(u % 10);
            double p5 = pow(5, j), lo = ceil(1e17 / p5), hi = fmin(floor(1e18 / p5), 0x1p53);
            x = ldexp((double)((uint64_t)(lo + (double)(next_u64() % (uint64_t)(hi - lo))) | 1), -j);
            break;
        }
        case 3: /* coordinates of a unit mesh */
            x = (double)(int64_t)u * 0x1p-63;
            break;
        case 4: { /* a power of ten or a neighbour */
            x = pow(10, (double)((int)(u % 40) - 20));
            for (int k = (int)(next_u64() % 5); k > 0; k--) x = nextafter(x, (u & 1) ? INFINITY : 0);
            break;
        }
        default: { /* small integers, eighths and specials */
            static const double special[] = { 0.0, -0.0, 1.0, -1.0, 0.5, 1e-4, 1e15, 4.9e-324, 2.2250738585072014e-308 };
            x = (u & 8) ? (double)((int64_t)(u % 4001) - 2000) / 8 : special[(u >> 4) % 9];
        }
        }
        v[i] = (u & 16) && i % 6 != 5 ? -x : x;
    }
    return v;
}

static char dir[256];

static const char *out_path(const char *name)
{
    static char p[300];
    if (!dir[0]) {
        const char *t = cli_tmpdir();
        snprintf(dir, sizeof dir, "%s", t ? t : "/tmp");
    }
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

/* Expected text appended to a growing buffer. */
typedef struct text {
    char *s;
    size_t len, cap;
} text;

static void put(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char tmp[128];
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (t->len + (size_t)n + 1 > t->cap) {
        t->cap = 2 * (t->len + (size_t)n + 1);
        t->s = realloc(t->s, t->cap);
    }
    memcpy(t->s + t->len, tmp, (size_t)n + 1);
    t->len += (size_t)n;
}

/* The file at path holds exactly want[0..want_len); compared block by block. */
static void check_file(const char *path, const char *want, size_t want_len)
{
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "%s not written", path);
    if (!f) return;
    char block[1 << 16];
    size_t at = 0, n;
    while ((n = fread(block, 1, sizeof block, f)) > 0) {
        size_t same = 0, cmp = n < want_len - at ? n : want_len - at;
        while (same < cmp && block[same] == want[at + same]) same++;
        if (same < n) {
            CHECK(0, "%s differs at byte %zu (%zu expected in all)", path, at + same, want_len);
            if (same < cmp) fprintf(stderr, "  got '%.40s'\n  want '%.40s'\n", block + same, want + at + same);
            fclose(f);
            return;
        }
        at += n;
    }
    fclose(f);
    CHECK(at == want_len, "%s has %zu bytes, %zu expected", path, at, want_len);
}

enum { NV = 60000 };

/* Write m as OBJ to name; t starts with the header line it should have. */
static const char *write_obj(const ss_write_mesh *m, const char *name, text *t)
{
    ss_error err = { 0 };
    const char *path = out_path(name);
    CHECK(ss_write_obj(path, m, NULL, &err) == SS_OK, "%s", err.message);
    put(t, "# written by subshade: %u vertices, %u faces\n", m->num_vertices, m->num_faces);
    return path;
}

SS_TEST(obj_numbers_are_printf_17g_byte_for_byte)
{
    double *p = test_values(3 * NV), *n = test_values(3 * NV);
    uint32_t fs[2] = { 0, 3 }, fv[3] = { 0, 1, NV - 1 };
    ss_write_mesh m = { .num_vertices = NV, .positions = p, .normals = n, .num_faces = 1, .face_start = fs, .face_verts = fv };
    text t = { 0 };
    const char *path = write_obj(&m, "values.obj", &t);
    for (size_t v = 0; v < NV; v++) put(&t, "v %.17g %.17g %.17g\n", p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    for (size_t v = 0; v < NV; v++) put(&t, "vn %.17g %.17g %.17g\n", n[3 * v], n[3 * v + 1], n[3 * v + 2]);
    put(&t, "s 1\n");
    put(&t, "f 1//1 2//2 %u//%u\n", NV, NV);
    check_file(path, t.s, t.len);
    unlink(path);
    free(t.s), free(p), free(n);
}

SS_TEST(ply_ascii_double_and_binary_values_exact)
{
    double *p = test_values(3 * NV);
    uint32_t fs[2] = { 0, 4 }, fv[4] = { 3, 2, 1, 0 };
    ss_write_mesh m = { .num_vertices = NV, .positions = p, .num_faces = 1, .face_start = fs, .face_verts = fv };
    ss_error err = { 0 };
    const char *path = out_path("values.ply");
    ss_write_options ascii = { .ascii = 1, .double_precision = 1 };
    CHECK(ss_write_ply(path, &m, &ascii, &err) == SS_OK, "%s", err.message);
    text t = { 0 };
    put(&t, "ply\nformat ascii 1.0\ncomment written by subshade\nelement vertex %u\n", NV);
    put(&t, "property double x\nproperty double y\nproperty double z\n");
    put(&t, "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
    for (size_t v = 0; v < NV; v++) put(&t, "%.17g %.17g %.17g\n", p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    put(&t, "4 3 2 1 0\n");
    check_file(path, t.s, t.len);

    ss_write_options binary = { .double_precision = 1 };
    CHECK(ss_write_ply(path, &m, &binary, &err) == SS_OK, "%s", err.message);
    t.len = 0;
    put(&t, "ply\nformat binary_little_endian 1.0\ncomment written by subshade\nelement vertex %u\n", NV);
    put(&t, "property double x\nproperty double y\nproperty double z\n");
    put(&t, "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
    size_t head = t.len, want_len = head + 24 * (size_t)NV + 1 + 16;
    char *want = malloc(want_len);
    memcpy(want, t.s, head);
    for (size_t i = 0; i < 3 * (size_t)NV; i++) {
        uint64_t u;
        memcpy(&u, &p[i], 8);
        for (int b = 0; b < 8; b++) want[head + 8 * i + (size_t)b] = (char)(u >> (8 * b));
    }
    char *q = want + head + 24 * (size_t)NV;
    *q++ = 4;
    for (int c = 0; c < 4; c++)
        for (int b = 0; b < 4; b++) *q++ = (char)(fv[c] >> (8 * b));
    check_file(path, want, want_len);
    unlink(path);
    free(want), free(t.s), free(p);
}

SS_TEST(largest_face_is_written_whole)
{
    const uint32_t k = SS_MAX_FACE_SIZE;
    double *p = calloc(3 * (size_t)k, sizeof *p);
    uint32_t *fv = malloc(k * sizeof *fv), fs[2] = { 0, k };
    for (uint32_t i = 0; i < k; i++) fv[i] = k - 1 - i;
    ss_write_mesh m = { .num_vertices = k, .positions = p, .normals = p, .num_faces = 1, .face_start = fs, .face_verts = fv };
    text t = { 0 };
    const char *path = write_obj(&m, "big_face.obj", &t);
    for (uint32_t v = 0; v < k; v++) put(&t, "v 0 0 0\n");
    for (uint32_t v = 0; v < k; v++) put(&t, "vn 0 0 0\n");
    put(&t, "s 1\nf");
    for (uint32_t i = 0; i < k; i++) put(&t, " %u//%u", fv[i] + 1, fv[i] + 1);
    put(&t, "\n");
    check_file(path, t.s, t.len);
    unlink(path);
    free(t.s), free(p), free(fv);
}

SS_TEST(largest_face_with_uvs_and_corner_normals_is_written_whole)
{
    const uint32_t k = SS_MAX_FACE_SIZE;
    double *p = calloc(3 * (size_t)k, sizeof *p);
    uint32_t *fv = malloc(k * sizeof *fv), *idx = malloc(k * sizeof *idx), fs[2] = { 0, k };
    for (uint32_t i = 0; i < k; i++) fv[i] = k - 1 - i, idx[i] = i;
    ss_write_mesh m = { .num_vertices = k, .positions = p, .normals = p, .num_faces = 1, .face_start = fs,
                        .face_verts = fv, .num_normals = k, .corner_normals = idx, .num_uvs = k, .uvs = p,
                        .corner_uvs = fv };
    text t = { 0 };
    const char *path = write_obj(&m, "big_face_uv.obj", &t);
    for (uint32_t v = 0; v < k; v++) put(&t, "v 0 0 0\n");
    for (uint32_t v = 0; v < k; v++) put(&t, "vt 0 0\n");
    for (uint32_t v = 0; v < k; v++) put(&t, "vn 0 0 0\n");
    put(&t, "s 1\nf");
    for (uint32_t i = 0; i < k; i++) put(&t, " %u/%u/%u", fv[i] + 1, fv[i] + 1, i + 1);
    put(&t, "\n");
    check_file(path, t.s, t.len);
    unlink(path);
    free(t.s), free(p), free(fv), free(idx);
}

int main(void)
{
    SS_RUN(obj_numbers_are_printf_17g_byte_for_byte);
    SS_RUN(ply_ascii_double_and_binary_values_exact);
    SS_RUN(largest_face_is_written_whole);
    SS_RUN(largest_face_with_uvs_and_corner_normals_is_written_whole);
    if (dir[0] && strcmp(dir, "/tmp")) rmdir(dir);
    SS_TEST_EXIT();
}
