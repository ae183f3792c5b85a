// The lookup mode's lighting in the local frame (runtime/cpu/light_tree.h, mirrored by
// shaders/render/render_light.glsl) against exact sums and brute-force quadrature, for random
// rotations, at levels 0 to 6, under suns of 0.25, 0.5 and 2 degrees (centred inside an
// octahedral texel and on a texel corner) over a sky, a sky gradient and a real map:
//
//   split      remainder + sources = the stored map's integral (1e-6), each remainder texel the
//              capped texel (or the texel, where the source budget is full)
//   children   at every wavelet node, the children's integrals (remainder mean x area plus the
//              sources the traversal's range test places in each child) add up to the node's
//              (1e-5 of the node's integral, float rounding)
//   roots      the 20 roots add up to the integral of L (1e-5)
//   leaves     each leaf's integral against brute force: the stored map (nearest texel, each
//              texel 8 x 8 equal-area sub-points located in double by basis::GeodesicTree).
//              The figure is the misplaced power, sum_t |I_t - I_t^bf| / (2 integral of L): the
//              fraction of the light that lands in the wrong leaf. Tolerances are the worst of
//              3 rotations measured, rounded up by about a quarter (the printed table):
//                suns      <= 4.6 % to level 4 (texel edges crossed by leaf edges: each source
//                          texel goes whole to one leaf), 7 % at 5 and 15 % at 6, where a leaf
//                          (0.8 deg) is as small as a texel of these 256^2 maps
//                gradient  1.0 % and 1.6 % at levels 0 and 1, 0.4 % at 2 and 3, 0.7 % at 4,
//                          1.4 % at 5, 3.7 % at 6: filtered taps of the remainder (one mip
//                          level each), refined mass-conservingly; from level 2 the coarse nodes'
//                          children read four taps each (TRILLIUM_FINE_LIGHT_DEPTH; 2.1 % at 2
//                          to 4 without)
//                forest    4.7 % at level 0 rising to 27 % at level 6 (30 % with one tap per
//                          child): texel-scale detail that filtered taps cannot place; this is
//                          the open part of issue 12's leaf requirement for real maps
//                          (docs/all-frequency-lighting.md)
//              Each figure is also split into the remainder's share (the leaf's R against brute
//              force over R's own texels) and the sources' (the leaf's source power against the
//              stored map minus R), each bounded the same way. The sources' share is the larger
//              from level 4 on for forest.exr, and at every level for the suns: a source is a
//              point standing for the excess of one texel of the mip it was gathered at
//              (forest.exr: mip 3, 5.6 degrees), so a leaf smaller than that texel gets all of
//              its power or none (forest 12.8 % of 18.9 % at level 4; suns 1-4 % to level 4, up
//              to 14 % at 6). The remainder's share of forest.exr is 5-9 % at every level.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <glm/gtc/quaternion.hpp>

#include "format/basis/haar_basis.h"
#include "format/conventions/octahedral_map.h"
#include "pipeline/lighting/environment_source.h"
#include "pipeline/lighting/prefilter.h"
#include "runtime/cpu/light_tree.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/lighting/irradiance_map.h"
#include "runtime/lighting/light_split.h"

