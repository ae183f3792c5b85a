// 2-D triangle predicates for charts (internal to parameterize/). Triangles are counter-clockwise
// unless stated; all in double.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::pipeline::parameterize {

using Tri2 = std::array<glm::dvec2, 3>;

inline double cross2(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}
inline double signed_area2(const Tri2& t) {
  return cross2(t[1] - t[0], t[2] - t[0]);
}

struct Box2 {
  glm::dvec2 lo{1e300}, hi{-1e300};
  void add(const glm::dvec2& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};
inline Box2 bounds(const Tri2& t) {
  Box2 b;
  for (const auto& p : t) b.add(p);
  return b;
}

// True when the interiors of a and b intersect by more than `eps` (a length) along every
// separating-axis candidate; triangles that only touch (a shared edge or vertex) do not.
inline bool interiors_overlap(const Tri2& a, const Tri2& b, double eps) {
  for (int side = 0; side < 2; ++side) {
    const Tri2& t = side == 0 ? a : b;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 e = t[(k + 1) % 3] - t[k];
      const double len = glm::length(e);
      if (len == 0.0) continue;
      const glm::dvec2 axis(-e.y / len, e.x / len);
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) {
        const double d = glm::dot(axis, p);
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const auto& p : b) {
        const double d = glm::dot(axis, p);
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  }
  return true;
}

inline double point_segment_distance(const glm::dvec2& p, const glm::dvec2& a,
                                     const glm::dvec2& b) {
  const glm::dvec2 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double t = l2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// Distance between two triangles that do not overlap (0 when they touch).
inline double triangle_distance(const Tri2& a, const Tri2& b) {
  double d = 1e300;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      d = std::min(d, point_segment_distance(a[k], b[j], b[(j + 1) % 3]));
      d = std::min(d, point_segment_distance(b[k], a[j], a[(j + 1) % 3]));
    }
  }
  return d;
}

// Closest point of triangle t (either orientation) to p, as barycentric weights of t's corners
// (Ericson, Real-Time Collision Detection 5.1.5, in 2-D), and its distance.
inline glm::dvec3 closest_barycentric(const Tri2& t, const glm::dvec2& p, double* distance) {
  const glm::dvec2 &a = t[0], &b = t[1], &c = t[2];
  const glm::dvec2 ab = b - a, ac = c - a, ap = p - a;
  glm::dvec3 w;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  const glm::dvec2 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  const glm::dvec2 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  const double vc = d1 * d4 - d3 * d2;
  const double vb = d5 * d2 - d1 * d6;
  const double va = d3 * d6 - d5 * d4;
  if (d1 <= 0.0 && d2 <= 0.0) {
    w = {1, 0, 0};
  } else if (d3 >= 0.0 && d4 <= d3) {
    w = {0, 1, 0};
  } else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    w = {1 - v, v, 0};
  } else if (d6 >= 0.0 && d5 <= d6) {
    w = {0, 0, 1};
  } else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double v = d2 / (d2 - d6);
    w = {1 - v, 0, v};
  } else if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double v = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    w = {0, 1 - v, v};
  } else {
    const double denom = 1.0 / (va + vb + vc);
    const double v = vb * denom, u = vc * denom;
    w = {1 - v - u, v, u};
  }
  if (distance) *distance = glm::length(p - (w.x * a + w.y * b + w.z * c));
  return w;
}

// Whether p lies in the counter-clockwise triangle t, edges and corners included.
inline bool contains(const Tri2& t, const glm::dvec2& p) {
  return cross2(t[1] - t[0], p - t[0]) >= 0.0 && cross2(t[2] - t[1], p - t[1]) >= 0.0 &&
         cross2(t[0] - t[2], p - t[2]) >= 0.0;
}

// Barycentric weights of p in t (unclamped).
inline glm::dvec3 barycentric(const Tri2& t, const glm::dvec2& p) {
  const double area = signed_area2(t);
  const double w0 = cross2(t[2] - t[1], p - t[1]) / area;
  const double w1 = cross2(t[0] - t[2], p - t[2]) / area;
  return {w0, w1, 1.0 - w0 - w1};
}

// The x-range [lo, hi] of triangle t within the horizontal strip y0 <= y <= y1 (closed); false
// when they do not meet. The part of t in the strip is convex, with its corners among t's corners
// in the strip and the points where t's edges cross y0 and y1.
inline bool strip_x_range(const Tri2& t, double y0, double y1, double& lo, double& hi) {
  lo = 1e300;
  hi = -1e300;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 &p = t[k], &q = t[(k + 1) % 3];
    if (p.y >= y0 && p.y <= y1) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    for (double y : {y0, y1}) {
      if ((p.y < y && q.y > y) || (p.y > y && q.y < y)) {
        const double x = p.x + (q.x - p.x) * ((y - p.y) / (q.y - p.y));
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  return lo <= hi;
}

}  // namespace trillium::pipeline::parameterize
