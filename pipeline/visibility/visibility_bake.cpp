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

// A convex spherical polygon (at most 5 corners: a triangle cut by two great circles).
struct Polygon {
  glm::dvec3 p[5];
  int count = 0;
};

// The part of `in` where d . n > 0 (strictly above the plane through the origin with normal n).
Polygon clip(const Polygon& in, const glm::dvec3& n) {
  Polygon out;
  for (int i = 0; i < in.count; ++i) {
    const int j = (i + 1) % in.count;
    const double si = glm::dot(in.p[i], n), sj = glm::dot(in.p[j], n);
    if (si > 0) out.p[out.count++] = in.p[i];
    if ((si > 0) != (sj > 0)) {
      // The arc's crossing of the plane: a positive combination of the two corners.
      const glm::dvec3 x = si * in.p[j] - sj * in.p[i];
      out.p[out.count++] = glm::normalize(si > 0 ? x : -x);
    }
  }
  return out;
}

// Area of a convex polygon (a fan from its first corner), and a direction inside it.
double polygon_area(const Polygon& poly, glm::dvec3* centre) {
  if (poly.count < 3) {
    *centre = poly.count ? poly.p[0] : glm::dvec3(0, 0, 1);
    return 0.0;
  }
  double area = 0;
  glm::dvec3 sum = poly.p[0];
  for (int k = 1; k + 1 < poly.count; ++k) {
    area += basis::solid_angle(poly.p[0], poly.p[k], poly.p[k + 1]);
  }
  for (int k = 1; k < poly.count; ++k) sum += poly.p[k];
  *centre = glm::normalize(sum);
  return area;
}

// Leaves cut by either plane get their own bookkeeping; every other leaf lies in one region:
// traced (mean = weighted visible fraction, the weights summing to 1), wedge (0) or filled (1).
struct Straddle {
  uint32_t leaf;
  float factor;       // fraction of the leaf in the traced region (exact)
  float fill;         // fraction of the leaf below the shading horizon, where V = fill value
  float above = 0;    // quadrature weight of its rays
  float visible = 0;  // quadrature weight of its escaping rays
};

constexpr uint32_t kStraddleBit = 0x80000000u;

// Where a node lies, from its corners (a geodesic triangle whose corners are all on one side of
// a great circle lies entirely on that side).
enum class Region { kTraced, kWedge, kFilled, kStraddles };

Region classify(const glm::dvec3 (&c)[3], const glm::dvec3& ng, bool fill) {
  int up_g = 0, up_s = 0;
  for (int k = 0; k < 3; ++k) {
    up_g += glm::dot(c[k], ng) > 0;
    up_s += c[k].z > 0;
  }
  if (!fill) return up_g == 3 ? Region::kTraced : up_g == 0 ? Region::kWedge : Region::kStraddles;
  if (up_s == 0) return Region::kFilled;
  if (up_s == 3 && up_g == 3) return Region::kTraced;
  if (up_s == 3 && up_g == 0) return Region::kWedge;
  return Region::kStraddles;
}

