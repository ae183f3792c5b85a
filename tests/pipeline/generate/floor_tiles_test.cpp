// The floor-tiles texture: the documented regions, a seamless repeat, and PNG files that decode
// (sRGB base colour, linear metallic-roughness) to the documented material values.
#include <cmath>

#include <gtest/gtest.h>

#include "format/image/image.h"
#include "pipeline/generate/floor_tiles.h"
#include "tests/pipeline/generate/test_util.h"

namespace trillium::generate {
namespace {

TEST(FloorTiles, Regions) {
  EXPECT_EQ(tile_region(0.125, 0.125), TileRegion::kDark);   // cell (0, 0)
  EXPECT_EQ(tile_region(0.375, 0.125), TileRegion::kLight);  // cell (0, 1)
  EXPECT_EQ(tile_region(0.375, 0.375), TileRegion::kDark);   // cell (1, 1)
  EXPECT_EQ(tile_region(0.125, 0.875), TileRegion::kLight);  // cell (3, 0)
  EXPECT_EQ(tile_region(0.25, 0.6), TileRegion::kStrip);     // on a cell edge
  EXPECT_EQ(tile_region(0.001, 0.6), TileRegion::kStrip);    // on the repeat's edge
  EXPECT_EQ(tile_region(0.999, 0.6), TileRegion::kStrip);
  // The strip's inner edge, kStripHalfWidth cells from the cell edge at u = 0.25.
  EXPECT_EQ(tile_region((1.0 - kStripHalfWidth - 1e-6) / 4, 0.125), TileRegion::kDark);
  EXPECT_EQ(tile_region((1.0 - kStripHalfWidth + 1e-6) / 4, 0.125), TileRegion::kStrip);
  // The pattern repeats with period 1 in u and v.
  for (double u = 0.0; u < 1.0; u += 0.0371)
    for (double v = 0.0; v < 1.0; v += 0.0437)
      EXPECT_EQ(tile_region(u, v), tile_region(u + 1, v - 1));
}

TEST(FloorTiles, PngsDecodeToTheMaterial) {
  testing::TempDir dir;
  const int n = 128;
  const auto files = write_floor_tiles(dir.path(), "tiles", n);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "tiles_base_color.png");
  EXPECT_EQ(files[1].filename(), "tiles_metallic_roughness.png");
  const image::Image bc = image::read_image(files[0], /*srgb_to_linear=*/true);
  const image::Image mr = image::read_image(files[1], /*srgb_to_linear=*/false);
  ASSERT_EQ(bc.width, n);
  ASSERT_EQ(mr.height, n);
  int counts[3] = {0, 0, 0};
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const TileRegion r = tile_region((x + 0.5) / n, (y + 0.5) / n);
      ++counts[int(r)];
      const TileMaterial m = tile_material(r);
      for (int c = 0; c < 3; ++c) {
        // 8-bit sRGB: a step is at most about 1/255 of the value's sRGB code, relative ~1.5%.
        EXPECT_NEAR(bc.at(x, y, c), m.base_color[c], 0.02 * m.base_color[c] + 1e-3);
      }
      EXPECT_NEAR(mr.at(x, y, 1), m.roughness, 0.5 / 255 + 1e-6);
      EXPECT_NEAR(mr.at(x, y, 2), m.metallic, 0.5 / 255 + 1e-6);
    }
  }
  // Every region is present; strips cover 1 - (1 - 2 w)^2 of the surface.
  const double strip = 1.0 - std::pow(1.0 - 2.0 * kStripHalfWidth, 2);
  EXPECT_NEAR(double(counts[int(TileRegion::kStrip)]) / (n * n), strip, 0.04);
  EXPECT_NEAR(double(counts[int(TileRegion::kDark)]), double(counts[int(TileRegion::kLight)]),
              0.02 * n * n);
  // Seamless: the first and last rows and columns are strip, so REPEAT wraps strip onto strip.
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(mr.at(0, i, 2), 1.0f);
    EXPECT_EQ(mr.at(n - 1, i, 2), 1.0f);
    EXPECT_EQ(mr.at(i, 0, 2), 1.0f);
    EXPECT_EQ(mr.at(i, n - 1, 2), 1.0f);
  }
  EXPECT_THROW(make_floor_tiles(4), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::generate
