/* Every allocation can fail: with tools/failalloc.so preloaded, the N-th
 * allocation of a run fails, for every N the run makes, over the commands
 * that do heavy work on a small mesh (and analyze; and on two cubes touching
 * at a vertex, for the non-manifold split).  Each run must end either in a clean
 * refusal (exit 2, "out of memory" on stderr, no output file and no
 * temporary left behind) or in the complete result, byte for byte the one
 * of a run without failures - never a signal, never another status. */
#include "check.h"
#include "cli_run.h"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef __has_feature
#define __has_feature(x) 0
#endif
#if defined(__SANITIZE_ADDRESS__) || __has_feature(address_sanitizer)
#define SANITIZED 1
#else
#define SANITIZED 0
#endif

static const char *dir;
static char shim[512], exe[512];

static const char cube[] = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

/* The cube with texture coordinates: a seam round one face (face-varying paths). */
static const char cube_uv[] = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                              "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                              "f 1/1 4/2 3/3 2/4\nf 5/5 6/5 7/5 8/5\nf 1/5 2/5 6/5 5/5\nf 2/5 3/5 7/5 6/5\n"
                              "f 3/5 4/5 8/5 7/5\nf 4/5 1/5 5/5 8/5\n";
/* A cube split at every edge (as exported at UV seams), with uvs, per-face normals and materials. */
static const char assets[] =
    "mtllib m.mtl\nv -1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv 1 -1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\n"
    "v -1 1 1\nv -1 -1 -1\nv 1 -1 -1\nv 1 -1 1\nv -1 -1 1\nv 1 -1 -1\nv 1 1 -1\nv 1 1 1\n"
    "v 1 -1 1\nv 1 1 -1\nv -1 1 -1\nv -1 1 1\nv 1 1 1\nv -1 1 -1\nv -1 -1 -1\nv -1 -1 1\n"
    "v -1 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 1 0 0\n"
    "vn 0 1 0\nvn -1 0 0\no box\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
    "f 5/1/2 6/2/2 7/3/2 8/4/2\nf 9/1/3 10/2/3 11/3/3 12/4/3\ng top\nusemtl blue\n"
    "f 13/1/4 14/2/4 15/3/4 16/4/4\nf 17/1/5 18/2/5 19/3/5 20/4/5\n"
    "f 21/1/6 22/2/6 23/3/6 24/4/6\n";

typedef struct run {
    int status;     /* exit status, or 128 + signal */
    long allocs;    /* allocations counted by the shim */
    char *out, *err;
    size_t out_len, file_len;
    char *file;     /* the output file's bytes, NULL when absent */
} run;

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap + 1);
    for (size_t k; b && (k = fread(b + n, 1, cap - n, f)) > 0;) {
        n += k;
        if (n == cap) b = realloc(b, (cap *= 2) + 1);
    }
    fclose(f);
    if (b) b[n] = 0;
    if (len) *len = n;
    return b;
}

static void run_free(run *r)
{
    free(r->out);
    free(r->err);
    free(r->file);
    memset(r, 0, sizeof *r);
}

/* Run subshade argv (NULL-terminated) in dir with allocation fail_at failing
 * (0: none); output (relative to dir) is the file it writes, or NULL. */
