/* fuzz_scene.c: libFuzzer harness of the scene loader (runtime/world/pp_scene.h).
 *
 * Built by runtime/world.cmake (PP_FUZZ=ON, clang) against the runtime sources with
 * -fsanitize=fuzzer,address,undefined; replayed over tests/fuzz/corpus/scene/ in every
 * test build (scene_fuzz_replay). Whatever the loader accepts must be safe to use: a world
 * is made from it and every query runs over every object, box and character.
 * Run: scripts/fuzz.sh build-fuzz 60.
 */
#include "pp_scene.h"
#include "pp_world.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static volatile float sink;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    pp_scene *scene = NULL;
    pp_diag diag;
    memset(&diag, 0, sizeof diag);
    if (pp_scene_load_memory((const char *)data, size, "fuzz.scene.yaml", NULL, &scene, &diag) != PP_OK) {
        sink += (float)strlen(diag.message);
        return 0;
    }
    static pp_world world;
    pp_world_init(&world, scene);
    for (uint32_t i = 0; i < scene->character_count; ++i) {
        const pp_vec3 c = scene->characters[i].position;
        const pp_aabb b = {{c.x - 0.3f, c.y, c.z - 0.3f}, {c.x + 0.3f, c.y + 1.8f, c.z + 0.3f}};
        pp_world_set_character_bounds(&world, i, &b);
    }
    for (uint32_t i = 0; i < world.object_count; ++i) {
        const pp_vec3 p = world.objects[i].position;
        pp_world_nearest n;
        pp_world_nearest_object(&world, pp_v3(p.x + 1.0f, world.floor_y, p.z), &n);
        pp_world_hit h;
        pp_world_ray_cast(&world, pp_v3(p.x, p.y + 5.0f, p.z - 5.0f), pp_v3(0, -1, 1), 50.0f, &h);
        pp_world_segment s;
        pp_world_shorten_segment(&world, pp_v3(p.x, p.y + 2.0f, p.z), pp_v3(p.x + 3.0f, world.floor_y - 1.0f, p.z), 0.05f,
                                 0.05f, &s);
        pp_world_context c;
        pp_world_character_context(&world, 0, pp_v3(p.x, world.floor_y, p.z + 1.0f), 0.3f, NULL, &c);
        sink += n.distance + h.distance + s.end.y + c.object_bearing;
        if (!isfinite(n.distance) || !isfinite(h.distance) || !isfinite(c.object_bearing)) __builtin_trap();
    }
    pp_scene_destroy(scene);
    return 0;
}
