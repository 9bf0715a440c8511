/* Output files are never left half-written or behind, and never replace
 * what they should not: signals during the write remove the temporary, a
 * SIGKILL leftover is removed by the next write of the same output (also
 * when its PID was reused), the
 * umask and a replaced file's mode are honoured, links are followed,
 * devices written into, directories refused before any work, and a name at
 * the file-name limit works. */
#include "check.h"
#include "cli_run.h"
#include "subshade/io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static const char *dir;
static char exe[512];

static const char cube[] = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

static int contains(const char *s, const char *sub) { return s && strstr(s, sub) != NULL; }

/* Names in dir containing ".tmp-" (temporaries); the last one in name. */
static int temporaries(char *name, size_t cap)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        if (strstr(e->d_name, ".tmp-")) {
            if (name) snprintf(name, cap, "%s", e->d_name);
            n++;
        }
    if (d) closedir(d);
    return n;
}

static void sleep_ms(int ms)
{
    struct timespec ts = { ms / 1000, (long)(ms % 1000) * 1000000L };
    nanosleep(&ts, NULL);
}

/* Start `subshade subdivide cube.obj -o OUT --levels N` in dir; fsize_limit
 * (bytes, 0: none) is the child's RLIMIT_FSIZE. */
static pid_t start_subdivide(const char *out, const char *levels, rlim_t fsize_limit)
{
    pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir) || !freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(99);
        if (fsize_limit) {
            struct rlimit rl = { fsize_limit, fsize_limit };
            setrlimit(RLIMIT_FSIZE, &rl);
        }
        execl(exe, exe, "subdivide", "cube.obj", "-o", out, "--levels", levels, (char *)NULL);
        _exit(98);
    }
    return pid;
}

/* Wait for pid; returns the signal that ended it, 0 when it exited. */
static int wait_signal(pid_t pid, int *exit_status)
{
    int ws = 0;
    waitpid(pid, &ws, 0);
    if (exit_status) *exit_status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    return WIFSIGNALED(ws) ? WTERMSIG(ws) : 0;
}

/* Wait up to 20 s for a temporary to appear; 1 when it did. */
static int wait_for_temporary(void)
{
    for (int i = 0; i < 4000; i++) {
        if (temporaries(NULL, 0)) return 1;
        sleep_ms(5);
    }
    return 0;
}

static const char *path_in(const char *name)
{
    static char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

SS_TEST(signals_during_the_write_remove_the_temporary)
{
    static const int sigs[] = { SIGTERM, SIGINT, SIGHUP };
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        remove(path_in("big.obj"));
        pid_t pid = start_subdivide("big.obj", "7", 0);
        int seen = wait_for_temporary();
        CHECK(seen, "no temporary appeared while writing");
        kill(pid, sigs[k]);
        int sig = wait_signal(pid, NULL);
        char left[300] = "";
        CHECK(sig == sigs[k] || !seen, "signal %d: the process ended by signal %d (the signal's own action expected)",
              sigs[k], sig);
        CHECK(temporaries(left, sizeof left) == 0, "signal %d left %s behind", sigs[k], left);
        struct stat st;
        CHECK(stat(path_in("big.obj"), &st) != 0, "signal %d: a (partial) big.obj exists", sigs[k]);
    }
}

SS_TEST(file_size_limit_removes_the_temporary)
{
    remove(path_in("big.obj"));
    pid_t pid = start_subdivide("big.obj", "5", 64 * 1024);
    int sig = wait_signal(pid, NULL);
    char left[300] = "";
    CHECK(sig == SIGXFSZ, "ended by signal %d, not SIGXFSZ", sig);
    CHECK(temporaries(left, sizeof left) == 0, "SIGXFSZ left %s behind", left);
    struct stat st;
    CHECK(stat(path_in("big.obj"), &st) != 0, "a partial big.obj exists");
}

SS_TEST(sigkill_leftover_is_removed_by_the_next_write)
{
    remove(path_in("big.obj"));
    pid_t pid = start_subdivide("big.obj", "7", 0);
    CHECK(wait_for_temporary(), "no temporary appeared while writing");
    kill(pid, SIGKILL);
    wait_signal(pid, NULL);
    char left[300] = "";
    CHECK(temporaries(left, sizeof left) == 1, "SIGKILL cannot clean up, yet no temporary was left");
    int status = 0;
    wait_signal(start_subdivide("big.obj", "1", 0), &status);
    CHECK(status == 0, "the next run failed: %d", status);
    CHECK(temporaries(left, sizeof left) == 0, "the next run left %s in place", left);
    remove(path_in("big.obj"));
}

