/* pp_web.h: the thin C API the web page (and the node tests) drive the runtime through,
 * built to WebAssembly by runtime/web/CMakeLists.txt (`make web`).
 *
 * Purpose
 *   The page cannot hold C structs, so one opaque context carries what a page needs: the
 *   pack bytes and the loaded pack, the state machine, the character def, one character,
 *   an optional phone trace (replays, tests, demos) and the last frame, flattened into
 *   float arrays the page reads straight out of the module's memory (HEAPF32).
 *
 * Ownership
 *   pp_web_load_pack copies the bytes into one allocation that the pack borrows (packs
 *   load zero-copy): the caller may free its buffer at once. Loading a pack or a state
 *   machine destroys the character and its def (they borrow both); pp_web_create_character
 *   binds them again. Pointers returned by the readers point into the context and stay
 *   valid until the next step, load or destroy.
 *
 * Errors
 *   Every fallible call returns a pp_result (0 = PP_OK); pp_web_error() is the message of
 *   the last failure ("" after a success), with file:line:col for the state machine's text.
 *   A failed load leaves the previous content unloaded (no half state): the page shows the
 *   message instead of a blank canvas.
 *
 * Without physics
 *   The web build has no ODE: the machine's ragdoll state uses the character's documented
 *   fallback (pp_character.h: hold the last pose, hang from the stick while held, settle
 *   settle_time after release, facing up). pp_web_warning() says so when the machine
 *   has a ragdoll state (or gives the def's own warning).
 *
 * Meshes
 *   pp_web_load_meshes decodes the pack's LOD-0 character meshes (Draco, through the
 *   runtime's own pp_draco.h: the web build compiles Debian's Draco source with emcc) with
 *   the native decoder's checks (counts, joints below the skeleton's, finite values); a
 *   corrupt stream gives a code and its message, and no meshes. The arrays stay valid
 *   until the next pack load or destroy; the page uploads them once and skins on the GPU
 *   with pp_web_skinning_matrices. Built without PP_WEB_HAVE_DRACO it returns
 *   PP_ERR_UNSUPPORTED.
 *
 * Threading: one context, one thread. No global state: several contexts may coexist.
 *
 * Usage (C; the page does the same through Module._pp_web_*)
 *   pp_web *w = pp_web_create();
 *   pp_web_load_pack(w, bytes, size); pp_web_load_meshes(w); pp_web_load_sm(w, text, len, "puppet.sm.yaml");
 *   pp_web_create_character(w, 0, 0, 0);
 *   each frame: pp_web_step(w, t, px, py, pz, qx, qy, qz, qw, touch, 1.0f / 60.0f);
 *               pp_web_state_name(w), pp_web_joint_positions(w), pp_web_skinning_matrices(w)
 *   pp_web_destroy(w);
 */
#ifndef PP_WEB_H
#define PP_WEB_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_web pp_web;

pp_web *pp_web_create(void);               /* NULL when out of memory */
void pp_web_destroy(pp_web *w);
const char *pp_web_error(const pp_web *w); /* message of the last failure, "" after a success */
const char *pp_web_warning(const pp_web *w); /* the character def's warning ("" none) */
const char *pp_web_version(void);

/* Content. name is used in messages (NULL = "pack" / "<memory>"). */
int pp_web_load_pack(pp_web *w, const void *bytes, size_t size);
int pp_web_load_sm(pp_web *w, const char *text, size_t size, const char *name);
/* Binds pack + machine (once per load) and makes a fresh character at (x, 0, z) facing
 * yaw (radians about +Y). Replaces the current character. */
int pp_web_create_character(pp_web *w, float x, float z, float yaw);

/* One update with a phone sample (world position in m, orientation world-from-phone as a
 * unit quaternion, touch 0/1); time strictly increasing, dt > 0. */
int pp_web_step(pp_web *w, double time, float px, float py, float pz, float qx, float qy, float qz, float qw,
                int touch, float dt);

/* Traces (schemas/trace.md): replays and tests feed the same samples puppet-run does. */
int pp_web_load_trace(pp_web *w, const char *text, size_t size, const char *name);
double pp_web_trace_start(const pp_web *w);
double pp_web_trace_end(const pp_web *w);
/* Steps with the trace's sample at time t (pp_trace_sample_at). */
int pp_web_step_trace(pp_web *w, double t, float dt);

/* The last frame (zero before the first step). */
uint32_t pp_web_joint_count(const pp_web *w);
const char *pp_web_joint_name(const pp_web *w, uint32_t joint);  /* NULL out of range */
int32_t pp_web_joint_parent(const pp_web *w, uint32_t joint);   /* -1 root or out of range */
const float *pp_web_joint_positions(const pp_web *w);   /* [joint_count * 3] world, m */
const float *pp_web_world_matrices(const pp_web *w);    /* [joint_count * 16] column-major */
const float *pp_web_skinning_matrices(const pp_web *w); /* [joint_count * 16] world * inverse bind */
double pp_web_time(const pp_web *w);
const char *pp_web_state_name(const pp_web *w);          /* "" before the first step */
const char *pp_web_state_logic(const pp_web *w);         /* "locomotion", "ragdoll", ...; "" before */
int pp_web_state_changed(const pp_web *w);
int pp_web_held(const pp_web *w);
uint32_t pp_web_p_dim(const pp_web *w);
const float *pp_web_p(const pp_web *w);                  /* [p_dim] blend parameters */
float pp_web_requested_speed(const pp_web *w);           /* m/s */
float pp_web_delivered_speed(const pp_web *w);           /* m/s, NaN when no stance foot */
float pp_web_speed_factor(const pp_web *w);
const float *pp_web_root(const pp_web *w);               /* [7]: position xyz, rotation xyzw */
/* What the viewer draws around the character (pp_view_render.c): blob shadows under the
 * pelvis, the feet and the head ([count * 4]: joint xyz, radius m), the stick (phone
 * position xyz, grab point xyz) and whether the stick's ray points at the character
 * (the grab outline, paper Fig. 6). */
