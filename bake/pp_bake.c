/* pp_bake.c: the in-memory bake pipeline (see pp_bake.h). */
#define _POSIX_C_SOURCE 200809L
#include "pp_bake.h"
#include "pp_clip_compact.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pp_cgal.h"
#include "pp_gltf_read.h"
#include "pp_import.h"
#include "pp_lookup_build.h"
#include "pp_input.h"
#include "pp_lookup.h"
#include "pp_meta.h"
#include "pp_pack.h"
#include "pp_pack_write.h"
#include "pp_rig.h"
#include "pp_roles.h"
#ifdef PP_BAKE_HAVE_MESH
#include "pp_draco_encode.h"
#include "pp_snowball.h"
#endif

double pp_bake_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

typedef struct progress_ctx { const pp_bake_desc *desc; const char *stage; } progress_ctx;

static void probe_progress(void *user, uint32_t done, uint32_t total) {
    progress_ctx *p = (progress_ctx *)user;
    p->desc->progress(p->desc->progress_user, p->stage, done, total);
}

/* Compact clips first, so that the analysis and the probes measure the frames the runtime
 * will decode and play. A clip with no encoding within tolerance stays floats. */
static pp_result compact_clips(const pp_bake_desc *d, pp_bake_result *r, pp_diag *diag) {
    const uint32_t n = d->clip_count ? d->clip_count : 1u;
    r->compact = (pp_clip_compress_stats *)calloc(n, sizeof *r->compact);
    r->compact_blobs_ = (uint8_t **)calloc(n, sizeof *r->compact_blobs_);
    r->compact_sizes_ = (size_t *)calloc(n, sizeof *r->compact_sizes_);
    r->compact_frames_ = (pp_transform **)calloc(n, sizeof *r->compact_frames_);
    if (!r->compact || !r->compact_blobs_ || !r->compact_sizes_ || !r->compact_frames_)
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory (compact clips)");
    pp_clip_compress_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.skeleton = d->skeleton;
    cd.tolerance = d->clip_compact_tolerance;
    for (uint32_t i = 0; i < d->clip_count; ++i) {
        const pp_clip *c = &d->clips[i];
        uint8_t *blob = NULL;
        size_t size = 0;
        pp_diag cdg = {0};
        if (pp_clip_compress(&cd, c, &blob, &size, &r->compact[i], &cdg) != PP_OK) continue;
        pp_transform *f = (pp_transform *)malloc((size_t)c->frame_count * c->joint_count * sizeof(pp_transform));
        if (!f || pp_clip_compact_decode(blob, size, c->frame_count, c->joint_count, NULL, f, &cdg) != PP_OK) {
            free(f);
            pp_clip_compress_free(&cd, blob);
            memset(&r->compact[i], 0, sizeof r->compact[i]);
            continue;
        }
        r->compact_blobs_[i] = blob;
        r->compact_sizes_[i] = size;
        r->compact_frames_[i] = f;
    }
    return PP_OK;
}

void pp_bake_result_free(pp_bake_result *r) {
    if (!r) return;
    for (uint32_t i = 0; r->compact_blobs_ && i < r->clip_count; ++i) pp_free(NULL, r->compact_blobs_[i]);
    for (uint32_t i = 0; r->compact_frames_ && i < r->clip_count; ++i) free(r->compact_frames_[i]);
    free(r->compact_blobs_);
    free(r->compact_sizes_);
    free(r->compact_frames_);
    for (uint32_t i = 0; i < r->space_count && r->spaces; ++i) {
        pp_bake_space *s = &r->spaces[i];
        free(s->points);
        free(s->clips);
        pp_free(NULL, s->simplices);
        if (s->has_probe) pp_probe_result_free(&s->probe);
    }
    free(r->spaces);
    free(r->clips);
    free(r->analyses);
    free(r->compact);
    free(r->mesh_info);
    pp_pack_writer_destroy((pp_pack_writer *)r->writer_);
    memset(r, 0, sizeof *r);
}

/* The inputs of a space's axes: the manifest's (the loader applies the defaults); a desc
 * built in code that leaves them 0 gets today's rule (pp_input_legacy). */
static void space_inputs(const pp_manifest_blend_space *ms, uint8_t *out) {
    uint32_t kinds[PP_INPUT_MAX_AXES] = {0};
    uint8_t legacy[PP_INPUT_MAX_AXES] = {0};
    const uint32_t dim = ms->dim < PP_INPUT_MAX_AXES ? ms->dim : PP_INPUT_MAX_AXES;
    for (uint32_t j = 0; j < dim; ++j) kinds[j] = ms->axes[j].kind == PP_MANIFEST_AXIS_LINEAR ? 1u : 0u;
    pp_input_legacy(kinds, dim, legacy);
    int declared = 0;
    for (uint32_t j = 0; j < dim; ++j) declared |= ms->axes[j].input != PP_INPUT_NONE;
    for (uint32_t j = 0; j < dim; ++j) out[j] = declared ? (uint8_t)ms->axes[j].input : legacy[j];
}

