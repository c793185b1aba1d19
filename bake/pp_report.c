/* pp_report.c: the bake report as JSON (see pp_report.h). */
#include "pp_report.h"
#include "pp_input.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pp_pack.h"
#include "pp_check.h"
#include "pp_rig.h"

typedef struct jbuf { char *p; size_t len, cap; int oom; int first[32]; int depth; } jbuf;

static void put(jbuf *b, const char *s, size_t n) {
    if (b->oom) return;
    if (b->cap - b->len < n + 1) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap - b->len < n + 1) cap *= 2;
        char *np = (char *)realloc(b->p, cap);
        if (!np) { b->oom = 1; return; }
        b->p = np;
        b->cap = cap;
    }
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = '\0';
}
static void puts_(jbuf *b, const char *s) { put(b, s, strlen(s)); }

static void indent(jbuf *b) {
    puts_(b, "\n");
    for (int i = 0; i < b->depth; ++i) puts_(b, "  ");
}

static void str(jbuf *b, const char *s) {
    puts_(b, "\"");
    for (const unsigned char *c = (const unsigned char *)(s ? s : ""); *c; ++c) {
        char esc[8];
        if (*c == '"' || *c == '\\') { esc[0] = '\\'; esc[1] = (char)*c; put(b, esc, 2); }
        else if (*c < 0x20) { snprintf(esc, sizeof esc, "\\u%04x", *c); puts_(b, esc); }
        else put(b, (const char *)c, 1);
    }
    puts_(b, "\"");
}

/* separator + key for the next member of the current object (key NULL in arrays) */
static void member(jbuf *b, const char *key) {
    if (!b->first[b->depth]) puts_(b, ",");
    b->first[b->depth] = 0;
    indent(b);
    if (key) {
        str(b, key);
        puts_(b, ": ");
    }
}
static void open_(jbuf *b, const char *key, const char *brace) {
    member(b, key);
    puts_(b, brace);
    if (b->depth < 31) b->depth++;
    b->first[b->depth] = 1;
}
static void close_(jbuf *b, const char *brace) {
    int empty = b->first[b->depth];
    b->depth--;
    if (!empty) indent(b);
    puts_(b, brace);
}
static void num(jbuf *b, const char *key, double v) {
    member(b, key);
    char t[40];
    if (!isfinite(v)) snprintf(t, sizeof t, "null");
    else {
        if (v == 0.0) v = 0.0; /* no "-0" */
        snprintf(t, sizeof t, "%.6g", v);
    }
    puts_(b, t);
}
static void integer(jbuf *b, const char *key, long long v) {
    member(b, key);
    char t[32];
    snprintf(t, sizeof t, "%lld", v);
    puts_(b, t);
}
static void kstr(jbuf *b, const char *key, const char *v) {
    member(b, key);
    if (v) str(b, v);
    else puts_(b, "null");
}
static void boolean(jbuf *b, const char *key, int v) {
    member(b, key);
    puts_(b, v ? "true" : "false");
}
/* a compact inline array of numbers */
static void num_array(jbuf *b, const char *key, const float *v, uint32_t n) {
    member(b, key);
    puts_(b, "[");
    for (uint32_t i = 0; i < n; ++i) {
        char t[40];
        double x = v[i];
        if (x == 0.0) x = 0.0;
        if (!isfinite(x)) snprintf(t, sizeof t, "%snull", i ? ", " : "");
        else snprintf(t, sizeof t, "%s%.6g", i ? ", " : "", x);
        puts_(b, t);
    }
    puts_(b, "]");
}
static void uint_array(jbuf *b, const char *key, const uint32_t *v, uint32_t n) {
    member(b, key);
    puts_(b, "[");
    for (uint32_t i = 0; i < n; ++i) {
        char t[24];
        snprintf(t, sizeof t, "%s%u", i ? ", " : "", v[i]);
        puts_(b, t);
    }
    puts_(b, "]");
}

static const char *joint_name(const pp_skeleton *sk, int64_t j) {
    return j >= 0 && j < (int64_t)sk->joint_count ? sk->joint_names[j] : NULL;
}

