// The resident scene: an object archive and its light archives decoded into what shading reads,
// in the packed layout of shaders/render/render_layout.h. The GL renderer (runtime/render)
// uploads these arrays unchanged and the CPU evaluator (runtime/cpu) reads them, so both shade
// from the same bytes.
//
// What is decoded, and what stays encoded:
//   geometry    every primitive's vertices (world space) and triangles, concatenated
//   visibility  per visibility texture: the item map (texel -> covered item, gutters dilated to
//               the nearest covered texel by breadth-first search, ties to the lower item), and
//               the coefficient set in the GPU sparse-set layout of runtime/gpu/sparse_set.h, in
//               the archive's own encoding, with the band regions filled as bands become resident
//               (coarse to fine, from a BandSource)
//   BRDF        every lobe slice as one merged sparse function in float32 (rho items)
//   weights     per-texel lobe weights as the archive's float16 (packed pairs)
//   lighting    per light archive: the prefiltered octahedral chain (float16, as stored) and the
//               rotation table decoded to float, re-indexed to the shading level on demand
//   paper mode  level-p leaf scaling coefficients of V (float16), rho and the table (float),
//               built on demand by paper_data()
//
// Compatibility (throws ResidentSceneError naming the archive and what differs): every archive's
// basis is this build's basis (names and area checksum), the object's visibility and lobe sets are
// at the object's level, every primitive names a visibility texture and a material, and a material
// has at most TRILLIUM_MAX_RHO_STREAMS lobe slices blended per pixel (lobes x 4 for view grids).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "format/basis/sparse_wavelets.h"
#include "format/container/archive.h"
#include "format/container/archive_io.h"
#include "format/container/limits.h"
#include "format/image/image.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/lighting/light_split.h"
#include "runtime/lighting/octahedral_sampler.h"
#include "runtime/scene/memory_report.h"
#include "runtime/scene/rotation_lookup.h"
#include "shaders/render/render_layout.h"

namespace trillium::runtime {

// What the resident scene refuses: archives it cannot hold together, options it cannot serve,
// budgets exceeded (format/scene/scene.h's scene::SceneError is the scene files' own).
class ResidentSceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  // A finding with a code (a limit of the resource budget, format/container/limits.h): the
  // message ends with " [CODE]", as an archive finding's does.
  ResidentSceneError(std::string code, const std::string& message)
      : std::runtime_error(message + " [" + code + "]"), code_(std::move(code)) {}
  const std::string& code() const { return code_; }  // "" for other errors

 private:
  std::string code_;
};

// Where visibility bands that are not resident yet come from. Thread-safe: the renderer calls it
// from its upload worker.
class BandSource {
 public:
  virtual ~BandSource() = default;
  virtual format::CoefficientBand band(size_t texture, int band) const = 0;
};

// Depth range and entry count of one band of a set, known before its data is read.
struct BandShape {
  int depth_begin = 0, depth_end = 0;
  uint64_t entries = 0;
};

struct VisibilityData {
  uint32_t width = 0, height = 0;
  uint32_t items = 0;              // covered texels
  std::vector<uint32_t> item_map;  // width * height, dilated
  gpu::SparseSetLayout layout;     // all bands planned; header.band_count = resident bands
  std::vector<BandShape> bands;
  format::Encoding encoding = format::Encoding::kSnorm16;
  bool dense = false;
  int resident_bands() const { return static_cast<int>(layout.header.band_count); }
};

struct LobeData {
  std::string kind;
  double roughness = 0.0;
  uint32_t view_resolution = 1;  // 1: constant (one slice)
  uint32_t first_item = 0;       // rho items of its slices
  // Energy correction (format/conventions/view_grid.h): the archive's albedo samples (empty:
  // none, the blend is used as it is) and each slice's energy sum_r c_r sqrt(a_r).
  std::vector<float> albedo;
  std::vector<float> slice_energy;
  uint32_t slice_count() const { return view_resolution * view_resolution; }
};

// A tangent-space normal map (glTF convention: RGB = (n + 1) / 2, +X right, +Y up the image,
// (0, 0) of TEXCOORD_0 at the image's top-left), applied to a material.
struct NormalMapSource {
  std::string material;  // material name in the object archive
  std::shared_ptr<const image::Image> image;
  float scale = 1.0f;
};

struct LightData {
  std::string name;
  double default_intensity = 1.0, default_rotation_deg = 0.0;
  // Prefiltered environment: float16 RGB, level-major (format::PrefilteredEnvironment).
  bool has_prefiltered = false;
  int base_size = 0, mip_count = 0;
  std::vector<uint16_t> prefiltered;   // as stored: radiance / prefiltered_scale
  lighting::OctahedralMipChain chain;  // the same values in float, for the CPU evaluator
  double prefiltered_scale = 1.0;      // applied through RenderFrame::light (render_frame.cpp)
  // What the lookup mode reads: the chain split into a capped remainder and compact sources
  // (lighting/light_split.h), and the sources as the GPU array.
  lighting::SplitEnvironment split;
  std::vector<glm::vec4> split_sources;
  // The remainder's irradiance map (lighting/irradiance_map.h): float16 as the GPU reads it, and
  // the same values as a one-level chain for the CPU evaluator.
  std::vector<uint16_t> irradiance;
  lighting::OctahedralMipChain irradiance_chain;
  // Rotation table: items 3 per sample, dense, at table_level.
  bool has_table = false;
  int table_level = 0;
  RotationTables rotations;
  format::CoefficientSet table_set;  // as in the archive (decoded on demand)
};

