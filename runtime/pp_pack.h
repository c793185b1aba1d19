/* pp_pack.h: loading baked packs (format v1; byte layout in schemas/pack.md).
 *
 * A pack is one little-endian file: a header, a section table, and 64-byte aligned
 * sections, each with a type tag and a CRC-32C. Loading validates *everything* before
 * returning (header fields, every offset/count/index, checksums, NaN/Inf, parent order,
 * string termination): a pack is untrusted bytes. A bad pack yields a result code and a
 * message naming the problem ("section CLIP: checksum mismatch", "pack format 2, runtime
 * expects 1: re-bake"), never a crash.
 *
 * Ownership. pp_pack_load_memory is zero-copy: the skeleton, clips and blend spaces
 * returned are views into the caller's bytes, which must stay alive and unchanged until
 * pp_pack_destroy. pp_pack_load_file maps the file (or reads it when mapping is not
 * available) and owns that memory. Either way the pack makes one allocation for its
 * views, with the allocator from the desc, stored inside the pack.
 *
 * Threading. A loaded pack is immutable: share it between threads and characters.
 *
 * Cost. Loading is one CRC-32C pass (SSE4.2 when available) plus one validation pass
 * over the bytes and never copies them: about 0.2 ms for a 370 KB pack of 41 joints and
 * 5 clips on the development machine. Writing packs: pp_pack_write.h.
 *
 * Usage
 *   pp_pack *pack; pp_diag diag = {0};
 *   if (pp_pack_load_file(path, NULL, &pack, &diag) != PP_OK) { puts(diag.message); return 1; }
 *   const pp_clip *walk = pp_pack_clip(pack, (uint32_t)pp_pack_find_clip(pack, "walk"));
 *   ...
 *   pp_pack_destroy(pack);
 */
#ifndef PP_PACK_H
#define PP_PACK_H

#include "pp_base.h"
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_blendspace.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Format 2 (issue 15) adds compact clips (section CLPQ, REQUIRED); the writer writes 2 only
 * when a clip is compact, so packs without them stay format 1. The reader reads 1 and 2. */
#define PP_PACK_FORMAT_VERSION 2u
#define PP_PACK_FORMAT_VERSION_MIN 1u

/* Section type tags: four ASCII characters, stored little-endian (first char first). */
#define PP_FOURCC(a, b, c, d) \
    ((uint32_t)(uint8_t)(a) | ((uint32_t)(uint8_t)(b) << 8) | ((uint32_t)(uint8_t)(c) << 16) | ((uint32_t)(uint8_t)(d) << 24))
#define PP_SECTION_STRINGS    PP_FOURCC('S', 'T', 'R', 'S')
#define PP_SECTION_SKELETON   PP_FOURCC('S', 'K', 'E', 'L')
#define PP_SECTION_CLIPS      PP_FOURCC('C', 'L', 'I', 'P')
#define PP_SECTION_BLENDSPACE PP_FOURCC('B', 'S', 'P', 'C')
/* compact clips (format 2): the frames of the CLIP entries whose frames_offset is 0,
 * quantised (pp_clip_compact.h), decoded once at load into frames the pack holds */
#define PP_SECTION_CLIPS_COMPACT PP_FOURCC('C', 'L', 'P', 'Q')
#define PP_CLPQ_VERSION 1u
/* decoded compact frames of one pack, at most (transforms; 40 bytes each) */
#define PP_PACK_MAX_DECODED_TRANSFORMS (1u << 23)
/* Reserved for later modules (parsed by their own modules through pp_pack_section): */
#define PP_SECTION_LOOKUP     PP_FOURCC('L', 'O', 'O', 'K')  /* IDW probe tables + dense grids */
#define PP_SECTION_BORDER     PP_FOURCC('B', 'O', 'R', 'D')  /* border mesh of feasible input */
#define PP_SECTION_MESH       PP_FOURCC('M', 'E', 'S', 'H')  /* Draco-compressed meshes */
#define PP_SECTION_TEXTURE    PP_FOURCC('T', 'E', 'X', 'R')  /* images */
#define PP_SECTION_CONTACTS   PP_FOURCC('C', 'N', 'T', 'C')  /* contact labels */
#define PP_SECTION_META       PP_FOURCC('M', 'E', 'T', 'A')  /* bake provenance (text) */

