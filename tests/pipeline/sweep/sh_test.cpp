// The SH PRT baseline (pipeline/sweep/sh.h) against analytic values:
//   orthonormality   Gauss-Legendre (32 nodes in cos theta) x 64 uniform phi nodes integrate
//                    products of SH up to order 8 exactly (degree <= 14 in each): |<Yi,Yj> -
//                    delta_ij| < 1e-10
//   constant         a constant environment c projects to c sqrt(4 pi) on Y_00, 0 elsewhere
//                    (1e-12)
//   cos lobe         the unshadowed transfer of normal +Y (stratified 64 x 64 cosine rays) is
//                    max(cos, 0) / pi projected: 1 / (2 sqrt pi), 1 / sqrt(3 pi), sqrt(5 /
//                    pi) / 8 on Y_00, Y_10, Y_20, other m 0 (2e-3; stratification error is
//                    O(1e-4))
//   sun cap          the closed form of a 20-degree cap matches brute-force quadrature of its
//                    indicator (2000 x 4000 midpoint cells; the edge costs about 1e-3): 3e-3
//   Lambert plane    under a constant sky L, an unoccluded plane shades to albedo x L (1e-3
//                    relative); under a wide ceiling almost nothing reaches it (< 1 %)
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/sweep/sh.h"

namespace trillium::sweep {
namespace {

constexpr double kPi = 3.14159265358979323846;

void gauss_legendre(int n, std::vector<double>* x, std::vector<double>* w) {
  x->resize(size_t(n));
  w->resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), pp = 0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1, p2 = 0;
      for (int j = 1; j <= n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      const double dz = p1 / pp;
      z -= dz;
      if (std::fabs(dz) < 1e-15) break;
    }
    (*x)[size_t(i)] = z;
    (*w)[size_t(i)] = 2 / ((1 - z * z) * pp * pp);
  }
}

TEST(Sh, OrthonormalByQuadrature) {
  const int order = kMaxShOrder, n = order * order;
  std::vector<double> gx, gw;
  gauss_legendre(32, &gx, &gw);
  std::vector<double> gram(size_t(n * n), 0.0), y(static_cast<size_t>(n));
  const int nphi = 64;
  for (size_t i = 0; i < gx.size(); ++i) {
    const double ct = gx[i], st = std::sqrt(1 - ct * ct);
    for (int k = 0; k < nphi; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / nphi;
      sh_eval(order, {st * std::cos(phi), ct, st * std::sin(phi)}, y.data());
      const double w = gw[i] * 2 * kPi / nphi;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) gram[size_t(a * n + b)] += w * y[size_t(a)] * y[size_t(b)];
    }
  }
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      EXPECT_NEAR(gram[size_t(a * n + b)], a == b ? 1.0 : 0.0, 1e-10) << a << "," << b;
}

TEST(Sh, LowOrdersAreTheKnownPolynomials) {
  double y[4];
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  sh_eval(2, d, y);
  EXPECT_NEAR(y[0], 0.5 / std::sqrt(kPi), 1e-14);
  EXPECT_NEAR(y[2], std::sqrt(3 / (4 * kPi)) * d.y, 1e-14);  // Y_10 along the +Y pole
  EXPECT_NEAR(std::fabs(y[1]), std::sqrt(3 / (4 * kPi)) * std::fabs(d.z), 1e-14);
  EXPECT_NEAR(std::fabs(y[3]), std::sqrt(3 / (4 * kPi)) * std::fabs(d.x), 1e-14);
  EXPECT_THROW(sh_eval(9, d, y), std::invalid_argument);
}

TEST(Sh, ConstantEnvironment) {
  scene::Environment env;
  env.constant = glm::dvec3(0.25, 0.5, 2.0);
  const reference::Lighting lighting(env, nullptr);
  const std::vector<glm::dvec3> c = project_environment(env, lighting, 8);
  ASSERT_EQ(c.size(), 64u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[0][k], (*env.constant)[k] * std::sqrt(4 * kPi), 1e-12);
  for (size_t i = 1; i < c.size(); ++i) EXPECT_NEAR(glm::length(c[i]), 0.0, 1e-12);
}

