/* pp_pack.c: the pack loader (format v1, schemas/pack.md).
 *
 * The bytes are untrusted. Every field is read through bounded helpers; every length is
 * compared as `len > size - used`; every array is range-checked before a pointer into
 * it is formed. The only allocation is one block holding the pp_pack and all its views
 * (plus, for files read without mmap, the file bytes).
 */
#define _POSIX_C_SOURCE 200809L

#include "pp_pack.h"
#include "pp_clip_compact.h"
#include "pp_crc32c.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#if (defined(__unix__) || defined(__APPLE__)) && !defined(__EMSCRIPTEN__)
#define PP_PACK_HAVE_MMAP 1
#include <errno.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#else
#define PP_PACK_HAVE_MMAP 0
#include <errno.h>
#endif

_Static_assert(sizeof(pp_transform) == 40, "pack layout stores 40-byte transforms");
_Static_assert(sizeof(pp_mat4) == 64, "pack layout stores 64-byte matrices");
_Static_assert(sizeof(pp_root_sample) == 16, "pack layout stores 16-byte root samples");
_Static_assert(sizeof(pp_contact) == 12, "pack layout stores 12-byte contacts");

/* ---- layout constants (schemas/pack.md) ---- */
static const uint8_t pack_magic[8] = {'P', 'P', 'A', 'K', 0x0D, 0x0A, 0x1A, 0x0A};
#define HEADER_SIZE 64u
#define ENTRY_SIZE 32u
#define ENDIAN_TAG 0x0A0B0C0Du
#define CHECK_FLOAT 370.5f
#define SECTION_ALIGN 64u
#define CLIP_ENTRY_SIZE 64u
#define BSPC_ENTRY_SIZE 32u
#define TABLE_HEAD 16u
#define UNIT_TOLERANCE 1e-3f

typedef enum ownership { OWN_NONE = 0, OWN_HEAP, OWN_MMAP } ownership;

struct pp_pack {
    pp_allocator allocator;
    const uint8_t *bytes;
    size_t size;
    ownership own;
    void *owned;            /* heap copy or mapping base */
    size_t owned_size;
    pp_skeleton skeleton;
    const char **joint_names;
    uint32_t clip_count;
    pp_clip *clips;
    uint32_t blendspace_count;
    pp_blendspace *blendspaces;
    uint32_t section_count;
    pp_pack_section_info *sections;
    const char *strings;
    uint32_t strings_size;
    uint32_t format_version;
    pp_transform *decoded;  /* compact clips' frames (format 2), one allocation, or NULL */
};

