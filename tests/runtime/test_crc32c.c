/* test_crc32c.c: CRC-32C against published vectors (RFC 3720 B.4, the "123456789" check
 * value) and against a bitwise reference for every length/alignment/split. */
#include "pp_crc32c.h"
#include "pp_test.h"

#include <stdint.h>
#include <string.h>

static uint32_t crc_bitwise(const uint8_t *p, size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    }
    return ~c;
}

static void test_vectors(void) {
    PP_CHECK_EQ_INT(pp_crc32c("123456789", 9), 0xE3069283u);
    PP_CHECK_EQ_INT(pp_crc32c(NULL, 0), 0u);
    uint8_t b[32];
    memset(b, 0, sizeof b);
    PP_CHECK_EQ_INT(pp_crc32c(b, 32), 0x8A9136AAu);
    memset(b, 0xFF, sizeof b);
    PP_CHECK_EQ_INT(pp_crc32c(b, 32), 0x62A8AB43u);
    for (int i = 0; i < 32; ++i) b[i] = (uint8_t)i;
    PP_CHECK_EQ_INT(pp_crc32c(b, 32), 0x46DD794Eu);
    for (int i = 0; i < 32; ++i) b[i] = (uint8_t)(31 - i);
    PP_CHECK_EQ_INT(pp_crc32c(b, 32), 0x113FDB5Cu);
}

static void test_against_reference(void) {
    static uint8_t data[1100];
    uint32_t x = 0x12345678u;
    for (size_t i = 0; i < sizeof data; ++i) {
        x = x * 1664525u + 1013904223u;
        data[i] = (uint8_t)(x >> 24);
    }
    int bad = 0;
    for (size_t off = 0; off < 8; ++off)
        for (size_t n = 0; n <= 1024; ++n)
            if (pp_crc32c(data + off, n) != crc_bitwise(data + off, n) ||
                pp_crc32c_update_portable(0, data + off, n) != crc_bitwise(data + off, n))
                ++bad;
    PP_CHECK_EQ_INT(bad, 0);
    printf("  (CRC instruction %s)\n", pp_crc32c_accelerated() ? "used" : "not available: table path only");
}

static void test_incremental(void) {
    static uint8_t data[300];
    for (size_t i = 0; i < sizeof data; ++i) data[i] = (uint8_t)(i * 7u + 3u);
    uint32_t whole = pp_crc32c(data, sizeof data);
    int bad = 0;
    for (size_t split = 0; split <= sizeof data; ++split) {
        uint32_t c = pp_crc32c_update(0, data, split);
        c = pp_crc32c_update(c, data + split, sizeof data - split);
        if (c != whole) ++bad;
        c = pp_crc32c_update_portable(0, data, split);
        c = pp_crc32c_update(c, data + split, sizeof data - split); /* the two paths mix */
        if (c != whole) ++bad;
    }
    PP_CHECK_EQ_INT(bad, 0);
    /* a single flipped bit always changes the CRC */
    int same = 0;
    for (size_t i = 0; i < sizeof data * 8; ++i) {
        data[i / 8] ^= (uint8_t)(1u << (i % 8));
        if (pp_crc32c(data, sizeof data) == whole) ++same;
        data[i / 8] ^= (uint8_t)(1u << (i % 8));
    }
    PP_CHECK_EQ_INT(same, 0);
}

int main(void) {
    PP_RUN(test_vectors);
    PP_RUN(test_against_reference);
    PP_RUN(test_incremental);
    return pp_test_finish();
}
