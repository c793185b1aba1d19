/* pp_view_world.c: focus, the phone's grab and the draw list of the scene (see
 * pp_view_world.h). */
#include "pp_view_world.h"

#include <assert.h>
#include <math.h>
#include <string.h>

void pp_view_world_init(pp_view_world *vw, const pp_scene *scene) {
    assert(vw);
    memset(vw, 0, sizeof *vw);
    pp_world_init(&vw->world, scene);
    vw->grab.object = -1;
    vw->grab.rotation = pp_quat_identity();
    vw->focus.kind = PP_WORLD_HIT_NONE;
    vw->focus.index = -1;
    vw->max_distance = 20.0f;
}

void pp_view_world_step(pp_view_world *vw, const pp_phone_sample *s, pp_vec3 forward, bool character_holds, float dt) {
    assert(vw && s);
    pp_world *w = &vw->world;
    const bool down = s->touch && !vw->touch_prev;
    if (down && !character_holds && vw->grab.object < 0)
        (void)pp_world_grab_begin(w, s->position, s->orientation, forward, vw->max_distance, &vw->grab);
    if (s->touch && vw->grab.object >= 0) pp_world_grab_move(w, &vw->grab, s->position, s->orientation);
    if (!s->touch && vw->grab.object >= 0) pp_world_grab_end(w, &vw->grab);
    vw->touch_prev = s->touch;
    if (dt > 0.0f) pp_world_step(w, dt);
    /* focus: the held object, else the first thing on the ray that is an object or a character */
    memset(&vw->focus, 0, sizeof vw->focus);
    vw->focus.index = -1;
    if (vw->grab.object >= 0) {
        vw->focus.kind = PP_WORLD_HIT_OBJECT;
        vw->focus.index = vw->grab.object;
        vw->focus.point = w->objects[vw->grab.object].position;
        return;
    }
    const pp_quat q = pp_quat_normalize(s->orientation);
    pp_world_hit hit;
    if (pp_world_ray_cast(w, s->position, pp_quat_rotate(q, forward), vw->max_distance, &hit) == PP_OK &&
        (hit.kind == PP_WORLD_HIT_OBJECT || hit.kind == PP_WORLD_HIT_CHARACTER))
        vw->focus = hit;
}

uint32_t pp_view_world_items(const pp_view_world *vw, pp_view_world_item *out, uint32_t cap) {
    assert(vw);
    const pp_world *w = &vw->world;
    uint32_t n = 0;
    for (uint32_t b = 0; b < w->box_count; ++b, ++n) {
        if (!out || n >= cap) continue;
        const pp_aabb *a = &w->boxes[b];
        pp_view_world_item *it = &out[n];
        memset(it, 0, sizeof *it);
        it->kind = PP_VIEW_ITEM_BOX;
        it->object = -1;
        it->half_extents = pp_v3_scale(pp_v3_sub(a->max, a->min), 0.5f);
        pp_transform t = pp_transform_identity();
        t.translation = pp_v3_scale(pp_v3_add(a->min, a->max), 0.5f);
        t.scale = it->half_extents;
        it->model = pp_mat4_from_transform(&t);
    }
    for (uint32_t i = 0; i < w->object_count; ++i) {
        const pp_world_object *o = &w->objects[i];
        if (o->kind == PP_OBJECT_NONE) continue;
        if (out && n < cap) {
            pp_view_world_item *it = &out[n];
            memset(it, 0, sizeof *it);
            it->kind = o->shape == PP_SHAPE_SPHERE ? PP_VIEW_ITEM_SPHERE : PP_VIEW_ITEM_CUBOID;
            it->object = (int32_t)i;
            it->object_kind = o->kind;
            it->half_extents = o->shape == PP_SHAPE_SPHERE ? pp_v3(o->radius, o->radius, o->radius) : o->half_extents;
            pp_transform t = pp_transform_identity();
            t.translation = o->position;
            t.rotation = o->rotation;
            t.scale = it->half_extents;
            it->model = pp_mat4_from_transform(&t);
            it->focus = vw->focus.kind == PP_WORLD_HIT_OBJECT && vw->focus.index == (int32_t)i;
            it->held = o->held_by >= 0;
        }
        ++n;
    }
    return n;
}
