// pp_draco.cc: the runtime's Draco decoder behind a C function (see pp_draco.h).
#include "pp_draco.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/mesh/mesh.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

namespace {

const draco::PointAttribute *find_generic(const draco::Mesh &m, const char *tag, bool want_float) {
    const int id = m.GetAttributeIdByMetadataEntry("name", tag);
    if (id >= 0) return m.attribute(id);
    // Fallback for streams without metadata: the first 4-component GENERIC of the kind.
    for (int i = 0; i < m.num_attributes(); ++i) {
        const draco::PointAttribute *a = m.attribute(i);
        if (!a || a->attribute_type() != draco::GeometryAttribute::GENERIC || a->num_components() != 4) continue;
        const bool is_float = a->data_type() == draco::DT_FLOAT32 || a->data_type() == draco::DT_FLOAT64;
        if (is_float == want_float) return a;
    }
    return nullptr;
}

// Reads point p of attribute a as `comps` values of T. False when the stream's mapping
// points outside the attribute's values or the conversion fails.
template <typename T>
bool read_point(const draco::PointAttribute *a, uint32_t p, int comps, T *out) {
    const draco::AttributeValueIndex vi = a->mapped_index(draco::PointIndex(p));
    if (vi == draco::kInvalidAttributeValueIndex || vi.value() >= a->size()) return false;
    return a->ConvertValue<T>(vi, static_cast<int8_t>(comps), out);
}

size_t align16(size_t x) { return (x + 15u) & ~static_cast<size_t>(15u); }

struct layout {
    size_t positions, normals, uvs, weights, indices, joints, colors, total;
};

bool plan(uint32_t n, uint32_t idx, bool nrm, bool uv, bool skin, bool col, layout *l) {
    size_t at = 0;
    const size_t nn = n;
    auto take = [&](size_t bytes, size_t *off) {
        *off = at;
        at = align16(at + bytes);
    };
    if (nn > SIZE_MAX / 64 || idx > SIZE_MAX / 8) return false;
    take(nn * 12, &l->positions);
    take(nrm ? nn * 12 : 0, &l->normals);
    take(uv ? nn * 8 : 0, &l->uvs);
    take(skin ? nn * 16 : 0, &l->weights);
    take(static_cast<size_t>(idx) * 4, &l->indices);
    take(skin ? nn * 8 : 0, &l->joints);
    take(col ? nn * 4 : 0, &l->colors);
    l->total = at;
    return true;
}

// Makes the four weights non-negative and sum to 1 in float (residual on the largest).
bool renormalise(float *w) {
    double s = 0.0;
    for (int k = 0; k < 4; ++k) {
        if (!std::isfinite(w[k])) return false;
        if (w[k] < 0.0f) w[k] = 0.0f;
        s += w[k];
    }
    if (!(s > 0.0)) return false;
    int big = 0;
    for (int k = 0; k < 4; ++k) {
        w[k] = static_cast<float>(w[k] / s);
        if (w[k] > w[big]) big = k;
    }
    for (int it = 0; it < 3; ++it) {
        const float fs = ((w[0] + w[1]) + w[2]) + w[3];
        if (fs == 1.0f) break;
        w[big] += 1.0f - fs;
    }
    return true;
}

pp_result decode_impl(const void *bytes, size_t size, const pp_draco_decode_desc &desc, pp_draco_mesh *out,
                      pp_diag *diag) {
    if (size == 0)
        return pp_diag_set(diag, PP_ERR_TRUNCATED, nullptr, 0, 0, "Draco mesh: empty stream");
    draco::DecoderBuffer buf;
    buf.Init(static_cast<const char *>(bytes), size);
    auto type = draco::Decoder::GetEncodedGeometryType(&buf);
    if (!type.ok())
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: not a Draco stream (%s)",
                           type.status().error_msg());
    if (type.value() != draco::TRIANGULAR_MESH)
        return pp_diag_set(diag, PP_ERR_UNSUPPORTED, nullptr, 0, 0,
                           "Draco mesh: the stream holds a point cloud, not a triangle mesh");
    draco::Decoder dec;
    auto decoded = dec.DecodeMeshFromBuffer(&buf);
    if (!decoded.ok()) {
        const draco::Status &st = decoded.status();
        const pp_result code =
            st.code() == draco::Status::UNSUPPORTED_VERSION ? PP_ERR_UNSUPPORTED : PP_ERR_CORRUPT;
        return pp_diag_set(diag, code, nullptr, 0, 0, "Draco mesh: cannot decode (%s)", st.error_msg());
    }
    const draco::Mesh &m = *decoded.value();
    const uint32_t n = m.num_points();
    const uint64_t idx64 = static_cast<uint64_t>(m.num_faces()) * 3;
    if (n == 0 || idx64 == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: %u vertices, %llu indices (empty)", n,
                           static_cast<unsigned long long>(idx64));
    if (idx64 > UINT32_MAX)
        return pp_diag_set(diag, PP_ERR_LIMIT, nullptr, 0, 0, "Draco mesh: %llu indices exceed 2^32",
                           static_cast<unsigned long long>(idx64));
    const uint32_t idx = static_cast<uint32_t>(idx64);
    if (desc.expect_vertex_count && desc.expect_vertex_count != n)
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                           "Draco mesh: decodes to %u vertices, the record says %u", n, desc.expect_vertex_count);
    if (desc.expect_index_count && desc.expect_index_count != idx)
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                           "Draco mesh: decodes to %u indices, the record says %u", idx, desc.expect_index_count);

    const draco::PointAttribute *pos = m.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    if (!pos || pos->num_components() != 3)
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: no 3-component POSITION attribute");
    const draco::PointAttribute *nrm = m.GetNamedAttribute(draco::GeometryAttribute::NORMAL);
    const draco::PointAttribute *uv = m.GetNamedAttribute(draco::GeometryAttribute::TEX_COORD);
    const draco::PointAttribute *col = m.GetNamedAttribute(draco::GeometryAttribute::COLOR);
    const draco::PointAttribute *jnt = find_generic(m, "JOINTS_0", false);
    const draco::PointAttribute *wgt = find_generic(m, "WEIGHTS_0", true);
    if (nrm && nrm->num_components() != 3) nrm = nullptr;
    if (uv && uv->num_components() != 2) uv = nullptr;
    if (col && (col->num_components() < 3 || col->num_components() > 4)) col = nullptr;
    if ((jnt == nullptr) != (wgt == nullptr))
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                           "Draco mesh: has %s but no %s", jnt ? "joint indices" : "weights",
                           jnt ? "weights" : "joint indices");
    const bool skin = jnt != nullptr;

    layout l;
    if (!plan(n, idx, nrm != nullptr, uv != nullptr, skin, col != nullptr, &l))
        return pp_diag_set(diag, PP_ERR_LIMIT, nullptr, 0, 0, "Draco mesh: %u vertices is too many", n);
    pp_allocator alloc = pp_allocator_resolve(&desc.allocator);
    uint8_t *block = static_cast<uint8_t *>(alloc.alloc(l.total, 16, alloc.user));
    if (!block)
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "Draco mesh: out of memory for %zu bytes",
                           l.total);
    // From here on, every failure frees the block (unique_ptr with the allocator).
    auto release = [&alloc](uint8_t *p) { alloc.free(p, alloc.user); };
    std::unique_ptr<uint8_t, decltype(release)> guard(block, release);

    pp_mesh mesh;
    std::memset(&mesh, 0, sizeof mesh);
    mesh.vertex_count = n;
    mesh.index_count = idx;
    mesh.texture = -1;
    mesh.rigid_joint = -1;
    mesh.positions = reinterpret_cast<float *>(block + l.positions);
    if (nrm) mesh.normals = reinterpret_cast<float *>(block + l.normals);
    if (uv) mesh.uvs = reinterpret_cast<float *>(block + l.uvs);
    if (skin) {
        mesh.weights = reinterpret_cast<float *>(block + l.weights);
        mesh.joints = reinterpret_cast<uint16_t *>(block + l.joints);
    }
    if (col) mesh.colors = block + l.colors;
    mesh.indices = reinterpret_cast<uint32_t *>(block + l.indices);

    for (uint32_t p = 0; p < n; ++p) {
        float *pp = mesh.positions + static_cast<size_t>(p) * 3;
        if (!read_point(pos, p, 3, pp) || !std::isfinite(pp[0]) || !std::isfinite(pp[1]) || !std::isfinite(pp[2]))
            return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: bad position", p);
        if (nrm) {
            float *nn = mesh.normals + static_cast<size_t>(p) * 3;
            if (!read_point(nrm, p, 3, nn))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: bad normal", p);
            const float len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
            if (!std::isfinite(len))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: normal is not finite",
                                   p);
            if (len > 0.0f)
                for (int k = 0; k < 3; ++k) nn[k] /= len;
        }
        if (uv) {
            float *tt = mesh.uvs + static_cast<size_t>(p) * 2;
            if (!read_point(uv, p, 2, tt) || !std::isfinite(tt[0]) || !std::isfinite(tt[1]))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: bad uv", p);
        }
        if (col) {
            uint8_t *cc = mesh.colors + static_cast<size_t>(p) * 4;
            cc[3] = 255;
            if (!read_point(col, p, col->num_components(), cc))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: bad colour", p);
        }
        if (skin) {
            int32_t j[4];
            if (!read_point(jnt, p, 4, j))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0, "Draco mesh: vertex %u: bad joint indices",
                                   p);
            for (int k = 0; k < 4; ++k) {
                if (j[k] < 0 || j[k] > 65535 || (desc.joint_count && static_cast<uint32_t>(j[k]) >= desc.joint_count))
                    return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                                       "Draco mesh: vertex %u: joint index %d out of range (skeleton has %u joints)",
                                       p, j[k], desc.joint_count);
                mesh.joints[static_cast<size_t>(p) * 4 + k] = static_cast<uint16_t>(j[k]);
            }
            float *ww = mesh.weights + static_cast<size_t>(p) * 4;
            if (!read_point(wgt, p, 4, ww) || !renormalise(ww))
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                                   "Draco mesh: vertex %u: skinning weights are not finite or all zero", p);
        }
    }
    for (uint32_t f = 0; f < m.num_faces(); ++f) {
        const draco::Mesh::Face &face = m.face(draco::FaceIndex(f));
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = face[k].value();
            if (v >= n)
                return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                                   "Draco mesh: triangle %u uses vertex %u of %u", f, v, n);
            mesh.indices[static_cast<size_t>(f) * 3 + k] = v;
        }
    }
    out->mesh = mesh;
    out->attributes = pp_mesh_attributes(&mesh);
    out->block_ = guard.release();
    out->allocator_ = alloc;
    return PP_OK;
}

}  // namespace

