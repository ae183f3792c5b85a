#include "pipeline/reference/lighting.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "format/conventions/environment_mapping.h"
#include "format/conventions/local_frame.h"
#include "pipeline/brdf/warp.h"

namespace trillium::reference {
namespace {

using conventions::kPi;

double weight_of(const glm::dvec3& c) {
  return (std::abs(c.x) + std::abs(c.y) + std::abs(c.z)) / 3.0;
}

}  // namespace

EnvironmentMap::EnvironmentMap(std::shared_ptr<const image::Image> map, double rotation_deg,
                               double intensity, bool compensation)
    : map_(std::move(map)), rotation_deg_(rotation_deg), intensity_(intensity) {
  const int w = map_->width, h = map_->height;
  std::vector<double> values(size_t(w) * h), weights(size_t(w) * h);
  double integral = 0.0;
  for (int row = 0; row < h; ++row) {
    const double omega = conventions::equirect_texel_solid_angle(row, w, h);
    for (int col = 0; col < w; ++col) {
      const double v = weight_of(texel_radiance(col, row));
      values[size_t(row) * w + col] = std::isfinite(v) ? v : 0.0;
      integral += values[size_t(row) * w + col] * omega;
    }
  }
  mean_ = integral / (4.0 * kPi);
  const double floor = compensation ? mean_ : 0.0;
  for (int row = 0; row < h; ++row) {
    const double omega = conventions::equirect_texel_solid_angle(row, w, h);
    for (int col = 0; col < w; ++col) {
      const size_t i = size_t(row) * w + col;
      weights[i] = std::max(0.0, values[i] - floor) * omega;
    }
  }
  dist_ = Distribution2D(weights, size_t(h), size_t(w));
  power_ = dist_.total();
}

glm::dvec3 EnvironmentMap::texel_radiance(int col, int row) const {
  const image::Image& m = *map_;
  if (m.channels < 3) return glm::dvec3(intensity_ * double(m.at(col, row, 0)));
  return intensity_ * glm::dvec3(m.at(col, row, 0), m.at(col, row, 1), m.at(col, row, 2));
}

void EnvironmentMap::texel(const glm::dvec3& d, int* col, int* row) const {
  conventions::equirect_texel(conventions::rotate_y(d, rotation_deg_), map_->width, map_->height,
                              col, row);
}

glm::dvec3 EnvironmentMap::radiance(const glm::dvec3& d) const {
  int col, row;
  texel(d, &col, &row);
  return texel_radiance(col, row);
}

glm::dvec3 EnvironmentMap::sample(const glm::dvec2& u, double u_cos) const {
  size_t row, col;
  double r_row, r_col;
  dist_.sample(u.x, u.y, &row, &col, &r_row, &r_col);
  // Uniform in solid angle over the texel: phi uniform over the column (from what is left of
  // the column's uniform), cos theta uniform over the row (from u_cos).
  const int w = map_->width, h = map_->height;
  const double u_tex = (double(col) + r_col) / w;
  const double c0 = std::cos(kPi * double(row) / h), c1 = std::cos(kPi * double(row + 1) / h);
  const double y = c0 + (c1 - c0) * u_cos;
  const double s = std::sqrt(std::max(0.0, 1.0 - y * y));
  const double phi = (u_tex - 0.5) * 2.0 * kPi;
  const glm::dvec3 m{s * std::cos(phi), y, s * std::sin(phi)};
  // The map is looked up at R_y(rotation) d, so the world direction is R_y(-rotation) m.
  return conventions::rotate_y(m, -rotation_deg_);
}

double EnvironmentMap::pdf(const glm::dvec3& d) const {
  if (!(power_ > 0.0)) return 0.0;
  int col, row;
  texel(d, &col, &row);
  const double omega = conventions::equirect_texel_solid_angle(row, map_->width, map_->height);
  return dist_.probability(size_t(row), size_t(col)) / omega;
}

Lighting Lighting::load(const scene::Environment& env, bool compensation) {
  std::shared_ptr<const image::Image> map;
  if (env.file) map = std::make_shared<const image::Image>(image::read_image(*env.file, false));
  return Lighting(env, std::move(map), compensation);
}

Lighting::Lighting(const scene::Environment& env, std::shared_ptr<const image::Image> map,
                   bool compensation) {
  double p_map = 0.0, p_sun = 0.0;
  if (map) {
    map_ = std::make_unique<EnvironmentMap>(std::move(map), env.rotation_deg, env.intensity,
                                            compensation);
    p_map = map_->power();
  }
  if (env.constant) constant_ = *env.constant;  // compensated weight 0: BRDF-sampled only
  if (env.sun && env.sun->angular_radius_deg > 0.0) {
    has_sun_ = true;
    sun_direction_ = glm::normalize(env.sun->direction);
    sun_radiance_ = env.sun->radiance;
    const double r = env.sun->angular_radius_deg * kPi / 180.0;
    // 1 - cos r = 2 sin^2(r / 2), exact for tiny cones.
    sun_one_minus_cos_ = 2.0 * std::sin(0.5 * r) * std::sin(0.5 * r);
    p_sun = weight_of(sun_radiance_) * 2.0 * kPi * sun_one_minus_cos_;
  }
  total_power_ = p_map + p_sun;
  if (total_power_ > 0.0) {
    p_map_ = p_map / total_power_;
    p_sun_ = p_sun / total_power_;
  }
}

glm::dvec3 Lighting::radiance(const glm::dvec3& d) const {
  glm::dvec3 l = constant_;
  if (map_) l += map_->radiance(d);
  if (has_sun_ && 1.0 - glm::dot(d, sun_direction_) <= sun_one_minus_cos_) l += sun_radiance_;
  return l;
}

double Lighting::pdf(const glm::dvec3& d) const {
  double p = 0.0;
  if (p_map_ > 0.0) p += p_map_ * map_->pdf(d);
  if (p_sun_ > 0.0 && 1.0 - glm::dot(d, sun_direction_) <= sun_one_minus_cos_)
    p += p_sun_ * brdf::uniform_cone_pdf(sun_one_minus_cos_);
  return p;
}

LightSample Lighting::sample(const glm::dvec2& u, const glm::dvec2& aux) const {
  if (!has_power()) return {};
  // The part is chosen by its own uniform, so the direction's pair stays stratified in 2-D
  // inside each part.
  glm::dvec3 d;
  if (aux.x < p_map_) {
    d = map_->sample(u, aux.y);
  } else {
    const glm::dvec3 local = brdf::square_to_uniform_cone(u, sun_one_minus_cos_);
    const auto frame = conventions::make_local_frame(sun_direction_, glm::dvec3(1.0, 0.0, 0.0));
    d = glm::normalize(frame.to_world(local));
  }
  return {d, radiance(d), pdf(d)};
}

}  // namespace trillium::reference
