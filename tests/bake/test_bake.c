/* test_bake.c: the bake pipeline end to end.
 *  - fixtures (tests/support/fixtures.h, known speeds, in place and root motion) through the
 *    manifest-free API pp_bake_run: contacts, sync marker, speeds within 1%, a Fig. 3 blend
 *    space: monotone in p_vel, IDW exact at the probes, grid vs exact IDW <= 0.01, every
 *    probe inside the border, projections land on the border with factor >= 1, the pack
 *    loads, byte-identical packs and reports (timings dropped) for 1 and 2 threads;
 *  - the plot;
 *  - the puppet (content/puppet/puppet.bake.yaml): speeds vs extras.design_speed within 2%,
 *    the p_vel = 1 border is not a straight line;
 *  - real characters from ../shared/data (skip when absent): Knight, RobotExpressive,
 *    Quaternius, the KayKit mannequin with clips from Med_*.glb libraries; contacts found, walk < run; CMU 131_01 foot vs root speed within 5%. */
#include "pp_bake.h"
#include "pp_rig.h"
#include "pp_check.h"
#include "pp_import.h"
#include "pp_lookup.h"
#include "pp_pack.h"
#include "pp_plot.h"
#include "pp_report.h"
#include "pp_test.h"
#include "fixtures.h"

#include <yaml.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int file_exists(const char *p) {
    struct stat st;
    return stat(p, &st) == 0;
}

static int contains(const char *hay, size_t n, const char *needle) {
    size_t k = strlen(needle);
    for (size_t i = 0; i + k <= n; ++i)
        if (memcmp(hay + i, needle, k) == 0) return 1;
    return 0;
}

static void fig3_space(pp_manifest_blend_space *bs, pp_manifest_point pts[5], uint32_t grid,
                       const uint32_t clip_index[5]) {
    static const float at[5][2] = {{0, 1}, {0.5f, 1}, {1, 1}, {0, 0}, {1, 0}};
    memset(bs, 0, sizeof *bs);
    bs->name = "locomotion";
    bs->dim = 2;
    bs->axes[0].name = "speed";
    bs->axes[0].kind = PP_MANIFEST_AXIS_MEASURED;
    bs->axes[1].name = "height";
    bs->axes[1].kind = PP_MANIFEST_AXIS_LINEAR;
    bs->axes[1].range[0] = 0.4f;
    bs->axes[1].range[1] = 1.2f;
    for (int i = 0; i < 5; ++i) {
        memset(&pts[i], 0, sizeof pts[i]);
        pts[i].clip = clip_index[i];
        pts[i].at[0] = at[i][0];
        pts[i].at[1] = at[i][1];
    }
    bs->points = pts;
    bs->point_count = 5;
    bs->grid = grid;
    bs->idw_power = 7.0f;
}

static float circ_dist(float a, float b) {
    float d = fabsf(a - b);
    d -= floorf(d);
    return d > 0.5f ? 1.0f - d : d;
}

static void check_fixture_analysis(int root_motion) {
    pp_fixture_desc fd = {0, 30, 0, root_motion};
    pp_fixture *f = pp_fixture_create(&fd);
    PP_CHECK(f != NULL);
    if (!f) return;
    pp_analysis_desc ad = {&f->skeleton, 2, {f->left_foot, f->right_foot, -1, -1}, 0, 0, 0, {0}};
    for (uint32_t c = 0; c < f->clip_count; ++c) {
        pp_clip clip = f->clips[c];
        clip.contacts = NULL; /* forget the truth */
        clip.contact_count = 0;
        clip.speed = 0.0f;
        clip.sync_phase = 0.5f;
        pp_clip_analysis a;
        pp_diag d = {0};
        pp_result r = pp_analysis_run(&ad, &clip, &a, &d);
        PP_CHECK_MSG(r == PP_OK, "%s: %s", clip.name, d.message);
        if (r != PP_OK) continue;
        float design = f->design_speed[c];
        if (design > 0.0f) {
            PP_CHECK_MSG(fabsf(a.speed - design) <= 0.01f * design, "%s (root_motion %d): speed %.4f, design %.4f",
                         clip.name, root_motion, (double)a.speed, (double)design);
            PP_CHECK_EQ_INT(a.method, root_motion ? PP_MEASURE_ROOT_MOTION : PP_MEASURE_STANCE_FOOT);
            /* one contact per foot, matching the fixture's truth */
            uint32_t left = 0, right = 0;
            for (uint32_t k = 0; k < a.contact_count; ++k) {
                const pp_contact *ct = &a.contacts[k];
                const pp_contact *truth = NULL;
                for (uint32_t t = 0; t < f->clips[c].contact_count; ++t)
                    if (f->clips[c].contacts[t].joint == ct->joint) truth = &f->clips[c].contacts[t];
                if ((int32_t)ct->joint == f->left_foot) ++left;
                if ((int32_t)ct->joint == f->right_foot) ++right;
                PP_CHECK(truth != NULL);
                if (!truth) continue;
                PP_CHECK_MSG(circ_dist(ct->start, truth->start) < 0.08f && circ_dist(ct->end, truth->end) < 0.08f,
                             "%s foot %u: contact [%.3f, %.3f], truth [%.3f, %.3f]", clip.name, ct->joint,
                             (double)ct->start, (double)ct->end, (double)truth->start, (double)truth->end);
            }
            PP_CHECK_MSG(left == 1 && right == 1, "%s: %u left, %u right contacts", clip.name, left, right);
            /* the fixture's left foot plants at phase 0 */
            PP_CHECK_MSG(circ_dist(a.sync_phase, f->clips[c].sync_phase) < 0.08f, "%s: sync %.3f", clip.name,
                         (double)a.sync_phase);
        } else {
            PP_CHECK_MSG(a.speed < 0.02f, "%s: standing clip measured %.4f m/s", clip.name, (double)a.speed);
            PP_CHECK(a.contact_count == 2 && a.feet[0].planted && a.feet[1].planted);
            PP_CHECK(a.contact_count == 2 && a.contacts[0].start == 0.0f && a.contacts[0].end == 1.0f);
        }
    }
    pp_fixture_destroy(f);
}

static void test_analysis_in_place(void) { check_fixture_analysis(0); }
static void test_analysis_root_motion(void) { check_fixture_analysis(1); }

static void test_analysis_errors(void) {
    pp_fixture *f = pp_fixture_create(NULL);
    if (!f) return;
    pp_analysis_desc ad = {&f->skeleton, 2, {999, f->right_foot, -1, -1}, 0, 0, 0, {0}};
    pp_clip_analysis a;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_analysis_run(&ad, &f->clips[1], &a, &d), PP_ERR_INVALID_ARGUMENT);
    ad.feet[0] = f->left_foot;
    pp_clip bad = f->clips[1];
    bad.joint_count = 3;
    PP_CHECK_EQ_INT(pp_analysis_run(&ad, &bad, &a, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "walk") != NULL || strstr(d.message, bad.name) != NULL);
    int32_t l, r;
    pp_analysis_guess_feet(&f->skeleton, &l, &r);
    PP_CHECK(l == f->left_foot && r == f->right_foot);
    pp_fixture_destroy(f);
}