static pp_result bake_space(const pp_bake_desc *d, pp_bake_result *r, uint32_t index, pp_diag *diag) {
    const pp_manifest_blend_space *ms = &d->blend_spaces[index];
    pp_bake_space *s = &r->spaces[index];
    s->name = ms->name;
    const uint32_t dim = ms->dim, n = ms->point_count;
    if (dim < 1 || dim > PP_LOOKUP_MAX_DIM || n < 2 || n > PP_BLENDSPACE_MAX_POINTS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "blend space '%s': %u axes, %u points", ms->name, dim, n);
    s->points = (float *)calloc((size_t)n * dim, sizeof(float));
    s->clips = (uint32_t *)calloc(n, sizeof(uint32_t));
    if (!s->points || !s->clips) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    for (uint32_t i = 0; i < n; ++i) {
        if (ms->points[i].clip >= r->clip_count)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "blend space '%s': point %u names clip %u of %u", ms->name, i,
                               ms->points[i].clip, r->clip_count);
        s->clips[i] = ms->points[i].clip;
        for (uint32_t j = 0; j < dim; ++j) s->points[i * dim + j] = ms->points[i].at[j];
    }
    double t0 = pp_bake_now();
    uint32_t simplex_count = 0;
    pp_diag cd = {0};
    pp_result res = pp_cgal_delaunay(dim, s->points, n, NULL, &s->simplices, &simplex_count, &cd);
    if (res != PP_OK)
        return pp_diag_set(diag, res, NULL, 0, 0, "blend space '%s': triangulating the clip points: %s",
                           ms->name, cd.message);
    s->delaunay_seconds = pp_bake_now() - t0;
    r->timings.delaunay += s->delaunay_seconds;
    s->view.name = ms->name;
    s->view.dim = dim;
    s->view.point_count = n;
    s->view.points = s->points;
    s->view.clips = s->clips;
    s->view.simplex_count = simplex_count;
    s->view.simplices = s->simplices;
    res = pp_blendspace_validate(&s->view, r->clip_count, &cd);
    if (res != PP_OK)
        return pp_diag_set(diag, res, NULL, 0, 0, "blend space '%s': %s", ms->name, cd.message);

    int measured = 0;
    for (uint32_t j = 0; j < dim; ++j)
        if (ms->axes[j].kind == PP_MANIFEST_AXIS_MEASURED) measured = 1;
    if (!measured) return PP_OK; /* a purely linear space needs no lookup table */

    pp_probe_desc pd;
    memset(&pd, 0, sizeof pd);
    pd.skeleton = d->skeleton;
    pd.clips = r->clips;
    pd.clip_count = r->clip_count;
    pd.blendspace = &s->view;
    pd.blendspace_index = index;
    for (uint32_t j = 0; j < dim; ++j) {
        if (ms->axes[j].kind == PP_MANIFEST_AXIS_LINEAR) {
            pd.axes[j].kind = PP_LOOKUP_AXIS_LINEAR;
            pd.axes[j].a = ms->axes[j].range[0];
            pd.axes[j].b = ms->axes[j].range[1];
        } else if (ms->axes[j].measure == PP_MANIFEST_MEASURE_TURN_RATE) {
            pd.axes[j].kind = PP_LOOKUP_AXIS_TURN_RATE;
        } else {
            pd.axes[j].kind = PP_LOOKUP_AXIS_SPEED;
        }
        pd.density[j] = ms->grid ? ms->grid : PP_MANIFEST_DEFAULT_GRID;
    }
    space_inputs(ms, pd.inputs);
    pd.power = ms->idw_power > 0.0f ? ms->idw_power : PP_MANIFEST_DEFAULT_IDW_POWER;
    pd.nodal = ms->idw_nodal;
    pd.grid_encoding = PP_LOOKUP_GRID_U16; /* LOOK v4: the measured axes in 16 bits (issue 15) */
    pd.sync = ms->sync;
    pd.samples = d->probe_samples;
    pd.threads = d->threads ? d->threads : 1;
    pd.foot_count = d->foot_count;
    memcpy(pd.feet, d->feet, sizeof pd.feet);
    if (ms->border == PP_MANIFEST_BORDER_CONCAVE) {
        if (dim != 2)
            return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                               "blend space '%s': a concave border needs 2 axes (has %u); use convex",
                               ms->name, dim);
        pd.border_kind = PP_BORDER_ALPHA_SHAPE;
    } else {
        pd.border_kind = PP_BORDER_CONVEX_HULL;
    }
    pd.speed_axis = -1;
    pd.cancel_or_null = d->cancel_or_null;
    progress_ctx pc = {d, ms->name};
    if (d->progress) {
        pd.progress = probe_progress;
        pd.progress_user = &pc;
    }
    res = pp_probe_bake(&pd, &s->probe, &cd);
    if (res != PP_OK)
        return pp_diag_set(diag, res, NULL, 0, 0, "blend space '%s': probe table: %s", ms->name, cd.message);
    s->has_probe = 1;
    r->timings.probes += s->probe.stats.measure_seconds + s->probe.stats.grid_seconds +
                         s->probe.stats.border_seconds + s->probe.stats.check_seconds;
    return PP_OK;
}

static pp_result add_lookup_sections(pp_pack_writer *w, const pp_bake_result *r, pp_diag *diag) {
    pp_lookup_table tables[PP_LOOKUP_MAX_TABLES];
    pp_lookup_border borders[PP_LOOKUP_MAX_TABLES];
    uint32_t count = 0;
    for (uint32_t i = 0; i < r->space_count; ++i) {
        if (!r->spaces[i].has_probe) continue;
        if (count == PP_LOOKUP_MAX_TABLES)
            return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "more than %u measured blend spaces",
                               PP_LOOKUP_MAX_TABLES);
        tables[count] = r->spaces[i].probe.table;
        borders[count] = r->spaces[i].probe.border;
        tables[count].blendspace = borders[count].blendspace = i;
        ++count;
    }
    if (!count) return PP_OK;
    size_t size = 0;
    pp_result res = pp_lookup_encode(tables, count, NULL, 0, &size, diag);
    if (res != PP_OK) return res;
    void *buf = malloc(size ? size : 1);
    if (!buf) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    res = pp_lookup_encode(tables, count, buf, size, &size, diag);
    if (res == PP_OK) res = pp_pack_writer_add_section(w, PP_SECTION_LOOKUP, buf, size, 0, diag);
    free(buf);
    if (res != PP_OK) return res;
    res = pp_lookup_border_encode(borders, count, NULL, 0, &size, diag);
    if (res != PP_OK) return res;
    buf = malloc(size ? size : 1);
    if (!buf) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    res = pp_lookup_border_encode(borders, count, buf, size, &size, diag);
    if (res == PP_OK) res = pp_pack_writer_add_section(w, PP_SECTION_BORDER, buf, size, 0, diag);
    free(buf);
    return res;
}