namespace trillium::cpu {
namespace {

constexpr double kFourPi = 12.566370614359172953850573533118;

struct Environment {
  std::string name;
  lighting::OctahedralMipChain chain;  // as the archive stores it (float16 values)
  std::vector<double> misplaced;       // tolerance by level 0..6 (see the header)
  std::vector<double> remainder_part;  // of it, the remainder's share
  std::vector<double> sources_part;    // and the sources'
};

const std::vector<double> kSunTolerance = {0.06, 0.06, 0.06, 0.06, 0.06, 0.09, 0.19};
const std::vector<double> kSunRemainderPart = {0.004, 0.0045, 0.004, 0.006, 0.0045, 0.006, 0.015};
const std::vector<double> kSunSourcesPart = {0.015, 0.046, 0.03, 0.039, 0.054, 0.085, 0.175};

lighting::OctahedralMipChain stored_chain(const pipeline::EnvironmentSource& env, int base) {
  pipeline::PrefilterOptions po;
  po.base_size = base;
  const format::PrefilteredEnvironment pe = pipeline::build_prefiltered(env, po);
  return lighting::OctahedralMipChain::from_half(int(pe.base_size), int(pe.mip_count), pe.texels);
}

// A sun of radius r degrees over a constant sky, centred on a base texel's centre or corner.
Environment sun(double radius_deg, bool on_corner) {
  const int base = 256;
  pipeline::EnvironmentSource env;
  env.constant = glm::dvec3(0.3, 0.35, 0.4);
  const double i = 77, j = 154;
  const glm::dvec2 uv =
      on_corner ? glm::dvec2(i / base, j / base) : glm::dvec2((i + 0.5) / base, (j + 0.5) / base);
  pipeline::EnvironmentSource::Disk d;
  d.direction = conventions::octahedral_direction(uv);
  d.angular_radius = radius_deg * 3.14159265358979323846 / 180.0;
  d.radiance = glm::dvec3(3.0 / d.solid_angle());  // irradiance 3 facing it
  env.sun = d;
  char name[64];
  std::snprintf(name, sizeof(name), "sun %.2f deg %s", radius_deg, on_corner ? "corner" : "centre");
  return {name, stored_chain(env, base), kSunTolerance, kSunRemainderPart, kSunSourcesPart};
}

Environment gradient() {
  image::Image map(512, 256, 3);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const double theta = (y + 0.5) / map.height * 3.14159265358979323846;
      const double phi = (x + 0.5) / map.width * 2.0 * 3.14159265358979323846;
      const double up = std::cos(theta);
      const double sky = up > 0 ? 0.2 + 1.8 * up : 0.05 + 0.1 * (1.0 + up);
      map.at(x, y, 0) = float(sky * (1.0 + 0.3 * std::cos(phi)));
      map.at(x, y, 1) = float(sky);
      map.at(x, y, 2) = float(sky * (1.2 - 0.2 * std::sin(2 * phi)));
    }
  }
  pipeline::EnvironmentSource env;
  env.map = std::make_shared<const image::Image>(std::move(map));
  // No sources: the remainder is the map, and the sources' share is zero (to the brute force's
  // summation order, ~1e-14).
  return {"sky gradient",
          stored_chain(env, 128),
          {0.019, 0.025, 0.0075, 0.0075, 0.011, 0.019, 0.047},
          {0.013, 0.02, 0.0052, 0.0055, 0.009, 0.018, 0.046},
          std::vector<double>(7, 1e-12)};
}

Environment forest() {
  std::vector<std::string> warnings;
  pipeline::EnvironmentLoadOptions lo;
  lo.warnings = &warnings;
  const pipeline::EnvironmentSource env = pipeline::load_environment_file(
      std::string(TRILLIUM_SOURCE_DIR) + "/tests/data/golden/bunny-forest/forest.exr", lo);
  return {"forest.exr",
          stored_chain(env, 256),
          {0.055, 0.095, 0.11, 0.12, 0.235, 0.29, 0.33},
          {0.062, 0.093, 0.08, 0.076, 0.093, 0.105, 0.11},
          {0.0085, 0.011, 0.037, 0.055, 0.16, 0.21, 0.24}};
}

const std::vector<Environment>& environments() {
  static const std::vector<Environment> e = [] {
    std::vector<Environment> v;
    for (double r : {0.25, 0.5, 2.0}) {
      v.push_back(sun(r, false));
      v.push_back(sun(r, true));
    }
    v.push_back(gradient());
    v.push_back(forest());
    return v;
  }();
  return e;
}

glm::mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  glm::dquat q(n(rng), n(rng), n(rng), n(rng));
  return glm::mat3(glm::mat3_cast(glm::normalize(q)));
}

// Leaf integrals of the stored map in the local frame of `rot`, by leaf index.
std::vector<glm::dvec3> brute_force(const lighting::OctahedralMipChain& chain,
                                    const basis::GeodesicTree& tree, const glm::mat3& rot) {
  const int n = chain.base_size(), s = 8;
  const double w = kFourPi / (double(n) * n * s * s);
  const glm::dmat3 inv = glm::transpose(glm::dmat3(rot));
  tbb::combinable<std::vector<glm::dvec3>> parts(
      [&] { return std::vector<glm::dvec3>(tree.leaf_count(), glm::dvec3(0.0)); });
  tbb::parallel_for(0, n, [&](int j) {
    std::vector<glm::dvec3>& out = parts.local();
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 value(chain.level(0)[size_t(j) * size_t(n) + size_t(i)]);
      if (value == glm::dvec3(0.0)) continue;
      for (int b = 0; b < s; ++b) {
        for (int a = 0; a < s; ++a) {
          const glm::dvec2 uv((i + (a + 0.5) / s) / n, (j + (b + 0.5) / s) / n);
          const glm::dvec3 d = inv * conventions::octahedral_direction(uv);
          out[tree.locate_leaf(d)] += value * w;
        }
      }
    }
  });
  std::vector<glm::dvec3> total(tree.leaf_count(), glm::dvec3(0.0));
  parts.combine_each([&](const std::vector<glm::dvec3>& v) {
    for (size_t t = 0; t < v.size(); ++t) total[t] += v[t];
  });
  return total;
}

