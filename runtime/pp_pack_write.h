/* pp_pack_write.h: building baked packs (format v1; byte layout in schemas/pack.md).
 *
 * The bake collects a skeleton, clips, blend spaces and opaque sections for later modules
 * (lookup tables, border, meshes, textures, contacts, meta) into a writer, then either
 * finishes to memory or writes a file atomically.
 *
 * Ownership. Every add/set call COPIES what it is given: the caller may free or reuse its
 * arrays as soon as the call returns. The writer owns all copies and the finished bytes;
 * pp_pack_writer_destroy frees them. Names are interned into the pack's STRS section.
 *
 * Determinism. Same calls in the same order -> byte-identical packs (no timestamps, no
 * pointers, zeroed padding). Sections are laid out STRS, SKEL, CLIP, BSPC, then the raw
 * sections in the order they were added.
 *
 * Validation. Structural mistakes (NULL arrays with nonzero counts, counts over the
 * limits, a raw section reusing a built-in tag) fail the add call. Content (NaN, non-unit
 * quaternions, parent order, clip joint_count != skeleton joint_count, blend-space clip
 * indices) is checked at finish by running the real loader over the finished bytes, so
 * the writer can never produce a pack that pp_pack_load_memory rejects; the diagnostic
 * is the loader's ("clip 'walk': frame 12 joint 3: rotation is NaN").
 *
 * Atomic files. pp_pack_writer_write_file writes to a temporary file in the destination
 * directory, fsyncs it, renames it over the destination and fsyncs the directory. On any
 * failure the previous file at path (if any) is untouched and no temporary file remains.
 *
 * Threading. A writer is single-threaded; separate writers are independent.
 *
 * Usage
 *   pp_pack_writer *w; pp_diag diag = {0};
 *   if (pp_pack_writer_create(NULL, &w, &diag) != PP_OK) ...
 *   pp_pack_writer_set_skeleton(w, &skeleton, &diag);
 *   pp_pack_writer_add_clip(w, &walk, NULL, &diag);          // clip index 0
 *   pp_pack_writer_add_blendspace(w, &locomotion, NULL, &diag);
 *   pp_pack_writer_add_section(w, PP_SECTION_LOOKUP, bytes, size, 0, &diag);
 *   if (pp_pack_writer_write_file(w, "out/puppet.pack", &diag) != PP_OK) puts(diag.message);
 *   pp_pack_writer_destroy(w);
 */
#ifndef PP_PACK_WRITE_H
#define PP_PACK_WRITE_H

#include "pp_base.h"
#include "pp_pack.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits: PP_PACK_MAX_* in pp_pack.h (the loader enforces the same ones). */

typedef struct pp_pack_writer pp_pack_writer;

typedef struct pp_pack_writer_desc {
    pp_allocator allocator;   /* zero = libc; used for every copy and the finished bytes */
} pp_pack_writer_desc;

pp_result pp_pack_writer_create(const pp_pack_writer_desc *desc_or_null, pp_pack_writer **out_writer,
                                pp_diag *diag);
void pp_pack_writer_destroy(pp_pack_writer *writer);   /* NULL is fine */

/* Sets (or replaces) the skeleton. joint_names must be non-NULL; inverse_bind may be NULL.
 * On failure the writer holds no skeleton (set one again before finishing). */
pp_result pp_pack_writer_set_skeleton(pp_pack_writer *writer, const pp_skeleton *skeleton, pp_diag *diag);

/* Appends a clip; out_index_or_null receives its index in the pack (0, 1, ...), which is
 * what pp_blendspace.clips refers to. clip->name must be non-NULL. */
pp_result pp_pack_writer_add_clip(pp_pack_writer *writer, const pp_clip *clip, uint32_t *out_index_or_null,
                                  pp_diag *diag);

/* Stores clip index's frames as a compact blob (pp_clip_compact.h; the bake's
 * bake/pp_clip_compress.c makes it) in section CLPQ instead of floats in CLIP; the pack is
 * then format 2. blob NULL (size 0) goes back to floats. The blob is copied. */
pp_result pp_pack_writer_set_clip_compact(pp_pack_writer *writer, uint32_t index, const void *blob, size_t size,
                                          pp_diag *diag);

/* Appends a blend space (its clips[] are clip indices of this pack). */
pp_result pp_pack_writer_add_blendspace(pp_pack_writer *writer, const pp_blendspace *blendspace,
                                        uint32_t *out_index_or_null, pp_diag *diag);

/* Appends an opaque section for a later module. type: four printable ASCII characters
 * (PP_FOURCC), not one of STRS/SKEL/CLIP/BSPC. flags: PP_PACK_SECTION_REQUIRED (a loader
 * that does not know the type must refuse the pack) plus bits 16..31, free for the
 * owning module; bits 1..15 are reserved and must be 0. bytes may be NULL when size is 0. */
pp_result pp_pack_writer_add_section(pp_pack_writer *writer, uint32_t type, const void *bytes, size_t size,
                                     uint32_t flags, pp_diag *diag);

/* Interns a NUL-terminated string into STRS and returns its offset (stable from this call
 * on; pp_pack_string(pack, offset) returns it after loading). Equal strings share one offset. */
pp_result pp_pack_writer_add_string(pp_pack_writer *writer, const char *string, uint32_t *out_offset,
                                    pp_diag *diag);

/* Lays out and validates the pack. *out_bytes (64-byte aligned) stays owned by the writer
 * and valid until the next finish/write_file or destroy. The writer stays usable. */
pp_result pp_pack_writer_finish(pp_pack_writer *writer, const void **out_bytes, size_t *out_size,
                                pp_diag *diag);

/* finish + pp_file_write_atomic. */
pp_result pp_pack_writer_write_file(pp_pack_writer *writer, const char *path, pp_diag *diag);

/* Writes size bytes to path atomically (temp file in the same directory, fsync, rename,
 * directory fsync). On failure returns PP_ERR_IO with a message naming path and the
 * system error; the previous file at path is untouched and no temp file is left behind.
 * Refuses (pp_file_check_output) an existing path that is not a regular file: a
 * directory, a symlink, a device, a FIFO or a socket is never replaced. Before writing it
 * removes the temp files ".BASE.tmp-XXXXXX" of earlier writes to the same path that were
 * killed before their rename (ours, regular, older than PP_FILE_STALE_TEMP_SECONDS).
 * Usable for any output file of the bake or the tools. */
pp_result pp_file_write_atomic(const char *path, const void *bytes, size_t size, pp_diag *diag);

#define PP_FILE_STALE_TEMP_SECONDS 60

/* Checks an output path before any work is done: not empty; when it exists, a regular
 * file (PP_ERR_IO otherwise) and not the same file (device + inode) as any of the inputs
 * (PP_ERR_INVALID_ARGUMENT: "the output is the input 'x.trace'"). NULL inputs are skipped. */
pp_result pp_file_check_output(const char *path, const char *const *inputs, size_t input_count, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif /* PP_PACK_WRITE_H */
