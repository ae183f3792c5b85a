#include "pipeline/reference/ray_tracer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

namespace trillium::reference {
namespace {

const char* error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "?";
}

}  // namespace

struct RayTracer::State {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Written by the error callback (any thread), read by check().
  std::mutex mutex;
  std::string first_error;

  static void on_error(void* user, RTCError code, const char* message) {
    auto* s = static_cast<State*>(user);
    std::lock_guard<std::mutex> lock(s->mutex);
    if (s->first_error.empty())
      s->first_error = std::string("Embree: ") + error_name(code) + ": " + (message ? message : "");
  }
  void check() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!first_error.empty()) throw std::runtime_error(first_error);
  }
};

RayTracer::RayTracer(const std::vector<pipeline::TriangleMesh>& meshes, int threads)
    : state_(new State) {
  try {
    const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : std::string();
    state_->device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!state_->device) {
      throw std::runtime_error(std::string("Embree: cannot create a device: ") +
                               error_name(rtcGetDeviceError(nullptr)));
    }
    rtcSetDeviceErrorFunction(state_->device, &State::on_error, state_);
    state_->scene = rtcNewScene(state_->device);
    rtcSetSceneFlags(state_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(state_->scene, RTC_BUILD_QUALITY_HIGH);
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (size_t m = 0; m < meshes.size(); ++m) {
      const pipeline::TriangleMesh& mesh = meshes[m];
      RTCGeometry g = rtcNewGeometry(state_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                            RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                            mesh.positions.size()));
      auto* idx = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(unsigned), mesh.triangles.size()));
      state_->check();
      for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        v[3 * i + 0] = p.x;
        v[3 * i + 1] = p.y;
        v[3 * i + 2] = p.z;
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
      }
      for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) idx[3 * t + k] = mesh.triangles[t][k];
      rtcCommitGeometry(g);
      rtcAttachGeometryByID(state_->scene, g, unsigned(m));
      rtcReleaseGeometry(g);
      state_->check();
    }
    rtcCommitScene(state_->scene);
    state_->check();
    extent_ = meshes.empty() ? 0.0 : glm::length(hi - lo);
  } catch (...) {
    if (state_->scene) rtcReleaseScene(state_->scene);
    if (state_->device) rtcReleaseDevice(state_->device);
    delete state_;
    throw;
  }
}

RayTracer::~RayTracer() {
  rtcReleaseScene(state_->scene);
  rtcReleaseDevice(state_->device);
  delete state_;
}

namespace {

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

std::optional<Hit> RayTracer::intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                                        double t_near, double t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill_ray(rh.ray, origin, direction, t_near, t_far);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(state_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit h;
  h.mesh = rh.hit.geomID;
  h.triangle = rh.hit.primID;
  h.b1 = rh.hit.u;
  h.b2 = rh.hit.v;
  h.t = rh.ray.tfar;
  return h;
}

bool RayTracer::occluded(const glm::dvec3& origin, const glm::dvec3& direction, double t_near,
                         double t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  fill_ray(r, origin, direction, t_near, t_far);
  rtcOccluded1(state_->scene, &context, &r);
  // Embree marks an occluded ray by setting tfar to -inf.
  return r.tfar < 0.0f;
}

}  // namespace trillium::reference
