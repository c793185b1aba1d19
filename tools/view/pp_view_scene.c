/* pp_view_scene.c: pack + meshes + animation driver for puppet-view (no GL). */
#define _POSIX_C_SOURCE 200809L
#include "pp_view_scene.h"

#include "pp_lookup.h"
#include "pp_pose.h"
#include "pp_roles.h"
#if defined(PP_VIEW_HAVE_DRACO)
#include "pp_draco.h"
#endif
#if defined(PP_VIEW_HAVE_CHARACTER)
#include "pp_character.h"
#include "pp_sm.h"
#endif

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* stb_image for the pack's PNG textures: PNG only, from memory, file-local symbols. The
 * bytes are untrusted: sizes are checked before stb sees them and stbi's own dimension
 * limit is set to ours. */
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#define STBI_NO_HDR
#define STBI_MAX_DIMENSIONS PP_VIEW_MAX_TEXTURE_SIDE
#if defined(__GNUC__)
/* stb declares static functions it does not define under STBI_ONLY_PNG; GCC reports them at
 * the end of the file, after any pop, so this one stays off for the whole file. */
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#pragma GCC diagnostic ignored "-Wold-style-definition"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#pragma GCC diagnostic ignored "-Wmissing-declarations"
#pragma GCC diagnostic ignored "-Wswitch-default"
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#define MAX_BORDERS 16

struct pp_view_scene {
    pp_view_scene_desc desc;
    char pack_path[1024];
    char sm_path[1024];
    pp_pack *pack;
    uint8_t *roles;                /* [joint_count] pp_joint_role (META roles:, or guessed) */
    const pp_skeleton *skeleton;
    pp_skeleton skin_skeleton;     /* skeleton with the inverse bind matching the meshes */
    pp_mat4 *inv_rest;             /* bone boxes: inverse rest model matrices */
    pp_transform *local;
    pp_mat4 *world, *skin;
    uint32_t joint_count;
    int32_t head, pelvis;
    int32_t feet[4];
    uint32_t foot_count;
    /* meshes */
    pp_mesh *meshes;
    uint32_t mesh_count;
    bool pack_meshes;
#if defined(PP_VIEW_HAVE_DRACO)
    pp_draco_mesh *draco;
    uint32_t draco_count;
#endif
    pp_mesh bone_mesh;
    bool has_bone_mesh;
    pp_view_texture textures[PP_VIEW_MAX_TEXTURES];
    uint32_t texture_count;
    pp_vec3 bounds_min, bounds_max;
    float size_scale;              /* pp_view_framing scale: blob shadows and contact height */
    char warnings[1024];
    /* playback */
    const pp_clip *clip;
    const pp_blendspace *bs;
    pp_sync_clip layers[PP_SYNC_MAX_LAYERS];
    pp_sync_mode sync;                /* the blend space's lookup table's (PP_SYNC_PHASE without one) */
    uint32_t layer_count;
    double ratio;                  /* clip mode: unwrapped ratio */
    float phase;                   /* blend mode */
    pp_vec3 blend_root;
    float blend_yaw;
    /* character */
#if defined(PP_VIEW_HAVE_CHARACTER)
    pp_sm_def *sm;
    pp_character_def *cdef;
    pp_character *ch;
    struct timespec sm_mtime;
    off_t sm_size;
    pp_vec3 last_root;
    float last_yaw;
#endif
    char reload_error[768];
    char sm_warnings[1536];        /* the state machine loader's warnings, one per line */
    /* lookup border (HUD inset) */
    pp_lookup_border borders[MAX_BORDERS];
    uint32_t border_count;
    int32_t border;
};

/* ---- bone boxes ------------------------------------------------------------------ */


static void add_box(pp_mesh *m, uint32_t *vi, uint32_t *ii, pp_vec3 a, pp_vec3 b, float half, uint16_t joint,
                    const uint8_t rgb[3]) {
    pp_vec3 ax = pp_v3_sub(b, a);
    float len = pp_v3_len(ax);
    pp_vec3 z = len > 1e-6f ? pp_v3_scale(ax, 1.0f / len) : pp_v3(0, 1, 0);
    pp_vec3 ref = fabsf(z.y) < 0.9f ? pp_v3(0, 1, 0) : pp_v3(1, 0, 0);
    pp_vec3 x = pp_v3_normalize(pp_v3_cross(ref, z));
    pp_vec3 y = pp_v3_cross(z, x);
    if (len <= 1e-6f) {
        a = pp_v3_sub(a, pp_v3_scale(z, half));
        len = 2.0f * half;
    }
    /* corners: i bit0 -> x sign, bit1 -> y sign, bit2 -> along */
    pp_vec3 c[8];
    for (int i = 0; i < 8; ++i) {
        pp_vec3 p = pp_v3_add(a, pp_v3_scale(z, (i & 4) ? len : 0.0f));
        p = pp_v3_add(p, pp_v3_scale(x, (i & 1) ? half : -half));
        p = pp_v3_add(p, pp_v3_scale(y, (i & 2) ? half : -half));
        c[i] = p;
    }
    static const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    pp_vec3 normals[6] = {pp_v3_scale(x, -1), x, pp_v3_scale(y, -1), y, pp_v3_scale(z, -1), z};
    for (int f = 0; f < 6; ++f) {
        uint32_t base = *vi;
        /* Wind each face counter-clockwise seen from outside. */
        pp_vec3 e1 = pp_v3_sub(c[faces[f][1]], c[faces[f][0]]), e2 = pp_v3_sub(c[faces[f][2]], c[faces[f][0]]);
        bool flip = pp_v3_dot(pp_v3_cross(e1, e2), normals[f]) < 0.0f;
        for (int k = 0; k < 4; ++k) {
            uint32_t v = *vi + (uint32_t)k;
            pp_vec3 p = c[faces[f][k]];
            m->positions[v * 3 + 0] = p.x;
            m->positions[v * 3 + 1] = p.y;
            m->positions[v * 3 + 2] = p.z;
            m->normals[v * 3 + 0] = normals[f].x;
            m->normals[v * 3 + 1] = normals[f].y;
            m->normals[v * 3 + 2] = normals[f].z;
            for (int q = 0; q < 4; ++q) {
                m->joints[v * 4 + (uint32_t)q] = q == 0 ? joint : 0;
                m->weights[v * 4 + (uint32_t)q] = q == 0 ? 1.0f : 0.0f;
            }
            m->colors[v * 4 + 0] = rgb[0];
            m->colors[v * 4 + 1] = rgb[1];
            m->colors[v * 4 + 2] = rgb[2];
            m->colors[v * 4 + 3] = 255;
        }
        static const uint32_t quad[6] = {0, 1, 2, 0, 2, 3};
        static const uint32_t quad_flip[6] = {0, 2, 1, 0, 3, 2};
        for (int k = 0; k < 6; ++k) m->indices[(*ii)++] = base + (flip ? quad_flip[k] : quad[k]);
        *vi += 4;
    }
}

