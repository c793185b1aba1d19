// pp_cgal.cc: the C shim over CGAL (see pp_cgal.h). Every entry point catches every
// exception and reports PP_ERR_INTERNAL; outputs are written only on success.
#include "pp_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/Convex_hull_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <new>
#include <utility>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 P2;
typedef K::Point_3 P3;

typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vb2;
typedef CGAL::Triangulation_data_structure_2<Vb2> Tds2;
typedef CGAL::Delaunay_triangulation_2<K, Tds2> DT2;

typedef CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K> Vb3;
typedef CGAL::Triangulation_data_structure_3<Vb3> Tds3;
typedef CGAL::Delaunay_triangulation_3<K, Tds3> DT3;

typedef CGAL::Alpha_shape_vertex_base_2<K, Vb2> AVb;
typedef CGAL::Alpha_shape_face_base_2<K> AFb;
typedef CGAL::Triangulation_data_structure_2<AVb, AFb> ATds;
typedef CGAL::Delaunay_triangulation_2<K, ATds> ADT;
typedef CGAL::Alpha_shape_2<ADT> Alpha2;

typedef CGAL::Surface_mesh<P3> Mesh;

struct shim_error {
    pp_result code;
};

pp_result internal(pp_diag *diag, const char *fn, const char *what) {
    return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "%s: CGAL failed: %s", fn, what);
}

// Copies v into a fresh array from the allocator.
pp_result emit(const std::vector<uint32_t> &v, const pp_allocator *alloc, uint32_t **out, pp_diag *diag,
               const char *fn) {
    size_t bytes = 0;
    if (!pp_size_mul(v.size() ? v.size() : 1, sizeof(uint32_t), &bytes))
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "%s: output too large", fn);
    uint32_t *p = static_cast<uint32_t *>(pp_alloc(alloc, bytes, alignof(uint32_t)));
    if (!p) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "%s: out of memory (%zu bytes)", fn, bytes);
    if (!v.empty()) std::memcpy(p, v.data(), v.size() * sizeof(uint32_t));
    *out = p;
    return PP_OK;
}

pp_result check_points(const char *fn, uint32_t dim, const float *pts, uint32_t count, uint32_t min_count,
                       pp_diag *diag) {
    if (!pts && count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: points missing", fn);
    if (count < min_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: %u points, need at least %u", fn,
                           count, min_count);
    for (uint32_t i = 0; i < count; ++i)
        for (uint32_t j = 0; j < dim; ++j)
            if (!std::isfinite(pts[(size_t)i * dim + j]))
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                                   "%s: point %u: coordinate %u is not finite", fn, i, j);
    return PP_OK;
}

// Duplicate check: sorted lexicographically, neighbours compared.
pp_result check_duplicates(const char *fn, uint32_t dim, const float *pts, uint32_t count, pp_diag *diag) {
    std::vector<uint32_t> idx(count);
    for (uint32_t i = 0; i < count; ++i) idx[i] = i;
    auto less = [&](uint32_t a, uint32_t b) {
        for (uint32_t j = 0; j < dim; ++j) {
            float x = pts[(size_t)a * dim + j], y = pts[(size_t)b * dim + j];
            if (x != y) return x < y;
        }
        return a < b;
    };
    std::sort(idx.begin(), idx.end(), less);
    for (uint32_t i = 1; i < count; ++i) {
        bool same = true;
        for (uint32_t j = 0; j < dim && same; ++j)
            same = pts[(size_t)idx[i] * dim + j] == pts[(size_t)idx[i - 1] * dim + j];
        if (same) {
            uint32_t a = std::min(idx[i], idx[i - 1]), b = std::max(idx[i], idx[i - 1]);
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "%s: points %u and %u coincide: every clip needs its own place", fn, a, b);
        }
    }
    return PP_OK;
}

// Rotates a CCW triangle so its smallest index comes first (orientation kept).
std::array<uint32_t, 3> canon_tri(uint32_t a, uint32_t b, uint32_t c) {
    if (b < a && b < c) return {b, c, a};
    if (c < a && c < b) return {c, a, b};
    return {a, b, c};
}

