// pp_gltf_read.cc: C shim over tinygltf (see pp_gltf_read.h). Every entry point catches
// every exception; accessor reads are bounds-checked here (tinygltf checks only part).
#include "pp_gltf_read.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>
#include <draco/compression/decode.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

struct Sampler {
    std::vector<float> times, values;
};
struct Animation {
    std::string name, error;
    std::vector<pp_gltf_channel> channels;
    std::vector<pp_gltf_sampler> samplers;
    std::vector<Sampler> data;
};
struct Primitive {
    std::vector<float> positions, normals, uvs, weights;
    std::vector<uint8_t> colors;
    std::vector<uint16_t> joints;
    std::vector<uint32_t> indices;
};
struct Mesh {
    std::string name;
    std::vector<pp_gltf_primitive> prims;
    std::vector<Primitive> data;
};
struct Skin {
    std::string name;
    std::vector<int32_t> joints;
    std::vector<float> ibm;
};
struct Holder {
    pp_gltf pub{};
    std::vector<pp_gltf_node> nodes;
    std::vector<std::string> node_names;
    std::vector<std::vector<int32_t>> node_children;
    std::vector<pp_gltf_skin> skins;
    std::vector<Skin> skin_data;
    std::vector<pp_gltf_animation> anims;
    std::vector<Animation> anim_data;
    std::vector<pp_gltf_mesh> meshes;
    std::vector<Mesh> mesh_data;
    std::vector<pp_image> images;
    std::vector<std::string> warn_text;
    std::vector<const char *> warn_ptrs;
    ~Holder() {
        for (pp_image &im : images) pp_image_free(&im);
    }
};

struct Fail {
    pp_result code;
    std::string msg;
};

[[noreturn]] void fail(pp_result code, const std::string &msg) { throw Fail{code, msg}; }

int ncomp(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}
int csize(int ct) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

// Reads one component as double; normalized integer types map to [0,1] / [-1,1].
double read_comp(const unsigned char *p, int ct, bool normalized) {
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v; std::memcpy(&v, p, 1);
        return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        uint8_t v; std::memcpy(&v, p, 1);
        return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v; std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v; std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
        int32_t v; std::memcpy(&v, p, 4);
        return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v; std::memcpy(&v, p, 4);
        return v;
    }
    default: {
        float v; std::memcpy(&v, p, 4);
        return v;
    }
    }
}

// Checked pointer to `count` elements of `elem` bytes with `stride` in a buffer view.
const unsigned char *view_span(const tinygltf::Model &m, int view_index, size_t byte_offset,
                               size_t count, size_t elem, size_t stride, const std::string &what) {
    if (view_index < 0 || (size_t)view_index >= m.bufferViews.size())
        fail(PP_ERR_CORRUPT, what + ": buffer view " + std::to_string(view_index) + " does not exist");
    const tinygltf::BufferView &v = m.bufferViews[(size_t)view_index];
    if (v.buffer < 0 || (size_t)v.buffer >= m.buffers.size())
        fail(PP_ERR_CORRUPT, what + ": buffer " + std::to_string(v.buffer) + " does not exist");
    const std::vector<unsigned char> &b = m.buffers[(size_t)v.buffer].data;
    if (v.byteOffset > b.size() || v.byteLength > b.size() - v.byteOffset)
        fail(PP_ERR_TRUNCATED, what + ": buffer view extends past the end of its buffer");
    if (count == 0) return b.data();
    // need = byte_offset + (count-1)*stride + elem <= byteLength, overflow-checked
    size_t span = 0, need = 0;
    if (!pp_size_mul(count - 1, stride, &span) || !pp_size_add(span, elem, &need) ||
        !pp_size_add(need, byte_offset, &need) || need > v.byteLength)
        fail(PP_ERR_TRUNCATED, what + ": accessor extends past the end of its buffer view");
    return b.data() + v.byteOffset + byte_offset;
}

