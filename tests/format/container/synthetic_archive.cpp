#include "tests/format/container/synthetic_archive.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"
#include "format/container/buffer_codec.h"
#include "format/container/glb.h"
#include "format/container/half_float.h"

namespace trillium::testing {
namespace {

using format::Encoding;
constexpr double kPi = std::numbers::pi;

std::vector<int> default_edges(int level, const std::vector<int>& given) {
  if (!given.empty()) return given;
  std::vector<int> e;
  for (int d = 0; d <= level; ++d) e.push_back(d);
  return e;
}

// Occluder edges about 1.5 degrees wide: the leaf means of sharp occlusion at level 5.
double smooth_step(double x) {
  return std::clamp(x * 40.0 + 0.5, 0.0, 1.0);
}

// Visible fraction in local direction d of texel (u, v).
double visibility(const glm::dvec3& d, double u, double v) {
  const double horizon = smooth_step(d.z);
  const glm::dvec3 c1 = glm::normalize(glm::dvec3(std::cos(6 * u), std::sin(6 * u), 0.4 + 0.5 * v));
  const glm::dvec3 c2 = glm::normalize(glm::dvec3(-0.5 + u, 0.7, 0.3 + 0.2 * v));
  auto cap = [&](const glm::dvec3& c, double r) {
    return smooth_step(std::acos(std::clamp(glm::dot(d, c), -1.0, 1.0)) - r);
  };
  const double wall = smooth_step(d.x - (0.6 - 0.4 * u)) * std::clamp(d.z * 3.0, 0.0, 1.0);
  return horizon * cap(c1, 0.45 + 0.2 * v) * cap(c2, 0.3) * (1.0 - 0.999 * wall);
}

void make_sphere(format::Primitive& p, int rings, int segments) {
  p.name = "sphere";
  for (int i = 0; i <= rings; ++i) {
    for (int j = 0; j <= segments; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * j / segments;
      const glm::dvec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      const double r = 0.5 * (1.0 + 0.05 * std::sin(5 * ph) * std::sin(3 * th));
      p.positions.push_back(glm::vec3(n * r + glm::dvec3(0, 0.6, 0)));
      p.normals.push_back(glm::vec3(n));
      const glm::vec3 t(-std::sin(ph), 0.0, std::cos(ph));
      p.frame_tangent.push_back(glm::vec4(t, 1.0f));
      p.tangents.push_back(glm::vec4(t, 1.0f));
      p.uv0.push_back({float(j) / segments * 2.0f, float(i) / rings});
      p.atlas_uv.push_back({0.02f + 0.46f * j / segments, 0.02f + 0.96f * i / rings});
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = i * (segments + 1) + j, b = a + 1, c = a + segments + 1, d = c + 1;
      if (i > 0) p.indices.insert(p.indices.end(), {a, c, b});
      if (i < rings - 1) p.indices.insert(p.indices.end(), {b, c, d});
    }
  }
}

void make_ground(format::Primitive& p) {
  p.name = "ground";
  const int n = 4;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      p.positions.push_back({-2.0f + 4.0f * j / n, 0.0f, -2.0f + 4.0f * i / n});
      p.normals.push_back({0, 1, 0});
      p.frame_tangent.push_back({1, 0, 0, 1});
      p.atlas_uv.push_back({0.52f + 0.46f * j / n, 0.02f + 0.96f * i / n});
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const uint32_t a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      p.indices.insert(p.indices.end(), {a, c, b, b, c, d});
    }
  }
}

// A Phong-like lobe around the mirror direction of view slice (sx, sy), times cos.
std::vector<double> lobe_means(const basis::HaarBasis& b, int sx, int sy, int n, double exponent) {
  const double x = (sx + 0.5) / n * 2 - 1, y = (sy + 0.5) / n * 2 - 1;
  glm::dvec3 view(x, y, std::max(0.05, 1.0 - std::fabs(x) - std::fabs(y)));
  view = glm::normalize(view);
  const glm::dvec3 mirror(-view.x, -view.y, view.z);
  return basis::project_leaf_means(
      b.tree(),
      [&](const glm::dvec3& d) {
        if (d.z <= 0.0) return 0.0;
        return std::pow(std::max(0.0, glm::dot(d, mirror)), exponent) * d.z * (exponent + 2) /
               (2 * kPi);
      },
      2);
}

