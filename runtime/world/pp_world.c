/* pp_world.c: world instance, object / ray / segment queries, the machine's world context.
 * Boxes and the floor go through the MotionStick's own geometry (pp_stick.h). */
#include "pp_world.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "pp_sm.h"

static bool finite3(pp_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static pp_quat yaw_quat(float yaw) { return pp_quat_axis_angle(pp_v3(0.0f, 1.0f, 0.0f), yaw); }

static float half_height(const pp_world_object *o) { return o->shape == PP_SHAPE_SPHERE ? o->radius : o->half_extents.y; }
static bool is_free(const pp_world_object *o) { return o->kind != PP_OBJECT_NONE && o->held_by < 0 && !o->flying; }

/* The free object object i rests on when its bottom is within gap of that object's top
 * and its centre over it (horizontally within its radius), -1 when none. */
static int32_t support_of(const pp_world *w, uint32_t i, float gap) {
    const pp_world_object *o = &w->objects[i];
    int32_t best = -1;
    for (uint32_t k = 0; k < w->object_count; ++k) {
        const pp_world_object *s = &w->objects[k];
        if (k == i || !is_free(s) || s->rests_on == (int32_t)i) continue;
        const float top = s->position.y + half_height(s);
        if (hypotf(o->position.x - s->position.x, o->position.z - s->position.z) < s->radius &&
            fabsf(o->position.y - half_height(o) - top) <= gap) {
            best = (int32_t)k;
            break;
        }
    }
    return best;
}

/* Where object i comes to rest below its centre: the highest support whose top is under
 * its centre (floor, a box top under it, a free object it is over). *on = that object or -1. */
static float rest_height(const pp_world *w, uint32_t i, int32_t *on) {
    const pp_world_object *o = &w->objects[i];
    const pp_vec3 p = o->position;
    float top = w->floor_y;
    *on = -1;
    for (uint32_t b = 0; b < w->box_count; ++b) {
        const pp_aabb *a = &w->boxes[b];
        if (p.x >= a->min.x && p.x <= a->max.x && p.z >= a->min.z && p.z <= a->max.z && a->max.y <= p.y &&
            a->max.y > top)
            top = a->max.y;
    }
    for (uint32_t k = 0; k < w->object_count; ++k) {
        const pp_world_object *s = &w->objects[k];
        if (k == i || !is_free(s) || s->rests_on == (int32_t)i) continue;
        const float st = s->position.y + half_height(s);
        if (hypotf(p.x - s->position.x, p.z - s->position.z) < s->radius && st <= p.y && st > top) {
            top = st;
            *on = (int32_t)k;
        }
    }
    return top;
}

/* Puts object i on its support: centred on the object under it, else straight down. */
static void settle(pp_world *w, uint32_t i) {
    pp_world_object *o = &w->objects[i];
    int32_t on = -1;
    const float top = rest_height(w, i, &on);
    o->position.y = top + half_height(o);
    if (on >= 0) {
        o->position.x = w->objects[on].position.x;
        o->position.z = w->objects[on].position.z;
    }
    o->rests_on = on;
    o->flying = false;
    o->velocity = pp_v3(0, 0, 0);
}

void pp_world_init(pp_world *w, const pp_scene *scene) {
    assert(w);
    memset(w, 0, sizeof *w);
    w->scene = scene;
    if (!scene) return;
    w->floor_y = scene->floor_y;
    w->boxes = scene->boxes;
    w->box_count = scene->box_count;
    for (uint32_t i = 0; i < scene->object_count; ++i) {
        const pp_scene_object *so = &scene->objects[i];
        pp_world_object *o = &w->objects[i];
        o->kind = so->kind;
        o->shape = so->shape;
        o->position = so->position;
        o->rotation = yaw_quat(so->yaw);
        o->radius = so->radius;
        o->max_radius = so->max_radius;
        o->growth = so->growth;
        o->half_extents = so->half_extents;
        o->grab = so->grab;
        o->held_by = -1;
        o->attach_joint = -1;
        o->attach_rotation = pp_quat_identity();
        o->rests_on = -1;
    }
    w->object_count = scene->object_count;
    w->character_count = scene->character_count;
    /* objects the scene places on top of others rest on them */
    for (uint32_t i = 0; i < w->object_count; ++i) w->objects[i].rests_on = support_of(w, i, 0.01f);
}

pp_result pp_world_add_object(pp_world *w, const pp_world_object *o, uint32_t *out_index) {
    assert(w && o);
    if (w->object_count >= PP_WORLD_MAX_OBJECTS) return PP_ERR_LIMIT;
    if ((o->kind != PP_OBJECT_SNOWBALL && o->kind != PP_OBJECT_PROP) || !finite3(o->position) || !finite3(o->grab) ||
        !(o->radius > 0.0f) || !isfinite(o->radius) || !(o->max_radius >= o->radius) || !isfinite(o->max_radius) ||
        !finite3(o->half_extents) || !(o->half_extents.x > 0.0f && o->half_extents.y > 0.0f && o->half_extents.z > 0.0f) ||
        !(pp_quat_dot(o->rotation, o->rotation) > 0.25f) || !(o->growth >= 0.0f) || !isfinite(o->growth) ||
        !(o->rolled >= 0.0f) || !isfinite(o->rolled))
        return PP_ERR_INVALID_ARGUMENT;
    w->objects[w->object_count] = *o;
    w->objects[w->object_count].rotation = pp_quat_normalize(o->rotation);
    w->objects[w->object_count].attach_joint = -1;
    w->objects[w->object_count].attach_rotation = pp_quat_identity();
    w->objects[w->object_count].flying = false;
    w->objects[w->object_count].velocity = pp_v3(0, 0, 0);
    w->objects[w->object_count].rests_on = -1;
    w->objects[w->object_count].rests_on = support_of(w, w->object_count, 0.01f);
    if (out_index) *out_index = w->object_count;
    ++w->object_count;
    return PP_OK;
}

pp_result pp_world_set_character_bounds(pp_world *w, uint32_t slot, const pp_aabb *b) {
    assert(w);
    if (slot >= PP_WORLD_MAX_CHARACTERS) return PP_ERR_INVALID_ARGUMENT;
    if (b && !(finite3(b->min) && finite3(b->max) && b->min.x <= b->max.x && b->min.y <= b->max.y &&
               b->min.z <= b->max.z))
        return PP_ERR_INVALID_ARGUMENT;
    w->character_present[slot] = b != NULL;
    if (b) w->character_bounds[slot] = *b;
    if (slot >= w->character_count) w->character_count = slot + 1;
    return PP_OK;
}

pp_result pp_world_hold(pp_world *w, uint32_t object, int32_t slot) {
    assert(w);
    if (object >= w->object_count || slot < -1 || slot >= PP_WORLD_MAX_CHARACTERS) return PP_ERR_INVALID_ARGUMENT;
    pp_world_object *o = &w->objects[object];
    if (slot >= 0 && o->held_by >= 0 && o->held_by != slot) return PP_ERR_INVALID_ARGUMENT;
    o->held_by = slot;
    o->attach_joint = -1;
    return PP_OK;
}

pp_result pp_world_attach(pp_world *w, uint32_t object, int32_t slot, int32_t joint, pp_vec3 jp, pp_quat jr) {
    assert(w);
    if (slot < 0 || joint < 0 || !finite3(jp) || !(pp_quat_dot(jr, jr) > 0.25f)) return PP_ERR_INVALID_ARGUMENT;
    pp_result r = pp_world_hold(w, object, slot);
    if (r != PP_OK) return r;
    pp_world_object *o = &w->objects[object];
    const pp_quat inv = pp_quat_conjugate(pp_quat_normalize(jr));
    o->attach_joint = joint;
    o->attach_offset = pp_quat_rotate(inv, pp_v3_sub(o->position, jp));
    o->attach_rotation = pp_quat_normalize(pp_quat_mul(inv, o->rotation));
    return PP_OK;
}

void pp_world_follow(pp_world *w, uint32_t object, pp_vec3 jp, pp_quat jr) {
    assert(w && object < w->object_count);
    pp_world_object *o = &w->objects[object];
    if (o->attach_joint < 0) return;
    jr = pp_quat_normalize(jr);
    o->position = pp_v3_add(jp, pp_quat_rotate(jr, o->attach_offset));
    o->rotation = pp_quat_normalize(pp_quat_mul(jr, o->attach_rotation));
}

void pp_world_put_down(pp_world *w, uint32_t object) {
    assert(w && object < w->object_count);
    pp_world_object *o = &w->objects[object];
    o->held_by = -1;
    o->attach_joint = -1;
    /* upright: keep the heading of its forward axis only */
    const pp_vec3 f = pp_quat_rotate(o->rotation, pp_v3(0.0f, 0.0f, 1.0f));
    const float yaw = (fabsf(f.x) + fabsf(f.z) > 1e-6f) ? atan2f(f.x, f.z) : 0.0f;
    o->rotation = yaw_quat(yaw);
    o->flying = false;
    settle(w, object);
}

pp_result pp_world_throw(pp_world *w, uint32_t object, pp_vec3 velocity) {
    assert(w);
    if (object >= w->object_count || w->objects[object].kind == PP_OBJECT_NONE || !finite3(velocity))
        return PP_ERR_INVALID_ARGUMENT;
    pp_world_object *o = &w->objects[object];
    o->held_by = -1;
    o->attach_joint = -1;
    o->rests_on = -1;
    o->flying = true;
    o->velocity = velocity;
    return PP_OK;
}

#define GRAVITY 9.81f
#define WALL_RESTITUTION 0.3f   /* the share of the speed into a box side that comes back */

/* Keeps object o out of the static boxes' sides and undersides: when it overlaps a box
 * (its bounding box against the box) and its bottom was not above the box's top at
 * `before` (landing on a top is rest_height's), it is pushed out along the axis of least
 * penetration (x, z, or down when it came from below) and its velocity along that axis
 * turns back with WALL_RESTITUTION. Returns whether it touched a box. */
static bool push_out_of_boxes(const pp_world *w, pp_world_object *o, pp_vec3 before) {
    const float hy = half_height(o);
    const float hx = o->shape == PP_SHAPE_SPHERE ? o->radius : fmaxf(o->half_extents.x, o->half_extents.z);
    bool hit = false;
    for (uint32_t b = 0; b < w->box_count; ++b) {
        const pp_aabb *a = &w->boxes[b];
        const pp_vec3 p = o->position;
        if (p.x + hx <= a->min.x || p.x - hx >= a->max.x || p.z + hx <= a->min.z || p.z - hx >= a->max.z ||
            p.y + hy <= a->min.y || p.y - hy >= a->max.y)
            continue;
        if (before.y - hy >= a->max.y - 1e-4f) continue;   /* coming down onto its top */
        const float px0 = p.x + hx - a->min.x, px1 = a->max.x - (p.x - hx);
        const float pz0 = p.z + hx - a->min.z, pz1 = a->max.z - (p.z - hx);
        const float pdown = before.y + hy <= a->min.y + 1e-4f ? p.y + hy - a->min.y : INFINITY;
        float m = fminf(fminf(px0, px1), fminf(fminf(pz0, pz1), pdown));
        if (m == px0) { o->position.x -= px0; if (o->velocity.x > 0.0f) o->velocity.x *= -WALL_RESTITUTION; }
        else if (m == px1) { o->position.x += px1; if (o->velocity.x < 0.0f) o->velocity.x *= -WALL_RESTITUTION; }
        else if (m == pz0) { o->position.z -= pz0; if (o->velocity.z > 0.0f) o->velocity.z *= -WALL_RESTITUTION; }
        else if (m == pz1) { o->position.z += pz1; if (o->velocity.z < 0.0f) o->velocity.z *= -WALL_RESTITUTION; }
        else { o->position.y -= pdown; if (o->velocity.y > 0.0f) o->velocity.y *= -WALL_RESTITUTION; }
        hit = true;
    }
    return hit;
}

void pp_world_step(pp_world *w, float dt) {
    assert(w);
    if (!(dt > 0.0f) || !isfinite(dt)) return;
    for (uint32_t i = 0; i < w->object_count; ++i) {
        pp_world_object *o = &w->objects[i];
        if (o->kind == PP_OBJECT_NONE || o->held_by >= 0) continue;
        if (!o->flying && o->rests_on >= 0) {
            /* its support still there, under it? else it falls */
            const pp_world_object *s = &w->objects[o->rests_on];
            const float top = s->position.y + half_height(s);
            if (!is_free(s) || hypotf(o->position.x - s->position.x, o->position.z - s->position.z) >= s->radius ||
                fabsf(o->position.y - half_height(o) - top) > 0.01f) {
                o->rests_on = -1;
                o->flying = true;
                o->velocity = pp_v3(0, 0, 0);
            }
        }
        if (!o->flying) continue;
        const pp_vec3 before = o->position;
        o->velocity.y -= GRAVITY * dt;
        o->position = pp_v3_add(o->position, pp_v3_scale(o->velocity, dt));
        push_out_of_boxes(w, o, before);    /* a throw into a box's side bounces off it */
        /* landed when its bottom passes its support's top (searched from where it was) */
        pp_vec3 now = o->position;
        o->position = pp_v3(now.x, fmaxf(before.y, now.y), now.z);
        int32_t on = -1;
        const float top = rest_height(w, i, &on);
        o->position = now;
        if (now.y - half_height(o) <= top) settle(w, i);
    }
}

void pp_world_find_stacks(const pp_world *w, pp_world_stack *out, uint32_t cap, uint32_t *out_count) {
    assert(w && out_count);
    uint32_t n = 0;
    for (uint32_t b = 0; b < w->object_count; ++b) {
        const pp_world_object *o = &w->objects[b];
        if (!is_free(o) || o->rests_on >= 0) continue;
        pp_world_stack st;
        memset(&st, 0, sizeof st);
        uint32_t cur = b;
        for (;;) {
            const pp_world_object *c = &w->objects[cur];
            st.objects[st.count] = cur;
            st.radii[st.count] = c->radius;
            st.centres[st.count] = c->position;
            ++st.count;
            if (st.count == PP_WORLD_MAX_STACK) break;
            int32_t next = -1;
            for (uint32_t k = 0; k < w->object_count; ++k)
                if (is_free(&w->objects[k]) && w->objects[k].rests_on == (int32_t)cur) { next = (int32_t)k; break; }
            if (next < 0) break;
            cur = (uint32_t)next;
        }
        if (st.count < 2) continue;
        while (st.ball_count < st.count && w->objects[st.objects[st.ball_count]].kind == PP_OBJECT_SNOWBALL)
            ++st.ball_count;
        const uint32_t above = st.count - st.ball_count;
        st.has_head = above == 1 || st.ball_count == 4;
        if (st.ball_count == 4) st.ball_count = 3;   /* the fourth, smallest ball is the head */
        st.snowman = st.ball_count >= 2 && st.ball_count <= 3 && above <= 1;
        const pp_world_object *top = &w->objects[st.objects[st.count - 1]];
        st.base = pp_v3(o->position.x, o->position.y - half_height(o), o->position.z);
        st.height = top->position.y + half_height(top) - st.base.y;
        if (n < cap && out) out[n] = st;
        ++n;
    }
    *out_count = n;
}

pp_result pp_world_roll(pp_world *w, uint32_t object, pp_vec3 disp) {
    assert(w);
    if (object >= w->object_count || !finite3(disp)) return PP_ERR_INVALID_ARGUMENT;
    pp_world_object *o = &w->objects[object];
    if (o->kind != PP_OBJECT_SNOWBALL || o->held_by >= 0 || !(o->growth >= 0.0f) || !isfinite(o->growth))
        return PP_ERR_INVALID_ARGUMENT;
    const float d = hypotf(disp.x, disp.z);
    if (!(d > 0.0f)) return PP_OK;
    const float r0 = o->radius, rmax = fmaxf(o->max_radius, r0);
    float r1 = r0, angle;
    if (o->growth > 0.0f && r0 < rmax) {
        const float s_cap = (rmax * rmax - r0 * r0) / o->growth;   /* distance until the cap */
        if (d < s_cap) {
            r1 = sqrtf(r0 * r0 + o->growth * d);
            angle = 2.0f * (r1 - r0) / o->growth;
        } else {
            r1 = rmax;
            angle = 2.0f * (rmax - r0) / o->growth + (d - s_cap) / rmax;
        }
    } else {
        angle = d / r0;
    }
    const pp_vec3 dir = pp_v3(disp.x / d, 0.0f, disp.z / d);
    const pp_vec3 axis = pp_v3_cross(pp_v3(0.0f, 1.0f, 0.0f), dir);
    o->rotation = pp_quat_normalize(pp_quat_mul(pp_quat_axis_angle(axis, angle), o->rotation));
    o->radius = r1;
    o->half_extents = pp_v3(r1, r1, r1);
    const pp_vec3 before = o->position;
    o->position = pp_v3(o->position.x + disp.x, w->floor_y + r1, o->position.z + disp.z);
    /* a ball rolled into a box stops at its side */
    const pp_vec3 v0 = o->velocity;
    push_out_of_boxes(w, o, pp_v3(before.x, w->floor_y + r1, before.z));
    o->velocity = v0;
    o->rolled += d;
    return PP_OK;
}

pp_result pp_world_push_out(pp_world *w, pp_vec3 centre, float radius, int32_t slot) {
    assert(w);
    if (!finite3(centre) || !(radius > 0.0f) || !isfinite(radius)) return PP_ERR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < w->object_count; ++i) {
        pp_world_object *o = &w->objects[i];
        if (!is_free(o) || o->rests_on >= 0 || o->held_by == slot) continue;
        if (o->position.y - half_height(o) > w->floor_y + 0.01f) continue;    /* on a box top */
        bool loaded = false;                                                   /* a stack's base */
        for (uint32_t k = 0; k < w->object_count && !loaded; ++k)
            loaded = k != i && is_free(&w->objects[k]) && w->objects[k].rests_on == (int32_t)i;
        if (loaded) continue;
        const float r = o->shape == PP_SHAPE_SPHERE ? o->radius : fmaxf(o->half_extents.x, o->half_extents.z);
        const float dx = o->position.x - centre.x, dz = o->position.z - centre.z, d = hypotf(dx, dz);
        const float depth = radius + r - d;
        if (!(depth > 0.0f)) continue;
        /* straight away from the centre (a centre on the object: along +z) */
        const pp_vec3 dir = d > 1e-6f ? pp_v3(dx / d, 0.0f, dz / d) : pp_v3(0.0f, 0.0f, 1.0f);
        const pp_vec3 disp = pp_v3_scale(dir, depth);
        if (o->kind == PP_OBJECT_SNOWBALL && o->growth >= 0.0f) {
            pp_result rr = pp_world_roll(w, i, disp);
            if (rr != PP_OK) return rr;
        } else {
            const pp_vec3 before = o->position;
            o->position = pp_v3_add(o->position, disp);
            push_out_of_boxes(w, o, before);
        }
    }
    return PP_OK;
}