#ifdef PP_BAKE_HAVE_MESH
static pp_result add_meshes(pp_pack_writer *w, const pp_bake_desc *d, pp_bake_result *r, pp_diag *diag) {
    uint32_t mesh_count = d->mesh_options.enabled ? d->mesh_count : 0;
    if (!mesh_count && !d->snowball.enabled) return PP_OK;
    pp_draco_blob *blobs = (pp_draco_blob *)calloc(mesh_count + 1, sizeof *blobs);
    pp_mesh_record *recs = (pp_mesh_record *)calloc(mesh_count + PP_SNOWBALL_MAX_LODS, sizeof *recs);
    r->mesh_info = (pp_bake_mesh_info *)calloc(mesh_count + 1, sizeof *r->mesh_info);
    pp_snowball *ball = NULL;
    uint32_t rec_count = mesh_count;
    pp_result res = PP_OK;
    if (!blobs || !recs || !r->mesh_info) res = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    pp_draco_encode_desc ed;
    memset(&ed, 0, sizeof ed);
    ed.quantization.position_bits = (uint8_t)d->mesh_options.position_bits;
    ed.quantization.normal_bits = (uint8_t)d->mesh_options.normal_bits;
    ed.quantization.uv_bits = (uint8_t)d->mesh_options.uv_bits;
    ed.quantization.weight_bits = (uint8_t)d->mesh_options.weight_bits;
    ed.compression_level = d->mesh_options.compression_level;
    uint32_t done = 0;
    char names[64][32];
    for (uint32_t i = 0; i < mesh_count && res == PP_OK; ++i) {
        const pp_mesh *m = &d->meshes[i];
        pp_diag md = {0};
        res = pp_draco_encode(m, d->skeleton->joint_count, &ed, &blobs[i], &md);
        if (res != PP_OK) {
            pp_diag_set(diag, res, NULL, 0, 0, "mesh %u '%s': %s", i, m->name ? m->name : "?", md.message);
            break;
        }
        ++done;
        const char *name = m->name;
        /* names must be unique per LOD: suffix duplicates and unnamed meshes by index */
        int clash = !name || !name[0];
        for (uint32_t j = 0; j < i && !clash; ++j)
            if (recs[j].name && strcmp(recs[j].name, name) == 0) clash = 1;
        if (clash) {
            char *buf = i < 64 ? names[i] : NULL;
            if (!buf) {
                res = pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "too many unnamed meshes");
                break;
            }
            snprintf(buf, 32, "mesh_%u", i);
            name = buf;
        }
        recs[i] = pp_draco_blob_record(&blobs[i], name, m->joints ? d->skeleton->joint_count : 0);
        recs[i].texture = m->texture < (int32_t)d->texture_count ? m->texture : -1;
        /* a skinned mesh follows its joints; rigid_joint is for unskinned meshes only */
        recs[i].rigid_joint = m->joints ? -1 : m->rigid_joint;
        r->mesh_info[i].source_vertices = m->vertex_count;
        r->mesh_info[i].source_indices = m->index_count;
        r->mesh_info[i].vertices = blobs[i].vertex_count;
        r->mesh_info[i].indices = blobs[i].index_count;
        r->mesh_info[i].bytes = blobs[i].size;
    }
    if (res == PP_OK && d->snowball.enabled) {
        /* snowball LODs (paper section 5): OpenSubdiv Catmull-Clark on a cube cage, unit sphere */
        pp_snowball_desc sd;
        memset(&sd, 0, sizeof sd);
        sd.lod_count = d->snowball.levels > 0 ? (uint32_t)d->snowball.levels : 3;
        sd.draco.quantization.position_bits = (uint8_t)d->snowball.position_bits;
        sd.draco.compression_level = d->mesh_options.compression_level;
        pp_diag sdg = {0};
        res = pp_snowball_create(&sd, &ball, &sdg);
        if (res != PP_OK) pp_diag_set(diag, res, NULL, 0, 0, "snowball: %s", sdg.message);
        else {
            rec_count += pp_snowball_records(ball, "snowball", recs + mesh_count, PP_SNOWBALL_MAX_LODS);
            r->snowball_lods = ball->lod_count;
        }
    }
    if (res == PP_OK && rec_count) {
        uint64_t size = 0;
        res = pp_mesh_section_measure(recs, rec_count, &size, diag);
        void *buf = res == PP_OK ? malloc((size_t)size) : NULL;
        if (res == PP_OK && !buf) res = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
        if (res == PP_OK) res = pp_mesh_section_write(recs, rec_count, buf, size, &size, diag);
        if (res == PP_OK) res = pp_pack_writer_add_section(w, PP_SECTION_MESH, buf, (size_t)size, 0, diag);
        if (res == PP_OK) {
            r->mesh_count = mesh_count;
            r->mesh_bytes = size;
        }
        free(buf);
    }
    for (uint32_t i = 0; i < done; ++i) pp_draco_blob_free(&blobs[i]);
    pp_snowball_destroy(ball);
    free(blobs);
    free(recs);
    return res;
}
#endif

static pp_result add_textures(pp_pack_writer *w, const pp_bake_desc *d, pp_bake_result *r, pp_diag *diag) {
    if (!d->texture_count) return PP_OK;
    uint8_t **png = (uint8_t **)calloc(d->texture_count, sizeof *png);
    size_t *png_size = (size_t *)calloc(d->texture_count, sizeof *png_size);
    uint32_t *dims = (uint32_t *)calloc((size_t)d->texture_count * 3, sizeof *dims);
    pp_result res = PP_OK;
    if (!png || !png_size || !dims) res = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    size_t total = 8;
    int max = d->mesh_options.max_texture_size > 0 ? d->mesh_options.max_texture_size : 1024;
    for (uint32_t i = 0; i < d->texture_count && res == PP_OK; ++i) {
        const pp_image *img = &d->textures[i];
        pp_image resized = {0, 0, 0, NULL};
        const pp_image *src = img;
        pp_diag id = {0};
        if (img->width > (uint32_t)max || img->height > (uint32_t)max) {
            double s = (double)max / (double)(img->width > img->height ? img->width : img->height);
            uint32_t nw = (uint32_t)(img->width * s + 0.5), nh = (uint32_t)(img->height * s + 0.5);
            res = pp_image_resize(img, nw ? nw : 1, nh ? nh : 1, &resized, &id);
            if (res != PP_OK) {
                pp_diag_set(diag, res, NULL, 0, 0, "texture %u: resize: %s", i, id.message);
                break;
            }
            src = &resized;
        }
        res = pp_image_encode_png(src, &png[i], &png_size[i], &id);
        dims[i * 3] = src->width;
        dims[i * 3 + 1] = src->height;
        dims[i * 3 + 2] = src->channels;
        if (resized.pixels) pp_image_free(&resized);
        if (res != PP_OK) {
            pp_diag_set(diag, res, NULL, 0, 0, "texture %u: PNG encoding: %s", i, id.message);
            break;
        }
        total += 16 + ((png_size[i] + 3) & ~(size_t)3);
    }
    if (res == PP_OK) {
        uint8_t *buf = (uint8_t *)calloc(1, total);
        if (!buf) res = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
        else {
            pp_wr_u32le(buf, PP_BAKE_TEXTURE_VERSION);
            pp_wr_u32le(buf + 4, d->texture_count);
            size_t off = 8;
            for (uint32_t i = 0; i < d->texture_count; ++i) {
                pp_wr_u32le(buf + off, dims[i * 3]);
                pp_wr_u32le(buf + off + 4, dims[i * 3 + 1]);
                pp_wr_u32le(buf + off + 8, dims[i * 3 + 2]);
                pp_wr_u32le(buf + off + 12, (uint32_t)png_size[i]);
                memcpy(buf + off + 16, png[i], png_size[i]);
                off += 16 + ((png_size[i] + 3) & ~(size_t)3);
            }
            res = pp_pack_writer_add_section(w, PP_SECTION_TEXTURE, buf, total, 0, diag);
            r->texture_bytes = total;
            free(buf);
        }
    }
    for (uint32_t i = 0; png && i < d->texture_count; ++i) free(png[i]);
    free(png);
    free(png_size);
    free(dims);
    return res;
}