typedef struct pp_pack pp_pack;

typedef struct pp_pack_desc {
    pp_allocator allocator;   /* zero = libc */
    bool no_mmap;             /* pp_pack_load_file: read() into memory instead of mmap */
} pp_pack_desc;

/* Section flags (pp_pack_section_info.flags). Bits 1..15 are reserved (must be 0);
 * bits 16..31 belong to the module that owns the section type. */
#define PP_PACK_SECTION_REQUIRED 1u  /* a loader that does not know the type refuses the pack */

/* Limits the loader (and the writer) enforce. */
#define PP_PACK_MAX_CLIPS 65535u
#define PP_PACK_MAX_BLENDSPACES 4096u
#define PP_PACK_MAX_SECTIONS 256u
#define PP_PACK_MAX_CONTACTS 4096u   /* per clip */

typedef struct pp_pack_section_info {
    uint32_t type;            /* PP_SECTION_* */
    uint32_t flags;
    uint64_t offset;          /* from the start of the pack, multiple of 64 */
    uint64_t size;            /* bytes */
    uint32_t checksum;        /* CRC-32C of the section bytes */
} pp_pack_section_info;

/* bytes must be at least 8-byte aligned (the loader checks and fails otherwise).
 * Errors: PP_ERR_TRUNCATED (size < header or < total_size), PP_ERR_BAD_MAGIC, PP_ERR_VERSION,
 * PP_ERR_ENDIAN (byte order / float format tag), PP_ERR_CHECKSUM (section table or a
 * section), PP_ERR_CORRUPT (anything else out of range), PP_ERR_UNSUPPORTED (an unknown
 * section flagged required, header flags), PP_ERR_OUT_OF_MEMORY, PP_ERR_INVALID_ARGUMENT
 * (misaligned bytes). On failure *out_pack is NULL and nothing is allocated. */
pp_result pp_pack_load_memory(const void *bytes, size_t size, const pp_pack_desc *desc_or_null,
                              pp_pack **out_pack, pp_diag *diag);
/* Maps the file read-only (MAP_PRIVATE) or, with desc.no_mmap or where mmap is not
 * available, reads it. Messages are prefixed with path. PP_ERR_IO when it cannot be
 * opened/read or is not a regular file, PP_ERR_LIMIT when it is too large for memory.
 * A mapped file must not be truncated in place while loaded (write packs with
 * pp_file_write_atomic, which replaces the file instead of rewriting it). */
pp_result pp_pack_load_file(const char *path, const pp_pack_desc *desc_or_null,
                            pp_pack **out_pack, pp_diag *diag);
void pp_pack_destroy(pp_pack *pack);

const pp_skeleton *pp_pack_skeleton(const pp_pack *pack);
uint32_t pp_pack_clip_count(const pp_pack *pack);
const pp_clip *pp_pack_clip(const pp_pack *pack, uint32_t index);      /* NULL if out of range */
int32_t pp_pack_find_clip(const pp_pack *pack, const char *name);      /* -1 if absent */
uint32_t pp_pack_blendspace_count(const pp_pack *pack);
const pp_blendspace *pp_pack_blendspace(const pp_pack *pack, uint32_t index);
int32_t pp_pack_find_blendspace(const pp_pack *pack, const char *name);

uint32_t pp_pack_section_count(const pp_pack *pack);
const pp_pack_section_info *pp_pack_section_info_at(const pp_pack *pack, uint32_t index);
/* First section of the given type (checksum already verified): its bytes and size, or
 * NULL. Later modules (lookup tables, meshes) parse their own sections through this. */
const void *pp_pack_section(const pp_pack *pack, uint32_t type, uint64_t *out_size);
/* A string from the STRS section by offset, NULL when out of range (offsets are
 * validated at load, so NULL means a caller bug). */
const char *pp_pack_string(const pp_pack *pack, uint32_t offset);
/* The format version in the pack's header (1 or 2). */
uint32_t pp_pack_format_version(const pp_pack *pack);

/* Printable name of a section tag ("CLIP"); buf must hold 5 bytes. */
const char *pp_section_type_name(uint32_t type, char buf[5]);

#ifdef __cplusplus
}
#endif
#endif
