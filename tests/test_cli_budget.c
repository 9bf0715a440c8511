/* The memory budget: --max-memory on every command that does heavy work,
 * parsed strictly and reported in readable units; estimates that count
 * what the job holds (every result of a sweep, the --limit arrays); a
 * default that honours ulimit -v and a real cgroup's limit; refusals before the work (a sheet too
 * wide, an output that is a directory); and each kind of job (sharp edges,
 * texture coordinates, the writers' options) peaking within a budget just
 * above its estimate. */
#define _DEFAULT_SOURCE /* wait4: the peak memory of one child */
#include "check.h"
#include "cli_run.h"

#include <errno.h>
#include <stdint.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static const char *dir;
static char cube[600];

static int contains(const char *s, const char *sub) { return strstr(s, sub) != NULL; }

static int run(cli_result *r, const char *fmt, const char *extra)
{
    char args[2000];
    snprintf(args, sizeof args, fmt, cube, dir, extra);
    return cli_run(r, args);
}

SS_TEST(max_memory_is_parsed_strictly)
{
    cli_result r;
    static const char *const bad[] = { "1e-9", "0x10M", "-5M", "0", "12Q", "M", "1e3" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char opt[64];
        snprintf(opt, sizeof opt, "--max-memory %s", bad[i]);
        CHECK(run(&r, "subdivide '%s' -o '%s/x.obj' %s", opt) == 2 && contains(r.err, "--max-memory must be a size"),
              "'%s' accepted: %d %s", bad[i], r.status, r.err);
    }
    CHECK(run(&r, "subdivide '%s' -o '%s/x.obj' %s", "--max-memory 1.5G") == 0, "1.5G: %s", r.err);
    CHECK(run(&r, "subdivide '%s' -o '%s/x.obj' %s", "--max-memory 64MiB") == 0, "64MiB: %s", r.err);
    /* one byte: the refusal says so in bytes, not "0.0 MiB" */
    CHECK(run(&r, "subdivide '%s' -o '%s/x.obj' %s", "--max-memory 1") == 2 && contains(r.err, "1 bytes") &&
              !contains(r.err, "0.0 MiB"),
          "--max-memory 1: %s", r.err);
}

SS_TEST(every_heavy_command_takes_max_memory)
{
    cli_result r;
    static const char *const cmds[] = {
        "shade '%s' -o '%s/x.ply' --levels 6 %s",
        "render '%s' -o '%s/x.png' --levels 6 %s",
        "compare '%s' -o '%s/x.png' --levels 6 %s",
        "subdivide '%s' -o '%s/x.obj' --levels 6 %s",
    };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        CHECK(run(&r, cmds[i], "--max-memory 2M") == 2 && contains(r.err, "above the memory budget of 2.0 MiB") &&
                  contains(r.err, "--max-memory"),
              "%s: %d %s", cmds[i], r.status, r.err);
        CHECK(!contains(r.out, "wrote"), "%s wrote something", cmds[i]);
    }
    /* analyze smoothness lowers its deepest level to fit (or says it cannot) */
    CHECK(run(&r, "analyze smoothness '%s' --from 3 --to 6 %s%s", "--max-memory 1M") == 2 && contains(r.err, "memory"),
          "analyze smoothness: %d %s", r.status, r.err);
}

SS_TEST(a_sweep_is_estimated_with_every_result_it_holds)
{
    cli_result r;
    /* find a budget where one run fits and sixteen do not */
    CHECK(run(&r, "compare '%s' -o '%s/x.png' --levels 6 --size 32x32 %s", "--max-memory 24M") == 0,
          "one run in 24M: %s", r.err);
    CHECK(run(&r, "compare '%s' -o '%s/x.png' --levels 6 --size 32x32 %s",
              "--max-memory 24M --sweep p=0.5,1,1.5,2,2.5,3,3.5,4,4.5,5,5.5,6,6.5,7,7.5,8") == 2 &&
              contains(r.err, "sweep"),
          "sixteen runs in 24M: %d %s", r.status, r.err);
}

