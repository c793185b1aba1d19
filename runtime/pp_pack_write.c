/* pp_pack_write.c: the pack writer (format v1, schemas/pack.md) and atomic file writes.
 *
 * The writer keeps copies of everything it is given, lays the pack out in a fixed order
 * at finish and runs the loader over the result, so a pack it returns always loads.
 */
#define _POSIX_C_SOURCE 200809L

#include "pp_pack_write.h"
#include "pp_crc32c.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if !defined(_WIN32)
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#define PP_HAVE_POSIX_FILES 1
#else
#define PP_HAVE_POSIX_FILES 0
#endif

#define HEADER_SIZE 64u
#define ENTRY_SIZE 32u
#define TABLE_HEAD 16u
#define CLIP_ENTRY_SIZE 64u
#define BSPC_ENTRY_SIZE 32u

typedef struct wclip {
    pp_clip meta;             /* pointers below replace the caller's */
    uint32_t name;            /* STRS offset */
    pp_transform *frames;
    pp_root_sample *root;
    pp_contact *contacts;
    uint8_t *compact;         /* CLPQ blob (pp_clip_compact.h) or NULL: frames as floats */
    size_t compact_size;
} wclip;

typedef struct wbs {
    pp_blendspace meta;
    uint32_t name;
    uint32_t *words;          /* points (as float bits), clips, simplices */
    size_t word_count;
} wbs;

typedef struct wsec {
    uint32_t type, flags;
    uint8_t *bytes;
    size_t size;
} wsec;

struct pp_pack_writer {
    pp_allocator al;
    uint8_t *strs;
    size_t strs_size, strs_cap;
    bool has_skeleton;
    uint32_t joint_count;
    uint32_t *joint_names;
    int16_t *parents;
    pp_transform *rest;
    pp_mat4 *inverse_bind;
    wclip *clips;
    uint32_t clip_count, clip_cap;
    wbs *bss;
    uint32_t bs_count, bs_cap;
    wsec *secs;
    uint32_t sec_count, sec_cap;
    uint8_t *out;
    size_t out_size;
};

static void *walloc(pp_pack_writer *w, size_t size) { return w->al.alloc(size ? size : 1, 16, w->al.user); }
static void wfree(pp_pack_writer *w, void *p) {
    if (p) w->al.free(p, w->al.user);
}

static pp_result oom(pp_diag *diag, size_t size) {
    return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "pack writer: out of memory (%zu bytes)", size);
}

/* Copies count*elem bytes (overflow-checked). A NULL source with count 0 gives NULL. */
static pp_result dup_array(pp_pack_writer *w, const void *src, size_t count, size_t elem, void **out,
                           pp_diag *diag) {
    *out = NULL;
    if (count == 0) return PP_OK;
    size_t n;
    if (!pp_size_mul(count, elem, &n))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: array of %zu x %zu bytes overflows", count,
                           elem);
    void *p = walloc(w, n);
    if (!p) return oom(diag, n);
    memcpy(p, src, n);
    *out = p;
    return PP_OK;
}

/* Grows *arr (elements of elem bytes, capacity *cap) to hold at least need. */
static pp_result grow(pp_pack_writer *w, void **arr, uint32_t *cap, size_t elem, uint32_t need, pp_diag *diag) {
    if (need <= *cap) return PP_OK;
    uint32_t nc = *cap ? *cap : 8;
    while (nc < need) nc = nc > UINT32_MAX / 2 ? need : nc * 2;
    size_t bytes = (size_t)nc * elem;
    void *p = walloc(w, bytes);
    if (!p) return oom(diag, bytes);
    if (*arr) {
        memcpy(p, *arr, (size_t)*cap * elem);
        wfree(w, *arr);
    }
    *arr = p;
    *cap = nc;
    return PP_OK;
}