/* Removes the "timings" member (the report's last key) for comparisons. */
static size_t strip_timings(const char *json) {
    const char *t = strstr(json, ",\n  \"timings\"");
    return t ? (size_t)(t - json) : strlen(json);
}

typedef struct fixture_bake {
    pp_fixture *f;
    pp_manifest_blend_space bs;
    pp_manifest_point pts[5];
    pp_bake_desc desc;
} fixture_bake;

static int fixture_bake_init(fixture_bake *fb, int root_motion, uint32_t grid) {
    memset(fb, 0, sizeof *fb);
    pp_fixture_desc fd = {0, 30, 0, root_motion};
    fb->f = pp_fixture_create(&fd);
    if (!fb->f) return 0;
    static const uint32_t idx[5] = {0, 1, 2, 3, 4};
    fig3_space(&fb->bs, fb->pts, grid, idx);
    pp_bake_desc *d = &fb->desc;
    d->skeleton = &fb->f->skeleton;
    d->clips = fb->f->clips;
    d->clip_count = fb->f->clip_count;
    d->root_joint = 0;
    d->foot_count = 2;
    d->feet[0] = fb->f->left_foot;
    d->feet[1] = fb->f->right_foot;
    d->blend_spaces = &fb->bs;
    d->blend_space_count = 1;
    d->manifest_path = "fixture";
    d->threads = 1;
    return 1;
}

static void test_bake_fixture(void) {
    for (int rm = 0; rm < 2; ++rm) {
        fixture_bake fb;
        if (!fixture_bake_init(&fb, rm, 33)) { PP_CHECK(0); return; }
        pp_bake_result r1, r2;
        pp_diag d = {0};
        pp_result res = pp_bake_run(&fb.desc, &r1, &d);
        PP_CHECK_MSG(res == PP_OK, "%s", d.message);
        if (res != PP_OK) { pp_fixture_destroy(fb.f); return; }
        fb.desc.threads = 2;
        res = pp_bake_run(&fb.desc, &r2, &d);
        PP_CHECK_MSG(res == PP_OK, "%s", d.message);
        if (res == PP_OK) {
            PP_CHECK(r1.pack_size == r2.pack_size && memcmp(r1.pack_bytes, r2.pack_bytes, r1.pack_size) == 0);
            pp_report_info info = {"fixture", &fb.desc, NULL, 0, 0.0, NULL, NULL};
            char *j1 = NULL, *j2 = NULL;
            fb.desc.threads = 1;
            PP_CHECK(pp_report_json(&r1, &info, &j1, NULL, &d) == PP_OK);
            fb.desc.threads = 2;
            PP_CHECK(pp_report_json(&r2, &info, &j2, NULL, &d) == PP_OK);
            if (j1 && j2) {
                size_t n1 = strip_timings(j1), n2 = strip_timings(j2);
                PP_CHECK(n1 == n2 && memcmp(j1, j2, n1) == 0);
                PP_CHECK(n1 < strlen(j1)); /* there was a timings key to drop */
                PP_CHECK(strstr(j1, "\"measured_speed\"") != NULL);
            }
            free(j1);
            free(j2);
            pp_bake_result_free(&r2);
        }
        /* per-clip speeds */
        for (uint32_t c = 0; c < r1.clip_count; ++c) {
            float design = fb.f->design_speed[c];
            PP_CHECK_MSG(fabsf(r1.clips[c].speed - design) <= 0.01f * (design > 0 ? design : 1.0f),
                         "rm %d %s: %.4f vs %.4f", rm, r1.clips[c].name, (double)r1.clips[c].speed, (double)design);
        }
        /* the pack loads and holds what we baked */
        pp_pack *pack = NULL;
        res = pp_pack_load_memory(r1.pack_bytes, r1.pack_size, NULL, &pack, &d);
        PP_CHECK_MSG(res == PP_OK, "%s", d.message);
        if (pack) {
            PP_CHECK_EQ_INT(pp_pack_clip_count(pack), 5);
            PP_CHECK_EQ_INT(pp_pack_blendspace_count(pack), 1);
            const pp_clip *walk = pp_pack_clip(pack, 1);
            PP_CHECK(walk && walk->contact_count == 2 && fabsf(walk->speed - fb.f->design_speed[1]) < 0.01f * fb.f->design_speed[1]);
            const pp_blendspace *bsp = pp_pack_blendspace(pack, 0);
            PP_CHECK(bsp && bsp->simplex_count >= 3);
            uint64_t sz = 0;
            const void *look = pp_pack_section(pack, PP_SECTION_LOOKUP, &sz);
            pp_lookup_table t;
            uint32_t tn = 0;
            PP_CHECK(look && pp_lookup_parse(look, (size_t)sz, &t, 1, &tn, &d) == PP_OK && tn == 1);
            const void *bord = pp_pack_section(pack, PP_SECTION_BORDER, &sz);
            pp_lookup_border b;
            PP_CHECK(bord && pp_lookup_border_parse(bord, (size_t)sz, &b, 1, &tn, &d) == PP_OK && tn == 1);
            const char *meta = (const char *)pp_pack_section(pack, PP_SECTION_META, &sz);
            PP_CHECK(meta && sz > 11 && contains(meta, (size_t)sz, "puppet-bake"));
            if (look && bord && tn == 1) {
                PP_CHECK_EQ_INT(t.probe_count, 33 * 33);
                uint32_t outside = 0, exact_bad = 0;
                for (uint32_t k = 0; k < t.probe_count; ++k) {
                    if (!pp_lookup_border_contains(&b, t.probe_u + k * 2)) ++outside;
                    float p[2];
                    pp_lookup_idw(&t, t.probe_u + k * 2, p);
                    /* exact hit: p*_k itself, unless an earlier probe has the same u* */
                    int dup = 0;
                    for (uint32_t q = 0; q < k && !dup; ++q)
                        dup = t.probe_u[q * 2] == t.probe_u[k * 2] && t.probe_u[q * 2 + 1] == t.probe_u[k * 2 + 1];
                    if (!dup && (p[0] != t.probe_p[k * 2] || p[1] != t.probe_p[k * 2 + 1])) ++exact_bad;
                }
                PP_CHECK_EQ_INT(outside, 0);
                PP_CHECK_EQ_INT(exact_bad, 0);
                /* outside points project onto the border and speed up */
                float u[2] = {t.u_max[0] * 1.3f, 0.8f};
                pp_border_projection pr;
                PP_CHECK(pp_lookup_border_project(&b, u, &pr) == PP_OK);
                PP_CHECK(!pr.inside && pr.speed_factor >= 1.0f);
                PP_CHECK_NEAR(pr.speed_factor, u[0] / pr.u[0], 1e-3);
                PP_CHECK(pr.u[0] <= t.u_max[0] + 1e-4f);
            }
            /* the pack re-measures to its own table (puppet-info --check) */
            pp_bake_check_result cr;
            res = pp_bake_check_pack(pack, 40, 1e-4f, &cr, &d);
            PP_CHECK_MSG(res == PP_OK, "check: %s", d.message);
            PP_CHECK(cr.tables == 1 && cr.probes_checked >= 30);
            PP_CHECK(pp_bake_check_hook(pack, "fixture.pack", &d) == PP_OK);
            pp_pack_destroy(pack);
            /* a tampered table fails the check: scale one stored speed */
            uint8_t *copy = (uint8_t *)aligned_alloc(64, (r1.pack_size + 63) & ~(size_t)63);
            if (copy) {
                memcpy(copy, r1.pack_bytes, r1.pack_size);
                pp_pack *p2 = NULL;
                if (pp_pack_load_memory(copy, r1.pack_size, NULL, &p2, &d) == PP_OK) {
                    uint64_t lsz = 0;
                    const void *lk = pp_pack_section(p2, PP_SECTION_LOOKUP, &lsz);
                    pp_lookup_table tt;
                    uint32_t n = 0;
                    if (lk && pp_lookup_parse(lk, (size_t)lsz, &tt, 1, &n, &d) == PP_OK) {
                        float *u = (float *)(uintptr_t)tt.probe_u; /* our own copy: bypass the checksum */
                        u[0] += 0.05f;
                        PP_CHECK_EQ_INT(pp_bake_check_pack(p2, 40, 1e-4f, &cr, &d), PP_ERR_CORRUPT);
                        PP_CHECK(strstr(d.message, "re-bake") != NULL);
                        PP_CHECK_EQ_INT(pp_bake_check_hook(p2, "tampered.pack", &d), PP_ERR_CORRUPT);
                        PP_CHECK(strncmp(d.message, "tampered.pack: ", 15) == 0);
                    }
                    pp_pack_destroy(p2);
                }
                free(copy);
            }
        }
        const pp_probe_stats *st = &r1.spaces[0].probe.stats;
        /* issue 4: dense grid vs exact IDW max error <= 0.01 */
        PP_CHECK_MSG(st->grid_max_error <= 0.01f, "grid vs exact max error %.4f", (double)st->grid_max_error);
        PP_CHECK_EQ_INT(st->probes_outside_border, 0);
        PP_CHECK_MSG(st->speed_monotone_ratio >= 0.99f, "monotone ratio %.3f", (double)st->speed_monotone_ratio);
        /* the plot */
        pp_plot_desc pd;
        memset(&pd, 0, sizeof pd);
        pd.table = &r1.spaces[0].probe.table;
        pd.border = &r1.spaces[0].probe.border;
        pd.title = "fixture";
        pp_image img = {0, 0, 0, NULL};
        PP_CHECK(pp_plot_render(&pd, &img, &d) == PP_OK);
        if (img.pixels) {
            uint32_t red = 0, blue = 0, ink = 0;
            for (size_t i = 0; i < (size_t)img.width * img.height; ++i) {
                const uint8_t *px = img.pixels + i * 3;
                if (px[0] > 200 && px[2] < 60) ++red;
                if (px[2] > 200 && px[0] < 60) ++blue;
                if (px[0] < 40 && px[1] < 40 && px[2] < 40) ++ink;
            }
            PP_CHECK(img.width == 800 && img.height == 600 && img.channels == 3);
            PP_CHECK(red > 50 && blue > 50 && ink > 500);
            free(img.pixels);
        }
        char path[512];
        snprintf(path, sizeof path, "%s/test_bake_plot.png", PP_BINARY_DIR);
        remove(path);
        PP_CHECK(pp_plot_write_png(path, &pd, &d) == PP_OK && file_exists(path));
        pp_image back = {0, 0, 0, NULL};
        PP_CHECK(pp_image_read_file(path, &back, &d) == PP_OK && back.width == 800);
        pp_image_free(&back);
        remove(path);
        pp_bake_result_free(&r1);
        pp_fixture_destroy(fb.f);
    }
}

