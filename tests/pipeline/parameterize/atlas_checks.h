// Brute-force checks of an Atlas against its contract (atlas.h), written independently of the
// library's rasterization: everything here works from the atlas's float uvs, as a renderer would.
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/parameterize/atlas.h"

namespace trillium::pipeline::testing {

namespace pz = parameterize;

// A face's corners in texel coordinates (uv * size), from the atlas's float uvs.
inline std::array<glm::dvec2, 3> texel_triangle(const pz::Atlas& a, size_t f) {
  std::array<glm::dvec2, 3> t;
  for (int k = 0; k < 3; ++k)
    t[k] = glm::dvec2(a.atlas_uv[a.mesh.triangles[f][k]]) * glm::dvec2(a.width, a.height);
  return t;
}

// Barycentric points spread over a triangle: corners, edge points and an interior lattice.
inline std::vector<glm::dvec3> probe_points(int n = 6) {
  std::vector<glm::dvec3> w;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j)
      w.push_back({double(n - i - j) / n, double(i) / n, double(j) / n});
  return w;
}

// The four texels a bilinear lookup at texel-space point p reads (GL_LINEAR: texel centres at
// integer + 0.5), as (x, y) pairs; some may lie outside the atlas.
inline std::array<glm::ivec2, 4> bilinear_texels(const glm::dvec2& p) {
  const int x0 = static_cast<int>(std::floor(p.x - 0.5)),
            y0 = static_cast<int>(std::floor(p.y - 0.5));
  return {glm::ivec2(x0, y0), glm::ivec2(x0 + 1, y0), glm::ivec2(x0, y0 + 1),
          glm::ivec2(x0 + 1, y0 + 1)};
}

inline uint32_t chart_at(const pz::Atlas& a, glm::ivec2 t) {
  if (t.x < 0 || t.y < 0 || t.x >= static_cast<int>(a.width) || t.y >= static_cast<int>(a.height))
    return pz::kNoChart;
  const uint32_t s = a.texel_sample[static_cast<size_t>(t.y) * a.width + t.x];
  return s == pz::kNoSample ? pz::kNoChart : a.samples[s].chart;
}

// Every bilinear lookup at every probe point of every face reads only texels of the face's own
// chart (so no texel serves two charts, and no lookup reads an empty texel). Returns the number
// of bad lookups; reports the first. clamp_to_edge: texel indices clamp to the atlas, as the
// ground's texture is sampled.
inline size_t bilinear_violations(const pz::Atlas& a, bool clamp_to_edge = false) {
  size_t bad = 0;
  const std::vector<glm::dvec3> probes = probe_points();
  for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
    const auto t = texel_triangle(a, f);
    for (const glm::dvec3& w : probes) {
      const glm::dvec2 p = w.x * t[0] + w.y * t[1] + w.z * t[2];
      for (glm::ivec2 q : bilinear_texels(p)) {
        if (clamp_to_edge) q = glm::clamp(q, glm::ivec2(0), glm::ivec2(a.width - 1, a.height - 1));
        const uint32_t c = chart_at(a, q);
        if (c == a.face_chart[f]) continue;
        if (bad++ == 0)
          ADD_FAILURE() << "face " << f << " (chart " << a.face_chart[f] << ") at texel point ("
                        << p.x << ", " << p.y << ") reads texel (" << q.x << ", " << q.y
                        << ") of chart " << (c == pz::kNoChart ? -1 : static_cast<int64_t>(c));
      }
    }
  }
  return bad;
}

