/* pp_view_render.c: GL 3.3 core renderer and the EGL surfaceless context. See pp_view_render.h. */
#include "pp_view_render.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_easy_font.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/* ---- math --------------------------------------------------------------------------- */

static pp_mat4 perspective(float fov_y, float aspect, float n, float f) {
    float t = 1.0f / tanf(0.5f * fov_y);
    pp_mat4 m;
    memset(&m, 0, sizeof m);
    m.m[0] = t / aspect;
    m.m[5] = t;
    m.m[10] = (f + n) / (n - f);
    m.m[11] = -1.0f;
    m.m[14] = 2.0f * f * n / (n - f);
    return m;
}

pp_mat4 pp_view_camera_view_proj(const pp_view_camera *cam, float aspect) {
    pp_transform t = pp_transform_identity();
    t.rotation = pp_quat_normalize(cam->orientation);
    t.translation = cam->eye;
    pp_mat4 world = pp_mat4_from_transform(&t), view;
    pp_mat4_inverse(&world, &view);
    pp_mat4 proj = perspective(cam->fov_y > 0.0f ? cam->fov_y : PP_PI / 3.0f, aspect, PP_VIEW_NEAR, PP_VIEW_FAR);
    pp_mat4 vp;
    pp_mat4_mul(&vp, &proj, &view);
    return vp;
}

bool pp_view_project(const pp_mat4 *vp, pp_vec3 p, uint32_t width, uint32_t height, float *ox, float *oy) {
    const float *m = vp->m;
    float x = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12];
    float y = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
    float w = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
    if (!(w > 1e-6f)) return false;
    *ox = (x / w * 0.5f + 0.5f) * (float)width;
    *oy = (1.0f - (y / w * 0.5f + 0.5f)) * (float)height;
    return true;
}

pp_view_camera pp_view_camera_look_at(pp_vec3 eye, pp_vec3 target, float fov_y) {
    pp_vec3 f = pp_v3_normalize(pp_v3_sub(target, eye));
    float yaw = atan2f(-f.x, -f.z);
    float pitch = asinf(pp_clampf(f.y, -1.0f, 1.0f));
    pp_view_camera c;
    c.eye = eye;
    c.orientation = pp_quat_normalize(
        pp_quat_mul(pp_quat_axis_angle(pp_v3(0, 1, 0), yaw), pp_quat_axis_angle(pp_v3(1, 0, 0), pitch)));
    c.fov_y = fov_y;
    return c;
}

pp_view_camera pp_view_follow_camera(pp_vec3 root, const pp_view_framing *fr, pp_vec3 *smooth, bool first) {
    const float k = fr->scale;
    pp_vec3 target = pp_v3(root.x, 0.6f * k, root.z);
    if (first) *smooth = target;
    else *smooth = pp_v3_lerp(*smooth, target, 0.08f);
    pp_vec3 eye = pp_v3_add(*smooth, pp_v3(1.9f * k, 0.9f * k, -1.8f * k));
    return pp_view_camera_look_at(eye, *smooth, PP_PI / 3.0f);
}

pp_view_camera pp_view_phone_camera(pp_vec3 phone, pp_quat orientation, const pp_view_framing *fr) {
    pp_view_camera c;
    const float back = fr->scale > 1.0f ? 2.0f * (fr->scale - 1.0f) * PP_VIEW_REFERENCE_HEIGHT : 0.0f;
    c.eye = pp_v3_add(phone, pp_quat_rotate(orientation, pp_v3(0.0f, 0.0f, back)));
    c.orientation = orientation;
    c.fov_y = PP_PI / 3.0f;
    return c;
}

/* ---- shaders ---------------------------------------------------------------------- */

static const char *k_skin_vs =
    "#version 330 core\n"
    "layout(location=0) in vec3 a_pos;\n"
    "layout(location=1) in vec3 a_nrm;\n"
    "layout(location=2) in vec4 a_col;\n"
    "layout(location=3) in uvec4 a_joints;\n"
    "layout(location=4) in vec4 a_weights;\n"
    "layout(location=5) in vec2 a_uv;\n"
    "uniform samplerBuffer u_skin;\n"
    "uniform mat4 u_vp;\n"
    "uniform float u_extrude;\n"
    "out vec3 v_nrm; out vec4 v_col; out vec3 v_world; out vec2 v_uv;\n"
    "mat4 joint(uint j) {\n"
    "  int b = int(j) * 4;\n"
    "  return mat4(texelFetch(u_skin, b), texelFetch(u_skin, b + 1), texelFetch(u_skin, b + 2), texelFetch(u_skin, b + 3));\n"
    "}\n"
    "void main() {\n"
    "  mat4 s = a_weights.x * joint(a_joints.x) + a_weights.y * joint(a_joints.y)\n"
    "         + a_weights.z * joint(a_joints.z) + a_weights.w * joint(a_joints.w);\n"
    "  vec3 n = normalize(mat3(s) * a_nrm);\n"
    "  vec4 w = s * vec4(a_pos, 1.0);\n"
    "  w.xyz += n * u_extrude;\n"
    "  v_nrm = n; v_col = a_col; v_world = w.xyz; v_uv = a_uv;\n"
    "  gl_Position = u_vp * w;\n"
    "}\n";

