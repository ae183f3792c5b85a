// The distant lighting of a scene (format/scene/scene.h Environment) as the reference renderer
// integrates it: radiance by direction, and importance sampling with its density.
//
// Radiance seen in world direction d (unit, pointing away from the shaded point):
//   L(d) = intensity * map(texel(R_y(rotation) d)) + constant + [d within the sun's cone] sun
// with the equirectangular convention of format/conventions/environment_mapping.h and nearest
// texels: each texel is a constant patch of the sphere. Any part may be absent.
//
// Sampling is a one-sample mixture over the parts, each chosen with probability proportional
// to its sampling weight's integral. The weights follow MIS compensation (Karlik et al. 2019,
// "MIS Compensation: Optimizing Sampling Techniques in Multiple Importance Sampling"): light
// sampling is combined with BRDF sampling by MIS, so it only needs to cover what stands out
// above the mean; BRDF sampling then takes the smooth remainder, which it integrates with
// little noise. Where the light density is zero BRDF sampling gets MIS weight 1, so the
// estimate stays unbiased. Per part:
//   map       a piecewise-constant 2-D distribution over the texels with weight
//             max(0, v - mean(v)) * (exact texel solid angle), v = mean(|r|, |g|, |b|) of the
//             texel and mean(v) its solid-angle weighted mean over the sphere; inside the chosen
//             texel the direction is uniform in solid angle (uniform in phi over the column and
//             in cos theta over the row), so the density is exactly
//             weight / (total * texel solid angle), constant on each texel: the same
//             piecewise-constant (nearest-texel) function the radiance lookup evaluates.
//   constant  not light-sampled (its compensated weight is zero).
//   sun       uniform over its cone (angular radius r: solid angle 2 pi (1 - cos r)), with
//             weight mean(|rgb|) * solid angle (its mean over the sphere is negligible).
// pdf(d) is the mixture's density per steradian at d (0 where nothing is light-sampled).
#pragma once

#include <memory>

#include <glm/vec3.hpp>

#include "format/image/image.h"
#include "format/scene/scene.h"
#include "pipeline/reference/piecewise_constant.h"

namespace trillium::reference {

class EnvironmentMap {
 public:
  // map: equirectangular, 1, 3 or 4 channels (alpha ignored; 1 channel is grey).
  // compensation: weight texels by max(0, v - mean(v)) (above); false weights them by v.
  EnvironmentMap(std::shared_ptr<const image::Image> map, double rotation_deg, double intensity,
                 bool compensation = true);

  glm::dvec3 radiance(const glm::dvec3& d) const;
  // u: the texel's row and column, u_cos: cos theta inside it (uniforms in [0, 1)). Requires
  // power() > 0.
  glm::dvec3 sample(const glm::dvec2& u, double u_cos) const;
  double pdf(const glm::dvec3& d) const;
  // Integral of the (compensated) sampling weight over the sphere.
  double power() const { return power_; }
  // Solid-angle weighted mean of mean(|rgb|) over the sphere (intensity applied).
  double mean() const { return mean_; }

  int width() const { return map_->width; }
  int height() const { return map_->height; }
  // The texel (column, row) world direction d looks up.
  void texel(const glm::dvec3& d, int* col, int* row) const;
  glm::dvec3 texel_radiance(int col, int row) const;

 private:
  std::shared_ptr<const image::Image> map_;
  double rotation_deg_;
  double intensity_;
  double power_ = 0.0;
  double mean_ = 0.0;
  Distribution2D dist_;
};

struct LightSample {
  glm::dvec3 direction{0.0, 1.0, 0.0};
  glm::dvec3 radiance{0.0};  // L(direction): all parts, not just the one sampled
  double pdf = 0.0;          // mixture density; 0 marks "no sample"
};

class Lighting {
 public:
  // Reads the environment map file, if any (throws image::ImageError).
  static Lighting load(const scene::Environment& env, bool compensation = true);
  Lighting(const scene::Environment& env, std::shared_ptr<const image::Image> map,
           bool compensation = true);

  glm::dvec3 radiance(const glm::dvec3& d) const;
  // u: the direction inside the chosen part (map row and column, or the sun's cone);
  // aux.x chooses the part, aux.y is cos theta inside a map texel. All uniforms in [0, 1).
  LightSample sample(const glm::dvec2& u, const glm::dvec2& aux) const;
  double pdf(const glm::dvec3& d) const;
  // Whether any part is light-sampled (else sample() returns pdf 0 and BRDF sampling alone
  // carries the estimate).
  bool has_power() const { return total_power_ > 0.0; }

  const EnvironmentMap* map() const { return map_.get(); }

 private:
  std::unique_ptr<EnvironmentMap> map_;
  glm::dvec3 constant_{0.0};
  bool has_sun_ = false;
  glm::dvec3 sun_direction_{0.0, 1.0, 0.0};
  glm::dvec3 sun_radiance_{0.0};
  double sun_one_minus_cos_ = 0.0;
  // Selection probabilities of map and sun (sum 1 when has_power()).
  double p_map_ = 0.0, p_sun_ = 0.0;
  double total_power_ = 0.0;
};

}  // namespace trillium::reference