// Covered texels are exactly those whose centre lies in a face, up to float rounding at edges:
// a centre well inside a face (every barycentric >= tol) is covered, by that face's chart; a
// covered texel's centre is in (or within tol of) some face of its chart.
inline void expect_covered_matches_faces(const pz::Atlas& a, double tol = 1e-4) {
  std::vector<uint32_t> inside(static_cast<size_t>(a.width) * a.height, pz::kNoChart);
  std::vector<char> near(inside.size(), 0);
  size_t missing = 0;
  for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
    const auto t = texel_triangle(a, f);
    const double area =
        (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
    const int x0 =
        std::max(0, static_cast<int>(std::floor(std::min({t[0].x, t[1].x, t[2].x}))) - 1);
    const int x1 =
        std::min<int>(a.width - 1, static_cast<int>(std::max({t[0].x, t[1].x, t[2].x})) + 1);
    const int y0 =
        std::max(0, static_cast<int>(std::floor(std::min({t[0].y, t[1].y, t[2].y}))) - 1);
    const int y1 =
        std::min<int>(a.height - 1, static_cast<int>(std::max({t[0].y, t[1].y, t[2].y})) + 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const glm::dvec2 c(x + 0.5, y + 0.5);
        auto edge = [&](int i) {
          const glm::dvec2 &p = t[(i + 1) % 3], &q = t[(i + 2) % 3];
          return ((q.x - p.x) * (c.y - p.y) - (c.x - p.x) * (q.y - p.y)) / area;
        };
        const double w0 = edge(0), w1 = edge(1), w2 = edge(2);
        const size_t k = static_cast<size_t>(y) * a.width + x;
        if (std::min({w0, w1, w2}) >= -tol) near[k] = 1;
        if (std::min({w0, w1, w2}) < tol) continue;
        inside[k] = a.face_chart[f];
        const uint32_t s = a.texel_sample[k];
        if (s == pz::kNoSample || a.samples[s].kind != pz::TexelKind::kCovered ||
            a.samples[s].chart != a.face_chart[f]) {
          if (missing++ == 0)
            ADD_FAILURE() << "texel (" << x << ", " << y << ") has its centre inside face " << f
                          << " but is not a covered texel of chart " << a.face_chart[f];
        }
      }
    }
  }
  size_t stray = 0;
  for (size_t k = 0; k < inside.size(); ++k) {
    const uint32_t s = a.texel_sample[k];
    if (s != pz::kNoSample && a.samples[s].kind == pz::TexelKind::kCovered && !near[k]) {
      if (stray++ == 0)
        ADD_FAILURE() << "texel (" << k % a.width << ", " << k / a.width
                      << ") is covered but its centre lies in no face";
    }
  }
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(stray, 0u);
}

// Samples lie on their faces with unit normals and the frame local_frame.h builds from the
// atlas's own per-vertex data; `scale` is the mesh's size (for the distance tolerance).
inline void expect_samples_on_surface(const pz::Atlas& a, double scale) {
  size_t bad = 0;
  auto fail = [&](size_t i, const std::string& what) {
    if (bad++ == 0)
      ADD_FAILURE() << "sample " << i << " (texel " << a.samples[i].texel << "): " << what;
  };
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const pz::TexelSample& s = a.samples[i];
    if (a.texel_sample[s.texel] != i) fail(i, "texel_sample does not point back");
    if (i > 0 && a.samples[i - 1].texel >= s.texel) fail(i, "samples not in texel order");
    if (s.face >= a.mesh.triangles.size() || a.face_chart[s.face] != s.chart) fail(i, "face/chart");
    const glm::uvec3 tri = a.mesh.triangles[s.face];
    const glm::dvec3 p0(a.mesh.positions[tri[0]]), p1(a.mesh.positions[tri[1]]),
        p2(a.mesh.positions[tri[2]]);
    const glm::dvec3 w(s.barycentric);
    if (std::min({w.x, w.y, w.z}) < 0.0 || std::abs(w.x + w.y + w.z - 1.0) > 1e-5)
      fail(i, "barycentrics not in the triangle");
    const glm::dvec3 p = w.x * p0 + w.y * p1 + w.z * p2;
    if (glm::distance(p, glm::dvec3(s.position)) > 1e-5 * scale) fail(i, "position != bary point");
    const glm::dvec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    if (std::abs(glm::dot(glm::dvec3(s.position) - p0, n)) > 1e-5 * scale)
      fail(i, "position off the face plane");
    if (glm::distance(glm::dvec3(s.geometric_normal), n) > 1e-4) fail(i, "geometric normal");
    const glm::dvec3 sn = w.x * glm::dvec3(a.mesh.normals[tri[0]]) +
                          w.y * glm::dvec3(a.mesh.normals[tri[1]]) +
                          w.z * glm::dvec3(a.mesh.normals[tri[2]]);
    const glm::dvec3 tref = w.x * glm::dvec3(a.frame_tangent[tri[0]]) +
                            w.y * glm::dvec3(a.frame_tangent[tri[1]]) +
                            w.z * glm::dvec3(a.frame_tangent[tri[2]]);
    const conventions::LocalFrame expected = conventions::make_local_frame(sn, tref);
    const conventions::LocalFrameF& f = s.frame;
    if (std::abs(glm::length(f.n) - 1.0f) > 1e-5f || std::abs(glm::length(f.t) - 1.0f) > 1e-5f ||
        std::abs(glm::length(f.b) - 1.0f) > 1e-5f)
      fail(i, "frame not unit");
    if (glm::distance(glm::dvec3(f.n), expected.n) > 1e-4 ||
        glm::distance(glm::dvec3(f.t), expected.t) > 1e-4 ||
        glm::distance(glm::dvec3(f.b), expected.b) > 1e-4)
      fail(i, "frame differs from make_local_frame(interpolated normal, frame tangent)");
  }
  EXPECT_EQ(bad, 0u);
}