// Reads an accessor into doubles (count * comps), applying sparse substitution.
std::vector<double> read_accessor(const tinygltf::Model &m, int index, const std::string &what,
                                  int *out_comps, size_t *out_count) {
    if (index < 0 || (size_t)index >= m.accessors.size())
        fail(PP_ERR_CORRUPT, what + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor &a = m.accessors[(size_t)index];
    int nc = ncomp(a.type), cs = csize(a.componentType);
    if (nc == 0 || cs == 0) fail(PP_ERR_CORRUPT, what + ": accessor has an unknown type");
    if (a.count > (size_t)1 << 26) fail(PP_ERR_LIMIT, what + ": accessor count too large");
    std::vector<double> out((size_t)nc * a.count, 0.0);
    size_t elem = (size_t)nc * (size_t)cs;
    if (a.bufferView >= 0) {
        size_t stride = elem;
        const tinygltf::BufferView *v =
            (size_t)a.bufferView < m.bufferViews.size() ? &m.bufferViews[(size_t)a.bufferView] : nullptr;
        if (v && v->byteStride != 0) {
            if (v->byteStride < elem) fail(PP_ERR_CORRUPT, what + ": byte stride smaller than the element");
            stride = v->byteStride;
        }
        const unsigned char *p = view_span(m, a.bufferView, a.byteOffset, a.count, elem, stride, what);
        for (size_t i = 0; i < a.count; ++i)
            for (int c = 0; c < nc; ++c)
                out[i * (size_t)nc + (size_t)c] =
                    read_comp(p + i * stride + (size_t)c * (size_t)cs, a.componentType, a.normalized);
    }
    if (a.sparse.isSparse) {
        size_t n = (size_t)std::max(a.sparse.count, 0);
        int ict = a.sparse.indices.componentType, ics = csize(ict);
        if (ics == 0 || ict == TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(PP_ERR_CORRUPT, what + ": sparse indices have a bad component type");
        const unsigned char *ip = view_span(m, a.sparse.indices.bufferView,
                                            (size_t)std::max(a.sparse.indices.byteOffset, 0), n,
                                            (size_t)ics, (size_t)ics, what + " (sparse indices)");
        const unsigned char *vp = view_span(m, a.sparse.values.bufferView,
                                            (size_t)std::max(a.sparse.values.byteOffset, 0), n, elem,
                                            elem, what + " (sparse values)");
        for (size_t k = 0; k < n; ++k) {
            double di = read_comp(ip + k * (size_t)ics, ict, false);
            if (di < 0 || di >= (double)a.count) fail(PP_ERR_CORRUPT, what + ": sparse index out of range");
            size_t i = (size_t)di;
            for (int c = 0; c < nc; ++c)
                out[i * (size_t)nc + (size_t)c] =
                    read_comp(vp + k * elem + (size_t)c * (size_t)cs, a.componentType, a.normalized);
        }
    }
    *out_comps = nc;
    *out_count = a.count;
    return out;
}

std::vector<float> read_floats(const tinygltf::Model &m, int index, int want_comps, const std::string &what,
                               size_t *out_count) {
    int nc = 0;
    std::vector<double> d = read_accessor(m, index, what, &nc, out_count);
    if (want_comps > 0 && nc != want_comps)
        fail(PP_ERR_CORRUPT, what + ": expected " + std::to_string(want_comps) + " components, got " +
                                 std::to_string(nc));
    std::vector<float> f(d.size());
    for (size_t i = 0; i < d.size(); ++i) {
        f[i] = (float)d[i];
        if (!std::isfinite(f[i])) fail(PP_ERR_CORRUPT, what + ": value " + std::to_string(i) + " is not finite");
    }
    return f;
}

void mat_from_trs(const float t[3], const float q[4], const float s[3], float m[16]) {
    float x = q[0], y = q[1], z = q[2], w = q[3];
    m[0] = (1 - 2 * (y * y + z * z)) * s[0];
    m[1] = (2 * (x * y + w * z)) * s[0];
    m[2] = (2 * (x * z - w * y)) * s[0];
    m[3] = 0;
    m[4] = (2 * (x * y - w * z)) * s[1];
    m[5] = (1 - 2 * (x * x + z * z)) * s[1];
    m[6] = (2 * (y * z + w * x)) * s[1];
    m[7] = 0;
    m[8] = (2 * (x * z + w * y)) * s[2];
    m[9] = (2 * (y * z - w * x)) * s[2];
    m[10] = (1 - 2 * (x * x + y * y)) * s[2];
    m[11] = 0;
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m[15] = 1;
}

// Decomposes an affine matrix without shear into T, R (unit quaternion), S.
void decompose(const float m[16], float t[3], float q[4], float s[3]) {
    t[0] = m[12]; t[1] = m[13]; t[2] = m[14];
    double c[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c[i][j] = m[i * 4 + j];
    double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                 c[1][0] * (c[0][1] * c[2][2] - c[0][2] * c[2][1]) +
                 c[2][0] * (c[0][1] * c[1][2] - c[0][2] * c[1][1]);
    for (int i = 0; i < 3; ++i) {
        double l = std::sqrt(c[i][0] * c[i][0] + c[i][1] * c[i][1] + c[i][2] * c[i][2]);
        if (i == 0 && det < 0) l = -l;
        s[i] = (float)l;
        if (l != 0)
            for (int j = 0; j < 3; ++j) c[i][j] /= l;
    }
    // rotation matrix R[row][col] = c[col][row]
    double r00 = c[0][0], r11 = c[1][1], r22 = c[2][2];
    double tr = r00 + r11 + r22, x, y, z, w;
    if (tr > 0) {
        double S = std::sqrt(tr + 1.0) * 2;
        w = 0.25 * S; x = (c[1][2] - c[2][1]) / S; y = (c[2][0] - c[0][2]) / S; z = (c[0][1] - c[1][0]) / S;
    } else if (r00 > r11 && r00 > r22) {
        double S = std::sqrt(1.0 + r00 - r11 - r22) * 2;
        w = (c[1][2] - c[2][1]) / S; x = 0.25 * S; y = (c[1][0] + c[0][1]) / S; z = (c[2][0] + c[0][2]) / S;
    } else if (r11 > r22) {
        double S = std::sqrt(1.0 + r11 - r00 - r22) * 2;
        w = (c[2][0] - c[0][2]) / S; x = (c[1][0] + c[0][1]) / S; y = 0.25 * S; z = (c[2][1] + c[1][2]) / S;
    } else {
        double S = std::sqrt(1.0 + r22 - r00 - r11) * 2;
        w = (c[0][1] - c[1][0]) / S; x = (c[2][0] + c[0][2]) / S; y = (c[2][1] + c[1][2]) / S; z = 0.25 * S;
    }
    double n = std::sqrt(x * x + y * y + z * z + w * w);
    if (!(n > 0)) { x = y = z = 0; w = n = 1; }
    q[0] = (float)(x / n); q[1] = (float)(y / n); q[2] = (float)(z / n); q[3] = (float)(w / n);
}

bool store_image_bytes(tinygltf::Image *image, const int, std::string *, std::string *, int, int,
                       const unsigned char *bytes, int size, void *) {
    // Keep the encoded bytes; decoding goes through OpenImageIO afterwards.
    if (size > 0) image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

// The power of two nearest to v (in ratio: 700 -> 512, 800 -> 1024), at most cap.
uint32_t pow2_near(uint32_t v, uint32_t cap) {
    uint32_t p = 1;
    while (p * 2 <= cap && (double)p * 2 <= (double)v * 1.41421356) p *= 2;
    return p;
}

// Limits of what a glTF file may ask for (documented in pp_gltf_read.h).
constexpr uint64_t kMaxBufferBytes = (uint64_t)1 << 31;   // one buffer, as the file limit
constexpr uint64_t kMaxAccessorCount = (uint64_t)1 << 26;
constexpr uint64_t kMaxAccessorValues = (uint64_t)1 << 25; // count x components (read as doubles: 256 MiB)
constexpr uint64_t kMaxDracoPoints = (uint64_t)1 << 21;    // decoded points or faces of one Draco mesh

// A non-negative integer member of a JSON object, or def when absent; fails when present
// and not an integer in [0, max].
uint64_t json_uint(const nlohmann::json &o, const char *key, uint64_t def, uint64_t max, const std::string &what) {
    auto it = o.find(key);
    if (it == o.end()) return def;
    if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<int64_t>() >= 0))
        fail(PP_ERR_CORRUPT, what + ": " + key + " must be a non-negative integer");
    uint64_t v = it->get<uint64_t>();
    if (v > max)
        fail(PP_ERR_LIMIT, what + ": " + key + " " + std::to_string(v) + " is more than the limit of " + std::to_string(max));
    return v;
}

// Every buffer, buffer view and accessor checked against the lengths the file declares,
// before tinygltf (and the Draco decoder behind it) reads a byte: a glb's buffer 0 fits
// its BIN chunk, a view fits its buffer's byteLength, an accessor fits its view, every
// componentType and type is known (an unknown one made tinygltf's size computation wrap).
void check_layout(const nlohmann::json &j, bool binary, const unsigned char *bin, size_t bin_size) {
    auto arr = [&](const char *k) -> const nlohmann::json & {
        static const nlohmann::json empty = nlohmann::json::array();
        auto it = j.find(k);
        return it != j.end() && it->is_array() ? *it : empty;
    };
    const nlohmann::json &buffers = arr("buffers"), &views = arr("bufferViews"), &accessors = arr("accessors");
    std::vector<uint64_t> buf_len(buffers.size(), 0), view_len(views.size(), 0), view_stride(views.size(), 0);
    for (size_t i = 0; i < buffers.size(); ++i) {
        std::string what = "buffer " + std::to_string(i);
        const nlohmann::json &b = buffers[i];
        if (!b.is_object()) fail(PP_ERR_CORRUPT, what + " is not an object");
        if (!b.contains("byteLength")) fail(PP_ERR_CORRUPT, what + " has no byteLength");
        buf_len[i] = json_uint(b, "byteLength", 0, kMaxBufferBytes, what);
        if (i == 0 && binary && !b.contains("uri")) {
            if (!bin) fail(PP_ERR_TRUNCATED, what + " refers to the glb BIN chunk, and the file has none");
            if (buf_len[i] > bin_size)
                fail(PP_ERR_TRUNCATED, what + ": byteLength " + std::to_string(buf_len[i]) +
                                           " is more than the glb BIN chunk holds (" + std::to_string(bin_size) + " bytes)");
        }
    }
    for (size_t i = 0; i < views.size(); ++i) {
        std::string what = "buffer view " + std::to_string(i);
        const nlohmann::json &v = views[i];
        if (!v.is_object()) fail(PP_ERR_CORRUPT, what + " is not an object");
        uint64_t b = json_uint(v, "buffer", UINT64_MAX, UINT64_MAX, what);
        if (b >= buffers.size()) fail(PP_ERR_CORRUPT, what + ": buffer " + (b == UINT64_MAX ? std::string("missing") : std::to_string(b) + " does not exist"));
        if (!v.contains("byteLength")) fail(PP_ERR_CORRUPT, what + " has no byteLength");
        uint64_t off = json_uint(v, "byteOffset", 0, kMaxBufferBytes, what);
        uint64_t len = json_uint(v, "byteLength", 0, kMaxBufferBytes, what);
        if (off + len > buf_len[b])
            fail(PP_ERR_TRUNCATED, what + ": bytes " + std::to_string(off) + ".." + std::to_string(off + len) +
                                       " extend past the end of buffer " + std::to_string(b) + " (byteLength " +
                                       std::to_string(buf_len[b]) + ")");
        view_len[i] = len;
        view_stride[i] = json_uint(v, "byteStride", 0, 252, what);
        if (view_stride[i] != 0 && view_stride[i] < 4) fail(PP_ERR_CORRUPT, what + ": byteStride must be 4..252");
    }
    static const std::pair<const char *, int> types[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                          {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    auto span_ok = [&](uint64_t view, uint64_t off, uint64_t count, uint64_t elem, uint64_t stride) {
        // off + (count-1)*stride + elem <= view length; all terms are bounded (no wrap)
        return count == 0 || off + (count - 1) * stride + elem <= view_len[view];
    };
    for (size_t i = 0; i < accessors.size(); ++i) {
        std::string what = "accessor " + std::to_string(i);
        const nlohmann::json &a = accessors[i];
        if (!a.is_object()) fail(PP_ERR_CORRUPT, what + " is not an object");
        uint64_t ct = json_uint(a, "componentType", 0, UINT64_MAX, what);
        int cs = ct > 0 && ct < 6000 ? csize((int)ct) : 0;
        if (cs == 0) fail(PP_ERR_CORRUPT, what + ": componentType " + std::to_string(ct) + " is not a glTF component type (5120..5126)");
        auto t = a.find("type");
        int nc = 0;
        if (t != a.end() && t->is_string())
            for (const auto &ty : types)
                if (t->get<std::string>() == ty.first) nc = ty.second;
        if (nc == 0) fail(PP_ERR_CORRUPT, what + ": type is not one of SCALAR, VEC2..4, MAT2..4");
        if (!a.contains("count")) fail(PP_ERR_CORRUPT, what + " has no count");
        uint64_t count = json_uint(a, "count", 0, kMaxAccessorCount, what);
        uint64_t elem = (uint64_t)nc * (uint64_t)cs;
        if (count * (uint64_t)nc > kMaxAccessorValues)
            fail(PP_ERR_LIMIT, what + ": " + std::to_string(count) + " x " + std::to_string(nc) + " values, more than the limit of " +
                                   std::to_string(kMaxAccessorValues) + " per accessor");
        if (a.contains("bufferView")) {
            uint64_t bv = json_uint(a, "bufferView", 0, UINT64_MAX, what);
            if (bv >= views.size()) fail(PP_ERR_CORRUPT, what + ": buffer view " + std::to_string(bv) + " does not exist");
            uint64_t off = json_uint(a, "byteOffset", 0, kMaxBufferBytes, what);
            uint64_t stride = view_stride[bv] ? view_stride[bv] : elem;
            if (stride < elem) fail(PP_ERR_CORRUPT, what + ": byte stride smaller than the element");
            if (!span_ok(bv, off, count, elem, stride))
                fail(PP_ERR_TRUNCATED, what + ": " + std::to_string(count) + " elements extend past the end of buffer view " +
                                           std::to_string(bv) + " (byteLength " + std::to_string(view_len[bv]) + ")");
        }
        auto sp = a.find("sparse");
        if (sp != a.end()) {
            if (!sp->is_object()) fail(PP_ERR_CORRUPT, what + ": sparse is not an object");
            uint64_t sc = json_uint(*sp, "count", 0, count, what + " sparse");
            auto part = [&](const char *k, uint64_t el) {
                auto pit = sp->find(k);
                if (pit == sp->end() || !pit->is_object()) fail(PP_ERR_CORRUPT, what + ": sparse " + k + " missing");
                uint64_t bv = json_uint(*pit, "bufferView", UINT64_MAX, UINT64_MAX, what + " sparse " + k);
                if (bv >= views.size()) fail(PP_ERR_CORRUPT, what + ": sparse " + k + " buffer view does not exist");
                uint64_t off = json_uint(*pit, "byteOffset", 0, kMaxBufferBytes, what + " sparse " + k);
                if (!span_ok(bv, off, sc, el, el))
                    fail(PP_ERR_TRUNCATED, what + ": sparse " + k + " extend past the end of buffer view " + std::to_string(bv));
                return pit;
            };
            auto ix = part("indices", 4);  // bounded with the largest index size; refined below
            uint64_t ict = json_uint(*ix, "componentType", 0, UINT64_MAX, what + " sparse indices");
            if (ict != 5121 && ict != 5123 && ict != 5125)
                fail(PP_ERR_CORRUPT, what + ": sparse indices componentType must be 5121, 5123 or 5125");
            part("values", elem);
        }
    }
}

// tinygltf decodes KHR_draco_mesh_compression without checking indices and ignores a
// failed decode (the accessors then silently read as zeros). Check it first: every
// index in range, the Draco bytes decode, every referenced attribute exists.
void check_draco(const std::string &json_text, bool binary, const unsigned char *bin, size_t bin_size) {
    nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return;  // tinygltf reports the syntax error
    check_layout(j, binary, bin, bin_size);
    auto arr = [&](const char *k) -> const nlohmann::json & {
        static const nlohmann::json empty = nlohmann::json::array();
        auto it = j.find(k);
        return it != j.end() && it->is_array() ? *it : empty;
    };
    const nlohmann::json &meshes = arr("meshes"), &views = arr("bufferViews"), &accessors = arr("accessors"),
                         &buffers = arr("buffers");
    auto idx = [](const nlohmann::json &v, size_t n) -> long {
        if (!v.is_number_integer()) return -1;
        long i = v.get<long>();
        return i >= 0 && (size_t)i < n ? i : -1;
    };
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
        const nlohmann::json &mesh = meshes[mi];
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        const nlohmann::json &prims = mesh["primitives"];
        for (size_t pi = 0; pi < prims.size(); ++pi) {
            const nlohmann::json &p = prims[pi];
            if (!p.is_object() || !p.contains("extensions") || !p["extensions"].is_object()) continue;
            const nlohmann::json &ext = p["extensions"];
            if (!ext.contains("KHR_draco_mesh_compression")) continue;
            std::string what = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + " (Draco)";
            const nlohmann::json &d = ext["KHR_draco_mesh_compression"];
            if (!d.is_object() || !d.contains("bufferView") || !d.contains("attributes") || !d["attributes"].is_object())
                fail(PP_ERR_CORRUPT, what + ": extension lacks bufferView or attributes");
            long bv = idx(d["bufferView"], views.size());
            if (bv < 0) fail(PP_ERR_CORRUPT, what + ": bufferView out of range");
            if (p.contains("indices") && idx(p["indices"], accessors.size()) < 0)
                fail(PP_ERR_CORRUPT, what + ": indices accessor out of range");
            if (!p.contains("attributes") || !p["attributes"].is_object())
                fail(PP_ERR_CORRUPT, what + ": no attributes");
            for (auto it = d["attributes"].begin(); it != d["attributes"].end(); ++it) {
                if (!it.value().is_number_integer()) fail(PP_ERR_CORRUPT, what + ": attribute id is not an integer");
                if (!p["attributes"].contains(it.key()) || idx(p["attributes"][it.key()], accessors.size()) < 0)
                    fail(PP_ERR_CORRUPT, what + ": attribute " + it.key() + " has no accessor");
            }
            // Decode when the bytes are at hand (the glb's BIN chunk) to check the attribute ids.
            const nlohmann::json &v = views[(size_t)bv];
            long b = v.is_object() && v.contains("buffer") ? idx(v["buffer"], buffers.size()) : -1;
            if (b < 0) fail(PP_ERR_CORRUPT, what + ": buffer view has no valid buffer");
            // The bytes: the glb's BIN chunk, or a data: URI (decoded here as tinygltf will);
            // external files are left to tinygltf (their sizes are checked above).
            const unsigned char *src = nullptr;
            size_t src_size = 0;
            std::vector<unsigned char> decoded;
            const nlohmann::json &buf = buffers[(size_t)b];
            if (b == 0 && bin && !buf.contains("uri")) {
                src = bin;
                src_size = bin_size;
            } else if (buf.contains("uri") && buf["uri"].is_string() && tinygltf::IsDataURI(buf["uri"].get<std::string>())) {
                std::string mime;
                uint64_t blen = buf.contains("byteLength") && buf["byteLength"].is_number_unsigned() ? buf["byteLength"].get<uint64_t>() : 0;
                if (!tinygltf::DecodeDataURI(&decoded, mime, buf["uri"].get<std::string>(), (size_t)blen, true))
                    fail(PP_ERR_CORRUPT, what + ": buffer " + std::to_string(b) + ": its data URI does not decode to byteLength bytes");
                src = decoded.data();
                src_size = decoded.size();
            }
            if (!src) continue;
            size_t off = v.contains("byteOffset") && v["byteOffset"].is_number_unsigned() ? v["byteOffset"].get<size_t>() : 0;
            size_t len = v.contains("byteLength") && v["byteLength"].is_number_unsigned() ? v["byteLength"].get<size_t>() : 0;
            if (off > src_size || len > src_size - off) fail(PP_ERR_TRUNCATED, what + ": compressed data past the end of the buffer");
            draco::DecoderBuffer db;
            db.Init(reinterpret_cast<const char *>(src + off), len);
            draco::Decoder dec;
            auto res = dec.DecodeMeshFromBuffer(&db);
            if (!res.ok() || !res.value())
                fail(PP_ERR_CORRUPT, what + ": Draco data cannot be decoded: " + res.status().error_msg_string());
            const draco::Mesh &dm = *res.value();
            if (dm.num_points() > kMaxDracoPoints || dm.num_faces() > kMaxDracoPoints)
                fail(PP_ERR_LIMIT, what + ": " + std::to_string(dm.num_points()) + " points, " + std::to_string(dm.num_faces()) +
                                       " faces, more than the limit of " + std::to_string(kMaxDracoPoints));
            for (auto it = d["attributes"].begin(); it != d["attributes"].end(); ++it) {
                long id = it.value().get<long>();
                if (id < 0 || id > INT32_MAX || !dm.GetAttributeByUniqueId((uint32_t)id))
                    fail(PP_ERR_CORRUPT, what + ": attribute " + it.key() + " (Draco id " + std::to_string(id) + ") is not in the compressed mesh");
            }
        }
    }
}

void build(Holder &h, const tinygltf::Model &m, const pp_gltf_load_desc &desc, const std::string &path) {
    const size_t nn = m.nodes.size();
    if (nn > 100000) fail(PP_ERR_LIMIT, "too many nodes");
    h.nodes.resize(nn);
    h.node_names.resize(nn);
    h.node_children.resize(nn);
    for (size_t i = 0; i < nn; ++i) {
        const tinygltf::Node &src = m.nodes[i];
        pp_gltf_node &n = h.nodes[i];
        h.node_names[i] = src.name;
        n.parent = -1;
        n.mesh = src.mesh >= 0 && (size_t)src.mesh < m.meshes.size() ? src.mesh : -1;
        n.skin = src.skin >= 0 && (size_t)src.skin < m.skins.size() ? src.skin : -1;
        float t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
        if (src.matrix.size() == 16) {
            for (int k = 0; k < 16; ++k) n.matrix[k] = (float)src.matrix[(size_t)k];
            n.has_matrix = 1;
            decompose(n.matrix, t, q, s);
        } else {
            if (src.translation.size() == 3)
                for (int k = 0; k < 3; ++k) t[k] = (float)src.translation[(size_t)k];
            if (src.rotation.size() == 4) {
                for (int k = 0; k < 4; ++k) q[k] = (float)src.rotation[(size_t)k];
                double l = std::sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] +
                                     (double)q[3] * q[3]);
                if (!(l > 0)) fail(PP_ERR_CORRUPT, "node '" + src.name + "': zero rotation quaternion");
                for (int k = 0; k < 4; ++k) q[k] = (float)(q[k] / l);
            }
            if (src.scale.size() == 3)
                for (int k = 0; k < 3; ++k) s[k] = (float)src.scale[(size_t)k];
            mat_from_trs(t, q, s, n.matrix);
        }
        for (int k = 0; k < 16; ++k)
            if (!std::isfinite(n.matrix[k]))
                fail(PP_ERR_CORRUPT, "node '" + src.name + "': transform is not finite");
        std::memcpy(n.translation, t, sizeof t);
        std::memcpy(n.rotation, q, sizeof q);
        std::memcpy(n.scale, s, sizeof s);
    }
    for (size_t i = 0; i < nn; ++i) {
        for (int c : m.nodes[i].children) {
            if (c < 0 || (size_t)c >= nn)
                fail(PP_ERR_CORRUPT, "node '" + m.nodes[i].name + "': child " + std::to_string(c) + " does not exist");
            if (h.nodes[(size_t)c].parent != -1 || (size_t)c == i)
                fail(PP_ERR_CORRUPT, "node '" + m.nodes[(size_t)c].name + "' has more than one parent");
            h.nodes[(size_t)c].parent = (int32_t)i;
            h.node_children[i].push_back(c);
        }
    }
    for (size_t i = 0; i < nn; ++i) {  // cycle check: walking up must end within nn steps
        int32_t p = h.nodes[i].parent;
        size_t steps = 0;
        while (p >= 0) {
            if (++steps > nn) fail(PP_ERR_CORRUPT, "node '" + m.nodes[i].name + "' is part of a cycle");
            p = h.nodes[(size_t)p].parent;
        }
    }
    for (size_t i = 0; i < nn; ++i) {
        h.nodes[i].name = h.node_names[i].c_str();
        h.nodes[i].child_count = (uint32_t)h.node_children[i].size();
        h.nodes[i].children = h.node_children[i].data();
    }

    h.skin_data.resize(m.skins.size());
    h.skins.resize(m.skins.size());
    for (size_t i = 0; i < m.skins.size(); ++i) {
        const tinygltf::Skin &src = m.skins[i];
        Skin &d = h.skin_data[i];
        d.name = src.name;
        std::string what = "skin '" + src.name + "'";
        for (int j : src.joints) {
            if (j < 0 || (size_t)j >= nn) fail(PP_ERR_CORRUPT, what + ": joint node " + std::to_string(j) + " does not exist");
            d.joints.push_back(j);
        }
        if (src.inverseBindMatrices >= 0) {
            size_t cnt = 0;
            d.ibm = read_floats(m, src.inverseBindMatrices, 16, what + " inverse bind matrices", &cnt);
            if (cnt < d.joints.size()) fail(PP_ERR_CORRUPT, what + ": fewer inverse bind matrices than joints");
            d.ibm.resize(d.joints.size() * 16);
        }
        pp_gltf_skin &s = h.skins[i];
        s.name = d.name.c_str();
        s.joint_count = (uint32_t)d.joints.size();
        s.joints = d.joints.data();
        s.inverse_bind = d.ibm.empty() ? nullptr : d.ibm.data();
        s.skeleton = src.skeleton >= 0 && (size_t)src.skeleton < nn ? src.skeleton : -1;
    }

    h.anim_data.resize(m.animations.size());
    h.anims.resize(m.animations.size());
    for (size_t i = 0; i < m.animations.size(); ++i) {
        const tinygltf::Animation &src = m.animations[i];
        Animation &d = h.anim_data[i];
        d.name = src.name;
        pp_gltf_animation &a = h.anims[i];
        try {
        d.data.resize(src.samplers.size());
        d.samplers.resize(src.samplers.size());
        float start = INFINITY, end = -INFINITY;
        for (size_t k = 0; k < src.samplers.size(); ++k) {
            const tinygltf::AnimationSampler &ss = src.samplers[k];
            std::string what = "animation '" + src.name + "' sampler " + std::to_string(k);
            // Which channel uses it (for messages naming the channel).
            for (const tinygltf::AnimationChannel &ch : src.channels)
                if (ch.sampler == (int)k) {
                    std::string nodename = ch.target_node >= 0 && (size_t)ch.target_node < nn
                                               ? m.nodes[(size_t)ch.target_node].name : std::string("?");
                    what = "animation '" + src.name + "' channel " + nodename + "." + ch.target_path;
                    break;
                }
            pp_gltf_sampler &o = d.samplers[k];
            o.interpolation = ss.interpolation == "STEP" ? PP_GLTF_STEP
                              : ss.interpolation == "CUBICSPLINE" ? PP_GLTF_CUBICSPLINE : PP_GLTF_LINEAR;
            size_t tc = 0, vc = 0;
            d.data[k].times = read_floats(m, ss.input, 1, what + " key times", &tc);
            int comps = 0;
            std::vector<double> vd = read_accessor(m, ss.output, what + " values", &comps, &vc);
            if (tc == 0) fail(PP_ERR_CORRUPT, what + ": no keys");
            size_t per = o.interpolation == PP_GLTF_CUBICSPLINE ? 3 : 1;
            if (vc % (tc * per) != 0 || vc / (tc * per) == 0)
                fail(PP_ERR_CORRUPT, what + ": " + std::to_string(vc) + " values for " + std::to_string(tc) + " keys");
            size_t mult = vc / (tc * per);  // morph-weight channels pack several targets per key
            d.data[k].values.resize(vd.size());
            for (size_t v = 0; v < vd.size(); ++v) {
                float f = (float)vd[v];
                if (!std::isfinite(f))
                    fail(PP_ERR_CORRUPT, what + ": value " + std::to_string(v / (size_t)comps) + " is not finite (NaN/Inf)");
                d.data[k].values[v] = f;
            }
            const std::vector<float> &tt = d.data[k].times;
            for (size_t v = 1; v < tt.size(); ++v)
                if (tt[v] < tt[v - 1]) fail(PP_ERR_CORRUPT, what + ": key times decrease at key " + std::to_string(v));
            o.key_count = (uint32_t)tc;
            o.components = (uint32_t)((size_t)comps * mult);
            o.times = tt.data();
            o.values = d.data[k].values.data();
            start = std::min(start, tt.front());
            end = std::max(end, tt.back());
        }
        for (const tinygltf::AnimationChannel &ch : src.channels) {
            pp_gltf_channel c{};
            if (ch.sampler < 0 || (size_t)ch.sampler >= src.samplers.size())
                fail(PP_ERR_CORRUPT, "animation '" + src.name + "': channel sampler " + std::to_string(ch.sampler) + " does not exist");
            c.sampler = (uint32_t)ch.sampler;
            c.node = ch.target_node >= 0 && (size_t)ch.target_node < nn ? ch.target_node : -1;
            if (ch.target_path == "translation") c.path = PP_GLTF_TRANSLATION;
            else if (ch.target_path == "rotation") c.path = PP_GLTF_ROTATION;
            else if (ch.target_path == "scale") c.path = PP_GLTF_SCALE;
            else if (ch.target_path == "weights") c.path = PP_GLTF_WEIGHTS;
            else continue;
            uint32_t want = c.path == PP_GLTF_ROTATION ? 4u : c.path == PP_GLTF_WEIGHTS ? 0u : 3u;
            if (want && d.samplers[c.sampler].components != want)
                fail(PP_ERR_CORRUPT, "animation '" + src.name + "' channel " +
                                         (c.node >= 0 ? m.nodes[(size_t)c.node].name : std::string("?")) + "." +
                                         ch.target_path + ": wrong value type");
            d.channels.push_back(c);
        }
        a.start = std::isfinite(start) ? start : 0.0f;
        a.end = std::isfinite(end) ? end : 0.0f;
        } catch (const Fail &e) {
            if (e.code == PP_ERR_OUT_OF_MEMORY) throw;
            d.error = e.msg;
            d.channels.clear();
            d.samplers.clear();
            d.data.clear();
            a.start = a.end = 0.0f;
        }
        a.name = d.name.c_str();
        a.error = d.error.empty() ? nullptr : d.error.c_str();
        a.channel_count = (uint32_t)d.channels.size();
        a.channels = d.channels.data();
        a.sampler_count = (uint32_t)d.samplers.size();
        a.samplers = d.samplers.data();
    }

    if (!desc.skip_meshes) {
        h.mesh_data.resize(m.meshes.size());
        h.meshes.resize(m.meshes.size());
        for (size_t i = 0; i < m.meshes.size(); ++i) {
            const tinygltf::Mesh &src = m.meshes[i];
            Mesh &d = h.mesh_data[i];
            d.name = src.name;
            d.data.reserve(src.primitives.size());
            for (size_t k = 0; k < src.primitives.size(); ++k) {
                const tinygltf::Primitive &p = src.primitives[k];
                std::string what = "mesh '" + src.name + "' primitive " + std::to_string(k);
                if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
                    h.warn_text.push_back(path + ": " + what + ": not triangles (mode " + std::to_string(p.mode) + "), skipped");
                    continue;
                }
                auto pos = p.attributes.find("POSITION");
                if (pos == p.attributes.end()) {
                    h.warn_text.push_back(path + ": " + what + ": no POSITION, skipped");
                    continue;
                }
                if (p.extensions.count("KHR_draco_mesh_compression")) {
                    // tinygltf points the accessors at the decoded data; a failed decode leaves them empty
                    for (const auto &at : p.attributes)
                        if (at.second < 0 || (size_t)at.second >= m.accessors.size() ||
                            m.accessors[(size_t)at.second].bufferView < 0)
                            fail(PP_ERR_CORRUPT, what + ": Draco data could not be decoded (attribute " + at.first + ")");
                }
                Primitive pr;
                size_t n = 0, cnt = 0;
                pr.positions = read_floats(m, pos->second, 3, what + " POSITION", &n);
                auto it = p.attributes.find("NORMAL");
                if (it != p.attributes.end()) {
                    pr.normals = read_floats(m, it->second, 3, what + " NORMAL", &cnt);
                    if (cnt != n) fail(PP_ERR_CORRUPT, what + ": NORMAL count differs from POSITION");
                }
                it = p.attributes.find("TEXCOORD_0");
                if (it != p.attributes.end()) {
                    pr.uvs = read_floats(m, it->second, 2, what + " TEXCOORD_0", &cnt);
                    if (cnt != n) fail(PP_ERR_CORRUPT, what + ": TEXCOORD_0 count differs from POSITION");
                }
                it = p.attributes.find("COLOR_0");
                if (it != p.attributes.end()) {
                    // VEC3 or VEC4, float or normalized ubyte/ushort (read_accessor normalises)
                    int nc = 0;
                    std::vector<double> c = read_accessor(m, it->second, what + " COLOR_0", &nc, &cnt);
                    if (cnt != n) fail(PP_ERR_CORRUPT, what + ": COLOR_0 count differs from POSITION");
                    if (nc != 3 && nc != 4)
                        fail(PP_ERR_CORRUPT, what + ": COLOR_0 must have 3 or 4 components, got " + std::to_string(nc));
                    pr.colors.resize(n * 4);
                    for (size_t v = 0; v < n; ++v)
                        for (int ch = 0; ch < 4; ++ch) {
                            double x = ch < nc ? c[v * (size_t)nc + (size_t)ch] : 1.0;
                            if (!std::isfinite(x)) fail(PP_ERR_CORRUPT, what + ": COLOR_0 is not finite");
                            x = x < 0 ? 0 : (x > 1 ? 1 : x);
                            pr.colors[v * 4 + (size_t)ch] = (uint8_t)std::lround(x * 255.0);
                        }
                }
                auto ij = p.attributes.find("JOINTS_0"), iw = p.attributes.find("WEIGHTS_0");
                if (ij != p.attributes.end() && iw != p.attributes.end()) {
                    std::vector<float> jf = read_floats(m, ij->second, 4, what + " JOINTS_0", &cnt);
                    if (cnt != n) fail(PP_ERR_CORRUPT, what + ": JOINTS_0 count differs from POSITION");
                    pr.joints.resize(jf.size());
                    for (size_t v = 0; v < jf.size(); ++v) {
                        if (jf[v] < 0 || jf[v] > 65535) fail(PP_ERR_CORRUPT, what + ": joint index out of range");
                        pr.joints[v] = (uint16_t)jf[v];
                    }
                    pr.weights = read_floats(m, iw->second, 4, what + " WEIGHTS_0", &cnt);
                    if (cnt != n) fail(PP_ERR_CORRUPT, what + ": WEIGHTS_0 count differs from POSITION");
                }
                if (p.indices >= 0) {
                    int nc = 0;
                    std::vector<double> id = read_accessor(m, p.indices, what + " indices", &nc, &cnt);
                    if (nc != 1) fail(PP_ERR_CORRUPT, what + ": indices are not scalars");
                    pr.indices.resize(id.size());
                    for (size_t v = 0; v < id.size(); ++v) {
                        if (id[v] < 0 || id[v] >= (double)n) fail(PP_ERR_CORRUPT, what + ": index " + std::to_string(v) + " out of range");
                        pr.indices[v] = (uint32_t)id[v];
                    }
                } else {
                    pr.indices.resize(n);
                    for (size_t v = 0; v < n; ++v) pr.indices[v] = (uint32_t)v;
                }
                if (pr.indices.size() % 3 != 0) fail(PP_ERR_CORRUPT, what + ": index count is not a multiple of 3");
                pp_gltf_primitive o{};
                o.vertex_count = (uint32_t)n;
                o.index_count = (uint32_t)pr.indices.size();
                o.image = -1;
                if (p.material >= 0 && (size_t)p.material < m.materials.size()) {
                    int tex = m.materials[(size_t)p.material].pbrMetallicRoughness.baseColorTexture.index;
                    if (tex >= 0 && (size_t)tex < m.textures.size()) {
                        int src_img = m.textures[(size_t)tex].source;
                        if (src_img >= 0 && (size_t)src_img < m.images.size()) o.image = src_img;
                    }
                }
                d.data.push_back(std::move(pr));
                d.prims.push_back(o);
            }
            for (size_t k = 0; k < d.prims.size(); ++k) {
                Primitive &pr = d.data[k];
                pp_gltf_primitive &o = d.prims[k];
                o.positions = pr.positions.data();
                o.normals = pr.normals.empty() ? nullptr : pr.normals.data();
                o.uvs = pr.uvs.empty() ? nullptr : pr.uvs.data();
                o.colors = pr.colors.empty() ? nullptr : pr.colors.data();
                o.joints = pr.joints.empty() ? nullptr : pr.joints.data();
                o.weights = pr.weights.empty() ? nullptr : pr.weights.data();
                o.indices = pr.indices.data();
            }
            h.meshes[i].name = d.name.c_str();
            h.meshes[i].primitive_count = (uint32_t)d.prims.size();
            h.meshes[i].primitives = d.prims.data();
        }
    }

    if (!desc.skip_meshes && !desc.skip_images) {
        uint32_t cap = desc.max_texture_size ? desc.max_texture_size : 1024u;
        h.images.resize(m.images.size());
        for (size_t i = 0; i < m.images.size(); ++i) {
            const tinygltf::Image &src = m.images[i];
            pp_image &out = h.images[i];
            out = pp_image{};
            std::string name = path + " image " + std::to_string(i) + (src.name.empty() ? "" : " '" + src.name + "'");
            if (src.image.empty()) {
                h.warn_text.push_back(name + ": no image data, texture ignored");
                continue;
            }
            pp_diag d{};
            pp_image raw{};
            if (pp_image_read_memory(src.image.data(), src.image.size(), name.c_str(), &raw, &d) != PP_OK) {
                h.warn_text.push_back(name + ": " + d.message + "; texture ignored");
                continue;
            }
            uint32_t w = pow2_near(raw.width, cap), hh = pow2_near(raw.height, cap);
            if (w == raw.width && hh == raw.height) {
                out = raw;
                continue;
            }
            if (pp_image_resize(&raw, w, hh, &out, &d) != PP_OK) {
                h.warn_text.push_back(name + ": " + d.message + "; texture ignored");
                out = pp_image{};
            }
            pp_image_free(&raw);
        }
    }
}

}  // namespace