double sky(const glm::dvec3& d) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, 0.8, 0.5));
  const double s = std::pow(std::max(0.0, glm::dot(d, sun)), 200.0) * 40.0;
  return 0.2 + 0.6 * std::max(0.0, d.y) + s;
}

}  // namespace

std::vector<uint8_t> synthetic_coverage(uint32_t width, uint32_t height) {
  std::vector<uint8_t> bits((size_t{width} * height + 7) / 8, 0);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const bool left = u > 0.02 && u < 0.48 && v > 0.02 && v < 0.98;
      const bool right =
          u > 0.52 && u < 0.98 && v > 0.02 && v < 0.98 && std::hypot(u - 0.75, v - 0.5) < 0.45;
      if (left || right) {
        const size_t i = size_t{y} * width + x;
        bits[i / 8] |= static_cast<uint8_t>(1u << (i % 8));
      }
    }
  }
  return bits;
}

std::vector<basis::SparseWaveletsF> synthetic_visibility(int level, uint32_t width, uint32_t height,
                                                         const std::vector<uint8_t>& coverage,
                                                         size_t keep, int rays, uint64_t seed) {
  const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
  const basis::GeodesicTree& tree = b.tree();
  std::vector<glm::dvec3> dirs(tree.leaf_count());
  for (uint32_t i = 0; i < tree.leaf_count(); ++i) dirs[i] = tree.centre(tree.leaf_node(i));
  std::mt19937_64 rng(seed);
  std::vector<basis::SparseWaveletsF> items;
  std::vector<double> means(tree.leaf_count());
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const size_t i = size_t{y} * width + x;
      if (!(coverage[i / 8] >> (i % 8) & 1)) continue;
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      for (uint32_t l = 0; l < tree.leaf_count(); ++l) {
        double m = visibility(dirs[l], u, v);
        if (rays > 0) m = std::binomial_distribution<int>(rays, m)(rng) / double(rays);
        means[l] = m;
      }
      const std::vector<double> dense = b.analyse_means(means);
      if (keep == kKeepAll) {  // every node, zeros included (the dense layout)
        basis::SparseWavelets all;
        for (int r = 0; r < basis::kRootCount; ++r) all.roots[r] = dense[r];
        for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
          all.nodes.push_back(w);
          all.details.push_back({dense[20 + 3 * w], dense[21 + 3 * w], dense[22 + 3 * w]});
        }
        items.push_back(basis::convert<float>(all));
      } else {
        items.push_back(basis::convert<float>(basis::keep_largest(b, dense, keep)));
      }
    }
  }
  return items;
}

