/* puppet_info.c: puppet-info, a readable summary of a baked pack, and its validator.
 *
 *   puppet-info PACK            summary: sections, joints, clips, blend spaces
 *   puppet-info --json PACK     the same summary as JSON (stdout)
 *   puppet-info --check PACK    validate; exit 0 and "PACK: ok", or exit 1 with the message on stderr
 *   puppet-info --check --source FILE.glb PACK
 *                               also: every clip against the source's curves (pp_source_fit)
 *
 * Exit codes: 0 success, 1 the pack is invalid or unreadable, 2 usage error.
 */
#include "pp_pack.h"
#include "pp_lookup.h"
#include "pp_pose.h"
#ifdef PP_HAVE_BAKE_CHECK
#include "pp_bake.h"
#include "pp_import.h"
#include "pp_source_fit.h"
#endif

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TOOL "puppet-info"

static void usage(FILE *f) {
    fprintf(f,
            "usage: " TOOL " [--json] [--quiet] PACK\n"
            "       " TOOL " --check [--quiet] [--source FILE.glb] PACK\n"
            "       " TOOL " --help | --version\n"
            "\n"
            "Prints a summary of a baked PuppetPhone pack (format v%u): its sections with sizes and\n"
            "CRC-32C checksums, the skeleton's joints, the clips (frames, duration, rate, flags, speed)\n"
            "and the blend spaces.\n"
            "\n"
            "  --check     validate the pack (every field, index and checksum); exit 1 with the\n"
            "              problem on stderr when it is invalid\n"
            "  --source F  --check: compare every clip with the glTF source F it was baked from\n"
            "              (tinygltf's evaluation of the curves at and between the source keys, joint\n"
            "              positions in model space); fails when a clip is more than 0.5 mm away\n"
            "  --json      print the summary as JSON\n"
            "  --quiet     --check: print nothing on success\n"
            "  --help      this text\n"
            "  --version   the runtime version and the pack format it reads\n"
            "\n"
            "exit codes: 0 ok, 1 invalid or unreadable pack, 2 usage error\n"
            "example: " TOOL " --check build/puppet.pack\n",
            PP_PACK_FORMAT_VERSION);
}

/* ---- --check extensions ----
 * Checks beyond what the loader validates run here, after a successful load. Issue 4
 * (lookup tables) adds probe re-measurement: pp_bake_check_hook re-blends a sample of the
 * probes from the pack's own clips with the runtime's jobs and fails when a measured u*
 * differs from the stored one (built when the bake is, PP_HAVE_BAKE_CHECK). Each hook
 * returns PP_OK or fills diag. */
typedef pp_result (*check_hook)(const pp_pack *pack, const char *path, pp_diag *diag);
static const check_hook check_hooks[] = {
#ifdef PP_HAVE_BAKE_CHECK
    pp_bake_check_hook, /* probe re-measurement of LOOK tables */
#endif
    NULL,
};

/* --source: each clip against the animation of the source it came from (matched by
 * duration, the best fitting one); prints one line per clip; 0 when one is off by more
 * than the default clip tolerance. */
static int check_source(const pp_pack *pk, const char *source, int quiet, pp_diag *diag) {
#ifdef PP_HAVE_BAKE_CHECK
    pp_source *src = NULL;
    if (pp_source_open(source, &src, diag) != PP_OK) return 0;
    const pp_skeleton *sk = pp_pack_skeleton(pk);
    int ok = 1;
    double worst = 0.0;
    for (uint32_t i = 0; i < pp_pack_clip_count(pk); ++i) {
        const pp_clip *c = pp_pack_clip(pk, i);
        pp_source_fit fit;
        pp_diag d = {0};
        if (pp_source_fit_clip(src, sk, c, NULL, &fit, &d) != PP_OK) {
            if (!quiet) printf("  clip %-16s not compared: %s\n", c->name, d.message);
            continue;
        }
        if (fit.max_error > worst) worst = fit.max_error;
        if (!quiet)
            printf("  clip %-16s vs '%s': max %.4f mm from the source curves (joint %s, t = %.3f s; %u keys, %u times;"
                   " loop seam %.3f mm)\n",
                   c->name, fit.animation, fit.max_error * 1e3, sk->joint_names[fit.worst_joint],
                   (double)fit.worst_time, fit.keys, fit.times, fit.seam_error * 1e3);
        if (fit.max_error > (double)PP_IMPORT_DEFAULT_CLIP_TOLERANCE && ok) {
            ok = 0;
            pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                        "clip '%s' is %.4f mm away from animation '%s' of %s (joint %s, t = %.3f s), more than %.2f mm",
                        c->name, fit.max_error * 1e3, fit.animation, source, sk->joint_names[fit.worst_joint],
                        (double)fit.worst_time, (double)PP_IMPORT_DEFAULT_CLIP_TOLERANCE * 1e3);
        }
    }
    if (!quiet) printf("  max model-space error against %s: %.4f mm\n", source, worst * 1e3);
    pp_source_close(src);
    return ok;
