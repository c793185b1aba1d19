/* pp_inspect.c: puppet-bake --inspect (see pp_inspect.h). Everything is gathered first
 * (import, animation list), then printed, so a failure prints nothing. */
#include "pp_inspect.h"
#include "pp_rig.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pp_analysis.h"
#include "pp_bvh.h"
#include "pp_import.h"

static int ends_with_ci(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    if (m > n) return 0;
    for (size_t i = 0; i < m; ++i)
        if (tolower((unsigned char)s[n - m + i]) != tolower((unsigned char)suffix[i])) return 0;
    return 1;
}

static void json_str(FILE *out, const char *s) {
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        if (*p == '"' || *p == '\\') fprintf(out, "\\%c", *p);
        else if (*p < 0x20) fprintf(out, "\\u%04x", *p);
        else fputc(*p, out);
    }
    fputc('"', out);
}

/* Rounds for printing so text and JSON do not show float noise (-0 becomes 0). */
static double r4(float v) {
    double d = floor((double)v * 10000.0 + 0.5) / 10000.0;
    return d == 0.0 ? 0.0 : d;
}

typedef struct inspect_data {
    const char *path;
    int bvh;
    pp_imported *imp;
    pp_import_animation_info *anims;
    uint32_t anim_count;
    const char *unit_reason;
    char unit_buf[160];
    float *height;     /* [joint_count] rest height above the lowest joint */
    int *depth;        /* [joint_count] */
    float figure_height;
    int32_t feet[2];
    const char *feet_how;
    pp_feet_report detected;       /* from the clips (pp_analysis_detect_feet) */
    int detected_ok;
    uint8_t *facing;               /* [anim_count] pp_facing of each animation (0 when unusable) */
    float *travel;                 /* [anim_count] m/s */
    pp_facing forward;             /* the most common facing of the moving animations */
} inspect_data;

static const char *joint_name(const inspect_data *d, int32_t j) {
    return j >= 0 && (uint32_t)j < d->imp->skeleton.joint_count ? d->imp->skeleton.joint_names[j] : NULL;
}