/* ---- bounded readers (host is little-endian once the endian tag matched) ---- */
static uint32_t rd32(const uint8_t *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static uint64_t rd64(const uint8_t *p) { uint64_t v; memcpy(&v, p, 8); return v; }
static float rdf(const uint8_t *p) { float v; memcpy(&v, p, 4); return v; }

const char *pp_section_type_name(uint32_t type, char buf[5]) {
    for (int i = 0; i < 4; ++i) {
        unsigned c = (type >> (8 * i)) & 0xFFu;
        buf[i] = (c >= 0x20u && c <= 0x7Eu) ? (char)c : '?';
    }
    buf[4] = '\0';
    return buf;
}

static bool type_printable(uint32_t type) {
    for (int i = 0; i < 4; ++i) {
        unsigned c = (type >> (8 * i)) & 0xFFu;
        if (c < 0x20u || c > 0x7Eu) return false;
    }
    return true;
}

/* Loading context: the source name for messages and the diag. */
typedef struct ctx {
    const char *name;  /* path or NULL */
    pp_diag *diag;
} ctx;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static pp_result fail(const ctx *c, pp_result code, const char *fmt, ...);

static pp_result fail(const ctx *c, pp_result code, const char *fmt, ...) {
    if (!c->diag) return code;
    char body[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    pp_diag_set(c->diag, code, c->name, 0, 0, "%s", body);
    return code;
}

/* A section's bytes and size after the table checks. */
typedef struct span { const uint8_t *p; size_t size; bool present; } span;

/* Checks that [off, off + count * elem) lies inside a section of size `size` and that off
 * is a multiple of align and at least `min_off`. */
static bool array_in(size_t size, uint64_t off, uint64_t count, uint64_t elem, uint64_t align,
                     uint64_t min_off) {
    if (off % align != 0 || off < min_off || off > size) return false;
    if (elem != 0 && count > (UINT64_MAX / elem)) return false;
    uint64_t len = count * elem;
    return len <= (uint64_t)size - off;
}

static const char *str_at(const pp_pack *pk, uint32_t off) {
    if (!pk->strings || off >= pk->strings_size) return NULL;
    return pk->strings + off;
}

static bool quat_unit(pp_quat q) {
    float n = sqrtf(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return fabsf(n - 1.0f) <= UNIT_TOLERANCE;
}

static bool quat_finite(pp_quat q) {
    return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w);
}
static bool vec_finite(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static const char *nonfinite_word(const float *v, int n) {
    for (int i = 0; i < n; ++i)
        if (isnan(v[i])) return "NaN";
    return "infinite";
}

/* Checks one transform; writes "rotation is NaN" style text into what[] on failure. */
static bool check_transform(const pp_transform *t, char *what, size_t what_size) {
    if (!quat_finite(t->rotation)) {
        snprintf(what, what_size, "rotation is %s", nonfinite_word(&t->rotation.x, 4));
        return false;
    }
    if (!quat_unit(t->rotation)) {
        snprintf(what, what_size, "rotation is not a unit quaternion (length %.6g)",
                 (double)sqrtf(pp_quat_dot(t->rotation, t->rotation)));
        return false;
    }
    if (!vec_finite(t->translation)) {
        snprintf(what, what_size, "translation is %s", nonfinite_word(&t->translation.x, 3));
        return false;
    }
    if (!vec_finite(t->scale)) {
        snprintf(what, what_size, "scale is %s", nonfinite_word(&t->scale.x, 3));
        return false;
    }
    return true;
}

/* ---- header + section table ---- */
static pp_result check_header(const ctx *c, const uint8_t *b, size_t size, uint32_t *out_count,
                              uint32_t *out_version) {
    size_t m = size < 8 ? size : 8;
    if (memcmp(b, pack_magic, m) != 0) {
        if (m >= 4 && memcmp(b, pack_magic, 4) == 0)
            return fail(c, PP_ERR_BAD_MAGIC,
                        "pack signature damaged after 'PPAK' (a text-mode copy rewriting line endings?)");
        return fail(c, PP_ERR_BAD_MAGIC, "not a PuppetPhone pack (bad magic)");
    }
    if (size < HEADER_SIZE)
        return fail(c, PP_ERR_TRUNCATED, "truncated pack: %zu bytes, the header alone is %u", size,
                    HEADER_SIZE);
    uint32_t version = pp_rd_u32le(b + 8);
    if (version < PP_PACK_FORMAT_VERSION_MIN || version > PP_PACK_FORMAT_VERSION)
        return fail(c, PP_ERR_VERSION, "pack format %u, runtime expects %u..%u: re-bake", version,
                    PP_PACK_FORMAT_VERSION_MIN, PP_PACK_FORMAT_VERSION);
    uint32_t tag = rd32(b + 12);
    if (tag != ENDIAN_TAG) {
        const uint16_t one = 1;
        const bool host_le = *(const uint8_t *)&one == 1;
        if (tag == 0x0D0C0B0Au)
            return fail(c, PP_ERR_ENDIAN,
                        "byte order mismatch: the pack is %s-endian, this host is %s-endian (packs are "
                        "little-endian: re-bake on a little-endian machine)",
                        host_le ? "big" : "little", host_le ? "little" : "big");
        return fail(c, PP_ERR_ENDIAN, "endianness tag bytes %02x %02x %02x %02x, expected 0d 0c 0b 0a", b[12],
                    b[13], b[14], b[15]);
    }
    float fcheck = rdf(b + 16);
    if (memcmp(&fcheck, &(float){CHECK_FLOAT}, 4) != 0)
        return fail(c, PP_ERR_ENDIAN, "float check value is %.9g, expected 370.5 (float format mismatch)",
                    (double)fcheck);
    uint32_t header_size = rd32(b + 20);
    if (header_size != HEADER_SIZE)
        return fail(c, PP_ERR_CORRUPT, "header size %u, format 1 has %u", header_size, HEADER_SIZE);
    uint64_t total = rd64(b + 24);
    if (total > size)
        return fail(c, PP_ERR_TRUNCATED, "truncated pack: %zu bytes, header says %llu", size,
                    (unsigned long long)total);
    if (total < size)
        return fail(c, PP_ERR_CORRUPT, "pack is %zu bytes, header says %llu: trailing bytes", size,
                    (unsigned long long)total);
    uint32_t flags = rd32(b + 44);
    if (flags != 0)
        return fail(c, PP_ERR_UNSUPPORTED, "header flags 0x%08x not supported by this runtime", flags);
    for (int i = 48; i < 64; ++i)
        if (b[i] != 0) return fail(c, PP_ERR_CORRUPT, "header reserved byte %d is not zero", i);
    uint32_t count = rd32(b + 32);
    if (count == 0 || count > PP_PACK_MAX_SECTIONS)
        return fail(c, PP_ERR_CORRUPT, "section count %u out of range 1..%u", count, PP_PACK_MAX_SECTIONS);
    uint32_t table_off = rd32(b + 36);
    if (table_off != HEADER_SIZE)
        return fail(c, PP_ERR_CORRUPT, "section table offset %u, expected %u", table_off, HEADER_SIZE);
    size_t table_size = (size_t)count * ENTRY_SIZE;
    if (table_size > size - HEADER_SIZE)
        return fail(c, PP_ERR_CORRUPT, "section table (%u entries) runs past the end of the pack", count);
    uint32_t stored = rd32(b + 40);
    uint32_t computed = pp_crc32c(b + HEADER_SIZE, table_size);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    if (stored != computed)
        return fail(c, PP_ERR_CHECKSUM, "section table: checksum mismatch (stored 0x%08x, computed 0x%08x)",
                    stored, computed);
#else
    (void)stored;
    (void)computed;
#endif
    *out_count = count;
    *out_version = version;
    return PP_OK;
}

/* Validates the table entries (placement, flags, checksums) into infos[]. */
static pp_result check_sections(const ctx *c, const uint8_t *b, size_t size, uint32_t count,
                                pp_pack_section_info *infos, span *strs, span *skel, span *clip,
                                span *bspc, span *clpq, uint32_t version) {
    size_t prev_end = HEADER_SIZE + (size_t)count * ENTRY_SIZE;
    char tn[5];
    for (uint32_t i = 0; i < count; ++i) {
        const uint8_t *e = b + HEADER_SIZE + (size_t)i * ENTRY_SIZE;
        pp_pack_section_info *s = &infos[i];
        s->type = rd32(e);
        s->flags = rd32(e + 4);
        s->offset = rd64(e + 8);
        s->size = rd64(e + 16);
        s->checksum = rd32(e + 24);
        if (!type_printable(s->type))
            return fail(c, PP_ERR_CORRUPT, "section #%u: type tag 0x%08x is not four printable characters", i,
                        s->type);
        pp_section_type_name(s->type, tn);
        if (rd32(e + 28) != 0)
            return fail(c, PP_ERR_CORRUPT, "section %s (#%u): reserved field is not zero", tn, i);
        if ((s->flags & 0xFFFEu) != 0)
            return fail(c, PP_ERR_CORRUPT, "section %s (#%u): reserved flag bits 0x%04x set", tn, i,
                        s->flags & 0xFFFEu);
        if (s->offset % SECTION_ALIGN != 0)
            return fail(c, PP_ERR_CORRUPT, "section %s (#%u): offset %llu is not a multiple of 64", tn, i,
                        (unsigned long long)s->offset);
        if (s->offset < prev_end)
            return fail(c, PP_ERR_CORRUPT,
                        "section %s (#%u): offset %llu overlaps the table or the previous section (ends at %zu)",
                        tn, i, (unsigned long long)s->offset, prev_end);
        if (s->offset > size || s->size > (uint64_t)size - s->offset)
            return fail(c, PP_ERR_CORRUPT, "section %s (#%u): bytes %llu..%llu run past the end of the pack (%zu)",
                        tn, i, (unsigned long long)s->offset, (unsigned long long)s->offset + s->size, size);
        for (size_t k = prev_end; k < (size_t)s->offset; ++k)
            if (b[k] != 0)
                return fail(c, PP_ERR_CORRUPT, "padding byte at offset %zu before section %s is not zero", k, tn);
        prev_end = (size_t)(s->offset + s->size);
        if (i + 1 == count && prev_end != size)
            return fail(c, PP_ERR_CORRUPT, "last section %s ends at %zu, pack is %zu bytes", tn, prev_end, size);
        span *slot = NULL;
        if (s->type == PP_SECTION_STRINGS) slot = strs;
        else if (s->type == PP_SECTION_SKELETON) slot = skel;
        else if (s->type == PP_SECTION_CLIPS) slot = clip;
        else if (s->type == PP_SECTION_BLENDSPACE) slot = bspc;
        else if (s->type == PP_SECTION_CLIPS_COMPACT && version >= 2u) slot = clpq;
        else if (s->flags & PP_PACK_SECTION_REQUIRED)
            return fail(c, PP_ERR_UNSUPPORTED,
                        "section %s is required but unknown to this runtime (%s): update the runtime", tn,
                        PP_VERSION_STRING);
        if (slot) {
            if (slot->present) return fail(c, PP_ERR_CORRUPT, "section %s appears twice", tn);
            slot->present = true;
            slot->p = b + s->offset;
            slot->size = (size_t)s->size;
        }
    }
    for (uint32_t i = 0; i < count; ++i) {
        const pp_pack_section_info *s = &infos[i];
        uint32_t computed = pp_crc32c(b + s->offset, (size_t)s->size);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
        if (computed != s->checksum)
            return fail(c, PP_ERR_CHECKSUM, "section %s: checksum mismatch (stored 0x%08x, computed 0x%08x)",
                        pp_section_type_name(s->type, tn), s->checksum, computed);
#else
        (void)computed;
#endif
    }
    if (!strs->present) return fail(c, PP_ERR_CORRUPT, "missing section STRS");
    if (!skel->present) return fail(c, PP_ERR_CORRUPT, "missing section SKEL");
    return PP_OK;
}

/* ---- counts, to size the one allocation ---- */
static pp_result read_counts(const ctx *c, const span *skel, const span *clip, const span *bspc,
                             uint32_t *joints, uint32_t *clips, uint32_t *bss) {
    if (skel->size < TABLE_HEAD) return fail(c, PP_ERR_CORRUPT, "section SKEL: %zu bytes, too small", skel->size);
    *joints = rd32(skel->p);
    if (*joints == 0 || *joints > PP_MAX_JOINTS)
        return fail(c, PP_ERR_CORRUPT, "section SKEL: joint count %u out of range 1..%u", *joints, PP_MAX_JOINTS);
    *clips = 0;
    if (clip->present) {
        if (clip->size < TABLE_HEAD)
            return fail(c, PP_ERR_CORRUPT, "section CLIP: %zu bytes, too small", clip->size);
        *clips = rd32(clip->p);
        if (*clips > PP_PACK_MAX_CLIPS)
            return fail(c, PP_ERR_CORRUPT, "section CLIP: clip count %u over the limit %u", *clips,
                        PP_PACK_MAX_CLIPS);
        if ((size_t)*clips * CLIP_ENTRY_SIZE > clip->size - TABLE_HEAD)
            return fail(c, PP_ERR_CORRUPT, "section CLIP: %u clip entries do not fit in %zu bytes", *clips,
                        clip->size);
    }
    *bss = 0;
    if (bspc->present) {
        if (bspc->size < TABLE_HEAD)
            return fail(c, PP_ERR_CORRUPT, "section BSPC: %zu bytes, too small", bspc->size);
        *bss = rd32(bspc->p);
        if (*bss > PP_PACK_MAX_BLENDSPACES)
            return fail(c, PP_ERR_CORRUPT, "section BSPC: blend space count %u over the limit %u", *bss,
                        PP_PACK_MAX_BLENDSPACES);
        if ((size_t)*bss * BSPC_ENTRY_SIZE > bspc->size - TABLE_HEAD)
            return fail(c, PP_ERR_CORRUPT, "section BSPC: %u entries do not fit in %zu bytes", *bss, bspc->size);
    }
    return PP_OK;
}

static pp_result check_strings(const ctx *c, pp_pack *pk, const span *strs) {
    if (strs->size == 0 || strs->p[0] != 0)
        return fail(c, PP_ERR_CORRUPT, "section STRS: must start with a NUL byte (the empty string)");
    if (strs->p[strs->size - 1] != 0)
        return fail(c, PP_ERR_CORRUPT, "section STRS: last string is not NUL-terminated");
    if (strs->size > UINT32_MAX) return fail(c, PP_ERR_CORRUPT, "section STRS: larger than 4 GiB");
    pk->strings = (const char *)strs->p;
    pk->strings_size = (uint32_t)strs->size;
    return PP_OK;
}

/* Resolves a required, non-empty name. */
static pp_result name_at(const ctx *c, const pp_pack *pk, uint32_t off, const char *what, uint32_t index,
                         const char **out) {
    const char *s = str_at(pk, off);
    if (!s)
        return fail(c, PP_ERR_CORRUPT, "%s %u: name offset %u outside STRS (%u bytes)", what, index, off,
                    pk->strings_size);
    if (!s[0]) return fail(c, PP_ERR_CORRUPT, "%s %u: empty name", what, index);
    *out = s;
    return PP_OK;
}

static pp_result parse_skeleton(const ctx *c, pp_pack *pk, const span *skel) {
    const uint8_t *p = skel->p;
    uint32_t n = rd32(p);
    uint32_t flags = rd32(p + 4);
    if ((flags & ~1u) != 0) return fail(c, PP_ERR_CORRUPT, "section SKEL: unknown flags 0x%08x", flags);
    if (rd32(p + 8) != 0 || rd32(p + 12) != 0)
        return fail(c, PP_ERR_CORRUPT, "section SKEL: reserved fields are not zero");
    size_t names_off = TABLE_HEAD;
    size_t parents_off = pp_align_up(names_off + 4u * (size_t)n, 16);
    size_t rest_off = pp_align_up(parents_off + 2u * (size_t)n, 16);
    size_t ib_off = pp_align_up(rest_off + 40u * (size_t)n, 16);
    size_t expected = (flags & 1u) ? ib_off + 64u * (size_t)n : rest_off + 40u * (size_t)n;
    if (skel->size != expected)
        return fail(c, PP_ERR_CORRUPT, "section SKEL: %zu bytes, %u joints need exactly %zu", skel->size, n,
                    expected);
    const int16_t *parents = (const int16_t *)(const void *)(p + parents_off);
    const pp_transform *rest = (const pp_transform *)(const void *)(p + rest_off);
    const pp_mat4 *ib = (flags & 1u) ? (const pp_mat4 *)(const void *)(p + ib_off) : NULL;
    for (uint32_t i = 0; i < n; ++i) {
        pp_result r = name_at(c, pk, rd32(p + names_off + 4u * i), "joint", i, &pk->joint_names[i]);
        if (r != PP_OK) return r;
    }
    char what[96];
    for (uint32_t i = 0; i < n; ++i) {
        const char *jn = pk->joint_names[i];
        int16_t par = parents[i];
        if (par != -1 && (par < 0 || (uint32_t)par >= i))
            return fail(c, PP_ERR_CORRUPT, "joint '%s' (%u): parent %d must be -1 or a joint before it", jn, i,
                        (int)par);
        if (!check_transform(&rest[i], what, sizeof what))
            return fail(c, PP_ERR_CORRUPT, "joint '%s' (%u): rest pose %s", jn, i, what);
        if (ib)
            for (int k = 0; k < 16; ++k)
                if (!isfinite(ib[i].m[k]))
                    return fail(c, PP_ERR_CORRUPT, "joint '%s' (%u): inverse bind matrix element %d is %s", jn, i,
                                k, isnan(ib[i].m[k]) ? "NaN" : "infinite");
        for (uint32_t k = 0; k < i; ++k)
            if (strcmp(pk->joint_names[k], jn) == 0)
                return fail(c, PP_ERR_CORRUPT, "joint name '%s' used by joints %u and %u", jn, k, i);
    }
    pk->skeleton.joint_count = n;
    pk->skeleton.parents = parents;
    pk->skeleton.rest = rest;
    pk->skeleton.inverse_bind = ib;
    pk->skeleton.joint_names = pk->joint_names;
    return PP_OK;
}

static pp_result parse_clips(const ctx *c, pp_pack *pk, const span *sec) {
    if (!sec->present) return PP_OK;
    const uint8_t *p = sec->p;
    const size_t size = sec->size;
    uint32_t n = pk->clip_count;
    if (rd32(p + 4) != 0 || rd32(p + 8) != 0 || rd32(p + 12) != 0)
        return fail(c, PP_ERR_CORRUPT, "section CLIP: reserved fields are not zero");
    const uint64_t data_min = TABLE_HEAD + (uint64_t)n * CLIP_ENTRY_SIZE;
    const uint32_t joints = pk->skeleton.joint_count;
    char what[96];
    for (uint32_t i = 0; i < n; ++i) {
        const uint8_t *e = p + TABLE_HEAD + (size_t)i * CLIP_ENTRY_SIZE;
        pp_clip *cl = &pk->clips[i];
        pp_result r = name_at(c, pk, rd32(e), "clip", i, &cl->name);
        if (r != PP_OK) return r;
        const char *nm = cl->name;
        for (uint32_t k = 0; k < i; ++k)
            if (strcmp(pk->clips[k].name, nm) == 0)
                return fail(c, PP_ERR_CORRUPT, "clip name '%s' used by clips %u and %u", nm, k, i);
        cl->flags = rd32(e + 4);
        cl->duration = rdf(e + 8);
        cl->frame_count = rd32(e + 12);
        cl->joint_count = rd32(e + 16);
        cl->root_joint = rd32(e + 20);
        cl->sync_phase = rdf(e + 24);
        cl->speed = rdf(e + 28);
        uint64_t frames_off = rd64(e + 32), root_off = rd64(e + 40), contacts_off = rd64(e + 48);
        cl->contact_count = rd32(e + 56);
        if (rd32(e + 60) != 0) return fail(c, PP_ERR_CORRUPT, "clip '%s': reserved field is not zero", nm);
        if ((cl->flags & ~(uint32_t)(PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION)) != 0)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': unknown flags 0x%08x", nm, cl->flags);
        if (cl->joint_count != joints)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': %u joints, the skeleton has %u", nm, cl->joint_count, joints);
        if (cl->frame_count == 0) return fail(c, PP_ERR_CORRUPT, "clip '%s': no frames", nm);
        if (!isfinite(cl->duration) || cl->duration < 0.0f || (cl->frame_count > 1 && cl->duration <= 0.0f))
            return fail(c, PP_ERR_CORRUPT, "clip '%s': duration %g must be finite and > 0 (>= 0 for one frame)",
                        nm, (double)cl->duration);
        if (cl->root_joint >= joints)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': root joint %u out of range (%u joints)", nm, cl->root_joint,
                        joints);
        if (!isfinite(cl->sync_phase) || cl->sync_phase < 0.0f || cl->sync_phase >= 1.0f)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': sync_phase %g must be in [0,1)", nm, (double)cl->sync_phase);
        if (!isfinite(cl->speed) || cl->speed < 0.0f)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': speed %g must be finite and >= 0", nm, (double)cl->speed);
        if (frames_off == 0 && pk->format_version >= 2u) {
            cl->frames = NULL; /* compact: decoded from CLPQ (decode_compact) */
        } else {
            if (!array_in(size, frames_off, (uint64_t)cl->frame_count * joints, 40, 16, data_min))
                return fail(c, PP_ERR_CORRUPT, "clip '%s': frames (%u x %u) at offset %llu outside section CLIP",
                            nm, cl->frame_count, joints, (unsigned long long)frames_off);
            cl->frames = (const pp_transform *)(const void *)(p + frames_off);
        }
        cl->root_motion = NULL;
        if (root_off != 0) {
            if (!array_in(size, root_off, cl->frame_count, 16, 16, data_min))
                return fail(c, PP_ERR_CORRUPT, "clip '%s': root motion at offset %llu outside section CLIP", nm,
                            (unsigned long long)root_off);
            cl->root_motion = (const pp_root_sample *)(const void *)(p + root_off);
        } else if (cl->flags & PP_CLIP_ROOT_MOTION) {
            return fail(c, PP_ERR_CORRUPT, "clip '%s': flagged root motion but has no root motion track", nm);
        }
        cl->contacts = NULL;
        if (cl->contact_count > PP_PACK_MAX_CONTACTS)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': %u contacts, limit %u", nm, cl->contact_count,
                        PP_PACK_MAX_CONTACTS);
        if ((contacts_off == 0) != (cl->contact_count == 0))
            return fail(c, PP_ERR_CORRUPT, "clip '%s': contact offset and count disagree", nm);
        if (cl->contact_count) {
            if (!array_in(size, contacts_off, cl->contact_count, 12, 16, data_min))
                return fail(c, PP_ERR_CORRUPT, "clip '%s': contacts at offset %llu outside section CLIP", nm,
                            (unsigned long long)contacts_off);
            cl->contacts = (const pp_contact *)(const void *)(p + contacts_off);
        }
        /* contents */
        for (uint32_t f = 0; cl->frames && f < cl->frame_count; ++f)
            for (uint32_t j = 0; j < joints; ++j)
                if (!check_transform(&cl->frames[(size_t)f * joints + j], what, sizeof what))
                    return fail(c, PP_ERR_CORRUPT, "clip '%s': frame %u joint %u ('%s'): %s", nm, f, j,
                                pk->joint_names[j], what);
        if (cl->root_motion)
            for (uint32_t f = 0; f < cl->frame_count; ++f) {
                const pp_root_sample *rs = &cl->root_motion[f];
                if (!vec_finite(rs->position) || !isfinite(rs->yaw))
                    return fail(c, PP_ERR_CORRUPT, "clip '%s': frame %u: root motion is %s", nm, f,
                                nonfinite_word(&rs->position.x, 4));
            }
        for (uint32_t k = 0; k < cl->contact_count; ++k) {
            const pp_contact *ct = &cl->contacts[k];
            if (ct->joint >= joints)
                return fail(c, PP_ERR_CORRUPT, "clip '%s': contact %u: joint %u out of range (%u joints)", nm, k,
                            ct->joint, joints);
            if (!isfinite(ct->start) || !isfinite(ct->end) || ct->start < 0.0f || ct->start > 1.0f ||
                ct->end < 0.0f || ct->end > 1.0f)
                return fail(c, PP_ERR_CORRUPT, "clip '%s': contact %u: interval [%g, %g] not inside [0,1]", nm, k,
                            (double)ct->start, (double)ct->end);
        }
    }
    return PP_OK;
}

static pp_result parse_blendspaces(const ctx *c, pp_pack *pk, const span *sec) {
    if (!sec->present) return PP_OK;
    const uint8_t *p = sec->p;
    const size_t size = sec->size;
    uint32_t n = pk->blendspace_count;
    if (rd32(p + 4) != 0 || rd32(p + 8) != 0 || rd32(p + 12) != 0)
        return fail(c, PP_ERR_CORRUPT, "section BSPC: reserved fields are not zero");
    const uint64_t data_min = TABLE_HEAD + (uint64_t)n * BSPC_ENTRY_SIZE;
    for (uint32_t i = 0; i < n; ++i) {
        const uint8_t *e = p + TABLE_HEAD + (size_t)i * BSPC_ENTRY_SIZE;
        pp_blendspace *bs = &pk->blendspaces[i];
        pp_result r = name_at(c, pk, rd32(e), "blend space", i, &bs->name);
        if (r != PP_OK) return r;
        const char *nm = bs->name;
        for (uint32_t k = 0; k < i; ++k)
            if (strcmp(pk->blendspaces[k].name, nm) == 0)
                return fail(c, PP_ERR_CORRUPT, "blend space name '%s' used by blend spaces %u and %u", nm, k, i);
        bs->dim = rd32(e + 4);
        bs->point_count = rd32(e + 8);
        bs->simplex_count = rd32(e + 12);
        uint64_t data_off = rd64(e + 16);
        if (rd32(e + 24) != 0 || rd32(e + 28) != 0)
            return fail(c, PP_ERR_CORRUPT, "blend space '%s': flags/reserved fields are not zero", nm);
        if (bs->dim < 1 || bs->dim > PP_BLENDSPACE_MAX_DIM)
            return fail(c, PP_ERR_CORRUPT, "blend space '%s': dimension %u out of range 1..%u", nm, bs->dim,
                        PP_BLENDSPACE_MAX_DIM);
        if (bs->point_count < 1 || bs->point_count > PP_BLENDSPACE_MAX_POINTS)
            return fail(c, PP_ERR_CORRUPT, "blend space '%s': %u points, allowed 1..%u", nm, bs->point_count,
                        PP_BLENDSPACE_MAX_POINTS);
        uint64_t words = (uint64_t)bs->point_count * bs->dim + bs->point_count +
                         (uint64_t)bs->simplex_count * (bs->dim + 1);
        if (!array_in(size, data_off, words, 4, 16, data_min))
            return fail(c, PP_ERR_CORRUPT, "blend space '%s': data (%u points, %u simplices) at offset %llu "
                        "outside section BSPC", nm, bs->point_count, bs->simplex_count,
                        (unsigned long long)data_off);
        bs->points = (const float *)(const void *)(p + data_off);
        bs->clips = (const uint32_t *)(const void *)(bs->points + (size_t)bs->point_count * bs->dim);
        bs->simplices = bs->clips + bs->point_count;
        for (uint32_t k = 0; k < bs->point_count * bs->dim; ++k)
            if (!isfinite(bs->points[k]))
                return fail(c, PP_ERR_CORRUPT, "blend space '%s': point %u coordinate %u is %s", nm, k / bs->dim,
                            k % bs->dim, isnan(bs->points[k]) ? "NaN" : "infinite");
        for (uint32_t k = 0; k < bs->point_count; ++k)
            if (bs->clips[k] >= pk->clip_count)
                return fail(c, PP_ERR_CORRUPT, "blend space '%s': point %u uses clip %u, the pack has %u clips", nm,
                            k, bs->clips[k], pk->clip_count);
        const uint32_t v = bs->dim + 1;
        for (uint32_t s = 0; s < bs->simplex_count; ++s) {
            const uint32_t *sx = bs->simplices + (size_t)s * v;
            for (uint32_t a = 0; a < v; ++a) {
                if (sx[a] >= bs->point_count)
                    return fail(c, PP_ERR_CORRUPT, "blend space '%s': simplex %u uses point %u, it has %u points",
                                nm, s, sx[a], bs->point_count);
                for (uint32_t b2 = 0; b2 < a; ++b2)
                    if (sx[b2] == sx[a])
                        return fail(c, PP_ERR_CORRUPT, "blend space '%s': simplex %u repeats point %u", nm, s, sx[a]);
            }
        }
    }
    return PP_OK;
}

/* The whole load over bytes that stay alive; on success *out owns `owned` (if any). */
/* CLPQ (format 2): head {u32 version, u32 clip_count, u32[2] 0}, then clip_count entries
 * {u64 offset, u64 size} (0, 0: the clip's frames are in CLIP), each blob at a multiple of 16
 * after the entries and the previous blob. Every clip whose CLIP frames_offset is 0 must
 * have a blob, and only those. The blobs decode into one allocation the pack holds. */
static pp_result decode_compact(const ctx *c, pp_pack *pk, const span *sec) {
    uint32_t pending = 0;
    uint64_t transforms = 0;
    for (uint32_t i = 0; i < pk->clip_count; ++i)
        if (!pk->clips[i].frames) {
            ++pending;
            transforms += (uint64_t)pk->clips[i].frame_count * pk->skeleton.joint_count;
        }
    if (!sec->present) {
        if (pending) return fail(c, PP_ERR_CORRUPT, "%u clips have no frames and the pack has no section CLPQ", pending);
        return PP_OK;
    }
    const uint8_t *p = sec->p;
    const size_t size = sec->size;
    if (size < TABLE_HEAD) return fail(c, PP_ERR_CORRUPT, "section CLPQ: %zu bytes, too small", size);
    if (rd32(p) != PP_CLPQ_VERSION)
        return fail(c, PP_ERR_VERSION, "section CLPQ version %u, runtime reads %u: re-bake", rd32(p), PP_CLPQ_VERSION);
    if (rd32(p + 4) != pk->clip_count)
        return fail(c, PP_ERR_CORRUPT, "section CLPQ: %u clips, section CLIP has %u", rd32(p + 4), pk->clip_count);
    if (rd32(p + 8) != 0 || rd32(p + 12) != 0)
        return fail(c, PP_ERR_CORRUPT, "section CLPQ: reserved fields are not zero");
    if ((uint64_t)pk->clip_count * 16u > size - TABLE_HEAD)
        return fail(c, PP_ERR_CORRUPT, "section CLPQ: %u entries do not fit in %zu bytes", pk->clip_count, size);
    if (transforms > PP_PACK_MAX_DECODED_TRANSFORMS)
        return fail(c, PP_ERR_LIMIT, "section CLPQ: compact clips decode to %llu joint transforms, limit %u",
                    (unsigned long long)transforms, PP_PACK_MAX_DECODED_TRANSFORMS);
    if (transforms) {
        pk->decoded = (pp_transform *)pk->allocator.alloc((size_t)transforms * sizeof(pp_transform), 16,
                                                         pk->allocator.user);
        if (!pk->decoded)
            return fail(c, PP_ERR_OUT_OF_MEMORY, "out of memory (%llu bytes for the compact clips' frames)",
                        (unsigned long long)transforms * sizeof(pp_transform));
    }
    uint64_t prev_end = TABLE_HEAD + (uint64_t)pk->clip_count * 16u;
    size_t used = 0;
    const uint32_t joints = pk->skeleton.joint_count;
    char what[96];
    for (uint32_t i = 0; i < pk->clip_count; ++i) {
        pp_clip *cl = &pk->clips[i];
        const uint64_t off = rd64(p + TABLE_HEAD + 16u * i), len = rd64(p + TABLE_HEAD + 16u * i + 8);
        if (cl->frames) {
            if (off != 0 || len != 0)
                return fail(c, PP_ERR_CORRUPT, "clip '%s': frames in CLIP and a compact blob in CLPQ", cl->name);
            continue;
        }
        if (off % 16u != 0 || off < prev_end || off > size || len > (uint64_t)size - off || len == 0)
            return fail(c, PP_ERR_CORRUPT, "clip '%s': compact blob at %llu (%llu bytes) outside section CLPQ",
                        cl->name, (unsigned long long)off, (unsigned long long)len);
        prev_end = off + len;
        pp_transform *frames = pk->decoded + used;
        pp_diag d = {0};
        pp_result r = pp_clip_compact_decode(p + off, (size_t)len, cl->frame_count, joints, pk->joint_names, frames,
                                             &d);
        if (r != PP_OK) return fail(c, r, "clip '%s': %s", cl->name, d.message);
        for (uint32_t f = 0; f < cl->frame_count; ++f)
            for (uint32_t j = 0; j < joints; ++j)
                if (!check_transform(&frames[(size_t)f * joints + j], what, sizeof what))
                    return fail(c, PP_ERR_CORRUPT, "clip '%s': compact frame %u joint %u ('%s'): %s", cl->name, f, j,
                                pk->joint_names[j], what);
        cl->frames = frames;
        used += (size_t)cl->frame_count * joints;
    }
    return PP_OK;
}

static pp_result load(const ctx *c, const uint8_t *b, size_t size, const pp_pack_desc *desc, ownership own,
                      void *owned, size_t owned_size, pp_pack **out) {
    *out = NULL;
    if (((uintptr_t)b & 7u) != 0)
        return fail(c, PP_ERR_INVALID_ARGUMENT, "pack bytes must be 8-byte aligned (address ends in 0x%x)",
                    (unsigned)((uintptr_t)b & 63u));
    uint32_t count = 0, version = 0;
    pp_result r = check_header(c, b, size, &count, &version);
    if (r != PP_OK) return r;
    /* Sections are checked into a stack table first so that no allocation happens for
     * packs that fail the cheap checks. */
    pp_pack_section_info infos[PP_PACK_MAX_SECTIONS];
    span strs = {0}, skel = {0}, clip = {0}, bspc = {0}, clpq = {0};
    r = check_sections(c, b, size, count, infos, &strs, &skel, &clip, &bspc, &clpq, version);
    if (r != PP_OK) return r;
    uint32_t joints = 0, clips = 0, bss = 0;
    r = read_counts(c, &skel, &clip, &bspc, &joints, &clips, &bss);
    if (r != PP_OK) return r;

    size_t off_sections = pp_align_up(sizeof(pp_pack), 16);
    size_t off_clips = pp_align_up(off_sections + (size_t)count * sizeof(pp_pack_section_info), 16);
    size_t off_bs = pp_align_up(off_clips + (size_t)clips * sizeof(pp_clip), 16);
    size_t off_names = pp_align_up(off_bs + (size_t)bss * sizeof(pp_blendspace), 16);
    size_t total = off_names + (size_t)joints * sizeof(char *);
    pp_allocator al = pp_allocator_resolve(desc ? &desc->allocator : NULL);
    uint8_t *block = (uint8_t *)al.alloc(total, 16, al.user);
    if (!block) return fail(c, PP_ERR_OUT_OF_MEMORY, "out of memory (%zu bytes for the pack's views)", total);
    memset(block, 0, total);
    pp_pack *pk = (pp_pack *)(void *)block;
    pk->allocator = al;
    pk->bytes = b;
    pk->size = size;
    pk->sections = (pp_pack_section_info *)(void *)(block + off_sections);
    pk->section_count = count;
    memcpy(pk->sections, infos, (size_t)count * sizeof *infos);
    pk->clips = clips ? (pp_clip *)(void *)(block + off_clips) : NULL;
    pk->clip_count = clips;
    pk->blendspaces = bss ? (pp_blendspace *)(void *)(block + off_bs) : NULL;
    pk->blendspace_count = bss;
    pk->joint_names = (const char **)(void *)(block + off_names);
    pk->format_version = version;

    r = check_strings(c, pk, &strs);
    if (r == PP_OK) r = parse_skeleton(c, pk, &skel);
    if (r == PP_OK) r = parse_clips(c, pk, &clip);
    if (r == PP_OK) r = decode_compact(c, pk, &clpq);
    if (r == PP_OK) r = parse_blendspaces(c, pk, &bspc);
    if (r != PP_OK) {
        if (pk->decoded) al.free(pk->decoded, al.user);
        al.free(block, al.user);
        return r;
    }
    pk->own = own;
    pk->owned = owned;
    pk->owned_size = owned_size;
    *out = pk;
    return PP_OK;
}

pp_result pp_pack_load_memory(const void *bytes, size_t size, const pp_pack_desc *desc_or_null,
                              pp_pack **out_pack, pp_diag *diag) {
    if (!out_pack) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "out_pack is NULL");
    *out_pack = NULL;
    ctx c = {NULL, diag};
    if (!bytes) return fail(&c, PP_ERR_INVALID_ARGUMENT, "pack bytes are NULL");
    return load(&c, (const uint8_t *)bytes, size, desc_or_null, OWN_NONE, NULL, 0, out_pack);
}

