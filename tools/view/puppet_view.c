/* puppet-view: the runtime viewer, on a desktop (GLFW) and headless (EGL surfaceless).
 *
 *   puppet-view PACK [--sm SM.yaml] [--trace TRACE] [--clip NAME | --blend NAME --p A,B]
 *               [--frames DIR] [--video FILE.mp4] [--size WxH] [--fps N] [--frame-count N]
 *               [--strip FILE.png] [--camera phone|follow] [--bone-meshes] [--no-textures] [--no-hud]
 *               [--window] [--print-hud]
 *               [--record PATH] [--bench]
 *               [--phone [--listen ADDR[:PORT]] [--cert PEM --key PEM] [--controllers N] [--web DIR]
 *                        [--phone-seconds S] [--phone-frames F.jsonl] [--phone-stats F.json] [--no-qr]]
 *               [--quiet] [--help] [--version]
 *
 * Headless (--frames, --video or --bench, or no display): renders at a fixed step of 1/fps
 * from the trace's start; frame k shows the state after the update at t0 + k / fps, so the
 * output depends only on the inputs. The runtime itself steps at most 1/60 s (a frame is
 * split into equal sub-steps), so what the character does does not depend on --fps.
 * --window forces the desktop path; with --frame-count N it draws N frames and exits. Frames are written as DIR/frame_NNNNN.png (atomic
 * writes); --video pipes raw RGBA frames to ffmpeg (when on PATH) into FILE.mp4, renamed
 * into place only when ffmpeg succeeds. Exit codes: 0 ok, 1 failure (message on stderr),
 * 2 bad usage.
 *
 * Cameras are framed from the character's rest-pose bounds (pp_view_framing: scale 1 for
 * the default puppet): the follow camera's offset and target, the desktop phone's start
 * pose and, for a character larger than the puppet, the phone camera pulled back behind
 * the phone. Pack warnings (a texture that does not decode) go to stderr; the picture is
 * still drawn.
 * --phone (issue 12, the section "the phone bridge" below): a phone drives the character
 * through tools/phone/ (schemas/phone.md); the runtime then steps at 1/64 s and the
 * session is recorded so that puppet-run --dt 0.015625 replays it to the same frames.
 * Without a display (or with --phone-seconds) it serves without rendering.
 */
#define _POSIX_C_SOURCE 200809L
#include "pp_view_logic.h"
#include "pp_view_render.h"
#include "pp_view_scene.h"
#include "pp_view_world.h"

#include "pp_image.h"
#if defined(PP_VIEW_HAVE_CHARACTER)
#include "pp_trace.h"
#endif
#if defined(PP_VIEW_HAVE_PHONE)
#include "pp_phone_record.h"
#include "pp_phone_server.h"
#include <signal.h>
#endif
#if defined(PP_VIEW_HAVE_GLFW)
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#endif

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct options {
    const char *pack, *sm, *trace, *clip, *blend, *frames, *video, *record, *strip, *scene, *snowman_pack;
    float p[3];
    uint32_t width, height, fps, frame_count;
    bool follow, bone_meshes, no_textures, no_hud, bench, quiet, headless, window, print_hud;
    /* the phone bridge (issue 12) */
    bool phone, no_qr;
    const char *listen, *cert, *key, *web, *site, *phone_frames, *phone_stats;
    uint32_t controllers;
    double phone_seconds;
} options;

/* Longest runtime step (s): the rate of the traces (60 Hz), see run_headless. */
#define MAX_STEP_S (1.0 / 60.0)

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* --scene: the world (tools/view/pp_view_world.h) and its draw list */
static pp_view_world g_world;
static bool g_have_world;
static pp_view_snowball g_snowball;   /* --scene: the baked snowball LODs, lod_count 0: wireframes */
static pp_view_world_item g_items[PP_WORLD_MAX_OBJECTS + PP_SCENE_MAX_BOXES];

/* After the character's update: focus, the phone's grab, the world's step; the items to draw. */
static void world_frame(const pp_phone_sample *s, bool character_holds, float dt, pp_view_draw *draw) {
    if (!g_have_world) return;
    if (dt > 0.0f) pp_view_world_step(&g_world, s, pp_v3(0, 0, -1), character_holds, dt);
    if (!draw) return;
    uint32_t n = pp_view_world_items(&g_world, g_items, (uint32_t)(sizeof g_items / sizeof g_items[0]));
    draw->world_items = g_items;
    draw->world_item_count = n < sizeof g_items / sizeof g_items[0] ? n : (uint32_t)(sizeof g_items / sizeof g_items[0]);
}

/* The puppet's sample (world slot 0): the touch goes to the character the phone points at
 * first at the touch down (a living snowman takes it from the puppet, pp_view_world_route). */
static pp_phone_sample puppet_sample(const pp_phone_sample *s) {
    return g_have_world ? pp_view_world_route(&g_world, s, 0) : *s;
}

/* What the follow camera follows: the puppet's root, or the living snowman the phone drives
 * (else the last one to come alive). */
static pp_vec3 follow_root(pp_vec3 puppet_root) {
#if defined(PP_VIEW_HAVE_SNOWMEN)
    if (g_have_world && g_world.snow_def) {
        int32_t pick = -1;
        for (uint32_t k = 0; k < g_world.snowmen.count; ++k)
            if (g_world.snow_updated[k] && (pick < 0 || g_world.driven == (int32_t)g_world.snowmen.alive[k].slot))
                pick = (int32_t)k;
        if (pick >= 0) return g_world.snow_frames[pick].root_position;
    }
#endif
    return puppet_root;
}