pp_result pp_view_bone_mesh_build(const pp_skeleton *sk, const uint8_t *roles_or_null, pp_mesh *out, pp_diag *diag) {
    memset(out, 0, sizeof *out);
    const uint32_t n = sk->joint_count;
    if (n == 0 || n > PP_MAX_JOINTS) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bone mesh: %u joints", n);
    pp_mat4 *model = (pp_mat4 *)malloc(sizeof(pp_mat4) * n);
    uint32_t *children = (uint32_t *)calloc(n, sizeof(uint32_t));
    /* at most one box per joint (bone to its parent) + one per leaf */
    const uint32_t max_boxes = 2 * n;
    const uint32_t vcap = max_boxes * 24, icap = max_boxes * 36;
    out->positions = (float *)malloc(sizeof(float) * vcap * 3);
    out->normals = (float *)malloc(sizeof(float) * vcap * 3);
    out->joints = (uint16_t *)malloc(sizeof(uint16_t) * vcap * 4);
    out->weights = (float *)malloc(sizeof(float) * vcap * 4);
    out->colors = (uint8_t *)malloc(vcap * 4);
    out->indices = (uint32_t *)malloc(sizeof(uint32_t) * icap);
    if (!model || !children || !out->positions || !out->normals || !out->joints || !out->weights || !out->colors ||
        !out->indices) {
        free(model);
        free(children);
        pp_view_bone_mesh_free(out);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "bone mesh: out of memory");
    }
    pp_local_to_model_job job = {sk, sk->rest, model, n, NULL};
    pp_local_to_model_run(&job);
    for (uint32_t j = 0; j < n; ++j)
        if (sk->parents[j] >= 0 && (uint32_t)sk->parents[j] < j) children[sk->parents[j]]++;
    uint32_t vi = 0, ii = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const bool head = roles_or_null ? roles_or_null[j] == PP_ROLE_HEAD
                                        : pp_roles_guess_name(sk->joint_names ? sk->joint_names[j] : NULL,
                                                              sk->parents[j] < 0) == PP_ROLE_HEAD;
        uint8_t rgb[3] = {(uint8_t)(150 + (j * 37) % 90), (uint8_t)(120 + (j * 53) % 100), (uint8_t)(90 + (j * 71) % 80)};
        int32_t p = sk->parents[j];
        pp_vec3 pj = pp_mat4_translation(&model[j]);
        if (p >= 0 && (uint32_t)p < j) {
            pp_vec3 pp = pp_mat4_translation(&model[p]);
            float len = pp_v3_len(pp_v3_sub(pj, pp));
            float half = pp_clampf(0.12f * len, 0.015f, 0.06f);
            if (len > 1e-4f) add_box(out, &vi, &ii, pp, pj, half, (uint16_t)p, rgb);
        }
        if (children[j] == 0) {
            float half = head ? 0.11f : 0.035f;
            pp_vec3 a = pj, b = pj;
            if (head) b = pp_v3_add(pj, pp_v3(0, 2.0f * half, 0));
            add_box(out, &vi, &ii, a, b, half, (uint16_t)j, rgb);
        }
    }
    free(model);
    free(children);
    out->name = "bones";
    out->vertex_count = vi;
    out->index_count = ii;
    out->texture = -1;
    out->rigid_joint = -1;
    return PP_OK;
}

void pp_view_bone_mesh_free(pp_mesh *m) {
    free(m->positions);
    free(m->normals);
    free(m->joints);
    free(m->weights);
    free(m->colors);
    free(m->indices);
    memset(m, 0, sizeof *m);
}

/* ---- textures (TEXR) ------------------------------------------------------------ */