static pp_result read_whole(const ctx *c, FILE *f, const pp_allocator *al, uint8_t **out, size_t *out_size) {
    /* Size first (seekable files), then one read; the loop also handles short reads. */
    if (fseek(f, 0, SEEK_END) != 0) return fail(c, PP_ERR_IO, "cannot seek: %s", strerror(errno));
    long end = ftell(f);
    if (end < 0) return fail(c, PP_ERR_IO, "cannot tell size: %s", strerror(errno));
    if (fseek(f, 0, SEEK_SET) != 0) return fail(c, PP_ERR_IO, "cannot seek: %s", strerror(errno));
    size_t n = (size_t)end;
    uint8_t *buf = (uint8_t *)al->alloc(n ? n : 1, 64, al->user);
    if (!buf) return fail(c, PP_ERR_OUT_OF_MEMORY, "out of memory reading %zu bytes", n);
    size_t got = 0;
    while (got < n) {
        size_t k = fread(buf + got, 1, n - got, f);
        if (k == 0) break;
        got += k;
    }
    if (got != n || ferror(f)) {
        al->free(buf, al->user);
        return fail(c, PP_ERR_IO, "read failed after %zu of %zu bytes", got, n);
    }
    *out = buf;
    *out_size = n;
    return PP_OK;
}

