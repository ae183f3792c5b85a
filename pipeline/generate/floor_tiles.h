// The tiled floor texture of the textured-floor samples: a glTF metallic-roughness material
// whose base colour, roughness and metallic vary over the surface (the paper's figure: a glossy
// object on a textured floor).
//
// Pattern, per texture repeat (u, v in [0, 1), glTF's top-left origin): a 4 x 4 checkerboard of
// polished dark stone and honed light stone, the tiles separated by brass inlay strips
// (metallic). Cell (i, j) = (floor(4v), floor(4u)); a texel is strip when its centre lies within
// kStripHalfWidth (in cell units) of a cell edge, else dark when i + j is even, light when odd.
// The pattern is periodic (the strips straddle u, v = 0), so REPEAT wrapping shows no seam.
//
//   region  base colour (linear)   roughness  metallic
//   dark    (0.035, 0.035, 0.04)   0.15       0
//   light   (0.72, 0.69, 0.62)     0.55       0
//   strip   (0.91, 0.67, 0.32)     0.30       1
//
// Files (both size x size, 8-bit RGB PNG, glTF semantics):
//   <stem>_base_color.png          sRGB-encoded base colour
//   <stem>_metallic_roughness.png  linear: R = 1 (unused occlusion), G = roughness, B = metallic
#pragma once

#include <filesystem>
#include <vector>

#include <glm/vec3.hpp>

#include "format/image/image.h"

namespace trillium::generate {

inline constexpr int kTileCells = 4;
inline constexpr double kStripHalfWidth = 0.04;

struct TileMaterial {
  glm::dvec3 base_color{0.0};
  double roughness = 0.0;
  double metallic = 0.0;
};

enum class TileRegion { kDark, kLight, kStrip };

TileRegion tile_region(double u, double v);
TileMaterial tile_material(TileRegion region);

struct FloorTextures {
  image::Image base_color;          // display-encoded (sRGB) RGB in [0, 1]
  image::Image metallic_roughness;  // linear RGB in [0, 1]
};

// size in [8, 16384].
FloorTextures make_floor_tiles(int size);

// Writes <dir>/<stem>_base_color.png and <dir>/<stem>_metallic_roughness.png (atomically) and
// returns their paths in that order.
std::vector<std::filesystem::path> write_floor_tiles(const std::filesystem::path& dir,
                                                     const std::string& stem, int size);

}  // namespace trillium::generate
