#include "pipeline/slices/slice_projection.h"

#include <cmath>

#include "format/basis/geodesic_tree.h"
#include "format/basis/projection.h"
#include "format/conventions/view_grid.h"

namespace trillium::pipeline {
namespace {

// Radical inverse in base 2: the lobe-choice coordinate of stratum k (decorrelated from u).
double van_der_corput(uint32_t k) {
  uint32_t b = k;
  b = (b << 16) | (b >> 16);
  b = ((b & 0x00ff00ffu) << 8) | ((b & 0xff00ff00u) >> 8);
  b = ((b & 0x0f0f0f0fu) << 4) | ((b & 0xf0f0f0f0u) >> 4);
  b = ((b & 0x33333333u) << 2) | ((b & 0xccccccccu) >> 2);
  b = ((b & 0x55555555u) << 1) | ((b & 0xaaaaaaaau) >> 1);
  return b * (1.0 / 4294967296.0);
}

double rho(const LobeModel& lobe, const glm::dvec3& wo, const glm::dvec3& w) {
  return w.z > 0 ? lobe.eval(wo, w) * w.z : 0.0;
}

}  // namespace

std::vector<double> project_slice(const LobeModel& lobe, const glm::dvec3& wo, int level,
                                  const SliceQuadrature& q) {
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(level);
  const uint32_t leaves = tree.leaf_count();
  // Q is a deterministic O(h^2) rule: for smooth integrands its m^2 points per leaf are as
  // accurate as about m^4 random samples, so that is its effective density in the weights.
  const double m2 = std::pow(double(q.points_per_side), 4.0);
  const double n = double(q.samples_per_side) * q.samples_per_side;
  std::vector<double> integral(leaves, 0.0);
  // Q: the stratified points of every leaf in the upper hemisphere.
  for (uint32_t t = 0; t < leaves; ++t) {
    const uint32_t node = tree.leaf_node(t);
    bool any_up = false;
    for (int k = 0; k < 3; ++k) any_up = any_up || tree.corner(node, k).z > 0;
    if (!any_up) continue;
    const double a = tree.area(node), pq = m2 / a;
    basis::for_each_quadrature_point(
        tree, node, q.points_per_side, [&](const glm::dvec3& w, double wt) {
          const double f = rho(lobe, wo, w);
          if (f == 0.0) return;
          const double pb = n * lobe.pdf(wo, w);
          integral[t] += f * a * wt * (pq * pq / (pq * pq + pb * pb));  // power heuristic
        });
  }
  // B: importance samples, each added to the leaf it falls in.
  const int s = q.samples_per_side;
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) {
      const glm::dvec2 u((i + 0.5) / s, (j + 0.5) / s);
      const brdf::Sample smp = lobe.sample(wo, van_der_corput(uint32_t(i * s + j)), u);
      if (!smp.valid()) continue;
      const double f = rho(lobe, wo, smp.wi);
      if (f == 0.0) continue;
      const uint32_t t = tree.locate_leaf(smp.wi);
      const double pq = m2 / tree.leaf_areas()[t];
      const double pb = n * lobe.pdf(wo, smp.wi);
      integral[t] += f / pb * (pb * pb / (pq * pq + pb * pb));
    }
  }
  for (uint32_t t = 0; t < leaves; ++t) integral[t] /= tree.leaf_areas()[t];
  return integral;
}

double directional_albedo(const LobeModel& lobe, const glm::dvec3& wo, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const brdf::Sample smp = lobe.sample(wo, van_der_corput(uint32_t(i * n + j)),
                                           glm::dvec2((i + 0.5) / n, (j + 0.5) / n));
      if (!smp.valid()) continue;
      sum += rho(lobe, wo, smp.wi) / lobe.pdf(wo, smp.wi);
    }
  }
  return sum / (double(n) * n);
}

double albedo_sample(const LobeModel& lobe, uint32_t k, uint32_t m, int n) {
  // The view in the x-z plane: every lobe of LobeModel is isotropic about the normal.
  const double t = conventions::albedo_sample_angle_deg(k, m) * 3.14159265358979323846 / 180.0;
  return directional_albedo(lobe, glm::dvec3(std::sin(t), 0.0, std::cos(t)), n);
}

}  // namespace trillium::pipeline