static void run_one(run *r, char *const *args, long fail_at, const char *output)
{
    memset(r, 0, sizeof *r);
    char outp[600], errp[600], cnt[600], file[600];
    snprintf(outp, sizeof outp, "%s/stdout", dir);
    snprintf(errp, sizeof errp, "%s/stderr", dir);
    snprintf(cnt, sizeof cnt, "%s/count", dir);
    if (output) snprintf(file, sizeof file, "%s/%s", dir, output), remove(file);
    char e_pre[600], e_fail[64], e_cnt[620];
    snprintf(e_pre, sizeof e_pre, "LD_PRELOAD=%s", shim);
    snprintf(e_fail, sizeof e_fail, "SS_FAIL_ALLOC=%ld", fail_at);
    snprintf(e_cnt, sizeof e_cnt, "SS_COUNT_ALLOC=%s", cnt);
    char *envp[] = { e_pre, e_fail, e_cnt, "LC_ALL=C", NULL };
    char *argv[32];
    int n = 0;
    argv[n++] = exe;
    for (; args[n - 1] && n < 31; n++) argv[n] = args[n - 1];
    argv[n] = NULL;
    pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir) || !freopen(outp, "w", stdout) || !freopen(errp, "w", stderr)) _exit(99);
        alarm(60);
        execve(exe, argv, envp);
        _exit(98);
    }
    int ws = 0;
    waitpid(pid, &ws, 0);
    r->status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
    r->out = slurp(outp, &r->out_len);
    r->err = slurp(errp, NULL);
    char *c = slurp(cnt, NULL);
    r->allocs = c ? atol(c) : -1;
    free(c);
    remove(cnt);
    if (output) r->file = slurp(file, &r->file_len);
}

/* Files in dir besides the input, stdout, stderr and keep. */
static int stray_files(const char *keep, char *name, size_t cap)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    while (d && (e = readdir(d))) {
        const char *s = e->d_name;
        if (!strcmp(s, ".") || !strcmp(s, "..") || !strcmp(s, "cube.obj") || !strcmp(s, "cubes.obj") ||
            !strcmp(s, "stdout") || !strcmp(s, "stderr") || !strcmp(s, "cube_uv.obj") ||
            !strcmp(s, "assets.obj") || (keep && !strcmp(s, keep)))
            continue;
        snprintf(name, cap, "%s", s);
        n++;
    }
    if (d) closedir(d);
    return n;
}

/* Fail every allocation of the command in turn; returns the number of runs. */
static long sweep(char *const *args, const char *output)
{
    run ref, r;
    run_one(&ref, args, 0, output);
    CHECK(ref.status == 0 && ref.allocs > 10, "%s without failures: status %d, %ld allocations: %s", args[0],
          ref.status, ref.allocs, ref.err ? ref.err : "");
    CHECK(!output || ref.file, "%s wrote no %s", args[0], output);
    long total = ref.allocs, bad = 0;
    for (long n = 1; n <= total + 2 && bad < 5; n++) {
        run_one(&r, args, n, output);
        char stray[256] = "";
        int ok;
        if (r.status == 0) {
            ok = output ? r.file && r.file_len == ref.file_len && !memcmp(r.file, ref.file, ref.file_len)
                        : r.out_len == ref.out_len && !memcmp(r.out, ref.out, ref.out_len);
            ok = ok && !stray_files(output, stray, sizeof stray);
        } else {
            ok = r.status == 2 && r.err && strstr(r.err, "out of memory") && !r.file &&
                 !stray_files(NULL, stray, sizeof stray);
        }
        if (!ok) {
            bad++;
            CHECK(ok, "%s, allocation %ld of %ld failing: status %d%s%s, stray '%s', stderr: %.300s", args[0], n,
                  total, r.status, r.status == 0 ? " but a different result" : "",
                  r.status != 0 && r.file ? " and an output file" : "", stray, r.err ? r.err : "");
        }
        if (r.file) {
            char f[600];
            snprintf(f, sizeof f, "%s/%s", dir, output);
            remove(f);
        }
        run_free(&r);
    }
    run_free(&ref);
    return total;
}

static int setup(void)
{
    if (SANITIZED) return -1;
    const char *build = getenv("SS_BUILD");
    if (!build || !*build) build = "build";
    char cwd[400];
    if (!getcwd(cwd, sizeof cwd)) return -1;
    snprintf(shim, sizeof shim, "%s%s%s/tools/failalloc.so", build[0] == '/' ? "" : cwd, build[0] == '/' ? "" : "/", build);
    snprintf(exe, sizeof exe, "%s%s%s/subshade", build[0] == '/' ? "" : cwd, build[0] == '/' ? "" : "/", build);
    if (access(shim, R_OK) || access(exe, X_OK)) return -1;
    dir = cli_tmpdir();
    cli_write_file(dir, "cube.obj", cube);
    /* a second cube touching the first at vertex 7 (1 1 1): the non-manifold split's paths */
    char two[1200];
    snprintf(two, sizeof two, "%sv 3 1 1\nv 3 3 1\nv 1 3 1\nv 1 1 3\nv 3 1 3\nv 3 3 3\nv 1 3 3\n"
             "f 7 11 10 9\nf 12 13 14 15\nf 7 9 13 12\nf 9 10 14 13\nf 10 11 15 14\nf 11 7 12 15\n", cube);
    cli_write_file(dir, "cubes.obj", two);
    cli_write_file(dir, "cube_uv.obj", cube_uv);
    cli_write_file(dir, "assets.obj", assets);
    return 0;
}

