/* puppet_gen.c: puppet-gen, the generator of the project's default content.
 *
 *   puppet-gen -o content/puppet/puppet.glb
 *   puppet-gen --snowman-cage -o content/snowman/snowball_cage.glb
 *   puppet-gen --snowman-rig [--bottom R --middle R --head R] -o content/snowman/snowman_rig.glb
 *   puppet-gen --all content          (all three into content/puppet and content/snowman)
 *
 * Deterministic: the same arguments give the same bytes. Writes are atomic.
 */
#include "pp_gen.h"
#include "pp_gen_motion.h"
#include "pp_gen_snowman.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: puppet-gen [--puppet | --snowman-cage | --snowman-rig [--bottom R] [--middle R] [--head R]]\n"
            "                  -o OUTPUT.glb [-q]\n"
            "       puppet-gen --all CONTENT_DIR [-q]\n"
            "\n"
            "Generates PuppetPhone's default content as glTF 2.0 binary, byte-identical on every run.\n"
            "  --puppet         the puppet: 22-joint rig, skinned body, 7 clips (default)\n"
            "  --snowman-cage   the snowball's quad cage for Catmull-Clark refinement\n"
            "  --snowman-rig    the snowman rig template; ball radii in metres\n"
            "                   (defaults: --bottom 0.25 --middle 0.18 --head 0.13)\n"
            "  --all DIR        writes DIR/puppet/puppet.glb, DIR/snowman/snowball_cage.glb,\n"
            "                   DIR/snowman/snowman_rig.glb\n"
            "  -o PATH          output file (written atomically)\n"
            "  -q               quiet: no summary on stdout\n"
            "  --stats          measure each clip (FK): stance-foot speed, pelvis height, lowest vertex\n"
            "  --help, --version\n");
}

static int parse_radius(const char *opt, const char *s, float *out) {
    char *end = NULL;
    errno = 0;
    double v = s ? strtod(s, &end) : 0.0;
    if (!s || end == s || *end != '\0' || errno != 0 || !isfinite(v) || v <= 0.0) {
        fprintf(stderr, "puppet-gen: %s needs a positive radius in metres, got '%s'\n", opt, s ? s : "");
        return 0;
    }
    *out = (float)v;
    return 1;
}

/* Measures each clip by FK on the generated data: stance-foot speed relative to the root
 * over the recorded contacts, pelvis height range, lowest skinned vertex. */
static void stats(const pp_gen_character *c) {
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    const int32_t pelvis = pp_gen_find_joint(c, "pelvis"), root = pp_gen_find_joint(c, "root");
    if (pelvis < 0 || root < 0) return;
    printf("  %-14s %8s %17s %15s %10s\n", "clip", "design", "stance speed", "pelvis y", "mesh min");
    for (uint32_t i = 0; i < c->clip_count; ++i) {
        const pp_gen_clip *g = &c->clips[i];
        const uint32_t N = g->key_count - 1;
        float vmin = INFINITY, vmax = -INFINITY, plo = INFINITY, phi = -INFINITY, mlo = INFINITY;
        pp_vec3 prev[PP_GEN_MAX_CONTACTS];
        for (uint32_t k = 0; k <= N; ++k) {
            pp_gen_fk(c, g->frames + (size_t)k * c->joint_count, model);
            const pp_vec3 r = pp_mat4_translation(&model[root]);
            plo = fminf(plo, model[pelvis].m[13]);
            phi = fmaxf(phi, model[pelvis].m[13]);
            mlo = fminf(mlo, pp_gen_mesh_min_y(c, model));
            for (uint32_t ci = 0; ci < g->contact_count; ++ci) {
                const pp_contact *ct = &g->contacts[ci];
                pp_vec3 p = pp_v3_sub(pp_mat4_translation(&model[ct->joint]), r);
                float r0 = (float)(k == 0 ? 0 : k - 1) / (float)N, r1 = (float)k / (float)N;
                int whole = ct->start == 0.0f && ct->end >= 1.0f;
                if (k > 0 && (whole || (pp_contact_active(ct, r0 + 1e-5f) && pp_contact_active(ct, r1 - 1e-5f)))) {
                    float v = -(p.z - prev[ci].z) * (float)PP_GEN_FPS;
                    vmin = fminf(vmin, v);
                    vmax = fmaxf(vmax, v);
                }
                prev[ci] = p;
            }
        }
        printf("  %-14s %8.4f ", g->name, (double)g->design_speed);
        if (g->contact_count)
            printf("%8.4f..%-8.4f ", (double)vmin, (double)vmax);
        else
            printf("%17s ", "-");
        printf("%6.3f..%-6.3f %+9.4f\n", (double)plo, (double)phi, (double)mlo);
    }
}

