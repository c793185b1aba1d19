/* fuzz_pack.c: libFuzzer harness of the pack loader.
 *
 * Built by tools/info.cmake (PP_FUZZ=ON, clang) against the runtime sources with
 * -fsanitize=fuzzer,address,undefined and FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, which
 * makes the loader ignore checksum mismatches (it still computes them) so that mutations
 * reach the field validation behind them. Every view of an accepted pack is touched, and
 * the runtime jobs run over it: whatever the loader accepts must be safe to use.
 * Run: scripts/fuzz.sh build-fuzz 60 (seeds: tests/fuzz/corpus/pack/).
 */
#include "pp_clip.h"
#include "pp_lookup.h"
#include "pp_pack.h"
#include "pp_pose.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile uint32_t sink;

static void touch(const void *p, size_t n) {
    const uint8_t *b = (const uint8_t *)p;
    uint32_t acc = 0;
    for (size_t i = 0; i < n; ++i) acc += b[i];
    sink += acc;
}

static pp_transform local[PP_MAX_JOINTS];
static pp_mat4 model[PP_MAX_JOINTS], skin[PP_MAX_JOINTS];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    /* The loader wants 8-byte aligned bytes; libFuzzer's are not. */
    uint8_t *copy = (uint8_t *)aligned_alloc(64, (size + 64) & ~(size_t)63);
    if (!copy) return 0;
    if (size) memcpy(copy, data, size);
    pp_pack *pk = NULL;
    pp_diag diag = {0};
    if (pp_pack_load_memory(copy, size, NULL, &pk, &diag) == PP_OK) {
        const pp_skeleton *sk = pp_pack_skeleton(pk);
        for (uint32_t j = 0; j < sk->joint_count; ++j) {
            sink += (uint32_t)strlen(sk->joint_names[j]);
            sink += (uint32_t)(sk->parents[j] + 1);
        }
        touch(sk->rest, sizeof(pp_transform) * sk->joint_count);
        if (sk->inverse_bind) touch(sk->inverse_bind, sizeof(pp_mat4) * sk->joint_count);
        pp_local_to_model_job l2m = {sk, sk->rest, model, PP_MAX_JOINTS, NULL};
        pp_local_to_model_run(&l2m);
        pp_skinning_job sj = {sk, model, skin, PP_MAX_JOINTS};
        pp_skinning_run(&sj);
        for (uint32_t i = 0; i < pp_pack_clip_count(pk); ++i) {
            const pp_clip *c = pp_pack_clip(pk, i);
            sink += (uint32_t)strlen(c->name);
            touch(c->frames, sizeof(pp_transform) * (size_t)c->frame_count * c->joint_count);
            if (c->root_motion) touch(c->root_motion, sizeof(pp_root_sample) * c->frame_count);
            if (c->contact_count) touch(c->contacts, sizeof(pp_contact) * c->contact_count);
            pp_sample_job job = {c, 0.37f, local, PP_MAX_JOINTS};
            pp_sample_run(&job);
            pp_root_sample rs = pp_clip_root_at(c, 1.37f);
            sink += (uint32_t)(rs.yaw != rs.yaw);
            if (pp_pack_find_clip(pk, c->name) < 0) abort(); /* names resolve */
        }
        for (uint32_t i = 0; i < pp_pack_blendspace_count(pk); ++i) {
            const pp_blendspace *b = pp_pack_blendspace(pk, i);
            sink += (uint32_t)strlen(b->name);
            touch(b->points, sizeof(float) * (size_t)b->point_count * b->dim);
            touch(b->clips, sizeof(uint32_t) * b->point_count);
            touch(b->simplices, sizeof(uint32_t) * (size_t)b->simplex_count * (b->dim + 1));
            float w[PP_BLENDSPACE_MAX_POINTS], p[PP_BLENDSPACE_MAX_DIM] = {0.3f, 0.6f, 0.9f}, proj[3];
            pp_blendspace_weights(b, p, w, proj);
            for (uint32_t k = 0; k < b->point_count; ++k)
                if (pp_pack_clip(pk, b->clips[k]) == NULL) abort(); /* indices were validated */
        }
        /* lookup tables and borders (LOOK v1..v4, BORD): parsed from untrusted bytes, then
         * every accepted table queried (grid in either encoding, exact IDW) and every border
         * projected onto */
        uint64_t look_n = 0, bord_n = 0;
        const void *look = pp_pack_section(pk, PP_SECTION_LOOKUP, &look_n);
        const void *bord = pp_pack_section(pk, PP_SECTION_BORDER, &bord_n);
        static pp_lookup_table tables[PP_LOOKUP_MAX_TABLES];
        static pp_lookup_border borders[PP_LOOKUP_MAX_TABLES];
        uint32_t nt = 0, nb = 0;
        pp_diag ld = {0};
        if (look && pp_lookup_parse(look, (size_t)look_n, tables, PP_LOOKUP_MAX_TABLES, &nt, &ld) == PP_OK) {
            for (uint32_t i = 0; i < nt; ++i) {
                float u[PP_LOOKUP_MAX_DIM] = {0.37f, 0.8f, 0.5f}, pq[PP_LOOKUP_MAX_DIM];
                if (pp_lookup_query(&tables[i], u, pq) == PP_OK) sink += (uint32_t)(pq[0] != pq[0]);
                if (tables[i].probe_count <= 4096 && pp_lookup_idw(&tables[i], u, pq) == PP_OK)
                    sink += (uint32_t)(pq[0] != pq[0]);
            }
        } else if (look && ld.message[0] == '\0') {
            abort();
        }
        if (bord && pp_lookup_border_parse(bord, (size_t)bord_n, borders, PP_LOOKUP_MAX_TABLES, &nb, &ld) == PP_OK) {
            for (uint32_t i = 0; i < nb; ++i) {
                float u[PP_LOOKUP_MAX_DIM] = {2.5f, 0.8f, 0.5f};
                pp_border_projection pr;
                if (pp_lookup_border_project(&borders[i], u, &pr) == PP_OK) sink += (uint32_t)(pr.speed_factor != pr.speed_factor);
            }
        }
        for (uint32_t i = 0; i < pp_pack_section_count(pk); ++i) {
            const pp_pack_section_info *s = pp_pack_section_info_at(pk, i);
            uint64_t n = 0;
            const void *bytes = pp_pack_section(pk, s->type, &n);
            if (bytes && n) touch(bytes, (size_t)n);
        }
        pp_pack_destroy(pk);
    } else if (diag.message[0] == '\0' || diag.code == PP_OK) {
        abort(); /* every failure explains itself */
    }
    free(copy);
    return 0;
}
