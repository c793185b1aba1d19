// pp_gltf_write.cc: the C shim over tinygltf's writer (see pp_gltf_write.h).
// Every entry point catches every exception and reports PP_ERR_INTERNAL.
#include "pp_gltf_write.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using json = nlohmann::json;

// The shortest decimal that reads back as the same float: readable JSON, exact values.
double f2d(float f) {
    char buf[40];
    for (int prec = 6; prec <= 9; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, static_cast<double>(f));
        double d = std::strtod(buf, nullptr);
        if (static_cast<float>(d) == f) return d;
    }
    return static_cast<double>(f);
}


tinygltf::Value to_value(const json &j) {
    switch (j.type()) {
    case json::value_t::null: return tinygltf::Value();
    case json::value_t::boolean: return tinygltf::Value(j.get<bool>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return tinygltf::Value(j.get<int>());
    case json::value_t::number_float: return tinygltf::Value(j.get<double>());
    case json::value_t::string: return tinygltf::Value(j.get<std::string>());
    case json::value_t::array: {
        tinygltf::Value::Array a;
        for (const auto &e : j) a.push_back(to_value(e));
        return tinygltf::Value(std::move(a));
    }
    case json::value_t::object: {
        tinygltf::Value::Object o;
        for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = to_value(it.value());
        return tinygltf::Value(std::move(o));
    }
    default: return tinygltf::Value();
    }
}

json from_value(const tinygltf::Value &v) {
    if (v.IsBool()) return json(v.Get<bool>());
    if (v.IsInt()) return json(v.Get<int>());
    if (v.IsNumber()) return json(v.GetNumberAsDouble());
    if (v.IsString()) return json(v.Get<std::string>());
    if (v.IsArray()) {
        json a = json::array();
        for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(from_value(v.Get(static_cast<int>(i))));
        return a;
    }
    if (v.IsObject()) {
        json o = json::object();
        for (const auto &k : v.Keys()) o[k] = from_value(v.Get(k));
        return o;
    }
    return json();
}

struct builder {
    tinygltf::Model model;
    std::vector<unsigned char> &bin() { return model.buffers[0].data; }

    int view(const void *data, size_t bytes, int target) {
        auto &b = bin();
        while (b.size() % 4) b.push_back(0);
        tinygltf::BufferView bv;
        bv.buffer = 0;
        bv.byteOffset = b.size();
        bv.byteLength = bytes;
        bv.target = target;
        const unsigned char *p = static_cast<const unsigned char *>(data);
        b.insert(b.end(), p, p + bytes);
        model.bufferViews.push_back(bv);
        return static_cast<int>(model.bufferViews.size() - 1);
    }

    int accessor(const void *data, size_t count, int comp_type, int type, size_t comp_bytes,
                 int target, bool normalized, bool minmax_float, const char *name) {
        const size_t ncomp = static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type)));
        tinygltf::Accessor a;
        a.bufferView = view(data, count * ncomp * comp_bytes, target);
        a.byteOffset = 0;
        a.componentType = comp_type;
        a.type = type;
        a.count = count;
        a.normalized = normalized;
        if (name) a.name = name;
        if (minmax_float) {
            const float *f = static_cast<const float *>(data);
            a.minValues.assign(ncomp, 0.0);
            a.maxValues.assign(ncomp, 0.0);
            for (size_t c = 0; c < ncomp; ++c) {
                float lo = f[c], hi = f[c];
                for (size_t i = 1; i < count; ++i) {
                    float x = f[i * ncomp + c];
                    if (x < lo) lo = x;
                    if (x > hi) hi = x;
                }
                a.minValues[c] = f2d(lo);
                a.maxValues[c] = f2d(hi);
            }
        }
        model.accessors.push_back(a);
        return static_cast<int>(model.accessors.size() - 1);
    }
};

bool finite_all(const float *f, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!std::isfinite(f[i])) return false;
    return true;
}

pp_result parse_extras(const char *text, const char *what, tinygltf::Value *out, pp_diag *diag) {
    if (!text) return PP_OK;
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "%s: extras is not a JSON object", what);
    *out = to_value(j);
    return PP_OK;
}

