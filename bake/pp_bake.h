/* pp_bake.h: the bake pipeline without the manifest or the files: in-memory skeleton,
 * clips, meshes and textures in, a finished pack (bytes) and everything the report and
 * the plot need out. puppet-bake (bake/puppet_bake.c) is manifest + import + this +
 * atomic writes; tests call it directly on fixtures.
 *
 * Stages (timed, see pp_bake_timings):
 *   analysis   per clip: contacts, sync marker, measured speed (pp_analysis.h)
 *   delaunay   per blend space: CGAL Delaunay of the clip points (pp_cgal.h)
 *   probes     per blend space: the probe grid measured with the runtime's own blending,
 *              IDW table, dense grid, border, statistics (pp_probe.h), over desc->threads
 *   meshes     Draco compression of the skinned meshes and the snowball LODs (OpenSubdiv)
 *   textures   PNG encoding (pp_image.h)
 *   pack       pack writer: SKEL, CLIP (with contacts, sync_phase, speed), BSPC, LOOK,
 *              BORD, MESH, TEXR, META; validated by the real loader at finish
 *
 * Determinism. The pack bytes depend only on the inputs (no timestamps, no pointers,
 * no thread count): byte-identical for any desc->threads.
 *
 * Ownership. The desc's arrays are borrowed during pp_bake_run only. The result owns
 * its copies (analysed clips, blend spaces, probe tables, the pack bytes) until
 * pp_bake_result_free.
 *
 * Threading. pp_bake_run spawns desc->threads worker threads for the probes and joins them
 * before returning; otherwise single-threaded. No global state.
 *
 * TEXR section layout (little-endian): u32 version (1), u32 count, then per texture
 * u32 width, u32 height, u32 channels, u32 png_size, png bytes, zero padding to 4.
 * META section: UTF-8 text lines "key: value" (tool, version, manifest, feet (comma list of
 * joint names), forward (the facing found in the source, e.g. -z), probe_samples); packs
 * before feet: carried left_foot and right_foot, still read. No timestamps. The feet and sample count are what pp_bake_check_pack needs
 * to re-measure probes from the pack alone.
 *
 * Usage
 *   pp_bake_desc d = {.skeleton = sk, .clips = clips, .clip_count = n, .foot_count = 2,
 *                     .feet = {lf, rf}, .blend_spaces = spaces, .blend_space_count = 1,
 *                     .threads = 2};
 *   pp_bake_result r;
 *   if (pp_bake_run(&d, &r, &diag) == PP_OK) { ... r.pack_bytes, r.pack_size ...; }
 *   pp_bake_result_free(&r);
 */
#ifndef PP_BAKE_H
#define PP_BAKE_H

#include "pp_base.h"
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_mesh.h"
#include "pp_blendspace.h"
#include "pp_image.h"
#include "pp_manifest.h"
#include "pp_analysis.h"
#include "pp_clip_compress.h"
#include "pp_probe.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_BAKE_TEXTURE_VERSION 1u

typedef struct pp_bake_desc {
    const pp_skeleton *skeleton;
    const pp_clip *clips;                       /* [clip_count]; contacts/speed are recomputed */
    uint32_t clip_count;
    int32_t root_joint;                         /* -1 = unknown */
    uint32_t foot_count;                        /* <= PP_MAX_FEET */
    int32_t feet[PP_MAX_FEET];                  /* contact joints; -1 = unknown */
    const char *forward_found;                  /* META provenance: "+z", "-z", ...; NULL = "+z" */
    pp_manifest_analysis analysis;              /* zero = defaults */
    const pp_manifest_blend_space *blend_spaces;/* point clip indices index clips[] */
    uint32_t blend_space_count;
    const pp_mesh *meshes;
    uint32_t mesh_count;
    pp_manifest_meshes mesh_options;            /* .enabled = 0: no character meshes/textures */
    pp_manifest_snowball snowball;              /* .enabled: add snowball LODs to MESH */
    const pp_image *textures;
    uint32_t texture_count;
    const char *manifest_path;                  /* META provenance; NULL = "(none)" */
    uint32_t threads;                           /* 0 = 1 */
    uint32_t probe_samples;                     /* per cycle; 0 = pp_probe default */
    float clip_compact_tolerance;               /* m; > 0: clips stored compact (CLPQ) within it */
    void (*progress)(void *user, const char *stage, uint32_t done, uint32_t total);
    void *progress_user;
    const volatile sig_atomic_t *cancel_or_null;/* stop flag read in the long loops (probes,
                                                 * clips): nonzero = fail "interrupted" */
} pp_bake_desc;

typedef struct pp_bake_space {
    const char *name;                           /* borrowed from the desc */
    pp_blendspace view;                         /* points / clips / simplices owned below */
    float *points;
    uint32_t *clips;
    uint32_t *simplices;
    pp_probe_result probe;                      /* table + border + stats (owned) */
    int has_probe;                              /* 0 when no measured axis (pure linear) */
    double delaunay_seconds;
} pp_bake_space;

typedef struct pp_bake_mesh_info {
    uint32_t source_vertices, source_indices;
    uint32_t vertices, indices;                 /* after Draco */
    uint64_t bytes;
} pp_bake_mesh_info;

typedef struct pp_bake_timings {
    double analysis, delaunay, probes, meshes, textures, pack, total;
} pp_bake_timings;