pp_result pp_pack_writer_create(const pp_pack_writer_desc *desc_or_null, pp_pack_writer **out_writer,
                                pp_diag *diag) {
    if (!out_writer) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "out_writer is NULL");
    *out_writer = NULL;
    pp_allocator al = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
    pp_pack_writer *w = (pp_pack_writer *)al.alloc(sizeof *w, 16, al.user);
    if (!w) return oom(diag, sizeof *w);
    memset(w, 0, sizeof *w);
    w->al = al;
    w->strs = (uint8_t *)walloc(w, 256);
    if (!w->strs) {
        al.free(w, al.user);
        return oom(diag, 256);
    }
    w->strs_cap = 256;
    w->strs[0] = 0; /* offset 0 = the empty string */
    w->strs_size = 1;
    *out_writer = w;
    return PP_OK;
}

static void free_skeleton(pp_pack_writer *w) {
    wfree(w, w->joint_names);
    wfree(w, w->parents);
    wfree(w, w->rest);
    wfree(w, w->inverse_bind);
    w->joint_names = NULL;
    w->parents = NULL;
    w->rest = NULL;
    w->inverse_bind = NULL;
    w->has_skeleton = false;
    w->joint_count = 0;
}

void pp_pack_writer_destroy(pp_pack_writer *w) {
    if (!w) return;
    free_skeleton(w);
    for (uint32_t i = 0; i < w->clip_count; ++i) {
        wfree(w, w->clips[i].frames);
        wfree(w, w->clips[i].root);
        wfree(w, w->clips[i].contacts);
        wfree(w, w->clips[i].compact);
    }
    for (uint32_t i = 0; i < w->bs_count; ++i) wfree(w, w->bss[i].words);
    for (uint32_t i = 0; i < w->sec_count; ++i) wfree(w, w->secs[i].bytes);
    wfree(w, w->clips);
    wfree(w, w->bss);
    wfree(w, w->secs);
    wfree(w, w->strs);
    wfree(w, w->out);
    pp_allocator al = w->al;
    al.free(w, al.user);
}

pp_result pp_pack_writer_add_string(pp_pack_writer *w, const char *s, uint32_t *out_offset, pp_diag *diag) {
    if (!w || !s || !out_offset)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL argument to add_string");
    size_t len = strlen(s);
    /* Reuse an equal string: walk the string starts. */
    for (size_t at = 0; at < w->strs_size;) {
        const char *cur = (const char *)w->strs + at;
        size_t cl = strlen(cur);
        if (cl == len && memcmp(cur, s, len) == 0) {
            *out_offset = (uint32_t)at;
            return PP_OK;
        }
        at += cl + 1;
    }
    if (len + 1 > (size_t)UINT32_MAX - w->strs_size)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: string table over 4 GiB");
    size_t need = w->strs_size + len + 1;
    if (need > w->strs_cap) {
        size_t nc = w->strs_cap * 2;
        while (nc < need) nc *= 2;
        uint8_t *p = (uint8_t *)walloc(w, nc);
        if (!p) return oom(diag, nc);
        memcpy(p, w->strs, w->strs_size);
        wfree(w, w->strs);
        w->strs = p;
        w->strs_cap = nc;
    }
    memcpy(w->strs + w->strs_size, s, len + 1);
    *out_offset = (uint32_t)w->strs_size;
    w->strs_size = need;
    return PP_OK;
}

pp_result pp_pack_writer_set_skeleton(pp_pack_writer *w, const pp_skeleton *sk, pp_diag *diag) {
    if (!w || !sk) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL skeleton");
    if (sk->joint_count == 0 || sk->joint_count > PP_MAX_JOINTS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: skeleton has %u joints, allowed 1..%u",
                           sk->joint_count, PP_MAX_JOINTS);
    if (!sk->parents || !sk->rest || !sk->joint_names)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: skeleton needs parents, rest pose and joint names");
    for (uint32_t i = 0; i < sk->joint_count; ++i)
        if (!sk->joint_names[i])
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: joint %u has no name", i);
    free_skeleton(w);
    uint32_t n = sk->joint_count;
    pp_result r = dup_array(w, sk->parents, n, sizeof(int16_t), (void **)&w->parents, diag);
    if (r == PP_OK) r = dup_array(w, sk->rest, n, sizeof(pp_transform), (void **)&w->rest, diag);
    if (r == PP_OK && sk->inverse_bind)
        r = dup_array(w, sk->inverse_bind, n, sizeof(pp_mat4), (void **)&w->inverse_bind, diag);
    if (r == PP_OK) {
        w->joint_names = (uint32_t *)walloc(w, (size_t)n * 4u);
        if (!w->joint_names) r = oom(diag, (size_t)n * 4u);
    }
    for (uint32_t i = 0; r == PP_OK && i < n; ++i) r = pp_pack_writer_add_string(w, sk->joint_names[i], &w->joint_names[i], diag);
    if (r != PP_OK) {
        free_skeleton(w);
        return r;
    }
    w->joint_count = n;
    w->has_skeleton = true;
    return PP_OK;
}

