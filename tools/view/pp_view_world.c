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
#if defined(PP_VIEW_HAVE_SNOWMEN)
    vw->driven = -1;
    vw->routed_time = -1e300;
#endif
}

#if defined(PP_VIEW_HAVE_SNOWMEN)
pp_result pp_view_world_load_snowman(pp_view_world *vw, const char *pack_override, uint32_t first_slot, pp_diag *diag) {
    assert(vw);
    const pp_scene *sc = vw->world.scene;
    if (!sc || !sc->snowman.present) return PP_OK;
    char pack[PP_SCENE_PATH_MAX], sm[PP_SCENE_PATH_MAX];
    if ((!pack_override && pp_scene_resolve_path(sc, sc->snowman.pack, pack, sizeof pack) != PP_OK) ||
        pp_scene_resolve_path(sc, sc->snowman.state_machine, sm, sizeof sm) != PP_OK)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "the scene's snowman paths are too long");
    const char *pp = pack_override ? pack_override : pack;
    pp_character_def_desc dd;
    memset(&dd, 0, sizeof dd);
    dd.pack_name = pp;
    pp_result r = pp_pack_load_file(pp, NULL, &vw->snow_pack, diag);
    if (r == PP_OK) r = pp_sm_def_load_file(sm, NULL, &vw->snow_sm, diag);
    if (r == PP_OK) r = pp_character_def_create(vw->snow_pack, vw->snow_sm, &dd, &vw->snow_def, diag);
    if (r == PP_OK) {
        pp_snowmen_desc d;
        memset(&d, 0, sizeof d);
        d.def = vw->snow_def;
        pp_world_fill_stick_desc(&vw->world, &d.character.stick);
        d.first_slot = first_slot;
        d.objects = sc->snowman.objects;
        d.wake = sc->snowman.wake;
        r = pp_snowmen_init(&vw->snowmen, &d, &vw->world, diag);
    }
    if (r != PP_OK) pp_view_world_free(vw);
    return r;
}
#endif

void pp_view_world_free(pp_view_world *vw) {
    if (!vw) return;
#if defined(PP_VIEW_HAVE_SNOWMEN)
    pp_snowmen_free(&vw->snowmen);
    pp_character_def_destroy(vw->snow_def);
    pp_sm_def_destroy(vw->snow_sm);
    pp_pack_destroy(vw->snow_pack);
    vw->snow_def = NULL;
    vw->snow_sm = NULL;
    vw->snow_pack = NULL;
#endif
}

pp_phone_sample pp_view_world_route(pp_view_world *vw, const pp_phone_sample *s, uint32_t slot) {
    assert(vw && s);
    pp_phone_sample out = *s;
#if defined(PP_VIEW_HAVE_SNOWMEN)
    if (!vw->snow_def) return out;
    if (s->time != vw->routed_time) {   /* once per sample: the focus at the touch down */
        vw->routed_time = s->time;
        if (s->touch && !vw->touch_prev) vw->driven = pp_snowmen_focus(&vw->world, s, pp_v3(0, 0, -1), vw->max_distance);
        if (!s->touch) vw->driven = -1;
    }
    if (vw->driven >= 0 && vw->driven != (int32_t)slot) out.touch = false;
#else
    (void)slot;
#endif
    return out;
}