void pp_world_fill_stick_desc(const pp_world *w, pp_stick_desc *d) {
    assert(w && d);
    d->floor_y = w->floor_y;
    d->boxes = w->boxes;
    d->box_count = w->box_count;
}

pp_vec3 pp_world_object_grab_point(const pp_world_object *o) {
    return pp_v3_add(o->position, pp_quat_rotate(o->rotation, o->grab));
}

/* Horizontal distance from p to the object's footprint (0 inside it). */
static float footprint_distance(const pp_world_object *o, pp_vec3 p) {
    const float dx = p.x - o->position.x, dz = p.z - o->position.z;
    if (o->shape == PP_SHAPE_SPHERE) return fmaxf(0.0f, hypotf(dx, dz) - o->radius);
    /* into the box's frame (yaw only affects x, z; a full rotation is projected) */
    const pp_vec3 l = pp_quat_rotate(pp_quat_conjugate(o->rotation), pp_v3(dx, 0.0f, dz));
    const float ex = fmaxf(0.0f, fabsf(l.x) - o->half_extents.x), ez = fmaxf(0.0f, fabsf(l.z) - o->half_extents.z);
    return hypotf(ex, ez);
}

static void nearest_none(pp_world_nearest *out) {
    memset(out, 0, sizeof *out);
    out->object = -1;
    out->kind = PP_OBJECT_NONE;
    out->distance = PP_WORLD_FAR;
}

