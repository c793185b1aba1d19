/* pp_base.h: result codes, diagnostics and allocators shared by every PuppetPhone module.
 *
 * Error model
 *   Every fallible call returns a pp_result. PP_OK is 0; the other codes are stable
 *   (tests compare codes, never messages). A caller-owned pp_diag (may be NULL) receives
 *   a human message naming the problem and, for text content, file:line:col.
 *   Programming errors (NULL where the contract forbids it) are asserts.
 *
 * Allocation
 *   Modules that allocate take a pp_allocator (zero-initialised = libc malloc/free) and
 *   store it in the object they create; there is no process-global allocator setter.
 *
 * Threading
 *   Nothing here holds global state; every function is reentrant.
 *
 * Usage
 *   pp_diag diag = {0};
 *   pp_pack *pack = NULL;
 *   if (pp_pack_load_file("puppet.pack", NULL, &pack, &diag) != PP_OK)
 *       fprintf(stderr, "%s\n", diag.message);    // "puppet.pack: section CLIP: checksum mismatch"
 */
#ifndef PP_BASE_H
#define PP_BASE_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PP_VERSION_MAJOR 0
#define PP_VERSION_MINOR 1
#define PP_VERSION_PATCH 0
#define PP_VERSION_STRING "0.1.0"

typedef enum pp_result {
    PP_OK = 0,
    PP_ERR_INVALID_ARGUMENT = 1, /* a job or call got inputs that fail validation */
    PP_ERR_OUT_OF_MEMORY = 2,
    PP_ERR_IO = 3,               /* open/read/write/rename failed */
    PP_ERR_TRUNCATED = 4,        /* data ends before a field or section does */
    PP_ERR_BAD_MAGIC = 5,        /* not a file of the expected kind */
    PP_ERR_VERSION = 6,          /* format version not supported: re-bake */
    PP_ERR_ENDIAN = 7,           /* byte order / float format tag mismatch */
    PP_ERR_CHECKSUM = 8,         /* a section's checksum does not match its bytes */
    PP_ERR_CORRUPT = 9,          /* a field out of range, bad index, NaN, ... */
    PP_ERR_PARSE = 10,           /* text content: syntax error */
    PP_ERR_SCHEMA = 11,          /* text content: unknown key, wrong type, missing key */
    PP_ERR_NOT_FOUND = 12,       /* a named thing (clip, joint, state, file) does not exist */
    PP_ERR_UNSUPPORTED = 13,     /* valid but not supported by this build */
    PP_ERR_TYPE = 14,            /* expression type error */
    PP_ERR_LIMIT = 15,           /* a fixed capacity was exceeded */
    PP_ERR_INTERNAL = 16,        /* an exception or invariant failure caught at a shim boundary */
    PP_RESULT_COUNT_
} pp_result;

/* Stable name of a code, e.g. "PP_ERR_CHECKSUM". Never NULL. */
const char *pp_result_name(pp_result r);

/* Caller-owned diagnostic. Zero-initialise it; a call that fails fills it.
 * file/line/col are 0/empty when the problem has no text position. */
typedef struct pp_diag {
    pp_result code;
    int line;              /* 1-based, 0 = none */
    int col;               /* 1-based, 0 = none */
    char file[256];
    char message[768];     /* full text, already prefixed with "file:line:col: error: " when positioned */
} pp_diag;

/* Fills diag (when not NULL) and returns code. file may be NULL. fmt is printf-style. */
pp_result pp_diag_set(pp_diag *diag, pp_result code, const char *file, int line, int col,
                      const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Allocator: alloc(size, align, user) returns memory aligned to align (a power of two
 * <= 64) or NULL; free(ptr, user) accepts NULL. All-zero = libc (aligned_alloc/free). */
typedef struct pp_allocator {
    void *(*alloc)(size_t size, size_t align, void *user);
    void (*free)(void *ptr, void *user);
    void *user;
} pp_allocator;

/* Resolves a possibly-NULL or zero allocator to a usable one. */
pp_allocator pp_allocator_resolve(const pp_allocator *a_or_null);
void *pp_alloc(const pp_allocator *a, size_t size, size_t align);
void pp_free(const pp_allocator *a, void *ptr);

/* Reads a text file of at most max_size bytes into a buffer from allocator_or_null
 * (freed by the caller with the same allocator), the way every text loader does:
 * sized from the file where it can seek (pipes read up to the limit), a file that grows
 * while read is a read error. Errors name the path and `what` ("cannot open the scene
 * file"): PP_ERR_IO, PP_ERR_OUT_OF_MEMORY, PP_ERR_LIMIT ("file larger than N bytes"). */
pp_result pp_file_read_text(const char *path, size_t max_size, const pp_allocator *allocator_or_null,
                            const char *what, char **out_text, size_t *out_size, pp_diag *diag);

/* Little-endian bytes, whatever the host (the one copy the pack, its sections and the bake
 * use), and rounding up to a power-of-two alignment a. */
static inline uint32_t pp_rd_u32le(const uint8_t *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint64_t pp_rd_u64le(const uint8_t *p) {
    return (uint64_t)pp_rd_u32le(p) | ((uint64_t)pp_rd_u32le(p + 4) << 32);
}
static inline void pp_wr_u32le(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}
static inline void pp_wr_u64le(uint8_t *p, uint64_t v) {
    pp_wr_u32le(p, (uint32_t)v);
    pp_wr_u32le(p + 4, (uint32_t)(v >> 32));
}
static inline size_t pp_align_up(size_t v, size_t a) { return (v + (a - 1)) & ~(a - 1); }
static inline uint64_t pp_align_up64(uint64_t v, uint64_t a) { return (v + (a - 1)) & ~(a - 1); }
/* Median of v[0..n) (sorts v in place; the mean of the two middle values when n is even;
 * 0 when n is 0). The one median of the tree (probes, clip analysis, metrics). */
float pp_median(float *v, uint32_t n);

/* Overflow-checked size arithmetic: returns false on overflow. */
static inline bool pp_size_mul(size_t a, size_t b, size_t *out) {
    if (a != 0 && b > SIZE_MAX / a) return false;
    *out = a * b;
    return true;
}
static inline bool pp_size_add(size_t a, size_t b, size_t *out) {
    if (b > SIZE_MAX - a) return false;
    *out = a + b;
    return true;
}

#ifdef __cplusplus
}
#endif
#endif /* PP_BASE_H */
