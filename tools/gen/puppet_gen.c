/* puppet_gen.c: puppet-gen, the generator of the project's default content.
 *
 *   puppet-gen -o content/puppet/puppet.glb
 *   puppet-gen --snowman-cage -o content/snowman/snowball_cage.glb
 *   puppet-gen --snowman-rig [--bottom R --middle R --head R] -o content/snowman/snowman_rig.glb
 *   puppet-gen --quadruped -o content/quadruped/quadruped.glb --design content/quadruped/design.json
 *   puppet-gen --puppet-facing -z -o content/puppet_negz/puppet_negz.glb --design content/puppet_negz/design.json
 *   puppet-gen --all content          (everything into content/puppet, snowman, quadruped, puppet_negz)
 *
 * Deterministic: the same arguments give the same bytes. Writes are atomic.
 */
#include "pp_gen.h"
#include "pp_gen_motion.h"
#include "pp_gen_quadruped.h"
#include "pp_gen_snowman.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: puppet-gen [--puppet [--puppet-facing +z|-z] | --quadruped | --snowman-cage |\n"
            "                   --snowman-rig [--bottom R] [--middle R] [--head R]]\n"
            "                  -o OUTPUT.glb [--design DESIGN.json] [--stats] [-q]\n"
            "       puppet-gen --all CONTENT_DIR [--stats] [-q]\n"
            "       puppet-gen --help | --version\n"
            "\n"
            "Generates PuppetPhone's default content as glTF 2.0 binary, byte-identical on every run.\n"
            "  --puppet         the puppet: 22-joint rig, skinned body, 7 clips (default)\n"
            "  --puppet-facing D  the puppet exported facing D: -z turns it 180 degrees about +Y\n"
            "                   at its root joint (rest rotation), as exporters facing -Z write it\n"
            "  --quadruped      the fox-like quadruped: 25 joints, four paws, a tail; idle, walk,\n"
            "                   trot, gallop\n"
            "  --snowman-cage   the snowball's quad cage for Catmull-Clark refinement\n"
            "  --snowman-rig    the snowman: the puppet's 22 joints and 7 clips fitted to ball\n"
            "                   radii in metres, legs scaled with the bottom ball (4 x radius)\n"
            "                   (defaults: --bottom 0.35 --middle 0.25 --head 0.175)\n"
            "  --all DIR        writes DIR/puppet/puppet.glb, DIR/snowman/snowball_cage.glb,\n"
            "                   DIR/snowman/snowman_rig.glb, DIR/quadruped/quadruped.glb and\n"
            "                   DIR/puppet_negz/puppet_negz.glb (the last three with a design.json)\n"
            "  -o PATH          output file (written atomically)\n"
            "  --design PATH    also write the clips' design figures (speeds, duty factors, contacts)\n"
            "  -q               quiet: no summary on stdout\n"
            "  --stats          measure each clip (FK): stance-foot speed, pelvis height, lowest vertex\n"
            "  --help, --version\n"
            "exit codes: 0 ok, 1 generation or write failed, 2 usage error\n"
            "example: puppet-gen --puppet -o content/puppet/puppet.glb --design build/puppet.design.json\n");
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
                    /* backward = against the facing (+z or -z) */
                    float v = (c->forward[0] == '-' ? 1.0f : -1.0f) * (p.z - prev[ci].z) * (float)PP_GEN_FPS;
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

enum what { GEN_PUPPET, GEN_CAGE, GEN_RIG, GEN_QUADRUPED, GEN_PUPPET_NEGZ };

static int want_stats = 0;