SS_TEST(limit_arrays_are_in_the_estimate)
{
    cli_result r;
    /* level 7 of a cube: 98306 vertices, 48 bytes each for the limit positions and normals (4.5 MiB) */
    CHECK(run(&r, "subdivide '%s' -o '%s/x.ply' --levels 7 %s", "--max-memory 64M") == 0, "%s", r.err);
    int plain = 0, with_limit = 0;
    for (int mib = 4; mib <= 64 && (!plain || !with_limit); mib++) {
        char opt[64];
        snprintf(opt, sizeof opt, "--max-memory %dM", mib);
        if (!plain && run(&r, "subdivide '%s' -o '%s/x.ply' --levels 7 %s", opt) == 0) plain = mib;
        snprintf(opt, sizeof opt, "--max-memory %dM --limit", mib);
        if (!with_limit && run(&r, "subdivide '%s' -o '%s/x.ply' --levels 7 %s", opt) == 0) with_limit = mib;
    }
    CHECK(plain && with_limit >= plain + 4, "smallest budget: %d MiB plain, %d MiB with --limit", plain, with_limit);
}

#ifndef __has_feature
#define __has_feature(x) 0
#endif
SS_TEST(default_budget_honours_ulimit_v)
{
#if defined(__SANITIZE_ADDRESS__) || __has_feature(address_sanitizer)
    SS_SKIP("AddressSanitizer reserves terabytes of address space, so it cannot start under ulimit -v");
#endif
    /* under a 1 GiB address space a level-11 cube (about 3 GiB) is refused at once, naming the limit */
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "ulimit -v 1048576 && %s/subshade subdivide '%s' -o '%s/x.obj' --levels 11 2>&1",
             getenv("SS_BUILD") ? getenv("SS_BUILD") : "build", cube, dir);
    time_t t0 = time(NULL);
    FILE *p = popen(cmd, "r");
    char out[4096] = "";
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = 0;
    int st = p ? pclose(p) : -1;
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2 && contains(out, "ulimit"), "status %d: %s", st, out);
    CHECK(time(NULL) - t0 <= 2, "took %ld s to refuse", (long)(time(NULL) - t0));
}

/* The memory cgroup directory of this process (v1 memory controller or v2
 * unified hierarchy) into out; 0 when there is none it can see. */
static int own_memory_cgroup(char *out, size_t cap, int *v2)
{
    FILE *f = fopen("/proc/self/cgroup", "r");
    if (!f) return 0;
    char line[1024], g1[900] = "", g2[900] = "";
    int h1 = 0, h2 = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        const char *m = strstr(line, ":memory:");
        if (m) h1 = snprintf(g1, sizeof g1, "%s", m + 8) >= 0;
        if (!strncmp(line, "0::", 3)) h2 = snprintf(g2, sizeof g2, "%s", line + 3) >= 0;
    }
    fclose(f);
    char probe[1200];
    if (h1) {
        snprintf(out, cap, "/sys/fs/cgroup/memory%s", g1);
        snprintf(probe, sizeof probe, "%s/memory.limit_in_bytes", out);
        if (access(probe, W_OK) == 0) return *v2 = 0, 1;
    }
    const char *mounts[] = { "/sys/fs/cgroup", "/sys/fs/cgroup/unified" };
    for (int i = 0; h2 && i < 2; i++) {
        snprintf(out, cap, "%s%s", mounts[i], strcmp(g2, "/") ? g2 : "");
        snprintf(probe, sizeof probe, "%s/cgroup.subtree_control", out);
        FILE *c = fopen(probe, "r");
        char ctl[256] = "";
        if (c) { if (!fgets(ctl, sizeof ctl, c)) ctl[0] = 0; fclose(c); }
        if (strstr(ctl, "memory")) return *v2 = 1, 1;
    }
    return 0;
}

static int write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok ? 0 : -1;
}