double max_abs(const glm::dvec3& v) {
  return std::max(std::fabs(v.x), std::max(std::fabs(v.y), std::fabs(v.z)));
}

TEST(LightSplit, RemainderAndSourcesAreTheStoredMapTexelByTexel) {
  for (const Environment& e : environments()) {
    const lighting::SplitEnvironment s = lighting::split_environment(e.chain);
    const glm::dvec3 total = lighting::base_integral(e.chain);
    const glm::dvec3 split = glm::dvec3(lighting::base_integral(s.remainder)) + s.source_total;
    EXPECT_LE(max_abs(split - total), 1e-6 * max_abs(total)) << e.name;
    // Each remainder texel is the capped texel, or the texel itself where its excess did not
    // fit in the source budget and stayed in the remainder.
    for (size_t t = 0; t < s.remainder.level(0).size(); ++t) {
      const glm::vec3 v = s.remainder.level(0)[t], l = e.chain.level(0)[t];
      ASSERT_TRUE(v == glm::min(l, glm::vec3(s.cap)) || v == l) << e.name << " texel " << t;
    }
    EXPECT_LE(int(s.sources.size()), lighting::kMaxLightSources);
    std::printf("[split] %-22s cap %.4g, %zu sources at mip %d holding %.1f%% of the power\n",
                e.name.c_str(), double(s.cap), s.sources.size(), s.source_level,
                100.0 * (s.source_total.x + s.source_total.y + s.source_total.z) /
                    (total.x + total.y + total.z));
  }
}

TEST(LightSplit, SunsBecomeSourcesAndSmoothMapsStayWhole) {
  const std::vector<Environment>& e = environments();
  for (size_t k = 0; k < 6; ++k) {
    const lighting::SplitEnvironment s = lighting::split_environment(e[k].chain);
    EXPECT_GT(s.source_total.y, 0.9 * 3.0 * 3.14159265358979 / 3.14159265358979) << e[k].name;
  }
  const lighting::SplitEnvironment g = lighting::split_environment(e[6].chain);
  EXPECT_TRUE(g.sources.empty()) << "a gradient of 10:1 has nothing 8x brighter than its mean";
  lighting::LightSplitOptions none;
  none.max_sources = 0;
  const lighting::SplitEnvironment n = lighting::split_environment(e[0].chain, none);
  EXPECT_TRUE(n.sources.empty());
  EXPECT_EQ(n.remainder.level(0), e[0].chain.level(0));
}