#else
    (void)pk;
    (void)quiet;
    pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "--source %s: this puppet-info is built without the bake", source);
    return 0;
#endif
}

static int run_checks(const pp_pack *pack, const char *path, pp_diag *diag) {
    for (size_t i = 0; i < sizeof check_hooks / sizeof check_hooks[0]; ++i)
        if (check_hooks[i] && check_hooks[i](pack, path, diag) != PP_OK) return 0;
    return 1;
}

/* ---- text summary ---- */
static void flag_words(uint32_t flags, char *out, size_t n) {
    out[0] = '\0';
    if (flags & PP_CLIP_LOOP) snprintf(out + strlen(out), n - strlen(out), "loop");
    if (flags & PP_CLIP_ROOT_MOTION)
        snprintf(out + strlen(out), n - strlen(out), "%sroot-motion", out[0] ? "," : "");
    if (!out[0]) snprintf(out, n, "once");
}

static double clip_fps(const pp_clip *c) {
    return (c->frame_count > 1 && c->duration > 0.0f) ? (double)(c->frame_count - 1) / (double)c->duration : 0.0;
}

/* The pack's lookup tables (a view into its LOOK section; count 0 without one or when it
 * does not parse: --check reports that). */
typedef struct tables { pp_lookup_table t[PP_LOOKUP_MAX_TABLES]; uint32_t count; } tables;

static void load_tables(const pp_pack *pk, tables *out) {
    out->count = 0;
    uint64_t size = 0;
    const void *look = pp_pack_section(pk, PP_SECTION_LOOKUP, &size);
    if (look && pp_lookup_parse(look, (size_t)size, out->t, PP_LOOKUP_MAX_TABLES, &out->count, NULL) != PP_OK)
        out->count = 0;
}

static const char *sync_name(uint32_t s) { return s == PP_SYNC_CONTACTS ? "contacts" : "phase"; }
static const char *nodal_name(uint32_t n) { return n == PP_LOOKUP_NODAL_LINEAR ? "linear" : "constant"; }