static const char *k_skin_fs =
    "#version 330 core\n"
    "in vec3 v_nrm; in vec4 v_col; in vec3 v_world; in vec2 v_uv;\n"
    "uniform vec4 u_flat;\n"
    "uniform sampler2D u_tex;\n"
    "uniform int u_has_tex;\n"
    "out vec4 o_col;\n"
    "void main() {\n"
    "  if (u_flat.a > 0.0) { o_col = vec4(u_flat.rgb, 1.0); return; }\n"
    "  vec3 n = normalize(v_nrm);\n"
    "  vec3 sun = normalize(vec3(0.4, 0.85, 0.35));\n"
    "  float d = max(dot(n, sun), 0.0);\n"
    "  float hemi = 0.5 + 0.5 * n.y;\n"
    "  vec3 base = v_col.rgb;\n"
    "  if (u_has_tex != 0) base *= texture(u_tex, v_uv).rgb;\n"
    "  vec3 c = base * (0.30 + 0.25 * hemi + 0.65 * d);\n"
    "  o_col = vec4(pow(c, vec3(1.0 / 1.1)), 1.0);\n"
    "}\n";

static const char *k_ground_vs =
    "#version 330 core\n"
    "layout(location=0) in vec3 a_pos;\n"
    "uniform mat4 u_vp;\n"
    "out vec3 v_world;\n"
    "void main() { v_world = a_pos; gl_Position = u_vp * vec4(a_pos, 1.0); }\n";

static const char *k_ground_fs =
    "#version 330 core\n"
    "in vec3 v_world;\n"
    "uniform vec4 u_shadows[8];\n"
    "uniform int u_shadow_count;\n"
    "uniform vec3 u_eye;\n"
    "uniform vec3 u_sky;\n"
    "uniform float u_size;\n"
    "out vec4 o_col;\n"
    "float grid(vec2 p, float step, float width) {\n"
    "  vec2 g = abs(fract(p / step - 0.5) - 0.5) / (fwidth(p / step) + 1e-6);\n"
    "  return 1.0 - clamp(min(g.x, g.y) - width, 0.0, 1.0);\n"
    "}\n"
    "void main() {\n"
    "  vec2 p = v_world.xz;\n"
    "  vec3 c = vec3(0.56, 0.58, 0.55);\n"
    "  c = mix(c, vec3(0.42, 0.44, 0.42), grid(p, 0.1, 0.0) * 0.35);\n"
    "  c = mix(c, vec3(0.25, 0.27, 0.26), grid(p, 1.0, 0.5) * 0.8);\n"
    "  float shade = 1.0;\n"
    "  for (int i = 0; i < u_shadow_count; ++i) {\n"
    "    vec3 s = u_shadows[i].xyz; float hy = max(s.y, 0.0) / u_size;\n"
    "    float r = u_shadows[i].w * (1.0 + 0.6 * hy);\n"
    "    float d = length(p - s.xz) / r;\n"
    "    float k = exp(-2.5 * d * d) * clamp(1.0 - 0.35 * hy, 0.15, 1.0);\n"
    "    shade *= 1.0 - 0.55 * k;\n"
    "  }\n"
    "  c *= shade;\n"
    "  float dist = length(v_world - u_eye);\n"
    "  float fog = clamp((dist - 15.0) / 60.0, 0.0, 1.0);\n"
    "  o_col = vec4(mix(c, u_sky, fog), 1.0);\n"
    "}\n";

static const char *k_flat_vs =
    "#version 330 core\n"
    "layout(location=0) in vec3 a_pos;\n"
    "layout(location=1) in vec4 a_col;\n"
    "uniform mat4 u_mvp;\n"
    "out vec4 v_col;\n"
    "void main() { v_col = a_col; gl_Position = u_mvp * vec4(a_pos, 1.0); }\n";

static const char *k_flat_fs =
    "#version 330 core\n"
    "in vec4 v_col; out vec4 o_col;\n"
    "void main() { o_col = v_col; }\n";

/* ---- renderer -------------------------------------------------------------------- */

typedef struct gpu_mesh {
    GLuint vao, vbo[6], ibo;
    GLsizei index_count;
    GLuint texture;               /* 0: flat material colour */
} gpu_mesh;

typedef struct flat_vertex { float x, y, z; uint8_t rgba[4]; } flat_vertex;

