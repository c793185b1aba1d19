/* pp_view_render.h: puppet-view's OpenGL 3.3 core renderer (through libepoxy) and the
 * headless EGL context.
 *
 * One path for desktop and headless: every frame is drawn into an offscreen framebuffer
 * (RGBA8 + 24-bit depth) of the output size; the desktop blits it to the window, headless
 * reads it back (pp_view_render_read) for PNG frames or the ffmpeg pipe.
 *
 * What is drawn: a sky gradient, the ground (y = 0) with a 1 m / 10 cm grid and soft
 * blob shadows under the pelvis, feet and head, the skinned meshes (GPU skinning: the
 * skinning matrices go to a texture buffer, four weights per vertex in the vertex
 * shader; base colour = the mesh's texture (pp_view_scene_texture, sampled at its UVs,
 * mipmapped) times its vertex colour, or its flat material colour when it has no usable
 * texture), an outline around the character when it can be grabbed (inverted hull), the
 * MotionStick as a line from the phone to the grabbed point, the HUD text (stb_easy_font)
 * and the live inset of the lookup border (paper Fig. 4) with u and u'.
 *
 * Context: the caller makes a GL >= 3.3 core context current before create and keeps it
 * current for every call (GLFW on the desktop, pp_view_egl_create headless). Errors: GL
 * failures at create (shader compile, framebuffer incomplete) return a result with the
 * GL log in diag; per-frame calls cannot fail.
 */
#ifndef PP_VIEW_RENDER_H
#define PP_VIEW_RENDER_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_mesh.h"
#include "pp_view_scene.h"
#include "pp_view_snowball.h"
#include "pp_view_world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_view_camera {
    pp_vec3 eye;
    pp_quat orientation;       /* world from camera; the camera looks along its local -Z */
    float fov_y;               /* radians; <= 0: 60 degrees */
} pp_view_camera;

#define PP_VIEW_NEAR 0.05f
#define PP_VIEW_FAR 200.0f

/* view * projection for an aspect ratio (width / height), column-major (pp_math.h). */
pp_mat4 pp_view_camera_view_proj(const pp_view_camera *cam, float aspect);
/* World point -> pixel (x right, y down from the top-left corner, pixel centres at +0.5).
 * False when the point is behind the camera. */
bool pp_view_project(const pp_mat4 *view_proj, pp_vec3 p, uint32_t width, uint32_t height, float *out_x,
                     float *out_y);

/* A camera that looks at target from eye (world up +Y). */
pp_view_camera pp_view_camera_look_at(pp_vec3 eye, pp_vec3 target, float fov_y);

/* Follow camera: behind-right of the character, looking at its pelvis height; the offsets
 * were tuned on the default puppet and scale with framing->scale. *smooth is the camera's
 * target, eased towards the root (first: set to it). */
pp_view_camera pp_view_follow_camera(pp_vec3 root, const pp_view_framing *framing, pp_vec3 *smooth, bool first);
/* The phone's view: the phone's orientation, from a point pulled back along its view axis
 * by 2 m per reference height above the puppet's (the traces hold the phone about 2 m from
 * the 1 m puppet), so a large character's head stays in the picture; the puppet and
 * smaller characters see exactly the phone's pose. Only the picture moves: the phone
 * sample that drives the character is unchanged. */
pp_view_camera pp_view_phone_camera(pp_vec3 phone, pp_quat orientation, const pp_view_framing *framing);

typedef struct pp_view_renderer pp_view_renderer;

pp_result pp_view_renderer_create(uint32_t width, uint32_t height, const pp_view_scene *scene,
                                  pp_view_renderer **out, pp_diag *diag);
void pp_view_renderer_destroy(pp_view_renderer *r);

typedef struct pp_view_draw {
    bool hide_character;       /* draw the scene without the character (tests: the background) */
    bool hide_hud;
    const char *hud_text;      /* lines; NULL = none */
    const char *help_text;     /* NULL = hidden */
    bool inset;                /* lookup inset (needs pp_view_scene_border) */
    bool draw_phone;           /* a small phone box at the stick's origin (third-person view) */
    /* the phone bridge's pairing QR code (--phone): qr_width x qr_width modules, 1 = dark,
     * drawn in the bottom-right corner with its quiet zone; NULL = none */
    const uint8_t *qr;
    uint32_t qr_width;
    const char *qr_caption;    /* one line under it (the URL); NULL = none */
    /* --scene: the boxes and objects (pp_view_world_items), drawn as wireframes (the
     * snowballs as their baked LODs when pp_view_renderer_set_snowball gave them), the one
     * in focus (what the phone points at or holds) outlined thicker and yellow; NULL = none */
    const struct pp_view_world_item *world_items;
    uint32_t world_item_count;
    /* out: the snowball LOD drawn for each world item (PP_VIEW_SNOWBALL_NONE: not drawn as
     * a baked LOD); at least world_item_count entries, NULL = not wanted */
    uint32_t *out_item_lods;
} pp_view_draw;

#define PP_VIEW_SNOWBALL_NONE 0xFFFFFFFFu

/* The baked snowball LODs (pp_view_snowball_load) the snowballs of the world are drawn
 * with: each a lit (Lambert, CPU-shaded) mesh scaled to the ball and rotated with it, the
 * LOD by its projected radius (pp_view_snowball_lod), the focus one outlined as before.
 * NULL or lod_count 0: wireframes. Borrowed: it must outlive its use. */
void pp_view_renderer_set_snowball(pp_view_renderer *r, const pp_view_snowball *snowball_or_null);

void pp_view_render_frame(pp_view_renderer *r, const pp_view_camera *cam, const pp_view_scene_frame *frame,
                          const pp_view_draw *draw);
/* Waits until the GPU has finished the frame (for timing render vs readback). */
void pp_view_render_finish(pp_view_renderer *r);
/* RGBA8 pixels of the last frame, top row first, width * height * 4 bytes. */
void pp_view_render_read(pp_view_renderer *r, uint8_t *out_rgba);
/* Copies the last frame to the default framebuffer of a window of the given size. */
void pp_view_render_blit(pp_view_renderer *r, int window_width, int window_height);
uint32_t pp_view_render_width(const pp_view_renderer *r);
uint32_t pp_view_render_height(const pp_view_renderer *r);

/* Headless: an EGL surfaceless (EGL_PLATFORM_SURFACELESS_MESA) GL 3.3+ core context, made
 * current on this thread. PP_ERR_UNSUPPORTED when no EGL device / context can be made (tests
 * skip on it). */
typedef struct pp_view_egl pp_view_egl;
pp_result pp_view_egl_create(pp_view_egl **out, pp_diag *diag);
void pp_view_egl_destroy(pp_view_egl *egl);
/* "llvmpipe (LLVM 15.0.6, 256 bits) | 4.5 (Core Profile) Mesa 22.3.6" of the current context. */
const char *pp_view_gl_description(char *buf, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
