#include "pipeline/reference/integrator.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace trillium::reference {
namespace {

double max_abs(const glm::dvec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

bool is_black(const glm::dvec3& c) {
  return c.x == 0.0 && c.y == 0.0 && c.z == 0.0;
}

double power_heuristic(double a, double b) {
  const double a2 = a * a, b2 = b * b;
  return a2 / (a2 + b2);
}

}  // namespace

DirectLighting::DirectLighting(const pipeline::LoadedScene& scene,
                               const pipeline::EmbreeScene& tracer, const Lighting& lighting)
    : scene_(scene), tracer_(tracer), lighting_(lighting) {}

double DirectLighting::ray_offset(const glm::dvec3& position, const pipeline::Hit& hit) const {
  const pipeline::TriangleMesh& mesh = scene_.meshes[hit.mesh];
  const glm::uvec3 tri = mesh.triangles[hit.triangle];
  double m = max_abs(position);
  for (int k = 0; k < 3; ++k) m = std::max(m, max_abs(glm::dvec3(mesh.positions[tri[k]])));
  return kOffsetRelative * m + kOffsetExtent * tracer_.extent();
}

DirectLighting::Result DirectLighting::trace(const glm::dvec3& origin, const glm::dvec3& direction,
                                             const ShadeSample& u) const {
  const std::optional<pipeline::Hit> hit = tracer_.intersect(origin, direction);
  if (!hit) return {lighting_.radiance(direction), false};
  const SurfacePoint sp = make_surface_point(scene_, *hit, direction);
  return {shade(sp, *hit, -direction, u), true};
}

glm::dvec3 DirectLighting::shade(const SurfacePoint& sp, const pipeline::Hit& hit,
                                 const glm::dvec3& wo, const ShadeSample& u) const {
  const glm::dvec3 wo_local = sp.frame.to_local(wo);
  if (wo_local.z <= 0.0) return glm::dvec3(0.0);
  const glm::dvec3 origin = sp.position + ray_offset(sp.position, hit) * sp.geometric_normal;
  glm::dvec3 sum(0.0);

  // Light sampling.
  const LightSample ls = lighting_.sample(u.light, u.light_aux);
  if (ls.pdf > 0.0 && !is_black(ls.radiance) && glm::dot(ls.direction, sp.geometric_normal) > 0.0) {
    const glm::dvec3 wi = sp.frame.to_local(ls.direction);
    if (wi.z > 0.0) {
      const glm::dvec3 f = sp.brdf.eval(wo_local, wi);
      if (!is_black(f) && !tracer_.occluded(origin, ls.direction)) {
        const double w = power_heuristic(ls.pdf, sp.brdf.pdf(wo_local, wi));
        sum += f * ls.radiance * (wi.z * w / ls.pdf);
      }
    }
  }

  // BRDF sampling.
  const brdf::Sample bs = sp.brdf.sample(wo_local, u.lobe.x, u.brdf);
  if (bs.valid()) {
    const glm::dvec3 dir = glm::normalize(sp.frame.to_world(bs.wi));
    if (glm::dot(dir, sp.geometric_normal) > 0.0) {
      const glm::dvec3 l = lighting_.radiance(dir);
      const glm::dvec3 f = sp.brdf.eval(wo_local, bs.wi);
      if (!is_black(l) && !is_black(f) && !tracer_.occluded(origin, dir)) {
        const double w = power_heuristic(bs.pdf, lighting_.pdf(dir));
        sum += f * l * (bs.wi.z * w / bs.pdf);
      }
    }
  }
  return sum;
}

}  // namespace trillium::reference