struct pp_view_renderer {
    uint32_t width, height;
    const pp_view_scene *scene;
    GLuint fbo, color_rb, depth_rb;
    GLuint skin_prog, ground_prog, flat_prog;
    GLint skin_u_vp, skin_u_extrude, skin_u_flat, skin_u_skin, skin_u_tex, skin_u_has_tex;
    GLuint textures[PP_VIEW_MAX_TEXTURES];  /* 0 where the scene dropped the texture */
    uint32_t texture_count;
    GLint ground_u_vp, ground_u_shadows, ground_u_count, ground_u_eye, ground_u_sky, ground_u_size;
    float size_scale;             /* pp_view_framing scale of the scene: shadows, outline */
    GLint flat_u_mvp;
    GLuint skin_tbo, skin_tex;
    uint32_t skin_capacity;
    gpu_mesh *meshes;
    uint32_t mesh_count;
    GLuint ground_vao, ground_vbo;
    GLuint flat_vao, flat_vbo;
    flat_vertex *flat;            /* scratch for lines, text, inset */
    uint32_t flat_count, flat_cap;
};

static GLuint compile(GLenum type, const char *src, pp_diag *diag, const char *what) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "GL: %s shader does not compile: %s", what, log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

static GLuint program(const char *vs, const char *fs, pp_diag *diag, const char *what) {
    GLuint v = compile(GL_VERTEX_SHADER, vs, diag, what);
    if (!v) return 0;
    GLuint f = compile(GL_FRAGMENT_SHADER, fs, diag, what);
    if (!f) {
        glDeleteShader(v);
        return 0;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "GL: %s program does not link: %s", what, log);
        glDeleteProgram(p);
        return 0;
    }
    return p;
}

static GLuint upload_texture(const pp_view_texture *t) {
    if (!t || !t->rgba) return 0;
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    /* rows top first: glTF's v = 0 is the image's top row, which GL then samples at t = 0 */
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, (GLsizei)t->width, (GLsizei)t->height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 t->rgba);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
    return tex;
}

static void upload_mesh(gpu_mesh *g, const pp_mesh *m, GLuint texture) {
    glGenVertexArrays(1, &g->vao);
    glBindVertexArray(g->vao);
    glGenBuffers(6, g->vbo);
    g->texture = m->uvs ? texture : 0;
    glGenBuffers(1, &g->ibo);
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo[0]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 3 * m->vertex_count), m->positions, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, NULL);
    if (m->normals) {
        glBindBuffer(GL_ARRAY_BUFFER, g->vbo[1]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 3 * m->vertex_count), m->normals, GL_STATIC_DRAW);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, NULL);
    } else {
        glDisableVertexAttribArray(1);
        glVertexAttrib3f(1, 0.0f, 1.0f, 0.0f);
    }
    if (m->colors) {
        glBindBuffer(GL_ARRAY_BUFFER, g->vbo[2]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(4 * m->vertex_count), m->colors, GL_STATIC_DRAW);
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, NULL);
    } else {
        glDisableVertexAttribArray(2);
    }
    if (m->uvs) {
        glBindBuffer(GL_ARRAY_BUFFER, g->vbo[5]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 2 * m->vertex_count), m->uvs, GL_STATIC_DRAW);
        glEnableVertexAttribArray(5);
        glVertexAttribPointer(5, 2, GL_FLOAT, GL_FALSE, 0, NULL);
    } else {
        glDisableVertexAttribArray(5);
    }
    if (m->joints && m->weights) {
        glBindBuffer(GL_ARRAY_BUFFER, g->vbo[3]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(uint16_t) * 4 * m->vertex_count), m->joints, GL_STATIC_DRAW);
        glEnableVertexAttribArray(3);
        glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, 0, NULL);
        glBindBuffer(GL_ARRAY_BUFFER, g->vbo[4]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 4 * m->vertex_count), m->weights, GL_STATIC_DRAW);
        glEnableVertexAttribArray(4);
        glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, 0, NULL);
    } else {
        glDisableVertexAttribArray(3);
        glDisableVertexAttribArray(4);
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(sizeof(uint32_t) * m->index_count), m->indices, GL_STATIC_DRAW);
    g->index_count = (GLsizei)m->index_count;
    glBindVertexArray(0);
}