// A flat surface's samples read the light of their shared rotation from pack_shared_lights
// instead of tapping the remainder (triple_kernel.cpp, render_triple.glsl). What they read must
// be what root_light_means and node_light give at that rotation, to the bit, at every wavelet
// along the traversal's means; and only a rotation within TRILLIUM_SHARED_ROTATION_EPSILON of a
// shared one may find it.
TEST(SharedLight, IsThePerSampleLightToTheBit) {
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(3);
  const gpu::BasisTables bt = gpu::build_basis_tables(hb);
  const Environment& e = environments().back();
  const lighting::SplitEnvironment split = lighting::split_environment(e.chain);
  const std::vector<glm::vec4> packed = split.packed();
  std::mt19937_64 rng(5);
  const std::vector<glm::mat3> rotations = {random_rotation(rng), random_rotation(rng)};
  const LightView plain{&split.remainder, packed, &bt};
  const std::vector<glm::vec4> shared = pack_shared_lights(plain, rotations);
  LightView view = plain;
  view.shared = shared;
  ASSERT_EQ(shared.size(), 1u + 2u * (23u + 7u * bt.nodes.size()));
  for (const glm::mat3& rot : rotations) {
    const int at = shared_light_at(view, rot);
    ASSERT_GE(at, 1);
    glm::vec3 expected[20], got[20];
    root_light_means(plain, rot, expected);
    shared_root_means(view, at, got);
    for (int r = 0; r < 20; ++r) EXPECT_EQ(got[r], expected[r]) << "root " << r;
    // Depth first, each wavelet at the mean its parent's node_light gives it.
    struct Item {
      uint32_t wavelet;
      glm::vec3 mean;
    };
    std::vector<Item> stack;
    for (uint32_t r = 0; r < 20u; ++r)
      stack.push_back({r * bt.info.wavelet_root_span, expected[r]});
    size_t checked = 0;
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const uint32_t span = bt.nodes[it.wavelet].child_span;
      for (uint32_t c = 0; c < 4u; ++c) {
        const NodeLight want = node_light(plain, rot, it.wavelet, it.mean, c);
        const NodeLight have = shared_node_light(view, at, it.wavelet, c);
        ASSERT_EQ(have.picked, want.picked) << "wavelet " << it.wavelet << " child " << c;
        ASSERT_EQ(have.f0, want.f0);
        ASSERT_EQ(have.f1, want.f1);
        ASSERT_EQ(have.f2, want.f2);
        if (span > 0u) stack.push_back({it.wavelet + 1u + c * span, want.picked});
      }
      ++checked;
    }
    EXPECT_EQ(checked, bt.nodes.size());
  }
  // Within the tolerance it is found; beyond it, not.
  glm::mat3 near = rotations[0], far = rotations[0];
  near[1].y += 0.5f * TRILLIUM_SHARED_ROTATION_EPSILON;
  far[1].y += 4.0f * TRILLIUM_SHARED_ROTATION_EPSILON;
  EXPECT_EQ(shared_light_at(view, near), shared_light_at(view, rotations[0]));
  EXPECT_EQ(shared_light_at(view, far), -1);
  EXPECT_EQ(shared_light_at(plain, rotations[0]), -1) << "no shared lights: none found";
}

class ProjectionTest : public ::testing::TestWithParam<int> {};