static uint32_t get_u32(const uint8_t *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void warn_line(char *w, size_t cap, const char *fmt, ...) {
    if (!w || cap == 0) return;
    size_t used = strlen(w);
    if (used + 1 >= cap) return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(w + used, cap - used, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    used = strlen(w);
    if (used + 1 < cap) {
        w[used] = '\n';
        w[used + 1] = '\0';
    }
}

uint32_t pp_view_textures_decode(const void *bytes, uint64_t size, pp_view_texture *out, uint32_t cap,
                                 uint32_t *out_count, char *warnings, size_t warnings_size) {
    *out_count = 0;
    const uint8_t *b = (const uint8_t *)bytes;
    if (!b || size < 8) {
        warn_line(warnings, warnings_size, "textures: section of %llu bytes is shorter than its 8-byte header; "
                  "drawn in flat colour", (unsigned long long)size);
        return 0;
    }
    uint32_t version = get_u32(b), count = get_u32(b + 4);
    if (version != 1u) {
        warn_line(warnings, warnings_size, "textures: section version %u, this viewer reads 1; drawn in flat colour",
                  version);
        return 0;
    }
    if (count > cap) {
        warn_line(warnings, warnings_size, "textures: %u in the section, the viewer keeps the first %u", count, cap);
        count = cap;
    }
    uint64_t off = 8;
    uint32_t decoded = 0;
    for (uint32_t i = 0; i < count; ++i) {
        out[i].width = out[i].height = 0;
        out[i].rgba = NULL;
        *out_count = i + 1;
        if (16 > size - off) {
            warn_line(warnings, warnings_size, "texture %u: record header past the end of the section (%llu bytes); "
                      "this and later textures are drawn in flat colour", i, (unsigned long long)size);
            break;
        }
        uint32_t w = get_u32(b + off), h = get_u32(b + off + 4), ch = get_u32(b + off + 8), n = get_u32(b + off + 12);
        off += 16;
        uint64_t padded = ((uint64_t)n + 3u) & ~(uint64_t)3u;
        if ((uint64_t)n > size - off) {
            warn_line(warnings, warnings_size, "texture %u: PNG of %u bytes runs past the end of the section; this and "
                      "later textures are drawn in flat colour", i, n);
            break;
        }
        const uint8_t *png = b + off;
        off += padded <= size - off ? padded : size - off;
        if (w == 0 || h == 0 || w > PP_VIEW_MAX_TEXTURE_SIDE || h > PP_VIEW_MAX_TEXTURE_SIDE || ch == 0 || ch > 4) {
            warn_line(warnings, warnings_size, "texture %u: header says %ux%u with %u channels (want 1..%u per side, "
                      "1..4 channels); drawn in flat colour", i, w, h, ch, PP_VIEW_MAX_TEXTURE_SIDE);
            continue;
        }
        if (n > (uint32_t)INT32_MAX) {
            warn_line(warnings, warnings_size, "texture %u: PNG of %u bytes is too large; drawn in flat colour", i, n);
            continue;
        }
        int iw = 0, ih = 0, ic = 0;
        if (!stbi_info_from_memory(png, (int)n, &iw, &ih, &ic) || (uint32_t)iw != w || (uint32_t)ih != h) {
            const char *why = stbi_failure_reason();
            if (iw > 0 && ((uint32_t)iw != w || (uint32_t)ih != h))
                warn_line(warnings, warnings_size, "texture %u: PNG is %dx%d, its header says %ux%u; drawn in flat "
                          "colour", i, iw, ih, w, h);
            else
                warn_line(warnings, warnings_size, "texture %u: not a PNG stb_image can read (%s); drawn in flat colour",
                          i, why ? why : "unknown");
            continue;
        }
        uint8_t *px = stbi_load_from_memory(png, (int)n, &iw, &ih, &ic, 4);
        if (!px || (uint32_t)iw != w || (uint32_t)ih != h) {
            const char *why = stbi_failure_reason();
            warn_line(warnings, warnings_size, "texture %u: PNG does not decode (%s); drawn in flat colour", i,
                      why ? why : "unknown");
            if (px) stbi_image_free(px);
            continue;
        }
        /* stbi's buffer comes from malloc (no STBI_MALLOC override): the caller frees it */
        out[i].width = w;
        out[i].height = h;
        out[i].rgba = px;
        ++decoded;
    }
    return decoded;
}

/* ---- scene ------------------------------------------------------------------------ */

static void find_joints(pp_view_scene *s) {
    const pp_skeleton *sk = s->skeleton;
    /* the roles the bake decided (META roles:), else guessed from the names with a warning */
    uint64_t msize = 0;
    const char *meta = (const char *)pp_pack_section(s->pack, PP_SECTION_META, &msize);
    pp_diag md = {0};
    pp_result rr = meta ? pp_roles_from_meta(meta, (size_t)msize, sk->joint_count, s->roles, &md) : PP_ERR_NOT_FOUND;
    if (rr != PP_OK) {
        pp_roles_guess(sk, s->roles);
        warn_line(s->warnings, sizeof s->warnings, "%s: %s: joint roles guessed from their names (re-bake)", s->pack_path,
                  rr == PP_ERR_NOT_FOUND ? "no joint roles (baked before roles:)" : md.message);
    }
    s->head = s->pelvis = -1;
    s->foot_count = 0;
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        if (s->roles[j] == PP_ROLE_HEAD && s->head < 0) s->head = (int32_t)j;
        if (s->roles[j] == PP_ROLE_TORSO && s->pelvis < 0) s->pelvis = (int32_t)j;
        if (s->roles[j] == PP_ROLE_FOOT && s->foot_count < 4) s->feet[s->foot_count++] = (int32_t)j;
    }
    if (s->pelvis < 0 && sk->joint_count > 1) s->pelvis = 1;
    if (s->head < 0) {
        /* the highest joint in the rest pose */
        pp_local_to_model_job job = {sk, sk->rest, s->world, s->joint_count, NULL};
        pp_local_to_model_run(&job);
        float best = -1e30f;
        for (uint32_t j = 0; j < sk->joint_count; ++j) {
            float y = s->world[j].m[13];
            if (y > best) { best = y; s->head = (int32_t)j; }
        }
    }
}

static pp_result load_meshes(pp_view_scene *s, pp_diag *diag) {
    const pp_skeleton *sk = s->skeleton;
    s->skin_skeleton = *sk;
#if defined(PP_VIEW_HAVE_DRACO)
    uint64_t size = 0;
    const void *bytes = s->desc.bone_meshes ? NULL : pp_pack_section(s->pack, PP_SECTION_MESH, &size);
    if (bytes) {
        pp_mesh_section sec;
        pp_result r = pp_mesh_section_parse(bytes, size, &sec, diag);
        if (r != PP_OK) return r;
        s->draco = (pp_draco_mesh *)calloc(sec.mesh_count ? sec.mesh_count : 1, sizeof *s->draco);
        s->meshes = (pp_mesh *)calloc(sec.mesh_count ? sec.mesh_count : 1, sizeof *s->meshes);
        if (!s->draco || !s->meshes) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "meshes: out of memory");
        for (uint32_t i = 0; i < sec.mesh_count; ++i) {
            pp_mesh_record rec;
            pp_mesh_section_record(&sec, i, &rec);
            /* LOD 0 of the character's meshes; unskinned meshes not parented to a joint are
             * props (e.g. the snowball), not part of the character. */
            if (rec.lod_level != 0) continue;
            if (rec.joint_count == 0 && rec.rigid_joint < 0) continue;
            if (rec.joint_count != 0 && rec.joint_count != sk->joint_count)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "%s: mesh '%s' refers to %u joints, the skeleton has %u: re-bake", s->pack_path,
                                   rec.name, rec.joint_count, sk->joint_count);
            pp_draco_decode_desc dd;
            memset(&dd, 0, sizeof dd);
            dd.joint_count = sk->joint_count;
            r = pp_draco_decode_record(&rec, &dd, &s->draco[s->draco_count], diag);
            if (r != PP_OK) return r;
            s->meshes[s->mesh_count++] = s->draco[s->draco_count++].mesh;
        }
        if (s->mesh_count > 0) {
            s->pack_meshes = true;
            return PP_OK;
        }
    }