static void usage(FILE *f) {
    fprintf(f,
            "usage: puppet-view PACK [--sm SM.yaml] [--trace TRACE] [--clip NAME | --blend NAME --p A,B]\n"
            "                   [--frames DIR] [--video FILE.mp4] [--size WxH] [--fps N] [--frame-count N]\n"
            "                   [--camera phone|follow] [--bone-meshes] [--no-textures] [--no-hud] [--record PATH]\n"
            "                   [--strip FILE.png] [--bench] [--window] [--print-hud] [--quiet] [--scene SCENE.yaml]\n"
            "                   [--snowman-pack PACK]\n"
            "       puppet-view PACK --sm SM.yaml --phone [--listen ADDR[:PORT]] [--cert PEM --key PEM]\n"
            "                   [--controllers N] [--web DIR] [--site DIR] [--phone-seconds S] [--phone-frames F]\n"
            "                   [--phone-stats F] [--no-qr] [--record PATH]\n"
            "       puppet-view --help | --version\n"
            "Shows the puppet of PACK through the phone: on a desktop in a window (you are the phone),\n"
            "headless (EGL, no display needed) into PNG frames or a video.\n"
            "  --sm SM.yaml       drive a runtime character with this state machine (hot-reloaded)\n"
            "  --trace TRACE      replay a phone trace (schemas/trace.md) instead of live input\n"
            "  --scene SCENE.yaml the world (content/scenes/): boxes and objects drawn, the one the phone\n"
            "                     points at outlined; a touch on an object grabs and moves it\n"
            "                     (or the snowman a complete stack of balls becomes: the scene's snowman\n"
            "                     key; --snowman-pack PATH instead of its pack)\n");
    fprintf(f,
            "  --clip NAME        without --sm: play this clip (default: the first)\n"
            "  --blend NAME --p A,B  without --sm: play blend space NAME at parameters p\n"
            "  --frames DIR       headless: write DIR/frame_NNNNN.png\n"
            "  --video FILE.mp4   headless: encode with ffmpeg (must be on PATH)\n"
            "  --strip FILE.png   headless: a contact strip of 8 frames spread over the run\n"
            "  --size WxH         output size (default 1280x720)\n"
            "  --fps N            frame rate and fixed update step (default 30)\n"
            "  --frame-count N    frames to render (default: the whole trace, else 60)\n"
            "  --camera phone|follow  the phone's view (default on a desktop) or a camera following\n"
            "                     the puppet that also shows the phone (default headless); both\n"
            "                     framed for the character's size (a big one is seen from behind the phone)\n"
            "  --bone-meshes      draw bone boxes even when the pack has meshes\n"
            "  --no-textures      flat material colours instead of the pack's textures\n"
            "  --no-hud           no text overlay or lookup inset\n"
            "  --record PATH      desktop: where R writes the recorded trace (default puppet-view.trace)\n"
            "  --bench            headless: time runtime update vs rendering and print frames per second\n"
            "  --print-hud        headless: print each frame's HUD text on stdout (for scripts)\n"
            "  --window           open the desktop window even with --frame-count; with --frame-count N\n"
            "                     it draws N frames at a fixed step of 1/fps and exits (smoke test)\n"
            "  --quiet            nothing on stdout\n"
            "Phone as the controller (needs --sm; see README 'A phone as the controller'):\n"
            "  --phone            serve the phone page and pose stream over HTTPS/WSS, print its URL + QR\n"
            "  --listen ADDR[:PORT]  where (default 127.0.0.1:8443; 0.0.0.0 for the LAN; port 0: any)\n"
            "  --cert PEM --key PEM  a real certificate (default: self-signed, generated once)\n"
            "  --controllers N    phones that may connect at once (default 1)\n"
            "  --web DIR          the page's folder (default: web/phone of the source tree)\n"
            "  --site DIR         also serve DIR at /ar/: the AR page in WebAssembly (default: build-web/site\n"
            "                     of the source tree when `make web` built it)\n"
            "  --phone-seconds S  no window: serve for S seconds (0: until Ctrl-C), then exit\n"
            "  --phone-frames F   no window: the character's frames as JSON lines (puppet-run's frame keys)\n"
            "  --phone-stats F    the protocol counters as JSON at exit (also printed)\n"
            "  --no-qr            print the URL without the QR code\n"
            "  With --phone, --record PATH writes the session (steps of 1/64 s) at exit and on R;\n"
            "  puppet-run replays it at a step of 0.015625 s to the same frames.\n"
            "exit codes: 0 ok, 1 bad input or a failed run (unreadable pack, state machine errors, no\n"
            "EGL/window), 2 usage error\n"
            "example: puppet-view build/puppet.pack --sm content/puppet/puppet.sm.yaml \\\n"
            "           --trace content/puppet/traces/demo.trace --video build/demo.mp4\n"
            "Desktop keys:\n%s",
            pp_view_help_text());
}

static bool parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out) {
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || !end || *end || end == s || v < (long)lo || v > (long)hi) return false;
    *out = (uint32_t)v;
    return true;
}

