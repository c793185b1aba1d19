/* pp_manifest.h: the bake manifest (YAML text, schema in schemas/bake-manifest.schema.json).
 *
 * Purpose. A manifest says what puppet-bake puts in a pack: the character source, the
 * clips (from the character file, other glTF files sharing the skeleton by joint name, or
 * BVH mocap with a joint-name map), the resampling rate, root and feet joints, contact
 * analysis thresholds, blend spaces (axes, clip points, probe grid, IDW power, border
 * method), mesh quantisation and snowball LODs.
 *
 * Checking. The loader checks the text like a compiler: YAML syntax errors, unknown keys
 * ("unknown key 'blendspaces' at /; did you mean 'blend_spaces'?"), wrong types, missing
 * keys, duplicate keys, non-finite numbers (.nan, .inf), out-of-range values, names that
 * do not resolve ("blend space 'locomotion': clip 'wlak' not found; clips are idle, walk,
 * run") and source files that do not exist. Every message is
 * "file:line:col: error: ... (at /json/pointer/key/path)". Nothing is checked later that
 * could have been checked here; what needs the source files opened (animation names,
 * joint names) is checked by the bake, which reports the manifest position stored here.
 *
 * Ownership. pp_manifest_load_* returns one pp_manifest owning every string and array in
 * it (allocator from the desc, stored inside). Paths are resolved relative to the
 * manifest's directory. Free with pp_manifest_destroy.
 *
 * Threading. Loading has no global state; a loaded manifest is immutable.
 *
 * Usage
 *   pp_manifest *m; pp_diag diag = {0};
 *   if (pp_manifest_load_file("puppet.bake.yaml", NULL, &m, &diag) != PP_OK) {
 *       fprintf(stderr, "%s\n", diag.message);  // puppet.bake.yaml:12:5: error: ...
 *       return 1;
 *   }
 *   for (uint32_t i = 0; i < m->clip_count; ++i) puts(m->clips[i].name);
 *   pp_manifest_destroy(m);
 */
#ifndef PP_MANIFEST_H
#define PP_MANIFEST_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_MANIFEST_VERSION 1
#define PP_MANIFEST_MAX_DIM 3
#define PP_MANIFEST_DEFAULT_GRID 33
#define PP_MANIFEST_DEFAULT_IDW_POWER 7.0f
#define PP_MANIFEST_DEFAULT_FRAME_RATE 30.0f

#define PP_MANIFEST_MAX_FEET 4   /* = PP_MAX_FEET (pp_clip.h) */
/* The text: at most 1 MiB; nesting, entries per collection and nodes bounded by pp_yaml_check
 * (PP_YAML_MAX_DEPTH 64, PP_YAML_MAX_ENTRIES 4096, PP_YAML_MAX_NODES) before the document is built. */
#define PP_MANIFEST_MAX_TEXT ((size_t)1 << 20)

/* character.forward: where the source's clips walk; the bake turns the character so it
 * walks +Z (the runtime's convention). AUTO: measured from the clips. */
typedef enum pp_manifest_forward {
    PP_MANIFEST_FORWARD_AUTO = 0, PP_MANIFEST_FORWARD_PZ, PP_MANIFEST_FORWARD_NZ, PP_MANIFEST_FORWARD_PX,
    PP_MANIFEST_FORWARD_NX
} pp_manifest_forward;

/* A position in the manifest text (1-based; 0 = none). */
typedef struct pp_manifest_pos { int line, col; } pp_manifest_pos;

/* Clip selection (clips: NAME: {...}):
 *   animation: Walk          by name (exact, or the unique part after '|': "Idle" finds
 *                            "Armature|Idle"); a quoted "3" or "all" is a name too
 *   animation: 3             by index, 0-based in file order, as puppet-bake --inspect
 *                            lists them (unnamed animations are chosen this way)
 *   animation: [0, 1, 2]     these animations merged into one clip (converters that write
 *                            one animation per joint); two of them driving the same joint's
 *                            same path are an error naming both
 *   animation: all           (unquoted) every animation of the file merged into one clip
 *   range: [0.5, 8.0]        seconds from the source's first key: only this part is
 *                            resampled, loop detection and root motion see only it
 *   frames: [60, 900]        source frames instead (BVH frames; glTF: the distinct key
 *                            times of the selected channels), inclusive
 * Indices beyond the file, ranges outside the take and bad frames are reported by the bake
 * at the value's line:col (with the number of animations or the take's duration). */