#endif
    pp_result r = pp_view_bone_mesh_build(sk, s->roles, &s->bone_mesh, diag);
    if (r != PP_OK) return r;
    s->has_bone_mesh = true;
    free(s->meshes);
    s->meshes = (pp_mesh *)calloc(1, sizeof *s->meshes);
    s->inv_rest = (pp_mat4 *)malloc(sizeof(pp_mat4) * s->joint_count);
    if (!s->meshes || !s->inv_rest) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    s->meshes[0] = s->bone_mesh;
    s->mesh_count = 1;
    pp_local_to_model_job job = {sk, sk->rest, s->world, s->joint_count, NULL};
    pp_local_to_model_run(&job);
    for (uint32_t j = 0; j < s->joint_count; ++j)
        if (!pp_mat4_inverse(&s->world[j], &s->inv_rest[j])) s->inv_rest[j] = pp_mat4_identity();
    s->skin_skeleton.inverse_bind = s->inv_rest;
    return PP_OK;
}

/* The box of the meshes skinned to the rest pose, as the renderer would draw them at the
 * origin: bind-pose positions are in the skin's own units (a glTF node above the skeleton
 * may scale them), the skinned ones are in metres. */
static void rest_bounds(pp_view_scene *s) {
    pp_local_to_model_job lj = {s->skeleton, s->skeleton->rest, s->world, s->joint_count, NULL};
    pp_local_to_model_run(&lj);
    pp_skinning_job sj = {&s->skin_skeleton, s->world, s->skin, s->joint_count};
    pp_skinning_run(&sj);
    bool have = false;
    pp_vec3 lo = pp_v3(0, 0, 0), hi = pp_v3(0, 0, 0);
    for (uint32_t i = 0; i < s->mesh_count; ++i) {
        const pp_mesh *m = &s->meshes[i];
        for (uint32_t v = 0; v < m->vertex_count; ++v) {
            pp_vec3 p = pp_v3(m->positions[v * 3], m->positions[v * 3 + 1], m->positions[v * 3 + 2]), q = pp_v3(0, 0, 0);
            if (m->joints && m->weights) {
                for (int k = 0; k < 4; ++k) {
                    float w = m->weights[v * 4 + (uint32_t)k];
                    uint16_t j = m->joints[v * 4 + (uint32_t)k];
                    if (w != 0.0f && j < s->joint_count) q = pp_v3_add(q, pp_v3_scale(pp_mat4_point(&s->skin[j], p), w));
                }
            } else if (m->rigid_joint >= 0 && (uint32_t)m->rigid_joint < s->joint_count) {
                q = pp_mat4_point(&s->skin[m->rigid_joint], p);
            } else {
                q = pp_mat4_point(&s->skin[0], p);
            }
            if (!isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z)) continue;
            if (!have) {
                lo = hi = q;
                have = true;
            }
            lo = pp_v3(fminf(lo.x, q.x), fminf(lo.y, q.y), fminf(lo.z, q.z));
            hi = pp_v3(fmaxf(hi.x, q.x), fmaxf(hi.y, q.y), fmaxf(hi.z, q.z));
        }
    }
    s->bounds_min = lo;
    s->bounds_max = hi;
}

