/* puppet_sheet.c: puppet-sheet, contact sheets of a character's clips.
 *
 *   puppet-sheet content/puppet/puppet.glb -o out/sheets [--frames 8] [--clip walk] [--height 260]
 *
 * For every clip (or the one named): FRAMES poses side by side, seen from the
 * character's right (+Z forward points right), software rasterised: the skinned mesh
 * (base-colour texture at its UVs and / or vertex colours, Lambert), framed on the joints
 * and the skinned meshes over the shown frames, the skeleton's bones as lines over it (left side blue,
 * right side red), the ground line, the root's spot (grey tick) and feet in contact
 * (green bar on the ground under the foot, from the clip's extras.contacts; clips
 * without recorded contacts get a pale bar where a foot is at its bind height). Loops show
 * phases 0, 1/F, ..., (F-1)/F; other clips their first to last frame. One PNG per clip,
 * DIR/<clip>.png, written through OpenImageIO (pp_image_write, atomic).
 * --include-meshes A,B / --exclude-meshes A,B: draw only / all but the named meshes (the
 * importer's names, as in a bake manifest's meshes: include / exclude); a name that matches
 * no mesh exits 2 with the list of names.
 */
#include "pp_gltf_write.h"
#include "pp_image.h"
#include "pp_import.h"
#include "pp_pose.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_J 256
#define MAX_CONTACTS 8

typedef struct canvas {
    uint32_t w, h;
    uint8_t *rgb;
    float *depth;
} canvas;

typedef struct view {
    float scale;      /* px per metre */
    float ox, oy;     /* pixel of the model origin */
    int front;        /* 0: side view from the right (+Z to the right); 1: front view (+X to the right) */
} view;

static void put(canvas *cv, int x, int y, const uint8_t c[3]) {
    if (x < 0 || y < 0 || (uint32_t)x >= cv->w || (uint32_t)y >= cv->h) return;
    uint8_t *p = cv->rgb + ((size_t)y * cv->w + (size_t)x) * 3;
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

static void line(canvas *cv, float x0, float y0, float x1, float y1, float width, const uint8_t c[3]) {
    float dx = x1 - x0, dy = y1 - y0;
    float len = sqrtf(dx * dx + dy * dy);
    int steps = (int)(len * 2.0f) + 1;
    int r = (int)(width * 0.5f);
    for (int i = 0; i <= steps; ++i) {
        float t = (float)i / (float)steps;
        int x = (int)lrintf(x0 + dx * t), y = (int)lrintf(y0 + dy * t);
        for (int oy = -r; oy <= r; ++oy)
            for (int ox = -r; ox <= r; ++ox)
                if (ox * ox + oy * oy <= r * r + r) put(cv, x + ox, y + oy, c);
    }
}

static void disc(canvas *cv, float cx, float cy, float rad, const uint8_t c[3]) {
    for (int y = (int)(cy - rad) - 1; y <= (int)(cy + rad) + 1; ++y)
        for (int x = (int)(cx - rad) - 1; x <= (int)(cx + rad) + 1; ++x)
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= rad * rad) put(cv, x, y, c);
}

static void project(const view *v, pp_vec3 p, float *x, float *y) {
    *x = v->ox + (v->front ? p.x : p.z) * v->scale;
    *y = v->oy - p.y * v->scale;
}
static float depth_of(const view *v, pp_vec3 p) { return v->front ? -p.z : p.x; }

static pp_vec3 skin_point(const pp_mesh *m, uint32_t i, const pp_mat4 *skin) {
    pp_vec3 p = pp_v3(m->positions[i * 3], m->positions[i * 3 + 1], m->positions[i * 3 + 2]);
    if (!(m->joints && m->weights)) return p;
    pp_vec3 sp = pp_v3(0, 0, 0);
    for (int k = 0; k < 4; ++k) {
        float w = m->weights[i * 4 + k];
        if (w != 0.0f) sp = pp_v3_add(sp, pp_v3_scale(pp_mat4_point(&skin[m->joints[i * 4 + k]], p), w));
    }
    return sp;
}

