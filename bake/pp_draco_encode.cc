// pp_draco_encode.cc: the C shim over Draco's encoder (see pp_draco_encode.h).
// Every Draco call happens inside one try block; nothing C++ crosses the C boundary.
#include "pp_draco_encode.h"

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace {

// Adds an attribute with one value per point (identity mapping) and fills it.
template <typename T>
int add_attribute(draco::Mesh &dm, draco::GeometryAttribute::Type type, int components, draco::DataType dt,
                  bool normalized, const T *values, uint32_t n) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, static_cast<uint8_t>(components), dt, normalized,
            static_cast<int64_t>(sizeof(T)) * components, 0);
    const int id = dm.AddAttribute(ga, true, n);
    if (id < 0) return -1;
    draco::PointAttribute *pa = dm.attribute(id);
    for (uint32_t i = 0; i < n; ++i)
        pa->SetAttributeValue(draco::AttributeValueIndex(i), values + static_cast<size_t>(i) * components);
    return id;
}

void tag(draco::Mesh &dm, int att_id, const char *name) {
    std::unique_ptr<draco::AttributeMetadata> md(new draco::AttributeMetadata());
    md->AddEntryString("name", name);
    dm.AddAttributeMetadata(att_id, std::move(md));
}

int bits_or(uint8_t bits, int def) { return bits ? static_cast<int>(bits) : def; }

pp_result encode_impl(const pp_mesh *mesh, uint32_t joint_count, const pp_draco_encode_desc &desc,
                      pp_draco_blob *out, pp_diag *diag) {
    const char *nm = mesh->name ? mesh->name : "(unnamed)";
    if (desc.compression_level < 0 || desc.compression_level > 10)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "Draco encode of mesh '%s': compression_level %d not in 0..10", nm, desc.compression_level);
    const pp_mesh_quantization &q = desc.quantization;
    if (q.position_bits > 30 || q.normal_bits > 30 || q.uv_bits > 30 || q.weight_bits > 30 ||
        q.normal_bits == 1)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "Draco encode of mesh '%s': quantisation bits must be 1..30 (normals 2..30), 0 = default",
                           nm);
    // Weights only need to be non-negative with a positive sum: the decoder renormalises.
    if (pp_mesh_validate(mesh, joint_count, 0.0f, diag) != PP_OK) {
        if (diag) diag->code = PP_ERR_INVALID_ARGUMENT;
        return PP_ERR_INVALID_ARGUMENT;
    }
    const uint32_t n = mesh->vertex_count;
    if (mesh->weights) {
        for (uint32_t v = 0; v < n; ++v) {
            const float *w = mesh->weights + static_cast<size_t>(v) * 4;
            if (!(w[0] + w[1] + w[2] + w[3] > 0.0f))
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "Draco encode of mesh '%s': vertex %u has all skinning weights 0", nm, v);
        }
    }

    draco::Mesh dm;
    dm.set_num_points(n);
    const int pos_id = add_attribute(dm, draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, false,
                                     mesh->positions, n);
    int nrm_id = -1, uv_id = -1, col_id = -1, jnt_id = -1, wgt_id = -1;
    if (mesh->normals)
        nrm_id = add_attribute(dm, draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, false, mesh->normals, n);
    if (mesh->uvs)
        uv_id = add_attribute(dm, draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32, false, mesh->uvs, n);
    if (mesh->colors)
        col_id = add_attribute(dm, draco::GeometryAttribute::COLOR, 4, draco::DT_UINT8, true, mesh->colors, n);
    if (mesh->joints && mesh->weights) {
        jnt_id = add_attribute(dm, draco::GeometryAttribute::GENERIC, 4, draco::DT_UINT16, false, mesh->joints, n);
        wgt_id = add_attribute(dm, draco::GeometryAttribute::GENERIC, 4, draco::DT_FLOAT32, false, mesh->weights, n);
    }
    if (pos_id < 0 || (mesh->normals && nrm_id < 0) || (mesh->uvs && uv_id < 0) || (mesh->colors && col_id < 0) ||
        (mesh->joints && (jnt_id < 0 || wgt_id < 0)))
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0,
                           "Draco encode of mesh '%s': could not add an attribute", nm);
    if (jnt_id >= 0) {
        tag(dm, jnt_id, "JOINTS_0");
        tag(dm, wgt_id, "WEIGHTS_0");
    }

    // Faces; degenerate ones (a repeated index) carry no area and Draco drops them anyway.
    const uint32_t tri_count = mesh->index_count / 3;
    uint32_t kept = 0;
    for (uint32_t t = 0; t < tri_count; ++t) {
        const uint32_t *ix = mesh->indices + static_cast<size_t>(t) * 3;
        if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) continue;
        ++kept;
    }
    if (kept == 0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "Draco encode of mesh '%s': every triangle is degenerate", nm);
    dm.SetNumFaces(kept);
    uint32_t f = 0;
    for (uint32_t t = 0; t < tri_count; ++t) {
        const uint32_t *ix = mesh->indices + static_cast<size_t>(t) * 3;
        if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) continue;
        draco::Mesh::Face face = {{draco::PointIndex(ix[0]), draco::PointIndex(ix[1]), draco::PointIndex(ix[2])}};
        dm.SetFace(draco::FaceIndex(f++), face);
    }
    if (!desc.sequential) {
        // Merge equal values and equal points: edgebreaker then sees the real
        // connectivity across UV seams, and the stream shrinks.
        dm.DeduplicateAttributeValues();
        dm.DeduplicatePointIds();
    }

    pp_mesh_quantization used = {};
    used.position_bits = static_cast<uint8_t>(bits_or(q.position_bits, PP_DRACO_DEFAULT_POSITION_BITS));
    if (nrm_id >= 0) used.normal_bits = static_cast<uint8_t>(bits_or(q.normal_bits, PP_DRACO_DEFAULT_NORMAL_BITS));
    if (uv_id >= 0) used.uv_bits = static_cast<uint8_t>(bits_or(q.uv_bits, PP_DRACO_DEFAULT_UV_BITS));
    if (wgt_id >= 0) used.weight_bits = static_cast<uint8_t>(bits_or(q.weight_bits, PP_DRACO_DEFAULT_WEIGHT_BITS));

    draco::ExpertEncoder enc(dm);
    // Attribute ids survive deduplication (only values and point maps change).
    enc.SetAttributeQuantization(pos_id, used.position_bits);
    if (nrm_id >= 0) enc.SetAttributeQuantization(nrm_id, used.normal_bits);
    if (uv_id >= 0) enc.SetAttributeQuantization(uv_id, used.uv_bits);
    if (wgt_id >= 0) enc.SetAttributeQuantization(wgt_id, used.weight_bits);
    const int level = desc.compression_level ? desc.compression_level : 7;
    enc.SetSpeedOptions(10 - level, 10 - level);
    enc.SetEncodingMethod(desc.sequential ? draco::MESH_SEQUENTIAL_ENCODING : draco::MESH_EDGEBREAKER_ENCODING);
    draco::EncoderBuffer buffer;
    const draco::Status st = enc.EncodeToBuffer(&buffer);
    if (!st.ok())
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "Draco encode of mesh '%s' failed: %s", nm,
                           st.error_msg());

    // Decode once: the counts the runtime will see (edgebreaker may split or merge
    // vertices), and a check that what we store really decodes.
    draco::DecoderBuffer in;
    in.Init(buffer.data(), buffer.size());
    draco::Decoder dec;
    auto decoded = dec.DecodeMeshFromBuffer(&in);
    if (!decoded.ok())
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0,
                           "Draco encode of mesh '%s': the encoded stream does not decode: %s", nm,
                           decoded.status().error_msg());
    const draco::Mesh &check = *decoded.value();
    const uint64_t idx = static_cast<uint64_t>(check.num_faces()) * 3;
    if (idx > UINT32_MAX)
        return pp_diag_set(diag, PP_ERR_LIMIT, nullptr, 0, 0, "Draco encode of mesh '%s': too many triangles", nm);

    const pp_allocator alloc = pp_allocator_resolve(&desc.allocator);
    uint8_t *bytes = static_cast<uint8_t *>(alloc.alloc(buffer.size(), 16, alloc.user));
    if (!bytes)
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0,
                           "Draco encode of mesh '%s': out of memory for %zu bytes", nm, buffer.size());
    std::memcpy(bytes, buffer.data(), buffer.size());
    out->bytes = bytes;
    out->size = buffer.size();
    out->vertex_count = check.num_points();
    out->index_count = static_cast<uint32_t>(idx);
    out->attributes = pp_mesh_attributes(mesh);
    out->quantization = used;
    pp_mesh_bounds(mesh, &out->bounds_min, &out->bounds_max);
    out->allocator_ = alloc;
    return PP_OK;
}

}  // namespace