pp_result pp_pack_writer_add_clip(pp_pack_writer *w, const pp_clip *clip, uint32_t *out_index_or_null,
                                  pp_diag *diag) {
    if (!w || !clip || !clip->name)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL clip or clip name");
    const char *nm = clip->name;
    if (w->clip_count >= PP_PACK_MAX_CLIPS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: more than %u clips", PP_PACK_MAX_CLIPS);
    if (clip->joint_count == 0 || clip->joint_count > PP_MAX_JOINTS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: clip '%s' has %u joints, allowed 1..%u", nm,
                           clip->joint_count, PP_MAX_JOINTS);
    if (clip->frame_count == 0 || !clip->frames)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: clip '%s' has no frames", nm);
    if (clip->contact_count > PP_PACK_MAX_CONTACTS || (clip->contact_count && !clip->contacts))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: clip '%s': %u contacts (limit %u, array must be non-NULL)", nm,
                           clip->contact_count, PP_PACK_MAX_CONTACTS);
    size_t keys;
    if (!pp_size_mul(clip->frame_count, clip->joint_count, &keys))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: clip '%s' too large", nm);
    pp_result r = grow(w, (void **)&w->clips, &w->clip_cap, sizeof(wclip), w->clip_count + 1, diag);
    if (r != PP_OK) return r;
    wclip c;
    memset(&c, 0, sizeof c);
    c.meta = *clip;
    r = pp_pack_writer_add_string(w, nm, &c.name, diag);
    if (r == PP_OK) r = dup_array(w, clip->frames, keys, sizeof(pp_transform), (void **)&c.frames, diag);
    if (r == PP_OK && clip->root_motion)
        r = dup_array(w, clip->root_motion, clip->frame_count, sizeof(pp_root_sample), (void **)&c.root, diag);
    if (r == PP_OK)
        r = dup_array(w, clip->contacts, clip->contact_count, sizeof(pp_contact), (void **)&c.contacts, diag);
    if (r != PP_OK) {
        wfree(w, c.frames);
        wfree(w, c.root);
        wfree(w, c.contacts);
        return r;
    }
    c.meta.name = NULL;
    c.meta.frames = NULL;
    c.meta.root_motion = NULL;
    c.meta.contacts = NULL;
    if (out_index_or_null) *out_index_or_null = w->clip_count;
    w->clips[w->clip_count++] = c;
    return PP_OK;
}