pp_result pp_view_renderer_create(uint32_t width, uint32_t height, const pp_view_scene *scene, pp_view_renderer **out,
                                  pp_diag *diag) {
    *out = NULL;
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "size %ux%u: want 16..8192 per side", width, height);
    pp_view_renderer *r = (pp_view_renderer *)calloc(1, sizeof *r);
    if (!r) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    r->width = width;
    r->height = height;
    r->scene = scene;
    pp_result res = PP_OK;
    r->skin_prog = program(k_skin_vs, k_skin_fs, diag, "skinning");
    r->ground_prog = r->skin_prog ? program(k_ground_vs, k_ground_fs, diag, "ground") : 0;
    r->flat_prog = r->ground_prog ? program(k_flat_vs, k_flat_fs, diag, "overlay") : 0;
    if (!r->flat_prog) {
        res = PP_ERR_INTERNAL;
        goto fail;
    }
    r->skin_u_vp = glGetUniformLocation(r->skin_prog, "u_vp");
    r->skin_u_extrude = glGetUniformLocation(r->skin_prog, "u_extrude");
    r->skin_u_flat = glGetUniformLocation(r->skin_prog, "u_flat");
    r->skin_u_skin = glGetUniformLocation(r->skin_prog, "u_skin");
    r->skin_u_tex = glGetUniformLocation(r->skin_prog, "u_tex");
    r->skin_u_has_tex = glGetUniformLocation(r->skin_prog, "u_has_tex");
    r->ground_u_vp = glGetUniformLocation(r->ground_prog, "u_vp");
    r->ground_u_shadows = glGetUniformLocation(r->ground_prog, "u_shadows");
    r->ground_u_count = glGetUniformLocation(r->ground_prog, "u_shadow_count");
    r->ground_u_eye = glGetUniformLocation(r->ground_prog, "u_eye");
    r->ground_u_sky = glGetUniformLocation(r->ground_prog, "u_sky");
    r->ground_u_size = glGetUniformLocation(r->ground_prog, "u_size");
    {
        pp_vec3 lo, hi;
        pp_view_scene_bounds(scene, &lo, &hi);
        r->size_scale = pp_view_framing_from_bounds(lo, hi).scale;
    }
    r->flat_u_mvp = glGetUniformLocation(r->flat_prog, "u_mvp");

    glGenFramebuffers(1, &r->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glGenRenderbuffers(1, &r->color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, r->color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, (GLsizei)width, (GLsizei)height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->color_rb);
    glGenRenderbuffers(1, &r->depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, r->depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, (GLsizei)width, (GLsizei)height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r->depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        res = pp_diag_set(diag, PP_ERR_INTERNAL, NULL, 0, 0, "GL: offscreen framebuffer %ux%u incomplete", width, height);
        goto fail;
    }

    uint32_t nm = pp_view_scene_mesh_count(scene);
    r->meshes = (gpu_mesh *)calloc(nm ? nm : 1, sizeof *r->meshes);
    r->flat_cap = 1u << 16;
    r->flat = (flat_vertex *)malloc(sizeof(flat_vertex) * r->flat_cap);
    if (!r->meshes || !r->flat) {
        res = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
        goto fail;
    }
    r->texture_count = pp_view_scene_texture_count(scene);
    if (r->texture_count > PP_VIEW_MAX_TEXTURES) r->texture_count = PP_VIEW_MAX_TEXTURES;
    for (uint32_t i = 0; i < r->texture_count; ++i) r->textures[i] = upload_texture(pp_view_scene_texture(scene, i));
    for (uint32_t i = 0; i < nm; ++i) {
        const pp_mesh *m = pp_view_scene_mesh(scene, i);
        GLuint tex = m->texture >= 0 && (uint32_t)m->texture < r->texture_count ? r->textures[m->texture] : 0;
        upload_mesh(&r->meshes[i], m, tex);
    }
    r->mesh_count = nm;

    glGenBuffers(1, &r->skin_tbo);
    glGenTextures(1, &r->skin_tex);

    glGenVertexArrays(1, &r->ground_vao);
    glGenBuffers(1, &r->ground_vbo);
    glBindVertexArray(r->ground_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * 18, NULL, GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, NULL);

    glGenVertexArrays(1, &r->flat_vao);
    glGenBuffers(1, &r->flat_vbo);
    glBindVertexArray(r->flat_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->flat_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(flat_vertex), NULL);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(flat_vertex), (const void *)(3 * sizeof(float)));
    glBindVertexArray(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    *out = r;
    return PP_OK;
fail:
    pp_view_renderer_destroy(r);
    return res;
}

void pp_view_renderer_destroy(pp_view_renderer *r) {
    if (!r) return;
    for (uint32_t i = 0; i < r->mesh_count; ++i) {
        glDeleteVertexArrays(1, &r->meshes[i].vao);
        glDeleteBuffers(6, r->meshes[i].vbo);
        glDeleteBuffers(1, &r->meshes[i].ibo);
    }
    for (uint32_t i = 0; i < r->texture_count; ++i)
        if (r->textures[i]) glDeleteTextures(1, &r->textures[i]);
    free(r->meshes);
    free(r->flat);
    if (r->skin_tex) glDeleteTextures(1, &r->skin_tex);
    if (r->skin_tbo) glDeleteBuffers(1, &r->skin_tbo);
    if (r->ground_vao) glDeleteVertexArrays(1, &r->ground_vao);
    if (r->ground_vbo) glDeleteBuffers(1, &r->ground_vbo);
    if (r->flat_vao) glDeleteVertexArrays(1, &r->flat_vao);
    if (r->flat_vbo) glDeleteBuffers(1, &r->flat_vbo);
    if (r->fbo) glDeleteFramebuffers(1, &r->fbo);
    if (r->color_rb) glDeleteRenderbuffers(1, &r->color_rb);
    if (r->depth_rb) glDeleteRenderbuffers(1, &r->depth_rb);
    if (r->skin_prog) glDeleteProgram(r->skin_prog);
    if (r->ground_prog) glDeleteProgram(r->ground_prog);
    if (r->flat_prog) glDeleteProgram(r->flat_prog);
    free(r);
}

uint32_t pp_view_render_width(const pp_view_renderer *r) { return r->width; }
uint32_t pp_view_render_height(const pp_view_renderer *r) { return r->height; }

