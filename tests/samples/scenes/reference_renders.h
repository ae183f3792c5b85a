// What the sample-scene tests score a floor and an object against: `trillium reference` renders
// of the scene (two seeds, and one without the ground for the mesh's coverage) and the pixel masks
// from them, the ground off the mesh and the mesh, 2 px in from their edges. Header-only.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "format/image/image.h"
#include "tests/support/tools.h"

namespace trillium::samples {

// The reference renders: 256 spp with seeds 0 and 1, and 1 spp without the ground (alpha: the
// mesh's coverage), written to dir/<prefix>ref0.exr, ... with `flags` added (an image size).
// A failed run fails the test (check HasFatalFailure()).
struct References {
  image::Image seed0, seed1, mesh;
};
inline References render_references(const std::filesystem::path& scene,
                                    const std::filesystem::path& dir, const std::string& prefix,
                                    const std::string& flags = "") {
  const auto render = [&](const std::string& name, const std::string& settings) {
    const std::filesystem::path out = dir / (prefix + name + ".exr");
    testing::run_ok(fmt::format("{} reference {} {} {} -o {} -q", testing::tool("trillium"),
                                scene.string(), flags, settings, out.string()));
    return std::filesystem::exists(out) ? image::read_image(out, false) : image::Image();
  };
  References r;
  r.seed0 = render("ref0", "--spp 256 --seed 0");
  r.seed1 = render("ref1", "--spp 256 --seed 1");
  r.mesh = render("bunny", "--spp 1 --no-ground");
  return r;
}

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
