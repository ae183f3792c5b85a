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

// Straddling leaves (cut by the tangent plane) get their own bookkeeping; every other leaf is
// either entirely above the plane (mean = weighted visible fraction, the weights summing to 1)
// or entirely below it (0).
struct Straddle {
  uint32_t leaf;
  float factor;       // fraction of the leaf above the plane (exact)
  float above = 0;    // quadrature weight of its rays
  float visible = 0;  // quadrature weight of its escaping rays
};

constexpr uint32_t kStraddleBit = 0x80000000u;

// Classifies the tree top-down against the tangent plane: a geodesic triangle whose corners are
// all above (below) the plane lies entirely above (below) it, so only the O(2^level) nodes the
// horizon crosses are refined. Calls emit(target, quadrature entry, world direction) for every
// ray, target = leaf index, or kStraddleBit | straddle index. Returns the culled leaf count.
template <class Emit>
uint64_t plan_rays(const LeafQuadrature& q, const SurfaceSample& s,
                   std::vector<Straddle>& straddles, Emit&& emit) {
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(q.level);
  const auto frame = conventions::make_local_frame(s.shading_normal, s.frame_tangent);
  const glm::dvec3 ng = glm::dvec3(frame.to_local(s.geometric_normal));
  const int per_leaf = q.rays_per_leaf();
  const int depth = q.level;
  uint64_t culled = 0;
  auto emit_leaf = [&](uint32_t t) {
    const uint32_t first = t * uint32_t(per_leaf);
    for (int k = 0; k < per_leaf; ++k) emit(t, first + k, frame.to_world(q.directions[first + k]));
  };
  // Explicit stack of (node, first leaf index of its subtree).
  struct Item {
    uint32_t node, first_leaf;
  };
  Item stack[4 * basis::kMaxLevel + 24];
  int top = 0;
  for (int r = basis::kRootCount - 1; r >= 0; --r) {
    stack[top++] = {tree.shape().root_id(r), static_cast<uint32_t>(r * basis::pow4(depth))};
  }
  while (top > 0) {
    const Item it = stack[--top];
    double sgn[3];
    int up = 0;
    for (int k = 0; k < 3; ++k) {
      sgn[k] = glm::dot(tree.corner(it.node, k), ng);
      up += sgn[k] > 0;
    }
    const int d = tree.node_depth(it.node);
    const uint32_t leaves = static_cast<uint32_t>(basis::pow4(depth - d));
    if (up == 0) {
      culled += leaves;
      continue;
    }
    if (up == 3) {
      for (uint32_t t = it.first_leaf; t < it.first_leaf + leaves; ++t) emit_leaf(t);
      continue;
    }
    if (d < depth) {
      for (int c = 3; c >= 0; --c) {
        stack[top++] = {tree.child(it.node, c),
                        it.first_leaf + static_cast<uint32_t>(c) * leaves / 4};
      }
      continue;
    }
    // A straddling leaf: exact area above the plane, rays only from its part above.
    const uint32_t t = it.first_leaf;
    const glm::dvec3 c[3] = {tree.corner(it.node, 0), tree.corner(it.node, 1),
                             tree.corner(it.node, 2)};
    glm::dvec3 centre;
    const uint32_t index = static_cast<uint32_t>(straddles.size());
    straddles.push_back(
        {t, static_cast<float>(clipped_area(c, sgn, &centre) / tree.area(it.node))});
    const uint32_t first = t * uint32_t(per_leaf);
    bool any = false;
    for (int k = 0; k < per_leaf; ++k) {
      const glm::vec3& dl = q.directions[first + k];
      if (glm::dot(glm::dvec3(dl), ng) > 0.0) {
        emit(kStraddleBit | index, first + k, frame.to_world(dl));
        any = true;
      }
    }
    // A sliver that no quadrature point reaches: one ray through the clipped part's centre
    // stands for all of it.
    if (!any) emit(kStraddleBit | index, first, frame.to_world(glm::vec3(centre)));
  }
  return culled;
}

}  // namespace

void bake_visibility(const EmbreeScene& scene, const LeafQuadrature& q, const SurfaceSample& s,
                     std::span<float> leaf_means, VisibilityCounters* counters) {
  std::fill(leaf_means.begin(), leaf_means.end(), 0.0f);
  const glm::vec3 org = offset_ray_origin(s.position, s.geometric_normal);
  std::vector<Straddle> straddles;
  RTCRay rays[kStream];
  uint32_t target[kStream], entry[kStream];
  size_t count = 0;
  uint64_t traced = 0, blocked = 0;
  auto flush = [&] {
    scene.occluded(std::span<RTCRay>(rays, count), /*coherent=*/true);
    for (size_t i = 0; i < count; ++i) {
      blocked += rays[i].tfar < 0.0f;
      if (target[i] & kStraddleBit) {
        Straddle& st = straddles[target[i] & ~kStraddleBit];
        st.above += q.weights[entry[i]];
        if (rays[i].tfar >= 0.0f) st.visible += q.weights[entry[i]];
      } else if (rays[i].tfar >= 0.0f) {
        leaf_means[target[i]] += q.weights[entry[i]];
      }
    }
    traced += count;
    count = 0;
  };
  const uint64_t culled =
      plan_rays(q, s, straddles, [&](uint32_t t, uint32_t e, const glm::vec3& d) {
        rays[count] = make_ray(org, d);
        target[count] = t;
        entry[count] = e;
        if (++count == kStream) flush();
      });
  if (count) flush();
  for (const Straddle& st : straddles) {
    leaf_means[st.leaf] =
        st.above > 0.0f ? st.factor * std::min(1.0f, st.visible / st.above) : 0.0f;
  }
  if (counters) {
    counters->rays += traced;
    counters->blocked += blocked;
    counters->leaves_culled += culled;
  }
}

void generate_visibility_rays(const LeafQuadrature& q, const SurfaceSample& s,
                              std::vector<RTCRay>& rays) {
  std::vector<Straddle> straddles;
  const glm::vec3 org = offset_ray_origin(s.position, s.geometric_normal);
  plan_rays(q, s, straddles,
            [&](uint32_t, uint32_t, const glm::vec3& d) { rays.push_back(make_ray(org, d)); });
}

}  // namespace trillium::pipeline