pp_result pp_world_nearest_object(const pp_world *w, pp_vec3 point, pp_world_nearest *out) {
    assert(w && out);
    nearest_none(out);
    if (!finite3(point)) return PP_ERR_INVALID_ARGUMENT;
    float best = PP_WORLD_FAR;
    int32_t bi = -1;
    for (uint32_t i = 0; i < w->object_count; ++i) {
        const pp_world_object *o = &w->objects[i];
        if (o->kind == PP_OBJECT_NONE || o->held_by >= 0) continue;
        const float d = footprint_distance(o, point);
        if (d < best) best = d, bi = (int32_t)i;
    }
    if (bi < 0) return PP_OK;
    const pp_world_object *o = &w->objects[bi];
    out->object = bi;
    out->kind = o->kind;
    out->distance = best;
    const float dx = o->position.x - point.x, dz = o->position.z - point.z, h = hypotf(dx, dz);
    out->direction = h > 1e-6f ? pp_v3(dx / h, 0.0f, dz / h) : pp_v3(0.0f, 0.0f, 0.0f);
    out->size = o->radius;
    out->grab_point = pp_world_object_grab_point(o);
    out->height = out->grab_point.y - w->floor_y;
    return PP_OK;
}

/* Ray vs sphere: entry t in [0, max_t] or -1; origin inside: -1 (ignored, like boxes). */
static float ray_sphere(pp_vec3 o, pp_vec3 d, pp_vec3 c, float r, float max_t) {
    const pp_vec3 oc = pp_v3_sub(o, c);
    const float b = pp_v3_dot(oc, d), cc = pp_v3_dot(oc, oc) - r * r;
    if (cc <= 0.0f) return -1.0f;
    const float disc = b * b - cc;
    if (disc < 0.0f) return -1.0f;
    const float t = -b - sqrtf(disc);
    return t >= 0.0f && t <= max_t ? t : -1.0f;
}

