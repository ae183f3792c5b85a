// The lighting stage: validation, energy-exact prefiltering and rotation tables.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "format/basis/geodesic_tree.h"
#include "format/conventions/environment_mapping.h"
#include "format/conventions/octahedral_map.h"
#include "pipeline/lighting/environment_source.h"
#include "pipeline/lighting/light_table.h"
#include "pipeline/lighting/prefilter.h"

namespace trillium::pipeline {
namespace {

constexpr double kPi = std::numbers::pi;

EnvironmentSource sky_map(int w, bool with_step = true) {
  auto img = std::make_shared<image::Image>(w, w / 2, 3);
  for (int y = 0; y < w / 2; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::dvec3 d = conventions::equirect_direction((x + 0.5) / w, (y + 0.5) / (w / 2));
      img->at(x, y, 0) = float(0.5 + 0.5 * std::max(0.0, d.y));
      img->at(x, y, 1) = float(0.4 + 0.3 * d.x * d.x);
      img->at(x, y, 2) = float(1.0 + (with_step && d.z > 0.9 ? 20.0 : 0.0));
    }
  }
  EnvironmentSource s;
  s.map = img;
  s.name = "sky";
  return s;
}

double total(const glm::dvec3& v) {
  return v.x + v.y + v.z;
}

TEST(EnvironmentValidation, RefusesBadPixelsAndLayouts) {
  image::Image bad(8, 4, 3);
  bad.at(5, 2, 1) = NAN;
  EXPECT_THROW(
      {
        try {
          validate_environment_map(bad, "sky.exr", {});
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("sky.exr: pixel (x 5, y 2) channel G is NaN"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
  image::Image neg(8, 4, 3);
  neg.at(1, 0, 2) = -0.5f;
  neg.at(2, 0, 0) = INFINITY;
  std::vector<std::string> warnings;
  validate_environment_map(neg, "n.exr", {true, &warnings});
  EXPECT_EQ(neg.at(1, 0, 2), 0.0f);
  EXPECT_EQ(neg.at(2, 0, 0), 65504.0f);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("clamped 2"), std::string::npos);
  image::Image square(8, 8, 3);
  try {
    validate_environment_map(square, "sq.exr", {});
    FAIL() << "a square map was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2:1"), std::string::npos);
  }
}

TEST(Prefilter, ConstantIsExactAndPowerIsConserved) {
  EnvironmentSource c;
  c.constant = glm::dvec3(0.25, 1.0, 2.0);
  for (const glm::dvec3& v : octahedral_base_means(c, 16)) EXPECT_EQ(v, c.constant);
  const EnvironmentSource sky = sky_map(256);
  for (int n : {32, 64, 128}) {
    const auto means = octahedral_base_means(sky, n);
    glm::dvec3 p(0.0);
    for (const glm::dvec3& v : means) p += v * conventions::octahedral_texel_solid_angle(n);
    const glm::dvec3 ref = sky.total_power();
    EXPECT_NEAR(total(p) / total(ref), 1.0, 1e-12) << n;
  }
}

TEST(Prefilter, TexelsAreTheMeansOfTheMap) {
  // A smooth map: each octahedral texel is the mean over its solid angle; compare with the map
  // sampled densely inside the texel. Sub-patches are an eighth of a texel across, so patches on
  // a texel's border are assigned whole: a few percent at the base level, averaging out in the
  // mips; power is conserved exactly either way.
  const EnvironmentSource sky = sky_map(512, false);
  const int n = 16;
  const auto means = octahedral_mip_chain(octahedral_base_means(sky, 2 * n), 2 * n)[1];
  double worst = 0;
  for (int j = 0; j < n; j += 5) {
    for (int i = 0; i < n; i += 3) {
      glm::dvec3 sum(0.0);
      const int k = 24;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          sum += sky.radiance(conventions::octahedral_direction(
              glm::dvec2((i + (a + 0.5) / k) / n, (j + (b + 0.5) / k) / n)));
        }
      sum /= double(k * k);
      worst = std::max(worst, glm::length(sum - means[size_t(j) * n + i]) / glm::length(sum));
    }
  }
  EXPECT_LT(worst, 0.01);
}

TEST(LightTable, EveryRotationConservesPowerAndSunsDoNotAlias) {
  EnvironmentSource env;
  env.constant = glm::dvec3(1.0);
  EnvironmentSource::Disk sun;
  sun.direction = glm::normalize(glm::dvec3(0.3, 0.8, 0.2));
  sun.angular_radius = 0.25 * kPi / 180;
  sun.radiance = glm::dvec3(1e6);
  env.sun = sun;
  const int n = 256;
  const auto chain = octahedral_mip_chain(octahedral_base_means(env, n), n);
  const double sun_power = 1e6 * sun.solid_angle();
  const double total_power = 4 * kPi + sun_power;
  const auto& tree = basis::GeodesicTree::at_level(1);
  const PacketSet packets = packets_for_level(chain, n, 1);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dmat3 r = glm::mat3_cast(glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng))));
    const auto means = project_rotated(packets, r, 1);
    const glm::dvec3 local_sun = glm::transpose(r) * sun.direction;
    const uint32_t leaf = tree.locate_leaf(local_sun);
    double p = 0, excess = 0;
    for (uint32_t t = 0; t < tree.leaf_count(); ++t) {
      p += means[t].x * tree.leaf_areas()[t];
      if (t == leaf) excess = (means[t].x - 1.0) * tree.leaf_areas()[t];  // minus the sky
    }
    EXPECT_NEAR(p / total_power, 1.0, 1e-9);
    // Away from the leaf's edges (further than a packet), the sun's whole power is in its leaf.
    const uint32_t node = tree.leaf_node(leaf);
    double edge = 1;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 nrm =
          glm::normalize(glm::cross(tree.corner(node, k), tree.corner(node, (k + 1) % 3)));
      edge = std::min(edge, std::fabs(glm::dot(nrm, local_sun)));
    }
    if (edge > 0.06) {
      EXPECT_NEAR(excess / sun_power, 1.0, 1e-3) << trial;  // sky packets at its edges: +-0.1%
    }
  }
}

TEST(LightTable, TableEncodesEveryRotation) {
  const EnvironmentSource sky = sky_map(128);
  const int n = 64;
  const auto chain = octahedral_mip_chain(octahedral_base_means(sky, n), n);
  LightTableOptions opt;
  opt.level = 1;
  opt.grid = conventions::RotationGrid::euler(4, 3, 4);
  const format::RotationTable t = build_light_table(chain, n, opt);
  EXPECT_EQ(t.coefficients.item_count, 3u * 48u);
  EXPECT_TRUE(t.coefficients.dense);
  // Item 3 s + c decodes to the projection of rotation s, channel c.
  const PacketSet packets = packets_for_level(chain, n, 1);
  const auto means = project_rotated(packets, opt.grid.rotation(17), 1);
  const auto f = t.coefficients.decode(17 * 3 + 1);
  const auto& tree = basis::GeodesicTree::at_level(1);
  for (int r = 0; r < 20; ++r) {
    double integral = 0;
    for (int k = 0; k < 4; ++k) integral += means[r * 4 + k].y * tree.leaf_areas()[r * 4 + k];
    EXPECT_NEAR(f.roots[r], integral / std::sqrt(tree.area(tree.shape().root_id(r))),
                2e-4 * std::fabs(f.roots[r]) + 1e-6);
  }
}

}  // namespace
}  // namespace trillium::pipeline