float pp_report_pvel1_deviation(const pp_lookup_table *t) {
    if (!t || t->dim != 2 || !t->probe_u) return 0.0f;
    int sa = -1;
    for (int j = 0; j < 2; ++j)
        if (t->axes[j].kind == PP_LOOKUP_AXIS_SPEED && sa < 0) sa = j;
    if (sa < 0) return 0.0f;
    int oa = 1 - sa;
    /* probes with p_vel == 1, ordered along the other axis */
    uint32_t n0 = t->density[0], n1 = t->density[1];
    uint32_t count = sa == 0 ? n1 : n0;
    float un[2], first[2] = {0, 0}, last[2] = {0, 0};
    float range[2];
    for (int j = 0; j < 2; ++j) {
        range[j] = t->u_max[j] - t->u_min[j];
        if (!(range[j] > 0.0f)) range[j] = 1.0f;
    }
    (void)oa;
    float dev = 0.0f;
    for (int pass = 0; pass < 2; ++pass)
        for (uint32_t i = 0; i < count; ++i) {
            uint32_t k = sa == 0 ? i * n0 + (n0 - 1) : (n1 - 1) * n0 + i;
            for (int j = 0; j < 2; ++j) un[j] = (t->probe_u[k * 2 + j] - t->u_min[j]) / range[j];
            if (pass == 0) {
                if (i == 0) memcpy(first, un, sizeof un);
                if (i == count - 1) memcpy(last, un, sizeof un);
                continue;
            }
            float dx = last[0] - first[0], dy = last[1] - first[1];
            float len = sqrtf(dx * dx + dy * dy);
            float d = len > 0.0f ? fabsf((un[0] - first[0]) * dy - (un[1] - first[1]) * dx) / len
                                 : sqrtf((un[0] - first[0]) * (un[0] - first[0]) +
                                         (un[1] - first[1]) * (un[1] - first[1]));
            if (d > dev) dev = d;
        }
    return dev;
}

static const char *method_name(uint32_t m) {
    return m == 1 ? "root_motion" : m == 2 ? "stance_foot" : "none";
}