pp_result pp_pack_writer_add_blendspace(pp_pack_writer *w, const pp_blendspace *bs, uint32_t *out_index_or_null,
                                        pp_diag *diag) {
    if (!w || !bs || !bs->name)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL blend space or name");
    const char *nm = bs->name;
    if (w->bs_count >= PP_PACK_MAX_BLENDSPACES)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: more than %u blend spaces",
                           PP_PACK_MAX_BLENDSPACES);
    if (bs->dim < 1 || bs->dim > PP_BLENDSPACE_MAX_DIM || bs->point_count < 1 ||
        bs->point_count > PP_BLENDSPACE_MAX_POINTS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: blend space '%s': dimension %u / %u points out of range", nm, bs->dim,
                           bs->point_count);
    if (!bs->points || !bs->clips || (bs->simplex_count && !bs->simplices))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: blend space '%s': NULL arrays",
                           nm);
    if (bs->simplex_count > (UINT32_MAX / 4u) / (bs->dim + 1))
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: blend space '%s': too many simplices", nm);
    pp_result r = grow(w, (void **)&w->bss, &w->bs_cap, sizeof(wbs), w->bs_count + 1, diag);
    if (r != PP_OK) return r;
    wbs b;
    memset(&b, 0, sizeof b);
    b.meta = *bs;
    size_t np = (size_t)bs->point_count * bs->dim, ns = (size_t)bs->simplex_count * (bs->dim + 1);
    b.word_count = np + bs->point_count + ns;
    r = pp_pack_writer_add_string(w, nm, &b.name, diag);
    if (r != PP_OK) return r;
    b.words = (uint32_t *)walloc(w, b.word_count * 4u);
    if (!b.words) return oom(diag, b.word_count * 4u);
    memcpy(b.words, bs->points, np * 4u);
    memcpy(b.words + np, bs->clips, (size_t)bs->point_count * 4u);
    if (ns) memcpy(b.words + np + bs->point_count, bs->simplices, ns * 4u);
    b.meta.name = NULL;
    b.meta.points = NULL;
    b.meta.clips = NULL;
    b.meta.simplices = NULL;
    if (out_index_or_null) *out_index_or_null = w->bs_count;
    w->bss[w->bs_count++] = b;
    return PP_OK;
}

static bool printable_tag(uint32_t type) {
    for (int i = 0; i < 4; ++i) {
        unsigned c = (type >> (8 * i)) & 0xFFu;
        if (c < 0x20u || c > 0x7Eu) return false;
    }
    return true;
}

