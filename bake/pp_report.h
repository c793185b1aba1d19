/* pp_report.h: the bake report (JSON) for people and for tests.
 *
 * Layout (keys in this order; numbers with 6 significant digits, non-finite -> null):
 *   tool, version, manifest, pack {bytes, sections}
 *   skeleton {joints, root, feet [names], feet_source, legs_found}
 *   character {forward_found, forward_source, turned_degrees, rest_facing, clips {name: facing}}
 *   checks [{class, severity (error|warning|allowed), message}]
 *   clips.<clip> {frames, duration, loop, root_motion, measured_speed, root_speed,
 *                 foot_speed, method, sync_phase, contacts [{foot, joint, start, end}],
 *                 feet {left|right: {height_min, height_max, speed_max, contact_ratio, planted}}}
 *   blend_spaces.<space> {dim, axes [{name, kind, range}], points [{clip, at}],
 *                 simplices [[i..]], clips.<clip> {measured_speed, at},
 *                 probes {count, density, idw_power, u_min, u_max, measured_by {none,
 *                 root_motion, stance_foot}, speed_monotone_ratio, pvel1_deviation},
 *                 grid_vs_exact {size, max_error, mean_error, samples},
 *                 border {kind, vertices, triangles, polygon, hull_area, region_area,
 *                 excess_area, excess_ratio, probes_outside}}
 *   meshes {count, bytes, list [{vertices, indices, source_vertices, bytes}]}, textures {bytes}
 *   warnings [..]
 *   timings {threads, import, analysis, delaunay, probes, probe_stages.<space> {measure,
 *            grid, border, check}, meshes, textures, pack, total}    (seconds; writing the
 *            outputs happens after the report and is not in it)
 * Everything outside "timings" is deterministic: byte-identical for any -j, so tests can
 * drop that one key and compare.
 *
 * pvel1_deviation (2D, speed axis + one other): the largest distance, in normalised
 * u-space, of the probes at p_vel = 1 from the straight segment between the first and the
 * last of them: 0 for a straight border (paper Fig. 4 shows it is not).
 *
 * Ownership: pp_report_json returns malloc'd text (free with free()).
 */
#ifndef PP_REPORT_H
#define PP_REPORT_H

#include "pp_base.h"
#include "pp_bake.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_report_info {
    const char *manifest_path;          /* NULL = "(none)" */
    const pp_bake_desc *desc;           /* the desc the result was baked from */
    const char *const *warnings;        /* import warnings */
    uint32_t warning_count;
    double import_seconds;
    const struct pp_rig_info *rig;      /* feet and facing decisions; NULL = none */
    const struct pp_check_list *checks; /* findings; NULL = none */
} pp_report_info;

/* The p_vel = 1 deviation (see above) of a 2D table; 0 when not applicable. */
float pp_report_pvel1_deviation(const pp_lookup_table *table);

pp_result pp_report_json(const pp_bake_result *result, const pp_report_info *info, char **out_json,
                         size_t *out_size, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