double orient3(const float *pts, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    const float *A = pts + (size_t)a * 3, *B = pts + (size_t)b * 3, *C = pts + (size_t)c * 3, *D = pts + (size_t)d * 3;
    double u[3], v[3], w[3];
    for (int j = 0; j < 3; ++j) {
        u[j] = (double)B[j] - A[j];
        v[j] = (double)C[j] - A[j];
        w[j] = (double)D[j] - A[j];
    }
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

pp_result delaunay_impl(uint32_t dim, const float *pts, uint32_t count, const pp_allocator *alloc,
                        uint32_t **out, uint32_t *out_count, pp_diag *diag) {
    const char *fn = "delaunay";
    if (dim < 1 || dim > 3)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: dimension %u, expected 1..3", fn, dim);
    pp_result r = check_points(fn, dim, pts, count, dim + 1, diag);
    if (r != PP_OK) return r;
    r = check_duplicates(fn, dim, pts, count, diag);
    if (r != PP_OK) return r;
    std::vector<uint32_t> simp;
    if (dim == 1) {
        std::vector<uint32_t> idx(count);
        for (uint32_t i = 0; i < count; ++i) idx[i] = i;
        std::sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) { return pts[a] < pts[b]; });
        for (uint32_t i = 1; i < count; ++i) {
            simp.push_back(idx[i - 1]);
            simp.push_back(idx[i]);
        }
    } else if (dim == 2) {
        std::vector<std::pair<P2, uint32_t>> in;
        in.reserve(count);
        for (uint32_t i = 0; i < count; ++i) in.emplace_back(P2(pts[2 * i], pts[2 * i + 1]), i);
        DT2 dt;
        dt.insert(in.begin(), in.end());
        if (dt.dimension() < 2)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "%s: the %u points are collinear: a 2D blend space needs points that span an area",
                               fn, count);
        std::vector<std::array<uint32_t, 3>> tris;
        for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
            tris.push_back(canon_tri(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()));
        std::sort(tris.begin(), tris.end());
        for (auto &t : tris) simp.insert(simp.end(), t.begin(), t.end());
    } else {
        std::vector<std::pair<P3, uint32_t>> in;
        in.reserve(count);
        for (uint32_t i = 0; i < count; ++i) in.emplace_back(P3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]), i);
        DT3 dt;
        dt.insert(in.begin(), in.end());
        if (dt.dimension() < 3)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                               "%s: the %u points are coplanar: a 3D blend space needs points that span a volume",
                               fn, count);
        std::vector<std::array<uint32_t, 4>> tets;
        for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
            std::array<uint32_t, 4> t = {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                                         c->vertex(3)->info()};
            std::sort(t.begin(), t.end());
            if (orient3(pts, t[0], t[1], t[2], t[3]) < 0.0) std::swap(t[2], t[3]);
            tets.push_back(t);
        }
        std::sort(tets.begin(), tets.end());
        for (auto &t : tets) simp.insert(simp.end(), t.begin(), t.end());
    }
    uint32_t n = (uint32_t)(simp.size() / (dim + 1));
    r = emit(simp, alloc, out, diag, fn);
    if (r != PP_OK) return r;
    *out_count = n;
    return PP_OK;
}

std::vector<uint32_t> hull2(const float *xy, uint32_t count) {
    std::vector<P2> pts;
    pts.reserve(count);
    for (uint32_t i = 0; i < count; ++i) pts.emplace_back(xy[2 * i], xy[2 * i + 1]);
    std::vector<std::size_t> idx(count), out;
    for (uint32_t i = 0; i < count; ++i) idx[i] = i;
    typedef CGAL::Convex_hull_traits_adapter_2<K, CGAL::Pointer_property_map<P2>::type> Traits;
    CGAL::convex_hull_2(idx.begin(), idx.end(), std::back_inserter(out), Traits(CGAL::make_property_map(pts)));
    std::vector<uint32_t> res(out.begin(), out.end());
    // start at the smallest index for a canonical output
    if (!res.empty()) std::rotate(res.begin(), std::min_element(res.begin(), res.end()), res.end());
    return res;
}

double area_of(const float *xy, const uint32_t *idx, uint32_t count) {
    double a = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
        uint32_t p = idx ? idx[i] : i, q = idx ? idx[(i + 1) % count] : (i + 1) % count;
        a += (double)xy[2 * p] * xy[2 * q + 1] - (double)xy[2 * q] * xy[2 * p + 1];
    }
    return 0.5 * a;
}

pp_result hull2_impl(const float *xy, uint32_t count, const pp_allocator *alloc, uint32_t **out,
                     uint32_t *out_count, pp_diag *diag) {
    const char *fn = "convex hull 2D";
    pp_result r = check_points(fn, 2, xy, count, 3, diag);
    if (r != PP_OK) return r;
    std::vector<uint32_t> h = hull2(xy, count);
    if (h.size() < 3 || !(area_of(xy, h.data(), (uint32_t)h.size()) > 0.0))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "%s: the %u points are collinear: no area to bound", fn, count);
    r = emit(h, alloc, out, diag, fn);
    if (r != PP_OK) return r;
    *out_count = (uint32_t)h.size();
    return PP_OK;
}

