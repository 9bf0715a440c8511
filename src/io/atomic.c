/* Temporary-name-then-rename output files (see atomic.h). */
#define _GNU_SOURCE /* O_DIRECTORY, realpath; mkstemp is POSIX */
#include "io/atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

/* Temporaries being written, for the signal handler: fixed buffers, since a
 * handler may neither allocate nor lock. */
enum { SLOTS = 8, SLOT_PATH = 4096 };
static char slot_path[SLOTS][SLOT_PATH];
static atomic_int slot_used[SLOTS]; /* 0 free, 1 taken (path being copied), 2 armed */
static const int cleanup_signals[] = { SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGXFSZ };
static atomic_int handlers_installed;

static void on_signal(int sig)
{
    int saved = errno;
    for (int i = 0; i < SLOTS; i++)
        if (atomic_load(&slot_used[i]) == 2) unlink(slot_path[i]);
    /* then what the signal would have done: the default action */
    signal(sig, SIG_DFL);
    raise(sig);
    errno = saved;
}

static void install_handlers(void)
{
    if (atomic_exchange(&handlers_installed, 1)) return;
    for (size_t i = 0; i < sizeof cleanup_signals / sizeof cleanup_signals[0]; i++) {
        struct sigaction old, sa;
        if (sigaction(cleanup_signals[i], NULL, &old) != 0 || old.sa_handler != SIG_DFL ||
            (old.sa_flags & SA_SIGINFO))
            continue; /* the program has its own plans for this signal */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (size_t k = 0; k < sizeof cleanup_signals / sizeof cleanup_signals[0]; k++)
            sigaddset(&sa.sa_mask, cleanup_signals[k]);
        sigaction(cleanup_signals[i], &sa, NULL);
    }
}

static int slot_take(const char *tmp)
{
    if (strlen(tmp) >= SLOT_PATH) return -1;
    for (int i = 0; i < SLOTS; i++) {
        int expect = 0;
        if (atomic_compare_exchange_strong(&slot_used[i], &expect, 1)) {
            memcpy(slot_path[i], tmp, strlen(tmp) + 1);
            atomic_store(&slot_used[i], 2);
            return i;
        }
    }
    return -1;
}

static void slot_release(int i)
{
    if (i >= 0) atomic_store(&slot_used[i], 0);
}

static ss_result sys_error(ss_error *err, int e, const char *name, const char *what)
{
    if (e == ENOMEM) return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory %s", name, what);
    return ss_error_set(err, SS_ERR_IO, "%s: cannot %s: %s", name, what, strerror(e));
}

/* The directory part of path ("." when none), heap. */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) memcpy(d, path, n), d[n] = 0;
    return d;
}

/* The final name with links followed (a link to a file yet to be made
 * gives that file's name), heap; NULL with errno set. */
static char *resolve(const char *path)
{
    char *cur = strdup(path);
    for (int hops = 0; cur; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode)) return cur;
        if (hops == 40) {
            free(cur);
            errno = ELOOP;
            return NULL;
        }
        char target[4096];
        ssize_t n = readlink(cur, target, sizeof target - 1);
        if (n < 0) {
            free(cur);
            return NULL;
        }
        target[n] = 0;
        char *next;
        if (target[0] == '/' || !strchr(cur, '/')) {
            next = strdup(target);
        } else { /* relative to the link's directory */
            size_t d = (size_t)(strrchr(cur, '/') - cur) + 1;
            next = malloc(d + (size_t)n + 1);
            if (next) memcpy(next, cur, d), memcpy(next + d, target, (size_t)n + 1);
        }
        free(cur);
        cur = next;
    }
    errno = ENOMEM;
    return NULL;
}