// Classifies the tree top-down against the two planes, so only the O(2^level) nodes the
// horizons cross are refined. Calls emit(target, quadrature entry, world direction) for every
// ray, target = leaf index, or kStraddleBit | straddle index; filled(leaf) for every leaf
// entirely below the shading horizon. Returns the count of leaves that cost no rays.
template <class Emit, class Filled>
uint64_t plan_rays(const LeafQuadrature& q, const SurfaceSample& s, VisibilityFill fill_mode,
                   std::vector<Straddle>& straddles, Emit&& emit, Filled&& filled) {
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(q.level);
  const auto frame = conventions::make_local_frame(s.shading_normal, s.frame_tangent);
  const glm::dvec3 ng = glm::dvec3(frame.to_local(s.geometric_normal));
  const bool fill = fill_mode == VisibilityFill::kOneBelowShadingHorizon;
  const glm::dvec3 nz(0.0, 0.0, 1.0);
  const int per_leaf = q.rays_per_leaf();
  const int depth = q.level;
  uint64_t culled = 0;
  auto emit_leaf = [&](uint32_t t) {
    const uint32_t first = t * uint32_t(per_leaf);
    for (int k = 0; k < per_leaf; ++k) emit(t, first + k, frame.to_world(q.directions[first + k]));
  };
  auto traced = [&](const glm::vec3& d) {
    return glm::dot(glm::dvec3(d), ng) > 0.0 && (!fill || d.z > 0.0f);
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
    const glm::dvec3 c[3] = {tree.corner(it.node, 0), tree.corner(it.node, 1),
                             tree.corner(it.node, 2)};
    const int d = tree.node_depth(it.node);
    const uint32_t leaves = static_cast<uint32_t>(basis::pow4(depth - d));
    const Region region = classify(c, ng, fill);
    if (region == Region::kWedge || region == Region::kFilled) {
      culled += leaves;
      if (region == Region::kFilled) {
        for (uint32_t t = it.first_leaf; t < it.first_leaf + leaves; ++t) filled(t);
      }
      continue;
    }
    if (region == Region::kTraced) {
      for (uint32_t t = it.first_leaf; t < it.first_leaf + leaves; ++t) emit_leaf(t);
      continue;
    }
    if (d < depth) {
      for (int k = 3; k >= 0; --k) {
        stack[top++] = {tree.child(it.node, k),
                        it.first_leaf + static_cast<uint32_t>(k) * leaves / 4};
      }
      continue;
    }
    // A straddling leaf: exact areas of its traced part and of its filled part, rays only from
    // the traced part.
    const uint32_t t = it.first_leaf;
    Polygon tri;
    tri.count = 3;
    for (int k = 0; k < 3; ++k) tri.p[k] = c[k];
    glm::dvec3 centre, unused;
    Polygon part = clip(tri, ng);
    double fill_area = 0.0;
    if (fill) {
      const Polygon above_shading = clip(tri, nz);
      fill_area = tree.area(it.node) - polygon_area(above_shading, &unused);
      part = clip(part, nz);
    }
    const double traced_area = polygon_area(part, &centre);
    const uint32_t index = static_cast<uint32_t>(straddles.size());
    straddles.push_back({t, static_cast<float>(traced_area / tree.area(it.node)),
                         static_cast<float>(std::max(fill_area, 0.0) / tree.area(it.node))});
    const uint32_t first = t * uint32_t(per_leaf);
    bool any = false;
    for (int k = 0; k < per_leaf; ++k) {
      const glm::vec3& dl = q.directions[first + k];
      if (traced(dl)) {
        emit(kStraddleBit | index, first + k, frame.to_world(dl));
        any = true;
      }
    }
    // A sliver that no quadrature point reaches: one ray through the clipped part's centre
    // stands for all of it.
    if (!any && traced_area > 0.0) {
      emit(kStraddleBit | index, first, frame.to_world(glm::vec3(centre)));
    }
  }
  return culled;
}

}  // namespace

void bake_visibility(const EmbreeScene& scene, const LeafQuadrature& q, const SurfaceSample& s,
                     std::span<float> leaf_means, VisibilityCounters* counters,
                     VisibilityFill fill) {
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
  const uint64_t culled = plan_rays(
      q, s, fill, straddles,
      [&](uint32_t t, uint32_t e, const glm::vec3& d) {
        rays[count] = make_ray(org, d);
        target[count] = t;
        entry[count] = e;
        if (++count == kStream) flush();
      },
      [&](uint32_t t) { leaf_means[t] = 1.0f; });
  if (count) flush();
  for (const Straddle& st : straddles) {
    leaf_means[st.leaf] =
        st.fill + (st.above > 0.0f ? st.factor * std::min(1.0f, st.visible / st.above) : 0.0f);
  }
  if (counters) {
    counters->rays += traced;
    counters->blocked += blocked;
    counters->leaves_culled += culled;
  }
}

void generate_visibility_rays(const LeafQuadrature& q, const SurfaceSample& s,
                              std::vector<RTCRay>& rays, VisibilityFill fill) {
  std::vector<Straddle> straddles;
  const glm::vec3 org = offset_ray_origin(s.position, s.geometric_normal);
  plan_rays(
      q, s, fill, straddles,
      [&](uint32_t, uint32_t, const glm::vec3& d) { rays.push_back(make_ray(org, d)); },
      [](uint32_t) {});
}

}  // namespace trillium::pipeline