pp_result build_model(const pp_gltfw_doc *doc, tinygltf::Model *out, pp_diag *diag) {
    builder b;
    b.model.asset.version = "2.0";
    b.model.asset.generator = doc->generator ? doc->generator : "puppetphone";
    if (pp_result r = parse_extras(doc->asset_extras_json, "asset", &b.model.asset.extras, diag)) return r;
    b.model.buffers.resize(1);

    // Meshes (one primitive each, with its own material).
    for (uint32_t mi = 0; mi < doc->mesh_count; ++mi) {
        const pp_gltfw_mesh &m = doc->meshes[mi];
        const char *mname = m.name ? m.name : "mesh";
        if (!m.positions || !m.indices || m.vertex_count == 0 || m.index_count % 3 != 0)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "mesh '%s': positions, indices and whole triangles are required", mname);
        if (!finite_all(m.positions, m.vertex_count * 3u) ||
            (m.normals && !finite_all(m.normals, m.vertex_count * 3u)) ||
            (m.uvs && !finite_all(m.uvs, m.vertex_count * 2u)) ||
            (m.weights && !finite_all(m.weights, m.vertex_count * 4u)))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "mesh '%s': non-finite vertex attribute", mname);
        for (uint32_t i = 0; i < m.index_count; ++i)
            if (m.indices[i] >= m.vertex_count)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "mesh '%s': index %u out of range", mname, i);
        if ((m.joints == nullptr) != (m.weights == nullptr))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "mesh '%s': joints and weights go together", mname);
        tinygltf::Primitive prim;
        prim.mode = TINYGLTF_MODE_TRIANGLES;
        prim.attributes["POSITION"] = b.accessor(m.positions, m.vertex_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                 TINYGLTF_TYPE_VEC3, 4, TINYGLTF_TARGET_ARRAY_BUFFER, false, true, nullptr);
        if (m.normals)
            prim.attributes["NORMAL"] = b.accessor(m.normals, m.vertex_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                   TINYGLTF_TYPE_VEC3, 4, TINYGLTF_TARGET_ARRAY_BUFFER, false, false, nullptr);
        if (m.uvs)
            prim.attributes["TEXCOORD_0"] = b.accessor(m.uvs, m.vertex_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                       TINYGLTF_TYPE_VEC2, 4, TINYGLTF_TARGET_ARRAY_BUFFER, false, false, nullptr);
        if (m.colors)
            prim.attributes["COLOR_0"] = b.accessor(m.colors, m.vertex_count, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                    TINYGLTF_TYPE_VEC4, 1, TINYGLTF_TARGET_ARRAY_BUFFER, true, false, nullptr);
        if (m.joints) {
            prim.attributes["JOINTS_0"] = b.accessor(m.joints, m.vertex_count, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                                     TINYGLTF_TYPE_VEC4, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false, false, nullptr);
            prim.attributes["WEIGHTS_0"] = b.accessor(m.weights, m.vertex_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                      TINYGLTF_TYPE_VEC4, 4, TINYGLTF_TARGET_ARRAY_BUFFER, false, false, nullptr);
        }
        if (m.vertex_count <= 65535u) {
            std::vector<uint16_t> idx(m.indices, m.indices + m.index_count);
            prim.indices = b.accessor(idx.data(), idx.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                      TINYGLTF_TYPE_SCALAR, 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, false, nullptr);
        } else {
            prim.indices = b.accessor(m.indices, m.index_count, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                      TINYGLTF_TYPE_SCALAR, 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, false, nullptr);
        }
        tinygltf::Material mat;
        mat.name = m.material_name ? m.material_name : mname;
        mat.pbrMetallicRoughness.baseColorFactor = {f2d(m.base_color[0]), f2d(m.base_color[1]), f2d(m.base_color[2]), f2d(m.base_color[3])};
        mat.pbrMetallicRoughness.metallicFactor = f2d(m.metallic);
        mat.pbrMetallicRoughness.roughnessFactor = f2d(m.roughness);
        b.model.materials.push_back(mat);
        prim.material = static_cast<int>(b.model.materials.size() - 1);
        tinygltf::Mesh mesh;
        mesh.name = mname;
        mesh.primitives.push_back(prim);
        b.model.meshes.push_back(mesh);
    }

    // Skins.
    for (uint32_t si = 0; si < doc->skin_count; ++si) {
        const pp_gltfw_skin &s = doc->skins[si];
        tinygltf::Skin skin;
        if (s.name) skin.name = s.name;
        for (uint32_t j = 0; j < s.joint_count; ++j) {
            if (s.joint_nodes[j] >= doc->node_count)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "skin %u: joint node out of range", si);
            skin.joints.push_back(static_cast<int>(s.joint_nodes[j]));
        }
        if (s.inverse_bind) {
            if (!finite_all(s.inverse_bind, s.joint_count * 16u))
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "skin %u: non-finite inverse bind", si);
            skin.inverseBindMatrices = b.accessor(s.inverse_bind, s.joint_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                  TINYGLTF_TYPE_MAT4, 4, 0, false, false, nullptr);
        }
        skin.skeleton = s.skeleton_node;
        b.model.skins.push_back(skin);
    }

    // Animations: one input accessor per distinct times pointer.
    for (uint32_t ai = 0; ai < doc->animation_count; ++ai) {
        const pp_gltfw_animation &an = doc->animations[ai];
        tinygltf::Animation anim;
        if (an.name) anim.name = an.name;
        if (pp_result r = parse_extras(an.extras_json, an.name ? an.name : "animation", &anim.extras, diag)) return r;
        std::map<const float *, int> inputs;
        for (uint32_t ci = 0; ci < an.channel_count; ++ci) {
            const pp_gltfw_channel &c = an.channels[ci];
            const size_t nc = c.path == PP_GLTFW_ROTATION ? 4u : 3u;
            if (c.node >= doc->node_count || c.key_count == 0 || !c.times || !c.values ||
                !finite_all(c.times, c.key_count) || !finite_all(c.values, c.key_count * nc))
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "animation '%s' channel %u: bad node, keys or values", anim.name.c_str(), ci);
            for (uint32_t k = 1; k < c.key_count; ++k)
                if (!(c.times[k] > c.times[k - 1]))
                    return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                       "animation '%s' channel %u: key times not increasing", anim.name.c_str(), ci);
            auto it = inputs.find(c.times);
            int in;
            if (it == inputs.end()) {
                in = b.accessor(c.times, c.key_count, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 4, 0,
                                false, true, nullptr);
                inputs[c.times] = in;
            } else {
                in = it->second;
                if (b.model.accessors[static_cast<size_t>(in)].count != c.key_count)
                    return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                       "animation '%s': shared times with different key counts", anim.name.c_str());
            }
            const int outp = b.accessor(c.values, c.key_count, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                        nc == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 4, 0, false, false, nullptr);
            tinygltf::AnimationSampler smp;
            smp.input = in;
            smp.output = outp;
            smp.interpolation = "LINEAR";
            anim.samplers.push_back(smp);
            tinygltf::AnimationChannel ch;
            ch.sampler = static_cast<int>(anim.samplers.size() - 1);
            ch.target_node = static_cast<int>(c.node);
            ch.target_path = c.path == PP_GLTFW_TRANSLATION ? "translation" : c.path == PP_GLTFW_ROTATION ? "rotation" : "scale";
            anim.channels.push_back(ch);
        }
        b.model.animations.push_back(anim);
    }

    // Nodes and the scene.
    tinygltf::Scene scene;
    scene.name = "scene";
    b.model.nodes.resize(doc->node_count);
    for (uint32_t ni = 0; ni < doc->node_count; ++ni) {
        const pp_gltfw_node &n = doc->nodes[ni];
        tinygltf::Node &node = b.model.nodes[ni];
        if (n.name) node.name = n.name;
        if (!finite_all(n.translation, 3) || !finite_all(n.rotation, 4) || !finite_all(n.scale, 3))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "node '%s': non-finite TRS", node.name.c_str());
        if (n.translation[0] != 0.0f || n.translation[1] != 0.0f || n.translation[2] != 0.0f)
            node.translation = {f2d(n.translation[0]), f2d(n.translation[1]), f2d(n.translation[2])};
        if (n.rotation[0] != 0.0f || n.rotation[1] != 0.0f || n.rotation[2] != 0.0f || n.rotation[3] != 1.0f)
            node.rotation = {f2d(n.rotation[0]), f2d(n.rotation[1]), f2d(n.rotation[2]), f2d(n.rotation[3])};
        if (n.scale[0] != 1.0f || n.scale[1] != 1.0f || n.scale[2] != 1.0f)
            node.scale = {f2d(n.scale[0]), f2d(n.scale[1]), f2d(n.scale[2])};
        if (n.mesh >= 0 && static_cast<uint32_t>(n.mesh) >= doc->mesh_count)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "node '%s': mesh out of range", node.name.c_str());
        if (n.skin >= 0 && static_cast<uint32_t>(n.skin) >= doc->skin_count)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "node '%s': skin out of range", node.name.c_str());
        node.mesh = n.mesh;
        node.skin = n.skin;
        if (n.parent < 0) {
            scene.nodes.push_back(static_cast<int>(ni));
        } else {
            if (static_cast<uint32_t>(n.parent) >= ni)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "node '%s': parent must come before the child", node.name.c_str());
            b.model.nodes[static_cast<size_t>(n.parent)].children.push_back(static_cast<int>(ni));
        }
    }
    b.model.scenes.push_back(scene);
    b.model.defaultScene = 0;
    if (b.model.buffers[0].data.empty()) b.model.buffers.clear();
    while (!b.model.buffers.empty() && b.model.buffers[0].data.size() % 4) b.model.buffers[0].data.push_back(0);
    *out = std::move(b.model);
    return PP_OK;
}

}  // namespace

