// The Embree 3 scene of a set of triangle meshes, shared by the visibility bake and the
// reference renderer. One device per scene, errors through one callback (they throw), robust
// (watertight) intersection, so occlusion answers do not depend on the BVH or the thread count.
//
// Geometry id g of a hit is the index of the mesh in the span given to the constructor,
// primitive id the triangle. Embree computes in float: positions and directions passed in are
// rounded to float, hit distances come back in the ray's units. Embree's first error is rethrown
// as std::runtime_error by construction or check().
//
// Thread safety: the queries may be called from any number of threads at once.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline {

struct Hit {
  uint32_t mesh = 0;          // index into the mesh span
  uint32_t triangle = 0;      // index into that mesh's triangles
  double b1 = 0.0, b2 = 0.0;  // barycentrics: point = (1 - b1 - b2) v0 + b1 v1 + b2 v2
  double t = 0.0;             // distance along the (unit) ray direction
};

class EmbreeScene {
 public:
  // The vertex and index data are copied into Embree's buffers. build_threads > 0 caps the
  // threads Embree's BVH build uses (0: Embree's default, every hardware thread).
  explicit EmbreeScene(std::span<const TriangleMesh> meshes, int build_threads = 0);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCDevice device() const { return device_; }
  glm::vec3 bounds_min() const { return lo_; }
  glm::vec3 bounds_max() const { return hi_; }
  // Diagonal of the bounding box of every vertex (metres; 0 without meshes).
  double extent() const;

  // Stream occlusion query over rays whose org, dir, tnear, tfar, mask, flags are set; on return
  // an occluded ray has tfar = -inf. `coherent`: the rays share an origin (the bake).
  void occluded(std::span<RTCRay> rays, bool coherent) const;

  // Closest hit with t in [t_near, t_far]; direction unit.
  std::optional<Hit> intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                               double t_near = 0.0, double t_far = INFINITY) const;
  // Whether anything lies along the ray with t in [t_near, t_far].
  bool occluded(const glm::dvec3& origin, const glm::dvec3& direction, double t_near = 0.0,
                double t_far = INFINITY) const;

  // Throws the first error Embree reported, if any.
  void check() const;

  struct ErrorState {
    std::atomic<bool> failed{false};
    mutable std::mutex mutex;
    std::string message;
  };

 private:
  mutable ErrorState errors_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  glm::vec3 lo_{0.0f}, hi_{0.0f};
  bool empty_ = true;
};

}  // namespace trillium::pipeline