SS_TEST(default_budget_honours_a_cgroup_limit)
{
    /* a real child cgroup of this process's own, limited to 64 MiB: a level-9 cube
       (about 190 MiB) run inside it without --max-memory is refused at once, against a budget of at most 64 MiB */
    if (geteuid() != 0) SS_SKIP("creating a memory cgroup needs root");
    char parent[1000], group[1100], file[1200];
    int v2 = 0;
    if (!own_memory_cgroup(parent, sizeof parent, &v2))
        SS_SKIP("no writable memory cgroup (v1 memory controller or v2 with memory delegated) is visible");
    snprintf(group, sizeof group, "%s/subshade_test_%ld", parent, (long)getpid());
    if (mkdir(group, 0755) != 0) SS_SKIP("cannot create the cgroup %.150s: %s", group, strerror(errno));
    snprintf(file, sizeof file, "%s/%s", group, v2 ? "memory.max" : "memory.limit_in_bytes");
    if (write_text(file, "67108864\n") != 0) {
        rmdir(group);
        SS_SKIP("cannot set %.150s: %s", file, strerror(errno));
    }
    char out_path[700], cmd[2400];
    snprintf(out_path, sizeof out_path, "%s/cg.txt", dir);
    snprintf(cmd, sizeof cmd, "%s/subshade subdivide '%s' -o '%s/cg.obj' --levels 9 > '%s' 2>&1",
             getenv("SS_BUILD") ? getenv("SS_BUILD") : "build", cube, dir, out_path);
    snprintf(file, sizeof file, "%s/cgroup.procs", group);
    time_t t0 = time(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        char me[32];
        snprintf(me, sizeof me, "%ld\n", (long)getpid());
        if (write_text(file, me) != 0) _exit(99);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(98);
    }
    int st = -1;
    if (pid > 0) waitpid(pid, &st, 0);
    rmdir(group);
    char out[4096] = "";
    FILE *f = fopen(out_path, "r");
    size_t n = f ? fread(out, 1, sizeof out - 1, f) : 0;
    out[n] = 0;
    if (f) fclose(f);
    if (WIFEXITED(st) && WEXITSTATUS(st) == 99) SS_SKIP("cannot move a process into %.150s", group);
    double budget = -1;
    const char *b = strstr(out, "memory budget of ");
    if (b) budget = atof(b + strlen("memory budget of "));
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2 && contains(out, "cgroup"), "status %d: %s", st, out);
    CHECK(b && contains(b, "MiB") && budget > 0 && budget <= 64, "budget not within the cgroup's 64 MiB: %s", out);
    CHECK(time(NULL) - t0 <= 2, "took %ld s to refuse", (long)(time(NULL) - t0));
}

SS_TEST(a_sheet_too_wide_is_refused_before_rendering)
{
    cli_result r;
    time_t t0 = time(NULL);
    CHECK(run(&r, "compare '%s' -o '%s/x.png' --levels 2 %s", "--size 4096x4096 --fields nL,nS,A1,A2,A3,A4") == 2 &&
              contains(r.err, "16384"),
          "%d %s", r.status, r.err);
    CHECK(time(NULL) - t0 <= 1, "took %ld s to refuse", (long)(time(NULL) - t0));
}

/* ---- the estimate against the peak of each kind of job ------------------ */

static char sharp_box[600], semi_box[600], sharp_tris[600], uv_grid[600], sharp_uv_grid[600];

/* A cube of n x n quads a side; every edge tagged with sharpness s (s > 0),
 * or as triangles (two a quad) when tris. */