extern "C" pp_result pp_gltf_encode_glb(const pp_gltfw_doc *doc, uint8_t **out_bytes, size_t *out_size,
                                        pp_diag *diag) {
    try {
        *out_bytes = nullptr;
        *out_size = 0;
        tinygltf::Model model;
        if (pp_result r = build_model(doc, &model, diag)) return r;
        tinygltf::TinyGLTF gltf;
        std::ostringstream os(std::ios::binary);
        if (!gltf.WriteGltfSceneToStream(&model, os, false, true))
            return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "tinygltf could not serialise the model");
        const std::string s = os.str();
        uint8_t *bytes = static_cast<uint8_t *>(std::malloc(s.size() ? s.size() : 1));
        if (!bytes) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "out of memory (%zu bytes)", s.size());
        std::memcpy(bytes, s.data(), s.size());
        *out_bytes = bytes;
        *out_size = s.size();
        return PP_OK;
    } catch (const std::bad_alloc &) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "out of memory writing glTF");
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "glTF writer: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "glTF writer: unknown exception");
    }
}

extern "C" pp_result pp_gltf_write_glb(const char *path, const pp_gltfw_doc *doc, pp_diag *diag) {
    uint8_t *bytes = nullptr;
    size_t size = 0;
    pp_result r = pp_gltf_encode_glb(doc, &bytes, &size, diag);
    if (r) return r;
    try {
        std::string tmp = std::string(path) + ".tmp";
        FILE *f = std::fopen(tmp.c_str(), "wb");
        if (!f) {
            std::free(bytes);
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot open '%s' for writing", tmp.c_str());
        }
        bool ok = std::fwrite(bytes, 1, size, f) == size;
        ok = (std::fclose(f) == 0) && ok;
        std::free(bytes);
        if (!ok) {
            std::remove(tmp.c_str());
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "write failed (disk full?)");
        }
        if (std::rename(tmp.c_str(), path) != 0) {
            std::remove(tmp.c_str());
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot rename the temporary file into place");
        }
        return PP_OK;
    } catch (...) {
        std::free(bytes);
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "exception while writing");
    }
}

