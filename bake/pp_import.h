/* pp_import.h: importing characters and clips for the bake (glTF 2.0 through tinygltf,
 * BVH through the project's own parser).
 *
 * The result is a pp_imported: a skeleton and clips in exactly the runtime's layout
 * (pp_skeleton / pp_clip views, uniformly resampled at the requested rate), plus the
 * skinned meshes and textures, all owned by the pp_imported and freed by
 * pp_import_destroy. Clips from other files (KayKit's Med_*.glb clip libraries, BVH
 * mocap) are mapped onto the character's skeleton by joint name (with an optional
 * name map); joints the source lacks keep the rest pose.
 *
 * Real assets are messy: what can be repaired is repaired (weights renormalised, node
 * transforms above skinned meshes baked in, unit scale applied) and reported as a
 * warning naming the asset path; only what cannot be used is refused with an error.
 *
 * Skeleton. glTF: the joints of all skins (or, without a skin, every node without a
 * mesh), ordered parents-first; transforms of non-joint nodes above a joint (the
 * "Armature" node, FBX2glTF's RootNode) are baked into that joint, so model space is the
 * glTF scene's world space. Inverse bind matrices come from the skins (else the inverse
 * rest pose). BVH: the ROOT/JOINT hierarchy (End Sites are not joints), OFFSETs as the
 * rest translations, in metres after the unit guess (pp_bvh_guess_unit_scale).
 *
 * Meshes. One pp_mesh per triangle primitive, positions in model space at bind time,
 * joints remapped to skeleton indices, weights summing to 1 (renormalised; vertices with
 * no usable weight go to the skin's first joint), unskinned meshes under a joint made
 * rigid on it (joints = {j}, weights = {1}, rigid_joint = j). A skinned mesh whose node
 * has a non-identity world transform is read the way that puts its vertices next to the
 * bind positions of the joints they follow: the node transform ignored (what glTF
 * requires, and what RobotExpressive, Quaternius and Blender exports need) or baked into
 * the vertices (what three.js does); either way a warning says which. Textures: base
 * colour images, resized to a power of two <= 1024; pp_mesh.texture indexes
 * imp->textures.
 *
 * Clips. frame i at time start + i * duration / (frame_count - 1) with frame_count =
 * round(duration * rate) + 1, rate = the fixed frame_rate, or the faithful rate (the
 * source's own key rate, raised until within clip_tolerance; see pp_import_desc) (duration = last key - first key over the animation's
 * channels, or the trimmed part: start_time..end_time or first_frame..last_frame; only
 * that part is resampled, and loop detection and root motion see only that part).
 * An animation is chosen by name, by index, or as the merge of several (see
 * pp_import_clip_desc). glTF samplers are evaluated with their own interpolation (LINEAR with
 * slerp, STEP, CUBICSPLINE with its tangents). An animation name matches exactly, or by
 * the unique part after '|' ("Idle" finds "CharacterArmature|Idle"). Joints are mapped
 * to the source by name (joint_map pairs rename source -> target). From the character's
 * own file the mapping is exact. From another file: rotation = target_rest *
 * inverse(source_rest) * source, translation = target_rest + (source - source_rest) *
 * unit scale (exact for rigs that share the rest pose, e.g. KayKit Rig_Medium). BVH
 * sources onto another skeleton are retargeted by world-space rotation deltas (a BVH rest
 * pose has no rotations: target world = source world * target rest world), so the two
 * rest poses must agree as poses (T-pose onto T-pose); mapped joints with position
 * channels (the hips) move by the source positions times the hips-height ratio; unmapped
 * joints keep the rest pose.
 * Quaternions are made hemisphere-continuous from frame to frame.
 *
 * Root motion (extract_root_motion). The motion joint is imp->root_joint (auto: "hips",
 * "pelvis", "root", else the first root). root_motion[f].position = its horizontal
 * displacement from frame 0; yaw = the clip's net heading change spread linearly over the
 * clip (cycles that end facing where they began get none: the in-cycle hip sway stays in
 * the pose). The net turn is never a per-frame yaw unwrapped (that turned a mocap hop
 * whose hips pitch past vertical into a full turn): it is the twist about +Y of the
 * motion joint's last rotation relative to its first, wrapped to (-180, 180] degrees
 * (defined under any pitch or roll). The pose is re-centred so the motion joint
 * stays above the model origin: world(f) = T(position) * Ry(yaw) * pose(f).
 * clip.speed = net horizontal travel / duration. Without extraction clips keep their
 * travel and speed is 0 (pp_analysis measures it). A take of 3 s or more that is not
 * forced to loop and whose root speed over 1 s windows varies more than +-15% around its
 * mean (a walk that starts and stops standing) gets a warning naming its steady part as
 * a range: the longest run within +-15% of the 90th percentile of those speeds.
 *
 * Loops (loop = -1). A clip loops when its first and last poses agree: every joint's
 * model position within max(1 cm, 3% of the rest height) after aligning the motion
 * joint horizontally, and every non-root local rotation within 15 degrees. Looping clips
 * get last frame := first frame exactly (PP_CLIP_LOOP).
 *
 * Errors. Missing file: PP_ERR_NOT_FOUND. Truncated glb: PP_ERR_TRUNCATED. Unparseable:
 * PP_ERR_PARSE (BVH with file:line:col). Unknown animation: PP_ERR_NOT_FOUND, the message
 * lists the file's animations. NaN/Inf keys or bad accessors: PP_ERR_CORRUPT naming the
 * animation and channel ("animation 'Walk' channel hips.rotation: value 3 is not
 * finite"); the other animations of the file stay usable. On error nothing is added.
 *
 * Threading: no global state; different pp_imported may be built on different threads.
 *
 * Usage
 *   pp_imported *imp; pp_diag diag = {0};
 *   if (pp_import_character("Knight.glb", &(pp_import_desc){.frame_rate = 30}, &imp, &diag)) ...
 *   pp_import_clip(imp, &(pp_import_clip_desc){.source_path = "Knight.glb",
 *                  .animation = "Walking_A", .name = "walk"}, &diag);
 *   ... imp->skeleton, imp->clips[i] ...
 *   pp_import_destroy(imp);
 */
