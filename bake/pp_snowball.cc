// pp_snowball.cc: OpenSubdiv Catmull-Clark snowballs (see pp_snowball.h). The C shim
// over OpenSubdiv's Far API; every exception is caught at the C boundary.
#include "pp_snowball.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace {

using namespace OpenSubdiv;

// Primvar types for PrimvarRefiner (Clear + AddWithWeight).
struct vtx {
    double p[3];
    void Clear(void * = nullptr) { p[0] = p[1] = p[2] = 0.0; }
    void AddWithWeight(const vtx &s, float w) {
        for (int k = 0; k < 3; ++k) p[k] += static_cast<double>(w) * s.p[k];
    }
};
struct fuv {
    double t[2];
    void Clear(void * = nullptr) { t[0] = t[1] = 0.0; }
    void AddWithWeight(const fuv &s, float w) {
        t[0] += static_cast<double>(w) * s.t[0];
        t[1] += static_cast<double>(w) * s.t[1];
    }
};

const float k_cube_positions[8 * 3] = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                       -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1};
// Counter-clockwise seen from outside: -z, +z, -x, +x, -y, +y.
const uint32_t k_cube_quads[6 * 4] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 4, 7, 3, 1, 2, 6, 5, 0, 1, 5, 4, 3, 7, 6, 2};

pp_result check_cage(const float *pos, uint32_t nv, const uint32_t *quads, uint32_t nq, pp_diag *diag) {
    if (nv < 4 || nq < 2 || !pos || !quads)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "snowball cage: %u vertices and %u quads is not a closed surface", nv, nq);
    for (uint32_t v = 0; v < nv; ++v) {
        const float *p = pos + static_cast<size_t>(v) * 3;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "snowball cage: vertex %u is not finite", v);
        if (p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "snowball cage: vertex %u is at the centre and cannot be projected", v);
    }
    // Closed and consistently oriented: each directed edge once, its reverse once.
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (uint32_t f = 0; f < nq; ++f) {
        for (int k = 0; k < 4; ++k) {
            const uint32_t a = quads[f * 4 + k], b = quads[f * 4 + (k + 1) % 4];
            if (a >= nv || b >= nv)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "snowball cage: quad %u uses vertex %u of %u", f, a >= nv ? a : b, nv);
            if (a == b)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "snowball cage: quad %u repeats vertex %u", f, a);
            if (++directed[std::make_pair(a, b)] > 1)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "snowball cage: edge %u-%u used twice in the same direction (quad %u): "
                                   "faces are not consistently oriented",
                                   a, b, f);
        }
    }
    for (const auto &e : directed)
        if (directed.find(std::make_pair(e.first.second, e.first.first)) == directed.end())
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "snowball cage: edge %u-%u has only one face: the cage is not closed", e.first.first,
                               e.first.second);
    return PP_OK;
}

struct lod_data {
    std::vector<float> pos, nrm, uv;
    std::vector<uint32_t> idx;
    uint32_t welded = 0;
};