static void print_text(const pp_pack *pk, const char *path, size_t file_size) {
    char tn[5];
    printf("%s: PuppetPhone pack, format %u, %zu bytes\n", path, pp_pack_format_version(pk), file_size);
    uint32_t ns = pp_pack_section_count(pk);
    printf("\nsections (%u)\n", ns);
    printf("  %-4s  %10s  %10s  %10s  %-10s\n", "type", "offset", "size", "crc32c", "flags");
    for (uint32_t i = 0; i < ns; ++i) {
        const pp_pack_section_info *s = pp_pack_section_info_at(pk, i);
        printf("  %-4s  %10llu  %10llu  0x%08x  0x%08x%s\n", pp_section_type_name(s->type, tn),
               (unsigned long long)s->offset, (unsigned long long)s->size, s->checksum, s->flags,
               (s->flags & PP_PACK_SECTION_REQUIRED) ? " required" : "");
    }
    const pp_skeleton *sk = pp_pack_skeleton(pk);
    printf("\nskeleton: %u joints%s\n", sk->joint_count, sk->inverse_bind ? ", inverse bind matrices" : "");
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        int depth = 0;
        for (int32_t p = sk->parents[j]; p >= 0 && depth < 64; p = sk->parents[p]) ++depth;
        printf("  %4u  %*s%s", j, 2 * depth, "", sk->joint_names[j]);
        if (sk->parents[j] >= 0) printf("  (parent %s)", sk->joint_names[sk->parents[j]]);
        printf("\n");
    }
    uint32_t nc = pp_pack_clip_count(pk);
    printf("\nclips (%u)\n", nc);
    if (nc)
        printf("  %-20s %8s %7s %6s  %-16s %9s %4s %8s  %s\n", "name", "duration", "frames", "fps", "flags",
               "speed", "sync", "contacts", "root joint");
    for (uint32_t i = 0; i < nc; ++i) {
        const pp_clip *c = pp_pack_clip(pk, i);
        char fl[40];
        flag_words(c->flags, fl, sizeof fl);
        printf("  %-20s %7.3fs %7u %6.1f  %-16s %5.2f m/s %4.2f %8u  %s\n", c->name, (double)c->duration,
               c->frame_count, clip_fps(c), fl, (double)c->speed, (double)c->sync_phase, c->contact_count,
               sk->joint_names[c->root_joint]);
    }
    uint32_t nb = pp_pack_blendspace_count(pk);
    tables tb;
    load_tables(pk, &tb);
    printf("\nblend spaces (%u)\n", nb);
    for (uint32_t i = 0; i < nb; ++i) {
        const pp_blendspace *b = pp_pack_blendspace(pk, i);
        printf("  %s: %uD, %u points, %u simplices\n", b->name, b->dim, b->point_count, b->simplex_count);
        const pp_lookup_table *t = pp_lookup_find(tb.t, tb.count, i);
        if (t) {
            printf("    lookup: %u probes (", t->probe_count);
            for (uint32_t d = 0; d < t->dim; ++d) printf("%s%u", d ? " x " : "", t->density[d]);
            printf("), IDW q %g, nodal %s, sync %s, u range", (double)t->power, nodal_name(t->nodal),
                   sync_name(t->sync));
            for (uint32_t d = 0; d < t->dim; ++d)
                printf(" [%.3g, %.3g]", (double)t->u_min[d], (double)t->u_max[d]);
            if (pp_lookup_has_grid(t))
                printf(", dense grid %u x %u x %u %s", t->grid_size[0], t->dim > 1 ? t->grid_size[1] : 1u,
                       t->dim > 2 ? t->grid_size[2] : 1u,
                       t->grid_encoding == PP_LOOKUP_GRID_U16 ? "(16-bit, measured axes)" : "(f32)");
            printf("\n");
        }
        for (uint32_t k = 0; k < b->point_count; ++k) {
            printf("    (");
            for (uint32_t d = 0; d < b->dim; ++d)
                printf("%s%.3f", d ? ", " : "", (double)b->points[(size_t)k * b->dim + d]);
            printf(")  %s\n", pp_pack_clip(pk, b->clips[k])->name);
        }
    }
}

/* ---- JSON ---- */
static void json_str(const char *s) {
    putchar('"');
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        if (*p == '"' || *p == '\\') printf("\\%c", *p);
        else if (*p == '\n') printf("\\n");
        else if (*p < 0x20) printf("\\u%04x", *p);
        else putchar(*p);
    }
    putchar('"');
}

static void json_num(double v) {
    if (isfinite(v)) printf("%.9g", v);
    else printf("null");
}

