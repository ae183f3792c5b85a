#include "pipeline/raytrace/embree_scene.h"

#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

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

std::string device_config(int build_threads) {
  std::string config = "verbose=0";
  if (build_threads > 0) config += ",threads=" + std::to_string(build_threads);
  return config;
}

void fill_ray(RTCRay& r, const glm::dvec3& o, const glm::dvec3& d, double t_near, double t_far) {
  r.org_x = float(o.x);
  r.org_y = float(o.y);
  r.org_z = float(o.z);
  r.dir_x = float(d.x);
  r.dir_y = float(d.y);
  r.dir_z = float(d.z);
  r.tnear = float(t_near);
  r.tfar = t_far >= double(std::numeric_limits<float>::max()) ? INFINITY : float(t_far);
  r.time = 0.0f;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
}

}  // namespace

EmbreeScene::EmbreeScene(std::span<const TriangleMesh> meshes, int build_threads) {
  device_ = rtcNewDevice(device_config(build_threads).c_str());
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  try {
    rtcSetDeviceErrorFunction(device_, on_embree_error, &errors_);
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    lo_ = glm::vec3(std::numeric_limits<float>::infinity());
    hi_ = -lo_;
    empty_ = meshes.empty();
    for (size_t g = 0; g < meshes.size(); ++g) {
      const TriangleMesh& m = meshes[g];
      RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                             RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                             m.positions.size()));
      auto* ib = static_cast<uint32_t*>(
          rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(uint32_t), m.triangles.size()));
      check();  // before writing into buffers Embree may have failed to allocate
      for (size_t v = 0; v < m.positions.size(); ++v) {
        std::memcpy(vb + 3 * v, &m.positions[v], 3 * sizeof(float));
        lo_ = glm::min(lo_, m.positions[v]);
        hi_ = glm::max(hi_, m.positions[v]);
      }
      std::memcpy(ib, m.triangles.data(), m.triangles.size() * 3 * sizeof(uint32_t));
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(g));
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene_);
    check();
  } catch (...) {
    if (scene_) rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    throw;
  }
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

double EmbreeScene::extent() const {
  return empty_ ? 0.0 : glm::length(glm::dvec3(hi_) - glm::dvec3(lo_));
}

void EmbreeScene::occluded(std::span<RTCRay> rays, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags =
      coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(scene_, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
  check();
}

std::optional<Hit> EmbreeScene::intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                                          double t_near, double t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill_ray(rh.ray, origin, direction, t_near, t_far);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit h;
  h.mesh = rh.hit.geomID;
  h.triangle = rh.hit.primID;
  h.b1 = rh.hit.u;
  h.b2 = rh.hit.v;
  h.t = rh.ray.tfar;
  return h;
}

bool EmbreeScene::occluded(const glm::dvec3& origin, const glm::dvec3& direction, double t_near,
                           double t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  fill_ray(r, origin, direction, t_near, t_far);
  rtcOccluded1(scene_, &context, &r);
  // Embree marks an occluded ray by setting tfar to -inf.
  return r.tfar < 0.0f;
}

}  // namespace trillium::pipeline
