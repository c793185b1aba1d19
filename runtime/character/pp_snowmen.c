/* pp_snowmen.c: stacks of snowballs that come alive (see pp_snowmen.h). */
#include "pp_snowmen.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "pp_pose.h"

pp_result pp_snowmen_init(pp_snowmen *s, const pp_snowmen_desc *desc, pp_world *world, pp_diag *diag) {
    assert(s && desc);
    memset(s, 0, sizeof *s);
    const uint32_t objects = desc->objects ? desc->objects : PP_SCENE_SNOWMAN_DEFAULT_OBJECTS;
    if (!desc->def || !world || desc->first_slot >= PP_WORLD_MAX_CHARACTERS || objects < 2 ||
        objects > PP_WORLD_MAX_STACK || !(desc->wake >= 0.0f) || !isfinite(desc->wake))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pp_snowmen_init: needs a def, a world, a slot < %d, objects 2..%d and a finite wake >= 0",
                           PP_WORLD_MAX_CHARACTERS, PP_WORLD_MAX_STACK);
    s->desc = *desc;
    s->desc.objects = objects;
    s->world = world;
    return PP_OK;
}

void pp_snowmen_free(pp_snowmen *s) {
    if (!s) return;
    const pp_allocator a = pp_allocator_resolve(&s->desc.character.allocator);
    for (uint32_t k = 0; k < s->count; ++k) {
        pp_character_destroy(s->alive[k].character);
        pp_free(&a, s->alive[k].local);
        pp_free(&a, s->alive[k].world);
    }
    s->count = 0;
}

static bool same_pending(const pp_snowmen *s, const pp_world_stack *st) {
    if (s->pending_count != st->count) return false;
    for (uint32_t i = 0; i < st->count; ++i)
        if (s->pending[i] != st->objects[i]) return false;
    return true;
}

static pp_result spawn(pp_snowmen *s, const pp_world_stack *st, double time, pp_vec3 face, int32_t *out_born,
                       pp_diag *diag) {
    pp_world *w = s->world;
    const uint32_t slot = s->desc.first_slot + s->count;
    if (s->count >= PP_SNOWMEN_MAX || slot >= PP_WORLD_MAX_CHARACTERS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "no room for another snowman (%u alive, world slot %u)",
                           s->count, slot);
    pp_snowman_alive *a = &s->alive[s->count];
    memset(a, 0, sizeof *a);
    pp_snowman_fit fit;
    pp_result r = pp_snowman_from_stack(st->centres, st->radii, st->count, w->floor_y, &fit, &a->placement, diag);
    if (r == PP_OK) r = pp_snowman_bind(&fit, pp_character_def_skeleton(s->desc.def), &a->binding, diag);
    if (r != PP_OK) return r;
    pp_character_desc cd = s->desc.character;
    cd.position = a->placement.position;
    cd.scale = a->placement.scale;
    const float dx = face.x - cd.position.x, dz = face.z - cd.position.z;
    cd.yaw = (dx * dx + dz * dz > 1e-12f) ? atan2f(dx, dz) : 0.0f;
    cd.world = w;
    cd.world_slot = slot;
    const uint32_t n = pp_character_def_skeleton(s->desc.def)->joint_count;
    const pp_allocator al = pp_allocator_resolve(&s->desc.character.allocator);
    a->local = (pp_transform *)pp_alloc(&al, sizeof(pp_transform) * n, 16);
    a->world = (pp_mat4 *)pp_alloc(&al, sizeof(pp_mat4) * n, 16);
    if (!a->local || !a->world) {
        pp_free(&al, a->local);
        pp_free(&al, a->world);
        memset(a, 0, sizeof *a);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory for a snowman's pose");
    }
    r = pp_character_create(s->desc.def, &cd, &a->character, diag);
    if (r != PP_OK) {
        pp_free(&al, a->local);
        pp_free(&al, a->world);
        memset(a, 0, sizeof *a);
        return r;
    }
    a->slot = slot;
    a->joint_count = n;
    a->born = time;
    a->object_count = st->count;
    for (uint32_t i = 0; i < st->count; ++i) {
        pp_world_object *o = &w->objects[st->objects[i]];
        a->objects[i] = st->objects[i];
        a->centres[i] = o->position;
        a->stacked[i] = o->position;
        o->held_by = PP_WORLD_BODY;   /* its body now: no longer a free object */
        o->rests_on = -1;
        o->flying = false;
        o->velocity = pp_v3(0.0f, 0.0f, 0.0f);
    }
    const pp_aabb b = pp_character_bounds(a->character);
    (void)pp_world_set_character_bounds(w, slot, &b);
    *out_born = (int32_t)s->count;
    s->count++;
    return PP_OK;
}

