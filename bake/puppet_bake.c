/* puppet_bake.c: the puppet-bake command: manifest -> import -> analysis, probes, border,
 * meshes -> pack (+ report, plot), written atomically.
 *
 * Exit codes (documented in --help):
 *   0 ok   1 bad input (manifest, content files, names)   2 usage   3 I/O   4 internal
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pp_bake.h"
#include "pp_import.h"
#include "pp_inspect.h"
#include "pp_manifest.h"
#include "pp_pack_write.h"
#include "pp_plot.h"
#include "pp_report.h"
#include "pp_rig.h"

enum { EXIT_OK = 0, EXIT_INPUT = 1, EXIT_USAGE = 2, EXIT_IO = 3, EXIT_INTERNAL = 4 };

static const char usage_text[] =
    "usage: puppet-bake MANIFEST -o PACK [--report REPORT.json] [--plot PLOT.png] [-j N] [--allow CLASS]... [--quiet]\n"
    "       puppet-bake --inspect FILE [--json]\n"
    "       puppet-bake --help | --version\n";

static const char help_text[] =
    "\n"
    "Bakes a PuppetPhone pack from a bake manifest (YAML, schemas/bake-manifest.schema.json):\n"
    "imports the character and clips, finds foot contacts and sync markers, measures every\n"
    "probe of each blend space with the runtime's own blending, inverts it with IDW, bounds\n"
    "it with a CGAL border and compresses the meshes with Draco.\n"
    "\n"
    "options:\n"
    "  -o, --output PACK     the pack to write (atomically: temp file + rename)\n"
    "  --report FILE.json    write the bake report (speeds, contacts, probe statistics, hull,\n"
    "                        grid error, timings); everything but \"timings\" is deterministic\n"
    "  --plot FILE.png       write the lookup plot of the first measured blend space (Fig. 4)\n"
    "  -j, --jobs N          worker threads for the probes (default: the core count);\n"
    "                        the output is byte-identical for any N\n"
    "  --allow CLASS         accept the findings of one check class knowingly (an error of\n"
    "                        that class becomes a warning); repeatable. Classes: errors\n"
    "                        foot-off-ground, facing-disagree, facing-mismatch, facing-diagonal,\n"
    "                        standing-clip, speed-order; warnings facing-rest, lookup-monotone,\n"
    "                        turning, speed-variation, no-feet, many-legs, input-default\n"
    "                        (bake/pp_check.h)\n"
    "  -q, --quiet           no progress, no summary, no warnings (errors still go to stderr)\n"
    "  --inspect FILE        no bake: list what a character file (.gltf, .glb, .bvh) holds, to\n"
    "                        write its manifest: animations (index for 'animation: 3', name or\n"
    "                        (unnamed), duration, keys or frames, channels), the joint tree with\n"
    "                        rest offsets and heights, the root and feet the bake would pick, the\n"
    "                        unit scale and why, meshes (vertices, skinned or rigid) and textures\n"
    "  --json                with --inspect: the same as one JSON object\n"
    "  -h, --help            this help\n"
    "  --version             the version\n"
    "\n"
    "exit codes:\n"
    "  0  success\n"
    "  1  bad input: manifest errors (file:line:col: error: ...), unreadable or unusable\n"
    "     content, names that do not resolve, a check that refuses the character or its\n"
    "     clips (error[CLASS]: ...; see --allow)\n"
    "  2  usage error\n"
    "  3  I/O error (cannot read or write a file)\n"
    "  4  internal error (out of memory, a library failure)\n"
    "\n"
    "A failed or interrupted bake leaves any previous PACK untouched and no partial file.\n"
    "\n"
    "example: puppet-bake content/puppet/puppet.bake.yaml -o build/puppet.pack --report build/puppet.report.json\n";

static int exit_for(pp_result r) {
    switch (r) {
    case PP_OK: return EXIT_OK;
    case PP_ERR_IO: return EXIT_IO;
    case PP_ERR_OUT_OF_MEMORY:
    case PP_ERR_INTERNAL: return EXIT_INTERNAL;
    default: return EXIT_INPUT;
    }
}

typedef struct progress_state { int enabled; const char *stage; uint32_t last_pct; } progress_state;

static void progress_cb(void *user, const char *stage, uint32_t done, uint32_t total) {
    progress_state *p = (progress_state *)user;
    if (!p->enabled || total == 0) return;
    uint32_t pct = (uint32_t)((uint64_t)done * 100u / total);
    if (p->stage == stage && pct == p->last_pct && done != total) return;
    p->stage = stage;
    p->last_pct = pct;
    char bar[31];
    uint32_t fill = pct * 30u / 100u;
    for (uint32_t i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\r%-12.12s [%s] %3u%%", stage, bar, pct);
    if (done == total) fputc('\n', stderr);
    fflush(stderr);
}

static int error_out(const char *msg) {
    fprintf(stderr, "%s\n", msg);
    return 0;
}

static volatile sig_atomic_t interrupted = 0;
/* The first SIGINT/SIGTERM sets the flag the long loops read (probes, clips: the bake
 * stops within one probe, < 0.5 s); a second one ends the process at once. Outputs are
 * written with both blocked, so either way the previous files stay intact. */