/* Base colour of a texture at (u, v), nearest texel, repeating (glTF: v = 0 is the top row). */
static void sample_texture(const pp_image *t, float u, float v, float out[3]) {
    float fu = u - floorf(u), fv = v - floorf(v);
    uint32_t x = (uint32_t)(fu * (float)t->width), y = (uint32_t)(fv * (float)t->height);
    if (x >= t->width) x = t->width - 1;
    if (y >= t->height) y = t->height - 1;
    const uint8_t *px = t->pixels + ((size_t)y * t->width + x) * t->channels;
    for (int k = 0; k < 3; ++k) out[k] = (float)px[t->channels >= 3 ? k : 0];
}

/* Skinned mesh, z-buffered: depth is x (the camera sits at -X looking +X). Base colour:
 * the texture at the mesh's UVs (times the vertex colours when it has them), else the
 * vertex colours, else grey. */
static void draw_mesh(canvas *cv, const view *v, const pp_mesh *m, const uint8_t *colors, const pp_image *tex,
                      const pp_mat4 *skin) {
    if (tex && (!m->uvs || !tex->pixels || tex->width == 0 || tex->height == 0 || tex->channels == 0)) tex = NULL;
    float *sx = malloc(sizeof(float) * m->vertex_count * 3);
    float *shade = malloc(sizeof(float) * m->vertex_count);
    if (!sx || !shade) {
        free(sx);
        free(shade);
        return;
    }
    const pp_vec3 light = v->front ? pp_v3_normalize(pp_v3(0.4f, 0.7f, 0.6f)) : pp_v3_normalize(pp_v3(-0.6f, 0.7f, 0.4f));
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        pp_vec3 p = pp_v3(m->positions[i * 3], m->positions[i * 3 + 1], m->positions[i * 3 + 2]);
        pp_vec3 n = m->normals ? pp_v3(m->normals[i * 3], m->normals[i * 3 + 1], m->normals[i * 3 + 2]) : pp_v3(0, 1, 0);
        pp_vec3 sp = pp_v3(0, 0, 0), sn = pp_v3(0, 0, 0);
        if (m->joints && m->weights) {
            for (int k = 0; k < 4; ++k) {
                float w = m->weights[i * 4 + k];
                if (w == 0.0f) continue;
                const pp_mat4 *s = &skin[m->joints[i * 4 + k]];
                sp = pp_v3_add(sp, pp_v3_scale(pp_mat4_point(s, p), w));
                pp_vec3 rn = pp_v3(s->m[0] * n.x + s->m[4] * n.y + s->m[8] * n.z, s->m[1] * n.x + s->m[5] * n.y + s->m[9] * n.z,
                                   s->m[2] * n.x + s->m[6] * n.y + s->m[10] * n.z);
                sn = pp_v3_add(sn, pp_v3_scale(rn, w));
            }
        } else {
            sp = p;
            sn = n;
        }
        project(v, sp, &sx[i * 3], &sx[i * 3 + 1]);
        sx[i * 3 + 2] = depth_of(v, sp);
        float l = pp_v3_dot(pp_v3_normalize(sn), light);
        shade[i] = 0.45f + 0.55f * (l > 0.0f ? l : 0.0f);
    }
    for (uint32_t t = 0; t + 2 < m->index_count; t += 3) {
        const uint32_t a = m->indices[t], b = m->indices[t + 1], c = m->indices[t + 2];
        float x0 = sx[a * 3], y0 = sx[a * 3 + 1], x1 = sx[b * 3], y1 = sx[b * 3 + 1], x2 = sx[c * 3], y2 = sx[c * 3 + 1];
        float area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
        if (fabsf(area) < 1e-6f) continue;
        int minx = (int)floorf(fminf(x0, fminf(x1, x2))), maxx = (int)ceilf(fmaxf(x0, fmaxf(x1, x2)));
        int miny = (int)floorf(fminf(y0, fminf(y1, y2))), maxy = (int)ceilf(fmaxf(y0, fmaxf(y1, y2)));
        if (minx < 0) minx = 0;
        if (miny < 0) miny = 0;
        if (maxx >= (int)cv->w) maxx = (int)cv->w - 1;
        if (maxy >= (int)cv->h) maxy = (int)cv->h - 1;
        for (int y = miny; y <= maxy; ++y)
            for (int x = minx; x <= maxx; ++x) {
                float px = (float)x + 0.5f, py = (float)y + 0.5f;
                float w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) / area;
                float w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) / area;
                float w2 = 1.0f - w0 - w1;
                if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
                float d = w0 * sx[a * 3 + 2] + w1 * sx[b * 3 + 2] + w2 * sx[c * 3 + 2];
                size_t pi = (size_t)y * cv->w + (size_t)x;
                if (d >= cv->depth[pi]) continue;
                cv->depth[pi] = d;
                float s = w0 * shade[a] + w1 * shade[b] + w2 * shade[c];
                uint8_t col[3];
                float texel[3] = {255.0f, 255.0f, 255.0f};
                if (tex)
                    sample_texture(tex, w0 * m->uvs[a * 2] + w1 * m->uvs[b * 2] + w2 * m->uvs[c * 2],
                                   w0 * m->uvs[a * 2 + 1] + w1 * m->uvs[b * 2 + 1] + w2 * m->uvs[c * 2 + 1], texel);
                for (int k = 0; k < 3; ++k) {
                    float base = colors ? (w0 * colors[a * 4 + k] + w1 * colors[b * 4 + k] + w2 * colors[c * 4 + k]) : 200.0f;
                    if (tex) base = texel[k] * (colors ? base / 255.0f : 1.0f);
                    float val = base * s;
                    col[k] = (uint8_t)(val > 255.0f ? 255.0f : val);
                }
                put(cv, x, y, col);
            }
    }
    free(sx);
    free(shade);
}