format::ObjectArchive synthetic_object(const SyntheticOptions& o) {
  format::ObjectArchive a;
  a.basis = format::BasisId::current(o.level);
  const std::vector<int> edges = default_edges(o.level, o.band_edges);
  format::Primitive sphere, ground;
  make_sphere(sphere, 12, 24);
  make_ground(ground);
  sphere.material = 0;
  sphere.visibility = 0;
  ground.material = 1;
  ground.visibility = 1;
  a.primitives = {sphere, ground};
  for (int t = 0; t < 2; ++t) {
    format::VisibilityTexture v;
    v.width = v.height = o.atlas_size;
    v.coverage = synthetic_coverage(v.width, v.height);
    const auto items = synthetic_visibility(o.level, v.width, v.height, v.coverage, o.keep,
                                            o.rays_per_leaf, o.seed + t);
    v.coefficients = format::encode_set(o.level, items, o.encoding, edges, o.keep == kKeepAll);
    a.visibility.push_back(std::move(v));
  }
  const basis::HaarBasis& b = basis::HaarBasis::at_level(o.level);
  {  // Lambert: one dense slice, rho = cos / pi.
    format::BrdfLobe lambert;
    lambert.kind = "lambert";
    const auto means = basis::project_leaf_means(
        b.tree(), [](const glm::dvec3& d) { return std::max(0.0, d.z) / kPi; }, 2);
    const auto item =
        basis::convert<float>(basis::keep_largest(b, b.analyse_means(means), 1u << 30));
    lambert.slices =
        format::encode_set(o.level, std::vector{item}, Encoding::kFloat16, edges, false);
    a.lobes.push_back(std::move(lambert));
  }
  {  // Phong-like specular over a 4 x 4 view grid.
    format::BrdfLobe spec;
    spec.kind = "phong-test";
    spec.roughness = 0.25;
    spec.views = {"octahedral-hemisphere", 4};
    std::vector<basis::SparseWaveletsF> slices;
    for (int sy = 0; sy < 4; ++sy) {
      for (int sx = 0; sx < 4; ++sx) {
        slices.push_back(basis::convert<float>(
            basis::keep_largest(b, b.analyse_means(lobe_means(b, sx, sy, 4, 30.0)), 2 * o.keep)));
      }
    }
    spec.slices = format::encode_set(o.level, slices, Encoding::kFloat32, edges, false);
    spec.albedo = {0.95f, 0.94f, 0.9f, 0.85f, 0.9f, 1.0f};  // every 18 degrees (format 1.2)
    a.lobes.push_back(std::move(spec));
  }
  format::Material m0;
  m0.name = "painted";
  m0.base_color = {0.7f, 0.2f, 0.1f};
  m0.roughness = 0.25f;
  m0.lobes = {0, 1};
  m0.lobe_weights = {{0.7f, 0.2f, 0.1f}, {0.04f, 0.04f, 0.04f}};
  format::Material m1;
  m1.name = "ground";
  m1.lobes = {0, 1};
  m1.weight_texture = 0;
  a.materials = {m0, m1};
  format::WeightTexture w;
  w.width = w.height = o.atlas_size;
  w.lobe_count = 2;
  for (uint32_t k = 0; k < 2; ++k) {
    for (uint32_t y = 0; y < w.height; ++y) {
      for (uint32_t x = 0; x < w.width; ++x) {
        const float checker = ((x / 4 + y / 4) % 2) ? 0.8f : 0.3f;
        const float c[4] = {checker, checker * 0.9f, k ? 0.04f : 0.5f, 0.0f};
        for (float f : c) w.texels.push_back(format::float_to_half(k ? 0.04f : f));
      }
    }
  }
  a.weights.push_back(std::move(w));
  a.bake_info = {{"generator", "synthetic_object"}, {"seed", o.seed}, {"keep", o.keep}};
  return a;
}

format::LightArchive synthetic_light(int level, uint64_t seed) {
  format::LightArchive a;
  a.basis = format::BasisId::current(level);
  a.intensity = 1.5;
  a.rotation_deg = 30.0;
  const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
  format::RotationTable t;
  t.grid = "hopf-icosa";
  t.dims = {0, 3};  // 12 axes x 3 twists
  std::vector<basis::SparseWaveletsF> items;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tint(0.9, 1.1);
  for (uint64_t s = 0; s < t.sample_count(); ++s) {
    const double a_rot = 2 * kPi * s / double(t.sample_count());
    const auto means = basis::project_leaf_means(
        b.tree(),
        [&](const glm::dvec3& d) {
          const glm::dvec3 r(std::cos(a_rot) * d.x - std::sin(a_rot) * d.z, d.y,
                             std::sin(a_rot) * d.x + std::cos(a_rot) * d.z);
          return sky(r);
        },
        2);
    const std::vector<double> dense = b.analyse_means(means);
    for (int c = 0; c < 3; ++c) {
      basis::SparseWavelets f = basis::sparsify(b, dense);
      const double k = tint(rng);
      for (double& r : f.roots) r *= k;
      for (auto& d : f.details) {
        for (double& x : d) x *= k;
      }
      items.push_back(basis::convert<float>(f));
    }
  }
  t.coefficients =
      format::encode_set(level, items, Encoding::kFloat16, default_edges(level, {}), true);
  a.table = std::move(t);
  format::PrefilteredEnvironment e;
  e.base_size = 16;
  e.mip_count = 5;
  for (uint32_t m = 0; m < e.mip_count; ++m) {
    const uint32_t side = std::max(1u, e.base_size >> m);
    for (uint32_t y = 0; y < side; ++y) {
      for (uint32_t x = 0; x < side; ++x) {
        const float v = 0.2f + 0.6f * float(y) / side;
        for (int c = 0; c < 3; ++c)
          e.texels.push_back(format::float_to_half(v * (1.0f + 0.1f * c)));
      }
    }
  }
  a.prefiltered = std::move(e);
  a.bake_info = {{"generator", "synthetic_light"}, {"seed", seed}};
  return a;
}

