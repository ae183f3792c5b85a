// The ground's atlas: one planar chart whose texture covers a square around the objects.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "pipeline/parameterize/atlas_internal.h"
#include "pipeline/parameterize/segmentation.h"

namespace trillium::pipeline::parameterize {

Atlas build_ground_atlas(const TriangleMesh& mesh, const glm::dvec3& focus_min,
                         const glm::dvec3& focus_max, const AtlasOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  validate_options(options);
  const MeshGraph g = build_mesh_graph(mesh);
  glm::dvec3 n(0.0);
  for (size_t f = 0; f < g.face_count(); ++f) n += g.area[f] * g.normal[f];
  n = glm::normalize(n);
  for (size_t f = 0; f < g.face_count(); ++f) {
    if (glm::length(g.normal[f] - n) > 1e-3)
      throw std::invalid_argument(fmt::format(
          "{}: face {}: the ground must be planar (normal ({}, {}, {}) against the mean ({}, {}, "
          "{}))",
          mesh.name, f, g.normal[f].x, g.normal[f].y, g.normal[f].z, n.x, n.y, n.z));
  }
  // In-plane basis (u, v, n) right-handed; u follows world +X where it can (for the usual +Y
  // ground: u = +X, v = -Z, so texture rows advance towards -Z).
  const glm::dvec3 ref = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
  const glm::dvec3 u = glm::normalize(ref - glm::dot(ref, n) * n);
  const glm::dvec3 v = glm::cross(n, u);

  glm::dvec2 glo(1e300), ghi(-1e300);
  double dlo = 1e300, dhi = -1e300;
  for (const auto& c : g.corners) {
    for (uint32_t k : c) {
      const glm::dvec3& p = g.position[k];
      glo = glm::min(glo, glm::dvec2(glm::dot(p, u), glm::dot(p, v)));
      ghi = glm::max(ghi, glm::dvec2(glm::dot(p, u), glm::dot(p, v)));
      dlo = std::min(dlo, glm::dot(p, n));
      dhi = std::max(dhi, glm::dot(p, n));
    }
  }
  const glm::dvec2 gsize = ghi - glo;
  if (dhi - dlo > 1e-5 * std::max(gsize.x, gsize.y))
    throw std::invalid_argument(
        fmt::format("{}: the ground must be planar (its vertices span {} m along the normal)",
                    mesh.name, dhi - dlo));

  // The textured region: a square of ground_extent times the objects' largest side around their
  // centre, moved (not cut) to lie on the ground where the ground is larger than it.
  glm::dvec2 side = gsize, centre = 0.5 * (glo + ghi);
  if (focus_min.x <= focus_max.x && focus_min.y <= focus_max.y && focus_min.z <= focus_max.z) {
    const glm::dvec3 e = focus_max - focus_min;
    const double square = options.ground_extent * std::max({e.x, e.y, e.z, 1e-6});
    const glm::dvec3 fc = 0.5 * (focus_min + focus_max);
    side = glm::min(glm::dvec2(square), gsize);
    centre = glm::clamp(glm::dvec2(glm::dot(fc, u), glm::dot(fc, v)), glo + 0.5 * side,
                        ghi - 0.5 * side);
  }
  int resolution = options.ground_resolution > 0 ? options.ground_resolution : options.resolution;
  if (options.ground_resolution <= 0 && options.texels_per_metre > 0.0)
    resolution = static_cast<int>(std::ceil(std::max(side.x, side.y) * options.texels_per_metre));
  resolution = std::clamp(resolution, 1, options.max_resolution);
  const double h = std::max(side.x, side.y) / resolution;  // square texels
  const int width = std::max(1, static_cast<int>(std::ceil(side.x / h - 1e-9)));
  const int height = std::max(1, static_cast<int>(std::ceil(side.y / h - 1e-9)));
  const glm::dvec2 lo = centre - 0.5 * glm::dvec2(width * h, height * h);
  const double s = 1.0 / h;

  Segmentation seg;
  seg.face_chart.assign(g.face_count(), 0);
  seg.axis = {n};
  seg.u = {u};
  seg.v = {v};
  std::vector<glm::vec3> normals = mesh.normals;
  if (normals.size() != mesh.vertex_count()) normals.assign(mesh.vertex_count(), glm::vec3(n));
  ChartLayout L = layout_charts(g, seg, normals);
  // The generic layout turns the chart to its bounding rectangle; the ground keeps (u, v) so
  // that texel (0, 0) is the region's corner: q = s * local + kPad = s * ((p.u, p.v) - lo).
  for (size_t i = 0; i < L.local.size(); ++i) {
    const glm::dvec3& p = g.position[L.source_vertex[i]];
    L.local[i] = glm::dvec2(glm::dot(p, u), glm::dot(p, v)) - lo - glm::dvec2(kPad / s);
  }
  L.tangent[0] = u;
  L.size[0] = glm::dvec2(width, height) / s;
  L.max_tangent_alignment = 0.0;
  for (uint32_t src : L.source_vertex)
    L.max_tangent_alignment =
        std::max(L.max_tangent_alignment, std::abs(glm::dot(u, glm::dvec3(normals[src]))));

  Footprint fp;
  fp.w = width;
  fp.h = height;
  fp.bits.assign(static_cast<size_t>(width) * height, 1);
  const std::vector<const Footprint*> footprints = {&fp};
  const std::vector<ChartPlacement> placements = {{0, 0, width, height, 0, 0, 0}};
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  Atlas atlas =
      assemble_atlas(mesh, normals, g, L, s, width, height, footprints, placements, arena);
  measure_density(atlas, g);
  atlas.stats.grown_charts = 1;
  atlas.stats.segmentation_passes = 0;
  atlas.stats.max_tangent_alignment = L.max_tangent_alignment;
  atlas.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return atlas;
}

std::vector<Atlas> build_atlases(const std::vector<TriangleMesh>& meshes,
                                 const AtlasOptions& options) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const TriangleMesh& m : meshes) {
    if (m.is_ground) continue;
    for (const glm::vec3& p : m.positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
  }
  std::vector<Atlas> out;
  out.reserve(meshes.size());
  for (const TriangleMesh& m : meshes)
    out.push_back(m.is_ground ? build_ground_atlas(m, lo, hi, options) : build_atlas(m, options));
  return out;
}

}  // namespace trillium::pipeline::parameterize
