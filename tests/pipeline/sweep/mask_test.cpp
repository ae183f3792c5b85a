// pipeline/sweep/mask.h: the meshes' interior mask, against counts worked out by hand.
#include "pipeline/sweep/mask.h"

#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

namespace trillium::sweep {
namespace {

// A 20 x 20 coverage image: a 10 x 10 square of A = 1 at (5..14, 5..14), one of its pixels
// (9, 9) only partly covered (A = 0.9).
image::Image square_with_a_hole() {
  image::Image c(20, 20, 4);
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 15; ++x) c.at(x, y, 3) = 1.0f;
  c.at(9, 9, 3) = 0.9f;
  return c;
}

TEST(MeshMask, KeepsFullyCoveredPixelsAwayFromEveryEdge) {
  const image::Image c = square_with_a_hole();
  // No erosion: every fully covered pixel, the partial one left out.
  EXPECT_EQ(mask_pixels(interior_mask(c, 0)), 99u);
  // Two 4-neighbour steps: the square shrinks to 6 x 6 (7..12), and the 13 pixels within
  // Manhattan distance 2 of (9, 9) that lie in it go too: of the 13, those with x and y in 7..12
  // are the 1 + 4 + 8 of distance 0, 1 and 2 (all inside), so 36 - 13 = 23.
  const image::Image m = interior_mask(c, 2);
  EXPECT_EQ(mask_pixels(m), 23u);
  EXPECT_EQ(m.at(12, 12, 0), 1.0f);
  EXPECT_EQ(m.at(13, 13, 0), 0.0f);  // one step from the square's edge
  EXPECT_EQ(m.at(11, 9, 0), 0.0f);   // two steps from the partial pixel
  EXPECT_EQ(m.at(11, 10, 0), 1.0f);  // three steps from it
}

TEST(MeshMask, ABorderPixelIsNeverInterior) {
  image::Image c(8, 8, 4);
  for (float& v : c.data) v = 1.0f;
  EXPECT_EQ(mask_pixels(interior_mask(c, 0)), 64u);
  EXPECT_EQ(mask_pixels(interior_mask(c, 1)), 36u);
  EXPECT_EQ(mask_pixels(interior_mask(c, 2)), 16u);
}

TEST(MeshMask, RefusesAnImageWithoutCoverage) {
  EXPECT_THROW(interior_mask(image::Image(4, 4, 3), 2), std::invalid_argument);
  EXPECT_THROW(interior_mask(image::Image(4, 4, 4), -1), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::sweep
