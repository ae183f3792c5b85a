#include "pipeline/generate/floor_tiles.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "format/image/tonemap.h"

namespace trillium::generate {

TileRegion tile_region(double u, double v) {
  const double cu = u * kTileCells, cv = v * kTileCells;
  const double fu = cu - std::floor(cu), fv = cv - std::floor(cv);
  const double edge = std::min(std::min(fu, 1.0 - fu), std::min(fv, 1.0 - fv));
  if (edge < kStripHalfWidth) return TileRegion::kStrip;
  const long i = long(std::floor(cv)), j = long(std::floor(cu));
  return ((i + j) % 2 == 0) ? TileRegion::kDark : TileRegion::kLight;
}

TileMaterial tile_material(TileRegion region) {
  switch (region) {
    case TileRegion::kDark:
      return {{0.035, 0.035, 0.04}, 0.15, 0.0};
    case TileRegion::kLight:
      return {{0.72, 0.69, 0.62}, 0.55, 0.0};
    case TileRegion::kStrip:
      return {{0.91, 0.67, 0.32}, 0.30, 1.0};
  }
  return {};
}

FloorTextures make_floor_tiles(int size) {
  if (size < 8 || size > 16384)
    throw std::invalid_argument("floor texture size must be in [8, 16384], got " +
                                std::to_string(size));
  FloorTextures t{image::Image(size, size, 3), image::Image(size, size, 3)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const TileMaterial m = tile_material(tile_region((x + 0.5) / size, (y + 0.5) / size));
      for (int c = 0; c < 3; ++c)
        t.base_color.at(x, y, c) = image::linear_to_srgb(float(m.base_color[c]));
      t.metallic_roughness.at(x, y, 0) = 1.0f;
      t.metallic_roughness.at(x, y, 1) = float(m.roughness);
      t.metallic_roughness.at(x, y, 2) = float(m.metallic);
    }
  }
  return t;
}

std::vector<std::filesystem::path> write_floor_tiles(const std::filesystem::path& dir,
                                                     const std::string& stem, int size) {
  const FloorTextures t = make_floor_tiles(size);
  const std::filesystem::path bc = dir / (stem + "_base_color.png");
  const std::filesystem::path mr = dir / (stem + "_metallic_roughness.png");
  image::write_png(bc, t.base_color,
                   {{"generator", "trillium generate floor-tiles"},
                    {"transfer", "sRGB"},
                    {"content", "base colour"}});
  image::write_png(mr, t.metallic_roughness,
                   {{"generator", "trillium generate floor-tiles"},
                    {"transfer", "linear"},
                    {"content", "R 1 (occlusion, unused), G roughness, B metallic"}});
  return {bc, mr};
}

}  // namespace trillium::generate