typedef struct recorded { uint32_t count; int32_t joint[MAX_CONTACTS]; float start[MAX_CONTACTS], end[MAX_CONTACTS]; } recorded;

/* Parses the contacts our generator writes: "contacts":[{"end":E,"joint":"J","start":S},...]
 * (nlohmann orders keys alphabetically). */
static void parse_contacts(const char *json, const pp_skeleton *sk, recorded *out) {
    memset(out, 0, sizeof *out);
    const char *p = strstr(json, "\"contacts\":[");
    if (!p) return;
    p += strlen("\"contacts\":[");
    while (*p == '{' && out->count < MAX_CONTACTS) {
        const char *end = strchr(p, '}');
        if (!end) return;
        char obj[256];
        size_t n = (size_t)(end - p) < sizeof obj - 1 ? (size_t)(end - p) : sizeof obj - 1;
        memcpy(obj, p, n);
        obj[n] = '\0';
        const char *e = strstr(obj, "\"end\":"), *s = strstr(obj, "\"start\":"), *j = strstr(obj, "\"joint\":\"");
        if (e && s && j) {
            char name[64];
            j += strlen("\"joint\":\"");
            size_t k = 0;
            while (j[k] && j[k] != '"' && k < sizeof name - 1) name[k] = j[k], ++k;
            name[k] = '\0';
            out->joint[out->count] = pp_skeleton_find_joint(sk, name);
            out->start[out->count] = strtof(s + 8, NULL);
            out->end[out->count] = strtof(e + 6, NULL);
            if (out->joint[out->count] >= 0) out->count++;
        }
        p = end + 1;
        if (*p == ',') ++p;
    }
}

static int side_of(const char *name) {
    size_t n = strlen(name);
    if (n >= 2 && name[n - 2] == '_' && (name[n - 1] == 'l' || name[n - 1] == 'L')) return 1;
    if (n >= 2 && name[n - 2] == '_' && (name[n - 1] == 'r' || name[n - 1] == 'R')) return 2;
    if (strstr(name, "Left") || strstr(name, "left")) return 1;
    if (strstr(name, "Right") || strstr(name, "right")) return 2;
    return 0;
}

