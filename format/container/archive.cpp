#include "format/container/archive.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "format/basis/geodesic_tree.h"
#include "format/basis/haar_basis.h"
#include "format/basis/icosahedron.h"

namespace trillium::format {

BasisId BasisId::current(int level) {
  BasisId id;
  id.level = level;
  id.orientation = basis::kOrientationName;
  id.numbering = basis::kNumberingName;
  id.wavelet = basis::kWaveletName;
  // FNV-1a 64 over the leaf areas' IEEE binary64 bytes, little-endian, in leaf order.
  uint64_t h = 0xcbf29ce484222325ull;
  for (double a : basis::GeodesicTree::at_level(level).leaf_areas()) {
    const uint64_t bits = std::bit_cast<uint64_t>(a);
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  }
  id.area_checksum = h;
  return id;
}

uint64_t RotationTable::sample_count() const {
  if (grid == "euler-zyz" && dims.size() == 3) {
    return uint64_t{dims[0]} * dims[1] * dims[2];
  }
  if (grid == "hopf-icosa" && dims.size() == 2 &&
      dims[0] <= static_cast<uint32_t>(basis::kMaxLevel)) {
    return (10 * basis::pow4(static_cast<int>(dims[0])) + 2) * dims[1];
  }
  return 0;
}

uint64_t PrefilteredEnvironment::texel_value_count() const {
  uint64_t n = 0;
  for (uint32_t m = 0; m < mip_count && m < 64; ++m) {
    const uint64_t side = std::max<uint64_t>(1, m < 32 ? base_size >> m : 0);
    n += side * side;
  }
  return 3 * n;
}

}  // namespace trillium::format