extern "C" pp_result pp_gltfw_read_animation_extras(const char *path, const char *name, char *out, size_t out_size,
                                                   pp_diag *diag) {
    try {
        if (out_size) out[0] = '\0';
        tinygltf::Model model;
        tinygltf::TinyGLTF gltf;
        std::string err, warn;
        const size_t n = std::strlen(path);
        const bool glb = n >= 4 && std::strcmp(path + n - 4, ".glb") == 0;
        bool ok = glb ? gltf.LoadBinaryFromFile(&model, &err, &warn, path)
                      : gltf.LoadASCIIFromFile(&model, &err, &warn, path);
        if (!ok) return pp_diag_set(diag, PP_ERR_PARSE, path, 0, 0, "not a readable glTF: %s", err.c_str());
        for (const auto &a : model.animations) {
            if (a.name != name) continue;
            json j = a.extras.Type() == tinygltf::NULL_TYPE ? json::object() : from_value(a.extras);
            std::string s = j.dump();
            if (s.size() + 1 > out_size)
                return pp_diag_set(diag, PP_ERR_LIMIT, path, 0, 0, "extras of '%s' need %zu bytes", name, s.size() + 1);
            std::memcpy(out, s.c_str(), s.size() + 1);
            return PP_OK;
        }
        return pp_diag_set(diag, PP_ERR_NOT_FOUND, path, 0, 0, "no animation called '%s'", name);
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader: unknown exception");
    }
}

