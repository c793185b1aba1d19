/* fuzz_manifest.c: libFuzzer harness of the bake manifest loader (pp_manifest), without
 * file checks: YAML limits, schema, numbers, name resolution; every accepted manifest's
 * clips and blend spaces are walked. Run: scripts/fuzz.sh build-fuzz 60. */
#include "pp_manifest.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile uint32_t sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const pp_manifest_desc desc = {{0}, 1};
    pp_manifest *m = NULL;
    pp_diag diag = {0};
    pp_result r = pp_manifest_load_memory((const char *)data, size, "fuzz/x.bake.yaml", &desc, &m, &diag);
    if (r != PP_OK) {
        if (diag.message[0] == '\0' || diag.code != r || m) abort();
        return 0;
    }
    for (uint32_t i = 0; i < m->clip_count; ++i) {
        sink += (uint32_t)strlen(m->clips[i].name);
        if (pp_manifest_find_clip(m, m->clips[i].name) < 0) abort();
    }
    for (uint32_t i = 0; i < m->blend_space_count; ++i) sink += m->blend_spaces[i].point_count;
    pp_manifest_destroy(m);
    return 0;
}
