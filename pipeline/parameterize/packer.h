// Bitmap packing of chart footprints (internal to parameterize/).
//
// Each item is a footprint bitmap cropped to its claimed texels. The atlas keeps one occupancy bit
// per texel; an item fits at (x, y) when none of its claimed texels lands on an occupied one, so
// charts interlock and small ones drop into the holes and notches of large ones. Items go largest
// first (claimed texels, then index); each takes the lowest row, then the lowest column, then the
// lowest quarter turn at which it fits (bottom-left first fit). Per candidate row the columns are
// found exactly by intersecting, over the item's runs of claimed texels, the column intervals
// that keep each run on a free run of its atlas row (rows whose longest free run is too short are
// skipped at once). Integer work only: deterministic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trillium::pipeline::parameterize {

struct PackItem {
  int w = 0, h = 0;           // cropped size
  std::vector<uint8_t> bits;  // w * h, row-major, 1 = claimed
  size_t texels = 0;          // claimed texels
};

struct Placement {
  int x = 0, y = 0;  // where the turned item's (0, 0) lands
  int rotation = 0;  // quarter turns: see below
};

// Quarter turn r of item coordinates (x, y) in a w x h item (texel indices):
//   0: (x, y)   1: (h-1-y, x)   2: (w-1-x, h-1-y)   3: (y, w-1-x)
// and of continuous coordinates q in [0, w] x [0, h]:
//   0: q   1: (h - q.y, q.x)   2: (w - q.x, h - q.y)   3: (q.y, w - q.x)
struct TurnedTexel {
  int x = 0, y = 0;
};
TurnedTexel turned_texel(int x, int y, int w, int h, int rotation);

// Packs into width x height; returns false as soon as an item fits nowhere. On success `out[i]`
// is item i's placement.
bool pack_items(const std::vector<PackItem>& items, int width, int height,
                std::vector<Placement>& out);

}  // namespace trillium::pipeline::parameterize