static void print_text(const inspect_data *d, FILE *out) {
    const pp_imported *imp = d->imp;
    const pp_skeleton *sk = &imp->skeleton;
    fprintf(out, "%s: %s\n", d->path, d->bvh ? "BVH motion capture" : "glTF 2.0");
    fprintf(out, "unit scale: %g (%s); rest height %.3f m\n", (double)imp->unit_scale, d->unit_reason,
            (double)d->figure_height);
    fprintf(out, "\nanimations: %u%s\n", d->anim_count,
            d->anim_count ? " (select with animation: INDEX or NAME; several: animation: [i, j] or all)" : "");
    for (uint32_t i = 0; i < d->anim_count; ++i) {
        const pp_import_animation_info *a = &d->anims[i];
        fprintf(out, "  %3u  %-32s %8.3f s  %6u %s  %4u channels", i, a->name[0] ? a->name : d->bvh ? "(the BVH motion)" : "(unnamed)",
                r4(a->duration), a->frame_count, d->bvh ? "frames" : "keys  ", a->channel_count);
        if (d->bvh) fprintf(out, "  (%.4g fps)", a->frame_time > 0.0f ? 1.0 / (double)a->frame_time : 0.0);
        if (a->error) fprintf(out, "  UNUSABLE: %s", a->error);
        fputc('\n', out);
    }
    fprintf(out, "\njoints: %u (rest offset from the parent, m; rest height above the lowest joint, m)\n",
            sk->joint_count);
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        pp_vec3 t = sk->rest[j].translation;
        fprintf(out, "  %*s%s  offset (%.4g, %.4g, %.4g)  height %.4g\n", 2 * d->depth[j], "", sk->joint_names[j],
                r4(t.x), r4(t.y), r4(t.z), r4(d->height[j]));
    }
    fprintf(out, "\nroot (motion joint): %s\n", joint_name(d, imp->root_joint) ? joint_name(d, imp->root_joint) : "(none)");
    fprintf(out, "feet (%s): left %s, right %s\n", d->feet_how, joint_name(d, d->feet[0]) ? joint_name(d, d->feet[0]) : "(none)",
            joint_name(d, d->feet[1]) ? joint_name(d, d->feet[1]) : "(none)");
    if (d->detected_ok) {
        fprintf(out, "feet (detected from the clips, what the bake uses without character.feet): %u:", d->detected.count);
        for (uint32_t k = 0; k < d->detected.count; ++k)
            fprintf(out, "%s %s (lowest %.3f m)", k ? "," : "", joint_name(d, d->detected.joints[k]),
                    (double)d->detected.lowest[k]);
        fprintf(out, "%s\n", d->detected.count ? "" : " none (no joint chain reaches the ground in the clips)");
        fprintf(out, "facing: the moving clips walk %s (character.forward: auto turns it to +z)\n",
                pp_facing_name(d->forward));
        for (uint32_t i = 0; i < d->anim_count; ++i)
            if (d->facing[i] != PP_FACING_NONE && d->facing[i] != d->forward)
                fprintf(out, "  animation %u '%s' walks %s (%.2f m/s)\n", i, d->anims[i].name, pp_facing_name((pp_facing)d->facing[i]),
                        (double)d->travel[i]);
    }
    fprintf(out, "hands: left %s, right %s\n", joint_name(d, imp->left_hand) ? joint_name(d, imp->left_hand) : "(none)",
            joint_name(d, imp->right_hand) ? joint_name(d, imp->right_hand) : "(none)");
    fprintf(out, "\nmeshes: %u\n", imp->mesh_count);
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        const pp_mesh *m = &imp->meshes[i];
        fprintf(out, "  %3u  %-32s %7u vertices %7u triangles  ", i, m->name ? m->name : "", m->vertex_count,
                m->index_count / 3);
        if (m->rigid_joint >= 0) fprintf(out, "rigid on '%s'", joint_name(d, m->rigid_joint));
        else fprintf(out, "skinned");
        if (m->texture >= 0) fprintf(out, ", texture %d", m->texture);
        fputc('\n', out);
    }
    fprintf(out, "textures: %u\n", imp->texture_count);
    for (uint32_t i = 0; i < imp->texture_count; ++i)
        fprintf(out, "  %3u  %u x %u, %u channels\n", i, imp->textures[i].width, imp->textures[i].height,
                imp->textures[i].channels);
    if (imp->warning_count) {
        fprintf(out, "\nimport warnings: %u\n", imp->warning_count);
        for (uint32_t i = 0; i < imp->warning_count; ++i) fprintf(out, "  %s\n", imp->warnings[i]);
    }
}

static void json_joint_or_null(FILE *out, const inspect_data *d, int32_t j) {
    const char *n = joint_name(d, j);
    if (n) json_str(out, n);
    else fputs("null", out);
}

