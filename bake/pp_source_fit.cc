// pp_source_fit.cc: a baked clip against tinygltf's reading of its source (see pp_source_fit.h).
// Independent of pp_gltf_read / pp_import on purpose: its own accessor reads, its own
// sampler evaluation, its own node hierarchy, in double precision.
#include "pp_source_fit.h"
#include "pp_pose.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

struct pp_source {
    tinygltf::Model model;
    std::vector<int> parent;
};

namespace {

struct V3 { double x, y, z; };
struct Q4 { double x, y, z, w; };
struct M4 { double m[16]; }; // column-major, like pp_mat4

struct Track {
    int node = -1, path = -1; // 0 translation, 1 rotation, 2 scale
    int interp = 0;           // 0 LINEAR, 1 STEP, 2 CUBICSPLINE
    int comps = 0;
    std::vector<double> t, v;
};

M4 mul(const M4 &a, const M4 &b) {
    M4 r;
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0.0;
            for (int k = 0; k < 4; ++k) s += a.m[k * 4 + rr] * b.m[c * 4 + k];
            r.m[c * 4 + rr] = s;
        }
    return r;
}

M4 trs(const V3 &t, Q4 q, const V3 &s) {
    double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (n > 0.0) { q.x /= n; q.y /= n; q.z /= n; q.w /= n; }
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    M4 m;
    m.m[0] = (1 - 2 * (y * y + z * z)) * s.x;
    m.m[1] = (2 * (x * y + z * w)) * s.x;
    m.m[2] = (2 * (x * z - y * w)) * s.x;
    m.m[3] = 0;
    m.m[4] = (2 * (x * y - z * w)) * s.y;
    m.m[5] = (1 - 2 * (x * x + z * z)) * s.y;
    m.m[6] = (2 * (y * z + x * w)) * s.y;
    m.m[7] = 0;
    m.m[8] = (2 * (x * z + y * w)) * s.z;
    m.m[9] = (2 * (y * z - x * w)) * s.z;
    m.m[10] = (1 - 2 * (x * x + y * y)) * s.z;
    m.m[11] = 0;
    m.m[12] = t.x;
    m.m[13] = t.y;
    m.m[14] = t.z;
    m.m[15] = 1;
    return m;
}

// Reads accessor a as doubles (FLOAT, or normalised integers); false when out of bounds.
bool read_accessor(const tinygltf::Model &md, int a, std::vector<double> &out, int &comps) {
    if (a < 0 || (size_t)a >= md.accessors.size()) return false;
    const tinygltf::Accessor &ac = md.accessors[(size_t)a];
    comps = tinygltf::GetNumComponentsInType((uint32_t)ac.type);
    int csize = tinygltf::GetComponentSizeInBytes((uint32_t)ac.componentType);
    if (comps <= 0 || csize <= 0 || ac.bufferView < 0 || (size_t)ac.bufferView >= md.bufferViews.size()) return false;
    const tinygltf::BufferView &bv = md.bufferViews[(size_t)ac.bufferView];
    if (bv.buffer < 0 || (size_t)bv.buffer >= md.buffers.size()) return false;
    const std::vector<unsigned char> &buf = md.buffers[(size_t)bv.buffer].data;
    size_t elem = (size_t)comps * (size_t)csize;
    size_t stride = bv.byteStride ? bv.byteStride : elem;
    size_t base = bv.byteOffset + ac.byteOffset;
    if (ac.count == 0) return false;
    size_t last = base + stride * (ac.count - 1) + elem;
    if (last > buf.size() || last > bv.byteOffset + bv.byteLength) return false;
    out.resize(ac.count * (size_t)comps);
    for (size_t i = 0; i < ac.count; ++i)
        for (int c = 0; c < comps; ++c) {
            const unsigned char *p = &buf[base + stride * i + (size_t)c * (size_t)csize];
            double v = 0.0;
            switch (ac.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); v = f; break; }
            case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t b; std::memcpy(&b, p, 1); v = std::max(b / 127.0, -1.0); break; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *p / 255.0; break;
            case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t s; std::memcpy(&s, p, 2); v = std::max(s / 32767.0, -1.0); break; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, p, 2); v = s / 65535.0; break; }
            default: return false;
            }
            out[i * (size_t)comps + (size_t)c] = v;
        }
    return true;
}