typedef struct pp_manifest_clip {
    const char *name;            /* clip name in the pack (the key under clips:) */
    const char *source;          /* resolved path; NULL = the character file */
    const char *animation;       /* animation name in the source (BVH, index, all: NULL) */
    uint32_t animation_index_count; /* > 0: selected by index (> 1: merged) */
    const uint32_t *animation_indices;
    int all_animations;          /* animation: all */
    int has_range;               /* range: [start, end] seconds, end > start >= 0 */
    float range[2];
    int has_frames;              /* frames: [first, last] source frames, last > first >= 0 */
    uint32_t frames[2];
    pp_manifest_pos range_pos, frames_pos; /* the values (0 when absent) */
    int loop;                    /* -1 auto, 0 no, 1 yes */
    int root_motion;             /* 1 extract root travel into root motion */
    float unit_scale;            /* 0 = auto */
    const char *const *joint_map;/* NULL or {source, target, ..., NULL} pairs */
    pp_manifest_pos pos;         /* the clip's key */
    pp_manifest_pos source_pos;  /* the source value (or the key when absent) */
    pp_manifest_pos animation_pos;
} pp_manifest_clip;

typedef enum pp_manifest_axis_kind {
    PP_MANIFEST_AXIS_MEASURED = 0, /* u measured on the blended probe (paper: velocity) */
    PP_MANIFEST_AXIS_LINEAR = 1    /* p = (u - a) / (b - a), clamped (paper: height) */
} pp_manifest_axis_kind;

typedef enum pp_manifest_measure {
    PP_MANIFEST_MEASURE_SPEED = 0,     /* ground speed, m/s */
    PP_MANIFEST_MEASURE_TURN_RATE = 1  /* yaw rate, rad/s (reserved: bake reports unsupported) */
} pp_manifest_measure;

/* An axis names the input that drives it at run time (`input:`, pp_input.h):
 *   measured axes: stick_speed (default), stick_forward or stick_lateral: the bake measures
 *     that quantity (ground speed, or the signed ground velocity along the character's
 *     facing / to its right) on every probe; any other input is refused at its line:col
 *     (the bake cannot measure a blend's height, tilt or turn rate);
 *   linear axes: any input; `range: [a, b]` is that input's range in its units (m, m/s,
 *     rad, rad/s).
 * An axis without `input` keeps today's rule (the first measured axis stick_speed, the
 * first linear axis stick_height, any other none: fed 0) and the bake warns (class
 * input-default).
 * Two axes of a space cannot take the same input. */
typedef struct pp_manifest_axis {
    const char *name;
    pp_manifest_axis_kind kind;
    pp_manifest_measure measure;  /* measured axes */
    float range[2];               /* linear axes: input [a, b], a != b */
    uint32_t input;               /* pp_input; PP_INPUT_NONE only when undeclared */
    int input_declared;           /* 0: `input` absent, the default above */
    pp_manifest_pos pos;
    pp_manifest_pos input_pos;    /* the value (the axis when absent) */
} pp_manifest_axis;

typedef struct pp_manifest_point {
    uint32_t clip;                /* index into pp_manifest.clips */
    float at[PP_MANIFEST_MAX_DIM];/* p in [0,1]^dim */
    pp_manifest_pos pos;
} pp_manifest_point;

typedef enum pp_manifest_border {
    PP_MANIFEST_BORDER_CONVEX = 0,
    PP_MANIFEST_BORDER_CONCAVE = 1
} pp_manifest_border;

typedef struct pp_manifest_blend_space {
    const char *name;
    uint32_t dim;                 /* 1..3 = axis count */
    pp_manifest_axis axes[PP_MANIFEST_MAX_DIM];
    uint32_t point_count;
    pp_manifest_point *points;
    uint32_t grid;                /* probes per axis, >= 2; default 33 */
    float idw_power;              /* q > 0; default 7 */
    uint32_t idw_nodal;           /* pp_lookup_nodal: "linear" (default) or "constant" */
    uint32_t sync;                /* pp_sync_mode: "contacts" (default) or "phase" */
    pp_manifest_border border;    /* default convex */
    pp_manifest_pos pos;
} pp_manifest_blend_space;

typedef struct pp_manifest_analysis {
    float contact_height;         /* foot is low: below min + this * (max - min) of its height; default 0.25 */
    float contact_speed;          /* foot is slow: below min + this * (max - min) of its speed; default 0.35 */
    float min_contact;            /* shortest contact kept, fraction of the cycle; default 0.05 */
} pp_manifest_analysis;

/* meshes: {include: [name, ...]} keeps only the named meshes, {exclude: [...]} drops them
 * (one of the two). Names are the importer's pp_mesh names (the glTF mesh name, "name.k" for
 * primitive k of a multi-primitive mesh, the node name when the mesh has none); the bake
 * checks them against the character file and reports a name that matches nothing at its
 * position here, with a "did you mean" and the list of names. */
