/* pp_view_scene.h: what puppet-view shows, without GL: the pack, its meshes, and the
 * animation that drives them (a runtime character, or a clip / blend played directly).
 *
 * Content
 *   The pack (pp_pack_load_file) gives the skeleton and clips. Meshes come from the pack's
 *   MESH section, Draco-decoded (runtime/draco/pp_draco.h, when built with
 *   PP_VIEW_HAVE_DRACO), LOD 0 only; a pack without meshes (e.g. pp-fixture-pack) is drawn
 *   as generated bone boxes, one box per bone, rigidly skinned to the parent joint in the
 *   rest pose, so any pack can be looked at.
 *   Base-colour textures come from the pack's TEXR section (layout in bake/pp_bake.h:
 *   u32 version 1, u32 count, per texture u32 width, height, channels, png_size, PNG bytes
 *   padded to 4), PNG-decoded with stb_image to RGBA8. The section is untrusted: every
 *   size is bounds-checked; a texture that does not decode, or decodes to other dimensions
 *   than its header says, is dropped with a warning (pp_view_scene_warnings) and the
 *   meshes that use it keep their flat material colour. A malformed section header drops
 *   all textures the same way; it never fails the load.
 *   Bounds: the box of the meshes skinned to the rest pose (pp_view_scene_bounds), from
 *   which the cameras are framed (pp_view_framing).
 *
 * Drivers
 *   - character (desc.sm_path set and the build has runtime/character, PP_VIEW_HAVE_CHARACTER):
 *     each update feeds the phone sample to pp_character_update; the HUD values (state,
 *     p, u, u', speed factor) come from its frame. The state machine file is watched
 *     (pp_view_scene_poll_reload): when it changes and loads, the character moves onto
 *     the new machine (pp_character_rebind: it keeps its state, time and pose where the
 *     new machine has a state of that name, else enters its default); when it does not
 *     load, the previous machine keeps running and the error is kept for the HUD. The
 *     loader's warnings (unreachable state, a transition that never fires) of the machine
 *     in use: pp_view_scene_sm_warnings.
 *   - clip: desc.clip names a clip (default: the first clip) played in a loop at its own
 *     duration, the root placed at desc.position / desc.yaw (plus the clip's root motion).
 *   - blend: desc.blend names a blend space and desc.blend_p its parameters: the clips
 *     blended with pp_sync_blend (phase-synchronised) at those weights.
 *
 * Ownership: the scene owns the pack, the sm def, the character and the meshes; every
 *   pointer it hands out is valid until pp_view_scene_destroy (frame pointers until the
 *   next update). Single-threaded.
 */
#ifndef PP_VIEW_SCENE_H
#define PP_VIEW_SCENE_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_mesh.h"
#include "pp_pack.h"
#include "pp_stick.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_VIEW_MAX_SHADOWS 8

typedef struct pp_view_scene_desc {
    const char *pack_path;
    const char *sm_path;       /* NULL: no character (clip / blend playback) */
    const char *clip;          /* NULL: first clip (when no sm and no blend) */
    const char *blend;         /* blend space name (clip playback with blend_p) */
    float blend_p[3];
    pp_vec3 position;          /* root placement in clip / blend mode; character start */
    float yaw;
    bool bone_meshes;          /* force generated bone boxes even when the pack has meshes */
    bool no_textures;          /* ignore the pack's textures (flat material colours) */
    /* --scene: the world the character lives in (borrowed, outlives the scene; its floor
     * and boxes stop the stick); NULL: none */
    struct pp_world *world;
} pp_view_scene_desc;

typedef struct pp_view_scene pp_view_scene;

/* What one update gives the renderer and the HUD. Pointers are into the scene. */
typedef struct pp_view_scene_frame {
    uint32_t joint_count;
    const pp_mat4 *world;      /* [joint_count] world joint matrices */
    const pp_mat4 *skin;       /* [joint_count] skinning matrices (world * inverse bind) */
    pp_vec3 root, head;        /* world positions of the root joint (0) and the head joint */
    uint32_t shadow_count;
    pp_vec3 shadows[PP_VIEW_MAX_SHADOWS]; /* world points that cast a blob shadow */
    float shadow_radius[PP_VIEW_MAX_SHADOWS];
    uint32_t foot_count;
    pp_vec3 feet[4];
    bool foot_contact[4];
    /* stick (character mode) */
    bool held, pointing;
    pp_vec3 phone, grab_point;
    /* HUD */
    const char *state;         /* NULL outside character mode */
    const char *clip;          /* clip / blend name in playback mode */
    float time_in_state;
    uint32_t p_dim;
    float p[3];
    float u[2], u_projected[2];
    bool inside;
    float speed_factor;
} pp_view_scene_frame;

/* Loads everything; on failure *out is NULL, diag names the problem (pack, sm, clip,
 * mesh) and nothing stays allocated. */
pp_result pp_view_scene_create(const pp_view_scene_desc *desc, pp_view_scene **out, pp_diag *diag);
void pp_view_scene_destroy(pp_view_scene *scene);

