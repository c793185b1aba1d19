/* fuzz_gltf.c: libFuzzer harness of the glTF/GLB import through the bake's own import
 * (pp_import_character: tinygltf + KHR_draco_mesh_compression + the layout checks of
 * pp_gltf_read.cc), then every animation as a clip (pp_import_clip, by index), so that
 * the size limits of both are exercised. The input goes to a file (the importer reads
 * paths; external buffer URIs resolve next to it, in a private temp directory).
 * Run: scripts/fuzz.sh build-fuzz 60 (seeds: tests/fuzz/corpus/gltf/). */
#define _POSIX_C_SOURCE 200809L
#include "pp_import.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char g_path[256];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (!g_path[0]) {
        char dir[] = "/tmp/pp_fuzz_gltf_XXXXXX";
        if (!mkdtemp(dir)) abort();
        snprintf(g_path, sizeof g_path, "%s/in.glb", dir);
    }
    FILE *f = fopen(g_path, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    fclose(f);
    pp_imported *imp = NULL;
    pp_diag diag = {0};
    pp_import_desc desc;
    memset(&desc, 0, sizeof desc);
    pp_result r = pp_import_character(g_path, &desc, &imp, &diag);
    if (r != PP_OK) {
        if (diag.message[0] == '\0' || diag.code != r || imp) abort();
        return 0;
    }
    for (uint32_t i = 0; i < 4; ++i) {
        pp_import_clip_desc cd;
        memset(&cd, 0, sizeof cd);
        char name[16];
        snprintf(name, sizeof name, "c%u", i);
        cd.name = name;
        cd.loop = -1;
        cd.extract_root_motion = (int)(i & 1u);
        cd.animation_indices = &i;
        cd.animation_index_count = 1;
        pp_diag cdiag = {0};
        pp_result cr = pp_import_clip(imp, &cd, &cdiag);
        if (cr != PP_OK && cdiag.message[0] == '\0') abort();
        if (cr == PP_ERR_NOT_FOUND || cr == PP_ERR_INVALID_ARGUMENT) break; /* no such animation */
    }
    pp_import_destroy(imp);
    return 0;
}