pp_result pp_pack_writer_add_section(pp_pack_writer *w, uint32_t type, const void *bytes, size_t size,
                                     uint32_t flags, pp_diag *diag) {
    char tn[5];
    if (!w || (size && !bytes))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL section bytes");
    if (!printable_tag(type))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: section tag 0x%08x is not four printable characters", type);
    if (type == PP_SECTION_STRINGS || type == PP_SECTION_SKELETON || type == PP_SECTION_CLIPS ||
        type == PP_SECTION_BLENDSPACE)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: section %s is written by the writer itself", pp_section_type_name(type, tn));
    if ((flags & 0xFFFEu) != 0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "pack writer: section %s: reserved flag bits 0x%04x set", pp_section_type_name(type, tn),
                           flags & 0xFFFEu);
    if (w->sec_count + 4u >= PP_PACK_MAX_SECTIONS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: more than %u sections", PP_PACK_MAX_SECTIONS);
    pp_result r = grow(w, (void **)&w->secs, &w->sec_cap, sizeof(wsec), w->sec_count + 1, diag);
    if (r != PP_OK) return r;
    wsec s = {type, flags, NULL, size};
    if (size) {
        s.bytes = (uint8_t *)walloc(w, size);
        if (!s.bytes) return oom(diag, size);
        memcpy(s.bytes, bytes, size);
    }
    w->secs[w->sec_count++] = s;
    return PP_OK;
}

/* ---- layout ---- */
static void wrf(uint8_t *p, float f) {
    uint32_t v;
    memcpy(&v, &f, 4);
    pp_wr_u32le(p, v);
}
/* Floats are stored as their IEEE-754 bits, little-endian: copying the host's arrays is
 * only valid on little-endian hosts, so arrays are written element by element. */
static void wr_floats(uint8_t *p, const float *f, size_t n) {
    for (size_t i = 0; i < n; ++i) wrf(p + 4 * i, f[i]);
}

static size_t skel_size(const pp_pack_writer *w) {
    size_t n = w->joint_count;
    size_t parents_off = pp_align_up(TABLE_HEAD + 4u * n, 16);
    size_t rest_off = pp_align_up(parents_off + 2u * n, 16);
    size_t ib_off = pp_align_up(rest_off + 40u * n, 16);
    return w->inverse_bind ? ib_off + 64u * n : rest_off + 40u * n;
}

static void put_skel(const pp_pack_writer *w, uint8_t *p) {
    size_t n = w->joint_count;
    size_t parents_off = pp_align_up(TABLE_HEAD + 4u * n, 16);
    size_t rest_off = pp_align_up(parents_off + 2u * n, 16);
    size_t ib_off = pp_align_up(rest_off + 40u * n, 16);
    pp_wr_u32le(p, w->joint_count);
    pp_wr_u32le(p + 4, w->inverse_bind ? 1u : 0u);
    for (size_t i = 0; i < n; ++i) {
        pp_wr_u32le(p + TABLE_HEAD + 4 * i, w->joint_names[i]);
        uint16_t u = (uint16_t)w->parents[i];
        p[parents_off + 2 * i] = (uint8_t)u;
        p[parents_off + 2 * i + 1] = (uint8_t)(u >> 8);
    }
    wr_floats(p + rest_off, &w->rest[0].rotation.x, 10u * n);
    if (w->inverse_bind) wr_floats(p + ib_off, w->inverse_bind[0].m, 16u * n);
}

/* Computes (fill == NULL) or writes the CLIP section; returns its size. */
pp_result pp_pack_writer_set_clip_compact(pp_pack_writer *w, uint32_t index, const void *blob, size_t size,
                                          pp_diag *diag) {
    if (!w || index >= w->clip_count || (!blob && size) || (blob && !size))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: bad compact clip %u", index);
    wclip *c = &w->clips[index];
    uint8_t *copy = NULL;
    if (blob) {
        pp_result r = dup_array(w, blob, size, 1, (void **)&copy, diag);
        if (r != PP_OK) return r;
    }
    wfree(w, c->compact);
    c->compact = copy;
    c->compact_size = size;
    return PP_OK;
}

static bool any_compact(const pp_pack_writer *w) {
    for (uint32_t i = 0; i < w->clip_count; ++i)
        if (w->clips[i].compact) return true;
    return false;
}

/* CLPQ: head, one {offset, size} entry per clip, the blobs at multiples of 16. */
static size_t put_clpq(const pp_pack_writer *w, uint8_t *p) {
    size_t cur = TABLE_HEAD + (size_t)w->clip_count * 16u;
    if (p) {
        pp_wr_u32le(p, PP_CLPQ_VERSION);
        pp_wr_u32le(p + 4, w->clip_count);
    }
    for (uint32_t i = 0; i < w->clip_count; ++i) {
        const wclip *c = &w->clips[i];
        if (!c->compact) continue;
        size_t off = pp_align_up(cur, 16);
        cur = off + c->compact_size;
        if (!p) continue;
        pp_wr_u64le(p + TABLE_HEAD + 16u * i, off);
        pp_wr_u64le(p + TABLE_HEAD + 16u * i + 8, c->compact_size);
        memcpy(p + off, c->compact, c->compact_size);
    }
    return cur;
}

static size_t put_clips(const pp_pack_writer *w, uint8_t *p) {
    size_t cur = TABLE_HEAD + (size_t)w->clip_count * CLIP_ENTRY_SIZE;
    if (p) pp_wr_u32le(p, w->clip_count);
    for (uint32_t i = 0; i < w->clip_count; ++i) {
        const wclip *c = &w->clips[i];
        size_t keys = (size_t)c->meta.frame_count * c->meta.joint_count;
        size_t frames_off = 0;
        if (!c->compact) {
            frames_off = pp_align_up(cur, 16);
            cur = frames_off + keys * 40u;
        }
        size_t root_off = 0, contacts_off = 0;
        if (c->root) {
            root_off = pp_align_up(cur, 16);
            cur = root_off + (size_t)c->meta.frame_count * 16u;
        }
        if (c->meta.contact_count) {
            contacts_off = pp_align_up(cur, 16);
            cur = contacts_off + (size_t)c->meta.contact_count * 12u;
        }
        if (!p) continue;
        uint8_t *e = p + TABLE_HEAD + (size_t)i * CLIP_ENTRY_SIZE;
        pp_wr_u32le(e, c->name);
        pp_wr_u32le(e + 4, c->meta.flags);
        wrf(e + 8, c->meta.duration);
        pp_wr_u32le(e + 12, c->meta.frame_count);
        pp_wr_u32le(e + 16, c->meta.joint_count);
        pp_wr_u32le(e + 20, c->meta.root_joint);
        wrf(e + 24, c->meta.sync_phase);
        wrf(e + 28, c->meta.speed);
        pp_wr_u64le(e + 32, frames_off);
        pp_wr_u64le(e + 40, root_off);
        pp_wr_u64le(e + 48, contacts_off);
        pp_wr_u32le(e + 56, c->meta.contact_count);
        if (!c->compact) wr_floats(p + frames_off, &c->frames[0].rotation.x, keys * 10u);
        if (c->root) wr_floats(p + root_off, &c->root[0].position.x, (size_t)c->meta.frame_count * 4u);
        for (uint32_t k = 0; k < c->meta.contact_count; ++k) {
            pp_wr_u32le(p + contacts_off + 12u * k, c->contacts[k].joint);
            wrf(p + contacts_off + 12u * k + 4, c->contacts[k].start);
            wrf(p + contacts_off + 12u * k + 8, c->contacts[k].end);
        }
    }
    return pp_align_up(cur, 16);
}

static size_t put_bspc(const pp_pack_writer *w, uint8_t *p) {
    size_t cur = TABLE_HEAD + (size_t)w->bs_count * BSPC_ENTRY_SIZE;
    if (p) pp_wr_u32le(p, w->bs_count);
    for (uint32_t i = 0; i < w->bs_count; ++i) {
        const wbs *b = &w->bss[i];
        size_t off = pp_align_up(cur, 16);
        cur = off + b->word_count * 4u;
        if (!p) continue;
        uint8_t *e = p + TABLE_HEAD + (size_t)i * BSPC_ENTRY_SIZE;
        pp_wr_u32le(e, b->name);
        pp_wr_u32le(e + 4, b->meta.dim);
        pp_wr_u32le(e + 8, b->meta.point_count);
        pp_wr_u32le(e + 12, b->meta.simplex_count);
        pp_wr_u64le(e + 16, off);
        for (size_t k = 0; k < b->word_count; ++k) pp_wr_u32le(p + off + 4 * k, b->words[k]);
    }
    return pp_align_up(cur, 16);
}

pp_result pp_pack_writer_finish(pp_pack_writer *w, const void **out_bytes, size_t *out_size, pp_diag *diag) {
    if (!w || !out_bytes || !out_size)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: NULL argument to finish");
    *out_bytes = NULL;
    *out_size = 0;
    if (!w->has_skeleton)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack writer: no skeleton set");
    wfree(w, w->out);
    w->out = NULL;
    w->out_size = 0;

    /* compact clips: section CLPQ after BSPC, REQUIRED, and format 2; otherwise format 1 */
    const bool compact = any_compact(w);
    const uint32_t fixed = compact ? 5u : 4u;
    if (fixed + w->sec_count > PP_PACK_MAX_SECTIONS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: more than %u sections", PP_PACK_MAX_SECTIONS);
    const uint32_t count = fixed + w->sec_count;
    size_t sizes[PP_PACK_MAX_SECTIONS], offs[PP_PACK_MAX_SECTIONS];
    uint32_t types[PP_PACK_MAX_SECTIONS], flags[PP_PACK_MAX_SECTIONS];
    sizes[0] = w->strs_size; types[0] = PP_SECTION_STRINGS;
    sizes[1] = skel_size(w); types[1] = PP_SECTION_SKELETON;
    sizes[2] = put_clips(w, NULL); types[2] = PP_SECTION_CLIPS;
    sizes[3] = put_bspc(w, NULL); types[3] = PP_SECTION_BLENDSPACE;
    for (uint32_t i = 0; i < 4; ++i) flags[i] = 0;
    if (compact) {
        sizes[4] = put_clpq(w, NULL);
        types[4] = PP_SECTION_CLIPS_COMPACT;
        flags[4] = PP_PACK_SECTION_REQUIRED;
    }
    for (uint32_t i = 0; i < w->sec_count; ++i) {
        sizes[fixed + i] = w->secs[i].size;
        types[fixed + i] = w->secs[i].type;
        flags[fixed + i] = w->secs[i].flags;
    }
    size_t cur = HEADER_SIZE + (size_t)count * ENTRY_SIZE;
    for (uint32_t i = 0; i < count; ++i) {
        offs[i] = pp_align_up(cur, 64);
        if (sizes[i] > SIZE_MAX - offs[i] - 64)
            return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "pack writer: pack larger than the address space");
        cur = offs[i] + sizes[i];
    }
    const size_t total = cur;
    uint8_t *b = (uint8_t *)w->al.alloc(total, 64, w->al.user);
    if (!b) return oom(diag, total);
    memset(b, 0, total);
    static const uint8_t magic[8] = {'P', 'P', 'A', 'K', 0x0D, 0x0A, 0x1A, 0x0A};
    memcpy(b, magic, 8);
    pp_wr_u32le(b + 8, compact ? PP_PACK_FORMAT_VERSION : PP_PACK_FORMAT_VERSION_MIN);
    pp_wr_u32le(b + 12, 0x0A0B0C0Du);
    wrf(b + 16, 370.5f);
    pp_wr_u32le(b + 20, HEADER_SIZE);
    pp_wr_u64le(b + 24, total);
    pp_wr_u32le(b + 32, count);
    pp_wr_u32le(b + 36, HEADER_SIZE);
    memcpy(b + offs[0], w->strs, w->strs_size);
    put_skel(w, b + offs[1]);
    put_clips(w, b + offs[2]);
    put_bspc(w, b + offs[3]);
    if (compact) put_clpq(w, b + offs[4]);
    for (uint32_t i = 0; i < w->sec_count; ++i)
        if (w->secs[i].size) memcpy(b + offs[fixed + i], w->secs[i].bytes, w->secs[i].size);
    for (uint32_t i = 0; i < count; ++i) {
        uint8_t *e = b + HEADER_SIZE + (size_t)i * ENTRY_SIZE;
        pp_wr_u32le(e, types[i]);
        pp_wr_u32le(e + 4, flags[i]);
        pp_wr_u64le(e + 8, offs[i]);
        pp_wr_u64le(e + 16, sizes[i]);
        pp_wr_u32le(e + 24, pp_crc32c(b + offs[i], sizes[i]));
    }
    pp_wr_u32le(b + 40, pp_crc32c(b + HEADER_SIZE, (size_t)count * ENTRY_SIZE));

    /* The loader is the one definition of a valid pack. */
    pp_pack_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.allocator = w->al;
    pp_pack *check = NULL;
    pp_result r = pp_pack_load_memory(b, total, &desc, &check, diag);
    if (r != PP_OK) {
        w->al.free(b, w->al.user);
        return r;
    }
    pp_pack_destroy(check);
    w->out = b;
    w->out_size = total;
    *out_bytes = b;
    *out_size = total;
    return PP_OK;
}

pp_result pp_pack_writer_write_file(pp_pack_writer *w, const char *path, pp_diag *diag) {
    const void *bytes = NULL;
    size_t size = 0;
    pp_result r = pp_pack_writer_finish(w, &bytes, &size, diag);
    if (r != PP_OK) return r;
    return pp_file_write_atomic(path, bytes, size, diag);
}

/* ---- atomic file write ---- */
#if PP_HAVE_POSIX_FILES
static const char *file_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISLNK(m)) return "a symbolic link";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* Removes the temp files of earlier writes to dir/base that were killed before their rename
 * (".BASE.tmp-XXXXXX", ours, regular, untouched for PP_FILE_STALE_TEMP_SECONDS: a write in
 * progress elsewhere keeps its file fresh). */