static float ray_object(const pp_world_object *ob, pp_vec3 o, pp_vec3 d, float max_t) {
    if (ob->shape == PP_SHAPE_SPHERE) return ray_sphere(o, d, ob->position, ob->radius, max_t);
    const pp_quat inv = pp_quat_conjugate(ob->rotation);
    const pp_vec3 lo = pp_quat_rotate(inv, pp_v3_sub(o, ob->position)), ld = pp_quat_rotate(inv, d);
    const pp_aabb box = {pp_v3_scale(ob->half_extents, -1.0f), ob->half_extents};
    if (pp_aabb_contains(&box, lo)) return -1.0f;
    return pp_ray_aabb(lo, ld, &box, max_t);
}

pp_result pp_world_ray_cast(const pp_world *w, pp_vec3 origin, pp_vec3 dir, float max_distance, pp_world_hit *out) {
    assert(w && out);
    memset(out, 0, sizeof *out);
    out->kind = PP_WORLD_HIT_NONE;
    out->index = -1;
    out->distance = max_distance;
    const float dl = pp_v3_len(dir);
    if (!finite3(origin) || !finite3(dir) || !(dl > 1e-9f) || !(max_distance >= 0.0f) || !isfinite(max_distance))
        return PP_ERR_INVALID_ARGUMENT;
    const pp_vec3 d = pp_v3_scale(dir, 1.0f / dl);
    int32_t box = -1;
    float best = pp_stick_cast(origin, d, max_distance, w->floor_y, w->boxes, w->box_count, &box);
    if (best < max_distance) {
        out->kind = box >= 0 ? PP_WORLD_HIT_BOX : PP_WORLD_HIT_FLOOR;
        out->index = box;
    }
    for (uint32_t i = 0; i < w->object_count; ++i) {
        if (w->objects[i].kind == PP_OBJECT_NONE) continue;
        const float t = ray_object(&w->objects[i], origin, d, best);
        if (t >= 0.0f && t < best) best = t, out->kind = PP_WORLD_HIT_OBJECT, out->index = (int32_t)i;
    }
    for (uint32_t i = 0; i < w->character_count; ++i) {
        if (!w->character_present[i] || pp_aabb_contains(&w->character_bounds[i], origin)) continue;
        const float t = pp_ray_aabb(origin, d, &w->character_bounds[i], best);
        if (t >= 0.0f && t < best) best = t, out->kind = PP_WORLD_HIT_CHARACTER, out->index = (int32_t)i;
    }
    out->distance = best;
    out->point = pp_v3_add(origin, pp_v3_scale(d, best));
    return PP_OK;
}

