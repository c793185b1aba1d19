/* pp_image.h: images for the bake and tools, through OpenImageIO (C shim).
 *
 * 8-bit images, row-major, top row first, channels interleaved (1..4).
 * Every call catches exceptions at the shim boundary and reports through pp_diag.
 * Writes are atomic: a temporary file next to the target, then rename.
 */
#ifndef PP_IMAGE_H
#define PP_IMAGE_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_image {
    uint32_t width, height, channels;
    uint8_t *pixels;   /* [height * width * channels], owned; free with pp_image_free */
} pp_image;

/* Reads any format OpenImageIO knows (PNG, JPEG, ...) from a file or from memory
 * (e.g. an image embedded in a glb). Converts to 8-bit; keeps the channel count. */
pp_result pp_image_read_file(const char *path, pp_image *out, pp_diag *diag);
pp_result pp_image_read_memory(const void *bytes, size_t size, const char *name_for_errors,
                               pp_image *out, pp_diag *diag);
/* Resizes (filtered) to width x height, same channels. */
pp_result pp_image_resize(const pp_image *src, uint32_t width, uint32_t height, pp_image *out,
                          pp_diag *diag);
/* Writes PNG (or whatever the extension says) atomically. */
pp_result pp_image_write(const char *path, const pp_image *img, pp_diag *diag);
/* Encodes PNG into memory (malloc'd; free with free()). */
pp_result pp_image_encode_png(const pp_image *img, uint8_t **out_bytes, size_t *out_size,
                              pp_diag *diag);
void pp_image_free(pp_image *img);

#ifdef __cplusplus
}
#endif
#endif