pp_result pp_report_json(const pp_bake_result *r, const pp_report_info *info, char **out_json,
                         size_t *out_size, pp_diag *diag) {
    if (!r || !info || !info->desc || !out_json)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "report: NULL argument");
    const pp_bake_desc *d = info->desc;
    const pp_skeleton *sk = d->skeleton;
    jbuf b;
    memset(&b, 0, sizeof b);
    b.first[0] = 1;
    puts_(&b, "{");
    b.depth = 1;
    b.first[1] = 1;
    kstr(&b, "tool", "puppet-bake");
    kstr(&b, "version", PP_VERSION_STRING);
    kstr(&b, "manifest", info->manifest_path ? info->manifest_path : "(none)");

    open_(&b, "pack", "{");
    integer(&b, "bytes", (long long)r->pack_size);
    pp_pack *pack = NULL;
    pp_diag pd = {0};
    open_(&b, "sections", "{");
    if (r->pack_bytes && pp_pack_load_memory(r->pack_bytes, r->pack_size, NULL, &pack, &pd) == PP_OK) {
        for (uint32_t i = 0; i < pp_pack_section_count(pack); ++i) {
            const pp_pack_section_info *si = pp_pack_section_info_at(pack, i);
            char name[5];
            integer(&b, pp_section_type_name(si->type, name), (long long)si->size);
        }
        pp_pack_destroy(pack);
    }
    close_(&b, "}");
    close_(&b, "}");

    open_(&b, "skeleton", "{");
    integer(&b, "joints", sk->joint_count);
    kstr(&b, "root", joint_name(sk, d->root_joint));
    open_(&b, "feet", "[");
    for (uint32_t k = 0; k < d->foot_count; ++k) {
        member(&b, NULL);
        str(&b, joint_name(sk, d->feet[k]));
    }
    close_(&b, "]");
    if (info->rig) {
        kstr(&b, "feet_source", info->rig->feet_named ? "manifest" : "detected");
        integer(&b, "legs_found", info->rig->detected.legs_found);
        num(&b, "height", info->rig->detected.height);
    }
    close_(&b, "}");

    if (info->rig) {
        const pp_rig_info *rg = info->rig;
        open_(&b, "character", "{");
        kstr(&b, "forward_found", pp_facing_name(rg->forward_found));
        kstr(&b, "forward_source", rg->forward_source ? rg->forward_source : "default");
        num(&b, "turned_degrees", rg->yaw_applied * 57.2957795f);
        kstr(&b, "rest_facing", pp_facing_name(rg->rest_facing));
        open_(&b, "clips", "{");
        for (uint32_t i = 0; i < rg->clip_count && i < r->clip_count; ++i) {
            open_(&b, r->clips[i].name, "{");
            kstr(&b, "walks", pp_facing_name(rg->clips[i].facing));
            num(&b, "travel_speed", rg->clips[i].travel_speed);
            boolean(&b, "locomotion", rg->clips[i].locomotion);
            close_(&b, "}");
        }
        close_(&b, "}");
        close_(&b, "}");
    }
    if (info->checks) {
        open_(&b, "checks", "[");
        for (uint32_t i = 0; i < info->checks->count; ++i) {
            const pp_check_item *it = &info->checks->items[i];
            open_(&b, NULL, "{");
            kstr(&b, "class", it->cls);
            kstr(&b, "severity", it->error ? (it->allowed ? "allowed" : "error") : "warning");
            kstr(&b, "message", it->message);
            close_(&b, "}");
        }
        close_(&b, "]");
    }

    open_(&b, "clips", "{");
    for (uint32_t i = 0; i < r->clip_count; ++i) {
        const pp_clip *c = &r->clips[i];
        const pp_clip_analysis *a = &r->analyses[i];
        open_(&b, c->name, "{");
        integer(&b, "frames", c->frame_count);
        num(&b, "duration", c->duration);
        boolean(&b, "loop", (c->flags & PP_CLIP_LOOP) != 0);
        boolean(&b, "root_motion", (c->flags & PP_CLIP_ROOT_MOTION) != 0);
        num(&b, "measured_speed", a->speed);
        num(&b, "root_speed", a->root_speed);
        num(&b, "foot_speed", a->foot_speed);
        kstr(&b, "method", method_name(a->method));
        num(&b, "sync_phase", a->sync_phase);
        open_(&b, "contacts", "[");
        for (uint32_t k = 0; k < a->contact_count; ++k) {
            const pp_contact *ct = &a->contacts[k];
            member(&b, NULL);
            char t[256];
            const char *foot = ct->joint < sk->joint_count ? sk->joint_names[ct->joint] : "?";
            snprintf(t, sizeof t, "{\"foot\": \"%.200s\", \"start\": %.4f, \"end\": %.4f}", foot,
                     (double)ct->start, (double)ct->end);
            puts_(&b, t);
        }
        close_(&b, "]");
        open_(&b, "feet", "{");
        for (uint32_t side = 0; side < d->foot_count && side < PP_MAX_FEET; ++side) {
            if (d->feet[side] < 0) continue;
            const pp_foot_stats *f = &a->feet[side];
            open_(&b, joint_name(sk, d->feet[side]), "{");
            num(&b, "height_min", f->height_min);
            num(&b, "height_max", f->height_max);
            num(&b, "speed_max", f->speed_max);
            num(&b, "contact_ratio", f->contact_ratio);
            boolean(&b, "planted", f->planted);
            close_(&b, "}");
        }
        close_(&b, "}");
        close_(&b, "}");
    }
    close_(&b, "}");

    open_(&b, "blend_spaces", "{");
    for (uint32_t s = 0; s < r->space_count; ++s) {
        const pp_bake_space *sp = &r->spaces[s];
        const pp_manifest_blend_space *ms = &d->blend_spaces[s];
        open_(&b, sp->name, "{");
        integer(&b, "dim", sp->view.dim);
        open_(&b, "axes", "[");
        for (uint32_t j = 0; j < ms->dim; ++j) {
            open_(&b, NULL, "{");
            kstr(&b, "name", ms->axes[j].name);
            kstr(&b, "kind", ms->axes[j].kind == PP_MANIFEST_AXIS_LINEAR ? "linear" : "measured");
            if (ms->axes[j].kind == PP_MANIFEST_AXIS_LINEAR) num_array(&b, "range", ms->axes[j].range, 2);
            else kstr(&b, "measure", ms->axes[j].measure == PP_MANIFEST_MEASURE_TURN_RATE ? "turn_rate" : "speed");
            kstr(&b, "input", pp_input_name((pp_input)ms->axes[j].input));
            kstr(&b, "input_source", ms->axes[j].input_declared ? "manifest" : "default");
            close_(&b, "}");
        }
        close_(&b, "]");
        open_(&b, "simplices", "[");
        for (uint32_t k = 0; k < sp->view.simplex_count; ++k)
            uint_array(&b, NULL, sp->view.simplices + k * (sp->view.dim + 1), sp->view.dim + 1);
        close_(&b, "]");
        open_(&b, "clips", "{");
        for (uint32_t k = 0; k < sp->view.point_count; ++k) {
            uint32_t ci = sp->view.clips[k];
            open_(&b, r->clips[ci].name, "{");
            num(&b, "measured_speed", r->analyses[ci].speed);
            num_array(&b, "at", sp->view.points + k * sp->view.dim, sp->view.dim);
            close_(&b, "}");
        }
        close_(&b, "}");
        if (sp->has_probe) {
            const pp_probe_stats *st = &sp->probe.stats;
            const pp_lookup_table *t = &sp->probe.table;
            const pp_lookup_border *bd = &sp->probe.border;
            open_(&b, "probes", "{");
            integer(&b, "count", st->probe_count);
            uint_array(&b, "density", t->density, t->dim);
            num(&b, "idw_power", t->power);
            kstr(&b, "idw_nodal", t->nodal == PP_LOOKUP_NODAL_LINEAR ? "linear" : "constant");
            kstr(&b, "sync", t->sync == PP_SYNC_CONTACTS ? "contacts" : "phase");
            num_array(&b, "u_min", t->u_min, t->dim);
            num_array(&b, "u_max", t->u_max, t->dim);
            open_(&b, "measured_by", "{");
            integer(&b, "none", st->method_counts[0]);
            integer(&b, "root_motion", st->method_counts[1]);
            integer(&b, "stance_foot", st->method_counts[2]);
            close_(&b, "}");
            num(&b, "speed_monotone_ratio", st->speed_monotone_ratio);
            num(&b, "pvel1_deviation", pp_report_pvel1_deviation(t));
            close_(&b, "}");
            open_(&b, "grid_vs_exact", "{");
            uint_array(&b, "size", t->grid_size, t->dim);
            num(&b, "max_error", st->grid_max_error);
            num(&b, "mean_error", st->grid_mean_error);
            integer(&b, "samples", st->grid_error_samples);
            close_(&b, "}");
            open_(&b, "border", "{");
            static const char *const kinds[] = {"convex_hull", "alpha_shape", "probe_boundary"};
            kstr(&b, "kind", bd->kind < 3 ? kinds[bd->kind] : "unknown");
            integer(&b, "vertices", bd->vertex_count);
            integer(&b, "triangles", bd->triangle_count);
            if (bd->dim <= 2) {
                open_(&b, "polygon", "[");
                for (uint32_t v = 0; v < bd->vertex_count; ++v)
                    num_array(&b, NULL, bd->vertices + v * bd->dim, bd->dim);
                close_(&b, "]");
            }
            num(&b, "hull_area", st->hull_area);
            num(&b, "region_area", st->region_area);
            num(&b, "excess_area", st->hull_excess_area);
            num(&b, "excess_ratio", st->hull_excess_ratio);
            integer(&b, "probes_outside", st->probes_outside_border);
            close_(&b, "}");
        }
        close_(&b, "}");
    }
    close_(&b, "}");

    open_(&b, "meshes", "{");
    integer(&b, "count", r->mesh_count);
    integer(&b, "snowball_lods", r->snowball_lods);
    integer(&b, "bytes", (long long)r->mesh_bytes);
    open_(&b, "list", "[");
    for (uint32_t i = 0; i < r->mesh_count && r->mesh_info; ++i) {
        member(&b, NULL);
        char t[256];
        snprintf(t, sizeof t,
                 "{\"source_vertices\": %u, \"vertices\": %u, \"indices\": %u, \"bytes\": %llu}",
                 r->mesh_info[i].source_vertices, r->mesh_info[i].vertices, r->mesh_info[i].indices,
                 (unsigned long long)r->mesh_info[i].bytes);
        puts_(&b, t);
    }
    close_(&b, "]");
    close_(&b, "}");
    open_(&b, "textures", "{");
    integer(&b, "count", d->mesh_options.enabled ? d->texture_count : 0);
    integer(&b, "bytes", (long long)r->texture_bytes);
    close_(&b, "}");

    open_(&b, "warnings", "[");
    for (uint32_t i = 0; i < info->warning_count; ++i) {
        member(&b, NULL);
        str(&b, info->warnings[i]);
    }
    close_(&b, "]");

    /* the only non-deterministic key: keep it last and alone */
    open_(&b, "timings", "{");
    integer(&b, "threads", d->threads ? d->threads : 1);
    num(&b, "import", info->import_seconds);
    num(&b, "analysis", r->timings.analysis);
    num(&b, "delaunay", r->timings.delaunay);
    num(&b, "probes", r->timings.probes);
    open_(&b, "probe_stages", "{");
    for (uint32_t s = 0; s < r->space_count; ++s) {
        if (!r->spaces[s].has_probe) continue;
        const pp_probe_stats *st = &r->spaces[s].probe.stats;
        open_(&b, r->spaces[s].name, "{");
        num(&b, "measure", st->measure_seconds);
        num(&b, "grid", st->grid_seconds);
        num(&b, "border", st->border_seconds);
        num(&b, "check", st->check_seconds);
        close_(&b, "}");
    }
    close_(&b, "}");
    num(&b, "meshes", r->timings.meshes);
    num(&b, "textures", r->timings.textures);
    num(&b, "pack", r->timings.pack);
    num(&b, "total", r->timings.total + info->import_seconds);
    close_(&b, "}");
    b.depth = 0;
    puts_(&b, "\n}\n");
    if (b.oom) {
        free(b.p);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory writing the report");
    }
    *out_json = b.p;
    if (out_size) *out_size = b.len;
    return PP_OK;
}