static void on_signal(int sig) {
    if (interrupted) _exit(128 + sig);
    interrupted = 1;
}

int main(int argc, char **argv) {
    const char *manifest_path = NULL, *pack_path = NULL, *report_path = NULL, *plot_path = NULL;
    const char *inspect_path = NULL;
    int inspect_json = 0;
    long threads = 0;
    int quiet = 0;
    pp_check_list checks;
    memset(&checks, 0, sizeof checks);
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage_text, stdout);
            fputs(help_text, stdout);
            return EXIT_OK;
        } else if (!strcmp(a, "--version")) {
            printf("puppet-bake %s (pack format %u, manifest version %d)\n", PP_VERSION_STRING,
                   PP_PACK_FORMAT_VERSION, PP_MANIFEST_VERSION);
            return EXIT_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!has_next) goto missing_value;
            pack_path = argv[++i];
        } else if (!strcmp(a, "--report")) {
            if (!has_next) goto missing_value;
            report_path = argv[++i];
        } else if (!strcmp(a, "--plot")) {
            if (!has_next) goto missing_value;
            plot_path = argv[++i];
        } else if (!strcmp(a, "-j") || !strcmp(a, "--jobs") || !strncmp(a, "-j", 2)) {
            const char *v = a[2] && a[1] == 'j' ? a + 2 : NULL;
            if (!v) {
                if (!has_next) goto missing_value;
                v = argv[++i];
            }
            char *end = NULL;
            errno = 0;
            threads = strtol(v, &end, 10);
            if (errno || !end || *end || threads < 1 || threads > (long)PP_PROBE_MAX_THREADS) {
                fprintf(stderr, "puppet-bake: -j wants a number of threads in [1, %u], got '%s'\n%s",
                        PP_PROBE_MAX_THREADS, v, usage_text);
                return EXIT_USAGE;
            }
        } else if (!strcmp(a, "--allow")) {
            if (!has_next) goto missing_value;
            const char *cls = argv[++i];
            if (!pp_check_class_known(cls)) {
                const char *best = NULL;
                size_t bd_ = (size_t)-1;
                for (size_t k = 0; pp_check_classes[k]; ++k) {
                    size_t dd = pp_manifest_edit_distance(cls, pp_check_classes[k]);
                    if (dd < bd_) { bd_ = dd; best = pp_check_classes[k]; }
                }
                fprintf(stderr, "puppet-bake: --allow: unknown check class '%s'%s%s%s; see --help\n%s", cls,
                        best && bd_ <= 3 ? " (did you mean '" : "", best && bd_ <= 3 ? best : "",
                        best && bd_ <= 3 ? "'?)" : "", usage_text);
                return EXIT_USAGE;
            }
            if (checks.allowed_count >= PP_CHECK_MAX_ALLOWED) {
                fprintf(stderr, "puppet-bake: --allow given more than %u times\n%s", PP_CHECK_MAX_ALLOWED, usage_text);
                return EXIT_USAGE;
            }
            checks.allowed[checks.allowed_count++] = cls;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "--inspect")) {
            if (!has_next) goto missing_value;
            inspect_path = argv[++i];
        } else if (!strcmp(a, "--json")) {
            inspect_json = 1;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "puppet-bake: unknown option '%s' (see puppet-bake --help)\n%s", a, usage_text);
            return EXIT_USAGE;
        } else if (!manifest_path) {
            manifest_path = a;
        } else {
            fprintf(stderr, "puppet-bake: unexpected argument '%s': one manifest only, '%s' is given (see puppet-bake --help)\n%s",
                    a, manifest_path, usage_text);
            return EXIT_USAGE;
        }
        continue;
    missing_value:
        fprintf(stderr, "puppet-bake: option '%s' needs a value (see puppet-bake --help)\n%s", a, usage_text);
        return EXIT_USAGE;
    }
    if (inspect_path || inspect_json) {
        if (!inspect_path || manifest_path || pack_path || report_path || plot_path) {
            fprintf(stderr, "puppet-bake: %s\n%s",
                    !inspect_path ? "--json goes with --inspect FILE"
                                  : "--inspect takes one file and no manifest, -o, --report or --plot",
                    usage_text);
            return EXIT_USAGE;
        }
        pp_diag idiag = {0};
        pp_result ir = pp_inspect_write(inspect_path, inspect_json, stdout, &idiag);
        if (ir != PP_OK) fprintf(stderr, "%s\n", idiag.message[0] ? idiag.message : pp_result_name(ir));
        return exit_for(ir);
    }
    if (!manifest_path || !pack_path) {
        fprintf(stderr, "puppet-bake: %s\n%s", !manifest_path ? "no manifest given" : "no output given (-o PACK)",
                usage_text);
        return EXIT_USAGE;
    }
    {
        /* outputs checked before any work: a regular file or a new one, never the manifest */
        const char *outs[3] = {pack_path, report_path, plot_path};
        const char *ins[1] = {manifest_path};
        for (int k = 0; k < 3; ++k) {
            if (!outs[k] && k > 0) continue;
            pp_diag odiag = {0};
            pp_result orr = pp_file_check_output(outs[k], ins, 1, &odiag);
            if (orr != PP_OK) {
                fprintf(stderr, "puppet-bake: %s\n", odiag.message);
                return exit_for(orr);
            }
        }
    }
    if (threads == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n > 0 ? (n > (long)PP_PROBE_MAX_THREADS ? (long)PP_PROBE_MAX_THREADS : n) : 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    progress_state prog = {!quiet && isatty(STDERR_FILENO), NULL, 0};
    pp_diag diag = {0};
    pp_manifest *m = NULL;
    pp_imported *imp = NULL;
    pp_bake_result result;
    memset(&result, 0, sizeof result);
    int have_result = 0;
    char *json = NULL;
    size_t json_size = 0;
    pp_result r = pp_manifest_load_file(manifest_path, NULL, &m, &diag);

    double t_import = pp_bake_now();
    pp_rig_info rig;
    memset(&rig, 0, sizeof rig);
    if (r == PP_OK) r = pp_bake_import_manifest_cancel(m, &interrupted, &imp, &diag);
    if (r == PP_OK) r = pp_rig_prepare(m, imp, &rig, &checks, &diag);
    t_import = pp_bake_now() - t_import;
    if (r == PP_OK && !quiet)
        for (uint32_t i = 0; i < imp->warning_count; ++i)
            fprintf(stderr, "puppet-bake: warning: %s\n", imp->warnings[i]);
    pp_bake_desc bd;
    memset(&bd, 0, sizeof bd);
    if (r == PP_OK && pp_check_errors(&checks) == 0) {
        pp_bake_desc_from_manifest(m, imp, &rig, &bd);
        bd.manifest_path = manifest_path;
        bd.threads = (uint32_t)threads;
        bd.progress = progress_cb;
        bd.progress_user = &prog;
        bd.cancel_or_null = &interrupted;
        pp_diag bdiag = {0};
        r = pp_bake_run(&bd, &result, &bdiag);
        if (r == PP_OK) {
            have_result = 1;
            pp_check_bake(&bd, &result, &checks);
        } else {
            /* name the blend space's position when the message is about one */
            pp_manifest_pos pos = {0, 0};
            for (uint32_t i = 0; i < m->blend_space_count; ++i) {
                char needle[300];
                snprintf(needle, sizeof needle, "blend space '%s'", m->blend_spaces[i].name);
                if (strstr(bdiag.message, needle)) pos = m->blend_spaces[i].pos;
            }
            if (pos.line) pp_manifest_error(m, pos, &diag, r, bdiag.message);
            else pp_diag_set(&diag, r, manifest_path, 0, 0, "bake failed: %s", bdiag.message);
        }
    }
    /* the checks: every finding printed, errors stop the bake before anything is written */
    for (uint32_t i = 0; i < checks.count; ++i) {
        const pp_check_item *it = &checks.items[i];
        if (it->error && !it->allowed)
            fprintf(stderr, "puppet-bake: error[%s]: %s (--allow %s to accept it)\n", it->cls, it->message, it->cls);
        else if (!quiet)
            fprintf(stderr, "puppet-bake: warning[%s]%s: %s\n", it->cls, it->allowed ? " (allowed)" : "", it->message);
    }
    if (r == PP_OK && pp_check_errors(&checks)) {
        const pp_check_item *first = pp_check_first_error(&checks);
        r = pp_diag_set(&diag, PP_ERR_SCHEMA, manifest_path, 0, 0,
                        "puppet-bake: %u check%s refused the bake (first: %s); nothing written", pp_check_errors(&checks),
                        pp_check_errors(&checks) == 1 ? "" : "s", first ? first->cls : "?");
    }
    if (interrupted)
        r = pp_diag_set(&diag, PP_ERR_IO, NULL, 0, 0,
                        "interrupted (SIGINT/SIGTERM): nothing written, the previous '%s' is unchanged", pack_path);

    /* outputs: block SIGINT/SIGTERM so a write is either complete or not begun */
    double t_write = pp_bake_now();
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, &old);
    if (r == PP_OK && plot_path) {
        const pp_bake_space *sp = NULL;
        uint32_t si = 0;
        for (uint32_t i = 0; i < result.space_count && !sp; ++i)
            if (result.spaces[i].has_probe && result.spaces[i].view.dim <= 2) { sp = &result.spaces[i]; si = i; }
        if (!sp) {
            r = pp_diag_set(&diag, PP_ERR_INVALID_ARGUMENT, manifest_path, 0, 0,
                            "--plot: no 1D or 2D blend space with a measured axis to plot");
        } else {
            pp_plot_desc pd;
            memset(&pd, 0, sizeof pd);
            pd.table = &sp->probe.table;
            pd.border = &sp->probe.border;
            char title[200], names[PP_LOOKUP_MAX_DIM][80];
            snprintf(title, sizeof title, "%.60s: lookup probes u* and border", sp->name);
            pd.title = title;
            for (uint32_t j = 0; j < sp->view.dim; ++j) {
                const pp_manifest_axis *ax = &m->blend_spaces[si].axes[j];
                snprintf(names[j], sizeof names[j], "%s%s", ax->name,
                         ax->kind == PP_MANIFEST_AXIS_MEASURED ? " (m/s)" : "");
                pd.axis_names[j] = names[j];
            }
            pp_diag pld = {0};
            r = pp_plot_write_png(plot_path, &pd, &pld);
            if (r != PP_OK) pp_diag_set(&diag, r, plot_path, 0, 0, "writing the plot: %s", pld.message);
        }
    }
    if (r == PP_OK) {
        pp_report_info info;
        memset(&info, 0, sizeof info);
        const char *warn_ptrs[PP_IMPORT_MAX_WARNINGS];
        for (uint32_t i = 0; i < imp->warning_count && i < PP_IMPORT_MAX_WARNINGS; ++i) warn_ptrs[i] = imp->warnings[i];
        info.manifest_path = manifest_path;
        info.desc = &bd;
        info.warnings = warn_ptrs;
        info.warning_count = imp->warning_count < PP_IMPORT_MAX_WARNINGS ? imp->warning_count : PP_IMPORT_MAX_WARNINGS;
        info.import_seconds = t_import;
        info.rig = &rig;
        info.checks = &checks;
        if (report_path) {
            r = pp_report_json(&result, &info, &json, &json_size, &diag);
            if (r == PP_OK) {
                pp_diag wd = {0};
                r = pp_file_write_atomic(report_path, json, json_size, &wd);
                if (r != PP_OK) pp_diag_set(&diag, r, NULL, 0, 0, "writing the report: %s", wd.message);
            }
        }
    }
    if (r == PP_OK) {
        pp_diag wd = {0};
        r = pp_file_write_atomic(pack_path, result.pack_bytes, result.pack_size, &wd);
        if (r != PP_OK) pp_diag_set(&diag, r, NULL, 0, 0, "writing the pack: %s", wd.message);
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    t_write = pp_bake_now() - t_write;

    int code = exit_for(r);
    if (r != PP_OK) {
        error_out(diag.message[0] ? diag.message : pp_result_name(r));
    } else if (!quiet) {
        char feet[600] = "";
        size_t used = 0;
        for (uint32_t k = 0; k < rig.foot_count; ++k) {
            int w = snprintf(feet + used, sizeof feet - used, "%s%.100s", k ? ", " : "",
                             imp->skeleton.joint_names[rig.feet[k]]);
            if (w > 0 && (size_t)w < sizeof feet - used) used += (size_t)w;
        }
        printf("puppet-bake: character: %u feet (%s, %s); walks %s in the source (%s)%s\n", rig.foot_count,
               used ? feet : "none", rig.feet_named ? "named" : "detected", pp_facing_name(rig.forward_found),
               rig.forward_source, rig.yaw_applied != 0.0f ? ", turned to +z" : "");
        /* faithful clips: each clip's rate and the model-space error the import measured */
        float worst = 0.0f;
        printf("puppet-bake: clips:");
        for (uint32_t i = 0; i < imp->clip_count; ++i) {
            float rate = 0.0f, err = 0.0f;
            if (pp_import_clip_fit(imp, i, &rate, &err) != PP_OK) continue;
            if (err > worst) worst = err;
            printf("%s %s %.4g Hz (%.3f mm)", i ? "," : "", imp->clips[i].name, (double)rate, (double)err * 1e3);
        }
        printf("; max %.3f mm from the source curves in model space\n", (double)worst * 1e3);
        if (result.compact) {
            /* compact clips: bytes against floats and the model-space error the encoder measured */
            size_t cb = 0, fb = 0;
            float cworst = 0.0f;
            printf("puppet-bake: compact clips (tolerance %.3g mm):", (double)m->clip_compact_tolerance * 1e3);
            for (uint32_t i = 0; i < result.clip_count; ++i) {
                const pp_clip_compress_stats *cs = &result.compact[i];
                if (!cs->bytes) {
                    printf("%s %s floats (nothing within tolerance)", i ? "," : "", result.clips[i].name);
                    continue;
                }
                cb += cs->bytes;
                fb += cs->float_bytes;
                if (cs->max_error > cworst) cworst = cs->max_error;
                printf("%s %s %zu B (stride %u, %.1f bits, %.3f mm)", i ? "," : "", result.clips[i].name, cs->bytes,
                       cs->stride, (double)cs->mean_bits, (double)cs->max_error * 1e3);
            }
            printf("; %zu bytes for %zu as floats, max %.3f mm\n", cb, fb, (double)cworst * 1e3);
        }
        printf("puppet-bake: wrote %s (%zu bytes: %u clips, %u blend spaces, %u meshes) in %.2f s "
               "(import %.2f, analysis %.2f, probes %.2f, meshes %.2f, write %.2f)\n",
               pack_path, result.pack_size, result.clip_count, result.space_count, result.mesh_count,
               result.timings.total + t_import + t_write, t_import, result.timings.analysis,
               result.timings.probes, result.timings.meshes, t_write);
    }
    free(json);
    if (have_result) pp_bake_result_free(&result);
    pp_rig_info_free(&rig);
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    return code;
}