typedef enum pp_manifest_mesh_select {
    PP_MANIFEST_MESHES_ALL = 0,
    PP_MANIFEST_MESHES_INCLUDE = 1,
    PP_MANIFEST_MESHES_EXCLUDE = 2
} pp_manifest_mesh_select;

typedef struct pp_manifest_meshes {
    int enabled;                  /* default 1 */
    pp_manifest_mesh_select select;   /* default ALL */
    uint32_t name_count;          /* > 0 when select != ALL; names unique */
    const char *const *names;     /* [name_count] */
    const pp_manifest_pos *name_pos;  /* [name_count] */
    int position_bits, normal_bits, uv_bits, weight_bits; /* Draco quantisation; defaults 14, 10, 12, 8 */
    int compression_level;        /* Draco speed/size 0..10; default 7 */
    int max_texture_size;         /* textures larger than this are resized; default 1024 */
} pp_manifest_meshes;

typedef struct pp_manifest_snowball {
    int enabled;                  /* default 0 (present section = 1) */
    int levels;                   /* Catmull-Clark LODs, 1..6; default 3 */
    int position_bits;            /* default 14 */
} pp_manifest_snowball;

typedef struct pp_manifest {
    const char *path;             /* the manifest file as given */
    const char *dir;              /* its directory ("." when none) */
    const char *character_source; /* resolved path */
    pp_manifest_pos character_pos;/* the source value */
    const char *root_joint;       /* NULL = auto */
    const char *left_foot;        /* NULL = auto (shorthand for feet: [left_foot, right_foot]) */
    const char *right_foot;       /* NULL = auto */
    pp_manifest_pos root_pos, left_foot_pos, right_foot_pos;
    /* the contact joints: `feet: [a, b, ...]`, or left_foot/right_foot; 0 = detect them
     * from the clips (pp_analysis_detect_feet) */
    uint32_t foot_count;
    const char *feet[PP_MANIFEST_MAX_FEET];
    pp_manifest_pos feet_pos[PP_MANIFEST_MAX_FEET];
    pp_manifest_forward forward;  /* the direction the source's clips walk; default auto */
    pp_manifest_pos forward_pos;
    float unit_scale;             /* 0 = auto */
    float frame_rate;             /* Hz; default 30 */
    int frame_rate_given;         /* the manifest names frame_rate: clips resampled at it; absent:
                                   * the bake keeps the source's keys (see pp_import_desc) */
    float clip_tolerance;         /* m; 0 = default 0.0005: clip frames vs the source, model space */
    float clip_compact_tolerance; /* m; 0 (absent) = clips stored as floats (format 1); > 0: compact
                                   * clips (CLPQ, pack format 2) within it in model space, joints and
                                   * virtual points 0.1 m away (bake/pp_clip_compress.h); 0.0005 suits */
    pp_manifest_analysis analysis;
    uint32_t clip_count;
    pp_manifest_clip *clips;
    uint32_t blend_space_count;
    pp_manifest_blend_space *blend_spaces;
    pp_manifest_meshes meshes;
    pp_manifest_snowball snowball;
    pp_allocator allocator_;
    void *arena_;
} pp_manifest;

typedef struct pp_manifest_desc {
    pp_allocator allocator;       /* zero = libc */
    int skip_file_checks;         /* nonzero: do not check that sources exist (tests) */
} pp_manifest_desc;

pp_result pp_manifest_load_file(const char *path, const pp_manifest_desc *desc_or_null,
                                pp_manifest **out, pp_diag *diag);
/* name_for_errors is used in messages and, for resolving relative paths, as the path. */
pp_result pp_manifest_load_memory(const char *text, size_t size, const char *name_for_errors,
                                  const pp_manifest_desc *desc_or_null, pp_manifest **out,
                                  pp_diag *diag);
void pp_manifest_destroy(pp_manifest *manifest);

/* Index of the clip named name, or -1. */
int32_t pp_manifest_find_clip(const pp_manifest *manifest, const char *name);

/* Fills diag with "manifest:line:col: error: <body>" for a problem found after loading
 * (e.g. by the bake when a source file cannot be imported). Returns code. */
pp_result pp_manifest_error(const pp_manifest *manifest, pp_manifest_pos pos, pp_diag *diag,
                            pp_result code, const char *body);

/* Edit distance, for "did you mean" (exposed for tests and other text loaders). */
size_t pp_manifest_edit_distance(const char *a, const char *b);

#ifdef __cplusplus
}
#endif
#endif