/* A SIGKILL leftover whose PID now belongs to a live process (here: this
 * test's own) is still removed once nobody holds its lock; a locked one,
 * its writer alive, is kept. */
SS_TEST(leftover_with_a_reused_pid_is_removed)
{
    char name[300], locked[300];
    snprintf(name, sizeof name, "%s/reuse.obj.tmp-%ld-AbC123", dir, (long)getpid());
    snprintf(locked, sizeof locked, "%s/reuse.obj.tmp-%ld-XyZ789", dir, (long)getpid());
    FILE *f = fopen(name, "w");
    int lfd = open(locked, O_RDWR | O_CREAT, 0644);
    CHECK(f && lfd >= 0, "cannot make the leftovers");
    if (!f || lfd < 0) return;
    fputs("partial", f);
    fclose(f);
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    CHECK(fcntl(lfd, F_SETLK, &fl) == 0, "cannot lock: %s", strerror(errno));
    struct timeval old[2] = { { time(NULL) - 3600, 0 }, { time(NULL) - 3600, 0 } };
    CHECK(utimes(name, old) == 0 && utimes(locked, old) == 0, "utimes: %s", strerror(errno));
    int status = 0;
    wait_signal(start_subdivide("reuse.obj", "1", 0), &status);
    CHECK(status == 0, "the run failed: %d", status);
    struct stat st;
    CHECK(stat(name, &st) != 0, "the unlocked leftover of a live PID is still there");
    CHECK(stat(locked, &st) == 0, "a temporary whose writer holds its lock was removed");
    close(lfd);
    remove(locked);
    remove(path_in("reuse.obj"));
}

static unsigned mode_of(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (unsigned)(st.st_mode & 07777) : 0u;
}

SS_TEST(new_files_honour_the_umask_and_replaced_files_keep_their_mode)
{
    static const char *const names[] = { "m.obj", "m.ply", "m.png" };
    char args[1200];
    cli_result r;
    mode_t old = umask(027);
    for (int i = 0; i < 3; i++) {
        remove(path_in(names[i]));
        snprintf(args, sizeof args, "%s '%s/cube.obj' -o '%s' --levels 1%s", i == 2 ? "render" : "subdivide", dir,
                 path_in(names[i]), i == 2 ? " --size 32x32" : "");
        CHECK(cli_run(&r, args) == 0, "%s: %s", names[i], r.err);
        CHECK(mode_of(path_in(names[i])) == 0640, "%s under umask 027: mode %o, not 640", names[i],
              mode_of(path_in(names[i])));
        chmod(path_in(names[i]), 0604);
        CHECK(cli_run(&r, args) == 0, "%s again: %s", names[i], r.err);
        CHECK(mode_of(path_in(names[i])) == 0604, "%s replaced: mode %o, not the old 604", names[i],
              mode_of(path_in(names[i])));
        remove(path_in(names[i]));
    }
    umask(old);
}

SS_TEST(links_are_followed_and_devices_written_into)
{
    char args[1200];
    cli_result r;
    remove(path_in("target.obj"));
    remove(path_in("link.obj"));
    CHECK(symlink("target.obj", path_in("link.obj")) == 0, "symlink: %s", strerror(errno));
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s' --levels 1", dir, path_in("link.obj"));
    CHECK(cli_run(&r, args) == 0, "through a link: %s", r.err);
    struct stat st;
    CHECK(lstat(path_in("link.obj"), &st) == 0 && S_ISLNK(st.st_mode), "the link was replaced by a file");
    CHECK(stat(path_in("target.obj"), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 100,
          "the link's target was not written");
    remove(path_in("link.obj"));
    remove(path_in("target.obj"));
    /* a link into a missing directory: refused, nothing created */
    CHECK(symlink("nowhere/x.obj", path_in("dangling.obj")) == 0, "symlink");
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s'", dir, path_in("dangling.obj"));
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "dangling.obj") && contains(r.err, "symbolic link"), "dangling: %d %s",
          r.status, r.err);
    remove(path_in("dangling.obj"));
    /* a link to a device: written into, the device stays */
    CHECK(symlink("/dev/null", path_in("null.ply")) == 0, "symlink");
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s' --levels 1", dir, path_in("null.ply"));
    CHECK(cli_run(&r, args) == 0, "into /dev/null: %s", r.err);
    CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode), "/dev/null is no longer a device");
    CHECK(temporaries(NULL, 0) == 0, "a temporary was left beside the link");
    remove(path_in("null.ply"));
}