pp_result pp_bake_run(const pp_bake_desc *d, pp_bake_result *out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bake: NULL result");
    memset(out, 0, sizeof *out);
    if (!d || !d->skeleton || (!d->clips && d->clip_count) || (d->blend_space_count && !d->blend_spaces))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bake: NULL input");
    if (d->clip_count == 0) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bake: no clips");
    double t_start = pp_bake_now();
    pp_bake_result *r = out;
    pp_result res = PP_OK;
    r->clip_count = d->clip_count;
    r->clips = (pp_clip *)calloc(d->clip_count, sizeof(pp_clip));
    r->analyses = (pp_clip_analysis *)calloc(d->clip_count, sizeof(pp_clip_analysis));
    if (d->blend_space_count) r->spaces = (pp_bake_space *)calloc(d->blend_space_count, sizeof(pp_bake_space));
    if (!r->clips || !r->analyses || (d->blend_space_count && !r->spaces)) {
        pp_bake_result_free(r);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    }
    r->space_count = d->blend_space_count;

    /* analysis */
    double t0 = pp_bake_now();
    pp_analysis_desc ad;
    memset(&ad, 0, sizeof ad);
    ad.skeleton = d->skeleton;
    if (d->foot_count > PP_MAX_FEET) {
        pp_bake_result_free(r);
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bake: %u feet (limit %u)", d->foot_count,
                           PP_MAX_FEET);
    }
    ad.foot_count = d->foot_count;
    memcpy(ad.feet, d->feet, sizeof ad.feet);
    ad.contact_height = d->analysis.contact_height;
    ad.contact_speed = d->analysis.contact_speed;
    ad.min_contact = d->analysis.min_contact;
    /* In-place clips have no travelling root: the frame their feet are measured in is the
     * skeleton's top root (ground level, model space), not a hips/pelvis joint that leans
     * and sways (which would bias stance-foot speeds by the lean angle). */
    int32_t top = 0;
    for (uint32_t k = d->foot_count; k-- > 0;)
        if (d->feet[k] >= 0) top = d->feet[k];
    for (uint32_t guard = 0; top >= 0 && (uint32_t)top < d->skeleton->joint_count &&
                             d->skeleton->parents[top] >= 0 && guard < PP_MAX_JOINTS; ++guard)
        top = d->skeleton->parents[top];
    if (d->clip_compact_tolerance > 0.0f) res = compact_clips(d, r, diag);
    for (uint32_t i = 0; i < d->clip_count && res == PP_OK; ++i) {
        const pp_transform *frames = r->compact && r->compact_frames_[i] ? r->compact_frames_[i] : d->clips[i].frames;
        r->clips[i] = d->clips[i];
        r->clips[i].frames = frames;
        if (!(r->clips[i].flags & PP_CLIP_ROOT_MOTION) && top >= 0) r->clips[i].root_joint = (uint32_t)top;
        res = pp_analysis_run(&ad, &r->clips[i], &r->analyses[i], diag);
        if (res == PP_OK) pp_analysis_apply(&r->analyses[i], &r->clips[i]);
        if (d->progress) d->progress(d->progress_user, "analysis", i + 1, d->clip_count);
        if (res == PP_OK && d->cancel_or_null && *d->cancel_or_null)
            res = pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "interrupted");
    }
    r->timings.analysis = pp_bake_now() - t0;

    /* blend spaces: Delaunay + probes */
    for (uint32_t i = 0; i < d->blend_space_count && res == PP_OK; ++i) res = bake_space(d, r, i, diag);

    /* pack */
    pp_pack_writer *w = NULL;
    if (res == PP_OK) res = pp_pack_writer_create(NULL, &w, diag);
    r->writer_ = w;
    t0 = pp_bake_now();
    if (res == PP_OK) res = pp_pack_writer_set_skeleton(w, d->skeleton, diag);
    for (uint32_t i = 0; i < r->clip_count && res == PP_OK; ++i)
        res = pp_pack_writer_add_clip(w, &r->clips[i], NULL, diag);
    for (uint32_t i = 0; r->compact && i < r->clip_count && res == PP_OK; ++i)
        if (r->compact_blobs_[i])
            res = pp_pack_writer_set_clip_compact(w, i, r->compact_blobs_[i], r->compact_sizes_[i], diag);
    for (uint32_t i = 0; i < r->space_count && res == PP_OK; ++i)
        res = pp_pack_writer_add_blendspace(w, &r->spaces[i].view, NULL, diag);
    if (res == PP_OK) res = add_lookup_sections(w, r, diag);
    double t_pack = pp_bake_now() - t0;
    t0 = pp_bake_now();
#ifdef PP_BAKE_HAVE_MESH
    if (res == PP_OK) res = add_meshes(w, d, r, diag);
#endif
    r->timings.meshes = pp_bake_now() - t0;
    t0 = pp_bake_now();
    if (res == PP_OK && d->mesh_options.enabled) res = add_textures(w, d, r, diag);
    r->timings.textures = pp_bake_now() - t0;
    t0 = pp_bake_now();
    if (res == PP_OK) {
        char meta[12288], feet[1100] = "";
        const pp_skeleton *sk = d->skeleton;
        size_t used = 0;
        for (uint32_t k = 0; k < d->foot_count && k < PP_MAX_FEET; ++k) {
            if (d->feet[k] < 0 || (uint32_t)d->feet[k] >= sk->joint_count) continue;
            int wr = snprintf(feet + used, sizeof feet - used, "%s%.250s", used ? ", " : "", sk->joint_names[d->feet[k]]);
            if (wr > 0 && (size_t)wr < sizeof feet - used) used += (size_t)wr;
        }
        int n = snprintf(meta, sizeof meta,
                         "tool: puppet-bake\nversion: %s\nmanifest: %.400s\nfeet: %s\nforward: %.8s\n"
                         "probe_samples: %u\n",
                         PP_VERSION_STRING, d->manifest_path ? d->manifest_path : "(none)", used ? feet : "-",
                         d->forward_found ? d->forward_found : "+z",
                         d->probe_samples ? d->probe_samples : PP_PROBE_DEFAULT_SAMPLES);
        if (n < 0 || (size_t)n >= sizeof meta) n = (int)strlen(meta);
        /* each blend space's axis inputs (pp_input.h): what the runtime feeds its axes */
        for (uint32_t i = 0; i < d->blend_space_count && res == PP_OK; ++i) {
            const pp_manifest_blend_space *ms = &d->blend_spaces[i];
            uint8_t inputs[PP_INPUT_MAX_AXES] = {0};
            space_inputs(ms, inputs);
            size_t k = pp_input_meta_line(i, inputs, ms->dim, meta + n, sizeof meta - (size_t)n);
            if (!k) res = pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "META: too many blend spaces for the text");
            n += (int)k;
        }
        /* the joint roles, decided here once: from the names, refined by the contact joints */
        uint8_t roles[PP_MAX_JOINTS];
        if (res == PP_OK && sk->joint_count <= PP_MAX_JOINTS) {
            pp_roles_guess(sk, roles);
            pp_roles_refine_feet(sk, d->feet, d->foot_count < PP_MAX_FEET ? d->foot_count : PP_MAX_FEET, roles);
            size_t k = pp_roles_meta_line(roles, sk->joint_count, meta + n, sizeof meta - (size_t)n);
            if (!k) res = pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "META: no room for the joint roles");
            n += (int)k;
        }
        if (res == PP_OK) res = pp_pack_writer_add_section(w, PP_SECTION_META, meta, (size_t)n, 0, diag);
    }
    if (res == PP_OK) res = pp_pack_writer_finish(w, &r->pack_bytes, &r->pack_size, diag);
    r->timings.pack = t_pack + (pp_bake_now() - t0);
    r->timings.total = pp_bake_now() - t_start;
    if (res != PP_OK) pp_bake_result_free(r);
    return res;
}