pp_result pp_world_shorten_segment(const pp_world *w, pp_vec3 from, pp_vec3 to, float clearance, float min_length,
                                   pp_world_segment *out) {
    assert(w && out);
    memset(out, 0, sizeof *out);
    out->end = to;
    out->box = -1;
    if (!finite3(from) || !finite3(to) || !(clearance >= 0.0f) || !isfinite(clearance) || !(min_length > 0.0f) ||
        !isfinite(min_length))
        return PP_ERR_INVALID_ARGUMENT;
    int32_t box = -1;
    pp_vec3 end;
    if (pp_stick_shorten(from, to, w->floor_y, w->boxes, w->box_count, clearance, min_length, &end, &box)) {
        out->shortened = true;
        out->contact = box >= 0 ? PP_WORLD_HIT_BOX : PP_WORLD_HIT_FLOOR;
        out->box = box;
    }
    if (end.y < w->floor_y) {
        end.y = w->floor_y;
        if (!out->shortened) out->contact = PP_WORLD_HIT_FLOOR;
        out->shortened = true;
    }
    out->end = end;
    return PP_OK;
}

static bool near_box(const pp_aabb *a, const pp_aabb *b, float gap) {
    return a->min.x <= b->max.x + gap && a->max.x >= b->min.x - gap && a->min.y <= b->max.y + gap &&
           a->max.y >= b->min.y - gap && a->min.z <= b->max.z + gap && a->max.z >= b->min.z - gap;
}