TEST(Sh, SunCapMatchesQuadrature) {
  scene::Environment env;
  scene::Sun sun;
  sun.direction = glm::normalize(glm::dvec3(0.4, 0.7, -0.6));
  sun.angular_radius_deg = 20;
  sun.radiance = glm::dvec3(1.0);
  env.sun = sun;
  const reference::Lighting lighting(env, nullptr);
  const int order = 6, n = order * order;
  const std::vector<glm::dvec3> c = project_environment(env, lighting, order);
  std::vector<double> q(size_t(n), 0.0), y(static_cast<size_t>(n));
  const double cr = std::cos(20 * kPi / 180);
  const int nt = 2000, np = 4000;
  for (int i = 0; i < nt; ++i) {
    const double ct = -1 + 2 * (i + 0.5) / nt, st = std::sqrt(1 - ct * ct);
    for (int k = 0; k < np; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / np;
      const glm::dvec3 d(st * std::cos(phi), ct, st * std::sin(phi));
      if (glm::dot(d, sun.direction) < cr) continue;
      sh_eval(order, d, y.data());
      for (int j = 0; j < n; ++j) q[size_t(j)] += y[size_t(j)] * (2.0 / nt) * (2 * kPi / np);
    }
  }
  for (int j = 0; j < n; ++j) EXPECT_NEAR(c[size_t(j)].x, q[size_t(j)], 3e-3) << j;
}

pipeline::TriangleMesh quad(double half, double height, bool facing_down) {
  pipeline::TriangleMesh m;
  m.name = "quad";
  const float h = float(half), y = float(height);
  m.positions = {{-h, y, -h}, {h, y, -h}, {h, y, h}, {-h, y, h}};
  m.normals.assign(4, glm::vec3(0, facing_down ? -1 : 1, 0));
  m.triangles = facing_down ? std::vector<glm::uvec3>{{0, 1, 2}, {0, 2, 3}}
                            : std::vector<glm::uvec3>{{0, 2, 1}, {0, 3, 2}};
  return m;
}

TEST(Sh, CosLobeTransfer) {
  const std::vector<pipeline::TriangleMesh> meshes = {quad(10, 0, false)};
  const pipeline::EmbreeScene tracer(meshes, 1);
  double t[64];
  transfer_at(tracer, {0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 1e-4, 8, 64, false, 7, t);
  EXPECT_NEAR(t[0], 1 / (2 * std::sqrt(kPi)), 1e-12);  // Y_00 is constant: exact
  EXPECT_NEAR(t[2], 1 / std::sqrt(3 * kPi), 2e-3);
  EXPECT_NEAR(t[6], std::sqrt(5 / kPi) / 8, 2e-3);
  for (int i : {1, 3, 4, 5, 7, 8}) EXPECT_NEAR(t[i], 0.0, 2e-3) << i;
}

TEST(Sh, LambertPlaneUnderConstantSky) {
  const std::vector<pipeline::TriangleMesh> open = {quad(10, 0, false)};
  const std::vector<pipeline::TriangleMesh> covered = {quad(10, 0, false), quad(100, 1, true)};
  scene::Environment env;
  env.constant = glm::dvec3(0.7);
  const reference::Lighting lighting(env, nullptr);
  const std::vector<glm::dvec3> sky = project_environment(env, lighting, 8);
  const double albedo = 0.6;
  for (int order : {3, 8}) {
    const pipeline::EmbreeScene tracer(open, 1);
    double t[64];
    transfer_at(tracer, {0.3, 0, -0.2}, {0, 1, 0}, {0, 1, 0}, 1e-4, order, 16, true, 3, t);
    double b = 0;
    for (int i = 0; i < order * order; ++i) b += t[i] * sky[size_t(i)].x;
    EXPECT_NEAR(albedo * b, albedo * 0.7, 1e-3 * albedo * 0.7) << order;
    const pipeline::EmbreeScene roof(covered, 1);
    transfer_at(roof, {0.3, 0, -0.2}, {0, 1, 0}, {0, 1, 0}, 1e-4, order, 16, true, 3, t);
    b = 0;
    for (int i = 0; i < order * order; ++i) b += t[i] * sky[size_t(i)].x;
    EXPECT_LT(std::fabs(b), 0.01 * 0.7) << order;
  }
}

TEST(Sh, DiffuseAlbedoOfEachModel) {
  bool partial = false;
  EXPECT_EQ(diffuse_albedo(brdf::Brdf::lambert(glm::dvec3(0.5)), &partial), glm::dvec3(0.5));
  EXPECT_FALSE(partial);
  const glm::dvec3 a =
      diffuse_albedo(brdf::Brdf::metallic_roughness(glm::dvec3(0.8), 0.25, 0.5), &partial);
  EXPECT_NEAR(a.x, 0.6, 1e-12);
  EXPECT_TRUE(partial);
}

}  // namespace
}  // namespace trillium::sweep