static void print_json(const inspect_data *d, FILE *out) {
    const pp_imported *imp = d->imp;
    const pp_skeleton *sk = &imp->skeleton;
    fputs("{\"file\": ", out);
    json_str(out, d->path);
    fprintf(out, ", \"kind\": \"%s\", \"unit_scale\": %.9g, \"unit_reason\": ", d->bvh ? "bvh" : "gltf",
            (double)imp->unit_scale);
    json_str(out, d->unit_reason);
    fprintf(out, ", \"height\": %.6g,\n \"animations\": [", (double)d->figure_height);
    for (uint32_t i = 0; i < d->anim_count; ++i) {
        const pp_import_animation_info *a = &d->anims[i];
        fprintf(out, "%s\n  {\"index\": %u, \"name\": ", i ? "," : "", i);
        json_str(out, a->name);
        fprintf(out, ", \"duration\": %.6g, \"frames\": %u, \"channels\": %u", (double)a->duration, a->frame_count,
                a->channel_count);
        if (d->bvh) fprintf(out, ", \"frame_time\": %.9g", (double)a->frame_time);
        fputs(", \"error\": ", out);
        if (a->error) json_str(out, a->error);
        else fputs("null", out);
        fputc('}', out);
    }
    fputs("],\n \"joints\": [", out);
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        pp_vec3 t = sk->rest[j].translation;
        fprintf(out, "%s\n  {\"index\": %u, \"name\": ", j ? "," : "", j);
        json_str(out, sk->joint_names[j]);
        fputs(", \"parent\": ", out);
        if (sk->parents[j] >= 0) json_str(out, sk->joint_names[sk->parents[j]]);
        else fputs("null", out);
        fprintf(out, ", \"depth\": %d, \"offset\": [%.6g, %.6g, %.6g], \"height\": %.6g}", d->depth[j], r4(t.x), r4(t.y),
                r4(t.z), r4(d->height[j]));
    }
    fputs("],\n \"root\": ", out);
    json_joint_or_null(out, d, imp->root_joint);
    fputs(", \"feet\": {\"left\": ", out);
    json_joint_or_null(out, d, d->feet[0]);
    fputs(", \"right\": ", out);
    json_joint_or_null(out, d, d->feet[1]);
    fprintf(out, ", \"how\": \"%s\", \"detected\": [", d->feet_how);
    for (uint32_t k = 0; d->detected_ok && k < d->detected.count; ++k) {
        if (k) fputs(", ", out);
        json_joint_or_null(out, d, d->detected.joints[k]);
    }
    fprintf(out, "]}, \"forward\": \"%s\", \"hands\": {\"left\": ", d->detected_ok ? pp_facing_name(d->forward) : "none");
    json_joint_or_null(out, d, imp->left_hand);
    fputs(", \"right\": ", out);
    json_joint_or_null(out, d, imp->right_hand);
    fputs("},\n \"meshes\": [", out);
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        const pp_mesh *m = &imp->meshes[i];
        fprintf(out, "%s\n  {\"name\": ", i ? "," : "");
        json_str(out, m->name ? m->name : "");
        fprintf(out, ", \"vertices\": %u, \"triangles\": %u, \"skinned\": %s, \"rigid_joint\": ", m->vertex_count,
                m->index_count / 3, m->rigid_joint >= 0 ? "false" : "true");
        json_joint_or_null(out, d, m->rigid_joint);
        fprintf(out, ", \"texture\": %d}", m->texture);
    }
    fputs("],\n \"textures\": [", out);
    for (uint32_t i = 0; i < imp->texture_count; ++i)
        fprintf(out, "%s{\"width\": %u, \"height\": %u, \"channels\": %u}", i ? ", " : "", imp->textures[i].width,
                imp->textures[i].height, imp->textures[i].channels);
    fputs("],\n \"warnings\": [", out);
    for (uint32_t i = 0; i < imp->warning_count; ++i) {
        if (i) fputs(", ", out);
        json_str(out, imp->warnings[i]);
    }
    fputs("]}\n", out);
}

/* Feet and facing as the bake would find them: every usable animation imported as a clip
 * (up to 256), pp_analysis_detect_feet over all of them, each one's direction of travel
 * with those feet. Best effort: what cannot be imported is left out. */
static void detect(inspect_data *d) {
    const uint32_t n = d->anim_count < 256 ? d->anim_count : 256;
    d->facing = (uint8_t *)calloc(n + 1, 1);
    d->travel = (float *)calloc(n + 1, sizeof(float));
    uint32_t *src = (uint32_t *)calloc(n + 1, sizeof(uint32_t));
    if (!d->facing || !d->travel || !src) { free(src); return; }
    const uint32_t first = d->imp->clip_count;
    for (uint32_t i = 0; i < n; ++i) {
        if (d->anims[i].error || d->anims[i].duration <= 0.0f) continue;
        pp_import_clip_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.source_path = d->path;
        cd.animation_indices = &i;
        cd.animation_index_count = d->bvh ? 0 : 1;
        char name[32];
        snprintf(name, sizeof name, "#%u", i);
        cd.name = name;
        cd.loop = -1;
        pp_diag cdiag = {0};
        if (pp_import_clip(d->imp, &cd, &cdiag) == PP_OK) src[d->imp->clip_count - 1 - first] = i;
    }
    const uint32_t nc = d->imp->clip_count - first;
    uint8_t *deform = pp_rig_deform_mask(d->imp);
    int32_t hints[2] = {d->feet[0], d->feet[1]};
    pp_diag fd = {0};
    d->detected_ok = pp_analysis_detect_feet(&d->imp->skeleton, d->imp->clips + first, nc, deform, hints, 2,
                                             &d->detected, &fd) == PP_OK;
    free(deform);
    uint32_t votes[6] = {0};
    const float moving = fmaxf(0.05f, 0.05f * d->detected.height);
    for (uint32_t c = 0; d->detected_ok && c < nc; ++c) {
        pp_analysis_desc ad;
        memset(&ad, 0, sizeof ad);
        ad.skeleton = &d->imp->skeleton;
        ad.foot_count = d->detected.count;
        memcpy(ad.feet, d->detected.joints, sizeof ad.feet);
        pp_clip_analysis a;
        pp_diag adg = {0};
        if (pp_analysis_run(&ad, &d->imp->clips[first + c], &a, &adg) != PP_OK) continue;
        const uint32_t i = src[c];
        d->travel[i] = a.travel_speed;
        d->facing[i] = (uint8_t)(a.travel_speed > moving ? pp_facing_of(a.travel_dir) : PP_FACING_NONE);
        votes[d->facing[i]]++;
    }
    d->forward = PP_FACING_NONE;
    for (int f = PP_FACING_PZ; f <= PP_FACING_NX; ++f)
        if (votes[f] > (d->forward == PP_FACING_NONE ? 0u : votes[d->forward])) d->forward = (pp_facing)f;
    free(src);
}