#if defined(PP_VIEW_HAVE_CHARACTER)
static bool file_stamp(const char *path, struct timespec *mt, off_t *size) {
    struct stat st;
    if (stat(path, &st) != 0) return false;
    *mt = st.st_mtim;
    *size = st.st_size;
    return true;
}

static pp_result make_character(pp_view_scene *s, const pp_sm_def *sm, pp_vec3 pos, float yaw,
                                pp_character_def **out_def, pp_character **out_ch, pp_diag *diag) {
    pp_character_def_desc dd;
    memset(&dd, 0, sizeof dd);
    dd.pack_name = s->pack_path;
    pp_result r = pp_character_def_create(s->pack, sm, &dd, out_def, diag);
    if (r != PP_OK) return r;
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.position = pos;
    cd.yaw = yaw;
    if (s->desc.world) {
        cd.world = s->desc.world;
        pp_world_fill_stick_desc(s->desc.world, &cd.stick);
    }
    r = pp_character_create(*out_def, &cd, out_ch, diag);
    if (r != PP_OK) {
        pp_character_def_destroy(*out_def);
        *out_def = NULL;
    }
    return r;
}
#endif

#if defined(PP_VIEW_HAVE_CHARACTER)
/* pp_sm_desc.on_warning: "file:l:c: warning: ..." lines into a buffer */
static void collect_sm_warning(void *user, pp_sm_warning id, const pp_diag *w) {
    (void)id;
    char *buf = (char *)user;
    warn_line(buf, 1536, "%s", w->message);
}
#endif

pp_result pp_view_scene_create(const pp_view_scene_desc *desc, pp_view_scene **out, pp_diag *diag) {
    *out = NULL;
    if (!desc || !desc->pack_path) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "no pack given");
    if (!isfinite(desc->position.x) || !isfinite(desc->position.y) || !isfinite(desc->position.z) ||
        !isfinite(desc->yaw) || !isfinite(desc->blend_p[0]) || !isfinite(desc->blend_p[1]) || !isfinite(desc->blend_p[2]))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "scene: position, yaw and blend parameters must be finite");
    pp_view_scene *s = (pp_view_scene *)calloc(1, sizeof *s);
    if (!s) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    s->desc = *desc;
    snprintf(s->pack_path, sizeof s->pack_path, "%s", desc->pack_path);
    if (desc->sm_path) snprintf(s->sm_path, sizeof s->sm_path, "%s", desc->sm_path);
    s->border = -1;
    pp_result r = pp_pack_load_file(desc->pack_path, NULL, &s->pack, diag);
    if (r != PP_OK) goto fail;
    s->skeleton = pp_pack_skeleton(s->pack);
    s->joint_count = s->skeleton->joint_count;
    s->local = (pp_transform *)malloc(sizeof(pp_transform) * s->joint_count);
    s->world = (pp_mat4 *)malloc(sizeof(pp_mat4) * s->joint_count);
    s->skin = (pp_mat4 *)malloc(sizeof(pp_mat4) * s->joint_count);
    s->roles = (uint8_t *)malloc(s->joint_count ? s->joint_count : 1u);
    if (!s->local || !s->world || !s->skin || !s->roles) {
        r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
        goto fail;
    }
    find_joints(s);
    r = load_meshes(s, diag);
    if (r != PP_OK) goto fail;
    if (s->pack_meshes && desc->no_textures) {
        for (uint32_t i = 0; i < s->mesh_count; ++i) s->meshes[i].texture = -1;
    } else if (s->pack_meshes) {
        uint64_t tsize = 0;
        const void *tex = pp_pack_section(s->pack, PP_SECTION_TEXTURE, &tsize);
        if (tex)
            pp_view_textures_decode(tex, tsize, s->textures, PP_VIEW_MAX_TEXTURES, &s->texture_count, s->warnings,
                                    sizeof s->warnings);
        for (uint32_t i = 0; i < s->mesh_count; ++i) {
            int32_t t = s->meshes[i].texture;
            if (t < 0) continue;
            if ((uint32_t)t >= s->texture_count) {
                warn_line(s->warnings, sizeof s->warnings, "mesh '%s': texture %d, the pack has %u; drawn in flat colour",
                          s->meshes[i].name ? s->meshes[i].name : "?", t, s->texture_count);
                s->meshes[i].texture = -1;
            } else if (!s->meshes[i].uvs) {
                warn_line(s->warnings, sizeof s->warnings, "mesh '%s': textured but without UVs; drawn in flat colour",
                          s->meshes[i].name ? s->meshes[i].name : "?");
                s->meshes[i].texture = -1;
            }
        }
    }
    rest_bounds(s);
    s->size_scale = pp_view_framing_from_bounds(s->bounds_min, s->bounds_max).scale;

    {
        uint64_t bsize = 0;
        const void *bord = pp_pack_section(s->pack, PP_SECTION_BORDER, &bsize);
        if (bord && pp_lookup_border_parse(bord, (size_t)bsize, s->borders, MAX_BORDERS, &s->border_count, NULL) == PP_OK) {
            int32_t loco = pp_pack_find_blendspace(s->pack, "locomotion");
            for (uint32_t i = 0; i < s->border_count; ++i)
                if (s->borders[i].dim == 2 && (loco < 0 || s->borders[i].blendspace == (uint32_t)loco)) {
                    s->border = (int32_t)i;
                    break;
                }
        } else {
            s->border_count = 0;
        }
    }

    if (desc->sm_path) {
#if defined(PP_VIEW_HAVE_CHARACTER)
        pp_sm_desc smd;
        memset(&smd, 0, sizeof smd);
        smd.on_warning = collect_sm_warning;
        smd.user = s->sm_warnings;
        r = pp_sm_def_load_file(desc->sm_path, &smd, &s->sm, diag);
        if (r != PP_OK) goto fail;
        file_stamp(desc->sm_path, &s->sm_mtime, &s->sm_size);
        r = make_character(s, s->sm, desc->position, desc->yaw, &s->cdef, &s->ch, diag);
        if (r != PP_OK) goto fail;
        s->foot_count = pp_character_def_foot_count(s->cdef);
        if (s->foot_count > 4) s->foot_count = 4;
        for (uint32_t i = 0; i < s->foot_count; ++i) s->feet[i] = (int32_t)pp_character_def_foot_joint(s->cdef, i);
        s->last_root = desc->position;
        s->last_yaw = desc->yaw;
#else
        r = pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                        "--sm %s: this puppet-view was built without the runtime character", desc->sm_path);
        goto fail;