#ifndef PP_IMPORT_H
#define PP_IMPORT_H

#include "pp_base.h"
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_mesh.h"
#include "pp_image.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_IMPORT_MAX_WARNINGS 64
/* What one clip may ask for, checked before its frames are allocated (PP_ERR_LIMIT, the
 * message names the limit and the value): its time range at most 600 s, at most 36000
 * resampled frames (600 s at 60 Hz), frames x joints at most 2^22 transforms (168 MB). */
#define PP_IMPORT_DEFAULT_CLIP_TOLERANCE 0.0005f
#define PP_IMPORT_MAX_CLIP_SECONDS 600.0f
#define PP_IMPORT_MAX_CLIP_FRAMES 36000u
#define PP_IMPORT_MAX_CLIP_TRANSFORMS (1u << 22)

typedef struct pp_import_desc {
    float frame_rate;            /* Hz: > 0 resample every clip at this rate (the error against the
                                  * source is measured and warned when above clip_tolerance);
                                  * 0 = faithful: uniform source keys (glTF samplers sharing one
                                  * step, BVH frames) kept at the source's own rate, other sources
                                  * from 30 Hz; the rate raised by integer multiples until the
                                  * error is within clip_tolerance, refused past 480 Hz */
    float clip_tolerance;        /* m; 0 = PP_IMPORT_DEFAULT_CLIP_TOLERANCE (0.5 mm): max model-space
                                  * joint distance between the runtime's sampling of the frames
                                  * (lerp / nlerp) and the source curves, measured at 7 points
                                  * inside every frame interval */
    float unit_scale;            /* multiply source lengths; 0 = auto: glTF 1 (metres) unless the
                                  * skeleton is > 20 units tall (then 0.01, warned); BVH guessed
                                  * from the figure's height (pp_bvh_guess_unit_scale) */
    const char *root_joint;      /* NULL = auto: "hips", "pelvis", "root", else the first root
                                  * (the joint root motion is measured on) */
    int skip_meshes;             /* nonzero: skeleton + clips only */
} pp_import_desc;