/* ---- overlay helpers -------------------------------------------------------------- */

static void flat_push(pp_view_renderer *r, float x, float y, float z, const uint8_t c[4]) {
    if (r->flat_count >= r->flat_cap) return;
    flat_vertex *v = &r->flat[r->flat_count++];
    v->x = x;
    v->y = y;
    v->z = z;
    memcpy(v->rgba, c, 4);
}

static void flat_rect(pp_view_renderer *r, float x0, float y0, float x1, float y1, const uint8_t c[4]) {
    flat_push(r, x0, y0, 0, c);
    flat_push(r, x1, y0, 0, c);
    flat_push(r, x1, y1, 0, c);
    flat_push(r, x0, y0, 0, c);
    flat_push(r, x1, y1, 0, c);
    flat_push(r, x0, y1, 0, c);
}

static void flat_draw(pp_view_renderer *r, GLenum mode, const pp_mat4 *mvp) {
    if (r->flat_count == 0) return;
    glUseProgram(r->flat_prog);
    glUniformMatrix4fv(r->flat_u_mvp, 1, GL_FALSE, mvp->m);
    glBindVertexArray(r->flat_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->flat_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(flat_vertex) * r->flat_count), r->flat, GL_STREAM_DRAW);
    glDrawArrays(mode, 0, (GLsizei)r->flat_count);
    r->flat_count = 0;
}

/* Pixel-space orthographic projection, y down. */
static pp_mat4 ortho_pixels(uint32_t w, uint32_t h) {
    pp_mat4 m = pp_mat4_identity();
    m.m[0] = 2.0f / (float)w;
    m.m[5] = -2.0f / (float)h;
    m.m[12] = -1.0f;
    m.m[13] = 1.0f;
    return m;
}

/* Text through stb_easy_font quads (converted to triangles). */
static void text(pp_view_renderer *r, float x, float y, float scale, const char *s, const uint8_t c[4]) {
    static char line[1024];
    static float quads[4 * 4 * 4000]; /* 16 bytes per vertex in stb's layout: x y z + colour */
    float ly = y;
    while (*s) {
        size_t n = strcspn(s, "\n");
        size_t k = n < sizeof line - 1 ? n : sizeof line - 1;
        memcpy(line, s, k);
        line[k] = '\0';
        unsigned char col[4] = {c[0], c[1], c[2], c[3]};
        int nq = stb_easy_font_print(0, 0, line, col, quads, (int)sizeof quads);
        for (int q = 0; q < nq; ++q) {
            float *v = &quads[q * 16];
            float x0 = x + v[0] * scale, y0 = ly + v[1] * scale, x1 = x + v[8] * scale, y1 = ly + v[9] * scale;
            flat_rect(r, x0, y0, x1, y1, c);
        }
        ly += 12.0f * scale;
        s += n;
        if (*s == '\n') ++s;
    }
}

/* Window pixels (origin top left) of world point p through vp; false behind the camera or
 * off screen. */
static bool project(const pp_mat4 *vp, pp_vec3 p, uint32_t width, uint32_t height, float *out_x, float *out_y) {
    const float *m = vp->m;
    const float cx = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12];
    const float cy = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
    const float cw = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
    if (!(cw > 1e-4f)) return false;
    const float nx = cx / cw, ny = cy / cw;
    if (!(fabsf(nx) <= 1.0f && fabsf(ny) <= 1.0f)) return false;
    *out_x = (nx * 0.5f + 0.5f) * (float)width;
    *out_y = (0.5f - ny * 0.5f) * (float)height;
    return true;
}

static void text_box(pp_view_renderer *r, float x, float y, float scale, const char *s, const uint8_t fg[4]) {
    /* panel behind the lines */
    int lines = 0, widest = 0;
    const char *p = s;
    while (*p) {
        size_t n = strcspn(p, "\n");
        char buf[512];
        size_t k = n < sizeof buf - 1 ? n : sizeof buf - 1;
        memcpy(buf, p, k);
        buf[k] = '\0';
        int w = stb_easy_font_width(buf);
        if (w > widest) widest = w;
        ++lines;
        p += n;
        if (*p == '\n') ++p;
    }
    if (lines == 0) return;
    static const uint8_t bg[4] = {20, 22, 26, 170};
    flat_rect(r, x - 6, y - 5, x + (float)widest * scale + 6, y + (float)lines * 12.0f * scale + 2, bg);
    text(r, x, y, scale, s, fg);
}

/* ---- frame ------------------------------------------------------------------------ */

static void upload_skin(pp_view_renderer *r, const pp_view_scene_frame *f) {
    glBindBuffer(GL_TEXTURE_BUFFER, r->skin_tbo);
    glBufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)(sizeof(pp_mat4) * (f->joint_count ? f->joint_count : 1)), f->skin,
                 GL_STREAM_DRAW);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_BUFFER, r->skin_tex);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, r->skin_tbo);
}