extern "C" pp_result pp_draco_encode(const pp_mesh *mesh, uint32_t joint_count,
                                     const pp_draco_encode_desc *desc_or_null, pp_draco_blob *out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_encode: NULL output");
    std::memset(out, 0, sizeof *out);
    if (!mesh) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_draco_encode: NULL mesh");
    pp_draco_encode_desc desc = {};
    if (desc_or_null) desc = *desc_or_null;
    try {
        return encode_impl(mesh, joint_count, desc, out, diag);
    } catch (const std::bad_alloc &) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "Draco encode: out of memory");
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "Draco encode: exception: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "Draco encode: unknown exception");
    }
}

extern "C" void pp_draco_blob_free(pp_draco_blob *blob) {
    if (!blob) return;
    if (blob->bytes) blob->allocator_.free(blob->bytes, blob->allocator_.user);
    std::memset(blob, 0, sizeof *blob);
}

extern "C" pp_mesh_record pp_draco_blob_record(const pp_draco_blob *blob, const char *name, uint32_t joint_count) {
    pp_mesh_record r;
    std::memset(&r, 0, sizeof r);
    r.name = name;
    r.vertex_count = blob->vertex_count;
    r.index_count = blob->index_count;
    r.joint_count = joint_count;
    r.attributes = blob->attributes;
    r.texture = -1;
    r.material = -1;
    r.rigid_joint = -1;
    r.lod_level = 0;
    r.quantization = blob->quantization;
    r.bounds_min = blob->bounds_min;
    r.bounds_max = blob->bounds_max;
    r.blob = blob->bytes;
    r.blob_size = blob->size;
    return r;
}