// The lighting arrays a table mode reads (TRILLIUM_RENDER_BINDING_LIGHT_FLOATS / _RECORDS).
struct PackedTable {
  std::vector<float> floats;
  uint32_t stride = 0;  // floats per rotation sample
  int level = 0;        // wavelet table: the shading level; paper table: the paper level
};

// Paper-mode data at one level (TRILLIUM_RENDER_BINDING_PAPER, render_layout.h).
struct PaperData {
  int level = 0;
  uint32_t leaves = 0;               // 20 * 4^level
  std::vector<uint32_t> words;       // see render_layout.h
  std::vector<float> inv_sqrt_area;  // 1 / sqrt(a_t), float(1 / sqrt(double)), by leaf
};

struct ResidentScene {
  int level = 0;  // the object's basis level
  std::string name;
  std::vector<gpu::RenderVertex> vertices;
  std::vector<glm::uvec4> triangles;  // (i0, i1, i2, primitive)
  glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};
  // Packed tables (render_layout.h) and their offsets.
  std::vector<glm::uvec4> records;
  std::vector<uint32_t> words;
  gpu::RenderRecordsA records_a{};
  gpu::RenderRecordsB records_b{};
  gpu::RenderWordsA words_a{};
  std::vector<VisibilityData> visibility;
  std::vector<LobeData> lobes;
  std::vector<basis::SparseWaveletsF> rho_functions;  // by rho item (every lobe's slices)
  std::vector<std::string> material_names;
  std::vector<int> primitive_visibility;  // by primitive
  std::vector<LightData> lights;
  std::shared_ptr<const BandSource> band_source;
  // What the on-demand tables may add (SceneOptions::budget).
  format::ResourceBudget budget;

  // Makes bands [0, count) of texture t resident on the CPU (fetching from band_source).
  void ensure_bands(size_t texture, int count);
  void ensure_all_bands();
  // On-demand tables (cached; throws ResidentSceneError when the light has no table or levels
  // mismatch).
  const PackedTable& wavelet_table(int light) const;
  const PackedTable& paper_table(int light, int level) const;
  const PaperData& paper_data(int level) const;

  // CPU bytes per part (what this object holds).
  MemoryReport cpu_memory() const;
  // Bytes of the packed arrays (vertices, triangles, records, words) by part, as cpu_bytes:
  // "geometry", "visibility/item-map", "weights", "normal-maps", "brdf/slices", "records".
  MemoryReport packed_parts() const;

 private:
  mutable std::map<int, PackedTable> wavelet_tables_;
  mutable std::map<std::pair<int, int>, PackedTable> paper_tables_;
  mutable std::map<int, PaperData> paper_data_;
};

struct SceneOptions {
  std::vector<NormalMapSource> normal_maps;
  // Skip (instead of refusing) normal maps naming a material the object archive lacks, e.g.
  // those a scene file lists for meshes that were baked into other archives.
  bool ignore_unknown_materials = false;
  // How each prefiltered environment is split for the lookup mode (max_sources 0: no sources).
  lighting::LightSplitOptions light_split;
  // The resource budget: the archives are read within its decoded-bytes, decompressions and
  // atlas-texel parts (format::ReadOptions::budget), and the scene's planned host and GPU bytes
  // are checked against host_bytes and gpu_bytes before anything is allocated
  // (ResidentSceneError with TRL_LIMIT_HOST_BYTES / TRL_LIMIT_GPU_BYTES / TRL_LIMIT_WORD_OFFSET).
  format::ResourceBudget budget;
};

// From archives in memory: `object` holds every band it has; those beyond resident_bands
// (-1: all) are kept by a memory BandSource and streamed later.
ResidentScene make_resident_scene(format::ObjectArchive object,
                                  std::vector<format::LightArchive> lights,
                                  const SceneOptions& options = {}, int resident_bands = -1);

// From archive files: the object's visibility sets are read with their first `resident_bands`
// bands (the rest stream from the file through a BandSource); BRDF slices and light archives are
// read whole.
ResidentScene load_resident_scene(const std::string& object_path,
                                  const std::vector<std::string>& light_paths,
                                  const SceneOptions& options = {}, int resident_bands = 1);
// The same from open readers (files or bytes; errors name each reader's name()), e.g. archives
// that arrive over a network, or the fuzzer's inputs (tests/fuzz/fuzz_player.cpp). The readers'
// own ReadOptions apply; the object's reader is shared with the BandSource that streams it.
ResidentScene load_resident_scene(std::shared_ptr<format::ArchiveReader> object,
                                  std::vector<format::ArchiveReader> lights,
                                  const SceneOptions& options = {}, int resident_bands = 1);

// The host (cpu_bytes) and GPU bytes a resident scene of these archives will hold in the arrays
// that grow with the archives' counts (geometry, item maps, visibility sets with every band
// planned, weights, normal maps, BRDF slices, prefiltered environments), computed from the
// counts alone: what build checks against SceneOptions::budget before it allocates. `shapes`:
// every band of every visibility texture (the object's visibility sets hold their heads only).
MemoryReport planned_memory(const format::ObjectArchive& object,
                            const std::vector<format::LightArchive>& lights,
                            const std::vector<std::vector<BandShape>>& shapes,
                            const SceneOptions& options = {});

// The covered-texel rank map of a visibility texture, then dilated (see the header comment):
// texel -> item. Exposed for tests.
std::vector<uint32_t> dilated_item_map(const format::VisibilityTexture& tex, uint32_t* items);

}  // namespace trillium::runtime
