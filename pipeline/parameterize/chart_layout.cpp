#include "pipeline/parameterize/chart_layout.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace trillium::pipeline::parameterize {
namespace {

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> p) {
  std::sort(p.begin(), p.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x != b.x ? a.x < b.x : a.y < b.y;
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<glm::dvec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// Direction (unit) of the minimum-area bounding rectangle's side: one of the hull's edges.
glm::dvec2 min_area_direction(const std::vector<glm::dvec2>& hull) {
  glm::dvec2 best(1.0, 0.0);
  double best_area = 1e300;
  for (size_t i = 0; i < hull.size(); ++i) {
    const glm::dvec2 e = hull[(i + 1) % hull.size()] - hull[i];
    const double len = glm::length(e);
    if (len == 0.0) continue;
    const glm::dvec2 d = e / len, n(-d.y, d.x);
    double lo_d = 1e300, hi_d = -1e300, lo_n = 1e300, hi_n = -1e300;
    for (const glm::dvec2& p : hull) {
      lo_d = std::min(lo_d, glm::dot(p, d));
      hi_d = std::max(hi_d, glm::dot(p, d));
      lo_n = std::min(lo_n, glm::dot(p, n));
      hi_n = std::max(hi_n, glm::dot(p, n));
    }
    const double area = (hi_d - lo_d) * (hi_n - lo_n);
    if (area < best_area * (1.0 - 1e-12)) best_area = area, best = d;
  }
  return best;
}

}  // namespace

ChartLayout layout_charts(const MeshGraph& g, const Segmentation& seg,
                          const std::vector<glm::vec3>& normals) {
  const uint32_t nc = seg.chart_count();
  const size_t nf = g.face_count();
  ChartLayout L;
  L.axis = seg.axis;
  L.tangent.resize(nc);
  L.size.resize(nc);

  L.face_offsets.assign(nc + 1, 0);
  for (size_t f = 0; f < nf; ++f) ++L.face_offsets[seg.face_chart[f] + 1];
  for (uint32_t c = 0; c < nc; ++c) L.face_offsets[c + 1] += L.face_offsets[c];
  L.faces.resize(nf);
  {
    std::vector<uint32_t> fill(L.face_offsets.begin(), L.face_offsets.end() - 1);
    for (size_t f = 0; f < nf; ++f) L.faces[fill[seg.face_chart[f]]++] = static_cast<uint32_t>(f);
  }

  // Split vertices: one per (input vertex, chart), in that order.
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(3 * nf);
  for (size_t f = 0; f < nf; ++f)
    for (uint32_t v : g.corners[f]) pairs.push_back({v, seg.face_chart[f]});
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  L.source_vertex.resize(pairs.size());
  L.vertex_chart.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    L.source_vertex[i] = pairs[i].first;
    L.vertex_chart[i] = pairs[i].second;
  }
  L.face_vertices.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::pair<uint32_t, uint32_t> key{g.corners[f][k], seg.face_chart[f]};
      L.face_vertices[f][k] =
          static_cast<uint32_t>(std::lower_bound(pairs.begin(), pairs.end(), key) - pairs.begin());
    }
  }

  // Vertices of each chart (CSR over the split vertices).
  std::vector<uint32_t> vert_offsets(nc + 1, 0);
  for (uint32_t c : L.vertex_chart) ++vert_offsets[c + 1];
  for (uint32_t c = 0; c < nc; ++c) vert_offsets[c + 1] += vert_offsets[c];
  std::vector<uint32_t> verts(L.vertex_chart.size());
  {
    std::vector<uint32_t> fill(vert_offsets.begin(), vert_offsets.end() - 1);
    for (size_t i = 0; i < verts.size(); ++i)
      verts[fill[L.vertex_chart[i]]++] = static_cast<uint32_t>(i);
  }

  L.local.resize(L.source_vertex.size());
  for (uint32_t c = 0; c < nc; ++c) {
    const glm::dvec3 &u = seg.u[c], &v = seg.v[c];
    std::vector<glm::dvec2> pts;
    for (uint32_t i = vert_offsets[c]; i < vert_offsets[c + 1]; ++i) {
      const glm::dvec3& p = g.position[L.source_vertex[verts[i]]];
      pts.push_back({glm::dot(p, u), glm::dot(p, v)});
    }
    const glm::dvec2 d = min_area_direction(convex_hull(pts));
    // Rotate so that d is +x (a rotation: orientation is kept); then the longer side along x.
    glm::dvec2 ex = d, ey(-d.y, d.x);
    glm::dvec2 lo(1e300), hi(-1e300);
    for (const glm::dvec2& p : pts) {
      const glm::dvec2 r(glm::dot(p, ex), glm::dot(p, ey));
      lo = glm::min(lo, r);
      hi = glm::max(hi, r);
    }
    if (hi.y - lo.y > hi.x - lo.x) {
      const glm::dvec2 t = ex;
      ex = ey;
      ey = -t;
      lo = glm::dvec2(1e300);
      hi = glm::dvec2(-1e300);
      for (const glm::dvec2& p : pts) {
        const glm::dvec2 r(glm::dot(p, ex), glm::dot(p, ey));
        lo = glm::min(lo, r);
        hi = glm::max(hi, r);
      }
    }
    L.size[c] = hi - lo;
    for (uint32_t i = vert_offsets[c], k = 0; i < vert_offsets[c + 1]; ++i, ++k) {
      const glm::dvec2& p = pts[k];
      L.local[verts[i]] = glm::dvec2(glm::dot(p, ex), glm::dot(p, ey)) - lo;
    }

    // Frame tangent: the in-plane direction farthest from parallel to every vertex normal of the
    // chart (64 candidates; the face normals are within the cone, so any candidate keeps
    // |t·n_face| <= sin(cone); the shading normals can stray further).
    double best = 2.0;
    glm::dvec3 best_t = u;
    for (int k = 0; k < 64; ++k) {
      const double phi = std::numbers::pi * k / 64.0;
      const glm::dvec3 t = std::cos(phi) * u + std::sin(phi) * v;
      double worst = 0.0;
      for (uint32_t i = vert_offsets[c]; i < vert_offsets[c + 1]; ++i)
        worst =
            std::max(worst, std::abs(glm::dot(t, glm::dvec3(normals[L.source_vertex[verts[i]]]))));
      if (worst < best - 1e-12) best = worst, best_t = t;
    }
    L.tangent[c] = glm::normalize(best_t);
    L.max_tangent_alignment = std::max(L.max_tangent_alignment, best);
  }
  return L;
}