static void test_bake_errors(void) {
    fixture_bake fb;
    if (!fixture_bake_init(&fb, 0, 5)) return;
    pp_bake_result r;
    pp_diag d = {0};
    fb.pts[1].clip = 99; /* a bad clip index */
    PP_CHECK_EQ_INT(pp_bake_run(&fb.desc, &r, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "locomotion") != NULL && r.pack_bytes == NULL);
    fb.pts[1].clip = 1;
    fb.pts[1].at[0] = 0.0f; /* collinear/duplicate points: Delaunay refuses */
    fb.pts[1].at[1] = 1.0f;
    PP_CHECK(pp_bake_run(&fb.desc, &r, &d) != PP_OK);
    PP_CHECK(r.pack_bytes == NULL);
    pp_fixture_destroy(fb.f);
}

/* ---- manifests with real files ------------------------------------------------------ */

/* extras.design_speed of the named animation in a .glb (JSON chunk parsed with libyaml). */
static int glb_design_speed(const char *path, const char *anim, float *out) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    unsigned char hdr[20];
    int ok = 0;
    if (fread(hdr, 1, 20, fp) == 20 && memcmp(hdr, "glTF", 4) == 0 && memcmp(hdr + 16, "JSON", 4) == 0) {
        uint32_t len = (uint32_t)hdr[12] | (uint32_t)hdr[13] << 8 | (uint32_t)hdr[14] << 16 | (uint32_t)hdr[15] << 24;
        char *json = (char *)malloc(len + 1);
        if (json && fread(json, 1, len, fp) == len) {
            yaml_parser_t p;
            yaml_document_t doc;
            yaml_parser_initialize(&p);
            yaml_parser_set_input_string(&p, (const unsigned char *)json, len);
            if (yaml_parser_load(&p, &doc)) {
                yaml_node_t *root = yaml_document_get_root_node(&doc);
                for (yaml_node_pair_t *kv = root ? root->data.mapping.pairs.start : NULL; kv && kv < root->data.mapping.pairs.top; ++kv) {
                    yaml_node_t *k = yaml_document_get_node(&doc, kv->key), *v = yaml_document_get_node(&doc, kv->value);
                    if (strcmp((const char *)k->data.scalar.value, "animations") || v->type != YAML_SEQUENCE_NODE) continue;
                    for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top; ++it) {
                        yaml_node_t *a = yaml_document_get_node(&doc, *it);
                        const char *name = NULL;
                        yaml_node_t *extras = NULL;
                        for (yaml_node_pair_t *q = a->data.mapping.pairs.start; q < a->data.mapping.pairs.top; ++q) {
                            yaml_node_t *qk = yaml_document_get_node(&doc, q->key), *qv = yaml_document_get_node(&doc, q->value);
                            if (!strcmp((const char *)qk->data.scalar.value, "name") && qv->type == YAML_SCALAR_NODE)
                                name = (const char *)qv->data.scalar.value;
                            if (!strcmp((const char *)qk->data.scalar.value, "extras")) extras = qv;
                        }
                        if (!name || strcmp(name, anim) || !extras || extras->type != YAML_MAPPING_NODE) continue;
                        for (yaml_node_pair_t *q = extras->data.mapping.pairs.start; q < extras->data.mapping.pairs.top; ++q) {
                            yaml_node_t *qk = yaml_document_get_node(&doc, q->key), *qv = yaml_document_get_node(&doc, q->value);
                            if (!strcmp((const char *)qk->data.scalar.value, "design_speed") && qv->type == YAML_SCALAR_NODE) {
                                *out = strtof((const char *)qv->data.scalar.value, NULL);
                                ok = 1;
                            }
                        }
                    }
                }
                yaml_document_delete(&doc);
            }
            yaml_parser_delete(&p);
        }
        free(json);
    }
    fclose(fp);
    return ok;
}