pp_result hull3_impl(const float *xyz, uint32_t count, const pp_allocator *alloc, uint32_t **out,
                     uint32_t *out_count, pp_diag *diag) {
    const char *fn = "convex hull 3D";
    pp_result r = check_points(fn, 3, xyz, count, 4, diag);
    if (r != PP_OK) return r;
    std::vector<P3> pts;
    std::map<P3, uint32_t> index;
    pts.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        P3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        pts.push_back(p);
        index.emplace(p, i); // first index of duplicates
    }
    Mesh sm;
    CGAL::convex_hull_3(pts.begin(), pts.end(), sm);
    std::vector<std::array<uint32_t, 3>> tris;
    for (Mesh::Face_index f : sm.faces()) {
        std::vector<uint32_t> v;
        for (Mesh::Vertex_index vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
            auto it = index.find(sm.point(vi));
            if (it == index.end()) throw shim_error{PP_ERR_INTERNAL};
            v.push_back(it->second);
        }
        for (size_t k = 1; k + 1 < v.size(); ++k) tris.push_back(canon_tri(v[0], v[k], v[k + 1]));
    }
    // signed volume: positive for outward faces; flip if CGAL handed it inside out
    double vol = 0.0;
    for (auto &t : tris) {
        const float *a = xyz + (size_t)t[0] * 3, *b = xyz + (size_t)t[1] * 3, *c = xyz + (size_t)t[2] * 3;
        vol += ((double)a[0] * ((double)b[1] * c[2] - (double)b[2] * c[1]) -
                (double)a[1] * ((double)b[0] * c[2] - (double)b[2] * c[0]) +
                (double)a[2] * ((double)b[0] * c[1] - (double)b[1] * c[0])) / 6.0;
    }
    if (tris.size() < 4 || !(std::fabs(vol) > 1e-12))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "%s: the %u points are coplanar: no volume to bound", fn, count);
    if (vol < 0.0)
        for (auto &t : tris) t = canon_tri(t[0], t[2], t[1]);
    std::sort(tris.begin(), tris.end());
    std::vector<uint32_t> flat;
    for (auto &t : tris) flat.insert(flat.end(), t.begin(), t.end());
    r = emit(flat, alloc, out, diag, fn);
    if (r != PP_OK) return r;
    *out_count = (uint32_t)tris.size();
    return PP_OK;
}

pp_result alpha_impl(const float *xy, uint32_t count, float alpha, const pp_allocator *alloc, uint32_t **out,
                     uint32_t *out_count, pp_diag *diag) {
    const char *fn = "alpha shape 2D";
    pp_result r = check_points(fn, 2, xy, count, 3, diag);
    if (r != PP_OK) return r;
    if (!std::isfinite(alpha))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: alpha is not finite", fn);
    std::vector<std::pair<P2, uint32_t>> in;
    for (uint32_t i = 0; i < count; ++i) in.emplace_back(P2(xy[2 * i], xy[2 * i + 1]), i);
    ADT dt;
    dt.insert(in.begin(), in.end());
    if (dt.dimension() < 2)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: the %u points are collinear", fn,
                           count);
    Alpha2 A(dt, K::FT(alpha > 0.0f ? alpha : 0.0f), Alpha2::REGULARIZED);
    if (!(alpha > 0.0f)) {
        auto it = A.find_optimal_alpha(1);
        if (it == A.alpha_end())
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: no alpha gives one component", fn);
        A.set_alpha(*it);
    }
    // directed boundary edges with the interior on their left
    std::multimap<uint32_t, uint32_t> next;
    for (auto e = A.alpha_shape_edges_begin(); e != A.alpha_shape_edges_end(); ++e) {
        auto f = e->first;
        int i = e->second;
        uint32_t a = f->vertex(f->ccw(i))->info(), b = f->vertex(f->cw(i))->info();
        bool f_in = !A.is_infinite(f) && A.classify(f) == Alpha2::INTERIOR;
        if (f_in) next.emplace(a, b);
        else next.emplace(b, a);
    }
    // chain loops; keep the one with the largest positive area
    std::vector<uint32_t> best;
    double best_area = 0.0;
    while (!next.empty()) {
        std::vector<uint32_t> loop;
        auto it = next.begin();
        uint32_t start = it->first, cur = it->first;
        for (size_t guard = 0; guard <= count * 2u; ++guard) {
            auto nx = next.find(cur);
            if (nx == next.end()) break;
            loop.push_back(cur);
            cur = nx->second;
            next.erase(nx);
            if (cur == start) break;
        }
        if (loop.size() >= 3) {
            double a = area_of(xy, loop.data(), (uint32_t)loop.size());
            if (a > best_area) {
                best_area = a;
                best = loop;
            }
        }
    }
    if (best.size() < 3)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "%s: alpha %g leaves no region: raise alpha", fn, (double)alpha);
    std::rotate(best.begin(), std::min_element(best.begin(), best.end()), best.end());
    r = emit(best, alloc, out, diag, fn);
    if (r != PP_OK) return r;
    *out_count = (uint32_t)best.size();
    return PP_OK;
}