// A track's value at time t: glTF sampler semantics (clamped at the ends).
void eval_track(const Track &tr, double t, double *out) {
    const int n = tr.comps;
    const size_t k = tr.t.size();
    const int cubic = tr.interp == 2;
    auto val = [&](size_t i, int c) { return cubic ? tr.v[(i * 3 + 1) * (size_t)n + (size_t)c] : tr.v[i * (size_t)n + (size_t)c]; };
    if (k == 1 || t <= tr.t[0]) {
        for (int c = 0; c < n; ++c) out[c] = val(0, c);
    } else if (t >= tr.t[k - 1]) {
        for (int c = 0; c < n; ++c) out[c] = val(k - 1, c);
    } else {
        size_t i = (size_t)(std::upper_bound(tr.t.begin(), tr.t.end(), t) - tr.t.begin()) - 1;
        double t0 = tr.t[i], t1 = tr.t[i + 1], td = t1 - t0, s = td > 0.0 ? (t - t0) / td : 0.0;
        if (tr.interp == 1) {
            for (int c = 0; c < n; ++c) out[c] = val(i, c);
        } else if (cubic) {
            double s2 = s * s, s3 = s2 * s;
            for (int c = 0; c < n; ++c) {
                double v0 = val(i, c), v1 = val(i + 1, c);
                double b0 = tr.v[(i * 3 + 2) * (size_t)n + (size_t)c];       // out-tangent of key i
                double a1 = tr.v[((i + 1) * 3 + 0) * (size_t)n + (size_t)c]; // in-tangent of key i+1
                out[c] = (2 * s3 - 3 * s2 + 1) * v0 + td * (s3 - 2 * s2 + s) * b0 + (-2 * s3 + 3 * s2) * v1 +
                         td * (s3 - s2) * a1;
            }
        } else if (tr.path == 1) { // slerp
            double a[4], b[4];
            for (int c = 0; c < 4; ++c) { a[c] = val(i, c); b[c] = val(i + 1, c); }
            double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
            if (d < 0) { for (double &x : b) x = -x; d = -d; }
            double wa, wb;
            if (d > 0.9999995) { wa = 1 - s; wb = s; }
            else {
                double th = std::acos(std::min(d, 1.0)), sn = std::sin(th);
                wa = std::sin((1 - s) * th) / sn;
                wb = std::sin(s * th) / sn;
            }
            for (int c = 0; c < 4; ++c) out[c] = wa * a[c] + wb * b[c];
        } else {
            for (int c = 0; c < n; ++c) out[c] = val(i, c) * (1 - s) + val(i + 1, c) * s;
        }
    }
    if (tr.path == 1) {
        double q = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        if (q > 0) for (int c = 0; c < 4; ++c) out[c] /= q;
    }
}

struct Anim {
    std::string name;
    std::vector<Track> tracks;
    double start = 0, end = 0;
    std::vector<double> keys; // distinct key times, absolute
};

bool load_anim(const tinygltf::Model &md, const tinygltf::Animation &an, Anim &out, std::string &err) {
    out.name = an.name;
    out.start = 1e300;
    out.end = -1e300;
    std::vector<double> all;
    for (const tinygltf::AnimationChannel &ch : an.channels) {
        Track tr;
        tr.node = ch.target_node;
        if (ch.target_path == "translation") tr.path = 0;
        else if (ch.target_path == "rotation") tr.path = 1;
        else if (ch.target_path == "scale") tr.path = 2;
        else continue; // weights
        if (tr.node < 0 || ch.sampler < 0 || (size_t)ch.sampler >= an.samplers.size()) continue;
        const tinygltf::AnimationSampler &sm = an.samplers[(size_t)ch.sampler];
        tr.interp = sm.interpolation == "STEP" ? 1 : sm.interpolation == "CUBICSPLINE" ? 2 : 0;
        int tc = 0;
        if (!read_accessor(md, sm.input, tr.t, tc) || tc != 1 ||
            !read_accessor(md, sm.output, tr.v, tr.comps) || tr.comps != (tr.path == 1 ? 4 : 3) ||
            tr.v.size() != tr.t.size() * (size_t)tr.comps * (tr.interp == 2 ? 3u : 1u)) {
            err = "animation '" + an.name + "': a sampler's accessors do not read";
            return false;
        }
        out.start = std::min(out.start, tr.t.front());
        out.end = std::max(out.end, tr.t.back());
        all.insert(all.end(), tr.t.begin(), tr.t.end());
        out.tracks.push_back(std::move(tr));
    }
    if (out.tracks.empty()) {
        err = "animation '" + an.name + "' drives no node";
        return false;
    }
    std::sort(all.begin(), all.end());
    for (double t : all)
        if (out.keys.empty() || t - out.keys.back() > 1e-5) out.keys.push_back(t);
    return true;
}