/* ---- from a manifest ----------------------------------------------------------- */

/* Builds "<manifest>:<l>:<c>: error: <what>: <inner message>" for a failure after loading. */
static pp_result report_at(const pp_manifest *m, pp_manifest_pos pos, pp_result code, pp_diag *diag,
                           const char *what, const char *inner) {
    char body[700];
    snprintf(body, sizeof body, "%.150s: %.500s", what, inner);
    return pp_manifest_error(m, pos, diag, code, body);
}

void pp_bake_name_list(const char *const *names, uint32_t count, char *out, size_t size) {
    if (size == 0) return;
    out[0] = '\0';
    if (count == 0) {
        snprintf(out, size, "(none)");
        return;
    }
    size_t used = 0;
    for (uint32_t i = 0; i < count; ++i) {
        char item[300];
        if (names[i] && names[i][0]) snprintf(item, sizeof item, "%s%s", i ? ", " : "", names[i]);
        else snprintf(item, sizeof item, "%s#%u (unnamed)", i ? ", " : "", i);
        char tail[80], later[80];
        int tl = snprintf(tail, sizeof tail, "%sand %u more; see --inspect", i ? " " : "", count - i);
        int ll = snprintf(later, sizeof later, " and %u more; see --inspect", count - i - 1);
        size_t il = strlen(item);
        /* this item must fit with room left for the tail that may follow, unless it is the last */
        size_t need = il + (i + 1 < count ? (size_t)ll : 0);
        if (used + need >= size) {
            if (used + (size_t)tl < size) memcpy(out + used, tail, (size_t)tl + 1);
            return;
        }
        memcpy(out + used, item, il + 1);
        used += il;
    }
}

/* The part of a name after its namespace prefix ("mixamorig:LeftFoot", "Armature|Idle",
 * "Rig/Hips", "Character1_LeftFoot" stays whole). */
static const char *name_base(const char *s) {
    const char *b = s;
    for (const char *p = s; *p; ++p)
        if ((*p == ':' || *p == '|' || *p == '/') && p[1]) b = p + 1;
    return b;
}

static size_t edit_ci(const char *a, const char *b) {
    char la[64], lb[64];
    size_t i = 0;
    for (; a[i] && i + 1 < sizeof la; ++i) la[i] = (char)tolower((unsigned char)a[i]);
    la[i] = '\0';
    for (i = 0; b[i] && i + 1 < sizeof lb; ++i) lb[i] = (char)tolower((unsigned char)b[i]);
    lb[i] = '\0';
    return pp_manifest_edit_distance(la, lb); /* names past 63 characters compare by their start */
}

const char *pp_bake_closest_name(const char *word, const char *const *names, uint32_t count) {
    if (!word || !word[0]) return NULL;
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    const char *wb = name_base(word);
    for (uint32_t i = 0; i < count; ++i) {
        const char *n = names[i];
        if (!n || !n[0]) continue; /* never suggest an unnamed thing */
        const char *nb = name_base(n);
        size_t d = edit_ci(word, n);
        size_t d2 = edit_ci(word, nb), d3 = edit_ci(wb, nb);
        if (d2 < d) d = d2;
        if (d3 < d) d = d3;
        if (d < best_d) {
            best_d = d;
            best = n;
        }
    }
    size_t limit = strlen(wb) / 3 + 1;
    if (limit < 2) limit = 2;
    return best_d <= limit ? best : NULL;
}

/* Room for a name list at the end of a diagnostic whose text before the list is head:
 * what pp_diag's message keeps after "manifest:line:col: error: " (so the list, not the
 * message, is what ends with "and N more"). */
static size_t list_room(const pp_manifest *m, const char *head, size_t cap) {
    size_t used = strlen(m->path) + 32 + strlen(head);
    size_t room = sizeof(((pp_diag *)0)->message) > used ? sizeof(((pp_diag *)0)->message) - used : 1;
    return room < cap ? room : cap;
}

pp_result pp_bake_resolve_joint(const pp_manifest *m, const pp_skeleton *sk, const char *name,
                                pp_manifest_pos pos, const char *what, int32_t *out, pp_diag *diag) {
    if (!name) return PP_OK;
    int32_t j = pp_skeleton_find_joint(sk, name);
    if (j < 0) {
        char list[400], head[400], body[800], hint[200] = "";
        const char *sug = pp_bake_closest_name(name, sk->joint_names, sk->joint_count);
        if (sug) snprintf(hint, sizeof hint, " did you mean '%.150s'?", sug);
        snprintf(head, sizeof head, "%.20s joint '%.100s' not found in the character;%s joints are ", what, name, hint);
        pp_bake_name_list(sk->joint_names, sk->joint_count, list, list_room(m, head, sizeof list));
        snprintf(body, sizeof body, "%s%s", head, list);
        return pp_manifest_error(m, pos, diag, PP_ERR_NOT_FOUND, body);
    }
    *out = j;
    return PP_OK;
}

/* ---- mesh selection (meshes: include / exclude) ------------------------------------ */

static bool mesh_listed(const pp_manifest_meshes *o, const char *name) {
    for (uint32_t i = 0; i < o->name_count; ++i)
        if (name && strcmp(o->names[i], name) == 0) return true;
    return false;
}