static void print_json(const pp_pack *pk, const char *path, size_t file_size) {
    char tn[5];
    printf("{\n  \"file\": ");
    json_str(path);
    printf(",\n  \"format\": %u,\n  \"size\": %zu,\n  \"sections\": [", pp_pack_format_version(pk), file_size);
    for (uint32_t i = 0; i < pp_pack_section_count(pk); ++i) {
        const pp_pack_section_info *s = pp_pack_section_info_at(pk, i);
        printf("%s\n    {\"type\": ", i ? "," : "");
        json_str(pp_section_type_name(s->type, tn));
        printf(", \"offset\": %llu, \"size\": %llu, \"crc32c\": \"0x%08x\", \"flags\": %u}",
               (unsigned long long)s->offset, (unsigned long long)s->size, s->checksum, s->flags);
    }
    const pp_skeleton *sk = pp_pack_skeleton(pk);
    printf("\n  ],\n  \"skeleton\": {\"joint_count\": %u, \"inverse_bind\": %s, \"joints\": [", sk->joint_count,
           sk->inverse_bind ? "true" : "false");
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        printf("%s\n    {\"name\": ", j ? "," : "");
        json_str(sk->joint_names[j]);
        printf(", \"parent\": %d}", (int)sk->parents[j]);
    }
    printf("\n  ]},\n  \"clips\": [");
    for (uint32_t i = 0; i < pp_pack_clip_count(pk); ++i) {
        const pp_clip *c = pp_pack_clip(pk, i);
        printf("%s\n    {\"name\": ", i ? "," : "");
        json_str(c->name);
        printf(", \"duration\": ");
        json_num((double)c->duration);
        printf(", \"frames\": %u, \"fps\": ", c->frame_count);
        json_num(clip_fps(c));
        printf(", \"loop\": %s, \"root_motion\": %s, \"speed\": ", (c->flags & PP_CLIP_LOOP) ? "true" : "false",
               (c->flags & PP_CLIP_ROOT_MOTION) ? "true" : "false");
        json_num((double)c->speed);
        printf(", \"sync_phase\": ");
        json_num((double)c->sync_phase);
        printf(", \"contacts\": %u, \"root_joint\": ", c->contact_count);
        json_str(sk->joint_names[c->root_joint]);
        printf("}");
    }
    printf("\n  ],\n  \"blend_spaces\": [");
    tables tb;
    load_tables(pk, &tb);
    for (uint32_t i = 0; i < pp_pack_blendspace_count(pk); ++i) {
        const pp_blendspace *b = pp_pack_blendspace(pk, i);
        printf("%s\n    {\"name\": ", i ? "," : "");
        json_str(b->name);
        printf(", \"dim\": %u, \"simplices\": %u, \"points\": [", b->dim, b->simplex_count);
        for (uint32_t k = 0; k < b->point_count; ++k) {
            printf("%s{\"clip\": ", k ? ", " : "");
            json_str(pp_pack_clip(pk, b->clips[k])->name);
            printf(", \"p\": [");
            for (uint32_t d = 0; d < b->dim; ++d) {
                if (d) printf(", ");
                json_num((double)b->points[(size_t)k * b->dim + d]);
            }
            printf("]}");
        }
        printf("]");
        const pp_lookup_table *t = pp_lookup_find(tb.t, tb.count, i);
        if (t) {
            printf(", \"lookup\": {\"probes\": %u, \"density\": [", t->probe_count);
            for (uint32_t d = 0; d < t->dim; ++d) printf("%s%u", d ? ", " : "", t->density[d]);
            printf("], \"idw_power\": ");
            json_num((double)t->power);
            printf(", \"nodal\": \"%s\", \"sync\": \"%s\", \"grid\": %s}", nodal_name(t->nodal), sync_name(t->sync),
                   pp_lookup_has_grid(t) ? "true" : "false");
        }
        printf("}");
    }
    printf("\n  ]\n}\n");
}

int main(int argc, char **argv) {
    int check = 0, json = 0, quiet = 0;
    const char *path = NULL, *source = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--version") == 0) {
            printf(TOOL " %s (pack format %u)\n", PP_VERSION_STRING, PP_PACK_FORMAT_VERSION);
            return 0;
        } else if (strcmp(a, "--check") == 0) {
            check = 1;
        } else if (strcmp(a, "--source") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, TOOL ": --source needs a FILE (the glTF the pack was baked from)\n");
                return 2;
            }
            source = argv[++i];
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, TOOL ": unknown option '%s' (see " TOOL " --help)\n", a);
            return 2;
        } else if (path) {
            fprintf(stderr, TOOL ": unexpected argument '%s': one PACK at a time (see " TOOL " --help)\n", a);
            return 2;
        } else {
            path = a;
        }
    }
    if (!path) {
        fprintf(stderr, TOOL ": no PACK given\n");
        usage(stderr);
        return 2;
    }
    if (source && !check) {
        fprintf(stderr, TOOL ": --source goes with --check\n");
        return 2;
    }
    if (check && json) {
        fprintf(stderr, TOOL ": --check and --json do not combine\n");
        return 2;
    }
    pp_pack *pk = NULL;
    pp_diag diag = {0};
    if (pp_pack_load_file(path, NULL, &pk, &diag) != PP_OK) {
        fprintf(stderr, TOOL ": %s\n", diag.message);
        return 1;
    }
    if (check) {
        int ok = run_checks(pk, path, &diag);
        if (ok && source) ok = check_source(pk, source, quiet, &diag);
        pp_pack_destroy(pk);
        if (!ok) {
            fprintf(stderr, TOOL ": %s\n", diag.message);
            return 1;
        }
        if (!quiet) printf("%s: ok\n", path);
        return 0;
    }
    size_t size = 0;
    for (uint32_t i = 0; i < pp_pack_section_count(pk); ++i) {
        const pp_pack_section_info *s = pp_pack_section_info_at(pk, i);
        if (s->offset + s->size > size) size = (size_t)(s->offset + s->size);
    }
    if (json) print_json(pk, path, size);
    else print_text(pk, path, size);
    pp_pack_destroy(pk);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, TOOL ": cannot write the summary\n");
        return 1;
    }
    return 0;
}