typedef struct pp_bake_result {
    pp_clip *clips;                             /* [clip_count] analysed copies */
    pp_clip_analysis *analyses;                 /* [clip_count] (contacts point here) */
    pp_clip_compress_stats *compact;            /* [clip_count] when compact (bytes 0: kept as floats);
                                                 * clips[] then hold the decoded frames, which the
                                                 * analysis and the probes measured */
    uint8_t **compact_blobs_;                   /* [clip_count] private */
    size_t *compact_sizes_;
    pp_transform **compact_frames_;
    uint32_t clip_count;
    pp_bake_space *spaces;                      /* [space_count] */
    uint32_t space_count;
    pp_bake_mesh_info *mesh_info;               /* [mesh_count] */
    uint32_t mesh_count;                        /* character meshes stored (0 without the encoder) */
    uint32_t snowball_lods;                     /* snowball LOD records in MESH ("snowball") */
    uint64_t mesh_bytes, texture_bytes;
    const void *pack_bytes;                     /* owned by writer_ */
    size_t pack_size;
    pp_bake_timings timings;
    void *writer_;
} pp_bake_result;

pp_result pp_bake_run(const pp_bake_desc *desc, pp_bake_result *out, pp_diag *diag);
void pp_bake_result_free(pp_bake_result *result);

/* ---- from a manifest (what puppet-bake does before pp_bake_run) ------------------- */
typedef struct pp_imported pp_imported;
typedef struct pp_rig_info pp_rig_info;
/* Imports the manifest's character and clips (pp_import.h). Errors are positioned in the
 * manifest ("m.yaml:4:11: error: character source: <importer message>"; "clip 'walk':
 * animation 'Wlak' not found in 'x.glb'; animations are ..."). On failure *out_imp is
 * NULL. meshes.include / exclude: every name must match an imported mesh ("meshes.include:
 * mesh 'Sheild' not found in 'x.glb'; did you mean 'Shield'? meshes are ..."); the kept
 * meshes, and the textures they use, are moved to the front of imp->meshes / imp->textures
 * (the import still owns them all). The feet and the facing are decided next, by
 * pp_rig_prepare (pp_rig.h). */
pp_result pp_bake_import_manifest(const pp_manifest *manifest, pp_imported **out_imp, pp_diag *diag);
/* The same with a stop flag read between clips (nonzero: PP_ERR_IO "interrupted"). */
pp_result pp_bake_import_manifest_cancel(const pp_manifest *manifest, const volatile sig_atomic_t *cancel_or_null,
                                         pp_imported **out_imp, pp_diag *diag);
/* The joint called name (what: "foot", "root"...), or a manifest error at pos that lists
 * the joints. name NULL: nothing to do (PP_OK, *out unchanged). */
pp_result pp_bake_resolve_joint(const pp_manifest *manifest, const pp_skeleton *skeleton, const char *name,
                                pp_manifest_pos pos, const char *what, int32_t *out, pp_diag *diag);
/* Fills desc from the manifest, the import and the rig decisions (threads 1, no progress,
 * manifest->path): with meshes.include / exclude, only the selected meshes and their
 * textures (imp as pp_bake_import_manifest left it). */
void pp_bake_desc_from_manifest(const pp_manifest *manifest, const pp_imported *imp, const pp_rig_info *rig,
                                pp_bake_desc *out_desc);
/* Names in messages. pp_bake_name_list writes "a, b, c" into out and never cuts a name:
 * when the rest does not fit, the list ends with "and N more; see --inspect"; empty names
 * read "#i (unnamed)". pp_bake_closest_name is the "did you mean" candidate: whole names
 * and the parts after a namespace prefix (':', '|', '/') compared case-insensitively, so
 * "LeftFoot" finds "mixamorig:LeftFoot" and "Idle" finds "Armature|Idle"; NULL when nothing
 * is close (edit distance above a third of the word + 1); never an empty name. */
void pp_bake_name_list(const char *const *names, uint32_t count, char *out, size_t size);
const char *pp_bake_closest_name(const char *word, const char *const *names, uint32_t count);


/* ---- validating a baked pack (puppet-info --check) ----------------------------------
 * Re-measures a deterministic sample of probes of every lookup table in a loaded pack from
 * the pack's own skeleton, clips and blend spaces (the same pp_probe_measure the bake used,
 * with the feet and sample count from META) and compares with the stored u*. Fails with
 * PP_ERR_CORRUPT naming the first blend space / probe whose re-measured value differs by
 * more than tolerance (m/s; <= 0: 1e-4) and fills out_or_null either way.
 * Hook: bake/bake.cmake links puppet-info with pp_bake and defines PP_HAVE_BAKE_CHECK;
 * tools/info/puppet_info.c registers pp_bake_check_hook in its check_hooks[]. */
typedef struct pp_bake_check_result {
    uint32_t tables, probes_checked;
    float max_error;               /* largest |u_remeasured - u_stored| over checked probes */
    uint32_t worst_table, worst_probe;
} pp_bake_check_result;
struct pp_pack;
pp_result pp_bake_check_pack(const struct pp_pack *pack, uint32_t max_probes_per_table, float tolerance,
                             pp_bake_check_result *out_or_null, pp_diag *diag);

/* puppet-info's check-hook signature: pp_bake_check_pack(pack, 32 probes per table, 1e-4),
 * the message prefixed with path. */
pp_result pp_bake_check_hook(const struct pp_pack *pack, const char *path, pp_diag *diag);

/* Monotonic seconds (for stage timings). */
double pp_bake_now(void);

#ifdef __cplusplus
}
#endif
#endif