static int generate(enum what w, const pp_gen_snowman_desc *sd, const char *path, const char *design, int quiet) {
    pp_diag diag = {0};
    pp_gen_character *c = NULL;
    pp_result r = (w == GEN_PUPPET || w == GEN_PUPPET_NEGZ) ? pp_gen_puppet_create(&c, &diag)
                  : w == GEN_QUADRUPED                   ? pp_gen_quadruped_create(&c, &diag)
                  : w == GEN_CAGE                        ? pp_gen_snowball_cage_create(&c, &diag)
                                                         : pp_gen_snowman_rig_create(sd, &c, &diag);
    if (r == PP_OK && w == GEN_PUPPET_NEGZ) pp_gen_face_negative_z(c);
    if (r == PP_OK) r = pp_gen_write_glb(c, path, &diag);
    if (r == PP_OK && design) {
        r = pp_gen_write_design_json(c, design, &diag);
        if (r != PP_OK) remove(path); /* all or nothing */
    }
    if (r != PP_OK) {
        fprintf(stderr, "puppet-gen: %s: %s (%s)\n", diag.file[0] ? diag.file : path, diag.message, pp_result_name(r));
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
    const char *out = NULL, *all = NULL, *design = NULL;
    int quiet = 0, rig_opts = 0, negz = 0, facing_opt = 0;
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
        } else if (!strcmp(a, "--quadruped")) {
            w = GEN_QUADRUPED;
        } else if (!strcmp(a, "--puppet-facing")) {
            const char *v = i + 1 < argc ? argv[++i] : "";
            if (!strcmp(v, "-z") || !strcmp(v, "-Z"))
                negz = 1;
            else if (!strcmp(v, "+z") || !strcmp(v, "+Z"))
                negz = 0;
            else {
                fprintf(stderr, "puppet-gen: --puppet-facing takes +z or -z, got '%s'\n", v);
                return 2;
            }
            facing_opt = 1;
        } else if (!strcmp(a, "--snowman-cage")) {
            w = GEN_CAGE;
        } else if (!strcmp(a, "--snowman-rig")) {
            w = GEN_RIG;
        } else if (!strcmp(a, "--stats")) {
            want_stats = 1;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--all") || !strcmp(a, "--design")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "puppet-gen: option '%s' needs a value (see puppet-gen --help)\n", a);
                return 2;
            }
            if (!strcmp(a, "-o"))
                out = argv[++i];
            else if (!strcmp(a, "--design"))
                design = argv[++i];
            else
                all = argv[++i];
        } else if (!strcmp(a, "--bottom") || !strcmp(a, "--middle") || !strcmp(a, "--head")) {
            float *dst = !strcmp(a, "--bottom") ? &sd.bottom_radius : !strcmp(a, "--middle") ? &sd.middle_radius : &sd.head_radius;
            if (!parse_radius(a, i + 1 < argc ? argv[i + 1] : NULL, dst)) return 2;
            ++i;
            rig_opts = 1;
        } else {
            fprintf(stderr, "puppet-gen: %s '%s' (see puppet-gen --help)\n", a[0] == '-' ? "unknown option" : "unexpected argument", a);
            return 2;
        }
    }
    if (rig_opts && w != GEN_RIG && !all) {
        fprintf(stderr, "puppet-gen: --bottom/--middle/--head go with --snowman-rig\n");
        return 2;
    }
    if (facing_opt && w != GEN_PUPPET) {
        fprintf(stderr, "puppet-gen: --puppet-facing goes with --puppet\n");
        return 2;
    }
    if (negz) w = GEN_PUPPET_NEGZ;
    if (all) {
        static const char *const subs[4] = {"puppet", "snowman", "quadruped", "puppet_negz"};
        char p[5][1024], dj[5][1024];
        if (mkdir(all, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "puppet-gen: cannot create '%s': %s\n", all, strerror(errno));
            return 1;
        }
        for (int k = 0; k < 4; ++k) {
            char sub[1024];
            snprintf(sub, sizeof sub, "%s/%s", all, subs[k]);
            if (mkdir(sub, 0777) != 0 && errno != EEXIST) {
                fprintf(stderr, "puppet-gen: cannot create '%s': %s\n", sub, strerror(errno));
                return 1;
            }
        }
        snprintf(p[0], sizeof p[0], "%s/puppet/puppet.glb", all);
        snprintf(p[1], sizeof p[1], "%s/snowman/snowball_cage.glb", all);
        snprintf(p[2], sizeof p[2], "%s/snowman/snowman_rig.glb", all);
        snprintf(p[3], sizeof p[3], "%s/quadruped/quadruped.glb", all);
        snprintf(p[4], sizeof p[4], "%s/puppet_negz/puppet_negz.glb", all);
        snprintf(dj[2], sizeof dj[2], "%s/snowman/design.json", all);
        snprintf(dj[3], sizeof dj[3], "%s/quadruped/design.json", all);
        snprintf(dj[4], sizeof dj[4], "%s/puppet_negz/design.json", all);
        int rc = generate(GEN_PUPPET, &sd, p[0], NULL, quiet);
        if (!rc) rc = generate(GEN_CAGE, &sd, p[1], NULL, quiet);
        if (!rc) rc = generate(GEN_RIG, &sd, p[2], dj[2], quiet);
        if (!rc) rc = generate(GEN_QUADRUPED, &sd, p[3], dj[3], quiet);
        if (!rc) rc = generate(GEN_PUPPET_NEGZ, &sd, p[4], dj[4], quiet);
        return rc;
    }
    if (!out) {
        fprintf(stderr, "puppet-gen: no output: give -o PATH (see puppet-gen --help)\n");
        return 2;
    }
    return generate(w, &sd, out, design, quiet);
}