/* Whether the manifest keeps this mesh in the pack. */
static bool mesh_selected(const pp_manifest_meshes *o, const pp_mesh *mesh) {
    if (o->select == PP_MANIFEST_MESHES_INCLUDE) return mesh_listed(o, mesh->name);
    if (o->select == PP_MANIFEST_MESHES_EXCLUDE) return !mesh_listed(o, mesh->name);
    return true;
}

/* The glTF node that holds the mesh an imported mesh came from (the importer names a mesh
 * after its glTF mesh, "name.k" for primitive k, or its node when unnamed), NULL when
 * unknown. Users see node names in their DCC tool: the error lists them next to the mesh
 * names. */
static const char *node_of_mesh(const pp_gltf *g, const char *mesh_name) {
    if (!g || !mesh_name) return NULL;
    for (uint32_t n = 0; n < g->node_count; ++n) {
        int32_t mi = g->nodes[n].mesh;
        if (mi < 0 || (uint32_t)mi >= g->mesh_count) continue;
        const char *gm = g->meshes[mi].name && g->meshes[mi].name[0] ? g->meshes[mi].name : g->nodes[n].name;
        size_t len = strlen(gm);
        if (strncmp(mesh_name, gm, len) != 0) continue;
        const char *rest = mesh_name + len;
        bool prim = rest[0] == '.' && rest[1] && strspn(rest + 1, "0123456789") == strlen(rest + 1);
        if ((rest[0] == '\0' || (prim && g->meshes[mi].primitive_count > 1)) && g->nodes[n].name[0])
            return strcmp(g->nodes[n].name, mesh_name) == 0 ? NULL : g->nodes[n].name;
    }
    return NULL;
}

/* "a (node A), b, c" of the imported mesh names, cut between names ("and N more; see
 * --inspect"). */
static void mesh_list(const pp_imported *imp, const pp_gltf *g, char *out, size_t size) {
    out[0] = '\0';
    size_t used = 0;
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        const char *nm = imp->meshes[i].name ? imp->meshes[i].name : "?";
        const char *node = node_of_mesh(g, nm);
        char item[300];
        if (node) snprintf(item, sizeof item, "%.140s (node %.140s)", nm, node);
        else snprintf(item, sizeof item, "%.140s", nm);
        size_t need = strlen(item) + (i ? 2 : 0);
        if (used + need + 40 >= size) {
            snprintf(out + used, size - used, "%sand %u more; see --inspect", i ? ", " : "", imp->mesh_count - i);
            return;
        }
        used += (size_t)snprintf(out + used, size - used, "%s%s", i ? ", " : "", item);
    }
    if (imp->mesh_count == 0) snprintf(out, size, "(none)");
}

/* Checks every name of meshes.include / exclude against the imported meshes, then moves the
 * kept meshes to the front (stable; the imported object still owns and frees all of them)
 * and the textures they use to the front of imp->textures (indices remapped), so that
 * pp_bake_desc_from_manifest passes the bake only what was selected. */
static pp_result select_meshes(const pp_manifest *m, pp_imported *imp, pp_diag *diag) {
    const pp_manifest_meshes *o = &m->meshes;
    if (!o->enabled || o->select == PP_MANIFEST_MESHES_ALL) return PP_OK;
    for (uint32_t k = 0; k < o->name_count; ++k) {
        bool found = false;
        for (uint32_t i = 0; i < imp->mesh_count && !found; ++i)
            found = imp->meshes[i].name && strcmp(imp->meshes[i].name, o->names[k]) == 0;
        if (found) continue;
        /* the file again, for node names (error path only) */
        pp_gltf *g = NULL;
        const char *src = m->character_source;
        size_t sl = strlen(src);
        if ((sl > 4 && strcmp(src + sl - 4, ".glb") == 0) || (sl > 5 && strcmp(src + sl - 5, ".gltf") == 0)) {
            pp_gltf_load_desc gd;
            memset(&gd, 0, sizeof gd);
            gd.skip_images = 1;
            pp_diag gdiag = {0};
            if (pp_gltf_load(src, &gd, &g, &gdiag) != PP_OK) g = NULL;
        }
        /* did you mean: the closest mesh name, or the mesh of a node of that name (or close) */
        const char *best = NULL, *best_node = NULL;
        size_t best_d = (size_t)-1;
        for (uint32_t i = 0; i < imp->mesh_count; ++i) {
            if (!imp->meshes[i].name) continue;
            const char *node = node_of_mesh(g, imp->meshes[i].name);
            size_t dist = pp_manifest_edit_distance(o->names[k], imp->meshes[i].name);
            size_t nd = node ? pp_manifest_edit_distance(o->names[k], node) : (size_t)-1;
            if (dist < best_d) {
                best_d = dist;
                best = imp->meshes[i].name;
                best_node = NULL;
            }
            if (nd < best_d) {
                best_d = nd;
                best = imp->meshes[i].name;
                best_node = node;
            }
        }
        char list[440], hint[300] = "", body[1200];
        mesh_list(imp, g, list, sizeof list);
        if (best && best_node && best_d == 0)
            snprintf(hint, sizeof hint, " '%.100s' is a node; its mesh is '%.120s'.", best_node, best);
        else if (best && best_d <= strlen(o->names[k]) / 3 + 1)
            snprintf(hint, sizeof hint, " did you mean '%.120s'%s%.100s%s?", best, best_node ? " (node " : "",
                     best_node ? best_node : "", best_node ? ")" : "");
        pp_gltf_free(g);
        snprintf(body, sizeof body, "meshes.%s: mesh '%.120s' not found in '%.200s';%s meshes are %s",
                 o->select == PP_MANIFEST_MESHES_INCLUDE ? "include" : "exclude", o->names[k], m->character_source, hint,
                 list);
        return pp_manifest_error(m, o->name_pos[k], diag, PP_ERR_NOT_FOUND, body);
    }
    /* stable partition of the meshes: kept first */
    uint32_t kept = 0;
    for (uint32_t i = 0; i < imp->mesh_count; ++i) {
        if (!mesh_selected(o, &imp->meshes[i])) continue;
        if (i != kept) {
            pp_mesh t = imp->meshes[i];
            memmove(&imp->meshes[kept + 1], &imp->meshes[kept], (size_t)(i - kept) * sizeof t);
            imp->meshes[kept] = t;
        }
        ++kept;
    }
    if (kept == 0)
        return pp_manifest_error(m, o->name_pos[0], diag, PP_ERR_SCHEMA,
                                 "meshes.exclude drops every mesh of the character: use 'enabled: false' for a pack "
                                 "without meshes");
    /* textures used by the kept meshes first, in order of first use; the rest after */
    if (imp->texture_count) {
        int32_t *map = (int32_t *)malloc(imp->texture_count * sizeof *map);
        pp_image *moved = (pp_image *)malloc(imp->texture_count * sizeof *moved);
        if (!map || !moved) {
            free(map);
            free(moved);
            return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
        }
        for (uint32_t t = 0; t < imp->texture_count; ++t) map[t] = -1;
        int32_t next = 0;
        for (int pass = 0; pass < 2; ++pass)
            for (uint32_t i = 0; i < imp->mesh_count; ++i) {
                int32_t t = imp->meshes[i].texture;
                if ((pass == 0) != (i < kept)) continue;
                if (t >= 0 && (uint32_t)t < imp->texture_count && map[t] < 0) map[t] = next++;
            }
        for (uint32_t t = 0; t < imp->texture_count; ++t)
            if (map[t] < 0) map[t] = next++;
        for (uint32_t t = 0; t < imp->texture_count; ++t) moved[map[t]] = imp->textures[t];
        memcpy(imp->textures, moved, imp->texture_count * sizeof *moved);
        for (uint32_t i = 0; i < imp->mesh_count; ++i) {
            int32_t t = imp->meshes[i].texture;
            if (t >= 0 && (uint32_t)t < imp->texture_count) imp->meshes[i].texture = map[t];
        }
        free(map);
        free(moved);
    }
    return PP_OK;
}