typedef struct manifest_bake {
    pp_manifest *m;
    pp_imported *imp;
    pp_rig_info rig;
    pp_check_list checks;
    pp_bake_desc desc;
    pp_bake_result r;
    int ok;
} manifest_bake;

static int bake_manifest(const char *path, const pp_manifest_desc *mdesc, uint32_t threads, manifest_bake *mb) {
    memset(mb, 0, sizeof *mb);
    pp_diag d = {0};
    pp_result res = pp_manifest_load_file(path, mdesc, &mb->m, &d);
    PP_CHECK_MSG(res == PP_OK, "%s", d.message);
    if (res != PP_OK) return 0;
    double t0 = pp_bake_now();
    res = pp_bake_import_manifest(mb->m, &mb->imp, &d);
    if (res == PP_OK) res = pp_rig_prepare(mb->m, mb->imp, &mb->rig, &mb->checks, &d);
    double t_import = pp_bake_now() - t0;
    PP_CHECK_MSG(res == PP_OK, "%s", d.message);
    if (res != PP_OK) return 0;
    PP_CHECK_MSG(pp_check_errors(&mb->checks) == 0, "%s: %s", path,
                 pp_check_first_error(&mb->checks) ? pp_check_first_error(&mb->checks)->message : "");
    pp_bake_desc_from_manifest(mb->m, mb->imp, &mb->rig, &mb->desc);
    mb->desc.threads = threads;
    res = pp_bake_run(&mb->desc, &mb->r, &d);
    PP_CHECK_MSG(res == PP_OK, "%s: %s", path, d.message);
    mb->ok = res == PP_OK;
    if (mb->ok)
        printf("  %s: import %.3f s, analysis %.3f, delaunay %.4f, probes %.3f, meshes %.3f, textures %.3f, pack %.3f\n",
               path, t_import, mb->r.timings.analysis, mb->r.timings.delaunay, mb->r.timings.probes,
               mb->r.timings.meshes, mb->r.timings.textures, mb->r.timings.pack);
    return mb->ok;
}

static void manifest_bake_free(manifest_bake *mb) {
    if (mb->ok) pp_bake_result_free(&mb->r);
    pp_rig_info_free(&mb->rig);
    pp_import_destroy(mb->imp);
    pp_manifest_destroy(mb->m);
}

static const pp_clip *find_clip(const pp_bake_result *r, const char *name) {
    for (uint32_t i = 0; i < r->clip_count; ++i)
        if (!strcmp(r->clips[i].name, name)) return &r->clips[i];
    return NULL;
}

static void test_puppet(void) {
    const char *glb = "content/puppet/puppet.glb";
    if (!file_exists(glb)) {
        printf("  (content/puppet/puppet.glb absent: run puppet-gen; puppet checks skipped)\n");
        return;
    }
    manifest_bake mb;
    if (!bake_manifest("content/puppet/puppet.bake.yaml", NULL, 2, &mb)) { manifest_bake_free(&mb); return; }
    const char *names[] = {"idle", "walk", "run", "idle_crouched", "walk_crouched"};
    for (int i = 0; i < 5; ++i) {
        const pp_clip *c = find_clip(&mb.r, names[i]);
        float design = -1.0f;
        PP_CHECK(c != NULL);
        if (!c || !glb_design_speed(glb, names[i], &design)) continue;
        /* 2% of the design speed; standing clips: below 2 cm/s */
        PP_CHECK_MSG(fabsf(c->speed - design) <= (design > 0.0f ? 0.02f * design : 0.02f),
                     "%s: measured %.4f m/s, design %.4f",
                     names[i], (double)c->speed, (double)design);
        printf("  puppet %-14s measured %.4f m/s design %.4f\n", names[i], (double)c->speed, (double)design);
    }
    PP_CHECK_EQ_INT(mb.r.space_count, 1);
    const pp_bake_space *sp = &mb.r.spaces[0];
    PP_CHECK(sp->has_probe && sp->probe.table.probe_count == 33 * 33);
    float dev = pp_report_pvel1_deviation(&sp->probe.table);
    printf("  p_vel = 1 border deviation from a straight line: %.4f (normalised u)\n", (double)dev);
    PP_CHECK_MSG(dev > 0.02f, "the p_vel = 1 border is straight (deviation %.4f)", (double)dev);
    PP_CHECK_EQ_INT(sp->probe.stats.probes_outside_border, 0);
    const pp_lookup_table *t = &sp->probe.table;
    for (uint32_t k = 0; k < t->probe_count; ++k)
        if (!pp_lookup_border_contains(&sp->probe.border, t->probe_u + k * 2)) {
            PP_CHECK_MSG(0, "probe %u outside the border", k);
            break;
        }
    pp_pack *pack = NULL;
    pp_diag d = {0};
    PP_CHECK(pp_pack_load_memory(mb.r.pack_bytes, mb.r.pack_size, NULL, &pack, &d) == PP_OK);
    if (pack) {
        pp_bake_check_result cr;
        PP_CHECK_MSG(pp_bake_check_pack(pack, 64, 1e-4f, &cr, &d) == PP_OK, "%s", d.message);
        PP_CHECK(cr.probes_checked >= 60);
        pp_pack_destroy(pack);
    }
    PP_CHECK_MSG(sp->probe.stats.grid_max_error <= 0.01f, "grid error %.4f", (double)sp->probe.stats.grid_max_error);
    manifest_bake_free(&mb);
}

