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

#define PP_PACK_FORMAT_VERSION 1u

/* Section type tags: four ASCII characters, stored little-endian (first char first). */
#define PP_FOURCC(a, b, c, d) \
    ((uint32_t)(uint8_t)(a) | ((uint32_t)(uint8_t)(b) << 8) | ((uint32_t)(uint8_t)(c) << 16) | ((uint32_t)(uint8_t)(d) << 24))
#define PP_SECTION_STRINGS    PP_FOURCC('S', 'T', 'R', 'S')
#define PP_SECTION_SKELETON   PP_FOURCC('S', 'K', 'E', 'L')
#define PP_SECTION_CLIPS      PP_FOURCC('C', 'L', 'I', 'P')
#define PP_SECTION_BLENDSPACE PP_FOURCC('B', 'S', 'P', 'C')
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
} pp_pack_desc;

typedef struct pp_pack_section_info {
    uint32_t type;            /* PP_SECTION_* */
    uint32_t flags;
    uint64_t offset;          /* from the start of the pack, multiple of 64 */
    uint64_t size;            /* bytes */
    uint32_t checksum;        /* CRC-32C of the section bytes */
} pp_pack_section_info;

/* bytes must be at least 8-byte aligned (the loader checks and fails otherwise). */
pp_result pp_pack_load_memory(const void *bytes, size_t size, const pp_pack_desc *desc_or_null,
                              pp_pack **out_pack, pp_diag *diag);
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
/* Printable name of a section tag ("CLIP"); buf must hold 5 bytes. */
const char *pp_section_type_name(uint32_t type, char buf[5]);

#ifdef __cplusplus
}
#endif
#endif
