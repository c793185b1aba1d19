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
