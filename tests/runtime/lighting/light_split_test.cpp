// The remainder mirrored below the horizon (light_split.h mirror_below_horizon): each texel
// whose centre lies below the horizon takes the value of the texel holding its mirror direction,
// (x, -y, z); the rest keep theirs. A map whose texels hold their own centre directions shows
// both at once, for a few sizes, to float rounding of the directions.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "format/conventions/octahedral_map.h"
#include "runtime/lighting/light_split.h"

namespace trillium::lighting {
namespace {

glm::dvec3 centre(int i, int j, int n) {
  return conventions::octahedral_direction(glm::dvec2((i + 0.5) / n, (j + 0.5) / n));
}

TEST(LightSplit, MirrorBelowHorizonTakesTheMirrorTexel) {
  for (int n : {2, 8, 64, 256}) {
    std::vector<glm::vec3> map(size_t(n) * size_t(n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        map[size_t(j) * size_t(n) + size_t(i)] = glm::vec3(centre(i, j, n));
    const std::vector<glm::vec3> mirrored = mirror_below_horizon(map, n);
    int below = 0;
    double worst = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = centre(i, j, n);
        const glm::vec3 got = mirrored[size_t(j) * size_t(n) + size_t(i)];
        // Centres on the horizon (y = 0 to rounding) keep their value, which is their mirror too.
        const glm::dvec3 want = d.y < -1e-9 ? glm::dvec3(d.x, -d.y, d.z) : d;
        below += d.y < -1e-9;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(double(got[c]) - want[c]));
      }
    }
    EXPECT_LT(worst, 1e-6) << n << " x " << n;
    // The outer triangles hold half the texels, less the diagonal through the horizon's centres.
    EXPECT_EQ(below, n * n / 2 - n) << n << " x " << n;
  }
}

// The split keeps both chains: the mirrored one equals the remainder above the horizon.
TEST(LightSplit, RemainderAboveIsTheRemainderAboveTheHorizon) {
  const int n = 32;
  std::vector<glm::vec3> base(size_t(n) * size_t(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 d = centre(i, j, n);
      base[size_t(j) * size_t(n) + size_t(i)] = glm::vec3(float(1.0 + d.y), 0.5f, float(2.0 - d.x));
    }
  const SplitEnvironment s = split_environment(OctahedralMipChain::from_base(n, base));
  ASSERT_EQ(s.remainder_above.levels(), s.remainder.levels());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 d = centre(i, j, n);
      const size_t t = size_t(j) * size_t(n) + size_t(i);
      if (d.y > 1e-9) {
        EXPECT_EQ(s.remainder_above.level(0)[t], s.remainder.level(0)[t]);
      }
    }
  }
}

}  // namespace
}  // namespace trillium::lighting