namespace {
uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  if (at + 4 > b.size()) throw std::out_of_range("GLB too short");
  uint32_t v;
  std::memcpy(&v, &b[at], 4);
  return v;
}
}  // namespace

nlohmann::json glb_json(const std::vector<uint8_t>& glb) {
  const uint32_t n = le32(glb, 12);
  return nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + n);
}

uint64_t bin_data_offset(const std::vector<uint8_t>& glb) {
  return 20 + le32(glb, 12) + 8;
}

uint64_t view_file_offset(const std::vector<uint8_t>& glb, size_t view) {
  return bin_data_offset(glb) + glb_json(glb)["bufferViews"][view].value("byteOffset", uint64_t{0});
}

std::vector<uint8_t> with_json(const std::vector<uint8_t>& glb, const nlohmann::json& json) {
  std::string text = json.dump();
  const uint64_t padded = format::padded_json_length(text.size());
  text.resize(padded, ' ');
  const uint32_t old_json = le32(glb, 12);
  const size_t rest = 20 + old_json;  // BIN chunk header and data, if any
  const uint64_t bin_bytes = glb.size() - rest;
  std::vector<uint8_t> out = format::glb_prefix(padded, bin_bytes >= 8 ? bin_bytes - 8 : 0);
  if (bin_bytes < 8) {  // no BIN chunk: fix the total length
    const uint32_t total = static_cast<uint32_t>(20 + padded);
    std::memcpy(&out[8], &total, 4);
  }
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), glb.begin() + static_cast<std::ptrdiff_t>(rest), glb.end());
  return out;
}

std::vector<uint8_t> with_appended_view(std::vector<uint8_t> glb, nlohmann::json& j,
                                        const std::vector<uint8_t>& stored, nlohmann::json ext,
                                        size_t* view) {
  const uint64_t bin = bin_data_offset(glb);
  const uint64_t offset = (glb.size() - bin + 7) / 8 * 8;
  glb.resize(bin + offset, 0);
  glb.insert(glb.end(), stored.begin(), stored.end());
  glb.resize((glb.size() + 3) / 4 * 4, 0);
  const uint32_t bin_length = static_cast<uint32_t>(glb.size() - bin);  // the BIN chunk header's
  std::memcpy(&glb[bin - 8], &bin_length, 4);
  ext["checksum"] = format::checksum_hex(format::checksum_xxh3(stored));
  *view = j["bufferViews"].size();
  j["bufferViews"].push_back({{"buffer", 0},
                              {"byteOffset", offset},
                              {"byteLength", stored.size()},
                              {"extensions", {{format::kExtensionName, ext}}}});
  j["buffers"][0]["byteLength"] = offset + stored.size();
  return with_json(glb, j);
}

std::vector<uint8_t> shared_view_bomb(const std::vector<uint8_t>& glb, int references,
                                      const BombReference& refer) {
  // float16 zeros with a pseudo-random (finite) first 8 KiB, so the zstd frame (about 9 KiB)
  // stays within the ratio cap of 4096x.
  std::vector<uint8_t> decoded(kBombDecodedBytes, 0);
  uint32_t state = 12345;
  for (size_t i = 0; i < 8192; i += 2) {
    state = state * 1664525u + 1013904223u;
    const uint16_t h = static_cast<uint16_t>((state >> 16) & 0x3bffu);
    std::memcpy(&decoded[i], &h, 2);
  }
  nlohmann::json j = glb_json(glb);
  size_t view = 0;
  const std::vector<uint8_t> out =
      with_appended_view(glb, j, format::zstd_compress(decoded, 6),
                         {{"compression", "zstd"}, {"decodedByteLength", decoded.size()}}, &view);
  for (int k = 0; k < references; ++k) refer(j, view, k);
  return with_json(out, j);
}

void bomb_as_weights(nlohmann::json& j, size_t view, int) {
  // 1024 x 1024 texels x 2 lobes x 8 bytes: the bomb's decoded size exactly.
  j["extensions"][format::kExtensionName]["weightTextures"].push_back(
      {{"width", 1024}, {"height", 1024}, {"lobeCount", 2}, {"bufferView", view}});
}

std::vector<uint8_t> shared_view_bomb(const std::vector<uint8_t>& glb, int references) {
  return shared_view_bomb(glb, references, bomb_as_weights);
}

}  // namespace trillium::testing
