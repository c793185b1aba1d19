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
 *   - with a scene that has a snowman key (pp_view_world_load_snowman): stacks of balls
 *     come alive (runtime/character/pp_snowmen.h, the same code as puppet-run --scene):
 *     each living snowman is updated here with the phone's sample (pp_view_world_route:
 *     the touch goes to the character the phone points at first at the touch down, so the
 *     phone grabs and moves the snowman like the puppet), its balls follow its body;
 *   and lists what to draw (pp_view_world_items: the boxes, then every object with its
 *   model matrix, size, focus and held flags, then each living snowman's bones as thin
 *   cuboids, in focus when the phone points at it or drives it).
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
#if defined(PP_VIEW_HAVE_SNOWMEN)
#include "pp_snowmen.h"
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_view_world {
    pp_world world;
    pp_world_grab grab;
    bool touch_prev;
    pp_world_hit focus;        /* this frame's; kind NONE when it points at nothing */
    float max_distance;        /* m the phone's ray reaches (20) */
#if defined(PP_VIEW_HAVE_SNOWMEN)
    /* the scene's snowman (pp_view_world_load_snowman); snow_def NULL: none */
    pp_pack *snow_pack;
    pp_sm_def *snow_sm;
    pp_character_def *snow_def;
    pp_snowmen snowmen;
    pp_character_frame snow_frames[PP_SNOWMEN_MAX];
    bool snow_updated[PP_SNOWMEN_MAX];
    int32_t driven;            /* the world slot the touch drives, -1: every stick decides */
    double routed_time;        /* the sample the focus at the touch down was taken for */
    double time0;              /* the first sample's time (births are reported from it) */
    bool have_time0;
    pp_diag snow_error;        /* a snowman's failed update (it stops being updated) */
#endif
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

/* The sample a character in world slot `slot` gets: the phone's, with the touch only when
 * the touch drives it (or drives nobody). Call it before that character's update, for
 * every sample (it takes the focus at the touch down). Without snowmen: *phone. */
pp_phone_sample pp_view_world_route(pp_view_world *vw, const pp_phone_sample *phone, uint32_t slot);
#if defined(PP_VIEW_HAVE_SNOWMEN)
/* Loads the scene's snowman key (its pack, or pack_override_or_null, and its machine):
 * from then on pp_view_world_step brings complete stacks alive. PP_OK and nothing done
 * when the scene has no snowman key. stick: the puppet's stick desc (floor, boxes). */
pp_result pp_view_world_load_snowman(pp_view_world *vw, const char *pack_override_or_null, uint32_t first_slot,
                                     pp_diag *diag);
#endif
/* Frees what pp_view_world_load_snowman made (the snowmen, their pack). */
void pp_view_world_free(pp_view_world *vw);

#ifdef __cplusplus
}
#endif
#endif /* PP_VIEW_WORLD_H */