// Gutter samples are the closest point of their chart (in texel space) to the texel centre.
inline void expect_gutter_samples_clamp_to_chart(const pz::Atlas& a, double tol = 2e-3) {
  std::vector<std::vector<size_t>> faces_of(a.charts.size());
  for (size_t f = 0; f < a.face_chart.size(); ++f) faces_of[a.face_chart[f]].push_back(f);
  size_t bad = 0;
  for (size_t i = 0; i < a.samples.size(); i += 7) {  // a seventh of them: enough, and quick
    const pz::TexelSample& s = a.samples[i];
    if (s.kind != pz::TexelKind::kGutter) continue;
    const glm::dvec2 c(s.texel % a.width + 0.5, s.texel / a.width + 0.5);
    const auto t = texel_triangle(a, s.face);
    const glm::dvec3 w(s.barycentric);
    const double d = glm::distance(c, w.x * t[0] + w.y * t[1] + w.z * t[2]);
    double best = 1e300;
    for (size_t f : faces_of[s.chart]) {
      const auto u = texel_triangle(a, f);
      // Distance from c to triangle u by dense sampling of its edges (the closest point of a
      // triangle to an outside point is on an edge).
      for (int e = 0; e < 3; ++e) {
        const glm::dvec2 p = u[e], q = u[(e + 1) % 3];
        const glm::dvec2 pq = q - p;
        const double l2 = glm::dot(pq, pq);
        const double tt = l2 > 0 ? std::clamp(glm::dot(c - p, pq) / l2, 0.0, 1.0) : 0.0;
        best = std::min(best, glm::distance(c, p + tt * pq));
      }
    }
    if (d > best + tol && bad++ == 0)
      ADD_FAILURE() << "gutter texel " << s.texel << ": sample at distance " << d
                    << " but its chart comes within " << best;
    if (d > 1.5) ++bad;  // claimed texels are within Chebyshev distance 1 of their chart
  }
  EXPECT_EQ(bad, 0u);
}

// Max / min texels per metre over all faces and in-plane directions (16 per face), from the uvs.
inline double density_ratio(const pz::Atlas& a) {
  double lo = 1e300, hi = 0.0;
  for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
    const glm::uvec3 tri = a.mesh.triangles[f];
    const glm::dvec3 p0(a.mesh.positions[tri[0]]), e1 = glm::dvec3(a.mesh.positions[tri[1]]) - p0,
                                                   e2 = glm::dvec3(a.mesh.positions[tri[2]]) - p0;
    const auto t = texel_triangle(a, f);
    const glm::dvec2 d1 = t[1] - t[0], d2 = t[2] - t[0];
    // A direction u = alpha e1 + beta e2 maps to alpha d1 + beta d2 (the map is affine).
    const glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
    const glm::dvec3 x = glm::normalize(e1), y = glm::cross(n, x);
    for (int k = 0; k < 16; ++k) {
      const double phi = 3.14159265358979 * k / 16;
      const glm::dvec3 u = std::cos(phi) * x + std::sin(phi) * y;
      // Solve u = alpha e1 + beta e2 in the face plane (Cramer on the 2x2 Gram system).
      const double a11 = glm::dot(e1, e1), a12 = glm::dot(e1, e2), a22 = glm::dot(e2, e2);
      const double b1 = glm::dot(u, e1), b2 = glm::dot(u, e2), det = a11 * a22 - a12 * a12;
      const double alpha = (b1 * a22 - b2 * a12) / det, beta = (a11 * b2 - a12 * b1) / det;
      const double len = glm::length(alpha * d1 + beta * d2);
      lo = std::min(lo, len);
      hi = std::max(hi, len);
    }
  }
  return hi / lo;
}

}  // namespace trillium::pipeline::testing