/* Comma list membership ("a,b,c"). */
static int in_list(const char *list, const char *name) {
    if (!list || !name) return 0;
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        size_t k = strcspn(p, ",");
        if (k == n && strncmp(p, name, n) == 0) return 1;
        p += k;
        if (*p == ',') ++p;
    }
    return 0;
}

/* Which meshes are drawn (--include-meshes / --exclude-meshes). */
static const char *g_include, *g_exclude;
static int mesh_drawn(const pp_mesh *m) {
    if (g_include) return in_list(g_include, m->name);
    if (g_exclude) return !in_list(g_exclude, m->name);
    return 1;
}

static int render_clip(const pp_imported *imp, const uint8_t *colors0, const pp_clip *clip, const recorded *rec,
                       uint32_t frames, uint32_t panel_h, int front, const char *path, pp_diag *diag) {
    const pp_skeleton *sk = &imp->skeleton;
    const uint32_t jc = sk->joint_count;
    const uint32_t panel_w = panel_h * 3 / 4;
    canvas cv = {panel_w * frames, panel_h, NULL, NULL};
    cv.rgb = malloc((size_t)cv.w * cv.h * 3);
    cv.depth = malloc(sizeof(float) * (size_t)cv.w * cv.h);
    pp_transform *local = malloc(sizeof(pp_transform) * jc);
    pp_mat4 *model = malloc(sizeof(pp_mat4) * jc), *skin = malloc(sizeof(pp_mat4) * jc);
    if (!cv.rgb || !cv.depth || !local || !model || !skin) {
        free(cv.rgb), free(cv.depth), free(local), free(model), free(skin);
        pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
        return 1;
    }
    for (size_t i = 0; i < (size_t)cv.w * cv.h; ++i) {
        uint32_t x = (uint32_t)(i % cv.w);
        int alt = (x / panel_w) % 2;
        cv.rgb[i * 3] = alt ? 236 : 244;
        cv.rgb[i * 3 + 1] = alt ? 238 : 245;
        cv.rgb[i * 3 + 2] = alt ? 242 : 248;
        cv.depth[i] = INFINITY;
    }
    const uint8_t ground[3] = {90, 90, 90}, tick[3] = {150, 150, 150}, contact[3] = {20, 170, 60};
    const uint8_t bone_c[3][3] = {{40, 40, 40}, {20, 70, 200}, {200, 40, 30}};
    const int loop = (clip->flags & PP_CLIP_LOOP) != 0;
    /* one framing for the whole sheet: the joints' extent over the shown frames + margin */
    float zlo = -0.25f, zhi = 0.25f, yhi = 1.0f;
    for (int pass = 0; pass < 2; ++pass)
        for (uint32_t f = 0; f < frames; ++f) {
            float ratio = loop ? (float)f / (float)frames : (frames > 1 ? (float)f / (float)(frames - 1) : 0.0f);
            pp_sample_job sj = {clip, ratio, local, jc};
            pp_local_to_model_job lj = {sk, local, model, jc, NULL};
            pp_skinning_job kj = {sk, model, skin, jc};
            if (pp_sample_run(&sj) != PP_OK || pp_local_to_model_run(&lj) != PP_OK || pp_skinning_run(&kj) != PP_OK) {
                pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "clip '%s': sampling failed", clip->name);
                free(cv.rgb), free(cv.depth), free(local), free(model), free(skin);
                return 1;
            }
            if (pass == 0) {
                for (uint32_t j = 0; j < jc; ++j) {
                    pp_vec3 p = pp_mat4_translation(&model[j]);
                    float h = front ? p.x : p.z;
                    zlo = fminf(zlo, h - 0.15f);
                    zhi = fmaxf(zhi, h + 0.15f);
                    yhi = fmaxf(yhi, p.y + 0.15f);
                }
                /* and the skinned meshes: a helmet, a raised sword or a 2 m character stay
                 * inside the panel (the puppet's mesh is inside the joints' margin) */
                for (uint32_t mi = 0; mi < imp->mesh_count; ++mi) {
                    const pp_mesh *m = &imp->meshes[mi];
                    if (!mesh_drawn(m)) continue;
                    for (uint32_t i = 0; i < m->vertex_count; ++i) {
                        pp_vec3 p = skin_point(m, i, skin);
                        float h = front ? p.x : p.z;
                        if (!isfinite(h) || !isfinite(p.y)) continue;
                        zlo = fminf(zlo, h);
                        zhi = fmaxf(zhi, h);
                        yhi = fmaxf(yhi, p.y);
                    }
                }
                continue;
            }
            const float sc = fminf((float)panel_h * 0.82f / yhi, (float)panel_w * 0.96f / (zhi - zlo));
            view v = {sc, (float)(f * panel_w) + (float)panel_w * 0.5f - 0.5f * (zlo + zhi) * sc, (float)panel_h * 0.9f, front};
        /* the ground and the root's spot */
        line(&cv, (float)(f * panel_w) + 4.0f, v.oy, (float)((f + 1) * panel_w) - 4.0f, v.oy, 2.0f, ground);
        line(&cv, v.ox, v.oy + 3.0f, v.ox, v.oy + 10.0f, 2.0f, tick);
        for (uint32_t mi = 0; mi < imp->mesh_count; ++mi) {
            const pp_mesh *m = &imp->meshes[mi];
            if (!mesh_drawn(m)) continue;
            const pp_image *tex = m->texture >= 0 && (uint32_t)m->texture < imp->texture_count ? &imp->textures[m->texture] : NULL;
            draw_mesh(&cv, &v, m, m->colors ? m->colors : (mi == 0 ? colors0 : NULL), tex, skin);
        }
        for (uint32_t j = 0; j < jc; ++j) {
            if (sk->parents[j] < 0 || sk->parents[sk->parents[j]] < 0) continue; /* not the root's own bone */
            float x0, y0, x1, y1;
            project(&v, pp_mat4_translation(&model[sk->parents[j]]), &x0, &y0);
            project(&v, pp_mat4_translation(&model[j]), &x1, &y1);
            line(&cv, x0, y0, x1, y1, 2.0f, bone_c[side_of(sk->joint_names[j])]);
        }
        for (uint32_t j = 0; j < jc; ++j) {
            float x, y;
            project(&v, pp_mat4_translation(&model[j]), &x, &y);
            disc(&cv, x, y, 2.5f, bone_c[side_of(sk->joint_names[j])]);
        }
        for (uint32_t c = 0; c < rec->count; ++c) {
            pp_contact ct = {(uint32_t)rec->joint[c], rec->start[c], rec->end[c]};
            int on = (ct.start == 0.0f && ct.end >= 1.0f) || pp_contact_active(&ct, ratio);
            if (!on) continue;
            float x, y;
            project(&v, pp_mat4_translation(&model[rec->joint[c]]), &x, &y);
            line(&cv, x - 14.0f, v.oy + 4.0f, x + 14.0f, v.oy + 4.0f, 5.0f, contact);
            disc(&cv, x, y, 4.5f, contact);
        }
        /* no recorded contacts (get_up, mid_jump): mark feet at their bind height as planted */
        for (uint32_t j = 0; rec->count == 0 && j < jc; ++j) {
            if (!strstr(sk->joint_names[j], "foot") && !strstr(sk->joint_names[j], "Foot")) continue;
            float bind_y = sk->inverse_bind ? -sk->inverse_bind[j].m[13] : 0.06f;
            pp_vec3 p = pp_mat4_translation(&model[j]);
            if (p.y > bind_y + 0.015f) continue;
            float x, y;
            project(&v, p, &x, &y);
            const uint8_t soft[3] = {110, 200, 130};
            line(&cv, x - 14.0f, v.oy + 4.0f, x + 14.0f, v.oy + 4.0f, 5.0f, soft);
        }
        /* phase ticks along the top: f + 1 marks */
        for (uint32_t k = 0; k <= f; ++k) disc(&cv, (float)(f * panel_w) + 8.0f + 7.0f * (float)k, 8.0f, 2.5f, tick);
        }
    pp_image img = {cv.w, cv.h, 3, cv.rgb};
    pp_result r = pp_image_write(path, &img, diag);
    free(cv.rgb), free(cv.depth), free(local), free(model), free(skin);
    return r == PP_OK ? 0 : 1;
}