static int parse_args(int argc, char **argv, options *o) {
    memset(o, 0, sizeof *o);
    o->width = 1280;
    o->height = 720;
    o->fps = 30;
    int camera = -1;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_VALUE()                                                             \
    do {                                                                         \
        if (!v) {                                                                \
            fprintf(stderr, "puppet-view: option '%s' needs a value (see puppet-view --help)\n", a); \
            return 2;                                                            \
        }                                                                        \
        ++i;                                                                     \
    } while (0)
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 3;
        } else if (!strcmp(a, "--version")) {
            printf("puppet-view %s\n", PP_VERSION_STRING);
            return 3;
        } else if (!strcmp(a, "--sm")) { NEED_VALUE(); o->sm = v; }
        else if (!strcmp(a, "--trace")) { NEED_VALUE(); o->trace = v; }
        else if (!strcmp(a, "--clip")) { NEED_VALUE(); o->clip = v; }
        else if (!strcmp(a, "--blend")) { NEED_VALUE(); o->blend = v; }
        else if (!strcmp(a, "--frames")) { NEED_VALUE(); o->frames = v; o->headless = true; }
        else if (!strcmp(a, "--video")) { NEED_VALUE(); o->video = v; o->headless = true; }
        else if (!strcmp(a, "--record")) { NEED_VALUE(); o->record = v; }
        else if (!strcmp(a, "--strip")) { NEED_VALUE(); o->strip = v; o->headless = true; }
        else if (!strcmp(a, "--p")) {
            NEED_VALUE();
            char *end = NULL;
            const char *s = v;
            for (int k = 0; k < 3 && *s; ++k) {
                o->p[k] = strtof(s, &end);
                if (end == s || !isfinite(o->p[k])) {
                    fprintf(stderr, "puppet-view: --p wants numbers like 0.5,1 (got '%s')\n", v);
                    return 2;
                }
                s = *end == ',' ? end + 1 : end;
            }
            if (*s) {
                fprintf(stderr, "puppet-view: --p wants up to 3 numbers separated by commas (got '%s')\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--size")) {
            NEED_VALUE();
            unsigned w = 0, h = 0;
            char tail = 0;
            if (sscanf(v, "%ux%u%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
                fprintf(stderr, "puppet-view: --size wants WxH with 16..8192 per side (got '%s')\n", v);
                return 2;
            }
            o->width = w;
            o->height = h;
        } else if (!strcmp(a, "--fps")) {
            NEED_VALUE();
            if (!parse_u32(v, 1, 1000, &o->fps)) {
                fprintf(stderr, "puppet-view: --fps wants 1..1000 (got '%s')\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--frame-count")) {
            NEED_VALUE();
            if (!parse_u32(v, 1, 10000000, &o->frame_count)) {
                fprintf(stderr, "puppet-view: --frame-count wants 1..10000000 (got '%s')\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--camera")) {
            NEED_VALUE();
            if (!strcmp(v, "phone")) camera = 0;
            else if (!strcmp(v, "follow")) camera = 1;
            else {
                fprintf(stderr, "puppet-view: --camera wants phone or follow (got '%s')\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--bone-meshes")) o->bone_meshes = true;
        else if (!strcmp(a, "--no-textures")) o->no_textures = true;
        else if (!strcmp(a, "--no-hud")) o->no_hud = true;
        else if (!strcmp(a, "--scene")) { NEED_VALUE(); o->scene = v; }
        else if (!strcmp(a, "--snowman-pack")) { NEED_VALUE(); o->snowman_pack = v; }
        else if (!strcmp(a, "--bench")) { o->bench = true; o->headless = true; }
        else if (!strcmp(a, "--quiet")) o->quiet = true;
        else if (!strcmp(a, "--window")) o->window = true;
        else if (!strcmp(a, "--print-hud")) { o->print_hud = true; o->headless = true; }
        else if (!strcmp(a, "--phone")) o->phone = true;
        else if (!strcmp(a, "--no-qr")) o->no_qr = true;
        else if (!strcmp(a, "--listen")) { NEED_VALUE(); o->listen = v; }
        else if (!strcmp(a, "--cert")) { NEED_VALUE(); o->cert = v; }
        else if (!strcmp(a, "--key")) { NEED_VALUE(); o->key = v; }
        else if (!strcmp(a, "--web")) { NEED_VALUE(); o->web = v; }
        else if (!strcmp(a, "--site")) { NEED_VALUE(); o->site = v; }
        else if (!strcmp(a, "--phone-frames")) { NEED_VALUE(); o->phone_frames = v; }
        else if (!strcmp(a, "--phone-stats")) { NEED_VALUE(); o->phone_stats = v; }
        else if (!strcmp(a, "--controllers")) {
            NEED_VALUE();
            if (!parse_u32(v, 1, 8, &o->controllers)) {
                fprintf(stderr, "puppet-view: --controllers wants 1..8 (got '%s')\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--phone-seconds")) {
            NEED_VALUE();
            char *end = NULL;
            o->phone_seconds = strtod(v, &end);
            if (end == v || *end || !(o->phone_seconds >= 0.0 && o->phone_seconds <= 1e7)) {
                fprintf(stderr, "puppet-view: --phone-seconds wants seconds >= 0 (got '%s')\n", v);
                return 2;
            }
            o->headless = true;
        }
        else if (a[0] == '-' || o->pack) {
            fprintf(stderr, "puppet-view: %s '%s' (see puppet-view --help)\n", a[0] == '-' ? "unknown option" : "unexpected argument", a);
            return 2;
        } else o->pack = a;
#undef NEED_VALUE
    }
    if (!o->pack) {
        fprintf(stderr, "puppet-view: no PACK given (see puppet-view --help)\n");
        return 2;
    }
    if (o->sm && (o->clip || o->blend)) {
        fprintf(stderr, "puppet-view: --clip/--blend play without a character; drop --sm or them\n");
        return 2;
    }
    if (!o->phone && (o->listen || o->cert || o->key || o->web || o->site || o->controllers || o->phone_frames ||
                      o->phone_stats || o->phone_seconds > 0.0)) {
        fprintf(stderr, "puppet-view: --listen/--cert/--key/--controllers/--web/--site/--phone-* need --phone\n");
        return 2;
    }
    if (o->phone && (!o->sm || o->trace || o->frames || o->video || o->strip || o->bench || o->print_hud)) {
        fprintf(stderr, "puppet-view: --phone drives a character: it needs --sm and takes no --trace, --frames, "
                        "--video, --strip, --bench or --print-hud\n");
        return 2;
    }
    if (o->window && o->headless) {
        fprintf(stderr, "puppet-view: --window cannot be combined with --frames/--video/--strip/--bench\n");
        return 2;
    }
    if (!o->headless && !o->window) {
        const char *d = getenv("DISPLAY"), *w = getenv("WAYLAND_DISPLAY");
        if ((!d || !*d) && (!w || !*w)) o->headless = true;
    }
    o->follow = camera < 0 ? (o->headless || o->phone) : camera == 1;
    return 0;
}

static bool on_path(const char *prog) {
    const char *path = getenv("PATH");
    if (!path) return false;
    char buf[4096];
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n + strlen(prog) + 2 < sizeof buf) {
            memcpy(buf, path, n);
            buf[n] = '/';
            strcpy(buf + n + 1, prog);
            if (access(buf, X_OK) == 0) return true;
        }
        path += n;
        if (*path == ':') ++path;
    }
    return false;
}

static pp_view_framing scene_framing(const pp_view_scene *scene) {
    pp_vec3 lo, hi;
    pp_view_scene_bounds(scene, &lo, &hi);
    return pp_view_framing_from_bounds(lo, hi);
}

static void fill_hud(pp_view_hud *h, const pp_view_scene_frame *f, const pp_view_skate *skate, float frame_ms,
                     float update_ms, bool recording, const char *msg) {
    memset(h, 0, sizeof *h);
    h->state_or_null = f->state;
    h->clip_or_null = f->clip;
    h->time_in_state = f->time_in_state;
    h->p_dim = f->p_dim;
    memcpy(h->p, f->p, sizeof h->p);
    memcpy(h->u, f->u, sizeof h->u);
    memcpy(h->u_projected, f->u_projected, sizeof h->u_projected);
    h->inside = f->inside;
    h->speed_factor = f->speed_factor;
    /* foot skate is a measure of blended locomotion: only in states that use the blend space */
    h->foot_skate_cm_s = f->p_dim > 0 ? pp_view_skate_mean_cm_s(skate) : -1.0f;
    h->frame_ms = frame_ms;
    h->update_ms = update_ms;
    h->held = f->held;
    h->pointing = f->pointing;
    h->recording = recording;
    h->message_or_null = msg;
}

/* ---- headless ------------------------------------------------------------------------ */

static int run_headless(const options *o, pp_view_scene *scene) {
    pp_diag d;
    memset(&d, 0, sizeof d);
    int rc = 1;
    pp_view_egl *egl = NULL;
    pp_view_renderer *ren = NULL;
    uint8_t *pixels = NULL;
    FILE *ff = NULL;
    char video_tmp[4096] = "";
    pp_image strip;
    memset(&strip, 0, sizeof strip);
#if defined(PP_VIEW_HAVE_CHARACTER)
    pp_trace trace;
    memset(&trace, 0, sizeof trace);
    bool have_trace = false;
#endif
    if (o->trace) {
#if defined(PP_VIEW_HAVE_CHARACTER)
        if (pp_trace_load_file(o->trace, NULL, &trace, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: %s\n", d.message);
            return 1;
        }
        have_trace = true;
#else
        fprintf(stderr, "puppet-view: --trace needs the runtime character (not in this build)\n");
        return 1;
#endif
    }
    if (o->video && !on_path("ffmpeg")) {
        fprintf(stderr, "puppet-view: --video %s: ffmpeg is not on PATH (use --frames DIR)\n", o->video);
        goto done;
    }
    if (pp_view_egl_create(&egl, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        goto done;
    }
    if (pp_view_renderer_create(o->width, o->height, scene, &ren, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        goto done;
    }
    pp_view_renderer_set_snowball(ren, &g_snowball);
    pixels = (uint8_t *)malloc((size_t)o->width * o->height * 4);
    if (!pixels) {
        fprintf(stderr, "puppet-view: out of memory\n");
        goto done;
    }
    if (o->frames && mkdir(o->frames, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "puppet-view: --frames %s: cannot create: %s\n", o->frames, strerror(errno));
        goto done;
    }
    const double dt = 1.0 / (double)o->fps;
    double t0 = 0.0;
    uint32_t frames = o->frame_count ? o->frame_count : 60;
#if defined(PP_VIEW_HAVE_CHARACTER)
    if (have_trace) {
        t0 = pp_trace_start(&trace);
        if (!o->frame_count) {
            pp_diag sd = {0};
            if (pp_trace_step_count(&trace, dt, &frames, &sd) != PP_OK) {
                fprintf(stderr, "puppet-view: %s: %s\n", o->trace, sd.message);
                goto done;
            }
        }
    }
#endif
    if (o->video) {
        snprintf(video_tmp, sizeof video_tmp, "%s.part", o->video);
        char cmd[8192];
        /* H.264 when this ffmpeg has libx264, else its built-in MPEG-4 part 2 encoder */
        const bool x264 = system("ffmpeg -hide_banner -loglevel error -encoders 2>/dev/null | grep -q libx264") == 0;
        snprintf(cmd, sizeof cmd,
                 "ffmpeg -nostdin -y -loglevel error -f rawvideo -pix_fmt rgba -s %ux%u -r %u -i - "
                 "-pix_fmt yuv420p %s -f mp4 '%s'",
                 o->width, o->height, o->fps,
                 x264 ? "-c:v libx264 -preset veryfast -crf 20" : "-c:v mpeg4 -q:v 3", video_tmp);
        ff = popen(cmd, "w");
        if (!ff) {
            fprintf(stderr, "puppet-view: cannot start ffmpeg: %s\n", strerror(errno));
            goto done;
        }
    }
    pp_view_logic logic;
    pp_view_logic_init(&logic, NULL);
    pp_view_skate skate;
    pp_view_skate_init(&skate, 1.0f);
    double t_update = 0.0, t_render = 0.0, t_read = 0.0, t_out = 0.0, wall0 = now_s();
    /* contact strip: 4 x 2 thumbnails at a quarter of the size */
    const uint32_t tw = o->width / 4, th = o->height / 4;
    strip.width = tw * 4;
    strip.height = th * 2;
    strip.channels = 4;
    if (o->strip) {
        strip.pixels = (uint8_t *)calloc((size_t)strip.width * strip.height * 4, 1);
        if (!strip.pixels) {
            fprintf(stderr, "puppet-view: out of memory\n");
            goto done;
        }
    }
    pp_vec3 smooth = pp_v3(0, 0, 0);
    const pp_view_framing framing = scene_framing(scene);
    char hud[2048];
    /* The runtime steps at most MAX_STEP_S whatever --fps is: the MotionStick restarts its
     * filter (velocity 0) after a gap of more than 0.25 s, so --fps 1 without sub-steps
     * showed u = 0 while the character was dragged along. n sub-steps per frame end at
     * the frame's time, so frame k still shows the state at t0 + k / fps. */
    const uint32_t substeps = (uint32_t)ceil(dt / MAX_STEP_S - 1e-9);
    const double step = dt / (double)substeps;
    pp_view_scene_frame f;
    memset(&f, 0, sizeof f);
    for (uint32_t k = 0; k < frames; ++k) {
        const double t = t0 + (double)k * dt;
        double a = now_s();
        pp_phone_sample s;
        memset(&s, 0, sizeof s);
        for (uint32_t j = k == 0 ? substeps - 1 : 0; j < substeps; ++j) {
            const double ts = j + 1 == substeps ? t : t - dt + (double)(j + 1) * step;
#if defined(PP_VIEW_HAVE_CHARACTER)
            if (have_trace) pp_trace_sample_at(&trace, ts, &s);
            else
#endif
            {
                s.time = ts;
                s.position = logic.position;
                s.orientation = pp_view_logic_orientation(&logic);
                s.touch = false;
            }
            const pp_phone_sample sp = puppet_sample(&s);
            if (pp_view_scene_update(scene, &sp, (float)step, &f, &d) != PP_OK) {
                fprintf(stderr, "puppet-view: t = %.4f s: %s\n", ts, d.message);
                goto done;
            }
            world_frame(&s, f.held, (float)step, NULL);
            pp_view_skate_add(&skate, f.feet, f.foot_contact, f.foot_count, (float)step);
        }
        double b = now_s();
        pp_view_camera cam;
        if (o->follow) cam = pp_view_follow_camera(follow_root(f.root), &framing, &smooth, k == 0);
        else cam = pp_view_phone_camera(s.position, s.orientation, &framing);
        pp_view_hud h;
        /* Timings are not shown in files: the frames must not depend on the machine. */
        fill_hud(&h, &f, &skate, -1.0f, 0.0f, false, NULL);
        pp_view_hud_format(&h, hud, sizeof hud);
        if (o->print_hud) printf("frame %u t %.4f\n%s\n", k, t, hud);
        pp_view_draw draw;
        memset(&draw, 0, sizeof draw);
        draw.hide_hud = o->no_hud;
        draw.hud_text = hud;
        draw.inset = true;
        draw.draw_phone = o->follow && pp_view_scene_has_character(scene);
        world_frame(&s, f.held, 0.0f, &draw);
        pp_view_render_frame(ren, &cam, &f, &draw);
        pp_view_render_finish(ren);
        double b2 = now_s();
        pp_view_render_read(ren, pixels);
        double c = now_s();
        t_update += b - a;
        t_render += b2 - b;
        t_read += c - b2;
        if (strip.pixels) {
            for (uint32_t slot = 0; slot < 8; ++slot) {
                uint32_t want = frames > 1 ? (uint32_t)((uint64_t)slot * (frames - 1) / 7) : 0;
                if (want != k) continue;
                uint32_t ox = (slot % 4) * tw, oy = (slot / 4) * th;
                for (uint32_t y = 0; y < th; ++y)
                    for (uint32_t x = 0; x < tw; ++x)
                        memcpy(strip.pixels + (((size_t)(oy + y) * strip.width) + ox + x) * 4,
                               pixels + (((size_t)y * 4 + 2) * o->width + (size_t)x * 4 + 2) * 4, 4);
            }
        }
        if (o->frames) {
            char path[4096];
            snprintf(path, sizeof path, "%s/frame_%05u.png", o->frames, k);
            pp_image img = {o->width, o->height, 4, pixels};
            if (pp_image_write(path, &img, &d) != PP_OK) {
                fprintf(stderr, "puppet-view: %s\n", d.message);
                goto done;
            }
        }
        if (ff && fwrite(pixels, 1, (size_t)o->width * o->height * 4, ff) != (size_t)o->width * o->height * 4) {
            fprintf(stderr, "puppet-view: ffmpeg stopped taking frames\n");
            goto done;
        }
        t_out += now_s() - c;
        if (!o->quiet && isatty(1) && (k % 10 == 0 || k + 1 == frames)) {
            fprintf(stdout, "\rframe %u/%u", k + 1, frames);
            fflush(stdout);
        }
    }
    if (!o->quiet && isatty(1)) fprintf(stdout, "\n");
    if (ff) {
        int st = pclose(ff);
        ff = NULL;
        if (st != 0) {
            fprintf(stderr, "puppet-view: ffmpeg failed (status %d)\n", st);
            goto done;
        }
        if (rename(video_tmp, o->video) != 0) {
            fprintf(stderr, "puppet-view: %s: %s\n", o->video, strerror(errno));
            goto done;
        }
        video_tmp[0] = '\0';
    }
    if (strip.pixels && pp_image_write(o->strip, &strip, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        goto done;
    }
    double wall = now_s() - wall0;
    if (!o->quiet) {
        char gl[256];
        if (o->bench) {
            printf("puppet-view bench: %u frames at %ux%u on %s\n", frames, o->width, o->height,
                   pp_view_gl_description(gl, sizeof gl));
            const double busy = t_update + t_render + t_read;
            printf("  runtime update   %8.3f ms/frame  (%4.1f%%)\n", t_update / frames * 1e3, 100.0 * t_update / busy);
            printf("  render (GL)      %8.3f ms/frame  (%4.1f%%)\n", t_render / frames * 1e3, 100.0 * t_render / busy);
            printf("  readback         %8.3f ms/frame  (%4.1f%%)\n", t_read / frames * 1e3, 100.0 * t_read / busy);
            printf("  output (png/ffmpeg/strip) %6.3f ms/frame\n", t_out / frames * 1e3);
            printf("  frames per second: %.1f (update + render + readback), %.1f (wall, with output)\n",
                   frames / busy, frames / wall);
        }
        if (o->frames) printf("frames: %s/frame_00000.png .. frame_%05u.png\n", o->frames, frames - 1);
        if (o->video) printf("video: %s\n", o->video);
        if (o->strip) printf("contact strip: %s\n", o->strip);
    }
    pp_view_logic_free(&logic);
    rc = 0;
done:
    if (ff) pclose(ff);
    if (video_tmp[0]) remove(video_tmp);
    free(strip.pixels);
    free(pixels);
    pp_view_renderer_destroy(ren);
    pp_view_egl_destroy(egl);
#if defined(PP_VIEW_HAVE_CHARACTER)
    if (have_trace) pp_trace_free(&trace);
#endif
    return rc;
}

/* ---- the phone bridge (issue 12) ------------------------------------------------------
 * Kept apart from the rest: the server (tools/phone/pp_phone_server.h) turns the phones'
 * streams into one checked, interpolated pose; every runtime step (PP_PHONE_RECORD_DT)
 * that pose goes through the recorder (tools/phone/pp_phone_record.h), which hands the
 * runtime exactly what puppet-run computes from the recorded trace. Before any phone
 * pose, and whenever the server has none, the last pose is held with the touch up. */

#if defined(PP_VIEW_HAVE_PHONE)
typedef struct phone_bridge {
    pp_phone_server *server;
    pp_phone_record rec;
    pp_phone_sample last;      /* the last pose from the server (or the rest pose) */
    pp_phone_hud hud;
    char hud_line[256];
    FILE *frames;              /* --phone-frames (to a .part file, renamed at the end) */
    char frames_tmp[4200];
    bool record_failed;
    bool have_clock;
    double clock;              /* the steps' own clock: 1/64 s apart, slewed towards the wall */
} phone_bridge;

static volatile sig_atomic_t g_phone_stop = 0;
static void on_phone_signal(int sig) {
    (void)sig;
    g_phone_stop = 1;
}

static pp_result phone_bridge_open(phone_bridge *b, const options *o, pp_diag *d) {
    memset(b, 0, sizeof *b);
    pp_phone_record_init(&b->rec);
    /* the traces' rest pose: 1.2 m up, 1 m behind the character, looking along +Z */
    b->last.position = pp_v3(0.0f, 1.2f, -1.0f);
    b->last.orientation = (pp_quat){0.0f, 1.0f, 0.0f, 0.0f};
    pp_phone_server_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.listen_or_null = o->listen;
    sd.cert_path = o->cert;
    sd.key_path = o->key;
    sd.web_dir = o->web ? o->web : PP_PHONE_WEB_DIR;
    sd.site_dir_or_null = o->site;
#if defined(PP_PHONE_SITE_DIR)
    if (!o->site && access(PP_PHONE_SITE_DIR "/index.html", R_OK) == 0) sd.site_dir_or_null = PP_PHONE_SITE_DIR;
#endif
    sd.controllers = o->controllers;
    sd.quiet = o->quiet;
    sd.no_qr = o->no_qr;
    pp_result r = pp_phone_server_create(&sd, &b->server, d);
    if (r != PP_OK) return r;
    if (o->phone_frames) {
        snprintf(b->frames_tmp, sizeof b->frames_tmp, "%s.part", o->phone_frames);
        b->frames = fopen(b->frames_tmp, "w");
        if (!b->frames) return pp_diag_set(d, PP_ERR_IO, NULL, 0, 0, "--phone-frames %s: %s", o->phone_frames, strerror(errno));
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_phone_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return PP_OK;
}

/* The sample for the next runtime step (time = steps / 64 s). */
static void phone_bridge_sample(phone_bridge *b, double now, pp_phone_sample *out) {
    /* The timeline is read at uniform times, one step apart: reading it at the wall time
     * of each step (which wakes up within a millisecond or so) would add that scatter to
     * the stick (1 ms at 1.4 m/s is 1.4 mm, a jerk of ~1000 m/s^3 at 64 Hz). */
    if (!b->have_clock || fabs(b->clock + PP_PHONE_RECORD_DT - now) > 0.1) b->clock = now;
    else b->clock += PP_PHONE_RECORD_DT + 0.05 * (now - b->clock - PP_PHONE_RECORD_DT); /* follows the wall */
    b->have_clock = true;
    pp_phone_sample s;
    if (pp_phone_server_step(b->server, b->clock, &s, &b->hud)) b->last = s;
    else b->last.touch = false;
    pp_phone_hud_format(&b->hud, b->hud_line, sizeof b->hud_line);
    pp_diag d;
    memset(&d, 0, sizeof d);
    /* the server only hands out finite, in-range poses, so this cannot fail but on OOM
     * (then the trace is lost, the live session goes on) */
    if (pp_phone_record_step(&b->rec, &b->last, out, &d) != PP_OK && !b->record_failed) {
        b->record_failed = true;
        fprintf(stderr, "puppet-view: %s\n", d.message);
    }
}

static void json_f(FILE *f, float v) {
    if (isfinite(v)) fprintf(f, "%.6g", (double)v);
    else fputs("null", f);
}

/* One frame in puppet-run --out's format for the keys the viewer knows. */
static void phone_bridge_frame(phone_bridge *b, const pp_phone_sample *s, const pp_view_scene_frame *f) {
    pp_phone_server_set_character(b->server, f->state, f->held);
    if (!b->frames) return;
    FILE *o = b->frames;
    fprintf(o, "{\"t\":%.6f,\"state\":\"%s\",\"held\":%s,\"p\":[", s->time, f->state ? f->state : "",
            f->held ? "true" : "false");
    for (uint32_t i = 0; i < f->p_dim && i < 3; ++i) {
        if (i) fputc(',', o);
        json_f(o, f->p[i]);
    }
    fputs("],\"u\":[", o);
    json_f(o, f->u[0]);
    fputc(',', o);
    json_f(o, f->u[1]);
    fputs("],\"u_proj\":[", o);
    json_f(o, f->u_projected[0]);
    fputc(',', o);
    json_f(o, f->u_projected[1]);
    fputs("],\"speed_factor\":", o);
    json_f(o, f->speed_factor);
    fprintf(o, ",\"phone\":[%.9g,%.9g,%.9g],\"touch\":%d,\"mode\":\"%s\",\"latency_ms\":%.2f,\"joints\":[",
            (double)s->position.x, (double)s->position.y, (double)s->position.z, s->touch ? 1 : 0,
            b->hud.active_slot >= 0 ? pp_phone_mode_name(b->hud.mode) : "-", b->hud.latency_ms);
    for (uint32_t j = 0; j < f->joint_count; ++j) {
        pp_vec3 p = pp_mat4_translation(&f->world[j]);
        fputs(j ? ",[" : "[", o);
        json_f(o, p.x);
        fputc(',', o);
        json_f(o, p.y);
        fputc(',', o);
        json_f(o, p.z);
        fputc(']', o);
    }
    fputs("]}\n", o);
}

/* Writes the session trace to path (the whole session: puppet-run replays it from the
 * character's start). */
static void phone_bridge_write_trace(phone_bridge *b, const char *path, bool quiet, char *msg, size_t msg_cap) {
    char *text = pp_phone_record_text(&b->rec);
    pp_diag d;
    memset(&d, 0, sizeof d);
    if (!text) snprintf(msg, msg_cap, "nothing recorded");
    else if (pp_view_trace_write(path, text, &d) == PP_OK)
        snprintf(msg, msg_cap, "recorded %llu steps to %s (puppet-run --dt 0.015625)", (unsigned long long)b->rec.steps,
                 path);
    else snprintf(msg, msg_cap, "%s", d.message);
    free(text);
    if (!quiet) printf("phone: %s\n", msg);
}

static int phone_bridge_close(phone_bridge *b, const options *o) {
    int rc = 0;
    char msg[1024];
    if (o->record && b->server) phone_bridge_write_trace(b, o->record, o->quiet, msg, sizeof msg);
    if (b->frames) {
        bool ok = fclose(b->frames) == 0;
        b->frames = NULL;
        if (ok && rename(b->frames_tmp, o->phone_frames) == 0) b->frames_tmp[0] = '\0';
        else {
            fprintf(stderr, "puppet-view: --phone-frames %s: %s\n", o->phone_frames, strerror(errno));
            rc = 1;
        }
    }
    if (b->frames_tmp[0]) remove(b->frames_tmp);
    if (b->server) {
        pp_phone_server_counters c;
        pp_phone_server_get_counters(b->server, &c);
        char json[2048];
        pp_phone_counters_json(&c, json, sizeof json);
        if (!o->quiet) printf("phone-counters: %s\n", json);
        if (o->phone_stats) {
            FILE *f = fopen(o->phone_stats, "w");
            if (!f || fprintf(f, "%s\n", json) < 0 || fclose(f) != 0) {
                fprintf(stderr, "puppet-view: --phone-stats %s: %s\n", o->phone_stats, strerror(errno));
                rc = 1;
            }
        }
    }
    pp_phone_server_destroy(b->server);
    pp_phone_record_free(&b->rec);
    return rc;
}

/* No window: serve, step the character at 1/64 s on the wall clock, for --phone-seconds. */
static int run_phone_headless(const options *o, pp_view_scene *scene) {
    pp_diag d;
    memset(&d, 0, sizeof d);
    phone_bridge b;
    if (phone_bridge_open(&b, o, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        phone_bridge_close(&b, o);
        return 1;
    }
    const double dt = PP_PHONE_RECORD_DT, start = now_s();
    double next = start;
    int rc = 0;
    while (!g_phone_stop && (o->phone_seconds <= 0.0 || now_s() - start < o->phone_seconds)) {
        for (double t = now_s(); t < next; t = now_s()) {
            pp_phone_server_service(b.server, 0);
            const double left = next - now_s();
            if (left > 0.0) {
                struct timespec ts = {0, (long)((left < 0.001 ? left : 0.001) * 1e9)};
                nanosleep(&ts, NULL);
            }
        }
        pp_phone_server_service(b.server, 0);
        next += dt;
        if (now_s() - next > 0.25) next = now_s(); /* fell far behind (suspended): no burst */
        pp_phone_sample s;
        phone_bridge_sample(&b, now_s(), &s);
        pp_view_scene_frame f;
        if (pp_view_scene_update(scene, &s, (float)dt, &f, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: t = %.4f s: %s\n", s.time, d.message);
            rc = 1;
            break;
        }
        phone_bridge_frame(&b, &s, &f);
    }
    if (phone_bridge_close(&b, o) != 0) rc = 1;
    return rc;
}
#endif

/* ---- desktop ------------------------------------------------------------------------- */

#if defined(PP_VIEW_HAVE_GLFW)
typedef struct desk {
    double last_x, last_y;
    bool have_cursor, captured;
    float scroll;
    bool toggle_record, toggle_help;
} desk;

static void on_scroll(GLFWwindow *w, double dx, double dy) {
    (void)dx;
    desk *k = (desk *)glfwGetWindowUserPointer(w);
    k->scroll += (float)dy;
}

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods) {
    (void)scancode;
    (void)mods;
    desk *k = (desk *)glfwGetWindowUserPointer(w);
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_R) k->toggle_record = true;
    if (key == GLFW_KEY_H) k->toggle_help = true;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (key == GLFW_KEY_TAB) {
        k->captured = !k->captured;
        glfwSetInputMode(w, GLFW_CURSOR, k->captured ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
    }
}

static int run_desktop(const options *o, pp_view_scene *scene) {
    if (!glfwInit()) {
        fprintf(stderr, "puppet-view: cannot open a window (GLFW init failed: no display?); use --frames DIR for headless\n");
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow *win = glfwCreateWindow((int)o->width, (int)o->height, "puppet-view", NULL, NULL);
    if (!win) {
        glfwTerminate();
        fprintf(stderr, "puppet-view: cannot create a GL 3.3 core window; use --frames DIR for headless\n");
        return 1;
    }
    glfwMakeContextCurrent(win);
    glfwSwapInterval(1);
    desk k;
    memset(&k, 0, sizeof k);
    glfwSetWindowUserPointer(win, &k);
    glfwSetScrollCallback(win, on_scroll);
    glfwSetKeyCallback(win, on_key);
    pp_diag d;
    memset(&d, 0, sizeof d);
    pp_view_renderer *ren = NULL;
    int rc = 1;
#if defined(PP_VIEW_HAVE_PHONE)
    phone_bridge phone;
    memset(&phone, 0, sizeof phone);
#endif
#if defined(PP_VIEW_HAVE_CHARACTER)
    pp_trace trace;
    memset(&trace, 0, sizeof trace);
    bool have_trace = false;
#endif
    if (pp_view_renderer_create(o->width, o->height, scene, &ren, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        goto done;
    }
    pp_view_renderer_set_snowball(ren, &g_snowball);
    pp_view_logic logic;
    pp_view_logic_desc ld;
    memset(&ld, 0, sizeof ld);
    /* a step back from where the traces hold the phone, looking down at the puppet */
    const pp_view_framing framing = scene_framing(scene);
    ld.position = pp_v3(0.0f, 1.3f * framing.scale, -1.9f * framing.scale);
    ld.yaw = PP_PI;
    ld.pitch = -0.42f;
    pp_view_logic_init(&logic, &ld);
    pp_view_skate skate;
    pp_view_skate_init(&skate, 1.0f);
    /* fixed runtime step: 1/fps, split so that no step exceeds MAX_STEP_S (see run_headless) */
    const double frame_dt = 1.0 / (double)o->fps;
    float dt = (float)(frame_dt / ceil(frame_dt / MAX_STEP_S - 1e-9));
#if defined(PP_VIEW_HAVE_PHONE)
    if (o->phone) {
        dt = (float)PP_PHONE_RECORD_DT; /* the recorder's step: exact replay */
        if (phone_bridge_open(&phone, o, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: %s\n", d.message);
            goto done;
        }
    }
#endif
#if defined(PP_VIEW_HAVE_CHARACTER)
    /* --trace on the desktop: replay it (looping), the camera is the recorded phone. */
    uint64_t replay_step = 0;
    if (o->trace) {
        if (pp_trace_load_file(o->trace, NULL, &trace, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: %s\n", d.message);
            goto done;
        }
        have_trace = true;
    }
#endif
    double acc = 0.0, last = now_s(), last_poll = last;
    float frame_ms = 0.0f, update_ms = 0.0f;
    pp_view_scene_frame f;
    memset(&f, 0, sizeof f);
    bool have_frame = false;
    char hud[2048], msg[1024] = "";
    pp_vec3 smooth = pp_v3(0, 0, 0);
    /* --window --frame-count N: exactly one fixed step per drawn frame, then exit */
    const uint32_t bounded = o->window ? o->frame_count : 0;
    uint32_t drawn = 0;
    while (!glfwWindowShouldClose(win) && (!bounded || drawn < bounded)) {
        glfwPollEvents();
#if defined(PP_VIEW_HAVE_PHONE)
        if (phone.server) pp_phone_server_service(phone.server, 0);
#endif
        double t = now_s();
        frame_ms = (float)((t - last) * 1e3);
        acc += t - last;
        last = t;
        if (acc > 0.25) acc = 0.25;
        if (bounded) acc = frame_dt + 0.5 * (double)dt;   /* exactly the steps of one frame */
        double cx, cy;
        glfwGetCursorPos(win, &cx, &cy);
        float mdx = k.have_cursor ? (float)(cx - k.last_x) : 0.0f, mdy = k.have_cursor ? (float)(cy - k.last_y) : 0.0f;
        k.last_x = cx;
        k.last_y = cy;
        k.have_cursor = true;
        bool look = k.captured || glfwGetMouseButton(win, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        /* fixed steps: the character and the recorded trace run at 1/fps */
        while (acc >= dt) {
            acc -= dt;
            pp_view_input in;
            memset(&in, 0, sizeof in);
            if (look) {
                in.mouse_dx = mdx;
                in.mouse_dy = mdy;
                mdx = mdy = 0.0f;
            }
            static const int keys[6] = {GLFW_KEY_W, GLFW_KEY_A, GLFW_KEY_S, GLFW_KEY_D, GLFW_KEY_Q, GLFW_KEY_E};
            for (int i = 0; i < 6; ++i)
                if (glfwGetKey(win, keys[i]) == GLFW_PRESS) in.keys_down |= 1u << i;
            if (glfwGetKey(win, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS) in.keys_down |= PP_VIEW_KEY_SHIFT;
            in.left_button = glfwGetMouseButton(win, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
            in.scroll = k.scroll;
            k.scroll = 0.0f;
            in.toggle_record = k.toggle_record;
            in.toggle_help = k.toggle_help;
            k.toggle_record = k.toggle_help = false;
            bool was_recording = logic.recording;
            pp_phone_sample s;
            if (pp_view_logic_step(&logic, &in, dt, &s) == PP_ERR_OUT_OF_MEMORY)
                snprintf(msg, sizeof msg, "recording stopped: out of memory");
#if defined(PP_VIEW_HAVE_CHARACTER)
            if (have_trace) {
                const double t0 = pp_trace_start(&trace), span = pp_trace_end(&trace) - t0;
                double tt = (double)replay_step * dt;
                if (tt > span) {
                    replay_step = 0;
                    tt = 0.0;
                }
                pp_trace_sample_at(&trace, t0 + tt, &s);
                /* character time must keep increasing across loops */
                s.time = logic.time;
                pp_view_logic_set_phone(&logic, &s);
                logic.time = s.time;
                ++replay_step;
            }
#endif
#if defined(PP_VIEW_HAVE_PHONE)
            if (phone.server) {
                phone_bridge_sample(&phone, now_s(), &s);
                if (was_recording && !logic.recording) { /* R in phone mode: the session so far */
                    uint32_t n_ignored = 0;
                    free(pp_view_logic_record_stop(&logic, &n_ignored));
                    phone_bridge_write_trace(&phone, o->record ? o->record : "puppet-view.trace", o->quiet, msg,
                                             sizeof msg);
                }
            }
#endif
            if (was_recording && !logic.recording) {
                uint32_t n = 0;
                char *text = pp_view_logic_record_stop(&logic, &n);
                const char *path = o->record ? o->record : "puppet-view.trace";
                if (text && pp_view_trace_write(path, text, &d) == PP_OK)
                    snprintf(msg, sizeof msg, "recorded %u samples to %s", n, path);
                else if (text)
                    snprintf(msg, sizeof msg, "%s", d.message);
                free(text);
            }
            double a = now_s();
            const pp_phone_sample sp = puppet_sample(&s);
            if (pp_view_scene_update(scene, &sp, dt, &f, &d) != PP_OK) snprintf(msg, sizeof msg, "%s", d.message);
            else have_frame = true;
            if (have_frame) world_frame(&s, f.held, dt, NULL);
#if defined(PP_VIEW_HAVE_PHONE)
            if (phone.server && have_frame) phone_bridge_frame(&phone, &s, &f);
#endif
            update_ms = (float)((now_s() - a) * 1e3);
            pp_view_skate_add(&skate, f.feet, f.foot_contact, f.foot_count, dt);
        }
        if (t - last_poll > 0.5) {
            last_poll = t;
            const char *err = NULL;
            if (pp_view_scene_poll_reload(scene, &err)) {
                const char *w = pp_view_scene_sm_warnings(scene);
                if (err && err[0]) snprintf(msg, sizeof msg, "%s", err);
                else snprintf(msg, sizeof msg, "state machine reloaded%s%.*s", w[0] ? "; " : "", (int)strcspn(w, "\n"), w);
                if (!(err && err[0]) && w[0]) fprintf(stderr, "puppet-view: reloaded:\n%s", w);
            }
        }
        if (!have_frame && bounded) {
            fprintf(stderr, "puppet-view: %s\n", msg[0] ? msg : "the first update failed");
            goto done;
        }
        if (!have_frame) continue;
        pp_view_camera cam;
        if (o->follow) cam = pp_view_follow_camera(follow_root(f.root), &framing, &smooth, false);
        else {
            /* the desktop phone starts at the character's scale already (ld.position) */
            cam.eye = logic.position;
            cam.orientation = pp_view_logic_orientation(&logic);
            cam.fov_y = PP_PI / 3.0f;
        }
        pp_view_hud h;
        fill_hud(&h, &f, &skate, frame_ms, update_ms, logic.recording, msg);
        size_t hud_len = pp_view_hud_format(&h, hud, sizeof hud);
#if defined(PP_VIEW_HAVE_PHONE)
        /* the phone's line (controller, mode, rate, latency, drops) under the rest */
        if (phone.server && hud_len + 2 < sizeof hud)
            snprintf(hud + hud_len, sizeof hud - hud_len, "\n%s", phone.hud_line);
#endif
        (void)hud_len;
        pp_view_draw draw;
        memset(&draw, 0, sizeof draw);
        draw.hide_hud = o->no_hud;
        draw.hud_text = hud;
        draw.help_text = logic.show_help ? pp_view_help_text() : NULL;
        draw.inset = true;
        draw.draw_phone = o->follow;
        world_frame(NULL, false, 0.0f, &draw);
#if defined(PP_VIEW_HAVE_PHONE)
        /* the pairing QR code while no phone is connected (the terminal shows it too) */
        if (phone.server && phone.hud.connected == 0) {
            draw.qr = pp_phone_server_qr(phone.server, &draw.qr_width);
            draw.qr_caption = pp_phone_server_url(phone.server);
        }
#endif
        pp_view_render_frame(ren, &cam, &f, &draw);
        int ww, wh;
        glfwGetFramebufferSize(win, &ww, &wh);
        pp_view_render_blit(ren, ww, wh);
        glfwSwapBuffers(win);
        ++drawn;
    }
    if (bounded && drawn < bounded) {
        fprintf(stderr, "puppet-view: the window closed after %u of %u frames\n", drawn, bounded);
        goto done;
    }
    if (bounded && !o->quiet) printf("window: drew %u frames (%ux%u)\n", drawn, o->width, o->height);
#if defined(PP_VIEW_HAVE_PHONE)
    if (logic.recording && phone.server) {
        uint32_t n = 0;
        free(pp_view_logic_record_stop(&logic, &n));
        if (!o->record) phone_bridge_write_trace(&phone, "puppet-view.trace", o->quiet, msg, sizeof msg);
    }
#endif
    if (logic.recording) {
        uint32_t n = 0;
        char *text = pp_view_logic_record_stop(&logic, &n);
        const char *path = o->record ? o->record : "puppet-view.trace";
        if (text && pp_view_trace_write(path, text, &d) == PP_OK && !o->quiet) printf("recorded %u samples to %s\n", n, path);
        free(text);
    }
    pp_view_logic_free(&logic);
    rc = 0;
done:
#if defined(PP_VIEW_HAVE_PHONE)
    if (o->phone && phone_bridge_close(&phone, o) != 0) rc = 1;
#endif
#if defined(PP_VIEW_HAVE_CHARACTER)
    if (have_trace) pp_trace_free(&trace);
#endif
    pp_view_renderer_destroy(ren);
    glfwDestroyWindow(win);
    glfwTerminate();
    return rc;
}
#endif

int main(int argc, char **argv) {
    options o;
    int pr = parse_args(argc, argv, &o);
    if (pr == 3) return 0;
    if (pr != 0) return pr;
    pp_view_scene_desc sd;
    memset(&sd, 0, sizeof sd);
    sd.pack_path = o.pack;
    sd.sm_path = o.sm;
    sd.clip = o.clip;
    sd.blend = o.blend;
    memcpy(sd.blend_p, o.p, sizeof sd.blend_p);
    sd.bone_meshes = o.bone_meshes;
    sd.no_textures = o.no_textures;
    pp_view_scene *scene = NULL;
    pp_diag d;
    memset(&d, 0, sizeof d);
    pp_scene *world_scene = NULL;
    if (o.scene) {
        if (pp_scene_load_file(o.scene, NULL, &world_scene, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: %s\n", d.message);
            return 1;
        }
        pp_view_world_init(&g_world, world_scene);
        g_have_world = true;
        sd.world = &g_world.world;
        if (world_scene->character_count > 0) {   /* the puppet where the scene puts its first character */
            sd.position = world_scene->characters[0].position;
            sd.yaw = world_scene->characters[0].yaw;
        }
#if defined(PP_VIEW_HAVE_SNOWMEN)
        /* the scene's snowman: complete stacks come alive (world slots from 1) */
        if (pp_view_world_load_snowman(&g_world, o.snowman_pack, 1, &d) != PP_OK) {
            fprintf(stderr, "puppet-view: %s\n", d.message);
            pp_scene_destroy(world_scene);
            return 1;
        }
#endif
    }
    if (pp_view_scene_create(&sd, &scene, &d) != PP_OK) {
        fprintf(stderr, "puppet-view: %s\n", d.message);
        return 1;
    }
    {
        /* dropped textures and the like: the picture is still drawn (flat colour) */
        const char *w = pp_view_scene_warnings(scene);
        for (const char *p = w; *p;) {
            size_t n = strcspn(p, "\n");
            fprintf(stderr, "puppet-view: warning: %s: %.*s\n", o.pack, (int)n, p);
            p += n;
            if (*p == '\n') ++p;
        }
        fputs(pp_view_scene_sm_warnings(scene), stderr);   /* "file:l:c: warning: ..." lines */
    }
    if (g_have_world) {
        /* the snowballs' baked LODs: the character's pack, else the snowman's */
        pp_diag sd2 = {0};
        pp_result sr = pp_view_snowball_load(pp_view_scene_pack(scene), &g_snowball, &sd2);
#if defined(PP_VIEW_HAVE_SNOWMEN)
        if (sr == PP_OK && g_snowball.lod_count == 0 && g_world.snow_pack)
            sr = pp_view_snowball_load(g_world.snow_pack, &g_snowball, &sd2);
#endif
        if (sr != PP_OK)
            fprintf(stderr, "puppet-view: warning: snowball LODs: %s; drawing the balls as wireframes\n", sd2.message);
        else if (g_snowball.lod_count == 0)
            fprintf(stderr, "puppet-view: warning: no pack with snowball LODs loaded; drawing the balls as wireframes\n");
    }
    int rc;
#if defined(PP_VIEW_HAVE_PHONE)
    if (o.phone && o.headless) rc = run_phone_headless(&o, scene);
    else
#else
    if (o.phone) {
        fprintf(stderr, "puppet-view: built without the phone bridge (libwebsockets, libqrencode, OpenSSL)\n");
        rc = 1;
    } else
#endif
    if (o.headless) rc = run_headless(&o, scene);
    else {
#if defined(PP_VIEW_HAVE_GLFW)
        rc = run_desktop(&o, scene);
#else
        fprintf(stderr, "puppet-view: built without GLFW; use --frames DIR\n");
        rc = 1;
#endif
    }
    pp_view_snowball_free(&g_snowball);
    pp_view_scene_destroy(scene);
    pp_view_world_free(&g_world);
    pp_scene_destroy(world_scene);
    return rc;
}