void pp_view_world_step(pp_view_world *vw, const pp_phone_sample *s, pp_vec3 forward, bool character_holds, float dt) {
    assert(vw && s);
    pp_world *w = &vw->world;
#if defined(PP_VIEW_HAVE_SNOWMEN)
    if (!vw->have_time0) vw->time0 = s->time, vw->have_time0 = true;
    /* the living snowmen: the phone's sample (routed), then their balls on their bodies */
    for (uint32_t k = 0; vw->snow_def && dt > 0.0f && k < vw->snowmen.count; ++k) {
        pp_snowman_alive *a = &vw->snowmen.alive[k];
        if (!a->character) continue;
        const pp_phone_sample sk = pp_view_world_route(vw, s, a->slot);
        pp_diag d = {0};
        if (pp_character_update(a->character, &sk, dt, &vw->snow_frames[k], NULL, &d) != PP_OK ||
            pp_snowmen_follow(&vw->snowmen, k, &vw->snow_frames[k]) != PP_OK) {
            vw->snow_error = d;
            continue;
        }
        vw->snow_updated[k] = true;
        character_holds = character_holds || pp_character_stick(a->character)->held;
    }
#endif
    const bool down = s->touch && !vw->touch_prev;
    if (down && !character_holds && vw->grab.object < 0)
        (void)pp_world_grab_begin(w, s->position, s->orientation, forward, vw->max_distance, &vw->grab);
    if (s->touch && vw->grab.object >= 0) pp_world_grab_move(w, &vw->grab, s->position, s->orientation);
    if (!s->touch && vw->grab.object >= 0) pp_world_grab_end(w, &vw->grab);
    vw->touch_prev = s->touch;
    if (dt > 0.0f) pp_world_step(w, dt);
#if defined(PP_VIEW_HAVE_SNOWMEN)
    if (vw->snow_def && dt > 0.0f) {
        int32_t born = -1;
        pp_diag d = {0};
        if (pp_snowmen_watch(&vw->snowmen, dt, s->time - vw->time0, s->position, &born, &d) != PP_OK) vw->snow_error = d;
        if (born >= 0) vw->snow_updated[born] = false;
    }
#endif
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
#if defined(PP_VIEW_HAVE_SNOWMEN)
    /* the living snowmen's bones: a thin cuboid from each joint's parent to it */
    for (uint32_t k = 0; vw->snow_def && k < vw->snowmen.count; ++k) {
        const pp_snowman_alive *a = &vw->snowmen.alive[k];
        if (!vw->snow_updated[k]) continue;
        const pp_skeleton *sk = pp_character_def_skeleton(vw->snow_def);
        const bool focus = (vw->focus.kind == PP_WORLD_HIT_CHARACTER && vw->focus.index == (int32_t)a->slot) ||
                           vw->driven == (int32_t)a->slot;
        const float thick = 0.012f * a->placement.scale;
        for (uint32_t j = 0; j < a->joint_count; ++j) {
            if (sk->parents[j] < 0) continue;
            const pp_vec3 p0 = pp_mat4_translation(&a->world[sk->parents[j]]), p1 = pp_mat4_translation(&a->world[j]);
            const pp_vec3 d = pp_v3_sub(p1, p0);
            const float len = pp_v3_len(d);
            if (len < 1e-4f) continue;
            if (out && n < cap) {
                pp_view_world_item *it = &out[n];
                memset(it, 0, sizeof *it);
                it->kind = PP_VIEW_ITEM_CUBOID;
                it->object = -1;
                it->object_kind = PP_OBJECT_NONE;
                it->half_extents = pp_v3(thick, 0.5f * len, thick);
                /* +Y of the unit cube along the bone */
                const pp_vec3 y = pp_v3_scale(d, 1.0f / len), up = pp_v3(0, 1, 0);
                const pp_vec3 axis = pp_v3_cross(up, y);
                const float sa = pp_v3_len(axis), ca = pp_v3_dot(up, y);
                pp_transform t = pp_transform_identity();
                t.translation = pp_v3_scale(pp_v3_add(p0, p1), 0.5f);
                t.rotation = sa > 1e-6f ? pp_quat_axis_angle(pp_v3_scale(axis, 1.0f / sa), atan2f(sa, ca))
                             : ca < 0.0f ? pp_quat_axis_angle(pp_v3(1, 0, 0), PP_PI) : pp_quat_identity();
                t.scale = it->half_extents;
                it->model = pp_mat4_from_transform(&t);
                it->focus = focus;
                it->held = true;
            }
            ++n;
        }
    }
#endif
    return n;
}