pp_result pp_snowmen_watch(pp_snowmen *s, float dt, double time, pp_vec3 face, int32_t *out_born, pp_diag *diag) {
    assert(s && out_born);
    *out_born = -1;
    pp_world_stack stacks[PP_WORLD_MAX_OBJECTS / 2];
    uint32_t n = 0;
    pp_world_find_stacks(s->world, stacks, PP_WORLD_MAX_OBJECTS / 2, &n);
    const pp_world_stack *ready = NULL;
    for (uint32_t i = 0; i < n && i < PP_WORLD_MAX_OBJECTS / 2 && !ready; ++i)
        if (stacks[i].snowman && stacks[i].count >= s->desc.objects) ready = &stacks[i];
    if (!ready) {
        s->pending_count = 0;
        s->pending_time = 0.0f;
        return PP_OK;
    }
    if (same_pending(s, ready)) {
        s->pending_time += dt;
    } else {
        s->pending_count = ready->count;
        memcpy(s->pending, ready->objects, sizeof(uint32_t) * ready->count);
        s->pending_time = 0.0f;
    }
    if (s->pending_time < s->desc.wake) return PP_OK;
    pp_diag d = {0};
    const pp_result r = spawn(s, ready, time, face, out_born, &d);
    if (r != PP_OK) {
        /* it stays balls; not retried until the stack changes */
        s->last_error = d;
        s->pending_time = -INFINITY;
        if (diag) *diag = d;
        return r == PP_ERR_OUT_OF_MEMORY ? r : PP_OK;
    }
    s->pending_count = 0;
    s->pending_time = 0.0f;
    return PP_OK;
}

pp_result pp_snowmen_follow(pp_snowmen *s, uint32_t k, const pp_character_frame *f) {
    assert(s && f);
    if (k >= s->count) return PP_ERR_INVALID_ARGUMENT;
    pp_snowman_alive *a = &s->alive[k];
    if (f->joint_count != a->joint_count || !f->local) return PP_ERR_INVALID_ARGUMENT;
    const pp_snowman_pose_job job = {&a->binding, f->local, a->local, a->joint_count};
    pp_result r = pp_snowman_pose_run(&job);
    if (r != PP_OK) return r;
    pp_transform rt = pp_transform_identity();
    rt.translation = f->root_position;
    rt.rotation = f->root_rotation;
    rt.scale = pp_v3(a->placement.scale, a->placement.scale, a->placement.scale);
    const pp_mat4 root = pp_mat4_from_transform(&rt);
    const pp_local_to_model_job l2m = {pp_character_def_skeleton(s->desc.def), a->local, a->world, a->joint_count,
                                       &root};
    r = pp_local_to_model_run(&l2m);
    if (r == PP_OK) r = pp_snowman_place_balls(&a->binding, a->world, a->joint_count, a->centres, PP_SNOWMAN_MAX_BALLS);
    if (r != PP_OK) return r;
    if (!a->followed) a->first_time = f->time, a->followed = true;
    /* standing up: from the stack to the body over the rise time (smooth step) */
    const float x = pp_clampf((float)(f->time - a->first_time) / PP_SNOWMEN_RISE_TIME, 0.0f, 1.0f);
    const float w = x * x * (3.0f - 2.0f * x);
    for (uint32_t i = 0; i < a->object_count; ++i) {
        pp_world_object *o = &s->world->objects[a->objects[i]];
        if (w < 1.0f) a->centres[i] = pp_v3_lerp(a->stacked[i], a->centres[i], w);
        o->position = a->centres[i];
        o->rotation = f->root_rotation;
    }
    const pp_aabb b = pp_character_bounds(a->character);
    (void)pp_world_set_character_bounds(s->world, a->slot, &b);
    return PP_OK;
}

int32_t pp_snowmen_focus(const pp_world *w, const pp_phone_sample *phone, pp_vec3 forward, float max_distance) {
    assert(w && phone);
    const pp_vec3 dir = pp_v3_normalize(pp_quat_rotate(pp_quat_normalize(phone->orientation), forward));
    float best = max_distance;
    int32_t slot = -1;
    for (uint32_t i = 0; i < w->character_count && i < PP_WORLD_MAX_CHARACTERS; ++i) {
        if (!w->character_present[i] || pp_aabb_contains(&w->character_bounds[i], phone->position)) continue;
        const float t = pp_ray_aabb(phone->position, dir, &w->character_bounds[i], max_distance);
        if (t >= 0.0f && t < best) best = t, slot = (int32_t)i;
    }
    /* a free object in front of it: the touch is the phone's own grab */
    pp_world_hit hit;
    if (pp_world_ray_cast(w, phone->position, dir, max_distance, &hit) == PP_OK && hit.kind == PP_WORLD_HIT_OBJECT &&
        (slot < 0 || hit.distance < best))
        return PP_WORLD_PHONE;
    return slot;
}