#define SKIP_UNLESS_READY()                                                                                  \
    do {                                                                                                     \
        if (SANITIZED) SS_SKIP("AddressSanitizer replaces malloc, so the failing-allocation shim cannot be " \
                               "preloaded (the plain build runs this sweep)");                               \
        if (!dir) SS_SKIP("tools/failalloc.so is not built (make all-tests builds it)");                     \
    } while (0)

SS_TEST(subdivide_limit_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "subdivide", "cube.obj", "-o", "out.obj", "--limit", "--levels", "2", NULL };
    CHECK(sweep(a, "out.obj") > 0, "no allocations counted");
    char *b[] = { "subdivide", "cube.obj", "-o", "out.ply", "--limit", "--levels", "2", "--threads", "2", NULL };
    CHECK(sweep(b, "out.ply") > 0, "no allocations counted");
}

SS_TEST(non_manifold_input_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "subdivide", "cubes.obj", "-o", "out.obj", "--limit", "--levels", "2", NULL };
    CHECK(sweep(a, "out.obj") > 0, "no allocations counted");
    char *b[] = { "shade", "cubes.obj", "-o", "out.ply", "--levels", "2", NULL };
    CHECK(sweep(b, "out.ply") > 0, "no allocations counted");
}

SS_TEST(shade_all_fields_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "shade", "cube.obj", "-o", "out.ply", "--all-fields", "--levels", "2", NULL };
    CHECK(sweep(a, "out.ply") > 0, "no allocations counted");
}

SS_TEST(gltf_outputs_survive_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "shade", "cube.obj", "-o", "out.glb", "--all-fields", "--levels", "2", NULL };
    CHECK(sweep(a, "out.glb") > 0, "no allocations counted");
    char *b[] = { "subdivide", "cube.obj", "-o", "out.gltf", "--limit", "--levels", "1", NULL };
    CHECK(sweep(b, "out.gltf") > 0, "no allocations counted");
}

SS_TEST(shade_sectors_survive_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    /* the cube with a crease loop round the middle and a semi-sharp dart, for a while: the
     * per-sector shading */
    char sharp[sizeof cube + 128];
    snprintf(sharp, sizeof sharp, "%st crease 8/4/0 0 1 1 5 5 4 4 0 10 10 10 10\nt crease 2/1/0 2 3 1.5\n", cube);
    cli_write_file(dir, "cube.obj", sharp);
    char *a[] = { "shade", "cube.obj", "-o", "out.ply", "--all-fields", "--levels", "2", NULL };
    CHECK(sweep(a, "out.ply") > 0, "no allocations counted");
    cli_write_file(dir, "cube.obj", cube);
}

SS_TEST(uvs_survive_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "subdivide", "cube_uv.obj", "-o", "out.obj", "--limit", "--levels", "2", "--uv-linear", "none", NULL };
    CHECK(sweep(a, "out.obj") > 0, "no allocations counted");
    char *b[] = { "shade", "cube_uv.obj", "-o", "out.ply", "--levels", "2", NULL };
    CHECK(sweep(b, "out.ply") > 0, "no allocations counted");
}