SS_TEST(a_directory_at_the_output_is_refused_before_the_work)
{
    char args[1200];
    cli_result r;
    static const char *const cmds[] = { "subdivide", "shade", "render", "compare" };
    for (int i = 0; i < 4; i++) {
        const char *name = i < 2 ? "d.obj" : "d.png";
        mkdir(path_in(name), 0755);
        /* level 9 would take seconds and gigabytes: refused at once */
        snprintf(args, sizeof args, "%s '%s/cube.obj' -o '%s' --levels 9", cmds[i], dir, path_in(name));
        time_t t0 = time(NULL);
        CHECK(cli_run(&r, args) == 2 && contains(r.err, "is a directory"), "%s: %d %s", cmds[i], r.status, r.err);
        CHECK(time(NULL) - t0 <= 1, "%s took %ld s to refuse", cmds[i], (long)(time(NULL) - t0));
        rmdir(path_in(name));
    }
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s/no/such/dir/x.obj'", dir, dir);
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "does not exist"), "missing directory: %s", r.err);
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s/.obj'", dir, dir);
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "no name before the extension"), ".obj: %s", r.err);
}

SS_TEST(a_name_at_the_file_name_limit_works)
{
    char name[256], args[1400];
    memset(name, 'n', 251);
    memcpy(name + 251, ".obj", 5); /* 255 bytes: the limit */
    cli_result r;
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s' --levels 1", dir, path_in(name));
    CHECK(cli_run(&r, args) == 0, "a 255-byte name: %s", r.err);
    struct stat st;
    CHECK(stat(path_in(name), &st) == 0 && st.st_size > 100, "not written");
    CHECK(temporaries(NULL, 0) == 0, "a temporary was left");
    remove(path_in(name));
    memset(name, 'n', 246);
    memcpy(name + 246, ".obj", 5); /* 250 bytes */
    snprintf(args, sizeof args, "subdivide '%s/cube.obj' -o '%s' --levels 1 --no-fsync", dir, path_in(name));
    CHECK(cli_run(&r, args) == 0, "a 250-byte name: %s", r.err);
    remove(path_in(name));
}

SS_TEST(the_output_api_follows_the_same_rules)
{
    /* a caller's own format: written whole or not at all, with the umask's mode */
    ss_output *o;
    FILE *f;
    ss_error err = { 0 };
    mode_t old = umask(077);
    CHECK(ss_output_open(&o, &f, path_in("page.html"), 1, &err) == SS_OK, "%s", err.message);
    CHECK(temporaries(NULL, 0) == 1, "no temporary while writing");
    fputs("<html></html>\n", f);
    struct stat st;
    CHECK(stat(path_in("page.html"), &st) != 0, "the name exists before the close");
    CHECK(ss_output_close(o, 1, &err) == SS_OK, "%s", err.message);
    CHECK(stat(path_in("page.html"), &st) == 0 && st.st_size == 14 && (st.st_mode & 0777) == 0600,
          "size %lld mode %o", (long long)st.st_size, (unsigned)(st.st_mode & 0777));
    umask(old);
    CHECK(ss_output_open(&o, &f, path_in("page.html"), 0, &err) == SS_OK, "%s", err.message);
    fputs("half", f);
    ss_output_close(o, 0, NULL);
    CHECK(stat(path_in("page.html"), &st) == 0 && st.st_size == 14, "an abandoned write changed the file");
    CHECK(temporaries(NULL, 0) == 0, "an abandoned write left its temporary");
    remove(path_in("page.html"));
    CHECK(ss_output_open(&o, &f, dir, 0, &err) == SS_ERR_IO && contains(err.message, "is a directory") && !o,
          "a directory: %s", err.message);
}

int main(void)
{
    const char *build = getenv("SS_BUILD");
    if (!build || !*build) build = "build";
    char cwd[400];
    if (!getcwd(cwd, sizeof cwd)) return 1;
    snprintf(exe, sizeof exe, "%s%s%s/subshade", build[0] == '/' ? "" : cwd, build[0] == '/' ? "" : "/", build);
    dir = cli_tmpdir();
    cli_write_file(dir, "cube.obj", cube);
    SS_RUN(signals_during_the_write_remove_the_temporary);
    SS_RUN(file_size_limit_removes_the_temporary);
    SS_RUN(sigkill_leftover_is_removed_by_the_next_write);
    SS_RUN(leftover_with_a_reused_pid_is_removed);
    SS_RUN(new_files_honour_the_umask_and_replaced_files_keep_their_mode);
    SS_RUN(links_are_followed_and_devices_written_into);
    SS_RUN(a_directory_at_the_output_is_refused_before_the_work);
    SS_RUN(a_name_at_the_file_name_limit_works);
    SS_RUN(the_output_api_follows_the_same_rules);
    remove(path_in("cube.obj"));
    rmdir(dir);
    SS_TEST_EXIT();
}