static const char *write_box(const char *name, int n, double s, int tris)
{
    static char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return NULL;
    int side = n + 1, nv = 0;
    int *id = malloc(sizeof *id * side * side * side);
    for (int i = 0; i < side * side * side; i++) id[i] = -1;
    for (int x = 0; x <= n; x++)
        for (int y = 0; y <= n; y++)
            for (int z = 0; z <= n; z++)
                if (x == 0 || x == n || y == 0 || y == n || z == 0 || z == n) {
                    id[(x * side + y) * side + z] = nv++;
                    fprintf(f, "v %g %g %g\n", 2.0 * x / n - 1, 2.0 * y / n - 1, 2.0 * z / n - 1);
                }
    for (int axis = 0; axis < 3; axis++)
        for (int at = 0; at <= n; at += n)
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    int q[4], d[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
                    for (int k = 0; k < 4; k++) {
                        int p[3];
                        p[axis] = at, p[(axis + 1) % 3] = i + d[k][0], p[(axis + 2) % 3] = j + d[k][1];
                        q[at ? k : 3 - k] = id[(p[0] * side + p[1]) * side + p[2]] + 1;
                    }
                    if (tris) fprintf(f, "f %d %d %d\nf %d %d %d\n", q[0], q[1], q[2], q[0], q[2], q[3]);
                    else fprintf(f, "f %d %d %d %d\n", q[0], q[1], q[2], q[3]);
                    /* the face's edges (each tagged from both sides: the larger value counts) */
                    for (int k = 0; k < 4; k++)
                        fprintf(f, "t crease 2/1/0 %d %d %g\n", q[k] - 1, q[(k + 1) % 4] - 1, s);
                    if (tris) fprintf(f, "t crease 2/1/0 %d %d %g\n", q[0] - 1, q[2] - 1, s);
                }
    free(id);
    return fclose(f) == 0 ? path : NULL;
}

/* An n x n grid of quads with a texture coordinate at every vertex; with
 * crease, its middle row and column of edges infinitely sharp. */
static const char *write_uv_grid(const char *name, int n, int crease)
{
    static char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return NULL;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++)
            fprintf(f, "v %g %g %g\nvt %g %g\n", (double)i / n, (double)j / n, 0.1 * ((i * j) % 3), (double)i / n,
                    (double)j / n);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * (n + 1) + i + 1, b = a + 1, c = b + n + 1, d = a + n + 1;
            fprintf(f, "f %d/%d %d/%d %d/%d %d/%d\n", a, a, b, b, c, c, d, d);
        }
    for (int i = 0; crease && i < n; i++) {
        int a = n / 2 * (n + 1) + i, b = i * (n + 1) + n / 2;
        fprintf(f, "t crease 2/1/0 %d %d 10\nt crease 2/1/0 %d %d 10\n", a, a + 1, b, b + n + 1);
    }
    return fclose(f) == 0 ? path : NULL;
}

/* Run `subshade ARGS` in a fresh process: its status, stderr and peak
 * resident memory (the process and what it waited for) in bytes. */