ss_result ss_atomic_check(const char *path, ss_error *err)
{
    if (!path || !*path) return ss_error_set(err, SS_ERR_ARG, "no output path");
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (!*base) return ss_error_set(err, SS_ERR_IO, "%s: is a directory, not a file name", path);
    if (strlen(base) > NAME_MAX)
        return ss_error_set(err, SS_ERR_IO, "%s: the file name is longer than %d bytes", path, NAME_MAX);
    char *real = resolve(path);
    if (!real) return sys_error(err, errno, path, "follow the symbolic link");
    struct stat st;
    ss_result r = SS_OK;
    if (stat(real, &st) == 0 && S_ISDIR(st.st_mode)) {
        r = ss_error_set(err, SS_ERR_IO, "%s: is a directory", path);
    } else if (stat(real, &st) != 0 || S_ISREG(st.st_mode)) {
        char *dir = dir_of(real);
        if (!dir) r = ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
        else if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
            r = ss_error_set(err, SS_ERR_IO, "%s: the directory %s does not exist%s", path, dir,
                             strcmp(real, path) ? " (where the symbolic link points)" : "");
        else if (access(dir, W_OK | X_OK) != 0)
            r = ss_error_set(err, SS_ERR_IO, "%s: cannot write in the directory %s: %s", path, dir,
                             strerror(errno));
        free(dir);
    }
    free(real);
    return r;
}

/* A leftover older than this, unlocked, is not being written even when a
 * process with its PID runs (the PID was reused): a writer holds its lock
 * until it closes, and renames right after. */
#define LEFTOVER_AGE_S 10

/* Does some process hold a lock on the file at full (its writer)?  -1 when
 * it cannot be told (no fcntl locks there, e.g. on some network file
 * systems), and the file is then kept. */