#endif
    } else if (desc->blend) {
        int32_t bi = pp_pack_find_blendspace(s->pack, desc->blend);
        if (bi < 0) {
            r = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "%s: blend space '%s' not found (%u in the pack)",
                            s->pack_path, desc->blend, pp_pack_blendspace_count(s->pack));
            goto fail;
        }
        s->bs = pp_pack_blendspace(s->pack, (uint32_t)bi);
        /* blend as the runtime does: with the sync mode its lookup table was measured with */
        uint64_t lsize = 0;
        const void *look = pp_pack_section(s->pack, PP_SECTION_LOOKUP, &lsize);
        pp_lookup_table tables[PP_LOOKUP_MAX_TABLES];
        uint32_t ntables = 0;
        s->sync = PP_SYNC_PHASE;
        if (look && pp_lookup_parse(look, (size_t)lsize, tables, PP_LOOKUP_MAX_TABLES, &ntables, NULL) == PP_OK) {
            const pp_lookup_table *t = pp_lookup_find(tables, ntables, (uint32_t)bi);
            if (t) s->sync = (pp_sync_mode)t->sync;
        }
        float w[PP_BLENDSPACE_MAX_POINTS];
        r = pp_blendspace_weights(s->bs, desc->blend_p, w, NULL);
        if (r != PP_OK) {
            pp_diag_set(diag, r, NULL, 0, 0, "blend space '%s': cannot weigh p", desc->blend);
            goto fail;
        }
        for (uint32_t i = 0; i < s->bs->point_count && s->layer_count < PP_SYNC_MAX_LAYERS; ++i) {
            if (w[i] <= 0.0f) continue;
            s->layers[s->layer_count].clip = pp_pack_clip(s->pack, s->bs->clips[i]);
            s->layers[s->layer_count].weight = w[i];
            s->layer_count++;
        }
        s->blend_root = desc->position;
        s->blend_yaw = desc->yaw;
    } else {
        if (pp_pack_clip_count(s->pack) == 0) {
            r = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "%s: the pack has no clips", s->pack_path);
            goto fail;
        }
        int32_t ci = 0;
        if (desc->clip) {
            ci = pp_pack_find_clip(s->pack, desc->clip);
            if (ci < 0) {
                char names[512] = "";
                size_t len = 0;
                for (uint32_t i = 0; i < pp_pack_clip_count(s->pack) && len + 2 < sizeof names; ++i) {
                    int k = snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "", pp_pack_clip(s->pack, i)->name);
                    if (k < 0) break;
                    len += (size_t)k;
                    if (len >= sizeof names) len = sizeof names - 1;
                }
                r = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "%s: clip '%s' not found; clips are %s", s->pack_path,
                                desc->clip, names);
                goto fail;
            }
        }
        s->clip = pp_pack_clip(s->pack, (uint32_t)ci);
    }
    *out = s;
    return PP_OK;
fail:
    pp_view_scene_destroy(s);
    return r;
}

void pp_view_scene_destroy(pp_view_scene *s) {
    if (!s) return;
#if defined(PP_VIEW_HAVE_CHARACTER)
    pp_character_destroy(s->ch);
    pp_character_def_destroy(s->cdef);
    pp_sm_def_destroy(s->sm);
#endif
#if defined(PP_VIEW_HAVE_DRACO)
    for (uint32_t i = 0; i < s->draco_count; ++i) pp_draco_mesh_free(&s->draco[i]);
    free(s->draco);
#endif
    if (s->has_bone_mesh) pp_view_bone_mesh_free(&s->bone_mesh);
    for (uint32_t i = 0; i < s->texture_count; ++i) free(s->textures[i].rgba);
    free(s->meshes);
    free(s->inv_rest);
    free(s->local);
    free(s->world);
    free(s->skin);
    free(s->roles);
    pp_pack_destroy(s->pack);
    free(s);
}

