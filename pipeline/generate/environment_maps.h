// Generated environment maps (equirectangular, docs/design.md §1: u = 0.5 + atan2(z, x) / 2 pi,
// v = acos(y) / pi, row 0 at the top), as row producers for write_environment_exr, so any size
// streams. Texel (col, row) covers u in [col, col + 1) / W and v in [row, row + 1) / H and is a
// constant-radiance patch (the renderers look maps up nearest).
//
//   constant       every texel `radiance`.
//   sun-sky        a constant sky plus a sun disk of angular radius r whose radiance is `ratio`
//                  times the sky's (channel by channel). A texel the disk's edge crosses holds
//                  sky + sun * (the fraction of the texel's solid angle inside the disk): exact
//                  in the polar angle (the disk cuts each line of constant azimuth in a closed-form
//                  interval), midpoint rule in azimuth with at least 64 steps across the disk.
//                  The map's integral of the sun part is then the disk's power
//                  L_sun * 2 pi (1 - cos r) to about 1e-4 at any map size
//                  (tests/pipeline/generate): a sun much smaller than a texel is spread over it,
//                  not lost or aliased.
//   direction      the colour-coded direction map: RGB = 0.5 + 0.5 d, d the unit direction of the
//                  texel's centre. +X (the map's centre) is (1, 0.5, 0.5), +Y (the top row)
//                  (0.5, 1, 0.5), +Z (u = 0.75) (0.5, 0.5, 1); the opposite axes are the
//                  complements (0, 0.5, 0.5), ...
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/generate/environment_writer.h"

namespace trillium::generate {

// Unit direction towards a sun at `elevation_deg` above the horizon (y = 0) and azimuth
// `azimuth_deg` measured from +X towards +Z (the map's u: azimuth 0 is the centre, 90 is u = 0.75).
glm::dvec3 sun_direction(double elevation_deg, double azimuth_deg);

struct SunSky {
  glm::dvec3 sky{1.0};          // sky radiance, each channel >= 0
  double elevation_deg = 30.0;  // [-90, 90]
  double azimuth_deg = 0.0;     // any
  double radius_deg = 0.5;      // (0, 90]
  double ratio = 1e5;           // sun radiance / sky radiance, >= 0
  glm::dvec3 sun_radiance() const { return ratio * sky; }
};

// Throws std::invalid_argument for parameters outside the ranges above.
void check_sun_sky(const SunSky& params);

// The fraction of texel (col, row) of a W x H map inside the disk (unit sun direction, angular
// radius in radians), computed as described above; 0 for texels the disk does not reach.
double disk_coverage(int col, int row, int width, int height, const glm::dvec3& sun,
                     double radius_rad);

// Each throws std::invalid_argument for parameters outside the ranges above.
RowFill constant_map(int width, int height, const glm::dvec3& radiance);
RowFill sun_sky_map(int width, int height, const SunSky& params);
RowFill direction_map(int width, int height);

// The direction map's value for unit direction d.
inline glm::dvec3 direction_colour(const glm::dvec3& d) {
  return 0.5 + 0.5 * d;
}

}  // namespace trillium::generate