TEST_P(ProjectionTest, ExactAtEveryNodeForRandomRotations) {
  const int level = GetParam();
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(level);
  const basis::GeodesicTree& tree = hb.tree();
  const gpu::BasisTables bt = gpu::build_basis_tables(hb);
  std::mt19937_64 rng(1234 + uint64_t(level));
  for (const Environment& e : environments()) {
    const lighting::SplitEnvironment split = lighting::split_environment(e.chain);
    const std::vector<glm::vec4> packed = split.packed();
    const LightView view{&split.remainder, packed, &bt};
    const glm::dvec3 total = lighting::base_integral(e.chain);
    const double mean_radiance = max_abs(total) / kFourPi;
    double worst_children = 0, worst_roots = 0, worst_leaf = 0, misplaced = 0;
    double misplaced_remainder = 0, misplaced_sources = 0;
    for (int trial = 0; trial < 3; ++trial) {
      const glm::mat3 rot = random_rotation(rng);
      const LightProjection p = project_light(view, hb, rot);
      auto integral = [&](uint32_t node) { return p.integral(node); };
      glm::dvec3 roots(0.0);
      for (int r = 0; r < 20; ++r) roots += integral(tree.shape().root_id(r));
      worst_roots = std::max(worst_roots, max_abs(roots - total) / max_abs(total));
      for (uint32_t node = 0; node < tree.node_count(); ++node) {
        if (tree.node_depth(node) == level) continue;
        glm::dvec3 sum(0.0);
        for (int c = 0; c < 4; ++c) sum += integral(tree.child(node, c));
        const double scale = max_abs(integral(node)) + 1e-3 * mean_radiance * tree.area(node);
        worst_children = std::max(worst_children, max_abs(sum - integral(node)) / scale);
      }
      const std::vector<glm::dvec3> bf = brute_force(e.chain, tree, rot);
      const std::vector<glm::dvec3> bf_remainder = brute_force(split.remainder, tree, rot);
      double wrong = 0.0, wrong_remainder = 0.0, wrong_sources = 0.0;
      for (uint32_t t = 0; t < tree.leaf_count(); ++t) {
        const uint32_t node = tree.leaf_node(t);
        const double scale = max_abs(bf[t]) + mean_radiance * tree.area(node);
        worst_leaf = std::max(worst_leaf, max_abs(integral(node) - bf[t]) / scale);
        wrong += max_abs(integral(node) - bf[t]);
        wrong_remainder += max_abs(p.remainder[node] - bf_remainder[t]);
        wrong_sources += max_abs(p.sources[node] - (bf[t] - bf_remainder[t]));
      }
      misplaced = std::max(misplaced, 0.5 * wrong / max_abs(total));
      misplaced_remainder = std::max(misplaced_remainder, 0.5 * wrong_remainder / max_abs(total));
      misplaced_sources = std::max(misplaced_sources, 0.5 * wrong_sources / max_abs(total));
    }
    const double tolerance = e.misplaced[size_t(level)];
    std::printf(
        "[projection] level %d %-22s children %.2e roots %.2e leaves: misplaced %.4f "
        "(tolerance %.3f): remainder %.4f, sources %.4f; worst leaf %.3f of (its integral + mean "
        "x area)\n",
        level, e.name.c_str(), worst_children, worst_roots, misplaced, tolerance,
        misplaced_remainder, misplaced_sources, worst_leaf);
    EXPECT_LE(worst_children, 1e-5) << e.name;
    EXPECT_LE(worst_roots, 1e-5) << e.name;
    EXPECT_LE(misplaced, tolerance) << e.name;
    EXPECT_LE(misplaced_remainder, e.remainder_part[size_t(level)]) << e.name;
    EXPECT_LE(misplaced_sources, e.sources_part[size_t(level)]) << e.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, ProjectionTest, ::testing::Range(0, 7));

// The occlusion form's unoccluded term: what a Lambert lobe (1/pi cos) receives with nothing in
// the way, the remainder's irradiance map (bilinear) plus the sources' exact cosines, against
// brute force over every base texel of the stored map (at its centre direction, in double), for
// normals of random rotations. Error relative to the largest irradiance of the environment
// (printed): suns about 1.4e-4 (their power is exact; the sky is constant), the sky gradient
// 2.2e-3 and forest.exr 3.3e-3 (bound 4e-3). What is left is the map's: bilinear reading across
// the octahedral map's fold lines is first-order accurate (the error halves with each doubling of
// kIrradianceSize: 1.2e-2 at 64, 5.5e-3 at 128, 2.2e-3 at 256 on the gradient), and R is read at
// 64 texels a side.
TEST(UnoccludedIrradiance, MatchesBruteForceOverTheStoredMap) {
  const gpu::BasisTables bt = gpu::build_basis_tables(basis::HaarBasis::at_level(1));
  std::mt19937_64 rng(99);
  for (const Environment& e : environments()) {
    const lighting::SplitEnvironment split = lighting::split_environment(e.chain);
    const std::vector<glm::vec4> packed = split.packed();
    const lighting::OctahedralMipChain irradiance = lighting::OctahedralMipChain::from_half(
        lighting::kIrradianceSize, 1, lighting::remainder_irradiance(split));
    const LightView view{&split.remainder, packed, &bt, &irradiance};
    const int n = e.chain.base_size();
    const double omega = conventions::octahedral_texel_solid_angle(n);
    auto brute = [&](const glm::dvec3& normal) {
      glm::dvec3 sum(0.0);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const glm::dvec3 d =
              conventions::octahedral_direction(glm::dvec2((i + 0.5) / n, (j + 0.5) / n));
          const double c = glm::dot(normal, d);
          if (c > 0) sum += glm::dvec3(e.chain.level(0)[size_t(j) * size_t(n) + size_t(i)]) * c;
        }
      }
      return sum * omega / 3.14159265358979323846;
    };
    std::vector<glm::mat3> rotations;
    for (int k = 0; k < 48; ++k) rotations.push_back(random_rotation(rng));
    std::vector<glm::dvec3> expected(rotations.size());
    tbb::parallel_for(size_t(0), rotations.size(),
                      [&](size_t k) { expected[k] = brute(glm::dvec3(rotations[k][2])); });
    double peak = 0, worst = 0;
    for (const glm::dvec3& x : expected) peak = std::max(peak, max_abs(x));
    for (size_t k = 0; k < rotations.size(); ++k) {
      const glm::dvec3 got(unoccluded_irradiance(view, rotations[k]));
      worst = std::max(worst, max_abs(got - expected[k]) / peak);
    }
    std::printf("[irradiance] %-22s worst error %.2e of the peak irradiance %.4g\n", e.name.c_str(),
                worst, peak);
    EXPECT_LT(worst, 4e-3) << e.name;
  }
}

}  // namespace
}  // namespace trillium::cpu