void pp_world_character_context(const pp_world *w, int32_t slot, pp_vec3 root, float yaw, const pp_aabb *bounds,
                                pp_world_context *out) {
    assert(out);
    memset(out, 0, sizeof *out);
    out->object_distance = PP_WORLD_FAR;
    out->object_kind = PP_OBJECT_NONE;
    if (!w) return;
    pp_world_nearest n;
    if (pp_world_nearest_object(w, root, &n) == PP_OK && n.object >= 0) {
        out->object_distance = n.distance;
        out->object_kind = n.kind;
        out->object_size = n.size;
        out->object_height = n.height;
        if (n.direction.x != 0.0f || n.direction.z != 0.0f) {
            float a = atan2f(n.direction.x, n.direction.z) - (isfinite(yaw) ? yaw : 0.0f);
            a = fmodf(a, 2.0f * PP_PI);
            if (a > PP_PI) a -= 2.0f * PP_PI;
            if (a <= -PP_PI) a += 2.0f * PP_PI;
            out->object_bearing = a * (180.0f / PP_PI);
        }
    }
    if (slot >= 0)
        for (uint32_t i = 0; i < w->object_count; ++i)
            if (w->objects[i].kind != PP_OBJECT_NONE && w->objects[i].held_by == slot) out->holding = true;
    if (bounds)
        for (uint32_t i = 0; i < w->box_count && !out->box_contact; ++i)
            out->box_contact = near_box(bounds, &w->boxes[i], PP_WORLD_CONTACT_GAP);
}