pp_result pp_pack_load_file(const char *path, const pp_pack_desc *desc_or_null, pp_pack **out_pack,
                            pp_diag *diag) {
    if (!out_pack) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "out_pack is NULL");
    *out_pack = NULL;
    if (!path) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "path is NULL");
    ctx c = {path, diag};
    pp_allocator al = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
#if PP_PACK_HAVE_MMAP
    if (!(desc_or_null && desc_or_null->no_mmap)) {
        int fd = open(path, O_RDONLY);
        if (fd < 0) return fail(&c, PP_ERR_IO, "cannot open: %s", strerror(errno));
        struct stat st;
        if (fstat(fd, &st) != 0) {
            int e = errno;
            close(fd);
            return fail(&c, PP_ERR_IO, "cannot stat: %s", strerror(e));
        }
        if (!S_ISREG(st.st_mode)) {
            close(fd);
            return fail(&c, PP_ERR_IO, "not a regular file");
        }
        if ((uint64_t)st.st_size > (uint64_t)SIZE_MAX) {
            close(fd);
            return fail(&c, PP_ERR_LIMIT, "file of %lld bytes does not fit in memory", (long long)st.st_size);
        }
        size_t n = (size_t)st.st_size;
        if (n >= HEADER_SIZE) {
            void *m = mmap(NULL, n, PROT_READ, MAP_PRIVATE, fd, 0);
            close(fd);
            if (m == MAP_FAILED) return fail(&c, PP_ERR_IO, "cannot map %zu bytes: %s", n, strerror(errno));
            pp_result r = load(&c, (const uint8_t *)m, n, desc_or_null, OWN_MMAP, m, n, out_pack);
            if (r != PP_OK) munmap(m, n);
            return r;
        }
        close(fd); /* too small to map usefully: the read path reports it */
    }