pp_result grid_boundary_impl(uint32_t nx, uint32_t ny, const pp_allocator *alloc, uint32_t **out,
                             uint32_t *out_count, pp_diag *diag) {
    if (nx < 2 || ny < 2 || nx > 65536 || ny > 65536)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "grid boundary: grid %u x %u, need >= 2 x 2",
                           nx, ny);
    std::vector<uint32_t> v;
    for (uint32_t i = 0; i < nx; ++i) v.push_back(i);                          // bottom row
    for (uint32_t j = 1; j < ny; ++j) v.push_back(j * nx + nx - 1);             // right column
    for (uint32_t i = nx - 1; i-- > 0;) v.push_back((ny - 1) * nx + i);         // top row reversed
    for (uint32_t j = ny - 1; j-- > 1;) v.push_back(j * nx);                    // left column reversed
    pp_result r = emit(v, alloc, out, diag, "grid boundary");
    if (r != PP_OK) return r;
    *out_count = (uint32_t)v.size();
    return PP_OK;
}

// Pixel centres of triangle abc (in pixel coordinates) set in mask.
void raster_tri(std::vector<uint8_t> &mask, int w, int h, const double *a, const double *b, const double *c) {
    double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area == 0.0) return;
    double s = area > 0.0 ? 1.0 : -1.0;
    int x0 = std::max(0, (int)std::floor(std::min({a[0], b[0], c[0]})));
    int x1 = std::min(w - 1, (int)std::ceil(std::max({a[0], b[0], c[0]})));
    int y0 = std::max(0, (int)std::floor(std::min({a[1], b[1], c[1]})));
    int y1 = std::min(h - 1, (int)std::ceil(std::max({a[1], b[1], c[1]})));
    const double eps = -1e-9;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            double px = x + 0.5, py = y + 0.5;
            double e0 = s * ((b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]));
            double e1 = s * ((c[0] - b[0]) * (py - b[1]) - (c[1] - b[1]) * (px - b[0]));
            double e2 = s * ((a[0] - c[0]) * (py - c[1]) - (a[1] - c[1]) * (px - c[0]));
            if (e0 >= eps && e1 >= eps && e2 >= eps) mask[(size_t)y * w + x] = 1;
        }
}

pp_result excess_impl(const float *xy, uint32_t nx, uint32_t ny, uint32_t resolution, pp_cgal_area_stats *out,
                      pp_diag *diag) {
    const char *fn = "hull excess 2D";
    if (nx < 2 || ny < 2 || (size_t)nx * ny > (1u << 22) || !out)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: grid %u x %u invalid", fn, nx, ny);
    uint32_t count = nx * ny;
    pp_result r = check_points(fn, 2, xy, count, 3, diag);
    if (r != PP_OK) return r;
    if (resolution == 0) resolution = 1024;
    if (resolution > 8192) resolution = 8192;
    std::vector<uint32_t> h = hull2(xy, count);
    double hull_area = h.size() >= 3 ? area_of(xy, h.data(), (uint32_t)h.size()) : 0.0;
    if (!(hull_area > 0.0))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "%s: probes are collinear (no area)", fn);
    double mn[2] = {xy[0], xy[1]}, mx[2] = {xy[0], xy[1]};
    for (uint32_t i = 0; i < count; ++i)
        for (int j = 0; j < 2; ++j) {
            mn[j] = std::min(mn[j], (double)xy[2 * i + j]);
            mx[j] = std::max(mx[j], (double)xy[2 * i + j]);
        }
    double ext = std::max(mx[0] - mn[0], mx[1] - mn[1]);
    double pix = ext / resolution;
    int w = std::max(1, (int)std::ceil((mx[0] - mn[0]) / pix)), hh = std::max(1, (int)std::ceil((mx[1] - mn[1]) / pix));
    std::vector<uint8_t> region((size_t)w * hh, 0), hull((size_t)w * hh, 0);
    auto to_px = [&](uint32_t k, double *o) {
        o[0] = ((double)xy[2 * k] - mn[0]) / pix;
        o[1] = ((double)xy[2 * k + 1] - mn[1]) / pix;
    };
    for (uint32_t j = 0; j + 1 < ny; ++j)
        for (uint32_t i = 0; i + 1 < nx; ++i) {
            double a[2], b[2], c[2], d[2];
            to_px(j * nx + i, a);
            to_px(j * nx + i + 1, b);
            to_px((j + 1) * nx + i + 1, c);
            to_px((j + 1) * nx + i, d);
            raster_tri(region, w, hh, a, b, c);
            raster_tri(region, w, hh, a, c, d);
        }
    double a0[2];
    to_px(h[0], a0);
    for (size_t k = 1; k + 1 < h.size(); ++k) {
        double b[2], c[2];
        to_px(h[k], b);
        to_px(h[k + 1], c);
        raster_tri(hull, w, hh, a0, b, c);
    }
    size_t excess_px = 0;
    for (size_t i = 0; i < hull.size(); ++i)
        if (hull[i] && !region[i]) ++excess_px;
    double excess = std::min(hull_area, (double)excess_px * pix * pix);
    out->hull_area = hull_area;
    out->excess_area = excess;
    out->region_area = hull_area - excess;
    out->excess_ratio = excess / hull_area;
    return PP_OK;
}