static void summary(const pp_gen_character *c, const char *path) {
    printf("%s: %s, %u joints, %u vertices, %u triangles, %u clips\n", path, c->name, c->joint_count,
           c->mesh.vertex_count, c->mesh.index_count / 3, c->clip_count);
    for (uint32_t i = 0; i < c->clip_count; ++i) {
        const pp_gen_clip *g = &c->clips[i];
        printf("  %-14s %5.2f s %s", g->name, (double)(g->key_count - 1) / PP_GEN_FPS, g->loop ? "loop" : "once");
        if (g->locomotion) printf("  design speed %.2f m/s", (double)g->design_speed);
        printf("\n");
    }
}

enum what { GEN_PUPPET, GEN_CAGE, GEN_RIG };

static int want_stats = 0;

static int generate(enum what w, const pp_gen_snowman_desc *sd, const char *path, int quiet) {
    pp_diag diag = {0};
    pp_gen_character *c = NULL;
    pp_result r = w == GEN_PUPPET ? pp_gen_puppet_create(&c, &diag)
                  : w == GEN_CAGE ? pp_gen_snowball_cage_create(&c, &diag)
                                  : pp_gen_snowman_rig_create(sd, &c, &diag);
    if (r == PP_OK) r = pp_gen_write_glb(c, path, &diag);
    if (r != PP_OK) {
        fprintf(stderr, "puppet-gen: %s: %s (%s)\n", path, diag.message, pp_result_name(r));
        pp_gen_destroy(c);
        return 1;
    }
    if (!quiet) summary(c, path);
    if (want_stats) stats(c);
    pp_gen_destroy(c);
    return 0;
}

int main(int argc, char **argv) {
    enum what w = GEN_PUPPET;
    const char *out = NULL, *all = NULL;
    int quiet = 0, rig_opts = 0;
    pp_gen_snowman_desc sd = {0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--version")) {
            printf("puppet-gen %s (PuppetPhone %s)\n", PP_GEN_VERSION_STRING, PP_VERSION_STRING);
            return 0;
        } else if (!strcmp(a, "--puppet")) {
            w = GEN_PUPPET;
        } else if (!strcmp(a, "--snowman-cage")) {
            w = GEN_CAGE;
        } else if (!strcmp(a, "--snowman-rig")) {
            w = GEN_RIG;
        } else if (!strcmp(a, "--stats")) {
            want_stats = 1;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--all")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "puppet-gen: %s needs a path\n", a);
                return 2;
            }
            if (!strcmp(a, "-o"))
                out = argv[++i];
            else
                all = argv[++i];
        } else if (!strcmp(a, "--bottom") || !strcmp(a, "--middle") || !strcmp(a, "--head")) {
            float *dst = !strcmp(a, "--bottom") ? &sd.bottom_radius : !strcmp(a, "--middle") ? &sd.middle_radius : &sd.head_radius;
            if (!parse_radius(a, i + 1 < argc ? argv[i + 1] : NULL, dst)) return 2;
            ++i;
            rig_opts = 1;
        } else {
            fprintf(stderr, "puppet-gen: unknown argument '%s' (try --help)\n", a);
            return 2;
        }
    }
    if (rig_opts && w != GEN_RIG && !all) {
        fprintf(stderr, "puppet-gen: --bottom/--middle/--head go with --snowman-rig\n");
        return 2;
    }
    if (all) {
        char p[3][1024];
        char sub[2][1024];
        snprintf(sub[0], sizeof sub[0], "%s/puppet", all);
        snprintf(sub[1], sizeof sub[1], "%s/snowman", all);
        if (mkdir(all, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "puppet-gen: cannot create '%s': %s\n", all, strerror(errno));
            return 1;
        }
        for (int k = 0; k < 2; ++k)
            if (mkdir(sub[k], 0777) != 0 && errno != EEXIST) {
                fprintf(stderr, "puppet-gen: cannot create '%s': %s\n", sub[k], strerror(errno));
                return 1;
            }
        snprintf(p[0], sizeof p[0], "%s/puppet/puppet.glb", all);
        snprintf(p[1], sizeof p[1], "%s/snowman/snowball_cage.glb", all);
        snprintf(p[2], sizeof p[2], "%s/snowman/snowman_rig.glb", all);
        int rc = generate(GEN_PUPPET, &sd, p[0], quiet);
        if (!rc) rc = generate(GEN_CAGE, &sd, p[1], quiet);
        if (!rc) rc = generate(GEN_RIG, &sd, p[2], quiet);
        return rc;
    }
    if (!out) {
        fprintf(stderr, "puppet-gen: no output: give -o PATH (try --help)\n");
        return 2;
    }
    return generate(w, &sd, out, quiet);
}