/* Advances by dt with the phone sample (used by the character; ignored in playback). A
 * rejected sample (NaN, time going back) returns PP_ERR_CORRUPT and keeps the previous
 * frame. */
pp_result pp_view_scene_update(pp_view_scene *scene, const pp_phone_sample *phone, float dt,
                               pp_view_scene_frame *out, pp_diag *diag);

/* Checks the state machine file's modification time; reloads on change (see top).
 * Returns true when a reload was attempted; *out_error gets the last reload error ("" when
 * it loaded). Cheap: one stat(). */
bool pp_view_scene_poll_reload(pp_view_scene *scene, const char **out_error);

/* A decoded base-colour texture: RGBA8, top row first (glTF UV (0, 0) is its top-left
 * corner). pixels NULL when the texture was dropped (see the warnings). */
typedef struct pp_view_texture {
    uint32_t width, height;
    uint8_t *rgba;
} pp_view_texture;

#define PP_VIEW_MAX_TEXTURES 64u
#define PP_VIEW_MAX_TEXTURE_SIDE 8192u

/* Decodes a TEXR section (see the top). Fills out[0 .. *out_count) (count capped at cap;
 * entries that fail have rgba NULL) and appends one line per problem to warnings
 * ("texture 2: PNG does not decode (bad zlib header); drawn in flat colour"). Returns the
 * number of textures decoded. Free each rgba with free(). */
uint32_t pp_view_textures_decode(const void *bytes, uint64_t size, pp_view_texture *out, uint32_t cap,
                                 uint32_t *out_count, char *warnings, size_t warnings_size);

/* Meshes to draw (skinned, bind-pose positions) and the skeleton. */
uint32_t pp_view_scene_mesh_count(const pp_view_scene *scene);
const pp_mesh *pp_view_scene_mesh(const pp_view_scene *scene, uint32_t index);
bool pp_view_scene_has_pack_meshes(const pp_view_scene *scene);
/* Textures of the pack (count 0 without a TEXR section); a mesh's texture index into
 * them, or a dropped texture, means flat colour. */
uint32_t pp_view_scene_texture_count(const pp_view_scene *scene);
const pp_view_texture *pp_view_scene_texture(const pp_view_scene *scene, uint32_t index);
/* Load warnings, one per line ("" when none): dropped textures. */
const char *pp_view_scene_warnings(const pp_view_scene *scene);
/* The state machine loader's warnings for the machine in use, one "file:l:c: warning: ..."
 * per line ("" when none); replaced on each successful reload. */
const char *pp_view_scene_sm_warnings(const pp_view_scene *scene);
/* Axis-aligned box of the drawn meshes skinned to the skeleton's rest pose, character at
 * the origin (metres); computed once at load. */
void pp_view_scene_bounds(const pp_view_scene *scene, pp_vec3 *out_min, pp_vec3 *out_max);
const pp_pack *pp_view_scene_pack(const pp_view_scene *scene);
/* True when a runtime character drives the scene. */
bool pp_view_scene_has_character(const pp_view_scene *scene);

/* The 2D border of the locomotion lookup (paper Fig. 4) for the HUD inset: vertex count
 * and vertices (raw u units, x = speed, y = height) plus the normalisation box; false when
 * the pack has none. */
bool pp_view_scene_border(const pp_view_scene *scene, uint32_t *out_count, const float **out_vertices,
                          float out_min[2], float out_max[2]);

/* Generated bone boxes for a skeleton (exposed for tests): one mesh, bind-pose model
 * positions from the rest pose, normals, per-box colours, rigidly skinned. Caller frees
 * with pp_view_bone_mesh_free. */
pp_result pp_view_bone_mesh_build(const pp_skeleton *skeleton, const uint8_t *roles_or_null, pp_mesh *out,
                                  pp_diag *diag);
void pp_view_bone_mesh_free(pp_mesh *mesh);

/* Camera framing for a character of this rest-pose box: scale = height /
 * PP_VIEW_REFERENCE_HEIGHT, where height = max.y - min(min.y, 0) (clamped to 0.1 .. 50 m).
 * The cameras were tuned on the default puppet, whose height is the reference, so the
 * puppet's framing is unchanged (scale 1) and every other character is seen the same way
 * at its own size: the follow camera's offset and target height, the desktop phone's
 * start pose and the headless phone camera's pull-back all scale with it. */
#define PP_VIEW_REFERENCE_HEIGHT 1.015f  /* content/puppet: bind-pose top of the head at 1.015 m */
typedef struct pp_view_framing {
    float height;      /* metres */
    float scale;       /* height / PP_VIEW_REFERENCE_HEIGHT */
    pp_vec3 centre;    /* of the box, model space */
} pp_view_framing;
pp_view_framing pp_view_framing_from_bounds(pp_vec3 min, pp_vec3 max);


#ifdef __cplusplus
}
#endif
#endif
