// Pixel masks of a scene against `trillium reference`: the ground off the mesh and the mesh, from
// a full reference (alpha: coverage) and a --no-ground one, 2 px in from their edges, for the
// sample-scene tests that score a floor and an object separately. Header-only.
#pragma once

#include <utility>
#include <vector>

#include "format/image/image.h"

namespace trillium::samples {

// A mask of width x height pixels.
struct Mask {
  int width = 0, height = 0;
  std::vector<char> in;
  bool at(int x, int y) const { return in[size_t(y) * size_t(width) + size_t(x)] != 0; }
};

// The mask shrunk by `n` pixels (4-neighbourhood), with the image border left out.
inline Mask erode(Mask m, int n) {
  for (int step = 0; step < n; ++step) {
    Mask e = m;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const bool border = x == 0 || y == 0 || x == m.width - 1 || y == m.height - 1;
        e.in[size_t(y) * size_t(m.width) + size_t(x)] = !border && m.at(x, y) && m.at(x - 1, y) &&
                                                        m.at(x + 1, y) && m.at(x, y - 1) &&
                                                        m.at(x, y + 1);
      }
    m = std::move(e);
  }
  return m;
}

// Pixels where `keep(reference alpha, mesh alpha)` holds, eroded by 2 px.
template <class Keep>
Mask mask_of(const image::Image& ref, const image::Image& mesh, Keep keep) {
  Mask m{ref.width, ref.height, std::vector<char>(size_t(ref.width) * size_t(ref.height), 0)};
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x)
      m.in[size_t(y) * size_t(ref.width) + size_t(x)] = keep(ref.at(x, y, 3), mesh.at(x, y, 3));
  return erode(m, 2);
}

// The ground where the mesh is not, and the mesh.
inline Mask ground_mask(const image::Image& ref, const image::Image& mesh) {
  return mask_of(ref, mesh, [](float full, float m) { return full >= 0.999f && m <= 0.0f; });
}
inline Mask mesh_mask(const image::Image& ref, const image::Image& mesh) {
  return mask_of(ref, mesh, [](float, float m) { return m >= 1.0f; });
}

}  // namespace trillium::samples
