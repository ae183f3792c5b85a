#include "pipeline/visibility/visibility_bake.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "format/basis/geodesic_tree.h"
#include "format/basis/spherical_triangle.h"
#include "format/conventions/local_frame.h"
#include "pipeline/raytrace/ray_offset.h"

namespace trillium::pipeline {
namespace {

constexpr size_t kStream = 1024;

RTCRay make_ray(const glm::vec3& org, const glm::vec3& dir) {
  RTCRay r;
  r.org_x = org.x, r.org_y = org.y, r.org_z = org.z;
  r.dir_x = dir.x, r.dir_y = dir.y, r.dir_z = dir.z;
  r.tnear = 0.0f;
  r.tfar = std::numeric_limits<float>::infinity();
  r.time = 0.0f;
  r.mask = 0xffffffffu;
  r.id = 0;
  r.flags = 0;
  return r;
}

// Area of the part of spherical triangle (a, b, c) where d . n > 0, and a direction inside that
// part. The part is convex (a triangle cut by a great circle), so a fan from its first vertex
// gives the area. s_* = corner . n.
double clipped_area(const glm::dvec3 (&c)[3], const double (&s)[3], glm::dvec3* centre) {
  glm::dvec3 poly[4];
  int count = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (s[i] > 0) poly[count++] = c[i];
    if ((s[i] > 0) != (s[j] > 0)) {
      // The arc's crossing of the plane: a positive combination of the two corners.
      const glm::dvec3 p = s[i] * c[j] - s[j] * c[i];
      poly[count++] = glm::normalize(s[i] > 0 ? p : -p);
    }
  }
  double area = 0;
  glm::dvec3 sum = poly[0];
  for (int k = 1; k + 1 < count; ++k) area += basis::solid_angle(poly[0], poly[k], poly[k + 1]);
  for (int k = 1; k < count; ++k) sum += poly[k];
  *centre = glm::normalize(sum);
  return area;
}

// Visits every ray of a sample: emit(leaf, quadrature entry, world direction); sets factor[t] to
// the fraction of leaf t above the geometric tangent plane. Returns the culled leaf count.
template <class Emit>
uint64_t plan_rays(const LeafQuadrature& q, const SurfaceSample& s, std::span<float> factor,
                   Emit&& emit) {
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(q.level);
  const auto frame = conventions::make_local_frame(s.shading_normal, s.frame_tangent);
  const glm::dvec3 ng_local = glm::dvec3(frame.to_local(s.geometric_normal));
  const int per_leaf = q.rays_per_leaf();
  uint64_t culled = 0;
  for (uint32_t t = 0; t < q.leaf_count(); ++t) {
    double sgn[3];
    int up = 0;
    for (int k = 0; k < 3; ++k) {
      sgn[k] = glm::dot(glm::dvec3(q.corners[3 * t + k]), ng_local);
      up += sgn[k] > 0;
    }
    factor[t] = 0.0f;
    if (up == 0) {  // a geodesic triangle with all corners below the plane lies below it
      ++culled;
      continue;
    }
    const uint32_t first = t * per_leaf;
    if (up == 3) {
      factor[t] = 1.0f;
      for (int k = 0; k < per_leaf; ++k)
        emit(t, first + k, frame.to_world(q.directions[first + k]));
      continue;
    }
    const uint32_t node = tree.leaf_node(t);
    const glm::dvec3 c[3] = {tree.corner(node, 0), tree.corner(node, 1), tree.corner(node, 2)};
    glm::dvec3 centre;
    factor[t] = static_cast<float>(clipped_area(c, sgn, &centre) / tree.area(node));
    bool any = false;
    for (int k = 0; k < per_leaf; ++k) {
      const glm::vec3& dl = q.directions[first + k];
      if (glm::dot(glm::dvec3(dl), ng_local) > 0.0) {
        emit(t, first + k, frame.to_world(dl));
        any = true;
      }
    }
    // A sliver that no quadrature point reaches: one ray through the clipped part's centre
    // stands for all of it.
    if (!any) emit(t, first, frame.to_world(glm::vec3(centre)));
  }
  return culled;
}

}  // namespace

void bake_visibility(const EmbreeScene& scene, const LeafQuadrature& q, const SurfaceSample& s,
                     std::span<float> leaf_means, VisibilityCounters* counters) {
  const uint32_t leaves = q.leaf_count();
  std::vector<float> factor(leaves), above(leaves, 0.0f), visible(leaves, 0.0f);
  const glm::vec3 org = offset_ray_origin(s.position, s.geometric_normal);
  std::vector<RTCRay> rays;
  std::vector<uint32_t> leaf_of, weight_of;  // per ray in the stream: leaf, quadrature entry
  rays.reserve(kStream);
  leaf_of.reserve(kStream);
  weight_of.reserve(kStream);
  uint64_t traced = 0;
  auto flush = [&] {
    scene.occluded(rays, /*coherent=*/true);
    for (size_t i = 0; i < rays.size(); ++i) {
      if (rays[i].tfar >= 0.0f) visible[leaf_of[i]] += q.weights[weight_of[i]];
    }
    traced += rays.size();
    rays.clear();
    leaf_of.clear();
    weight_of.clear();
  };
  const uint64_t culled =
      plan_rays(q, s, factor, [&](uint32_t t, uint32_t entry, const glm::vec3& d) {
        rays.push_back(make_ray(org, d));
        leaf_of.push_back(t);
        weight_of.push_back(entry);
        above[t] += q.weights[entry];
        if (rays.size() == kStream) flush();
      });
  if (!rays.empty()) flush();
  for (uint32_t t = 0; t < leaves; ++t) {
    leaf_means[t] = above[t] > 0.0f ? factor[t] * std::min(1.0f, visible[t] / above[t]) : 0.0f;
  }
  if (counters) {
    counters->rays += traced;
    counters->leaves_culled += culled;
  }
}

void generate_visibility_rays(const LeafQuadrature& q, const SurfaceSample& s,
                              std::vector<RTCRay>& rays) {
  std::vector<float> factor(q.leaf_count());
  const glm::vec3 org = offset_ray_origin(s.position, s.geometric_normal);
  plan_rays(q, s, factor,
            [&](uint32_t, uint32_t, const glm::vec3& d) { rays.push_back(make_ray(org, d)); });
}

}  // namespace trillium::pipeline