static int run_measured(const char *args, uint64_t *peak, char *err, size_t cap)
{
    char cmd[3000], err_path[700];
    snprintf(err_path, sizeof err_path, "%s/err.txt", dir);
    snprintf(cmd, sizeof cmd, "%s/subshade %s >/dev/null 2>'%s' </dev/null",
             getenv("SS_BUILD") ? getenv("SS_BUILD") : "build", args, err_path);
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    int st = -1;
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    if (pid < 0 || wait4(pid, &st, 0, &ru) != pid) return -1;
    *peak = (uint64_t)ru.ru_maxrss * 1024;
    FILE *f = fopen(err_path, "r");
    size_t n = f ? fread(err, 1, cap - 1, f) : 0;
    err[n] = 0;
    if (f) fclose(f);
    remove(err_path);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The estimate a refusal names ("would need about 12.3 MiB"), in bytes; 0 when none. */
static double estimate_of(const char *err)
{
    const char *s = strstr(err, "would need about ");
    if (!s) return 0;
    char unit[8] = "";
    double v = 0;
    if (sscanf(s + strlen("would need about "), "%lf %7s", &v, unit) != 2) return 0;
    return v * (unit[0] == 'G' ? 1073741824.0 : unit[0] == 'M' ? 1048576.0 : unit[0] == 'K' ? 1024.0 : 1);
}

/* One job: its estimate (from a refusal under a budget the size of the
 * file), then a run under a budget just above it, which must be accepted
 * and peak within it, and a run under half of it, refused before the work. */
static void check_job(const char *mesh, const char *cmd, const char *out, const char *args)
{
    char a[2000], err[4096];
    uint64_t peak = 0, file = 0;
    struct stat st;
    if (stat(mesh, &st) == 0) file = (uint64_t)st.st_size;
    snprintf(a, sizeof a, "%s '%s' -o '%s/%s' %s --max-memory %llu", cmd, mesh, dir, out, args,
             (unsigned long long)file + 1024);
    int status = run_measured(a, &peak, err, sizeof err);
    double est = estimate_of(err);
    CHECK(status == 2 && est > 0, "%s %s: no estimate: %d %s", cmd, args, status, err);
    if (est <= 0) return;
    /* just above the estimate (it is printed to 0.1 MiB) */
    uint64_t budget = (uint64_t)(est * 1.005) + 128 * 1024;
    snprintf(a, sizeof a, "%s '%s' -o '%s/%s' %s --max-memory %llu", cmd, mesh, dir, out, args,
             (unsigned long long)budget);
    status = run_measured(a, &peak, err, sizeof err);
    CHECK(status == 0, "%s %s: refused or failed under %llu bytes: %d %s", cmd, args, (unsigned long long)budget,
          status, err);
    CHECK(peak <= budget, "%s %s: peak %.1f MiB above the budget of %.1f MiB it was accepted under", cmd, args,
          peak / 1048576.0, budget / 1048576.0);
    /* tight: not far above what the job holds */
    CHECK(est <= 1.3 * (double)peak, "%s %s: estimate %.1f MiB is %.2f times the peak %.1f MiB", cmd, args,
          est / 1048576.0, est / (double)peak, peak / 1048576.0);
    char out_path[700];
    snprintf(out_path, sizeof out_path, "%s/%s", dir, out);
    remove(out_path);
    snprintf(a, sizeof a, "%s '%s' -o '%s/%s' %s --max-memory %llu", cmd, mesh, dir, out, args,
             (unsigned long long)(est / 2));
    uint64_t refused_peak = 0;
    status = run_measured(a, &refused_peak, err, sizeof err);
    CHECK(status == 2 && contains(err, "above the memory budget"), "%s %s: half the estimate: %d %s", cmd, args,
          status, err);
    CHECK(access(out_path, F_OK) != 0, "%s %s: refused but wrote %s", cmd, args, out_path);
    /* refused before the work: it held little more than the mesh */
    CHECK(refused_peak < (uint64_t)(est / 4), "%s %s: the refusal peaked at %.1f MiB of the job's %.1f MiB", cmd,
          args, refused_peak / 1048576.0, est / 1048576.0);
}

/* A child's peak starts at what this process held when it forked: too much
 * of it (under valgrind) and the children's peaks say nothing. */
static int too_big_to_fork_from(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) != 0 || ru.ru_maxrss > 16 * 1024;
}

static int sanitized(void)
{
#if defined(__SANITIZE_ADDRESS__) || __has_feature(address_sanitizer)
    return 1;
#else
    return 0;
#endif
}

SS_TEST(sharp_meshes_stay_within_their_estimate)
{
    if (sanitized()) SS_SKIP("AddressSanitizer's shadow memory is not in the estimate");
    if (too_big_to_fork_from()) SS_SKIP("this process holds over 16 MiB, which its children's peaks start from");
    if (!sharp_box[0] || !semi_box[0] || !sharp_tris[0]) SS_SKIP("could not write the test meshes to %s", dir);
    /* every level's sector tables, level L's rings, each level's edge sharpness */
    check_job(sharp_box, "shade", "x.ply", "--levels 5");
    check_job(sharp_box, "shade", "x.ply", "--levels 5 --all-fields");
    check_job(semi_box, "shade", "x.ply", "--levels 5");
    check_job(sharp_tris, "shade", "x.ply", "--levels 5");
    check_job(sharp_box, "render", "x.png", "--levels 5 --size 256x256");
    check_job(sharp_box, "compare", "x.png", "--levels 5 --size 128x128");
    check_job(sharp_box, "compare", "x.png", "--levels 4 --size 128x128 --sweep p=0.5,1,2,4");
    check_job(sharp_box, "view", "x.html", "--levels 5");
    check_job(sharp_box, "subdivide", "x.ply", "--levels 6");
    check_job(sharp_box, "subdivide", "x.ply", "--levels 6 --limit");
    /* the writers' corner split and welding */
    check_job(sharp_box, "shade", "x.glb", "--levels 5");
    check_job(sharp_box, "shade", "x.obj", "--levels 5 --triangles");
    check_job(sharp_box, "shade", "x.ply", "--levels 5 --weld");
}

