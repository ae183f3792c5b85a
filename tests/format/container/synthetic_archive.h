// Realistic synthetic archives for the container, validator and fuzzer tests (no bake needed).
//
// Geometry: a bumpy sphere (with material texcoords and tangents) above a ground quad (without,
// so its atlas coordinates are TEXCOORD_0). Visibility: per covered texel, the visible fraction
// over the sphere of directions of a local frame, V = 0 below the horizon, occluded by two soft
// spherical caps and a wall whose positions vary smoothly over the atlas (neighbouring texels see
// similar occluders, as in a bake), optionally with the binomial noise of a ray-traced estimate;
// its leaf means are transformed and made sparse with basis::keep_largest. BRDF lobes: a
// Lambertian lobe (1 slice) and a Phong-like lobe over a 4 x 4 view grid. Light: a sky with a
// sun, as a Hopf rotation table and a prefiltered mip chain.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "format/basis/sparse_wavelets.h"
#include "format/container/archive.h"

#include <nlohmann/json.hpp>

namespace trillium::testing {

// keep = kKeepAll: every node of every texel, stored in the dense layout (the paper's setting at
// level 1: 80 coefficients per texel).
inline constexpr size_t kKeepAll = ~size_t{0};

struct SyntheticOptions {
  int level = 3;
  uint32_t atlas_size = 16;  // visibility textures are atlas_size^2 texels
  size_t keep = 24;          // kept wavelet nodes per texel (kKeepAll: dense)
  format::Encoding encoding = format::Encoding::kSnorm16;
  std::vector<int> band_edges;  // empty: {0, 1, ..., level}
  int rays_per_leaf = 0;        // 0: exact visible fractions; else binomial noise of that many rays
  uint64_t seed = 1;
};

// Visibility functions of the texels of a width x height atlas whose coverage bit is set.
std::vector<basis::SparseWaveletsF> synthetic_visibility(int level, uint32_t width, uint32_t height,
                                                         const std::vector<uint8_t>& coverage,
                                                         size_t keep, int rays_per_leaf,
                                                         uint64_t seed);
// A coverage bitmap with about 70% of the texels set (two charts with a gutter).
std::vector<uint8_t> synthetic_coverage(uint32_t width, uint32_t height);

format::ObjectArchive synthetic_object(const SyntheticOptions& options = {});
format::LightArchive synthetic_light(int level = 3, uint64_t seed = 1);

// GLB surgery for damaged variants: the JSON chunk of a GLB, and the GLB with its JSON chunk
// replaced (padded so the BIN chunk stays 8-aligned; bufferView offsets are BIN-relative, so the
// binary data needs no change).
nlohmann::json glb_json(const std::vector<uint8_t>& glb);
std::vector<uint8_t> with_json(const std::vector<uint8_t>& glb, const nlohmann::json& json);
// File offset of the BIN chunk's data, and of a bufferView's bytes.
uint64_t bin_data_offset(const std::vector<uint8_t>& glb);
uint64_t view_file_offset(const std::vector<uint8_t>& glb, size_t view);
// Appends `stored` to the BIN chunk (8-aligned, zeros between) as a new signed bufferView whose
// TRILLIUM_prt_relighting extension holds `ext` (compression etc.) and the checksum; `j` (the
// GLB's JSON, possibly already edited) gains the view and the longer buffer and becomes the
// result's JSON. The view's index is returned in *view.
std::vector<uint8_t> with_appended_view(std::vector<uint8_t> glb, nlohmann::json& j,
                                        const std::vector<uint8_t>& stored, nlohmann::json ext,
                                        size_t* view);
// An in-cap decompression bomb shared by many references: `glb` with one appended bufferView (a
// zstd frame of about 9 KiB decoding to kBombDecodedBytes, 16 MiB of float16 weights) that
// `refer(json, view, k)` makes the k-th of `references` references point at; by default new
// 1024 x 1024 x 2-lobe weight textures.
inline constexpr size_t kBombDecodedBytes = size_t{1024} * 1024 * 2 * 8;
using BombReference = std::function<void(nlohmann::json& j, size_t view, int k)>;
std::vector<uint8_t> shared_view_bomb(const std::vector<uint8_t>& glb, int references,
                                      const BombReference& refer);
// The default reference: a new 1024 x 1024 x 2-lobe weight texture on the bomb's view.
void bomb_as_weights(nlohmann::json& j, size_t view, int k);
std::vector<uint8_t> shared_view_bomb(const std::vector<uint8_t>& glb, int references);

}  // namespace trillium::testing