extern "C" pp_result pp_gltf_load(const char *path, const pp_gltf_load_desc *desc_or_null, pp_gltf **out,
                                  pp_diag *diag) {
    *out = nullptr;
    pp_gltf_load_desc desc{};
    if (desc_or_null) desc = *desc_or_null;
    std::unique_ptr<Holder> h;
    try {
        h.reset(new Holder());
        std::FILE *f = std::fopen(path, "rb");
        if (!f) return pp_diag_set(diag, PP_ERR_NOT_FOUND, path, 0, 0, "cannot open file");
        std::vector<unsigned char> bytes;
        {
            unsigned char chunk[65536];
            size_t got;
            while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) {
                if (bytes.size() + got > ((size_t)1 << 31)) {
                    std::fclose(f);
                    return pp_diag_set(diag, PP_ERR_LIMIT, path, 0, 0, "file larger than 2 GiB");
                }
                bytes.insert(bytes.end(), chunk, chunk + got);
            }
            bool bad = std::ferror(f) != 0;
            std::fclose(f);
            if (bad) return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "read error");
        }
        if (bytes.empty()) return pp_diag_set(diag, PP_ERR_TRUNCATED, path, 0, 0, "empty file");
        auto u32 = [&](size_t o) {
            return (uint32_t)bytes[o] | (uint32_t)bytes[o + 1] << 8 | (uint32_t)bytes[o + 2] << 16 | (uint32_t)bytes[o + 3] << 24;
        };
        bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        std::string json_text;
        const unsigned char *bin = nullptr;
        size_t bin_size = 0;
        if (binary) {
            // A glb declares its total length in its 12-byte header: a shorter file was cut.
            if (bytes.size() < 12)
                return pp_diag_set(diag, PP_ERR_TRUNCATED, path, 0, 0, "glb header cut short (%zu of 12 bytes)", bytes.size());
            uint32_t version = u32(4), length = u32(8);
            if (version != 2)
                return pp_diag_set(diag, PP_ERR_VERSION, path, 0, 0, "glb version %u, only glTF 2.0 is supported", version);
            if (bytes.size() < length)
                return pp_diag_set(diag, PP_ERR_TRUNCATED, path, 0, 0,
                                   "truncated: the file has %zu bytes, its glb header declares %u", bytes.size(), length);
            // chunks: JSON first, then an optional BIN
            size_t off = 12;
            for (int c = 0; c < 2 && off + 8 <= length; ++c) {
                uint32_t clen = u32(off), ctype = u32(off + 4);
                if (clen > length - off - 8) return pp_diag_set(diag, PP_ERR_TRUNCATED, path, 0, 0, "glb chunk %d runs past the end", c);
                if (c == 0 && ctype == 0x4E4F534Au) json_text.assign(reinterpret_cast<const char *>(&bytes[off + 8]), clen);
                if (c == 1 && ctype == 0x004E4942u) {
                    bin = &bytes[off + 8];
                    bin_size = clen;
                }
                off += 8 + (size_t)clen;
            }
        } else {
            json_text.assign(reinterpret_cast<const char *>(bytes.data()), bytes.size());
        }
        check_draco(json_text, binary, bin, bin_size);
        std::string base_dir = path;
        size_t slash = base_dir.find_last_of('/');
        base_dir = slash == std::string::npos ? std::string(".") : base_dir.substr(0, slash);
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(store_image_bytes, nullptr);
        tinygltf::Model model;
        std::string err, warn;
        bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), (unsigned)bytes.size(), base_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, json_text.data(), (unsigned)json_text.size(), base_dir);
        if (!ok) {
            std::string e = err.empty() ? std::string("not a valid glTF file") : err;
            while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
            for (char &c : e)
                if (c == '\n') c = ';';
            pp_result code = e.find("File not found") != std::string::npos ? PP_ERR_NOT_FOUND : PP_ERR_PARSE;
            if (binary && (e.find("ize") != std::string::npos || e.find("runcat") != std::string::npos))
                code = PP_ERR_TRUNCATED;
            return pp_diag_set(diag, code, path, 0, 0, "cannot load glTF: %s", e.c_str());
        }
        size_t pos = 0;
        while (pos < warn.size()) {
            size_t nl = warn.find('\n', pos);
            std::string line = warn.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
            if (!line.empty()) h->warn_text.push_back(std::string(path) + ": " + line);
            if (nl == std::string::npos) break;
            pos = nl + 1;
        }
        build(*h, model, desc, path);
    } catch (const Fail &e) {
        return pp_diag_set(diag, e.code, path, 0, 0, "%s", e.msg.c_str());
    } catch (const std::bad_alloc &) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader failed: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader failed");
    }
    Holder &r = *h;
    for (const std::string &s : r.warn_text) r.warn_ptrs.push_back(s.c_str());
    pp_gltf &g = r.pub;
    g.node_count = (uint32_t)r.nodes.size();
    g.nodes = r.nodes.data();
    g.skin_count = (uint32_t)r.skins.size();
    g.skins = r.skins.data();
    g.animation_count = (uint32_t)r.anims.size();
    g.animations = r.anims.data();
    g.mesh_count = (uint32_t)r.meshes.size();
    g.meshes = r.meshes.data();
    g.image_count = (uint32_t)r.images.size();
    g.images = r.images.data();
    g.warning_count = (uint32_t)r.warn_ptrs.size();
    g.warnings = r.warn_ptrs.data();
    g.impl_ = h.get();
    *out = &h.release()->pub;
    return PP_OK;
}

