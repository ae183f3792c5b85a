#include "pipeline/raytrace/embree_scene.h"

#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <glm/common.hpp>
#include <string>

namespace trillium::pipeline {
namespace {

// Embree calls this from inside its own (C) frames, so it only records the error; the caller
// checks after each API call and throws from C++.
void on_embree_error(void* user, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE) return;
  auto* self = static_cast<EmbreeScene::ErrorState*>(user);
  std::lock_guard lock(self->mutex);
  if (self->message.empty()) {
    self->message = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
  }
  self->failed.store(true);
}

}  // namespace

EmbreeScene::EmbreeScene(std::span<const TriangleMesh> meshes) {
  device_ = rtcNewDevice("verbose=0");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, on_embree_error, &errors_);
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  lo_ = glm::vec3(std::numeric_limits<float>::infinity());
  hi_ = -lo_;
  for (size_t g = 0; g < meshes.size(); ++g) {
    const TriangleMesh& m = meshes[g];
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
    for (size_t v = 0; v < m.positions.size(); ++v) {
      std::memcpy(vb + 3 * v, &m.positions[v], 3 * sizeof(float));
      lo_ = glm::min(lo_, m.positions[v]);
      hi_ = glm::max(hi_, m.positions[v]);
    }
    auto* ib = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), m.triangles.size()));
    std::memcpy(ib, m.triangles.data(), m.triangles.size() * 3 * sizeof(uint32_t));
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(g));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(scene_);
  check();
}

void EmbreeScene::check() const {
  if (!errors_.failed.load(std::memory_order_relaxed)) return;
  std::lock_guard lock(errors_.mutex);
  throw std::runtime_error(errors_.message);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::occluded(std::span<RTCRay> rays, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags =
      coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(scene_, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
  check();
}

}  // namespace trillium::pipeline