static void draw_meshes(pp_view_renderer *r, const pp_mat4 *vp, float extrude, const float flat[4]) {
    glUseProgram(r->skin_prog);
    glUniformMatrix4fv(r->skin_u_vp, 1, GL_FALSE, vp->m);
    glUniform1f(r->skin_u_extrude, extrude);
    glUniform4fv(r->skin_u_flat, 1, flat);
    glUniform1i(r->skin_u_skin, 0);
    glUniform1i(r->skin_u_tex, 1);
    for (uint32_t i = 0; i < r->mesh_count; ++i) {
        const pp_mesh *m = pp_view_scene_mesh(r->scene, i);
        glBindVertexArray(r->meshes[i].vao);
        /* glTF base colour = texture * vertex colour: white under a texture, the material
         * beige on an untextured mesh without colours */
        const GLuint tex = r->meshes[i].texture;
        glUniform1i(r->skin_u_has_tex, tex ? 1 : 0);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, tex);
        glActiveTexture(GL_TEXTURE0);
        if (!m->colors) {
            if (tex) glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);
            else glVertexAttrib4f(2, 0.85f, 0.72f, 0.55f, 1.0f);
        }
        if (!m->uvs) glVertexAttrib2f(5, 0.0f, 0.0f);
        if (!(m->joints && m->weights)) {
            glVertexAttribI4ui(3, m->rigid_joint >= 0 ? (GLuint)m->rigid_joint : 0u, 0, 0, 0);
            glVertexAttrib4f(4, 1, 0, 0, 0);
        }
        glDrawElements(GL_TRIANGLES, r->meshes[i].index_count, GL_UNSIGNED_INT, NULL);
    }
    glBindVertexArray(0);
}