#endif
#if PP_PACK_HAVE_MMAP
    {
        struct stat st;
        if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) return fail(&c, PP_ERR_IO, "not a regular file");
    }
#endif
    FILE *f = fopen(path, "rb");
    if (!f) return fail(&c, PP_ERR_IO, "cannot open: %s", strerror(errno));
    uint8_t *buf = NULL;
    size_t n = 0;
    pp_result r = read_whole(&c, f, &al, &buf, &n);
    fclose(f);
    if (r != PP_OK) return r;
    r = load(&c, buf, n, desc_or_null, OWN_HEAP, buf, n, out_pack);
    if (r != PP_OK) al.free(buf, al.user);
    return r;
}

void pp_pack_destroy(pp_pack *pack) {
    if (!pack) return;
    pp_allocator al = pack->allocator;
    ownership own = pack->own;
    void *owned = pack->owned;
    size_t owned_size = pack->owned_size;
    if (pack->decoded) al.free(pack->decoded, al.user);
    al.free(pack, al.user);
    if (own == OWN_HEAP) al.free(owned, al.user);
#if PP_PACK_HAVE_MMAP
    if (own == OWN_MMAP) munmap(owned, owned_size);
#else
    (void)owned_size;
#endif
}

const pp_skeleton *pp_pack_skeleton(const pp_pack *pack) { return &pack->skeleton; }
uint32_t pp_pack_clip_count(const pp_pack *pack) { return pack->clip_count; }
const pp_clip *pp_pack_clip(const pp_pack *pack, uint32_t index) {
    return index < pack->clip_count ? &pack->clips[index] : NULL;
}
int32_t pp_pack_find_clip(const pp_pack *pack, const char *name) {
    if (!name) return -1;
    for (uint32_t i = 0; i < pack->clip_count; ++i)
        if (strcmp(pack->clips[i].name, name) == 0) return (int32_t)i;
    return -1;
}
uint32_t pp_pack_blendspace_count(const pp_pack *pack) { return pack->blendspace_count; }
const pp_blendspace *pp_pack_blendspace(const pp_pack *pack, uint32_t index) {
    return index < pack->blendspace_count ? &pack->blendspaces[index] : NULL;
}
int32_t pp_pack_find_blendspace(const pp_pack *pack, const char *name) {
    if (!name) return -1;
    for (uint32_t i = 0; i < pack->blendspace_count; ++i)
        if (strcmp(pack->blendspaces[i].name, name) == 0) return (int32_t)i;
    return -1;
}
uint32_t pp_pack_format_version(const pp_pack *pack) { return pack->format_version; }
uint32_t pp_pack_section_count(const pp_pack *pack) { return pack->section_count; }
const pp_pack_section_info *pp_pack_section_info_at(const pp_pack *pack, uint32_t index) {
    return index < pack->section_count ? &pack->sections[index] : NULL;
}
const void *pp_pack_section(const pp_pack *pack, uint32_t type, uint64_t *out_size) {
    for (uint32_t i = 0; i < pack->section_count; ++i)
        if (pack->sections[i].type == type) {
            if (out_size) *out_size = pack->sections[i].size;
            return pack->bytes + pack->sections[i].offset;
        }
    if (out_size) *out_size = 0;
    return NULL;
}
const char *pp_pack_string(const pp_pack *pack, uint32_t offset) { return str_at(pack, offset); }