// World matrices of every node at time t (anim NULL: the static pose).
void world_at(const pp_source &s, const Anim *an, double t, std::vector<M4> &world) {
    const tinygltf::Model &md = s.model;
    const size_t n = md.nodes.size();
    std::vector<V3> T(n), S(n);
    std::vector<Q4> R(n);
    std::vector<char> has_matrix(n, 0);
    std::vector<M4> local(n);
    for (size_t i = 0; i < n; ++i) {
        const tinygltf::Node &nd = md.nodes[i];
        T[i] = nd.translation.size() == 3 ? V3{nd.translation[0], nd.translation[1], nd.translation[2]} : V3{0, 0, 0};
        R[i] = nd.rotation.size() == 4 ? Q4{nd.rotation[0], nd.rotation[1], nd.rotation[2], nd.rotation[3]}
                                       : Q4{0, 0, 0, 1};
        S[i] = nd.scale.size() == 3 ? V3{nd.scale[0], nd.scale[1], nd.scale[2]} : V3{1, 1, 1};
        if (nd.matrix.size() == 16) {
            has_matrix[i] = 1;
            for (int k = 0; k < 16; ++k) local[i].m[k] = nd.matrix[(size_t)k];
        }
    }
    if (an)
        for (const Track &tr : an->tracks) {
            if ((size_t)tr.node >= n) continue;
            double v[4] = {0, 0, 0, 0};
            eval_track(tr, t, v);
            size_t i = (size_t)tr.node;
            has_matrix[i] = 0;
            if (tr.path == 0) T[i] = V3{v[0], v[1], v[2]};
            else if (tr.path == 1) R[i] = Q4{v[0], v[1], v[2], v[3]};
            else S[i] = V3{v[0], v[1], v[2]};
        }
    for (size_t i = 0; i < n; ++i)
        if (!has_matrix[i]) local[i] = trs(T[i], R[i], S[i]);
    world.assign(n, M4{});
    std::vector<char> done(n, 0);
    for (size_t i = 0; i < n; ++i) {
        // walk up to the first done ancestor, then down
        std::vector<size_t> chain;
        for (int k = (int)i; k >= 0 && !done[(size_t)k]; k = s.parent[(size_t)k]) chain.push_back((size_t)k);
        for (size_t c = chain.size(); c-- > 0;) {
            size_t k = chain[c];
            int p = s.parent[k];
            world[k] = p >= 0 ? mul(world[(size_t)p], local[k]) : local[k];
            done[k] = 1;
        }
    }
}

struct Fit { double scale = 1, yaw = 0; V3 cp{0, 0, 0}, cq{0, 0, 0}; };

V3 apply(const Fit &f, const V3 &q) {
    double x = q.x - f.cq.x, y = q.y - f.cq.y, z = q.z - f.cq.z;
    double c = std::cos(f.yaw), s = std::sin(f.yaw);
    return V3{f.cp.x + f.scale * (x * c + z * s), f.cp.y + f.scale * y, f.cp.z + f.scale * (-x * s + z * c)};
}

int find_node(const tinygltf::Model &md, const char *name) {
    for (size_t i = 0; i < md.nodes.size(); ++i)
        if (md.nodes[i].mesh < 0 && md.nodes[i].name == name) return (int)i;
    for (size_t i = 0; i < md.nodes.size(); ++i)
        if (md.nodes[i].name == name) return (int)i;
    return -1;
}