SS_TEST(render_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "render", "cube.obj", "-o", "out.png", "--levels", "2", "--size", "48x48", "--wire", "control",
                  NULL };
    CHECK(sweep(a, "out.png") > 0, "no allocations counted");
    /* the level-L sharp edges of the refined wire (a refiner of its own) */
    char *b[] = { "render", "cube.obj", "-o", "out.png", "--levels", "2", "--size", "48x48", "--wire", "refined",
                  NULL };
    CHECK(sweep(b, "out.png") > 0, "no allocations counted");
}

SS_TEST(compare_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "compare", "cube.obj", "-o", "out.png", "--levels", "2", "--size", "48x48", "--sweep", "p=1,2",
                  NULL };
    CHECK(sweep(a, "out.png") > 0, "no allocations counted");
    /* the automatic isophote count, the single ev cell and a focused camera */
    char *b[] = { "compare", "cube.obj", "-o", "out.png", "--levels", "2", "--size", "32x32", "--modes",
                  "isophotes,ev", "--fields", "nL,A4", "--focus-vertex", "3", NULL };
    CHECK(sweep(b, "out.png") > 0, "no allocations counted");
}

SS_TEST(info_json_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "info", "cube.obj", "--json", NULL };
    CHECK(sweep(a, NULL) > 0, "no allocations counted");
}

SS_TEST(analyze_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "analyze", "smoothness", "cube.obj", "--from", "2", "--to", "4", "--json", NULL };
    CHECK(sweep(a, NULL) > 0, "no allocations counted");
    char *b[] = { "analyze", "eigen", "--valence", "3,5", "--scheme", "both", "--csv", NULL };
    CHECK(sweep(b, NULL) > 0, "no allocations counted");
}

/* The viewer page: shading, the refined sharp edges (--sharpen-angle tags
 * the cube's 12 edges) and the compressed data block. */
SS_TEST(view_survives_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "view", "cube.obj", "-o", "out.html", "--levels", "2", "--sharpen-angle", "60", NULL };
    run ref;
    run_one(&ref, a, 0, "out.html");
    int missing = ref.status == 2 && ref.err && strstr(ref.err, "built without the viewer");
    run_free(&ref);
    char f[600];
    snprintf(f, sizeof f, "%s/out.html", dir);
    remove(f);
    if (missing) SS_SKIP("the build had no node/npm, so 'subshade view' has no page to write");
    CHECK(sweep(a, "out.html") > 0, "no allocations counted");
}

SS_TEST(asset_paths_survive_every_failed_allocation)
{
    SKIP_UNLESS_READY();
    char *a[] = { "subdivide", "assets.obj", "-o", "out.obj", "--weld", "--triangles", "--levels", "2", NULL };
    CHECK(sweep(a, "out.obj") > 0, "no allocations counted");
    char *b[] = { "shade", "assets.obj", "-o", "out.ply", "--weld", "1e-6", "--normals-from", "input", "--levels", "1",
                  "--weight-name", "quality", "--triangles", NULL };
    CHECK(sweep(b, "out.ply") > 0, "no allocations counted");
    char *c[] = { "shade", "assets.obj", "-o", "out.obj", "--levels", "1", "--triangulate", "--scheme", "loop", NULL };
    CHECK(sweep(c, "out.obj") > 0, "no allocations counted");
    char *d[] = { "info", "assets.obj", NULL };
    CHECK(sweep(d, NULL) > 0, "no allocations counted");
}

int main(void)
{
    setup();
    SS_RUN(subdivide_limit_survives_every_failed_allocation);
    SS_RUN(non_manifold_input_survives_every_failed_allocation);
    SS_RUN(shade_all_fields_survives_every_failed_allocation);
    SS_RUN(gltf_outputs_survive_every_failed_allocation);
    SS_RUN(shade_sectors_survive_every_failed_allocation);
    SS_RUN(uvs_survive_every_failed_allocation);
    SS_RUN(render_survives_every_failed_allocation);
    SS_RUN(compare_survives_every_failed_allocation);
    SS_RUN(info_json_survives_every_failed_allocation);
    SS_RUN(analyze_survives_every_failed_allocation);
    SS_RUN(view_survives_every_failed_allocation);
    SS_RUN(asset_paths_survive_every_failed_allocation);
    SS_TEST_EXIT();
}
