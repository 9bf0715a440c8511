/* tests/check.h - the tiny test framework every tests/test_*.c uses.
 *
 * A test file defines cases with SS_TEST(name) { ... } and lists them in
 * main via SS_RUN(name).  CHECK(cond, fmt, ...) records a failure with a
 * message and keeps going; SS_SKIP(why) marks the case skipped (used only
 * when an oracle such as OpenSubdiv is absent - the reason is printed).
 * Output: one line per case, "PASS name", "FAIL name: ..." or "SKIP name:
 * ...", read by tests/run_tests.sh. */
#ifndef SS_TEST_CHECK_H
#define SS_TEST_CHECK_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

static int ss_test_failed_;
static int ss_test_skipped_;
static char ss_test_skip_why_[256];
static int ss_test_total_fail_;

#define SS_TEST(name) static void test_##name(void)
#define CHECK(cond, ...)                                                         \
    do {                                                                         \
        if (!(cond)) {                                                           \
            if (ss_test_failed_ < 5) {                                           \
                fprintf(stderr, "  %s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
                fprintf(stderr, __VA_ARGS__);                                    \
                fputc('\n', stderr);                                             \
            }                                                                    \
            ss_test_failed_++;                                                   \
        }                                                                        \
    } while (0)
#define SS_SKIP(...)                                                             \
    do {                                                                         \
        ss_test_skipped_ = 1;                                                    \
        snprintf(ss_test_skip_why_, sizeof ss_test_skip_why_, __VA_ARGS__);     \
        return;                                                                  \
    } while (0)
#define SS_RUN(name)                                                             \
    do {                                                                         \
        ss_test_failed_ = 0;                                                     \
        ss_test_skipped_ = 0;                                                    \
        fflush(stdout);                                                          \
        test_##name();                                                           \
        if (ss_test_failed_) {                                                   \
            printf("FAIL %s: %d checks failed\n", #name, ss_test_failed_);       \
            ss_test_total_fail_++;                                               \
        } else if (ss_test_skipped_)                                             \
            printf("SKIP %s: %s\n", #name, ss_test_skip_why_);                   \
        else                                                                     \
            printf("PASS %s\n", #name);                                          \
        fflush(stdout);                                                          \
    } while (0)
#define SS_TEST_EXIT() return ss_test_total_fail_ ? 1 : 0
#endif