extern "C" pp_result pp_draco_decode(const void *bytes, size_t size, const pp_draco_decode_desc *desc_or_null,
                                     pp_draco_mesh *out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_decode: NULL output");
    std::memset(out, 0, sizeof *out);
    if (!bytes && size) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_decode: NULL bytes");
    pp_draco_decode_desc desc;
    std::memset(&desc, 0, sizeof desc);
    if (desc_or_null) desc = *desc_or_null;
    pp_result r;
    try {
        r = decode_impl(bytes, size, desc, out, diag);
    } catch (const std::bad_alloc &) {
        r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "Draco mesh: out of memory while decoding");
    } catch (const std::exception &e) {
        r = pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "Draco mesh: exception while decoding: %s", e.what());
    } catch (...) {
        r = pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "Draco mesh: unknown exception while decoding");
    }
    if (r != PP_OK) std::memset(out, 0, sizeof *out);
    return r;
}

extern "C" pp_result pp_draco_decode_record(const pp_mesh_record *rec, const pp_draco_decode_desc *desc_or_null,
                                            pp_draco_mesh *out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_decode_record: NULL output");
    std::memset(out, 0, sizeof *out);
    if (!rec || !rec->blob)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_decode_record: NULL record/blob");
    if (rec->blob_size > SIZE_MAX)
        return pp_diag_set(diag, PP_ERR_LIMIT, nullptr, 0, 0, "mesh '%s': blob too large", rec->name);
    pp_draco_decode_desc desc;
    std::memset(&desc, 0, sizeof desc);
    if (desc_or_null) desc.allocator = desc_or_null->allocator;
    desc.joint_count = rec->joint_count;
    desc.expect_vertex_count = rec->vertex_count;
    desc.expect_index_count = rec->index_count;
    pp_result r = pp_draco_decode(rec->blob, static_cast<size_t>(rec->blob_size), &desc, out, diag);
    const char *nm = rec->name ? rec->name : "(unnamed)";
    if (r != PP_OK) {
        if (diag) {
            char msg[sizeof diag->message];
            std::snprintf(msg, sizeof msg, "%s", diag->message);
            pp_diag_set(diag, r, nullptr, 0, 0, "mesh '%s': %s", nm, msg);
        }
        return r;
    }
    // The record lists the attributes; the colours flag aside, what decodes must match.
    const uint32_t want = rec->attributes & ~static_cast<uint32_t>(PP_MESH_ATTR_COLORS);
    const uint32_t got = out->attributes & ~static_cast<uint32_t>(PP_MESH_ATTR_COLORS);
    if (want != got) {
        pp_draco_mesh_free(out);
        return pp_diag_set(diag, PP_ERR_CORRUPT, nullptr, 0, 0,
                           "mesh '%s': the record lists attributes 0x%x, the Draco stream has 0x%x", nm, want, got);
    }
    out->mesh.name = rec->name;
    out->mesh.texture = rec->texture;
    out->mesh.rigid_joint = rec->rigid_joint;
    return PP_OK;
}

extern "C" void pp_draco_mesh_free(pp_draco_mesh *mesh) {
    if (!mesh) return;
    if (mesh->block_) mesh->allocator_.free(mesh->block_, mesh->allocator_.user);
    std::memset(mesh, 0, sizeof *mesh);
}