double dist2(const float *a, const float *b) {
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

void build_level(const Far::TopologyLevel &lvl, const vtx *verts, const fuv *uvs, double radius, lod_data *out) {
    const int nfv = lvl.GetNumFVarValues(0);
    std::vector<int> fv_to_v(static_cast<size_t>(nfv), -1);
    for (int f = 0; f < lvl.GetNumFaces(); ++f) {
        Far::ConstIndexArray fvs = lvl.GetFaceVertices(f), fvv = lvl.GetFaceFVarValues(f, 0);
        for (int k = 0; k < fvs.size(); ++k) fv_to_v[static_cast<size_t>(fvv[k])] = fvs[k];
    }
    out->pos.resize(static_cast<size_t>(nfv) * 3);
    out->nrm.resize(static_cast<size_t>(nfv) * 3);
    out->uv.resize(static_cast<size_t>(nfv) * 2);
    for (int i = 0; i < nfv; ++i) {
        const vtx &v = verts[fv_to_v[static_cast<size_t>(i)]];
        const double len = std::sqrt(v.p[0] * v.p[0] + v.p[1] * v.p[1] + v.p[2] * v.p[2]);
        for (int k = 0; k < 3; ++k) {
            out->nrm[static_cast<size_t>(i) * 3 + k] = static_cast<float>(v.p[k] / len);
            out->pos[static_cast<size_t>(i) * 3 + k] = static_cast<float>(v.p[k] / len * radius);
        }
        out->uv[static_cast<size_t>(i) * 2 + 0] = static_cast<float>(uvs[i].t[0]);
        out->uv[static_cast<size_t>(i) * 2 + 1] = static_cast<float>(uvs[i].t[1]);
    }
    out->idx.clear();
    out->idx.reserve(static_cast<size_t>(lvl.GetNumFaces()) * 6);
    for (int f = 0; f < lvl.GetNumFaces(); ++f) {
        Far::ConstIndexArray q = lvl.GetFaceFVarValues(f, 0);
        const uint32_t a = static_cast<uint32_t>(q[0]), b = static_cast<uint32_t>(q[1]),
                       c = static_cast<uint32_t>(q[2]), d = static_cast<uint32_t>(q[3]);
        const float *P = out->pos.data();
        if (dist2(P + a * 3, P + c * 3) <= dist2(P + b * 3, P + d * 3)) {
            const uint32_t t[6] = {a, b, c, a, c, d};
            out->idx.insert(out->idx.end(), t, t + 6);
        } else {
            const uint32_t t[6] = {a, b, d, b, c, d};
            out->idx.insert(out->idx.end(), t, t + 6);
        }
    }
    out->welded = static_cast<uint32_t>(lvl.GetNumVertices());
}

void free_lods(pp_snowball *s) {
    for (uint32_t k = 0; k < PP_SNOWBALL_MAX_LODS; ++k) {
        pp_draco_blob_free(&s->lods[k].draco);
        if (s->lods[k].block_) s->allocator_.free(s->lods[k].block_, s->allocator_.user);
        s->lods[k].block_ = nullptr;
    }
}

pp_result create_impl(const pp_snowball_desc &d, pp_snowball *s, pp_diag *diag) {
    const double radius = d.radius == 0.0f ? 1.0 : static_cast<double>(d.radius);
    if (!std::isfinite(radius) || radius <= 0.0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "snowball: radius %g must be > 0",
                           radius);
    const uint32_t lods = d.lod_count ? d.lod_count : 4;
    const uint32_t coarsest = d.coarsest_level ? d.coarsest_level : 1;
    if (lods > PP_SNOWBALL_MAX_LODS || coarsest + lods - 1 > PP_SNOWBALL_MAX_LEVEL)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "snowball: %u LODs from level %u exceed %u LODs / level %u", lods, coarsest,
                           PP_SNOWBALL_MAX_LODS, PP_SNOWBALL_MAX_LEVEL);
    const float *cpos = d.cage_positions ? d.cage_positions : k_cube_positions;
    const uint32_t *cq = d.cage_positions ? d.cage_quads : k_cube_quads;
    const uint32_t nv = d.cage_positions ? d.cage_vertex_count : 8;
    const uint32_t nq = d.cage_positions ? d.cage_quad_count : 6;
    pp_result r = check_cage(cpos, nv, cq, nq, diag);
    if (r != PP_OK) return r;
    const int finest = static_cast<int>(coarsest + lods - 1);

    // Topology: the cage, plus one face-varying UV channel with a value per face corner.
    std::vector<int> verts_per_face(nq, 4), vert_idx(static_cast<size_t>(nq) * 4), fvar_idx(static_cast<size_t>(nq) * 4);
    for (size_t i = 0; i < vert_idx.size(); ++i) {
        vert_idx[i] = static_cast<int>(cq[i]);
        fvar_idx[i] = static_cast<int>(i);
    }
    Far::TopologyDescriptor td;
    td.numVertices = static_cast<int>(nv);
    td.numFaces = static_cast<int>(nq);
    td.numVertsPerFace = verts_per_face.data();
    td.vertIndicesPerFace = vert_idx.data();
    Far::TopologyDescriptor::FVarChannel ch;
    ch.numValues = static_cast<int>(nq * 4);
    ch.valueIndices = fvar_idx.data();
    td.numFVarChannels = 1;
    td.fvarChannels = &ch;
    Sdc::Options so;
    so.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    so.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_ALL);  // charts stay square
    using factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(factory::Create(td, factory::Options(Sdc::SCHEME_CATMARK, so)));
    if (!refiner)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "snowball: OpenSubdiv rejected the cage topology");
    Far::TopologyRefiner::UniformOptions uo(finest);
    uo.fullTopologyInLastLevel = true;
    refiner->RefineUniform(uo);

    // Primvars for all levels, level after level.
    std::vector<vtx> vbuf(static_cast<size_t>(refiner->GetNumVerticesTotal()));
    std::vector<fuv> ubuf(static_cast<size_t>(refiner->GetNumFVarValuesTotal(0)));
    for (uint32_t v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) vbuf[v].p[k] = cpos[v * 3 + static_cast<uint32_t>(k)];
    const uint32_t cols = static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(nq))));
    const uint32_t rows = (nq + cols - 1) / cols;
    const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (uint32_t f = 0; f < nq; ++f)
        for (int k = 0; k < 4; ++k) {
            ubuf[f * 4 + static_cast<uint32_t>(k)].t[0] = ((f % cols) + corner[k][0]) / cols;
            ubuf[f * 4 + static_cast<uint32_t>(k)].t[1] = ((f / cols) + corner[k][1]) / rows;
        }
    std::vector<size_t> voff(static_cast<size_t>(finest) + 1), uoff(static_cast<size_t>(finest) + 1);
    Far::PrimvarRefiner primvar(*refiner);
    for (int l = 1; l <= finest; ++l) {
        voff[l] = voff[l - 1] + static_cast<size_t>(refiner->GetLevel(l - 1).GetNumVertices());
        uoff[l] = uoff[l - 1] + static_cast<size_t>(refiner->GetLevel(l - 1).GetNumFVarValues(0));
        vtx *vsrc = vbuf.data() + voff[l - 1], *vdst = vbuf.data() + voff[l];
        fuv *usrc = ubuf.data() + uoff[l - 1], *udst = ubuf.data() + uoff[l];
        primvar.Interpolate(l, vsrc, vdst);
        primvar.InterpolateFaceVarying(l, usrc, udst, 0);
    }

    s->lod_count = lods;
    s->radius = static_cast<float>(radius);
    for (uint32_t k = 0; k < lods; ++k) {
        const int level = finest - static_cast<int>(k);
        lod_data ld;
        build_level(refiner->GetLevel(level), vbuf.data() + voff[static_cast<size_t>(level)],
                    ubuf.data() + uoff[static_cast<size_t>(level)], radius, &ld);
        const size_t n = ld.pos.size() / 3;
        const size_t bytes = n * 12 + n * 12 + n * 8 + ld.idx.size() * 4;
        uint8_t *block = static_cast<uint8_t *>(s->allocator_.alloc(bytes, 16, s->allocator_.user));
        if (!block)
            return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "snowball: out of memory (LOD %u)", k);
        pp_snowball_lod &out = s->lods[k];
        out.block_ = block;
        out.level = static_cast<uint32_t>(level);
        out.welded_vertex_count = ld.welded;
        pp_mesh &m = out.mesh;
        std::memset(&m, 0, sizeof m);
        m.name = "snowball";
        m.vertex_count = static_cast<uint32_t>(n);
        m.index_count = static_cast<uint32_t>(ld.idx.size());
        m.positions = reinterpret_cast<float *>(block);
        m.normals = reinterpret_cast<float *>(block + n * 12);
        m.uvs = reinterpret_cast<float *>(block + n * 24);
        m.indices = reinterpret_cast<uint32_t *>(block + n * 32);
        m.texture = -1;
        m.rigid_joint = -1;
        std::memcpy(m.positions, ld.pos.data(), n * 12);
        std::memcpy(m.normals, ld.nrm.data(), n * 12);
        std::memcpy(m.uvs, ld.uv.data(), n * 8);
        std::memcpy(m.indices, ld.idx.data(), ld.idx.size() * 4);
        if (!d.skip_draco) {
            r = pp_draco_encode(&m, 0, &d.draco, &out.draco, diag);
            if (r != PP_OK) return r;
        }
    }
    return PP_OK;
}

}  // namespace