pp_result pp_inspect_write(const char *path, int json, FILE *out, pp_diag *diag) {
    inspect_data d;
    memset(&d, 0, sizeof d);
    d.path = path;
    d.bvh = ends_with_ci(path, ".bvh");
    pp_import_desc desc;
    memset(&desc, 0, sizeof desc);
    pp_result r = pp_import_character(path, &desc, &d.imp, diag);
    if (r != PP_OK) return r;
    r = pp_import_animations(path, &d.anims, &d.anim_count, diag);
    const pp_skeleton *sk = &d.imp->skeleton;
    if (r == PP_OK) {
        d.height = (float *)calloc(sk->joint_count + 1, sizeof(float));
        d.depth = (int *)calloc(sk->joint_count + 1, sizeof(int));
        pp_mat4 *model = (pp_mat4 *)malloc((sk->joint_count + 1) * sizeof(pp_mat4));
        if (!d.height || !d.depth || !model) {
            r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
        } else {
            float lo = INFINITY, hi = -INFINITY;
            for (uint32_t j = 0; j < sk->joint_count; ++j) {
                pp_mat4 l = pp_mat4_from_transform(&sk->rest[j]);
                if (sk->parents[j] >= 0) {
                    pp_mat4_mul(&model[j], &model[sk->parents[j]], &l);
                    d.depth[j] = d.depth[sk->parents[j]] + 1;
                } else {
                    model[j] = l;
                }
                lo = fminf(lo, model[j].m[13]);
                hi = fmaxf(hi, model[j].m[13]);
            }
            for (uint32_t j = 0; j < sk->joint_count; ++j) d.height[j] = model[j].m[13] - lo;
            d.figure_height = hi > lo ? hi - lo : 0.0f;
        }
        free(model);
    }
    if (r == PP_OK) {
        if (d.bvh) {
            pp_bvh *b = NULL;
            const char *unit = "metres";
            if (pp_bvh_load(path, &b, NULL) == PP_OK) pp_bvh_guess_unit_scale(b, &unit);
            pp_bvh_free(b);
            snprintf(d.unit_buf, sizeof d.unit_buf, "BVH lengths look like %s (the figure nearest 1.7 m tall)", unit);
        } else if (d.imp->unit_scale != 1.0f) {
            snprintf(d.unit_buf, sizeof d.unit_buf,
                     "the skeleton is over 20 units tall: taken as centimetres; set unit_scale: 1 to keep");
        } else {
            snprintf(d.unit_buf, sizeof d.unit_buf, "glTF metres");
        }
        d.unit_reason = d.unit_buf;
        d.feet[0] = d.imp->left_foot;
        d.feet[1] = d.imp->right_foot;
        d.feet_how = "by name";
        if (d.feet[0] < 0 || d.feet[1] < 0) {
            int32_t gl = -1, gr = -1;
            pp_analysis_guess_feet(sk, &gl, &gr);
            if (d.feet[0] < 0) d.feet[0] = gl;
            if (d.feet[1] < 0) d.feet[1] = gr;
            d.feet_how = d.imp->left_foot < 0 && d.imp->right_foot < 0 ? "guessed from the skeleton"
                                                                         : "by name, the other guessed";
        }
        detect(&d);
        if (json) print_json(&d, out);
        else print_text(&d, out);
    }
    free(d.facing);
    free(d.travel);
    free(d.height);
    free(d.depth);
    free(d.anims);
    pp_import_destroy(d.imp);
    return r;
}
