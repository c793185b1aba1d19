/* pp_meta.h: reading the pack's META text (section META, schemas/pack.md): lines
 * `key: value` written by the bake (provenance, the feet, the facing, the blend-space
 * inputs, the joint roles). One reader for the bake's check, the runtime and the tools.
 *
 * The text is untrusted: every read is bounded by its size, it need not end in NUL, a
 * value longer than the caller's buffer is cut (and reported so).
 *
 * Usage
 *   uint64_t size; const char *meta = (const char *)pp_pack_section(pack, PP_SECTION_META, &size);
 *   char feet[512];
 *   if (meta && pp_meta_value(meta, (size_t)size, "feet", feet, sizeof feet) > 0) ...
 */
#ifndef PP_META_H
#define PP_META_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The value of the first line "key: value" (spaces after the colon skipped, the line's
 * end excluded) copied into out with a NUL (out_size >= 1). Returns 1 when found, 2 when
 * found but cut to out_size - 1 bytes, 0 when absent (out is then ""). */
int pp_meta_value(const char *meta, size_t size, const char *key, char *out, size_t out_size);

#ifdef __cplusplus
}
#endif
#endif
