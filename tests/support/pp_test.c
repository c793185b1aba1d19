#include "pp_test.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int pp_test_checks_failed_ = 0;
static int tests_passed = 0, tests_failed = 0;
static const char *current = "?";

void pp_test_fail_(const char *file, int line, const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "%s:%d: [%s] ", file, line, current);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    ++pp_test_checks_failed_;
}

void pp_test_run_(const char *name, void (*fn)(void)) {
    int before = pp_test_checks_failed_;
    current = name;
    fn();
    if (pp_test_checks_failed_ == before) {
        ++tests_passed;
        printf("ok   %s\n", name);
    } else {
        ++tests_failed;
        printf("FAIL %s\n", name);
    }
    fflush(stdout);
}

int pp_test_finish(void) {
    printf("%d passed, %d failed\n", tests_passed, tests_failed);
    return tests_failed ? 1 : 0;
}

void pp_test_skip(const char *why) {
    printf("SKIP: %s\n", why);
    exit(77);
}

int pp_test_shared_path(const char *rel, char *out, size_t out_size) {
    struct stat st;
#ifdef PP_SHARED_DIR
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : PP_SHARED_DIR;
#else
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : "../shared";
#endif
    int n = snprintf(out, out_size, "%s/data/%s", base, rel);
    if (n < 0 || (size_t)n >= out_size) return 0;
    return stat(out, &st) == 0;
}

char *pp_test_manifest_text(const char *path, const char *shared_base, size_t *out_size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char buf[16384];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    const int longer = fgetc(f) != EOF;   /* a manifest this size is not a test's: refuse, never cut */
    fclose(f);
    if (longer) return NULL;
    buf[n] = '\0';
    const char *needle = "../../../../shared";
    size_t cap = n * 4 + 4096, used = 0;
    char *out = malloc(cap);
    if (!out) return NULL;
    for (const char *s = buf; *s;) {
        const char *hit = strstr(s, needle);
        size_t keep = hit ? (size_t)(hit - s) : strlen(s);
        memcpy(out + used, s, keep);
        used += keep;
        if (!hit) break;
        size_t bl = strlen(shared_base);
        if (used + bl + 1 >= cap) break;
        memcpy(out + used, shared_base, bl);
        used += bl;
        s = hit + strlen(needle);
    }
    out[used] = '\0';
    *out_size = used;
    return out;
}