static void remove_stale_temps(const char *dir, const char *base) {
    DIR *d = opendir(dir);
    if (!d) return;
    char prefix[512];
    int pn = snprintf(prefix, sizeof prefix, ".%s.tmp-", base);
    if (pn < 0 || (size_t)pn >= sizeof prefix) {
        closedir(d);
        return;
    }
    const time_t now = time(NULL);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (strncmp(e->d_name, prefix, (size_t)pn) != 0 || strlen(e->d_name) != (size_t)pn + 6) continue;
        char full[4096];
        int fn = snprintf(full, sizeof full, "%s/%s", dir, e->d_name);
        if (fn < 0 || (size_t)fn >= sizeof full) continue;
        struct stat st;
        if (lstat(full, &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != geteuid()) continue;
        if (now - st.st_mtime < PP_FILE_STALE_TEMP_SECONDS) continue;
        (void)unlink(full);
    }
    closedir(d);
}
#endif

pp_result pp_file_check_output(const char *path, const char *const *inputs, size_t input_count, pp_diag *diag) {
    if (!path || !path[0])
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "the output path is empty: give a file name");
#if PP_HAVE_POSIX_FILES
    struct stat out;
    if (lstat(path, &out) != 0) return PP_OK; /* a new file */
    if (!S_ISREG(out.st_mode))
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0,
                           "the output is %s, not a regular file: refusing to replace it (name a new or regular file)",
                           file_kind(out.st_mode));
    for (size_t i = 0; i < input_count; ++i) {
        struct stat in;
        if (!inputs[i] || stat(inputs[i], &in) != 0) continue;
        if (in.st_dev == out.st_dev && in.st_ino == out.st_ino)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0,
                               "the output is the input '%s': refusing to overwrite it (name another file)", inputs[i]);
    }
