/* pp_crc32c.h: CRC-32C (Castagnoli), the checksum of pack sections.
 *
 * Polynomial 0x1EDC6F41 (reflected 0x82F63B78), initial value 0xFFFFFFFF, final XOR
 * 0xFFFFFFFF, input and output reflected: the CRC of iSCSI, ext4, SSE4.2 `crc32`.
 * Check value: pp_crc32c("123456789", 9) == 0xE3069283.
 * Portable slicing-by-8 with constant tables, or the SSE4.2 crc32 instruction on x86-64
 * CPUs that have it (same results). No global state, no init call: reentrant and usable
 * from any thread.
 *
 * Usage
 *   uint32_t crc = pp_crc32c(bytes, size);
 *   // or incrementally: crc = 0; crc = pp_crc32c_update(crc, a, na); crc = pp_crc32c_update(crc, b, nb);
 */
#ifndef PP_CRC32C_H
#define PP_CRC32C_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* CRC-32C of size bytes at data (data may be NULL when size is 0). */
uint32_t pp_crc32c(const void *data, size_t size);

/* Continues a CRC: pp_crc32c_update(pp_crc32c(a, na), b, nb) == pp_crc32c(a ++ b).
 * Start from crc = 0 for the first chunk. */
uint32_t pp_crc32c_update(uint32_t crc, const void *data, size_t size);

/* The portable table path, whatever the CPU (tests compare both paths). */
uint32_t pp_crc32c_update_portable(uint32_t crc, const void *data, size_t size);

/* True when pp_crc32c uses the CPU's CRC instruction. */
bool pp_crc32c_accelerated(void);

#ifdef __cplusplus
}
#endif
#endif /* PP_CRC32C_H */
