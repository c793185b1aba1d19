/* fuzz_bvh.c: libFuzzer harness of the BVH parser (pp_bvh): parse, then every joint's
 * local transform at the first, middle and last frame, the rest height and the unit
 * guess. Run: scripts/fuzz.sh build-fuzz 60 (seeds: tests/fuzz/corpus/bvh/). */
#include "pp_bvh.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    pp_bvh *b = NULL;
    pp_diag diag = {0};
    pp_result r = pp_bvh_parse((const char *)data, size, "fuzz.bvh", &b, &diag);
    if (r != PP_OK) {
        if (diag.message[0] == '\0' || diag.code != r) abort();
        return 0;
    }
    const uint32_t frames[3] = {0, b->frame_count / 2, b->frame_count - 1};
    for (int k = 0; k < 3; ++k)
        for (uint32_t j = 0; j < b->joint_count; ++j) {
            pp_transform t;
            pp_bvh_local(b, frames[k], j, &t);
            sink += t.translation.x + t.rotation.w;
        }
    sink += pp_bvh_rest_height(b) + pp_bvh_guess_unit_scale(b, NULL);
    pp_bvh_free(b);
    return 0;
}