extern "C" void pp_gltf_free(pp_gltf *gltf) {
    if (!gltf) return;
    delete static_cast<Holder *>(gltf->impl_);
}

extern "C" int32_t pp_gltf_find_animation(const pp_gltf *g, const char *name) {
    for (uint32_t i = 0; i < g->animation_count; ++i)
        if (std::strcmp(g->animations[i].name, name) == 0) return (int32_t)i;
    return -1;
}

extern "C" void pp_gltf_sampler_eval(const pp_gltf_sampler *s, float t, int is_rotation, float *out) {
    const uint32_t n = s->key_count, c = s->components;
    const bool cubic = s->interpolation == PP_GLTF_CUBICSPLINE;
    const size_t stride = cubic ? 3u * c : c, voff = cubic ? c : 0u;
    auto value = [&](uint32_t k) { return s->values + (size_t)k * stride + voff; };
    if (n == 1 || t <= s->times[0]) {
        std::memcpy(out, value(0), c * sizeof(float));
    } else if (t >= s->times[n - 1]) {
        std::memcpy(out, value(n - 1), c * sizeof(float));
    } else {
        uint32_t lo = 0, hi = n - 1;
        while (hi - lo > 1) {
            uint32_t mid = (lo + hi) / 2;
            if (s->times[mid] <= t) lo = mid;
            else hi = mid;
        }
        float t0 = s->times[lo], t1 = s->times[hi], dt = t1 - t0;
        float u = dt > 0 ? (t - t0) / dt : 0.0f;
        const float *a = value(lo), *b = value(hi);
        if (s->interpolation == PP_GLTF_STEP) {
            std::memcpy(out, a, c * sizeof(float));
        } else if (cubic) {
            const float *bo = s->values + (size_t)lo * stride + 2u * c;  // out-tangent of lo
            const float *ai = s->values + (size_t)hi * stride;           // in-tangent of hi
            float u2 = u * u, u3 = u2 * u;
            float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            for (uint32_t k = 0; k < c; ++k) out[k] = h00 * a[k] + h10 * dt * bo[k] + h01 * b[k] + h11 * dt * ai[k];
        } else if (is_rotation && c == 4) {
            double d = (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2] + (double)a[3] * b[3];
            double sg = d < 0 ? -1.0 : 1.0;
            d = std::fabs(d);
            double wa, wb;
            if (d > 0.9995) {
                wa = 1.0 - u; wb = u;
            } else {
                double th = std::acos(d), sn = std::sin(th);
                wa = std::sin((1.0 - u) * th) / sn; wb = std::sin(u * th) / sn;
            }
            for (uint32_t k = 0; k < 4; ++k) out[k] = (float)(wa * a[k] + sg * wb * b[k]);
        } else {
            for (uint32_t k = 0; k < c; ++k) out[k] = a[k] + (b[k] - a[k]) * u;
        }
    }
    if (is_rotation && c == 4) {
        double l = std::sqrt((double)out[0] * out[0] + (double)out[1] * out[1] + (double)out[2] * out[2] +
                             (double)out[3] * out[3]);
        if (l > 0)
            for (uint32_t k = 0; k < 4; ++k) out[k] = (float)(out[k] / l);
        else {
            out[0] = out[1] = out[2] = 0; out[3] = 1;
        }
    }
}
