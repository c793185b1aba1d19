/* test_world_character.c: the character reads the world (pp_character_desc.world): its
 * machine's world variables follow the objects and boxes around it, and without a world
 * they say "nothing near". A machine of clip states (no lookup table needed). */
#include <math.h>
#include <string.h>

#include "character_fixture.h"
#include "pp_test.h"
#include "pp_world.h"

static const char sm_text[] =
    "version: 1\n"
    "default: idle\n"
    "states:\n"
    "  idle: {logic: clip, params: {clip: idle, loop: true}}\n"
    "  reach: {logic: clip, params: {clip: crouch_idle, loop: true}}\n"
    "  carry: {logic: clip, params: {clip: walk, loop: true}}\n"
    "  blocked: {logic: clip, params: {clip: idle, loop: true}}\n"
    "transitions:\n"
    "  - {from: any, to: blocked, when: box_contact, crossfade: 0}\n"
    "  - {from: idle, to: reach, when: \"!holding && object_kind == 1 && object_distance < 0.5 && abs(object_bearing) < 45\", crossfade: 0}\n"
    "  - {from: reach, to: carry, when: holding, crossfade: 0}\n"
    "  - {from: carry, to: idle, when: \"!holding\", crossfade: 0}\n";

/* A snowball 0.3 m in front of (0, 0, 1.4) facing +z; a wall at z in [3, 3.3]. */
static const char scene_text[] =
    "version: 1\n"
    "boxes:\n"
    "  wall: {min: [-3, 0, 3], max: [3, 0.6, 3.3]}\n"
    "objects:\n"
    "  ball: {kind: snowball, position: [0, 0.2, 1.9], radius: 0.2}\n"
    "characters:\n"
    "  puppet: {pack: p.pack, state_machine: p.sm.yaml, position: [0, 0]}\n";

static double g_time;
static pp_result step(pp_character *ch, pp_character_frame *f) {
    pp_phone_sample s = {g_time, {0, 1.5f, -2}, {0, 0, 0, 1}, false};
    g_time += 1.0 / 60.0;
    pp_diag d = {0};
    pp_result r = pp_character_update(ch, &s, 1.0f / 60.0f, f, NULL, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    return r;
}

static const char *state(pp_character_frame *f) { return f->state_name ? f->state_name : "?"; }

static void test_world_context(void) {
    cf_pack pk;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(cf_pack_create(&pk, 0, &d), PP_OK);
    pp_sm_def *sm = NULL;
    PP_CHECK_MSG(pp_sm_def_load_memory(sm_text, sizeof sm_text - 1, "w.sm.yaml", NULL, &sm, &d) == PP_OK, "%s",
                 d.message);
    pp_scene *scene = NULL;
    PP_CHECK_MSG(pp_scene_load_memory(scene_text, sizeof scene_text - 1, "w.scene.yaml", NULL, &scene, &d) == PP_OK,
                 "%s", d.message);
    pp_character_def *def = NULL;
    if (sm) PP_CHECK_MSG(pp_character_def_create(pk.pack, sm, NULL, &def, &d) == PP_OK, "%s", d.message);
    if (!def || !scene) goto done;
    pp_world world;
    pp_world_init(&world, scene);

    /* no world: nothing near, the machine stays */
    pp_character *ch = NULL;
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.position = pp_v3(0, 0, 1.4f);
    PP_CHECK_MSG(pp_character_create(def, &cd, &ch, &d) == PP_OK, "%s", d.message);
    if (!ch) goto done;
    pp_character_frame f;
    step(ch, &f);
    const float *v = pp_character_sm(ch)->vars;
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_DISTANCE], PP_WORLD_FAR, 0.0);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_KIND], 0.0, 0.0);
    PP_CHECK_NEAR(v[PP_SM_VAR_HOLDING] + v[PP_SM_VAR_BOX_CONTACT], 0.0, 0.0);
    step(ch, &f);
    PP_CHECK_MSG(strcmp(state(&f), "idle") == 0, "%s", state(&f));
    /* the bounds the stick and the world see: the def's local bounds at the root */
    pp_aabb b = pp_character_bounds(ch);
    PP_CHECK_NEAR(0.5f * (b.min.z + b.max.z), 1.4, 0.5);
    PP_CHECK(b.min.y <= 0.0f && b.max.y > 0.5f);

    /* the world given: the ball 0.5 - 0.2 = 0.3 m ahead */
    PP_CHECK(pp_character_set_world(ch, &world, PP_WORLD_MAX_CHARACTERS) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_character_set_world(ch, &world, 0) == PP_OK);
    step(ch, &f);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_DISTANCE], 0.3, 1e-5);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_BEARING], 0.0, 1e-3);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_KIND], 1.0, 0.0);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_SIZE], 0.2, 1e-6);
    PP_CHECK_MSG(strcmp(state(&f), "reach") == 0, "%s", state(&f));
    /* picked up (the host holds it for slot 0): carry; put down: idle */
    PP_CHECK(pp_world_hold(&world, 0, 0) == PP_OK);
    step(ch, &f);
    PP_CHECK_NEAR(v[PP_SM_VAR_HOLDING], 1.0, 0.0);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_DISTANCE], PP_WORLD_FAR, 0.0);   /* the only object is held */
    PP_CHECK_MSG(strcmp(state(&f), "carry") == 0, "%s", state(&f));
    PP_CHECK(pp_world_hold(&world, 0, -1) == PP_OK);
    step(ch, &f);
    PP_CHECK_MSG(strcmp(state(&f), "idle") == 0, "%s", state(&f));
    /* another character's slot does not hold what slot 0 holds */
    PP_CHECK(pp_world_hold(&world, 0, 1) == PP_OK);
    step(ch, &f);
    PP_CHECK_NEAR(v[PP_SM_VAR_HOLDING], 0.0, 0.0);
    PP_CHECK(pp_world_hold(&world, 0, -1) == PP_OK);
    /* the world taken away: nothing near again */
    PP_CHECK(pp_character_set_world(ch, NULL, 0) == PP_OK);
    step(ch, &f);
    PP_CHECK_NEAR(v[PP_SM_VAR_OBJECT_DISTANCE], PP_WORLD_FAR, 0.0);
    pp_character_destroy(ch);

    /* created in the world against the wall: box contact */
    cd.world = &world;
    cd.world_slot = 0;
    pp_world_fill_stick_desc(&world, &cd.stick);
    cd.position = pp_v3(0, 0, 2.9f);
    ch = NULL;
    PP_CHECK_MSG(pp_character_create(def, &cd, &ch, &d) == PP_OK, "%s", d.message);
    if (ch) {
        PP_CHECK(ch && pp_character_stick(ch) != NULL);
        step(ch, &f);
        v = pp_character_sm(ch)->vars;
        b = pp_character_bounds(ch);
        PP_CHECK_MSG(b.max.z >= 3.0f - PP_WORLD_CONTACT_GAP, "bounds end at z = %g", (double)b.max.z);
        PP_CHECK_NEAR(v[PP_SM_VAR_BOX_CONTACT], 1.0, 0.0);
        PP_CHECK_MSG(strcmp(state(&f), "blocked") == 0, "%s", state(&f));
        pp_character_destroy(ch);
    }
    cd.world_slot = PP_WORLD_MAX_CHARACTERS;
    PP_CHECK(pp_character_create(def, &cd, &ch, &d) == PP_ERR_INVALID_ARGUMENT);
done:
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    pp_scene_destroy(scene);
    cf_pack_destroy(&pk);
}

int main(void) {
    PP_RUN(test_world_context);
    return pp_test_finish();
}
