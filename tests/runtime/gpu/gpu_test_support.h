// Shared by the GPU tests: the embedded test shaders layered over the built-in ones, and
// random sparse functions shaped like the bake's (clustered subtrees at every depth).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <span>
#include <vector>

#include "format/basis/haar_basis.h"
#include "format/basis/sparse_wavelets.h"
#include "runtime/gl/shader_library.h"

namespace trillium::gl::testing {
std::span<const ShaderFile> test_shader_files();  // tests/runtime/gpu/shaders (generated)

inline ShaderLibrary test_library() {
  ShaderLibrary lib = ShaderLibrary::builtin();
  lib.add(test_shader_files());
  return lib;
}
}  // namespace trillium::gl::testing

namespace trillium::gpu::testing {

// k distinct wavelet nodes (k capped at the wavelet count): half clustered (descendants of a
// few random nodes, so listed ancestors stack up), half at uniformly drawn depths; details
// N(0, 1) x 10^U(-mag, mag), roots likewise; `positive_roots` makes the roots positive.
inline basis::SparseWavelets random_function(const basis::HaarBasis& b, std::mt19937_64& rng,
                                             size_t k, double mag, bool positive_roots = false) {
  basis::SparseWavelets f;
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> e(-mag, mag);
  auto value = [&] { return n(rng) * std::pow(10.0, e(rng)); };
  for (double& r : f.roots) r = positive_roots ? std::fabs(value()) + 0.1 : value();
  const uint32_t count = b.wavelet_count();
  k = std::min<size_t>(k, count);
  const basis::TreeShape shape = b.wavelet_shape();
  std::set<uint32_t> nodes;
  std::uniform_int_distribution<uint32_t> any(0, count ? count - 1 : 0);
  while (nodes.size() < k / 2) {
    // A random node and a random walk below it.
    uint32_t id = any(rng);
    int d = b.wavelet_depth(id);
    nodes.insert(id);
    while (d + 1 < b.level() && nodes.size() < k / 2 && std::bernoulli_distribution(0.8)(rng)) {
      id = shape.child_id(id, d, std::uniform_int_distribution<int>(0, 3)(rng));
      ++d;
      nodes.insert(id);
    }
  }
  while (nodes.size() < k) {
    const int depth = std::uniform_int_distribution<int>(0, b.level() - 1)(rng);
    basis::NodePath p;
    p.root = std::uniform_int_distribution<int>(0, 19)(rng);
    p.depth = depth;
    for (int j = 0; j < depth; ++j)
      p.digits[j] = uint8_t(std::uniform_int_distribution<int>(0, 3)(rng));
    nodes.insert(basis::encode_node(shape, p));
  }
  for (uint32_t id : nodes) {
    f.nodes.push_back(id);
    f.details.push_back({value(), value(), value()});
  }
  return f;
}

// k log-uniform in [1, 256].
inline size_t random_k(std::mt19937_64& rng) {
  return static_cast<size_t>(
      std::exp(std::uniform_real_distribution<double>(0.0, std::log(256.5))(rng)));
}

}  // namespace trillium::gpu::testing