typedef struct pp_import_clip_desc {
    const char *source_path;     /* .gltf/.glb/.bvh; NULL = the character file */
    const char *animation;       /* animation name in the source (BVH: ignored) */
    const char *name;            /* clip name in the pack; NULL = animation */
    int loop;                    /* -1 auto-detect, 0 no, 1 yes */
    int extract_root_motion;     /* nonzero: move root horizontal travel + yaw into root_motion */
    float unit_scale;            /* 0 = auto (glTF: the character's; BVH: guessed from the
                                  * figure's height, cm / CMU units / inches -> metres) */
    const char *const *joint_map;/* NULL or {source_name, target_name, ..., NULL} pairs */
    float start_time, end_time;  /* seconds from the source's first key: the part to import
                                  * (end_time 0 = to the end); e.g. the walking cycle of a
                                  * start-walk-stop mocap take */
    /* Selection by index (0-based, in file order, as puppet-bake --inspect lists them).
     * animation_index_count 0 = by name (animation). One index selects that animation; more
     * merge them into one clip: their channels together, each (node, path) driven by one
     * animation only (two animations driving the same joint's same path are an error naming
     * both). all_animations merges every animation of the file (converters that write one
     * unnamed animation per joint). BVH files hold one animation, index 0. */
    const uint32_t *animation_indices;
    uint32_t animation_index_count;
    int all_animations;
    /* Source frames instead of times: use_frames nonzero imports first_frame..last_frame
     * (inclusive; BVH: its frames; glTF: the distinct key times over the selected channels).
     * Takes precedence over start_time/end_time. */
    int use_frames;
    uint32_t first_frame, last_frame;
} pp_import_clip_desc;

/* Which part of a pp_import_clip_desc the last pp_import_clip error is about (the bake
 * puts the manifest's position of that part in front of the message). */
typedef enum pp_import_part {
    PP_IMPORT_PART_SOURCE = 0,   /* the file, its joints, its values */
    PP_IMPORT_PART_ANIMATION = 1,/* animation name or indices */
    PP_IMPORT_PART_RANGE = 2     /* start_time/end_time or the frames */
} pp_import_part;

typedef struct pp_imported {
    pp_skeleton skeleton;
    pp_clip *clips;              /* [clip_count]; may move when a clip is added */
    uint32_t clip_count;
    pp_mesh *meshes;             /* [mesh_count] skinned to skeleton */
    uint32_t mesh_count;
    pp_image *textures;          /* [texture_count] */
    uint32_t texture_count;
    int32_t root_joint;
    int32_t left_foot, right_foot; /* auto-detected from names, -1 when not found */
    int32_t left_hand, right_hand;
    float unit_scale;            /* metres per unit applied to the character source */
    pp_import_part error_part;   /* after a failed pp_import_clip: what the error is about */
    uint32_t warning_count;
    char warnings[PP_IMPORT_MAX_WARNINGS][256];  /* "path: skin weights renormalised on 312 vertices" */
    void *impl_;                 /* owned storage */
} pp_imported;

pp_result pp_import_character(const char *path, const pp_import_desc *desc, pp_imported **out,
                              pp_diag *diag);
/* Adds one clip (resampled to the character's frame rate) to imp->clips. */
pp_result pp_import_clip(pp_imported *imp, const pp_import_clip_desc *desc, pp_diag *diag);
/* Names of the animations a source file holds (for error messages such as
 * "clip 'wlak' not found; animations are Idle, Walking_A, ..."). Writes a comma list of
 * whole names (unnamed ones as "#3 (unnamed)"); a list too long for out ends with
 * "and N more" instead of a cut name. */
/* How clip i was taken: its frame rate (Hz; the source's own for uniform keys) and the max
 * model-space joint error (m) of the runtime's sampling against the source curves,
 * measured between frames. */
pp_result pp_import_clip_fit(const pp_imported *imp, uint32_t clip, float *out_rate, float *out_error);
pp_result pp_import_list_animations(const char *path, char *out, size_t out_size, pp_diag *diag);

/* One animation of a source file, as puppet-bake --inspect lists it. */
typedef struct pp_import_animation_info {
    const char *name;            /* "" when unnamed */
    float duration;              /* last key - first key, seconds (BVH: (frames - 1) * frame time) */
    uint32_t frame_count;        /* distinct key times over its channels (BVH: frames) */
    uint32_t channel_count;      /* glTF channels (BVH: motion channels per frame) */
    float frame_time;            /* BVH: seconds per frame; glTF: 0 */
    const char *error;           /* NULL, or why it cannot be used */
} pp_import_animation_info;

/* The animations of path (glTF: in file order; BVH: one, its motion) in one malloc'ed
 * block (strings included): free(*out). */
pp_result pp_import_animations(const char *path, pp_import_animation_info **out, uint32_t *out_count,
                               pp_diag *diag);
void pp_import_destroy(pp_imported *imp);

#ifdef __cplusplus
}
#endif
#endif
