/* pp_test.h: the project's minimal test harness (plain ctest executables).
 *
 *   static void test_something(void) { PP_CHECK(1 + 1 == 2); PP_CHECK_NEAR(x, 1.0, 1e-6); }
 *   int main(void) { PP_RUN(test_something); return pp_test_finish(); }
 *
 * A check that fails prints file:line and the expression and marks the test failed;
 * execution continues. pp_test_finish prints "N passed, N failed" and returns the exit
 * code (0 all passed, 1 some failed). pp_test_skip() exits 77 (ctest SKIP_RETURN_CODE),
 * for tests whose data (../shared) is absent.
 */
#ifndef PP_TEST_H
#define PP_TEST_H

#include <stdio.h>
#include <math.h>

extern int pp_test_checks_failed_;
void pp_test_fail_(const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void pp_test_run_(const char *name, void (*fn)(void));
int pp_test_finish(void);
void pp_test_skip(const char *why);
/* Returns 1 when ../shared/data/<rel> exists (path written to out), else 0. */
int pp_test_shared_path(const char *rel, char *out, size_t out_size);
/* A bake manifest's text (NUL-terminated, *out_size bytes, malloc'd: free() it) with every
 * "../../../../shared" (the test manifests' way to ../shared) replaced by shared_base, so
 * that a checkout without ../shared beside it can still name the shared directory; NULL
 * when the file cannot be read or memory runs out. */
char *pp_test_manifest_text(const char *path, const char *shared_base, size_t *out_size);

#define PP_CHECK(cond) \
    do { if (!(cond)) pp_test_fail_(__FILE__, __LINE__, "check failed: %s", #cond); } while (0)
#define PP_CHECK_MSG(cond, ...) \
    do { if (!(cond)) pp_test_fail_(__FILE__, __LINE__, __VA_ARGS__); } while (0)
#define PP_CHECK_NEAR(a, b, tol)                                                              \
    do {                                                                                      \
        double pp_a_ = (double)(a), pp_b_ = (double)(b), pp_t_ = (double)(tol);               \
        if (!(fabs(pp_a_ - pp_b_) <= pp_t_))                                                  \
            pp_test_fail_(__FILE__, __LINE__, "%s = %.9g, expected %s = %.9g (tol %.3g)", #a, \
                          pp_a_, #b, pp_b_, pp_t_);                                           \
    } while (0)
#define PP_CHECK_EQ_INT(a, b)                                                                   \
    do {                                                                                        \
        long long pp_a_ = (long long)(a), pp_b_ = (long long)(b);                               \
        if (pp_a_ != pp_b_)                                                                     \
            pp_test_fail_(__FILE__, __LINE__, "%s = %lld, expected %s = %lld", #a, pp_a_, #b, pp_b_); \
    } while (0)
#define PP_RUN(fn) pp_test_run_(#fn, fn)

#endif