void pp_view_render_frame(pp_view_renderer *r, const pp_view_camera *cam, const pp_view_scene_frame *f,
                          const pp_view_draw *draw) {
    static const pp_view_draw none;
    if (!draw) draw = &none;
    const float aspect = (float)r->width / (float)r->height;
    pp_mat4 vp = pp_view_camera_view_proj(cam, aspect);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glViewport(0, 0, (GLsizei)r->width, (GLsizei)r->height);
    const float sky[3] = {0.70f, 0.80f, 0.90f};
    glClearColor(sky[0], sky[1], sky[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);

    /* ground: a large quad centred under the camera */
    {
        const float ext = 100.0f, cx = floorf(cam->eye.x), cz = floorf(cam->eye.z);
        float q[18] = {cx - ext, 0, cz - ext, cx + ext, 0, cz - ext, cx + ext, 0, cz + ext,
                       cx - ext, 0, cz - ext, cx + ext, 0, cz + ext, cx - ext, 0, cz + ext};
        glUseProgram(r->ground_prog);
        glUniformMatrix4fv(r->ground_u_vp, 1, GL_FALSE, vp.m);
        float sh[PP_VIEW_MAX_SHADOWS * 4];
        memset(sh, 0, sizeof sh);
        int count = 0;
        if (f && !draw->hide_character) {
            for (uint32_t i = 0; i < f->shadow_count && i < PP_VIEW_MAX_SHADOWS; ++i) {
                sh[count * 4 + 0] = f->shadows[i].x;
                sh[count * 4 + 1] = f->shadows[i].y;
                sh[count * 4 + 2] = f->shadows[i].z;
                sh[count * 4 + 3] = f->shadow_radius[i];
                ++count;
            }
        }
        glUniform4fv(r->ground_u_shadows, PP_VIEW_MAX_SHADOWS, sh);
        glUniform1i(r->ground_u_count, count);
        glUniform3f(r->ground_u_eye, cam->eye.x, cam->eye.y, cam->eye.z);
        glUniform3f(r->ground_u_sky, sky[0], sky[1], sky[2]);
        glUniform1f(r->ground_u_size, r->size_scale);
        glBindVertexArray(r->ground_vao);
        glBindBuffer(GL_ARRAY_BUFFER, r->ground_vbo);
        glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof q, q);
        /* The ground never hides the character's feet (polygon offset pushes it back). */
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 1.0f);
        glDrawArrays(GL_TRIANGLES, 0, 6);
        glDisable(GL_POLYGON_OFFSET_FILL);
    }

    /* where the labels of the phone and the stick's end go (drawn with the HUD) */
    bool label_phone = false, label_end = false;
    float phone_x = 0, phone_y = 0, end_x = 0, end_y = 0;
    if (f && !draw->hide_character && f->joint_count > 0) {
        upload_skin(r, f);
        if (f->pointing && !f->held) {
            const float outline[4] = {1.0f, 0.85f, 0.2f, 1.0f};
            glEnable(GL_CULL_FACE);
            glCullFace(GL_FRONT);
            draw_meshes(r, &vp, 0.012f * r->size_scale, outline);
            glDisable(GL_CULL_FACE);
        }
        const float lit[4] = {0, 0, 0, 0};
        draw_meshes(r, &vp, 0.0f, lit);
        if (f->held || draw->draw_phone) {
            static const uint8_t stick[4] = {250, 250, 255, 255};
            static const uint8_t phone[4] = {40, 40, 50, 255};
            pp_vec3 a = f->phone;
            if (!draw->draw_phone) {
                /* seen through the phone: start just below the screen centre (of the phone,
                 * not of a camera pulled back behind it for a large character) */
                pp_vec3 down = pp_quat_rotate(cam->orientation, pp_v3(0, -0.04f, -0.12f));
                a = pp_v3_add(f->phone, down);
            }
            if (f->held) {
                flat_push(r, a.x, a.y, a.z, stick);
                flat_push(r, f->grab_point.x, f->grab_point.y, f->grab_point.z, stick);
                glLineWidth(2.0f);
                flat_draw(r, GL_LINES, &vp);
                label_end = project(&vp, f->grab_point, r->width, r->height, &end_x, &end_y);
            }
            if (draw->draw_phone) {
                const float s = 0.04f;
                pp_vec3 p = f->phone;
                /* a small cross-shaped marker where the phone is */
                flat_push(r, p.x - s, p.y, p.z, phone);
                flat_push(r, p.x + s, p.y, p.z, phone);
                flat_push(r, p.x, p.y - s, p.z, phone);
                flat_push(r, p.x, p.y + s, p.z, phone);
                flat_push(r, p.x, p.y, p.z - s, phone);
                flat_push(r, p.x, p.y, p.z + s, phone);
                flat_draw(r, GL_LINES, &vp);
                label_phone = project(&vp, p, r->width, r->height, &phone_x, &phone_y);
            }
        }
    }

    /* HUD */
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    pp_mat4 ortho = ortho_pixels(r->width, r->height);
    const float scale = r->height >= 600 ? 2.0f : 1.0f;
    static const uint8_t fg[4] = {235, 240, 245, 255};
    if (!draw->hide_hud && draw->hud_text && draw->hud_text[0]) text_box(r, 12, 12, scale, draw->hud_text, fg);
    if (!draw->hide_hud && (label_phone || label_end)) {
        /* the left one of the two points is labelled on its left, the other on its right,
         * so the labels never cover each other */
        const bool phone_left = label_phone && label_end && phone_x < end_x;
        const float wp = (float)stb_easy_font_width((char *)"phone") * scale;
        const float we = (float)stb_easy_font_width((char *)"stick end") * scale;
        if (label_phone)
            text_box(r, phone_left ? phone_x - 14.0f - wp : phone_x + 10.0f, phone_y - 6.0f * scale, scale, "phone", fg);
        if (label_end)
            text_box(r, label_phone && !phone_left ? end_x - 14.0f - we : end_x + 10.0f, end_y - 6.0f * scale, scale,
                     "stick end", fg);
    }
    if (!draw->hide_hud && draw->help_text) {
        text_box(r, 12, (float)r->height * 0.5f, scale, draw->help_text, fg);
    }
    if (!draw->hide_hud && draw->qr && draw->qr_width > 0 && draw->qr_width <= 177) {
        /* integer pixels per module, at most a third of the frame's height, 4-module quiet
         * zone (what phone cameras need to lock on) */
        const uint32_t n = draw->qr_width, total = n + 8;
        uint32_t px = (uint32_t)((float)r->height * 0.34f) / total;
        if (px < 2) px = 2;
        const float side = (float)(px * total), x0 = (float)r->width - side - 14,
                    y0 = (float)r->height - side - 14 - (draw->qr_caption ? 14.0f * scale : 0.0f);
        static const uint8_t white[4] = {255, 255, 255, 255}, black[4] = {0, 0, 0, 255};
        flat_rect(r, x0, y0, x0 + side, y0 + side, white);
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x)
                if (draw->qr[y * n + x]) {
                    const float mx = x0 + (float)((x + 4) * px), my = y0 + (float)((y + 4) * px);
                    flat_rect(r, mx, my, mx + (float)px, my + (float)px, black);
                }
        if (draw->qr_caption) text_box(r, x0, y0 + side + 6, scale, draw->qr_caption, fg);
        flat_draw(r, GL_TRIANGLES, &ortho);
    }
    uint32_t bn = 0;
    const float *bv = NULL;
    float umin[2], umax[2];
    if (!draw->hide_hud && draw->inset && f && pp_view_scene_border(r->scene, &bn, &bv, umin, umax) && bn >= 3) {
        const float side = (float)r->height * 0.28f, x0 = (float)r->width - side - 14, y0 = 14;
        static const uint8_t panel[4] = {20, 22, 26, 170}, line[4] = {120, 200, 255, 255};
        static const uint8_t ucol[4] = {255, 90, 80, 255}, pcol[4] = {120, 255, 120, 255};
        /* the caption at an integer font scale, in as many lines as the inset's width needs
         * (two at 640x360) */
        const char *caption = "u: speed > height ^";
        if ((float)stb_easy_font_width((char *)caption) * scale > side + 6.0f) caption = "u: speed >\n   height ^";
        const float caption_lines = strchr(caption, '\n') ? 2.0f : 1.0f;
        flat_rect(r, x0 - 6, y0 - 6, x0 + side + 6, y0 + side + 8 + 12 * scale * caption_lines, panel);
        flat_draw(r, GL_TRIANGLES, &ortho);
        /* x = speed (normalised), y = height, up */
        float sx = umax[0] > umin[0] ? umax[0] - umin[0] : 1.0f, sy = umax[1] > umin[1] ? umax[1] - umin[1] : 1.0f;
        for (uint32_t i = 0; i < bn; ++i) {
            uint32_t j = (i + 1) % bn;
            float ax = x0 + (bv[i * 2] - umin[0]) / sx * side, ay = y0 + side - (bv[i * 2 + 1] - umin[1]) / sy * side;
            float bx = x0 + (bv[j * 2] - umin[0]) / sx * side, by = y0 + side - (bv[j * 2 + 1] - umin[1]) / sy * side;
            flat_push(r, ax, ay, 0, line);
            flat_push(r, bx, by, 0, line);
        }
        flat_draw(r, GL_LINES, &ortho);
        /* the input's marker only in a state that uses the blend space (p_dim > 0) */
        if (f->p_dim > 0) {
        float ux = x0 + pp_clampf((f->u[0] - umin[0]) / sx, -0.1f, 1.1f) * side;
        float uy = y0 + side - pp_clampf((f->u[1] - umin[1]) / sy, -0.1f, 1.1f) * side;
        float px = x0 + pp_clampf((f->u_projected[0] - umin[0]) / sx, -0.1f, 1.1f) * side;
        float py = y0 + side - pp_clampf((f->u_projected[1] - umin[1]) / sy, -0.1f, 1.1f) * side;
        flat_push(r, ux, uy, 0, ucol);
        flat_push(r, px, py, 0, ucol);
        flat_draw(r, GL_LINES, &ortho);
        flat_rect(r, ux - 4, uy - 4, ux + 4, uy + 4, ucol);
        flat_rect(r, px - 3, py - 3, px + 3, py + 3, pcol);
        }
        text(r, x0, y0 + side + 8, scale, caption, fg);
    }
    flat_draw(r, GL_TRIANGLES, &ortho);
    glDisable(GL_BLEND);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void pp_view_render_finish(pp_view_renderer *r) {
    (void)r;
    glFinish();
}