extern "C" pp_result pp_snowball_create(const pp_snowball_desc *desc_or_null, pp_snowball **out, pp_diag *diag) {
    if (!out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "pp_snowball_create: NULL output");
    *out = nullptr;
    pp_snowball_desc d;
    std::memset(&d, 0, sizeof d);
    if (desc_or_null) d = *desc_or_null;
    const pp_allocator alloc = pp_allocator_resolve(&d.allocator);
    pp_snowball *s = static_cast<pp_snowball *>(alloc.alloc(sizeof(pp_snowball), 16, alloc.user));
    if (!s) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "snowball: out of memory");
    std::memset(s, 0, sizeof *s);
    s->allocator_ = alloc;
    pp_result r;
    try {
        r = create_impl(d, s, diag);
    } catch (const std::bad_alloc &) {
        r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "snowball: out of memory");
    } catch (const std::exception &e) {
        r = pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "snowball: exception: %s", e.what());
    } catch (...) {
        r = pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "snowball: unknown exception");
    }
    if (r != PP_OK) {
        free_lods(s);
        alloc.free(s, alloc.user);
        return r;
    }
    *out = s;
    return PP_OK;
}

extern "C" void pp_snowball_destroy(pp_snowball *snowball) {
    if (!snowball) return;
    const pp_allocator alloc = snowball->allocator_;
    free_lods(snowball);
    alloc.free(snowball, alloc.user);
}

extern "C" uint32_t pp_snowball_records(const pp_snowball *snowball, const char *name, pp_mesh_record *out,
                                        uint32_t capacity) {
    if (!snowball || !out) return 0;
    uint32_t n = 0;
    for (uint32_t k = 0; k < snowball->lod_count && n < capacity; ++k) {
        const pp_snowball_lod &l = snowball->lods[k];
        if (!l.draco.bytes) return 0;
        out[n] = pp_draco_blob_record(&l.draco, name, 0);
        out[n].lod_level = k;
        ++n;
    }
    return n;
}
