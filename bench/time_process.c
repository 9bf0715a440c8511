/* time_process - the wall time and peak memory of one whole command.
 *
 *   time_process CMD [ARG...]
 *
 * Runs CMD with its output discarded and prints one line for bench/run.sh:
 * "RESULT first_total_ms=T peak_kb=K status=S", T from just before the
 * fork to the end of the wait (start, run and exit of the process), K the
 * child's ru_maxrss.  Measured here rather than by the shell, whose own
 * process starts would be counted. */
#define _DEFAULT_SOURCE /* wait4 */
#include <fcntl.h>
#include <stdio.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: time_process CMD [ARG...]\n");
        return 2;
    }
    double t0 = now_ms();
    pid_t pid = fork();
    if (pid < 0) {
        perror("time_process: fork");
        return 1;
    }
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0) dup2(null, 1), dup2(null, 2);
        execvp(argv[1], argv + 1);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid) {
        perror("time_process: wait");
        return 1;
    }
    double t1 = now_ms();
    printf("RESULT first_total_ms=%.3f peak_kb=%ld status=%d\n", t1 - t0, ru.ru_maxrss,
           WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    return 0;
}
