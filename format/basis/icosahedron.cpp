#include "format/basis/icosahedron.h"

#include <cmath>

namespace trillium::basis {

std::array<long double, 3> icosahedron_vertex(int k) {
  // (+-1, +-phi) patterns in the order of the table in the header.
  static constexpr int kPattern[12][3] = {
      {-1, 2, 0},  {1, 2, 0},  {-1, -2, 0}, {1, -2, 0}, {0, -1, 2},  {0, 1, 2},
      {0, -1, -2}, {0, 1, -2}, {2, 0, -1},  {2, 0, 1},  {-2, 0, -1}, {-2, 0, 1},
  };
  const long double phi = (1.0L + std::sqrt(5.0L)) / 2.0L;
  const long double inv_norm = 1.0L / std::sqrt(1.0L + phi * phi);
  std::array<long double, 3> v{};
  for (int a = 0; a < 3; ++a) {
    const int p = kPattern[k][a];
    const long double mag = (p == 2 || p == -2) ? phi : (p == 0 ? 0.0L : 1.0L);
    v[a] = (p < 0 ? -mag : mag) * inv_norm;
  }
  return v;
}

}  // namespace trillium::basis