template <class F>
pp_result guarded(const char *fn, pp_diag *diag, F &&f) {
    try {
        return f();
    } catch (const shim_error &e) {
        return pp_diag_set(diag, e.code, nullptr, 0, 0, "%s: internal inconsistency", fn);
    } catch (const std::bad_alloc &) {
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "%s: out of memory", fn);
    } catch (const std::exception &e) {
        return internal(diag, fn, e.what());
    } catch (...) {
        return internal(diag, fn, "unknown exception");
    }
}

} // namespace

extern "C" {

pp_result pp_cgal_delaunay(uint32_t dim, const float *points, uint32_t count, const pp_allocator *alloc_or_null,
                           uint32_t **out_simplices, uint32_t *out_simplex_count, pp_diag *diag) {
    if (!out_simplices || !out_simplex_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "delaunay: NULL output");
    return guarded("delaunay", diag, [&] {
        return delaunay_impl(dim, points, count, alloc_or_null, out_simplices, out_simplex_count, diag);
    });
}

pp_result pp_cgal_convex_hull_2d(const float *xy, uint32_t count, const pp_allocator *alloc_or_null,
                                 uint32_t **out_indices, uint32_t *out_index_count, pp_diag *diag) {
    if (!out_indices || !out_index_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "convex hull 2D: NULL output");
    return guarded("convex hull 2D", diag,
                   [&] { return hull2_impl(xy, count, alloc_or_null, out_indices, out_index_count, diag); });
}

pp_result pp_cgal_convex_hull_3d(const float *xyz, uint32_t count, const pp_allocator *alloc_or_null,
                                 uint32_t **out_triangles, uint32_t *out_triangle_count, pp_diag *diag) {
    if (!out_triangles || !out_triangle_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "convex hull 3D: NULL output");
    return guarded("convex hull 3D", diag,
                   [&] { return hull3_impl(xyz, count, alloc_or_null, out_triangles, out_triangle_count, diag); });
}

pp_result pp_cgal_alpha_shape_2d(const float *xy, uint32_t count, float alpha, const pp_allocator *alloc_or_null,
                                 uint32_t **out_indices, uint32_t *out_index_count, pp_diag *diag) {
    if (!out_indices || !out_index_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "alpha shape 2D: NULL output");
    return guarded("alpha shape 2D", diag,
                   [&] { return alpha_impl(xy, count, alpha, alloc_or_null, out_indices, out_index_count, diag); });
}

pp_result pp_cgal_grid_boundary_2d(uint32_t nx, uint32_t ny, const pp_allocator *alloc_or_null,
                                   uint32_t **out_indices, uint32_t *out_index_count, pp_diag *diag) {
    if (!out_indices || !out_index_count)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0, "grid boundary: NULL output");
    return guarded("grid boundary", diag,
                   [&] { return grid_boundary_impl(nx, ny, alloc_or_null, out_indices, out_index_count, diag); });
}

double pp_cgal_polygon_area(const float *xy, const uint32_t *indices_or_null, uint32_t count) {
    if (!xy || count < 3) return 0.0;
    return area_of(xy, indices_or_null, count);
}

pp_result pp_cgal_hull_excess_2d(const float *xy, uint32_t nx, uint32_t ny, uint32_t resolution,
                                 pp_cgal_area_stats *out, pp_diag *diag) {
    return guarded("hull excess 2D", diag, [&] { return excess_impl(xy, nx, ny, resolution, out, diag); });
}

} // extern "C"