Tri2 face_in_texels(const ChartLayout& L, uint32_t face, double s) {
  Tri2 t;
  for (int k = 0; k < 3; ++k) t[k] = s * L.local[L.face_vertices[face][k]] + glm::dvec2(kPad);
  return t;
}

Footprint rasterize_footprint(const ChartLayout& L, uint32_t chart, double s) {
  Footprint fp;
  fp.w = static_cast<int>(std::ceil(s * L.size[chart].x + 2.0 * kPad));
  fp.h = static_cast<int>(std::ceil(s * L.size[chart].y + 2.0 * kPad));
  fp.bits.assign(static_cast<size_t>(fp.w) * fp.h, 0);
  for (uint32_t i = L.face_offsets[chart]; i < L.face_offsets[chart + 1]; ++i) {
    const Tri2 t = face_in_texels(L, L.faces[i], s);
    const Box2 b = bounds(t);
    const int x0 = std::max(0, static_cast<int>(std::floor(b.lo.x - kReach - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor(b.lo.y - kReach - 0.5)));
    const int x1 = std::min(fp.w - 1, static_cast<int>(std::ceil(b.hi.x + kReach - 0.5)));
    const int y1 = std::min(fp.h - 1, static_cast<int>(std::ceil(b.hi.y + kReach - 0.5)));
    // Row by row: a centre (cx, cy) is claimed when the strip |y - cy| <= kReach meets the face
    // within |x - cx| <= kReach, i.e. when cx is within kReach of the face's x-range there.
    for (int y = y0; y <= y1; ++y) {
      double lo, hi;
      if (!strip_x_range(t, y + 0.5 - kReach, y + 0.5 + kReach, lo, hi)) continue;
      const int xa = std::max(x0, static_cast<int>(std::ceil(lo - kReach - 0.5)));
      const int xb = std::min(x1, static_cast<int>(std::floor(hi + kReach - 0.5)));
      uint8_t* row = &fp.bits[static_cast<size_t>(y) * fp.w];
      for (int x = xa; x <= xb; ++x) row[x] = 1;
    }
  }
  return fp;
}

}  // namespace trillium::pipeline::parameterize