static void real_character(const char *manifest, const char *shared_rel, const char *walk, const char *run) {
    char p[512];
    if (!pp_test_shared_path(shared_rel, p, sizeof p)) {
        printf("  (%s absent: skipped)\n", shared_rel);
        return;
    }
    manifest_bake mb;
    if (bake_manifest(manifest, NULL, 2, &mb)) {
        uint32_t with_contacts = 0;
        for (uint32_t i = 0; i < mb.r.clip_count; ++i)
            if (mb.r.clips[i].contact_count > 0) ++with_contacts;
        PP_CHECK_MSG(with_contacts == mb.r.clip_count, "%s: %u of %u clips have contacts", manifest, with_contacts,
                     mb.r.clip_count);
        const pp_clip *w = find_clip(&mb.r, walk), *r = find_clip(&mb.r, run);
        PP_CHECK(w && r);
        if (w && r) {
            printf("  %s: walk %.3f m/s, run %.3f m/s\n", manifest, (double)w->speed, (double)r->speed);
            PP_CHECK_MSG(w->speed > 0.1f && w->speed < r->speed, "%s: walk %.3f, run %.3f", manifest,
                         (double)w->speed, (double)r->speed);
        }
        PP_CHECK(mb.r.space_count == 0 || mb.r.spaces[0].probe.stats.probes_outside_border == 0);
    }
    manifest_bake_free(&mb);
}

static void test_knight(void) {
    real_character("tests/bake/data/knight.bake.yaml", "kaykit-knight/Knight.glb", "walk", "run");
}
static void test_robot(void) {
    real_character("tests/bake/data/robot.bake.yaml", "robot-expressive/RobotExpressive.glb", "walk", "run");
}
static void test_kaykit_clip_library(void) {
    real_character("tests/bake/data/kaykit_medium.bake.yaml", "kaykit-rig-medium/Med_MovementBasic.glb", "walk", "run");
}
static void test_quaternius(void) {
    real_character("tests/bake/data/quaternius.bake.yaml", "quaternius-character/Character.glb", "walk", "run");
}

/* Names that only the source files can resolve are reported at their manifest position. */
static void test_import_names(void) {
    char p[512];
    if (!pp_test_shared_path("kaykit-knight/Knight.glb", p, sizeof p)) {
        printf("  (Knight absent: skipped)\n");
        return;
    }
    static const struct { const char *text; int line, col; const char *needle; } cases[] = {
        {"character: {source: ../../../../shared/data/kaykit-knight/Knight.glb}\n"
         "clips:\n  idle: Idle\n  walk: Wlaking_A\n", 4, 9,
         "clip 'walk': animation 'Wlaking_A' not found in"},
        {"character:\n  source: ../../../../shared/data/kaykit-knight/Knight.glb\n  left_foot: foot_x\n"
         "clips: {idle: Idle}\n", 3, 14,
         "foot joint 'foot_x' not found in the character; did you mean 'foot.l'? joints are root, hips, "},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        pp_manifest *m = NULL;
        pp_diag d = {0};
        const char *name = "tests/bake/data/inline.bake.yaml";
        pp_result r = pp_manifest_load_memory(cases[i].text, strlen(cases[i].text), name, NULL, &m, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (r != PP_OK) continue;
        pp_imported *imp = (pp_imported *)0x1;
        r = pp_bake_import_manifest(m, &imp, &d);
        pp_rig_info rig;
        pp_check_list checks;
        memset(&checks, 0, sizeof checks);
        if (r == PP_OK) {
            r = pp_rig_prepare(m, imp, &rig, &checks, &d);
            if (r == PP_OK) pp_rig_info_free(&rig);
            pp_import_destroy(imp);
            imp = NULL;
        }
        PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
        PP_CHECK(imp == NULL);
        char prefix[128];
        snprintf(prefix, sizeof prefix, "%s:%d:%d: error: ", name, cases[i].line, cases[i].col);
        PP_CHECK_MSG(strncmp(d.message, prefix, strlen(prefix)) == 0, "want '%s': %s", prefix, d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].needle) != NULL, "want '%s': %s", cases[i].needle, d.message);
        if (i == 0) PP_CHECK_MSG(strstr(d.message, "did you mean 'Walking_A'? animations are "), "%s", d.message);
        /* 41 joints or 76 animations do not fit: whole names, then how many more */
        size_t ml = strlen(d.message), tl = strlen(" more; see --inspect");
        PP_CHECK_MSG(ml > tl && strcmp(d.message + ml - tl, " more; see --inspect") == 0, "%s", d.message);
        pp_manifest_destroy(m);
    }
}

/* meshes: include / exclude on the Knight (every weapon and shield of the kit on its hands):
 * the selected meshes and their texture reach the bake; a name that matches nothing is an
 * error at its position with a suggestion and the list of names. */
static pp_result select_knight(const char *glb, const char *meshes_yaml, pp_manifest **out_m, pp_imported **out_imp,
                               pp_bake_desc *bd, pp_diag *d) {
    char text[1024];
    snprintf(text, sizeof text, "character: {source: '%s'}\nclips: {idle: Idle, walk: Walking_A}\nmeshes:\n%s", glb,
             meshes_yaml);
    *out_m = NULL;
    *out_imp = NULL;
    pp_result r = pp_manifest_load_memory(text, strlen(text), "tests/bake/data/inline.bake.yaml", NULL, out_m, d);
    PP_CHECK_MSG(r == PP_OK, "%s", d->message);
    if (r != PP_OK) return r;
    r = pp_bake_import_manifest(*out_m, out_imp, d);
    if (r == PP_OK) {
        pp_rig_info rig;
        pp_check_list checks;
        memset(&checks, 0, sizeof checks);
        r = pp_rig_prepare(*out_m, *out_imp, &rig, &checks, d);
        if (r == PP_OK) {
            pp_bake_desc_from_manifest(*out_m, *out_imp, &rig, bd);
            pp_rig_info_free(&rig);
        }
    }
    return r;
}

static bool has_mesh(const pp_bake_desc *bd, const char *name) {
    for (uint32_t i = 0; i < bd->mesh_count; ++i)
        if (strcmp(bd->meshes[i].name, name) == 0) return true;
    return false;
}