static pp_mat4 root_matrix(pp_vec3 pos, float yaw) {
    pp_transform t = pp_transform_identity();
    t.translation = pos;
    t.rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), yaw);
    return pp_mat4_from_transform(&t);
}

static void finish_frame(pp_view_scene *s, pp_view_scene_frame *f) {
    pp_skinning_job sj = {&s->skin_skeleton, s->world, s->skin, s->joint_count};
    pp_skinning_run(&sj);
    f->joint_count = s->joint_count;
    f->world = s->world;
    f->skin = s->skin;
    f->root = pp_mat4_translation(&s->world[0]);
    f->head = pp_mat4_translation(&s->world[s->head >= 0 ? s->head : 0]);
    f->shadow_count = 0;
    /* sizes for the 1 m puppet, scaled to the character (1 for the puppet) */
    const float k = s->size_scale;
    if (s->pelvis >= 0) {
        f->shadows[f->shadow_count] = pp_mat4_translation(&s->world[s->pelvis]);
        f->shadow_radius[f->shadow_count++] = 0.32f * k;
    }
    for (uint32_t i = 0; i < s->foot_count && f->shadow_count < PP_VIEW_MAX_SHADOWS; ++i) {
        f->shadows[f->shadow_count] = pp_mat4_translation(&s->world[s->feet[i]]);
        f->shadow_radius[f->shadow_count++] = 0.12f * k;
    }
    if (s->head >= 0 && f->shadow_count < PP_VIEW_MAX_SHADOWS) {
        f->shadows[f->shadow_count] = f->head;
        f->shadow_radius[f->shadow_count++] = 0.2f * k;
    }
    if (f->foot_count == 0) {
        f->foot_count = s->foot_count;
        for (uint32_t i = 0; i < s->foot_count; ++i) {
            f->feet[i] = pp_mat4_translation(&s->world[s->feet[i]]);
            f->foot_contact[i] = f->feet[i].y < 0.12f * k;
        }
    }
}

pp_result pp_view_scene_update(pp_view_scene *s, const pp_phone_sample *phone, float dt, pp_view_scene_frame *f,
                               pp_diag *diag) {
    if (!(dt > 0.0f) || !isfinite(dt)) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "dt must be > 0");
    memset(f, 0, sizeof *f);
#if defined(PP_VIEW_HAVE_CHARACTER)
    if (s->ch) {
        pp_character_frame cf;
        pp_result r = pp_character_update(s->ch, phone, dt, &cf, NULL, diag);
        if (r != PP_OK) return r;
        memcpy(s->world, cf.world, sizeof(pp_mat4) * s->joint_count);
        f->state = cf.state_name;
        f->time_in_state = pp_character_sm(s->ch)->time_in_state;
        f->p_dim = cf.p_dim;
        for (uint32_t i = 0; i < cf.p_dim && i < 3; ++i) f->p[i] = cf.p[i];
        f->u[0] = cf.u[0];
        f->u[1] = cf.u[1];
        f->u_projected[0] = cf.u_projected[0];
        f->u_projected[1] = cf.u_projected[1];
        f->inside = cf.inside;
        f->speed_factor = cf.speed_factor;
        f->held = cf.held;
        const pp_stick_output *so = pp_character_stick(s->ch);
        f->pointing = so->pointing;
        f->phone = so->phone_position;
        f->grab_point = so->grab_point;
        f->foot_count = cf.foot_count > 4 ? 4 : cf.foot_count;
        for (uint32_t i = 0; i < f->foot_count; ++i) {
            f->feet[i] = cf.foot_world_final[i];
            f->foot_contact[i] = cf.foot_contact[i];
        }
        s->last_root = cf.root_position;
        s->last_yaw = cf.yaw;
        finish_frame(s, f);
        return PP_OK;
    }
#endif
    (void)phone;
    if (s->clip) {
        const pp_clip *c = s->clip;
        if (c->duration > 0.0f) s->ratio += (double)dt / (double)c->duration;
        float r = (float)(s->ratio - floor(s->ratio));
        if (!(c->flags & PP_CLIP_LOOP) && s->ratio >= 1.0) r = 1.0f;
        pp_sample_job sj = {c, r, s->local, s->joint_count};
        pp_sample_run(&sj);
        pp_root_sample rs = pp_clip_root_at(c, (c->flags & PP_CLIP_LOOP) ? (float)s->ratio : r);
        pp_vec3 pos = pp_v3_add(s->desc.position, pp_quat_rotate(pp_quat_axis_angle(pp_v3(0, 1, 0), s->desc.yaw), rs.position));
        pp_mat4 root = root_matrix(pos, s->desc.yaw + rs.yaw);
        pp_local_to_model_job lj = {s->skeleton, s->local, s->world, s->joint_count, &root};
        pp_local_to_model_run(&lj);
        f->clip = c->name;
    } else {
        pp_root_velocity v = pp_sync_root_velocity_mode(s->layers, s->layer_count, s->phase, s->sync);
        s->blend_root = pp_v3_add(s->blend_root,
                                  pp_v3_scale(pp_quat_rotate(pp_quat_axis_angle(pp_v3(0, 1, 0), s->blend_yaw), v.linear), dt));
        s->blend_yaw += v.yaw_rate * dt;
        s->phase = pp_sync_advance(s->layers, s->layer_count, s->phase, dt, 1.0f);
        pp_sync_blend_job bj = {s->skeleton, s->layers, s->layer_count, s->phase, s->local, s->joint_count, s->sync, NULL};
        pp_sync_blend_run(&bj);
        pp_mat4 root = root_matrix(s->blend_root, s->blend_yaw);
        pp_local_to_model_job lj = {s->skeleton, s->local, s->world, s->joint_count, &root};
        pp_local_to_model_run(&lj);
        f->clip = s->bs->name;
        f->p_dim = s->bs->dim;
        for (uint32_t i = 0; i < s->bs->dim && i < 3; ++i) f->p[i] = s->desc.blend_p[i];
        f->speed_factor = 1.0f;
        f->inside = true;
    }
    finish_frame(s, f);
    return PP_OK;
}

