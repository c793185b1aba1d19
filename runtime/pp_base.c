/* pp_base.c: result names, diagnostics, allocator plumbing. */
#include "pp_base.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *pp_result_name(pp_result r) {
    static const char *const names[PP_RESULT_COUNT_] = {
        "PP_OK", "PP_ERR_INVALID_ARGUMENT", "PP_ERR_OUT_OF_MEMORY", "PP_ERR_IO",
        "PP_ERR_TRUNCATED", "PP_ERR_BAD_MAGIC", "PP_ERR_VERSION", "PP_ERR_ENDIAN",
        "PP_ERR_CHECKSUM", "PP_ERR_CORRUPT", "PP_ERR_PARSE", "PP_ERR_SCHEMA",
        "PP_ERR_NOT_FOUND", "PP_ERR_UNSUPPORTED", "PP_ERR_TYPE", "PP_ERR_LIMIT",
        "PP_ERR_INTERNAL",
    };
    if ((unsigned)r >= (unsigned)PP_RESULT_COUNT_) return "PP_ERR_UNKNOWN";
    return names[r];
}

pp_result pp_diag_set(pp_diag *diag, pp_result code, const char *file, int line, int col,
                      const char *fmt, ...) {
    if (!diag) return code;
    diag->code = code;
    diag->line = line;
    diag->col = col;
    diag->file[0] = '\0';
    if (file) {
        size_t n = strlen(file);
        if (n >= sizeof diag->file) n = sizeof diag->file - 1;
        memcpy(diag->file, file, n);
        diag->file[n] = '\0';
    }
    char body[sizeof diag->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    /* prefix first, then the body appended by hand (truncation is intended and silent) */
    size_t used = 0;
    int k = 0;
    if (file && line > 0)
        k = snprintf(diag->message, sizeof diag->message, "%.200s:%d:%d: error: ", diag->file, line,
                     col > 0 ? col : 1);
    else if (file && file[0])
        k = snprintf(diag->message, sizeof diag->message, "%.200s: ", diag->file);
    else
        diag->message[0] = '\0';
    if (k > 0) used = (size_t)k < sizeof diag->message ? (size_t)k : sizeof diag->message - 1;
    size_t blen = strlen(body);
    if (blen > sizeof diag->message - 1 - used) blen = sizeof diag->message - 1 - used;
    memcpy(diag->message + used, body, blen);
    diag->message[used + blen] = '\0';
    return code;
}

static void *libc_alloc(size_t size, size_t align, void *user) {
    (void)user;
    if (align < sizeof(void *)) align = sizeof(void *);
    size_t rounded = (size + align - 1) & ~(align - 1);
    if (rounded < size) return NULL;
    return aligned_alloc(align, rounded ? rounded : align);
}

static void libc_free(void *ptr, void *user) {
    (void)user;
    free(ptr);
}

pp_allocator pp_allocator_resolve(const pp_allocator *a_or_null) {
    pp_allocator a = {libc_alloc, libc_free, NULL};
    if (a_or_null && a_or_null->alloc && a_or_null->free) a = *a_or_null;
    return a;
}

void *pp_alloc(const pp_allocator *a, size_t size, size_t align) {
    pp_allocator r = pp_allocator_resolve(a);
    return r.alloc(size, align, r.user);
}

void pp_free(const pp_allocator *a, void *ptr) {
    if (!ptr) return;
    pp_allocator r = pp_allocator_resolve(a);
    r.free(ptr, r.user);
}

pp_result pp_file_read_text(const char *path, size_t max_size, const pp_allocator *allocator_or_null,
                            const char *what, char **out_text, size_t *out_size, pp_diag *diag) {
    *out_text = NULL;
    *out_size = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot open the %s file", what);
    const pp_allocator a = pp_allocator_resolve(allocator_or_null);
    size_t cap = max_size + 1;
    if (fseek(f, 0, SEEK_END) == 0) {
        long end = ftell(f);
        if (end >= 0 && (unsigned long)end < max_size) cap = (size_t)end + 1;
        if (fseek(f, 0, SEEK_SET) != 0) cap = 0;
    }
    if (cap == 0) {
        fclose(f);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot rewind the %s file", what);
    }
    char *buf = (char *)a.alloc(cap, 16, a.user);
    if (!buf) {
        fclose(f);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory (file buffer)");
    }
    size_t n = fread(buf, 1, cap, f);
    bool bad = ferror(f) != 0;
    if (!bad && n == cap && cap <= max_size && fgetc(f) != EOF) bad = true; /* grew while reading */
    fclose(f);
    pp_result r = PP_OK;
    if (bad) r = pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "read error");
    else if (n > max_size) r = pp_diag_set(diag, PP_ERR_LIMIT, path, 0, 0, "file larger than %zu bytes", max_size);
    if (r != PP_OK) {
        a.free(buf, a.user);
        return r;
    }
    *out_text = buf;
    *out_size = n;
    return PP_OK;
}

static int cmp_float(const void *a, const void *b) {
    const float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

float pp_median(float *v, uint32_t n) {
    if (n == 0) return 0.0f;
    qsort(v, n, sizeof(float), cmp_float);
    return (n & 1u) ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
}