pp_result pp_bake_import_manifest(const pp_manifest *m, pp_imported **out_imp, pp_diag *diag) {
    return pp_bake_import_manifest_cancel(m, NULL, out_imp, diag);
}

pp_result pp_bake_import_manifest_cancel(const pp_manifest *m, const volatile sig_atomic_t *cancel_or_null,
                                         pp_imported **out_imp, pp_diag *diag) {
    *out_imp = NULL;
    pp_imported *imp = NULL;
    pp_import_desc idesc;
    memset(&idesc, 0, sizeof idesc);
    idesc.frame_rate = m->frame_rate_given ? m->frame_rate : 0.0f;
    idesc.clip_tolerance = m->clip_tolerance;
    idesc.unit_scale = m->unit_scale;
    idesc.root_joint = m->root_joint;
    idesc.skip_meshes = !m->meshes.enabled;
    pp_diag id = {0};
    pp_result r = pp_import_character(m->character_source, &idesc, &imp, &id);
    if (r != PP_OK) return report_at(m, m->character_pos, r, diag, "character source", id.message);
    for (uint32_t i = 0; r == PP_OK && i < m->clip_count; ++i) {
        const pp_manifest_clip *mc = &m->clips[i];
        if (cancel_or_null && *cancel_or_null) {
            r = pp_diag_set(diag, PP_ERR_IO, NULL, 0, 0, "interrupted");
            break;
        }
        pp_import_clip_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.source_path = mc->source ? mc->source : m->character_source;
        cd.animation = mc->animation;
        cd.name = mc->name;
        cd.loop = mc->loop;
        cd.extract_root_motion = mc->root_motion;
        cd.unit_scale = mc->unit_scale;
        cd.joint_map = mc->joint_map;
        cd.animation_indices = mc->animation_indices;
        cd.animation_index_count = mc->animation_index_count;
        cd.all_animations = mc->all_animations;
        if (mc->has_range) {
            cd.start_time = mc->range[0];
            cd.end_time = mc->range[1];
        }
        if (mc->has_frames) {
            cd.use_frames = 1;
            cd.first_frame = mc->frames[0];
            cd.last_frame = mc->frames[1];
        }
        memset(&id, 0, sizeof id);
        r = pp_import_clip(imp, &cd, &id);
        if (r == PP_ERR_NOT_FOUND && mc->animation && imp->error_part == PP_IMPORT_PART_ANIMATION) {
            char list[400] = "", head[700], body[1100], hint[200] = "";
            pp_diag ld = {0};
            pp_import_animation_info *info = NULL;
            uint32_t count = 0;
            if (pp_import_animations(cd.source_path, &info, &count, &ld) == PP_OK) {
                const char **names = (const char **)malloc(((size_t)count + 1) * sizeof(char *));
                if (names) {
                    for (uint32_t k = 0; k < count; ++k) names[k] = info[k].name;
                    const char *best = pp_bake_closest_name(mc->animation, names, count);
                    if (best) snprintf(hint, sizeof hint, " did you mean '%.150s'?", best);
                    snprintf(head, sizeof head, "clip '%.100s': animation '%.100s' not found in '%.200s';%s animations are ",
                             mc->name, mc->animation, cd.source_path, hint);
                    pp_bake_name_list(names, count, list, list_room(m, head, sizeof list));
                    free(names);
                }
            }
            free(info);
            if (!list[0]) /* the file could not be listed */
                snprintf(head, sizeof head, "clip '%.100s': animation '%.100s' not found in '%.200s';%s animations are ",
                         mc->name, mc->animation, cd.source_path, hint);
            snprintf(body, sizeof body, "%s%s", head, list[0] ? list : "(none)");
            pp_manifest_error(m, mc->animation_pos, diag, r, body);
        } else if (r != PP_OK) {
            char what[300];
            snprintf(what, sizeof what, "clip '%s'", mc->name);
            pp_manifest_pos pos = mc->source ? mc->source_pos : mc->pos;
            if (imp->error_part == PP_IMPORT_PART_ANIMATION && mc->animation_pos.line) pos = mc->animation_pos;
            if (imp->error_part == PP_IMPORT_PART_RANGE)
                pos = mc->has_frames ? mc->frames_pos : mc->has_range ? mc->range_pos : pos;
            report_at(m, pos, r, diag, what, id.message);
        }
    }
    if (r == PP_OK) r = select_meshes(m, imp, diag);
    if (r != PP_OK) {
        pp_import_destroy(imp);
        return r;
    }
    *out_imp = imp;
    return PP_OK;
}