pp_result fit_one(const pp_source &s, const Anim &an, const pp_skeleton *sk, const pp_clip *clip,
                  const std::vector<int> &node_of, const Fit &fit, pp_source_fit *out) {
    const uint32_t jc = sk->joint_count;
    std::vector<pp_transform> local(jc);
    std::vector<pp_mat4> model(jc);
    std::vector<M4> world;
    const double dur = an.end - an.start;
    // p0: the motion joint's horizontal position at the first key, in pack space
    V3 p0{0, 0, 0};
    const bool rm = (clip->flags & PP_CLIP_ROOT_MOTION) && clip->root_motion && clip->root_joint < jc &&
                    node_of[clip->root_joint] >= 0;
    if (rm) {
        world_at(s, &an, an.start, world);
        const M4 &w = world[(size_t)node_of[clip->root_joint]];
        p0 = apply(fit, V3{w.m[12], w.m[13], w.m[14]});
        p0.y = 0;
    }
    std::vector<double> times;
    for (size_t k = 0; k < an.keys.size(); ++k) {
        times.push_back(an.keys[k]);
        if (k + 1 < an.keys.size())
            for (int q = 1; q < 4; ++q) times.push_back(an.keys[k] + (an.keys[k + 1] - an.keys[k]) * q / 4.0);
    }
    // STEP keys whose value changes (absolute times)
    std::vector<double> jumps;
    for (const Track &tr : an.tracks) {
        if (tr.interp != 1) continue;
        for (size_t k = 1; k < tr.t.size(); ++k) {
            bool same = true;
            for (int c = 0; c < tr.comps; ++c)
                same = same && tr.v[(k - 1) * (size_t)tr.comps + (size_t)c] == tr.v[k * (size_t)tr.comps + (size_t)c];
            if (!same) jumps.push_back(tr.t[k]);
        }
    }
    const uint32_t nf = clip->frame_count;
    const double fstep = nf > 1 ? dur / (double)(nf - 1) : dur;
    double worst = 0.0, seam = 0.0;
    uint32_t wj = 0, ramps = 0;
    double wt = 0.0;
    for (double t : times) {
        double u = dur > 0 ? (t - an.start) / dur : 0.0;
        bool in_seam = false;
        if (nf > 1 && fstep > 0) {
            double fi = std::floor((t - an.start) / fstep + 1e-6);
            double ta = an.start + fi * fstep, tb = ta + fstep;
            bool on_frame = std::fabs(t - ta) < 1e-6 * std::max(1.0, dur);
            bool ramp = false;
            for (double jt : jumps) ramp = ramp || (jt > ta + 1e-6 && jt <= tb + 1e-6);
            if (ramp && !on_frame) { ++ramps; continue; }
            in_seam = (clip->flags & PP_CLIP_LOOP) && fi >= (double)(nf - 2) && !(on_frame && fi <= (double)(nf - 2));
        }
        pp_sample_job sj = {clip, (float)u, local.data(), jc};
        if (pp_sample_run(&sj) != PP_OK) return PP_ERR_INVALID_ARGUMENT;
        pp_mat4 root = pp_mat4_identity();
        if (rm) {
            pp_root_sample r = pp_clip_root_at(clip, (float)u);
            pp_transform x;
            x.rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), r.yaw);
            x.translation = pp_v3((float)p0.x + r.position.x, r.position.y, (float)p0.z + r.position.z);
            x.scale = pp_v3(1, 1, 1);
            root = pp_mat4_from_transform(&x);
        }
        pp_local_to_model_job lj = {sk, local.data(), model.data(), jc, rm ? &root : NULL};
        if (pp_local_to_model_run(&lj) != PP_OK) return PP_ERR_INVALID_ARGUMENT;
        world_at(s, &an, t, world);
        for (uint32_t j = 0; j < jc; ++j) {
            if (node_of[j] < 0) continue;
            const M4 &w = world[(size_t)node_of[j]];
            V3 q = apply(fit, V3{w.m[12], w.m[13], w.m[14]});
            double dx = q.x - model[j].m[12], dy = q.y - model[j].m[13], dz = q.z - model[j].m[14];
            double e = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (in_seam) seam = std::max(seam, e);
            else if (!(e <= worst)) { worst = e; wj = j; wt = t - an.start; }
        }
    }
    std::snprintf(out->animation, sizeof out->animation, "%s", an.name.c_str());
    out->max_error = worst;
    out->seam_error = seam;
    out->ramp_times = ramps;
    out->worst_joint = wj;
    out->worst_time = (float)wt;
    out->times = (uint32_t)times.size();
    out->keys = (uint32_t)an.keys.size();
    return PP_OK;
}

} // namespace

extern "C" pp_result pp_source_open(const char *path, pp_source **out, pp_diag *diag) {
    *out = nullptr;
    try {
        pp_source *s = new pp_source();
        tinygltf::TinyGLTF loader;
        std::string err, warn, p = path ? path : "";
        bool ok = p.size() > 4 && (p.compare(p.size() - 4, 4, ".glb") == 0 || p.compare(p.size() - 4, 4, ".GLB") == 0)
                      ? loader.LoadBinaryFromFile(&s->model, &err, &warn, p)
                      : loader.LoadASCIIFromFile(&s->model, &err, &warn, p);
        if (!ok) {
            delete s;
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "tinygltf cannot read it: %s", err.c_str());
        }
        s->parent.assign(s->model.nodes.size(), -1);
        for (size_t i = 0; i < s->model.nodes.size(); ++i)
            for (int c : s->model.nodes[i].children)
                if (c >= 0 && (size_t)c < s->parent.size()) s->parent[(size_t)c] = (int)i;
        *out = s;
        return PP_OK;
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory reading the source");
    }
}

extern "C" void pp_source_close(pp_source *s) { delete s; }