bool pp_view_scene_poll_reload(pp_view_scene *s, const char **out_error) {
    if (out_error) *out_error = s->reload_error;
#if defined(PP_VIEW_HAVE_CHARACTER)
    if (!s->ch || !s->sm_path[0]) return false;
    struct timespec mt;
    off_t size;
    if (!file_stamp(s->sm_path, &mt, &size)) return false;
    if (mt.tv_sec == s->sm_mtime.tv_sec && mt.tv_nsec == s->sm_mtime.tv_nsec && size == s->sm_size) return false;
    s->sm_mtime = mt;
    s->sm_size = size;
    pp_diag d;
    memset(&d, 0, sizeof d);
    pp_sm_def *sm = NULL;
    pp_character_def *cdef = NULL;
    char warnings[sizeof s->sm_warnings] = "";
    pp_sm_desc smd;
    memset(&smd, 0, sizeof smd);
    smd.on_warning = collect_sm_warning;
    smd.user = warnings;
    pp_character_def_desc dd;
    memset(&dd, 0, sizeof dd);
    dd.pack_name = s->pack_path;
    /* the character moves onto the new machine (pp_character_rebind): it keeps its state,
     * time and pose where the new machine has a state of that name */
    if (pp_sm_def_load_file(s->sm_path, &smd, &sm, &d) != PP_OK ||
        pp_character_def_create(s->pack, sm, &dd, &cdef, &d) != PP_OK ||
        pp_character_rebind(s->ch, cdef, NULL, &d) != PP_OK) {
        pp_character_def_destroy(cdef);
        pp_sm_def_destroy(sm);
        snprintf(s->reload_error, sizeof s->reload_error, "%s", d.message);
        return true;
    }
    pp_character_def_destroy(s->cdef);
    pp_sm_def_destroy(s->sm);
    s->sm = sm;
    s->cdef = cdef;
    memcpy(s->sm_warnings, warnings, sizeof warnings);
    s->reload_error[0] = '\0';
    return true;
#else
    return false;
#endif
}

uint32_t pp_view_scene_mesh_count(const pp_view_scene *s) { return s->mesh_count; }
const pp_mesh *pp_view_scene_mesh(const pp_view_scene *s, uint32_t i) { return i < s->mesh_count ? &s->meshes[i] : NULL; }
bool pp_view_scene_has_pack_meshes(const pp_view_scene *s) { return s->pack_meshes; }
uint32_t pp_view_scene_texture_count(const pp_view_scene *s) { return s->texture_count; }
const pp_view_texture *pp_view_scene_texture(const pp_view_scene *s, uint32_t i) {
    return i < s->texture_count ? &s->textures[i] : NULL;
}
const char *pp_view_scene_warnings(const pp_view_scene *s) { return s->warnings; }
const char *pp_view_scene_sm_warnings(const pp_view_scene *s) { return s->sm_warnings; }
void pp_view_scene_bounds(const pp_view_scene *s, pp_vec3 *out_min, pp_vec3 *out_max) {
    *out_min = s->bounds_min;
    *out_max = s->bounds_max;
}

pp_view_framing pp_view_framing_from_bounds(pp_vec3 lo, pp_vec3 hi) {
    pp_view_framing f;
    float h = hi.y - fminf(lo.y, 0.0f);
    if (!isfinite(h)) h = PP_VIEW_REFERENCE_HEIGHT;
    f.height = pp_clampf(h, 0.1f, 50.0f);
    f.scale = f.height / PP_VIEW_REFERENCE_HEIGHT;
    f.centre = pp_v3_scale(pp_v3_add(lo, hi), 0.5f);
    return f;
}
const pp_pack *pp_view_scene_pack(const pp_view_scene *s) { return s->pack; }

bool pp_view_scene_has_character(const pp_view_scene *s) {
#if defined(PP_VIEW_HAVE_CHARACTER)
    return s->ch != NULL;
#else
    (void)s;
    return false;
#endif
}

bool pp_view_scene_border(const pp_view_scene *s, uint32_t *out_count, const float **out_vertices, float out_min[2],
                          float out_max[2]) {
    if (s->border < 0) return false;
    const pp_lookup_border *b = &s->borders[s->border];
    *out_count = b->vertex_count;
    *out_vertices = b->vertices;
    out_min[0] = b->u_min[0];
    out_min[1] = b->u_min[1];
    out_max[0] = b->u_max[0];
    out_max[1] = b->u_max[1];
    return true;
}