void pp_bake_desc_from_manifest(const pp_manifest *m, const pp_imported *imp, const pp_rig_info *rig,
                                pp_bake_desc *bd) {
    memset(bd, 0, sizeof *bd);
    bd->skeleton = &imp->skeleton;
    bd->clips = imp->clips;
    bd->clip_count = imp->clip_count;
    bd->root_joint = imp->root_joint;
    bd->foot_count = rig->foot_count;
    memcpy(bd->feet, rig->feet, sizeof bd->feet);
    bd->forward_found = pp_facing_name(rig->forward_found);
    bd->analysis = m->analysis;
    bd->clip_compact_tolerance = m->clip_compact_tolerance;
    bd->blend_spaces = m->blend_spaces;
    bd->blend_space_count = m->blend_space_count;
    bd->meshes = imp->meshes;
    bd->mesh_count = imp->mesh_count;
    bd->mesh_options = m->meshes;
    bd->snowball = m->snowball;
    bd->textures = imp->textures;
    bd->texture_count = imp->texture_count;
    if (m->meshes.enabled && m->meshes.select != PP_MANIFEST_MESHES_ALL) {
        /* pp_bake_import_manifest moved the selected meshes, and the textures they use, to
         * the front */
        uint32_t kept = 0;
        int32_t max_tex = -1;
        while (kept < imp->mesh_count && mesh_selected(&m->meshes, &imp->meshes[kept])) {
            if (imp->meshes[kept].texture > max_tex) max_tex = imp->meshes[kept].texture;
            ++kept;
        }
        bd->mesh_count = kept;
        bd->texture_count = (uint32_t)(max_tex + 1);
    }
    bd->manifest_path = m->path;
    bd->threads = 1;
}

/* ---- validating a baked pack ------------------------------------------------------ */

/* Value of "key: value" in META text (copied into out), 0 when absent. */
pp_result pp_bake_check_pack(const pp_pack *pack, uint32_t max_probes, float tolerance,
                             pp_bake_check_result *out, pp_diag *diag) {
    pp_bake_check_result res;
    memset(&res, 0, sizeof res);
    if (out) *out = res;
    if (!pack) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "check: NULL pack");
    if (!(tolerance > 0.0f)) tolerance = 1e-4f;
    if (max_probes == 0) max_probes = 32;
    const pp_skeleton *sk = pp_pack_skeleton(pack);
    uint64_t msize = 0, lsize = 0;
    const char *meta = (const char *)pp_pack_section(pack, PP_SECTION_META, &msize);
    const void *look = pp_pack_section(pack, PP_SECTION_LOOKUP, &lsize);
    if (!look) return PP_OK; /* nothing measured, nothing to check */
    char lname[256] = "", rname[256] = "", samples_s[32] = "", feet_s[1100] = "";
    int32_t feet[PP_MAX_FEET];
    uint32_t foot_count = 0;
    uint32_t samples = 0;
    if (meta) {
        if (pp_meta_value(meta, (size_t)msize, "feet", feet_s, sizeof feet_s)) {
            /* "a, b, c": joint names (a name holds no ", ") */
            for (char *p = feet_s; *p && foot_count < PP_MAX_FEET;) {
                char *e = strstr(p, ", ");
                if (e) *e = '\0';
                int32_t j = pp_skeleton_find_joint(sk, p);
                if (j >= 0) feet[foot_count++] = j;
                if (!e) break;
                p = e + 2;
            }
        } else { /* packs before "feet:" */
            int32_t j;
            if (pp_meta_value(meta, (size_t)msize, "left_foot", lname, sizeof lname) &&
                (j = pp_skeleton_find_joint(sk, lname)) >= 0)
                feet[foot_count++] = j;
            if (pp_meta_value(meta, (size_t)msize, "right_foot", rname, sizeof rname) &&
                (j = pp_skeleton_find_joint(sk, rname)) >= 0)
                feet[foot_count++] = j;
            if (foot_count < 2) foot_count = 0; /* the old bake measured feet only as a pair */
        }
        if (pp_meta_value(meta, (size_t)msize, "probe_samples", samples_s, sizeof samples_s))
            samples = (uint32_t)strtoul(samples_s, NULL, 10);
    }
    pp_lookup_table tables[PP_LOOKUP_MAX_TABLES];
    uint32_t count = 0;
    pp_result r = pp_lookup_parse(look, (size_t)lsize, tables, PP_LOOKUP_MAX_TABLES, &count, diag);
    if (r != PP_OK) return r;
    uint32_t clip_count = pp_pack_clip_count(pack);
    for (uint32_t t = 0; t < count; ++t) {
        const pp_lookup_table *tb = &tables[t];
        const pp_blendspace *bs = pp_pack_blendspace(pack, tb->blendspace);
        if (!bs || bs->dim != tb->dim)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "lookup table %u: blend space %u missing or of "
                               "another dimension", t, tb->blendspace);
        uint32_t step = tb->probe_count > max_probes ? (tb->probe_count + max_probes - 1) / max_probes : 1;
        pp_probe_desc pd;
        memset(&pd, 0, sizeof pd);
        pd.skeleton = sk;
        pd.clips = pp_pack_clip(pack, 0);
        pd.clip_count = clip_count;
        pd.blendspace = bs;
        for (uint32_t j = 0; j < tb->dim; ++j) pd.axes[j] = tb->axes[j];
        pd.samples = samples;
        pd.foot_count = foot_count;
        memcpy(pd.feet, feet, sizeof(int32_t) * foot_count);
        pd.sync = tb->sync; /* re-measure the way the table was measured */
        for (uint32_t k = 0; k < tb->probe_count; k += step) {
            float v[PP_LOOKUP_MAX_DIM];
            pp_diag md_diag = {0};
            r = pp_probe_measure_point(&pd, tb->probe_p + (size_t)k * tb->dim, v, NULL, &md_diag);
            if (r != PP_OK)
                return pp_diag_set(diag, r, NULL, 0, 0, "blend space '%s' probe %u: %s", bs->name, k, md_diag.message);
            for (uint32_t j = 0; j < tb->dim; ++j) {
                float e = fabsf(v[j] - tb->probe_u[(size_t)k * tb->dim + j]);
                if (!(e <= res.max_error)) {
                    res.max_error = e;
                    res.worst_table = t;
                    res.worst_probe = k;
                }
                if (!(e <= tolerance)) {
                    if (out) *out = res;
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "blend space '%s' probe %u (p = %.3f%s): re-measured u[%u] = %.6g, the pack "
                                       "stores %.6g: the table does not match the clips; re-bake",
                                       bs->name, k, (double)tb->probe_p[(size_t)k * tb->dim], tb->dim > 1 ? ", ..." : "",
                                       j, (double)v[j], (double)tb->probe_u[(size_t)k * tb->dim + j]);
                }
            }
            ++res.probes_checked;
        }
        ++res.tables;
    }
    if (out) *out = res;
    return PP_OK;
}

pp_result pp_bake_check_hook(const pp_pack *pack, const char *path, pp_diag *diag) {
    pp_diag d = {0};
    pp_result r = pp_bake_check_pack(pack, 32, 1e-4f, NULL, &d);
    if (r != PP_OK) return pp_diag_set(diag, r, path, 0, 0, "%s", d.message);
    return PP_OK;
}