static void test_mesh_selection_knight(void) {
    char glb[512];
    if (!pp_test_shared_path("kaykit-knight/Knight.glb", glb, sizeof glb)) {
        printf("  (Knight absent: skipped)\n");
        return;
    }
    pp_manifest *m;
    pp_imported *imp;
    pp_bake_desc bd;
    pp_diag d = {0};
    /* all: 15 meshes, one texture */
    pp_result r = select_knight(glb, "  enabled: true\n", &m, &imp, &bd, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    uint32_t all = r == PP_OK ? bd.mesh_count : 0;
    PP_CHECK_EQ_INT(all, 15);
    if (r == PP_OK) PP_CHECK_EQ_INT(bd.texture_count, 1);
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    /* include: exactly those, in file order, with their texture */
    r = select_knight(glb, "  include: [PrototypePete_head.001, Cube.11839, PrototypePete_body.020]\n", &m, &imp, &bd, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        PP_CHECK_EQ_INT(bd.mesh_count, 3);
        PP_CHECK(has_mesh(&bd, "PrototypePete_head.001") && has_mesh(&bd, "Cube.11839") &&
                 has_mesh(&bd, "PrototypePete_body.020"));
        PP_CHECK(strcmp(bd.meshes[0].name, "Cube.11839") == 0); /* the sword's node comes first in the file */
        PP_CHECK_EQ_INT(bd.texture_count, 1);
        for (uint32_t i = 0; i < bd.mesh_count; ++i) PP_CHECK(bd.meshes[i].texture == 0);
        /* the bake takes only those */
        bd.blend_space_count = 0;
        pp_bake_result br;
        pp_diag bdg = {0};
        PP_CHECK_MSG(pp_bake_run(&bd, &br, &bdg) == PP_OK, "%s", bdg.message);
        pp_pack *pack = NULL;
        if (br.pack_bytes && pp_pack_load_memory(br.pack_bytes, br.pack_size, NULL, &pack, &bdg) == PP_OK) {
            uint64_t size = 0;
            const void *sec = pp_pack_section(pack, PP_SECTION_MESH, &size);
            pp_mesh_section ms;
            PP_CHECK(sec && pp_mesh_section_parse(sec, size, &ms, &bdg) == PP_OK && ms.mesh_count == 3);
            PP_CHECK(pp_pack_section(pack, PP_SECTION_TEXTURE, &size) != NULL);
            pp_pack_destroy(pack);
        } else {
            PP_CHECK_MSG(0, "pack: %s", bdg.message);
        }
        pp_bake_result_free(&br);
    }
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    /* exclude: the others */
    r = select_knight(glb, "  exclude: [Cube.003, Cube.12993, Cylinder.280, Cylinder.005, Cylinder.022]\n", &m, &imp,
                      &bd, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        PP_CHECK_EQ_INT(bd.mesh_count, all - 5);
        PP_CHECK(!has_mesh(&bd, "Cube.003") && !has_mesh(&bd, "Cylinder.022") && has_mesh(&bd, "Cylinder.010"));
    }
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    /* a typo: error at its line:col, did you mean, the names */
    r = select_knight(glb, "  include: [Cube.125, Cube.1Z4]\n", &m, &imp, &bd, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK(imp == NULL);
    PP_CHECK_MSG(strncmp(d.message, "tests/bake/data/inline.bake.yaml:4:23: error: meshes.include: mesh 'Cube.1Z4' not found",
                         strlen("tests/bake/data/inline.bake.yaml:4:23: error: meshes.include: mesh 'Cube.1Z4' not found")) == 0,
                 "%s", d.message);
    PP_CHECK_MSG(strstr(d.message, "did you mean 'Cube.124'?") && strstr(d.message, "meshes are Cube.003 (node 1H_Sword_Offhand), ") &&
                 strstr(d.message, "PrototypePete_body.020"), "%s", d.message);
    pp_manifest_destroy(m);
    /* a node name (what a DCC tool shows): the error names its mesh */
    r = select_knight(glb, "  exclude: [Round_Shield]\n", &m, &imp, &bd, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "'Round_Shield' is a node; its mesh is 'Cylinder.010'.") != NULL, "%s", d.message);
    pp_manifest_destroy(m);
    /* excluding everything is refused (enabled: false says that) */
    r = select_knight(glb, "  exclude: [Cube.003, Cylinder.280, Cylinder.005, Cylinder.010, Cylinder.022, Cube.11839, "
                      "Cube.12993, Cube.124, Plane.004, Cube.125, Cube.126, PrototypePete_body.020, "
                      "PrototypePete_head.001, Cube.128, Cube.127]\n", &m, &imp, &bd, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_SCHEMA);
    PP_CHECK_MSG(strstr(d.message, "enabled: false") != NULL, "%s", d.message);
    PP_CHECK(imp == NULL);
    pp_manifest_destroy(m);
}

static void test_cmu_bvh(void) {
    char p[512];
    if (!pp_test_shared_path("cmu-bvh/131_01.bvh", p, sizeof p)) {
        printf("  (cmu-bvh absent: skipped)\n");
        return;
    }
    manifest_bake mb;
    if (bake_manifest("tests/bake/data/cmu.bake.yaml", NULL, 2, &mb)) {
        const pp_clip_analysis *a = &mb.r.analyses[0];
        pp_analysis_desc ad = {mb.desc.skeleton, mb.desc.foot_count, {mb.desc.feet[0], mb.desc.feet[1], -1, -1}, 0, 0, 0, {0}};
        float root = 0, foot = 0;
        uint32_t frames = 0;
        pp_diag d = {0};
        PP_CHECK(pp_analysis_contact_speeds(&ad, &mb.r.clips[0], a, &root, &foot, &frames, &d) == PP_OK);
        printf("  CMU 131_01 over %u contact frames: root-motion speed %.4f m/s, stance-foot speed %.4f m/s "
               "(whole clip: root %.4f, probe foot estimate %.4f)\n", frames, (double)root, (double)foot,
               (double)a->root_speed, (double)a->foot_speed);
        PP_CHECK(root > 0.3f && frames > 100);
        PP_CHECK(foot > 0.1f && foot < 3.0f * root);
        /* Issue 4: on a clip with real root motion, the speed measured from the planted
         * foot (what the bake uses for in-place clips) must agree with the root-motion
         * speed within 5%. Frame by frame over the walking part of the take (root faster
         * than 0.3 m/s: this take starts and ends standing), the planted foot is the one
         * that moves least in the world (below 0.15 m/s); its speed relative to the root
         * (model space, i.e. the clip made in place) is compared with the root's. */
        {
            const pp_clip *c = &mb.r.clips[0];
            const pp_skeleton *sk = mb.desc.skeleton;
            const uint32_t jc = c->joint_count, fc = c->frame_count;
            const float dt = c->duration / (float)(fc - 1);
            pp_mat4 *m0 = (pp_mat4 *)malloc(2 * (size_t)jc * sizeof(pp_mat4)), *m1 = m0 ? m0 + jc : NULL;
            double rsum = 0.0, fsum = 0.0;
            uint32_t used = 0;
            int32_t feet[2] = {mb.desc.feet[0], mb.desc.foot_count > 1 ? mb.desc.feet[1] : -1};
            PP_CHECK(m0 != NULL && c->root_motion != NULL && feet[0] >= 0 && feet[1] >= 0);
            for (uint32_t i = 1; m0 && c->root_motion && feet[0] >= 0 && feet[1] >= 0 && i + 1 < fc; ++i) {
                pp_local_to_model_job j0 = {sk, c->frames + (size_t)(i - 1) * jc, m0, jc, NULL};
                pp_local_to_model_job j1 = {sk, c->frames + (size_t)(i + 1) * jc, m1, jc, NULL};
                if (pp_local_to_model_run(&j0) != PP_OK || pp_local_to_model_run(&j1) != PP_OK) break;
                const pp_root_sample *r0 = &c->root_motion[i - 1], *r1 = &c->root_motion[i + 1];
                float rvx = (r1->position.x - r0->position.x) / (2.0f * dt);
                float rvz = (r1->position.z - r0->position.z) / (2.0f * dt);
                float rs = sqrtf(rvx * rvx + rvz * rvz);
                if (rs < 0.3f) continue;
                float best_world = INFINITY, best_rel = 0.0f;
                for (int f = 0; f < 2; ++f) {
                    /* world = Ry(yaw) * model + root position */
                    pp_quat q0 = pp_quat_axis_angle(pp_v3(0, 1, 0), r0->yaw), q1 = pp_quat_axis_angle(pp_v3(0, 1, 0), r1->yaw);
                    pp_vec3 pa = pp_mat4_translation(&m0[feet[f]]), pb = pp_mat4_translation(&m1[feet[f]]);
                    pp_vec3 wa = pp_v3_add(pp_quat_rotate(q0, pa), r0->position);
                    pp_vec3 wb = pp_v3_add(pp_quat_rotate(q1, pb), r1->position);
                    float wx = (wb.x - wa.x) / (2.0f * dt), wz = (wb.z - wa.z) / (2.0f * dt);
                    float w = sqrtf(wx * wx + wz * wz);
                    pp_vec3 dm = pp_quat_rotate(q0, pp_v3_sub(pb, pa));
                    float rel = sqrtf(dm.x * dm.x + dm.z * dm.z) / (2.0f * dt);
                    if (w < best_world) { best_world = w; best_rel = rel; }
                }
                if (best_world > 0.15f) continue;
                rsum += rs;
                fsum += best_rel;
                ++used;
            }
            free(m0);
            PP_CHECK(used > 60);
            if (used) {
                double rm = rsum / used, fm = fsum / used;
                printf("  CMU 131_01 walking part, %u planted frames: root-motion speed %.4f m/s, planted-foot "
                       "speed relative to the root %.4f m/s (%.1f%%)\n", used, rm, fm, 100.0 * fabs(fm - rm) / rm);
                PP_CHECK_MSG(fabs(fm - rm) <= 0.05 * rm, "foot %.4f vs root %.4f m/s", fm, rm);
            }
        }
        PP_CHECK(mb.r.clips[0].contact_count > 0);
    }
    manifest_bake_free(&mb);
}

/* The name list and "did you mean" shared by joint and animation messages. */
static void test_name_helpers(void) {
    static const char *const joints[] = {"mixamorig:Hips", "mixamorig:LeftUpLeg", "mixamorig:LeftFoot",
                                         "mixamorig:RightFoot", "mixamorig:Spine"};
    PP_CHECK(pp_bake_closest_name("LeftFoot", joints, 5) == joints[2]);
    PP_CHECK(pp_bake_closest_name("leftfoot", joints, 5) == joints[2]);
    PP_CHECK(pp_bake_closest_name("RightFot", joints, 5) == joints[3]);
    PP_CHECK(pp_bake_closest_name("Rig:Spine", joints, 5) == joints[4]);
    PP_CHECK(pp_bake_closest_name("Tail", joints, 5) == NULL);
    static const char *const anims[] = {"", "Armature|Idle", "Armature|Walk", "", "CharacterArmature|Run"};
    PP_CHECK(pp_bake_closest_name("Idle", anims, 5) == anims[1]);
    PP_CHECK(pp_bake_closest_name("idel", anims, 5) == anims[1]);
    PP_CHECK(pp_bake_closest_name("Rnu", anims, 5) == anims[4]);
    /* never an unnamed animation, whatever the word */
    PP_CHECK(pp_bake_closest_name("(unnamed)", anims, 5) == NULL);
    PP_CHECK(pp_bake_closest_name("", anims, 5) == NULL);
    static const char *const unnamed[] = {"", "", ""};
    PP_CHECK(pp_bake_closest_name("x", unnamed, 3) == NULL);
    char out[400];
    pp_bake_name_list(anims, 5, out, sizeof out);
    PP_CHECK_MSG(strcmp(out, "#0 (unnamed), Armature|Idle, Armature|Walk, #3 (unnamed), CharacterArmature|Run") == 0,
                 "%s", out);
    /* a long list ends with "and N more; see --inspect", every name written whole */
    const char *many[60];
    char names[60][40];
    for (int i = 0; i < 60; ++i) {
        snprintf(names[i], sizeof names[i], "mixamorig:LongJointName%02d", i);
        many[i] = names[i];
    }
    for (size_t size = 40; size <= sizeof out; size += 37) {
        pp_bake_name_list(many, 60, out, size);
        PP_CHECK(strlen(out) < size);
        const char *tail = strstr(out, " more; see --inspect");
        PP_CHECK_MSG(tail && tail[strlen(" more; see --inspect")] == '\0', "size %zu: %s", size, out);
        /* every item before "and N more" is a whole name */
        unsigned listed = 0, rest = 0;
        const char *and_ = strstr(out, "and ");
        if (and_) sscanf(and_, "and %u more", &rest);
        for (const char *p = out; p < (and_ ? and_ : out + strlen(out));) {
            const char *e = strstr(p, ", ");
            size_t n = e && e < and_ ? (size_t)(e - p) : (size_t)((and_ ? and_ : out + strlen(out)) - p);
            while (n > 0 && p[n - 1] == ' ') --n;
            if (n == 0) break;
            char item[64];
            snprintf(item, sizeof item, "%.*s", (int)n, p);
            PP_CHECK_MSG(strcmp(item, names[listed]) == 0, "size %zu: item '%s' is not '%s'", size, item, names[listed]);
            ++listed;
            p += n;
            while (*p == ',' || *p == ' ') ++p;
        }
        PP_CHECK_MSG(listed + rest == 60, "size %zu: %u listed + %u more: %s", size, listed, rest, out);
    }
    pp_bake_name_list(many, 3, out, sizeof out);
    PP_CHECK(strstr(out, "more") == NULL);
}


/* pp_check_bake on the fixture: a clean bake raises nothing; a walk that turns (root
 * motion yaw), an in-place take that slows down, and a probe table that folds back each
 * raise their class; feet detection finds the fixture's two feet. */
static uint32_t bake_and_check(fixture_bake *fb, pp_check_list *checks) {
    pp_bake_result r;
    pp_diag d = {0};
    memset(checks, 0, sizeof *checks);
    pp_result res = pp_bake_run(&fb->desc, &r, &d);
    PP_CHECK_MSG(res == PP_OK, "%s", d.message);
    if (res != PP_OK) return 0;
    pp_check_bake(&fb->desc, &r, checks);
    for (uint32_t i = 0; i < checks->count; ++i) printf("    [%s] %s\n", checks->items[i].cls, checks->items[i].message);
    pp_bake_result_free(&r);
    return checks->count;
}

static void test_checks(void) {
    fixture_bake fb;
    pp_check_list checks;
    /* clean: in place and with root motion */
    for (int rm = 0; rm < 2; ++rm) {
        if (!fixture_bake_init(&fb, rm, 9)) { PP_CHECK(0); return; }
        PP_CHECK_EQ_INT(bake_and_check(&fb, &checks), 0);
        /* the feet the clips show are the fixture's */
        pp_feet_report fr;
        pp_diag d = {0};
        PP_CHECK(pp_analysis_detect_feet(&fb.f->skeleton, fb.f->clips, fb.f->clip_count, NULL, NULL, 0, &fr, &d) == PP_OK);
        PP_CHECK_EQ_INT(fr.count, 2);
        PP_CHECK(fr.count == 2 && fr.joints[0] == fb.f->left_foot && fr.joints[1] == fb.f->right_foot);
        pp_fixture_destroy(fb.f);
    }
    /* no feet: a pose whose only joint near the ground is the root (everything else lifted
     * 1 m by the pelvis): no leaf reaches the ground, nothing is called a foot */
    if (fixture_bake_init(&fb, 0, 9)) {
        const pp_skeleton *sk = &fb.f->skeleton;
        pp_transform *pose = (pp_transform *)malloc(sizeof *pose * sk->joint_count);
        if (pose) {
            memcpy(pose, sk->rest, sizeof *pose * sk->joint_count);
            pose[fb.f->pelvis].translation.y += 1.0f;
            pp_clip lifted = fb.f->clips[0];
            lifted.frames = pose;
            lifted.frame_count = 1;
            lifted.duration = 0.0f;
            pp_feet_report fr;
            pp_diag d = {0};
            PP_CHECK(pp_analysis_detect_feet(sk, &lifted, 1, NULL, NULL, 0, &fr, &d) == PP_OK);
            PP_CHECK_EQ_INT(fr.count, 0);
            free(pose);
        }
        pp_fixture_destroy(fb.f);
    }
    /* turning: the root-motion walk turns 60 degrees over its cycle */
    if (!fixture_bake_init(&fb, 1, 9)) { PP_CHECK(0); return; }
    {
        pp_clip clips[PP_FIXTURE_MAX_CLIPS];
        memcpy(clips, fb.f->clips, sizeof clips);
        const pp_clip *w = &fb.f->clips[1];
        pp_root_sample *rm = (pp_root_sample *)malloc(sizeof *rm * w->frame_count);
        PP_CHECK(rm != NULL && w->root_motion != NULL);
        if (rm && w->root_motion) {
            for (uint32_t i = 0; i < w->frame_count; ++i) {
                rm[i] = w->root_motion[i];
                rm[i].yaw = 1.0472f * (float)i / (float)(w->frame_count - 1);
            }
            clips[1].root_motion = rm;
            fb.desc.clips = clips;
            bake_and_check(&fb, &checks);
            PP_CHECK(pp_check_has(&checks, "turning") && !pp_check_errors(&checks));
        }
        free(rm);
    }
    pp_fixture_destroy(fb.f);
    /* speed-variation: an in-place take (no loop) that walks one cycle, then the same
     * cycle at half the pace (every frame twice) */
    if (!fixture_bake_init(&fb, 0, 9)) { PP_CHECK(0); return; }
    {
        pp_clip clips[PP_FIXTURE_MAX_CLIPS];
        memcpy(clips, fb.f->clips, sizeof clips);
        const pp_clip *w = &fb.f->clips[1];
        const uint32_t jc = w->joint_count, n = w->frame_count - 1; /* the loop's last frame = first */
        const uint32_t total = n * 3 + 1;
        pp_transform *fr = (pp_transform *)malloc(sizeof *fr * jc * total);
        PP_CHECK(fr != NULL);
        if (fr) {
            for (uint32_t i = 0; i < total; ++i) {
                uint32_t src = i < n ? i : (i - n) / 2 % n;
                memcpy(fr + (size_t)i * jc, w->frames + (size_t)src * jc, sizeof *fr * jc);
            }
            clips[1].frames = fr;
            clips[1].frame_count = total;
            clips[1].duration = w->duration * (float)(total - 1) / (float)n;
            clips[1].flags &= ~(uint32_t)PP_CLIP_LOOP;
            fb.desc.clips = clips;
            bake_and_check(&fb, &checks);
            PP_CHECK(pp_check_has(&checks, "speed-variation"));
            for (uint32_t i = 0; i < checks.count; ++i)
                if (!strcmp(checks.items[i].cls, "speed-variation"))
                    PP_CHECK_MSG(strstr(checks.items[i].message, "clip 'walk'") && strstr(checks.items[i].message, "range: ["),
                                 "%s", checks.items[i].message);
        }
        free(fr);
    }
    /* lookup-monotone: a measured table whose speed goes down along the axis */
    {
        fb.desc.clips = fb.f->clips;
        pp_bake_result r;
        pp_diag d = {0};
        if (pp_bake_run(&fb.desc, &r, &d) == PP_OK) {
            pp_lookup_table *t = &r.spaces[0].probe.table;
            float *u = (float *)malloc(sizeof(float) * t->probe_count * t->dim);
            if (u) {
                memcpy(u, t->probe_u, sizeof(float) * t->probe_count * t->dim);
                u[4 * t->dim] = u[6 * t->dim] + 0.5f; /* probe 4 faster than probe 5 next to it */
                const float *keep = t->probe_u;
                t->probe_u = u;
                memset(&checks, 0, sizeof checks);
                pp_check_bake(&fb.desc, &r, &checks);
                t->probe_u = keep;
                PP_CHECK(pp_check_has(&checks, "lookup-monotone"));
                for (uint32_t i = 0; i < checks.count; ++i) printf("    [%s] %s\n", checks.items[i].cls, checks.items[i].message);
                free(u);
            }
            pp_bake_result_free(&r);
        } else {
            PP_CHECK_MSG(0, "%s", d.message);
        }
    }
    pp_fixture_destroy(fb.f);
}

int main(void) {
    PP_RUN(test_analysis_in_place);
    PP_RUN(test_analysis_root_motion);
    PP_RUN(test_analysis_errors);
    PP_RUN(test_bake_fixture);
    PP_RUN(test_bake_errors);
    PP_RUN(test_puppet);
    PP_RUN(test_knight);
    PP_RUN(test_robot);
    PP_RUN(test_quaternius);
    PP_RUN(test_kaykit_clip_library);
    PP_RUN(test_cmu_bvh);
    PP_RUN(test_import_names);
    PP_RUN(test_mesh_selection_knight);
    PP_RUN(test_name_helpers);
    PP_RUN(test_checks);
    return pp_test_finish();
}
