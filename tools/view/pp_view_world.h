/* pp_view_world.h: the viewer's world without GL (issue 14; paper 3.1, Fig. 6).
 *
 * Purpose
 *   puppet-view --scene keeps the scene's pp_world here and, every frame, after the
 *   character's update:
 *   - focus: what the phone points at (the MotionStick's ray, pp_world_ray_cast: the first
 *     object or character it meets; the object the phone holds while it holds one), which
 *     the renderer outlines;
 *   - the phone's own grab (pp_world_grab_*): a touch down that the character's stick did
 *     not take grabs the object in focus; it keeps its distance and rotation to the phone,
 *     the stick shortening on the floor and the boxes (never through them); the touch up
 *     puts it down (on the floor, a box, or the ball under it: stacking);
 *   - pp_world_step (thrown objects fly, unsupported ones fall);
 *   and lists what to draw (pp_view_world_items: the boxes, then every object with its
 *   model matrix, size, focus and held flags).
 * Tested windowless by tests/tools/view/test_view_world.c.
 *
 * Ownership: a caller-owned struct; it borrows the scene, which must outlive it. No
 * allocation. The character reads vw->world (pp_character_desc.world = &vw->world).
 */
#ifndef PP_VIEW_WORLD_H
#define PP_VIEW_WORLD_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_stick.h"
#include "pp_world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_view_world {
    pp_world world;
    pp_world_grab grab;
    bool touch_prev;
    pp_world_hit focus;        /* this frame's; kind NONE when it points at nothing */
    float max_distance;        /* m the phone's ray reaches (20) */
} pp_view_world;

typedef enum pp_view_item_kind { PP_VIEW_ITEM_BOX = 0, PP_VIEW_ITEM_SPHERE, PP_VIEW_ITEM_CUBOID } pp_view_item_kind;

typedef struct pp_view_world_item {
    pp_view_item_kind kind;
    pp_mat4 model;             /* unit shape -> world: a unit sphere / cube of half size 1 */
    pp_vec3 half_extents;      /* m (a sphere: its radius on each axis) */
    int32_t object;            /* object index, -1 for a box */
    bool focus, held;          /* outline it; the phone or a character holds it */
    pp_object_kind object_kind;
} pp_view_world_item;

void pp_view_world_init(pp_view_world *vw, const pp_scene *scene_or_null);
/* One frame (phone: the sample the character got; forward: the phone-frame pointing
 * direction, e.g. (0, 0, -1); character_holds: its stick holds it now). */
void pp_view_world_step(pp_view_world *vw, const pp_phone_sample *phone, pp_vec3 forward, bool character_holds,
                        float dt);
/* Writes at most cap items (boxes first); returns how many there are. */
uint32_t pp_view_world_items(const pp_view_world *vw, pp_view_world_item *out, uint32_t cap);

#ifdef __cplusplus
}
#endif
#endif /* PP_VIEW_WORLD_H */
