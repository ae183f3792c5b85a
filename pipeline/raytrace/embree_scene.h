// The Embree 3 scene of a set of triangle meshes, shared by the visibility bake and the
// reference renderer. One device per scene, errors through one callback (they throw), robust
// (watertight) intersection, so occlusion answers do not depend on the BVH or the thread count.
//
// Geometry id g of a hit is the index of the mesh in the span given to the constructor.
#pragma once

#include <atomic>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline {

class EmbreeScene {
 public:
  explicit EmbreeScene(std::span<const TriangleMesh> meshes);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  RTCDevice device() const { return device_; }
  glm::vec3 bounds_min() const { return lo_; }
  glm::vec3 bounds_max() const { return hi_; }

  // Stream occlusion query over rays whose org, dir, tnear, tfar, mask, flags are set; on return
  // an occluded ray has tfar = -inf. `coherent`: the rays share an origin (the bake).
  void occluded(std::span<RTCRay> rays, bool coherent) const;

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
};

}  // namespace trillium::pipeline
