/* The memory budget: --max-memory on every command that does heavy work,
 * parsed strictly and reported in readable units; estimates that count
 * what the job holds (every result of a sweep, the --limit arrays); a
 * default that honours ulimit -v and a real cgroup's limit; refusals before the work (a sheet too
 * wide, an output that is a directory). */
#include "check.h"
#include "cli_run.h"

#include <errno.h>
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

int main(void)
{
    dir = cli_tmpdir();
    snprintf(cube, sizeof cube, "%s",
             cli_write_file(dir, "cube.obj",
                            "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    SS_RUN(max_memory_is_parsed_strictly);
    SS_RUN(every_heavy_command_takes_max_memory);
    SS_RUN(a_sweep_is_estimated_with_every_result_it_holds);
    SS_RUN(limit_arrays_are_in_the_estimate);
    SS_RUN(default_budget_honours_ulimit_v);
    SS_RUN(default_budget_honours_a_cgroup_limit);
    SS_RUN(a_sheet_too_wide_is_refused_before_rendering);
    char p[600];
    snprintf(p, sizeof p, "%s/x.obj", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.ply", dir), remove(p);
    snprintf(p, sizeof p, "%s/x.png", dir), remove(p);
    remove(cube);
    rmdir(dir);
    SS_TEST_EXIT();
}
