#include "pipeline/generate/environment_maps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "format/conventions/environment_mapping.h"

namespace trillium::generate {
namespace {

using conventions::kPi;

void check_size(int width, int height) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("map size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
}

void check_radiance(const glm::dvec3& c, const char* what) {
  for (int k = 0; k < 3; ++k) {
    if (!(c[k] >= 0.0) || !std::isfinite(c[k]))
      throw std::invalid_argument(std::string(what) + ": expected finite values >= 0");
  }
}

// Polar angle theta = acos(y) and azimuth phi = atan2(z, x) of a unit direction.
double polar(const glm::dvec3& d) {
  return std::acos(std::clamp(d.y, -1.0, 1.0));
}
double azimuth(const glm::dvec3& d) {
  return std::atan2(d.z, d.x);
}

// Columns whose texels a disk can reach, for one row: [first, first + count) modulo W.
struct ColumnRange {
  int first = 0, count = 0;
};

ColumnRange disk_columns(int row, int width, int height, const glm::dvec3& sun, double r) {
  const double t0 = kPi * row / height, t1 = kPi * (row + 1) / height;
  const double ts = polar(sun);
  if (t1 < ts - r || t0 > ts + r) return {};
  // A disk around a pole reaches every column; otherwise it spans asin(sin r / sin theta_s)
  // of azimuth on either side of its centre, seen from the pole.
  if (ts - r <= 0.0 || ts + r >= kPi) return {0, width};
  const double half = std::asin(std::min(1.0, std::sin(r) / std::sin(ts)));
  const double phi_s = azimuth(sun);
  const double u_lo = 0.5 + (phi_s - half) / (2.0 * kPi), u_hi = 0.5 + (phi_s + half) / (2.0 * kPi);
  const int lo = int(std::floor(u_lo * width)) - 1, hi = int(std::floor(u_hi * width)) + 1;
  if (hi - lo + 1 >= width) return {0, width};
  return {((lo % width) + width) % width, hi - lo + 1};
}

// The measure of {theta in [t0, t1] : d(theta, phi) inside the disk}, in cos theta (the solid
// angle of a strip of unit azimuthal width), for one azimuth. With dphi = phi - phi_s,
//   d . sun = cos(theta) cos(theta_s) + sin(theta) sin(theta_s) cos(dphi) = R cos(theta - alpha),
// so the strip's inside part is the theta interval alpha +- acos(cos r / R) (+ 2 pi k).
double strip_inside(double t0, double t1, double dphi, double ts, double cos_r) {
  const double a = std::cos(ts), b = std::sin(ts) * std::cos(dphi);
  const double big_r = std::sqrt(a * a + b * b);
  if (big_r < cos_r) return 0.0;
  const double alpha = std::atan2(b, a), beta = std::acos(std::min(1.0, cos_r / big_r));
  double measure = 0.0;
  for (int k = -1; k <= 1; ++k) {
    const double lo = std::max(t0, alpha - beta + 2.0 * kPi * k);
    const double hi = std::min(t1, alpha + beta + 2.0 * kPi * k);
    if (hi > lo) measure += std::cos(lo) - std::cos(hi);
  }
  return measure;
}

}  // namespace

glm::dvec3 sun_direction(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kPi / 180.0, a = azimuth_deg * kPi / 180.0;
  return {std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)};
}

double disk_coverage(int col, int row, int width, int height, const glm::dvec3& sun,
                     double radius_rad) {
  const double t0 = kPi * row / height, t1 = kPi * (row + 1) / height;
  const double p0 = (double(col) / width - 0.5) * 2.0 * kPi, dp = 2.0 * kPi / width;
  const double ts = polar(sun), phi_s = azimuth(sun), cos_r = std::cos(radius_rad);
  // Exact in theta; in phi the midpoint rule, with steps fine enough that the disk's azimuthal
  // extent (about 2 r / sin theta_s) spans at least 256 of them (the inside length has square-root
  // ends, where the midpoint rule overestimates: 64 steps give +9e-4 of the power, 256 give +3e-5
  // to +8e-5).
  const double extent = 2.0 * radius_rad / std::max(std::sin(ts), std::sin(radius_rad));
  const int n = std::clamp(int(std::ceil(256.0 * dp / extent)), 8, 8192);
  double inside = 0.0;
  for (int b = 0; b < n; ++b)
    inside += strip_inside(t0, t1, p0 + dp * (b + 0.5) / n - phi_s, ts, cos_r);
  return std::clamp(inside / (n * (std::cos(t0) - std::cos(t1))), 0.0, 1.0);
}

RowFill constant_map(int width, int height, const glm::dvec3& radiance) {
  check_size(width, height);
  check_radiance(radiance, "constant radiance");
  return [width, radiance](int, std::span<float> rgb) {
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) rgb[size_t(x) * 3 + c] = float(radiance[c]);
  };
}

void check_sun_sky(const SunSky& p) {
  check_radiance(p.sky, "sky radiance");
  if (!(p.elevation_deg >= -90.0 && p.elevation_deg <= 90.0))
    throw std::invalid_argument("sun elevation must be in [-90, 90] degrees");
  if (!std::isfinite(p.azimuth_deg)) throw std::invalid_argument("sun azimuth must be finite");
  if (!(p.radius_deg > 0.0 && p.radius_deg <= 90.0))
    throw std::invalid_argument("sun radius must be in (0, 90] degrees");
  if (!(p.ratio >= 0.0) || !std::isfinite(p.ratio))
    throw std::invalid_argument("sun/sky ratio must be finite and >= 0");
  check_radiance(p.sun_radiance(), "sun radiance");
}

RowFill sun_sky_map(int width, int height, const SunSky& p) {
  check_size(width, height);
  check_sun_sky(p);
  const glm::dvec3 sun = sun_direction(p.elevation_deg, p.azimuth_deg);
  const glm::dvec3 sun_l = p.sun_radiance();
  const double r = p.radius_deg * kPi / 180.0;
  return [width, height, sky = p.sky, sun, sun_l, r](int row, std::span<float> rgb) {
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) rgb[size_t(x) * 3 + c] = float(sky[c]);
    const ColumnRange cols = disk_columns(row, width, height, sun, r);
    for (int k = 0; k < cols.count; ++k) {
      const int x = (cols.first + k) % width;
      const double f = disk_coverage(x, row, width, height, sun, r);
      if (f <= 0.0) continue;
      for (int c = 0; c < 3; ++c) rgb[size_t(x) * 3 + c] = float(sky[c] + f * sun_l[c]);
    }
  };
}

RowFill direction_map(int width, int height) {
  check_size(width, height);
  return [width, height](int row, std::span<float> rgb) {
    for (int x = 0; x < width; ++x) {
      // Written out from docs/design.md §1 rather than taken from format/conventions, so that the
      // map is an independent statement of the convention the renderers are tested against.
      const double phi = 2.0 * kPi * ((x + 0.5) / width - 0.5);
      const double theta = kPi * (row + 0.5) / height;
      const glm::dvec3 d{std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi)};
      const glm::dvec3 c = direction_colour(d);
      for (int k = 0; k < 3; ++k) rgb[size_t(x) * 3 + k] = float(c[k]);
    }
  };
}

}  // namespace trillium::generate