extern "C" pp_result pp_gltfw_read_colors(const char *path, uint32_t mesh_index, uint8_t **out_rgba,
                                          uint32_t *out_count, pp_diag *diag) {
    *out_rgba = nullptr;
    *out_count = 0;
    try {
        tinygltf::Model model;
        tinygltf::TinyGLTF gltf;
        std::string err, warn;
        const size_t n = std::strlen(path);
        const bool glb = n >= 4 && std::strcmp(path + n - 4, ".glb") == 0;
        bool ok = glb ? gltf.LoadBinaryFromFile(&model, &err, &warn, path)
                      : gltf.LoadASCIIFromFile(&model, &err, &warn, path);
        if (!ok) return pp_diag_set(diag, PP_ERR_PARSE, path, 0, 0, "not a readable glTF: %s", err.c_str());
        if (mesh_index >= model.meshes.size() || model.meshes[mesh_index].primitives.empty())
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, path, 0, 0, "no mesh %u", mesh_index);
        const auto &prim = model.meshes[mesh_index].primitives[0];
        auto it = prim.attributes.find("COLOR_0");
        if (it == prim.attributes.end()) return pp_diag_set(diag, PP_ERR_NOT_FOUND, path, 0, 0, "mesh %u has no COLOR_0", mesh_index);
        if (it->second < 0 || static_cast<size_t>(it->second) >= model.accessors.size())
            return pp_diag_set(diag, PP_ERR_CORRUPT, path, 0, 0, "COLOR_0 accessor out of range");
        const tinygltf::Accessor &acc = model.accessors[static_cast<size_t>(it->second)];
        if (acc.bufferView < 0 || static_cast<size_t>(acc.bufferView) >= model.bufferViews.size() || acc.sparse.isSparse)
            return pp_diag_set(diag, PP_ERR_UNSUPPORTED, path, 0, 0, "COLOR_0 without a plain buffer view");
        const tinygltf::BufferView &bv = model.bufferViews[static_cast<size_t>(acc.bufferView)];
        if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size())
            return pp_diag_set(diag, PP_ERR_CORRUPT, path, 0, 0, "COLOR_0 buffer out of range");
        const auto &buf = model.buffers[static_cast<size_t>(bv.buffer)].data;
        const int nc = acc.type == TINYGLTF_TYPE_VEC4 ? 4 : acc.type == TINYGLTF_TYPE_VEC3 ? 3 : 0;
        const int cs = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ? 4
                       : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                       : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : 0;
        if (!nc || !cs) return pp_diag_set(diag, PP_ERR_UNSUPPORTED, path, 0, 0, "COLOR_0 of an unknown type");
        const size_t stride = bv.byteStride ? bv.byteStride : static_cast<size_t>(nc * cs);
        const size_t begin = bv.byteOffset + acc.byteOffset;
        if (acc.count == 0 || begin > buf.size() || (acc.count - 1) * stride + static_cast<size_t>(nc * cs) > buf.size() - begin ||
            acc.count > 0xffffffffu)
            return pp_diag_set(diag, PP_ERR_CORRUPT, path, 0, 0, "COLOR_0 runs past its buffer");
        uint8_t *rgba = static_cast<uint8_t *>(std::malloc(acc.count * 4));
        if (!rgba) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
        for (size_t i = 0; i < acc.count; ++i) {
            const unsigned char *p = buf.data() + begin + i * stride;
            for (int k = 0; k < 4; ++k) {
                float v = 1.0f;
                if (k < nc) {
                    if (cs == 4) {
                        std::memcpy(&v, p + k * 4, 4);
                    } else if (cs == 2) {
                        uint16_t u;
                        std::memcpy(&u, p + k * 2, 2);
                        v = static_cast<float>(u) / 65535.0f;
                    } else {
                        v = static_cast<float>(p[k]) / 255.0f;
                    }
                }
                if (!(v >= 0.0f)) v = 0.0f;
                if (v > 1.0f) v = 1.0f;
                rgba[i * 4 + static_cast<size_t>(k)] = static_cast<uint8_t>(v * 255.0f + 0.5f);
            }
        }
        *out_rgba = rgba;
        *out_count = static_cast<uint32_t>(acc.count);
        return PP_OK;
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "glTF reader: unknown exception");
    }
}