void pp_view_render_read(pp_view_renderer *r, uint8_t *out) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, (GLsizei)r->width, (GLsizei)r->height, GL_RGBA, GL_UNSIGNED_BYTE, out);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    /* GL's first row is the bottom one: flip in place. */
    const size_t row = (size_t)r->width * 4;
    uint8_t tmp[4 * 8192];
    for (uint32_t y = 0; y < r->height / 2; ++y) {
        uint8_t *a = out + (size_t)y * row, *b = out + (size_t)(r->height - 1 - y) * row;
        memcpy(tmp, a, row);
        memcpy(a, b, row);
        memcpy(b, tmp, row);
    }
}

void pp_view_render_blit(pp_view_renderer *r, int ww, int wh) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, (GLint)r->width, (GLint)r->height, 0, 0, ww, wh, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

/* ---- EGL surfaceless -------------------------------------------------------------- */

struct pp_view_egl {
    EGLDisplay display;
    EGLContext context;
};

pp_result pp_view_egl_create(pp_view_egl **out, pp_diag *diag) {
    *out = NULL;
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: no EGL_MESA_platform_surfaceless (no Mesa EGL)");
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (d == EGL_NO_DISPLAY) return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: no surfaceless display");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor))
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: eglInitialize failed (0x%x)", (unsigned)eglGetError());
    if (!eglBindAPI(EGL_OPENGL_API)) {
        eglTerminate(d);
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: no desktop OpenGL API");
    }
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext c = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attrs);
    if (c == EGL_NO_CONTEXT) {
        eglTerminate(d);
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: cannot create a GL 3.3 core context (0x%x)",
                           (unsigned)eglGetError());
    }
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        eglDestroyContext(d, c);
        eglTerminate(d);
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "EGL: cannot make the context current");
    }
    pp_view_egl *e = (pp_view_egl *)calloc(1, sizeof *e);
    if (!e) {
        eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(d, c);
        eglTerminate(d);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    }
    e->display = d;
    e->context = c;
    *out = e;
    return PP_OK;
}

void pp_view_egl_destroy(pp_view_egl *e) {
    if (!e) return;
    eglMakeCurrent(e->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(e->display, e->context);
    /* No eglTerminate: the display is a per-process singleton that another context may
     * still use, and terminating it unloads the Mesa driver, whose few bytes of internal
     * allocations LeakSanitizer then reports as leaks of an unknown module. */
    free(e);
}

const char *pp_view_gl_description(char *buf, size_t cap) {
    const char *ren = (const char *)glGetString(GL_RENDERER), *ver = (const char *)glGetString(GL_VERSION);
    snprintf(buf, cap, "%s | %s", ren ? ren : "?", ver ? ver : "?");
    return buf;
}