void pp_world_context_write(const pp_world_context *c, float *v) {
    assert(c && v);
    v[PP_SM_VAR_OBJECT_DISTANCE] = c->object_distance;
    v[PP_SM_VAR_OBJECT_BEARING] = c->object_bearing;
    v[PP_SM_VAR_OBJECT_HEIGHT] = c->object_height;
    v[PP_SM_VAR_OBJECT_SIZE] = c->object_size;
    v[PP_SM_VAR_OBJECT_KIND] = (float)c->object_kind;
    v[PP_SM_VAR_HOLDING] = c->holding ? 1.0f : 0.0f;
    v[PP_SM_VAR_BOX_CONTACT] = c->box_contact ? 1.0f : 0.0f;
}

pp_result pp_world_grab_begin(pp_world *w, pp_vec3 p, pp_quat q, pp_vec3 forward, float max_distance, pp_world_grab *out) {
    assert(w && out);
    memset(out, 0, sizeof *out);
    out->object = -1;
    if (!finite3(p) || !finite3(forward) || !(pp_quat_dot(q, q) > 0.25f) || !(max_distance > 0.0f))
        return PP_ERR_INVALID_ARGUMENT;
    q = pp_quat_normalize(q);
    pp_world_hit hit;
    pp_result r = pp_world_ray_cast(w, p, pp_quat_rotate(q, forward), max_distance, &hit);
    if (r != PP_OK) return r;
    if (hit.kind != PP_WORLD_HIT_OBJECT || hit.index < 0 || !is_free(&w->objects[hit.index])) return PP_ERR_NOT_FOUND;
    pp_world_object *o = &w->objects[hit.index];
    const pp_quat inv = pp_quat_conjugate(q);
    out->object = hit.index;
    out->offset = pp_quat_rotate(inv, pp_v3_sub(o->position, p));
    out->rotation = pp_quat_normalize(pp_quat_mul(inv, o->rotation));
    o->held_by = PP_WORLD_PHONE;
    o->attach_joint = -1;
    o->rests_on = -1;
    return PP_OK;
}

void pp_world_grab_move(pp_world *w, pp_world_grab *g, pp_vec3 p, pp_quat q) {
    assert(w && g);
    if (g->object < 0 || (uint32_t)g->object >= w->object_count || !finite3(p) || !(pp_quat_dot(q, q) > 0.25f)) return;
    pp_world_object *o = &w->objects[g->object];
    q = pp_quat_normalize(q);
    const pp_vec3 want = pp_v3_add(p, pp_quat_rotate(q, g->offset));
    pp_world_segment seg;
    const float h = half_height(o);
    if (pp_world_shorten_segment(w, p, want, h, 0.05f, &seg) != PP_OK) return;
    o->position = seg.end;
    if (o->position.y < w->floor_y + h) o->position.y = w->floor_y + h;
    o->rotation = pp_quat_normalize(pp_quat_mul(q, g->rotation));
    g->shortened = seg.shortened;
}

void pp_world_grab_end(pp_world *w, pp_world_grab *g) {
    assert(w && g);
    if (g->object >= 0 && (uint32_t)g->object < w->object_count && w->objects[g->object].held_by == PP_WORLD_PHONE)
        pp_world_put_down(w, (uint32_t)g->object);
    g->object = -1;
}