extern "C" pp_result pp_source_fit_clip(const pp_source *s, const pp_skeleton *sk, const pp_clip *clip,
                                        const char *animation_or_null, pp_source_fit *out, pp_diag *diag) {
    std::memset(out, 0, sizeof *out);
    if (!s || !sk || !clip || clip->joint_count != sk->joint_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "source fit: bad arguments");
    try {
        const tinygltf::Model &md = s->model;
        const uint32_t jc = sk->joint_count;
        std::vector<int> node_of(jc, -1);
        for (uint32_t j = 0; j < jc; ++j) {
            node_of[j] = sk->joint_names && sk->joint_names[j] ? find_node(md, sk->joint_names[j]) : -1;
            if (node_of[j] < 0) ++out->unmatched;
        }
        // rest-pose similarity: pack rest model positions vs the source's static world positions
        std::vector<pp_mat4> rest(jc);
        pp_local_to_model_job lj = {sk, sk->rest, rest.data(), jc, NULL};
        if (pp_local_to_model_run(&lj) != PP_OK)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "source fit: the skeleton does not pose");
        std::vector<M4> world;
        world_at(*s, nullptr, 0.0, world);
        Fit fit;
        std::vector<V3> P, Q;
        for (uint32_t j = 0; j < jc; ++j) {
            if (node_of[j] < 0) continue;
            P.push_back(V3{rest[j].m[12], rest[j].m[13], rest[j].m[14]});
            const M4 &w = world[(size_t)node_of[j]];
            Q.push_back(V3{w.m[12], w.m[13], w.m[14]});
        }
        if (P.size() < 2)
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0,
                               "source fit: fewer than 2 joints of the pack have a source node of their name");
        for (size_t i = 0; i < P.size(); ++i) {
            fit.cp.x += P[i].x / (double)P.size(); fit.cp.y += P[i].y / (double)P.size(); fit.cp.z += P[i].z / (double)P.size();
            fit.cq.x += Q[i].x / (double)P.size(); fit.cq.y += Q[i].y / (double)P.size(); fit.cq.z += Q[i].z / (double)P.size();
        }
        double sp = 0, sq = 0, A = 0, B = 0;
        for (size_t i = 0; i < P.size(); ++i) {
            V3 p{P[i].x - fit.cp.x, P[i].y - fit.cp.y, P[i].z - fit.cp.z}, q{Q[i].x - fit.cq.x, Q[i].y - fit.cq.y, Q[i].z - fit.cq.z};
            sp += p.x * p.x + p.y * p.y + p.z * p.z;
            sq += q.x * q.x + q.y * q.y + q.z * q.z;
            A += p.x * q.x + p.z * q.z;
            B += p.x * q.z - p.z * q.x;
        }
        fit.scale = sq > 0 ? std::sqrt(sp / sq) : 1.0;
        fit.yaw = std::atan2(B, A);
        double rest_err = 0;
        for (size_t i = 0; i < P.size(); ++i) {
            V3 q = apply(fit, Q[i]);
            rest_err = std::max(rest_err, std::sqrt((q.x - P[i].x) * (q.x - P[i].x) + (q.y - P[i].y) * (q.y - P[i].y) +
                                                    (q.z - P[i].z) * (q.z - P[i].z)));
        }
        bool found = false;
        pp_source_fit best;
        std::memset(&best, 0, sizeof best);
        std::string why;
        for (const tinygltf::Animation &a : md.animations) {
            if (animation_or_null && a.name != animation_or_null) {
                // "Idle" names "CharacterArmature|Idle", as the bake's import matches it
                size_t bar = a.name.rfind('|');
                if (bar == std::string::npos || a.name.compare(bar + 1, std::string::npos, animation_or_null) != 0)
                    continue;
            }
            Anim an;
            if (!load_anim(md, a, an, why)) continue;
            double dur = an.end - an.start;
            double step = an.keys.size() > 1 ? dur / (double)(an.keys.size() - 1) : 0.0;
            if (!animation_or_null && std::fabs(dur - (double)clip->duration) > std::max(0.01 * dur, step + 1e-6))
                continue;
            pp_source_fit f = *out;
            if (fit_one(*s, an, sk, clip, node_of, fit, &f) != PP_OK) continue;
            if (!found || f.max_error < best.max_error) best = f;
            found = true;
        }
        if (!found)
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0,
                               "source fit: clip '%s' (%.4g s): no animation of the source %s%s%s",
                               clip->name ? clip->name : "", (double)clip->duration,
                               animation_or_null ? "is named " : "lasts as long",
                               animation_or_null ? animation_or_null : "", why.empty() ? "" : (" (" + why + ")").c_str());
        best.rest_error = rest_err;
        *out = best;
        return PP_OK;
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "source fit: out of memory");
    }
}
