/* pp_meta.c: the META text reader (see pp_meta.h). */
#include "pp_meta.h"

#include <string.h>

int pp_meta_value(const char *meta, size_t size, const char *key, char *out, size_t out_size) {
    if (out_size == 0) return 0;
    out[0] = '\0';
    if (!meta || !key) return 0;
    const size_t klen = strlen(key);
    size_t i = 0;
    while (i < size) {
        size_t e = i;
        while (e < size && meta[e] != '\n') ++e;
        if (e - i > klen && memcmp(meta + i, key, klen) == 0 && meta[i + klen] == ':') {
            size_t v = i + klen + 1;
            while (v < e && meta[v] == ' ') ++v;
            size_t n = e - v;
            int cut = 0;
            if (n > out_size - 1) { n = out_size - 1; cut = 1; }
            memcpy(out, meta + v, n);
            out[n] = '\0';
            return cut ? 2 : 1;
        }
        i = e + 1;
    }
    return 0;
}