static int writer_holds(const char *full)
{
    int fd = open(full, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return -1;
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    int held = fcntl(fd, F_GETLK, &fl) != 0 ? -1 : fl.l_type != F_UNLCK;
    close(fd);
    return held;
}

/* Remove "PREFIX-PID-XXXXXX" files in dir left by earlier writes of the same
 * output (a SIGKILL or power loss): those of processes that no longer run,
 * and those nobody holds the lock of any more that were last written
 * LEFTOVER_AGE_S ago or earlier (their PID is another process's now). */
static void remove_leftovers(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    if (!d) return;
    size_t n = strlen(prefix);
    for (struct dirent *e; (e = readdir(d));) {
        const char *s = e->d_name;
        if (strncmp(s, prefix, n) || s[n] != '-') continue;
        char *end;
        long pid = strtol(s + n + 1, &end, 10);
        if (pid <= 0 || *end != '-' || strlen(end + 1) != 6 || pid == (long)getpid()) continue;
        int gone = kill((pid_t)pid, 0) != 0 && errno == ESRCH;
        size_t len = strlen(dir) + 1 + strlen(s) + 1;
        char *full = malloc(len);
        if (!full) break;
        snprintf(full, len, "%s/%s", dir, s);
        struct stat st;
        if (lstat(full, &st) == 0 && S_ISREG(st.st_mode) &&
            (gone || (time(NULL) - st.st_mtime >= LEFTOVER_AGE_S && writer_holds(full) == 0)))
            unlink(full);
        free(full);
    }
    closedir(d);
}

ss_result ss_atomic_open(ss_atomic_file *a, const char *path, int no_sync, ss_error *err)
{
    memset(a, 0, sizeof *a);
    a->name = path;
    a->slot = -1;
    a->no_sync = no_sync;
    ss_result r = ss_atomic_check(path, err);
    if (r) return r;
    if (!(a->path = resolve(path))) return sys_error(err, errno, path, "follow the symbolic link");
    struct stat st;
    int exists = stat(a->path, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) { /* a device, FIFO or socket: write straight in */
        if (!(a->f = fopen(a->path, "wb"))) {
            r = sys_error(err, errno, path, "open");
            free(a->path);
            a->path = NULL;
        }
        return r;
    }
    mode_t mask = umask(0);
    umask(mask);
    mode_t mode = exists ? (st.st_mode & 07777) : (0666 & ~mask);

    /* dir/BASE.tmp-PID-XXXXXX, BASE cut so the name stays within NAME_MAX */
    char *dir = dir_of(a->path);
    const char *base = strrchr(a->path, '/');
    base = base ? base + 1 : a->path;
    char suffix[48];
    int slen = snprintf(suffix, sizeof suffix, ".tmp-%ld-XXXXXX", (long)getpid());
    size_t blen = strlen(base);
    if (blen + (size_t)slen > NAME_MAX) blen = NAME_MAX - (size_t)slen;
    size_t dlen = dir ? strlen(dir) : 0;
    if (dir) a->tmp_path = malloc(dlen + 1 + blen + (size_t)slen + 1);
    if (!a->tmp_path) {
        free(dir);
        free(a->path);
        a->path = NULL;
        return ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory", path);
    }
    snprintf(a->tmp_path, dlen + 1 + blen + 1, "%s/%s", dir, base);
    memcpy(a->tmp_path + dlen + 1 + blen, suffix, (size_t)slen + 1);
    /* the prefix without "-PID-XXXXXX": what an earlier run would have used */
    a->tmp_path[dlen + 1 + blen + 4] = 0;
    remove_leftovers(dir, a->tmp_path + dlen + 1);
    a->tmp_path[dlen + 1 + blen + 4] = '-';
    free(dir);

    install_handlers();
    /* the signal handler must know the name before the file exists */
    int fd = -1;
    a->slot = slot_take(a->tmp_path);
    if (a->slot >= 0) {
        /* mkstemp writes the name in place; the slot's copy is refreshed */
        sigset_t all, old;
        sigfillset(&all);
        pthread_sigmask(SIG_BLOCK, &all, &old);
        fd = mkstemp(a->tmp_path);
        if (fd >= 0) memcpy(slot_path[a->slot], a->tmp_path, strlen(a->tmp_path) + 1);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
    } else {
        fd = mkstemp(a->tmp_path);
    }
    if (fd < 0) {
        r = sys_error(err, errno, path, "create the temporary file");
        slot_release(a->slot);
        free(a->tmp_path);
        free(a->path);
        memset(a, 0, sizeof *a);
        return r;
    }
    (void)fchmod(fd, mode); /* mkstemp makes it private */
    struct flock fl; /* held until close or death: later runs tell a writer from a leftover by it */
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    (void)fcntl(fd, F_SETLK, &fl);
    if (!(a->f = fdopen(fd, "wb"))) {
        r = sys_error(err, errno, path, "create the temporary file");
        close(fd);
        unlink(a->tmp_path);
        slot_release(a->slot);
        free(a->tmp_path);
        free(a->path);
        memset(a, 0, sizeof *a);
        return r;
    }
    setvbuf(a->f, NULL, _IOFBF, 1 << 20); /* writers emit many small pieces */
    return SS_OK;
}

/* fsync the directory holding path so the rename itself is durable. */
static void sync_dir(const char *path)
{
    char *dir = dir_of(path);
    if (!dir) return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

ss_result ss_atomic_close(ss_atomic_file *a, int ok, ss_error *err)
{
    ss_result r = SS_OK;
    if (!a->f) return ss_error_set(err, SS_ERR_IO, "%s: not open", a->name ? a->name : "output");
    int failed = ferror(a->f), e = failed ? EIO : 0;
    if (!failed && fflush(a->f) != 0) failed = 1, e = errno;
    /* data on disk before the name points at it: a crash leaves the old file or the new, never an empty one */
    if (ok && !failed && a->tmp_path && !a->no_sync && fsync(fileno(a->f)) != 0 && errno != EINVAL)
        failed = 1, e = errno;
    if (fclose(a->f) != 0 && !failed) failed = 1, e = errno;
    a->f = NULL;
    if (ok && failed) r = e == ENOMEM ? ss_error_set(err, SS_ERR_NOMEM, "%s: out of memory writing", a->name)
                                      : ss_error_set(err, SS_ERR_IO, "%s: write failed: %s", a->name, strerror(e));
    if (a->tmp_path) {
        if (ok && !failed && rename(a->tmp_path, a->path) != 0) {
            r = ss_error_set(err, SS_ERR_IO, "%s: cannot rename the finished file into place: %s", a->name,
                             strerror(errno));
            failed = 1;
        }
        if (!ok || failed) unlink(a->tmp_path);
        else if (!a->no_sync) sync_dir(a->path);
        slot_release(a->slot);
    }
    free(a->tmp_path);
    free(a->path);
    a->tmp_path = a->path = NULL;
    a->slot = -1;
    return r;
}