#else
    (void)inputs;
    (void)input_count;
#endif
    return PP_OK;
}

pp_result pp_file_write_atomic(const char *path, const void *bytes, size_t size, pp_diag *diag) {
    if (size && !bytes) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0, "write: NULL bytes");
    pp_result cr = pp_file_check_output(path, NULL, 0, diag);
    if (cr != PP_OK) return cr;
#if PP_HAVE_POSIX_FILES
    char tmp[4096], dir[4096];
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash ? (size_t)(slash - path) : 0;
    const char *base = slash ? slash + 1 : path;
    if (!base[0] || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "the output names a directory, not a file");
    if (slash && dir_len == 0) dir_len = 1; /* "/file" */
    int n = slash ? snprintf(tmp, sizeof tmp, "%.*s/.%s.tmp-XXXXXX", (int)(slash - path), path, base)
                  : snprintf(tmp, sizeof tmp, ".%s.tmp-XXXXXX", base);
    if (n < 0 || (size_t)n >= sizeof tmp || dir_len >= sizeof dir)
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "path too long");
    if (slash) {
        memcpy(dir, path, dir_len);
        dir[dir_len] = '\0';
    } else {
        dir[0] = '.';
        dir[1] = '\0';
    }
    remove_stale_temps(dir, base);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot create a temporary file in '%s': %s", dir,
                           strerror(errno));
    const char *step = NULL;
    int err = 0;
    const uint8_t *p = (const uint8_t *)bytes;
    size_t left = size;
    while (left > 0) {
        ssize_t k = write(fd, p, left);
        if (k < 0) {
            if (errno == EINTR) continue;
            step = "write";
            err = errno;
            break;
        }
        p += k;
        left -= (size_t)k;
    }
    if (!step && fchmod(fd, 0644) != 0) { step = "chmod"; err = errno; }
    if (!step && fsync(fd) != 0) { step = "fsync"; err = errno; }
    if (close(fd) != 0 && !step) { step = "close"; err = errno; }
    if (!step && rename(tmp, path) != 0) { step = "rename"; err = errno; }
    if (step) {
        unlink(tmp);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "%s failed: %s (previous file left unchanged)", step,
                           strerror(err));
    }
    /* Make the rename durable; failure here leaves a complete new file, so it is not fatal. */
    int dfd = open(dir, O_RDONLY);
    if (dfd >= 0) {
        (void)fsync(dfd);
        close(dfd);
    }
    return PP_OK;
#else
    return pp_diag_set(diag, PP_ERR_UNSUPPORTED, path, 0, 0, "atomic file writes are not implemented on this platform");
#endif
}