SS_TEST(meshes_with_uvs_stay_within_their_estimate)
{
    if (sanitized()) SS_SKIP("AddressSanitizer's shadow memory is not in the estimate");
    if (too_big_to_fork_from()) SS_SKIP("this process holds over 16 MiB, which its children's peaks start from");
    if (!uv_grid[0] || !sharp_uv_grid[0]) SS_SKIP("could not write the test meshes to %s", dir);
    /* the face-varying channel of every level; --limit keeps level L's rings for it */
    check_job(uv_grid, "subdivide", "x.ply", "--levels 5");
    check_job(uv_grid, "subdivide", "x.ply", "--levels 5 --limit");
    check_job(uv_grid, "shade", "x.ply", "--levels 5");
    check_job(uv_grid, "shade", "x.ply", "--levels 5 --all-fields");
    check_job(uv_grid, "shade", "x.glb", "--levels 5");
    check_job(sharp_uv_grid, "shade", "x.ply", "--levels 5");
    check_job(sharp_uv_grid, "view", "x.html", "--levels 5");
}

/* Smooth meshes at the sizes where the writer's 4 MiB buffer is touched whole
 * but the arrays are still small: the limit's and every field's jobs peak
 * while writing. */
SS_TEST(smooth_limit_and_all_fields_jobs_stay_within_their_estimate)
{
    if (sanitized()) SS_SKIP("AddressSanitizer's shadow memory is not in the estimate");
    if (too_big_to_fork_from()) SS_SKIP("this process holds over 16 MiB, which its children's peaks start from");
    check_job(cube, "subdivide", "x.ply", "--levels 7 --limit");
    check_job(cube, "subdivide", "x.ply", "--levels 8 --limit");
    check_job(cube, "shade", "x.ply", "--levels 7 --all-fields");
}

int main(void)
{
    dir = cli_tmpdir();
    snprintf(cube, sizeof cube, "%s",
             cli_write_file(dir, "cube.obj",
                            "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    char p[600];
    SS_RUN(max_memory_is_parsed_strictly);
    SS_RUN(every_heavy_command_takes_max_memory);
    SS_RUN(a_sweep_is_estimated_with_every_result_it_holds);
    SS_RUN(limit_arrays_are_in_the_estimate);
    SS_RUN(default_budget_honours_ulimit_v);
    SS_RUN(default_budget_honours_a_cgroup_limit);
    SS_RUN(a_sheet_too_wide_is_refused_before_rendering);
    const char *p0;
    if ((p0 = write_box("sharp_box.obj", 4, 10, 0))) snprintf(sharp_box, sizeof sharp_box, "%s", p0);
    if ((p0 = write_box("semi_box.obj", 4, 2.5, 0))) snprintf(semi_box, sizeof semi_box, "%s", p0);
    if ((p0 = write_box("sharp_tris.obj", 4, 10, 1))) snprintf(sharp_tris, sizeof sharp_tris, "%s", p0);
    if ((p0 = write_uv_grid("uv_grid.obj", 12, 0))) snprintf(uv_grid, sizeof uv_grid, "%s", p0);
    if ((p0 = write_uv_grid("sharp_uv_grid.obj", 12, 1))) snprintf(sharp_uv_grid, sizeof sharp_uv_grid, "%s", p0);
    SS_RUN(sharp_meshes_stay_within_their_estimate);
    SS_RUN(meshes_with_uvs_stay_within_their_estimate);
    SS_RUN(smooth_limit_and_all_fields_jobs_stay_within_their_estimate);
    remove(sharp_box), remove(semi_box), remove(sharp_tris), remove(uv_grid), remove(sharp_uv_grid);
    snprintf(p, sizeof p, "%s/x.glb", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.html", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.obj", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.ply", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.png", dir), remove(p);
    remove(cube);
    rmdir(dir);
    SS_TEST_EXIT();
}
