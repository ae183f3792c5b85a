// Ray casting against a scene's triangle meshes with Embree 3 (one RTCDevice and RTCScene per
// RayTracer, geometry id = index of the mesh in the given vector, primitive id = triangle).
// Embree computes in float; positions and directions passed in are rounded to float, hit
// distances come back in the ray's units. The scene is built in Embree's robust mode (no
// optimisations that trade watertightness for speed). Embree reports its errors through one
// device error callback; the first error is rethrown as std::runtime_error by the call that
// caused it (construction, or a query that failed).
//
// Thread safety: intersect() and occluded() may be called from any number of threads at once.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::reference {

struct Hit {
  uint32_t mesh = 0;          // index into the mesh vector
  uint32_t triangle = 0;      // index into that mesh's triangles
  double b1 = 0.0, b2 = 0.0;  // barycentrics: point = (1 - b1 - b2) v0 + b1 v1 + b2 v2
  double t = 0.0;             // distance along the (unit) ray direction
};

class RayTracer {
 public:
  // The vertex and index data are copied into Embree's buffers. threads > 0 caps the threads
  // Embree's BVH build uses (0: Embree's default, every hardware thread).
  explicit RayTracer(const std::vector<pipeline::TriangleMesh>& meshes, int threads = 0);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  // Closest hit with t in [t_near, t_far]; direction unit.
  std::optional<Hit> intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                               double t_near = 0.0, double t_far = INFINITY) const;
  // Whether anything lies along the ray with t in [t_near, t_far].
  bool occluded(const glm::dvec3& origin, const glm::dvec3& direction, double t_near = 0.0,
                double t_far = INFINITY) const;

  // Diagonal of the bounding box of every vertex (metres).
  double extent() const { return extent_; }

 private:
  struct State;
  State* state_;
  double extent_ = 0.0;
};

}  // namespace trillium::reference