static void usage(FILE *f) {
    fprintf(f, "usage: puppet-sheet CHARACTER.glb -o DIR [--frames N] [--clip NAME] [--height PX] [--front]\n"
               "                    [--include-meshes A,B,... | --exclude-meshes A,B,...]\n"
               "       puppet-sheet --help | --version\n"
               "Renders one contact sheet per clip (DIR/<clip>.png): N poses side by side, side view,\n"
               "skinned mesh + skeleton, ground line, feet in contact marked green (extras.contacts).\n"
               "--front: seen from the front instead (the character's left on the right).\n"
               "--include-meshes / --exclude-meshes: draw only / all but these meshes (names as in a\n"
               "bake manifest's meshes: include / exclude).\n"
               "--frames N: poses per sheet, 1..32 (default 8); --height PX: 64..2048 (default 260);\n"
               "--clip NAME: only this clip.\n"
               "exit codes: 0 ok, 1 bad input (unreadable character, unknown clip), 2 usage error\n"
               "example: puppet-sheet content/puppet/puppet.glb -o build/sheets --frames 10\n");
}

int main(int argc, char **argv) {
    const char *in = NULL, *outdir = NULL, *only = NULL;
    long frames = 8, height = 260;
    int front = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--version")) {
            printf("puppet-sheet %s\n", PP_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--front")) {
            front = 1;
        } else if ((!strcmp(argv[i], "--include-meshes") || !strcmp(argv[i], "--exclude-meshes")) && i + 1 < argc) {
            if (!strcmp(argv[i], "--include-meshes")) g_include = argv[++i];
            else g_exclude = argv[++i];
            if (g_include && g_exclude) {
                fprintf(stderr, "puppet-sheet: give --include-meshes or --exclude-meshes, not both\n");
                return 2;
            }
        } else if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--clip") || !strcmp(argv[i], "--frames") ||
                    !strcmp(argv[i], "--height")) && i + 1 < argc) {
            const char *opt = argv[i], *val = argv[++i];
            if (!strcmp(opt, "-o")) outdir = val;
            else if (!strcmp(opt, "--clip")) only = val;
            else {
                char *end;
                long v = strtol(val, &end, 10);
                long lo = !strcmp(opt, "--frames") ? 1 : 64, hi = !strcmp(opt, "--frames") ? 32 : 2048;
                if (*end || v < lo || v > hi) {
                    fprintf(stderr, "puppet-sheet: %s must be an integer in [%ld, %ld], got '%s'\n", opt, lo, hi, val);
                    return 2;
                }
                if (!strcmp(opt, "--frames")) frames = v; else height = v;
            }
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "puppet-sheet: unknown option '%s' (see puppet-sheet --help)\n", argv[i]);
            return 2;
        } else if (!in) {
            in = argv[i];
        } else {
            fprintf(stderr, "puppet-sheet: unexpected argument '%s' (see puppet-sheet --help)\n", argv[i]);
            return 2;
        }
    }
    if (!in || !outdir) {
        usage(stderr);
        return 2;
    }
    pp_diag diag = {0};
    pp_imported *imp = NULL;
    pp_import_desc desc = {0};
    desc.frame_rate = 30.0f;
    if (pp_import_character(in, &desc, &imp, &diag) != PP_OK) {
        fprintf(stderr, "puppet-sheet: %s\n", diag.message);
        return 1;
    }
    /* every name of --include-meshes / --exclude-meshes must be a mesh */
    for (const char *p = g_include ? g_include : g_exclude; p && *p;) {
        size_t k = strcspn(p, ",");
        int found = 0;
        for (uint32_t mi = 0; mi < imp->mesh_count && !found; ++mi)
            found = imp->meshes[mi].name && strlen(imp->meshes[mi].name) == k && strncmp(imp->meshes[mi].name, p, k) == 0;
        if (!found) {
            fprintf(stderr, "puppet-sheet: %s: no mesh '%.*s'; meshes are ", in, (int)k, p);
            for (uint32_t mi = 0; mi < imp->mesh_count; ++mi)
                fprintf(stderr, "%s%s", mi ? ", " : "", imp->meshes[mi].name ? imp->meshes[mi].name : "?");
            fprintf(stderr, "\n");
            pp_import_destroy(imp);
            return 2;
        }
        p += k;
        if (*p == ',') ++p;
    }
    if (mkdir(outdir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "puppet-sheet: cannot create '%s': %s\n", outdir, strerror(errno));
        pp_import_destroy(imp);
        return 1;
    }
    /* vertex colours straight from the file when the importer does not carry them */
    uint8_t *colors0 = NULL;
    uint32_t ncolors = 0;
    if (imp->mesh_count > 0 && !imp->meshes[0].colors) {
        pp_diag cd = {0};
        if (pp_gltfw_read_colors(in, 0, &colors0, &ncolors, &cd) != PP_OK || ncolors != imp->meshes[0].vertex_count) {
            free(colors0);
            colors0 = NULL;
        }
    }
    char list[4096];
    if (pp_import_list_animations(in, list, sizeof list, &diag) != PP_OK) {
        fprintf(stderr, "puppet-sheet: %s\n", diag.message);
        free(colors0);
        pp_import_destroy(imp);
        return 1;
    }
    if (!strcmp(list, "(none)")) list[0] = '\0'; /* the importer's word for no animations */
    int rc = 0, done = 0;
    for (char *name = list, *next; name && *name; name = next) {
        next = strchr(name, ',');
        if (next) *next++ = '\0';
        while (*name == ' ') ++name;
        if (!*name || (only && strcmp(only, name))) continue;
        pp_import_clip_desc cd = {0};
        cd.animation = name;
        cd.loop = -1;
        if (pp_import_clip(imp, &cd, &diag) != PP_OK) {
            fprintf(stderr, "puppet-sheet: %s\n", diag.message);
            rc = 1;
            continue;
        }
        char extras[8192] = "{}";
        recorded rec;
        if (pp_gltfw_read_animation_extras(in, name, extras, sizeof extras, &diag) != PP_OK) strcpy(extras, "{}");
        parse_contacts(extras, &imp->skeleton, &rec);
        const pp_clip *clip = &imp->clips[imp->clip_count - 1];
        char path[8192];
        if (strlen(outdir) + strlen(name) + 6 > sizeof path) {
            fprintf(stderr, "puppet-sheet: output path too long\n");
            rc = 1;
            continue;
        }
        snprintf(path, sizeof path, "%s/%s.png", outdir, name);
        if (render_clip(imp, colors0, clip, &rec, (uint32_t)frames, (uint32_t)height, front, path, &diag)) {
            fprintf(stderr, "puppet-sheet: %s\n", diag.message);
            rc = 1;
            continue;
        }
        printf("%s\n", path);
        ++done;
    }
    if (!only && !done && !rc && imp->skeleton.joint_count > 0) {
        /* no animations (a rig template): one panel of the rest pose, side and front */
        pp_clip rest;
        memset(&rest, 0, sizeof rest);
        rest.name = "rest";
        rest.frame_count = 1;
        rest.joint_count = imp->skeleton.joint_count;
        rest.frames = imp->skeleton.rest;
        recorded none;
        memset(&none, 0, sizeof none);
        char path[8192];
        for (int fr = 0; fr < 2 && !rc; ++fr) {
            snprintf(path, sizeof path, "%s/rest%s.png", outdir, fr ? "_front" : "");
            if (render_clip(imp, colors0, &rest, &none, 1, (uint32_t)height, fr, path, &diag)) {
                fprintf(stderr, "puppet-sheet: %s\n", diag.message);
                rc = 1;
            } else {
                printf("%s\n", path);
            }
        }
    }
    if (only && !done && !rc) {
        fprintf(stderr, "puppet-sheet: %s has no clip '%s'\n", in, only);
        rc = 1;
    }
    free(colors0);
    pp_import_destroy(imp);
    return rc;
}
