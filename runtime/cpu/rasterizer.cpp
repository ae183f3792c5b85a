#include "runtime/cpu/rasterizer.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace trillium::cpu {
namespace {

constexpr int kSubpixelBits = 8;
constexpr double kSubpixel = double(1 << kSubpixelBits);

struct ClipVertex {
  glm::vec4 clip;     // (x, y, z, w) as the vertex shader writes it
  glm::vec3 weights;  // barycentric weights of the original triangle's vertices
};

struct Snapped {
  int64_t x, y;  // window coordinates in 1/256 pixel, y up
  float z;       // depth near / w
  float inv_w;
  glm::vec3 weights;
};

int64_t edge(const Snapped& a, const Snapped& b, int64_t px, int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Top or left edge of a counter-clockwise (y up) triangle.
bool top_left(const Snapped& a, const Snapped& b) {
  const int64_t dx = b.x - a.x, dy = b.y - a.y;
  return dy < 0 || (dy == 0 && dx < 0);
}

}  // namespace

IdBuffer rasterize(std::span<const gpu::RenderVertex> vertices,
                   std::span<const glm::uvec4> triangles, const gpu::RenderFrame& f,
                   float near_plane) {
  IdBuffer out;
  out.width = int(f.target.width);
  out.height = int(f.target.height);
  const size_t n = size_t(out.width) * size_t(out.height);
  out.ids.assign(n, 0u);
  out.depth.assign(n, 0.0f);
  out.barycentrics.assign(n, glm::vec3(0.0f));
  const glm::vec3 cam(f.camera_position), fw(f.camera_forward), rt(f.camera_right), up(f.camera_up);
  const double W = out.width, H = out.height;
  for (size_t tri = 0; tri < triangles.size(); ++tri) {
    const glm::uvec4 t = triangles[tri];
    ClipVertex v[3];
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 d = glm::vec3(vertices[t[k]].position) - cam;
      const float xc = glm::dot(d, rt), yc = glm::dot(d, up), zc = glm::dot(d, fw);
      v[k].clip = glm::vec4(xc / f.image.x, yc / f.image.y, near_plane, zc);
      v[k].weights = glm::vec3(0.0f);
      v[k].weights[k] = 1.0f;
    }
    // Clip against the near plane w >= near (z_clip = near <= w).
    ClipVertex poly[4];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      const ClipVertex& a = v[k];
      const ClipVertex& b = v[(k + 1) % 3];
      const float da = a.clip.w - near_plane, db = b.clip.w - near_plane;
      if (da >= 0.0f) poly[count++] = a;
      if ((da >= 0.0f) != (db >= 0.0f)) {
        const float s = da / (da - db);
        ClipVertex c;
        c.clip = a.clip + (b.clip - a.clip) * s;
        c.weights = a.weights + (b.weights - a.weights) * s;
        if (count < 4) poly[count++] = c;
      }
    }
    if (count < 3) continue;
    Snapped s[4];
    for (int k = 0; k < count; ++k) {
      const glm::vec4& c = poly[k].clip;
      const double xn = double(c.x) / double(c.w), yn = double(c.y) / double(c.w);
      const double xw = (xn * 0.5 + 0.5) * W, yw = (yn * 0.5 + 0.5) * H;
      s[k].x = static_cast<int64_t>(std::llround(xw * kSubpixel));
      s[k].y = static_cast<int64_t>(std::llround(yw * kSubpixel));
      s[k].z = near_plane / c.w;
      s[k].inv_w = 1.0f / c.w;
      s[k].weights = poly[k].weights;
    }
    for (int fan = 1; fan + 1 < count; ++fan) {
      Snapped a = s[0], b = s[fan], c = s[fan + 1];
      int64_t area = edge(a, b, c.x, c.y);
      if (area == 0) continue;
      if (area < 0) {
        std::swap(b, c);
        area = -area;
      }
      const int64_t minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
      const int64_t miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
      // Sample centres (i + 0.5, j + 0.5) in window coordinates.
      const int i0 = std::max(0, int((minx - 128) >> kSubpixelBits));
      const int i1 = std::min(out.width - 1, int((maxx - 128) >> kSubpixelBits) + 1);
      const int j0 = std::max(0, int((miny - 128) >> kSubpixelBits));
      const int j1 = std::min(out.height - 1, int((maxy - 128) >> kSubpixelBits) + 1);
      const bool tl_bc = top_left(b, c), tl_ca = top_left(c, a), tl_ab = top_left(a, b);
      for (int j = j0; j <= j1; ++j) {
        const int64_t py = (int64_t(j) << kSubpixelBits) + 128;
        for (int i = i0; i <= i1; ++i) {
          const int64_t px = (int64_t(i) << kSubpixelBits) + 128;
          const int64_t e0 = edge(b, c, px, py), e1 = edge(c, a, px, py), e2 = edge(a, b, px, py);
          if (e0 < 0 || e1 < 0 || e2 < 0) continue;
          if ((e0 == 0 && !tl_bc) || (e1 == 0 && !tl_ca) || (e2 == 0 && !tl_ab)) continue;
          const double l0 = double(e0) / double(area), l1 = double(e1) / double(area),
                       l2 = double(e2) / double(area);
          const float z = float(l0 * a.z + l1 * b.z + l2 * c.z);
          const size_t at = size_t(out.height - 1 - j) * size_t(out.width) + size_t(i);
          if (!(z > out.depth[at])) continue;
          out.depth[at] = z;
          out.ids[at] = uint32_t(tri) + 1u;
          const double q0 = l0 * a.inv_w, q1 = l1 * b.inv_w, q2 = l2 * c.inv_w;
          const double qs = q0 + q1 + q2;
          const glm::dvec3 w = (glm::dvec3(a.weights) * q0 + glm::dvec3(b.weights) * q1 +
                                glm::dvec3(c.weights) * q2) /
                               qs;
          out.barycentrics[at] = glm::vec3(w);
        }
      }
    }
  }
  return out;
}

}  // namespace trillium::cpu