uint32_t pp_web_shadow_count(const pp_web *w);
const float *pp_web_shadows(const pp_web *w);
const float *pp_web_stick(const pp_web *w);              /* [6] */
int pp_web_pointing(const pp_web *w);
/* Character height (the meshes skinned to the rest pose) over the puppet's 1.015 m; 1
 * before pp_web_load_meshes (the viewer's framing scale: outline width, shadow sizes). */
float pp_web_size_scale(const pp_web *w);
/* For a page that decodes the meshes in another context (the page's worker, on the same
 * pack): that context's pp_web_size_scale, so that this one frames and shadows the same
 * way without decoding them (a pack must be loaded). Finite, 0.05 to 50, else
 * PP_ERR_INVALID_ARGUMENT; it holds until the next pp_web_load_meshes or call. */
int pp_web_set_size_scale(pp_web *w, float scale);

/* Metrics (off by default: the accumulator grows with every step, a test's tool, not the
 * page's). On: every step of a character but its first is added to puppet-run's
 * accumulator (pp_metrics, pp_character.h); a new character starts it again.
 * pp_web_metrics gives [PP_WEB_METRICS_COUNT], in this order (puppet-run --metrics-json):
 * foot_skate_mean_cm_s, foot_skate_p95_cm_s, skating_ratio, stance_skate_mean_cm_s,
 * stance_skate_p95_cm_s, stance_skating_ratio, speed_error_mean_pct, speed_error_p95_pct,
 * speed_error_inside_pct, speed_error_outside_pct, final_skate_mean_cm_s,
 * final_skate_p95_cm_s, skate_samples, speed_samples; zeros when off or unmeasured. */
#define PP_WEB_METRICS_COUNT 14
void pp_web_metrics_enable(pp_web *w, int on);
const double *pp_web_metrics(pp_web *w);

/* Meshes (see above). index < pp_web_mesh_count, else 0 / NULL / -1. */
int pp_web_load_meshes(pp_web *w);
uint32_t pp_web_mesh_count(const pp_web *w);
uint32_t pp_web_mesh_vertex_count(const pp_web *w, uint32_t mesh);
uint32_t pp_web_mesh_index_count(const pp_web *w, uint32_t mesh);
const float *pp_web_mesh_positions(const pp_web *w, uint32_t mesh);   /* [vertices * 3] bind pose */
const float *pp_web_mesh_normals(const pp_web *w, uint32_t mesh);     /* [vertices * 3] or NULL */
const float *pp_web_mesh_uvs(const pp_web *w, uint32_t mesh);         /* [vertices * 2] or NULL */
const uint16_t *pp_web_mesh_joints(const pp_web *w, uint32_t mesh);   /* [vertices * 4] or NULL */
const float *pp_web_mesh_weights(const pp_web *w, uint32_t mesh);     /* [vertices * 4] or NULL */
const uint8_t *pp_web_mesh_colors(const pp_web *w, uint32_t mesh);    /* [vertices * 4] RGBA or NULL */
const uint32_t *pp_web_mesh_indices(const pp_web *w, uint32_t mesh);  /* [indices] */
int32_t pp_web_mesh_rigid_joint(const pp_web *w, uint32_t mesh);      /* -1: skinned */
int32_t pp_web_mesh_texture(const pp_web *w, uint32_t mesh);          /* -1: none */

/* The pack's base-colour textures (TEXR section, bake/pp_bake.h: u32 version 1, u32 count,
 * per texture u32 width, height, channels, png_size, the PNG bytes padded to 4), for the
 * page to decode with the browser's own PNG decoder (createImageBitmap). The section is
 * untrusted: count is 0 without a section or with a header this build does not read;
 * a record that does not fit in the section (and every later one) has png_size 0 and a
 * NULL png. width/height are what the record says: the page checks the decoded image
 * against them. index < pp_web_texture_count, else 0 / NULL. */
uint32_t pp_web_texture_count(const pp_web *w);
const uint8_t *pp_web_texture_png(const pp_web *w, uint32_t texture);
uint32_t pp_web_texture_png_size(const pp_web *w, uint32_t texture);
uint32_t pp_web_texture_width(const pp_web *w, uint32_t texture);
uint32_t pp_web_texture_height(const pp_web *w, uint32_t texture);

#ifdef __cplusplus
}
#endif
#endif /* PP_WEB_H */
