// The in-memory form of Trillium's two archive kinds (format/spec/README.md is the file format):
//
//   ObjectArchive  geometry (Draco), visibility textures, BRDF lobes and material weights
//   LightArchive   the lighting: a rotation table (the paper) and/or a prefiltered environment
//
// Both are .glb files carrying the glTF extension TRILLIUM_prt_relighting (not required, so any
// glTF viewer shows the fallback). Everything here is what the file holds, encoded values
// included, so write -> read gives the same data bit for bit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include "format/container/coefficient_set.h"

namespace trillium::format {

inline constexpr const char* kExtensionName = "TRILLIUM_prt_relighting";
inline constexpr int kFormatMajor = 1;
// 1.1: prefiltered.scale; 1.2: lobe albedo; 1.3: weight textures over the material coordinates
inline constexpr int kFormatMinor = 3;

// Names the basis a coefficient refers to; object and light archives must agree on all of it.
struct BasisId {
  int level = 0;
  std::string orientation;  // basis::kOrientationName
  std::string numbering;    // basis::kNumberingName
  std::string wavelet;      // basis::kWaveletName
  // FNV-1a 64 of the leaf areas (float64, little-endian, leaf order) at `level`: a reader
  // recomputes it to prove its basis implementation is the writer's.
  uint64_t area_checksum = 0;

  static BasisId current(int level);  // this build's basis at a level
  bool operator==(const BasisId&) const = default;
};

// Geometry of one glTF mesh primitive (Draco-compressed in the file: format/spec/README.md,
// "Geometry quantization", gives the quantization and its error; quantize_geometry() in
// draco_codec.h applies it in memory, so a bake can work on exactly the geometry a reader will
// see).
struct Primitive {
  std::string name;
  std::vector<glm::vec3> positions;      // world space, metres
  std::vector<glm::vec3> normals;        // unit shading normals
  std::vector<glm::vec2> atlas_uv;       // visibility-texture coordinates (TEXCOORD_1)
  std::vector<glm::vec4> frame_tangent;  // local-frame tangent reference, w = 1 (_FRAME_TANGENT)
  std::vector<glm::vec2> uv0;            // the material's texcoords (TEXCOORD_0), may be empty
  std::vector<glm::vec4> tangents;       // the material's tangents (TANGENT), may be empty
  std::vector<uint32_t> indices;         // triangles
  int material = -1;                     // index into ObjectArchive::materials
  int visibility = -1;                   // index into ObjectArchive::visibility
  // The KHR_draco_mesh_compression payload this primitive was read from (empty for geometry
  // built in memory). The arrays above are its decoded values, in the decoder's vertex order.
  // A writer stores it as is when it still decodes to exactly those arrays (so writing a read
  // archive reproduces its bytes) and encodes the arrays afresh otherwise.
  std::vector<uint8_t> draco;
  bool operator==(const Primitive&) const = default;
};

// Texels of the atlas; items of the coefficient set are the covered texels in row-major order.
struct VisibilityTexture {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> coverage;  // width * height bits, row-major, least significant bit first
  CoefficientSet coefficients;    // item_count == number of set coverage bits
  bool operator==(const VisibilityTexture&) const = default;
};

// Parameterisation of the view directions at which a BRDF lobe is sliced.
//   "constant"              1 slice (view-independent lobes, e.g. Lambert)
//   "octahedral-hemisphere" n x n slices at the nodes of the hemi-octahedral map of the local
//                           upper hemisphere, blended bilinearly (format/spec/README.md)
struct ViewGrid {
  std::string kind = "constant";
  uint32_t resolution = 1;
  uint32_t slice_count() const { return kind == "constant" ? 1u : resolution * resolution; }
  bool operator==(const ViewGrid&) const = default;
};

// One scalar lobe P_k(w; w_o) = f_k(w, w_o) cos(theta) in the local frame, sliced over views.
struct BrdfLobe {
  std::string kind;        // e.g. "lambert", "ggx-dielectric-diffuse", "ggx-specular-schlick"
  double roughness = 0.0;  // perceptual roughness the lobe was projected at (0 if none)
  ViewGrid views;
  CoefficientSet slices;  // item = slice
  // Directional albedo E(theta_k) at theta_k = 90 k / (m - 1) degrees, m = albedo.size() (since
  // 1.2; empty: unknown, the slices are blended as they are). The runtime scales the blend of
  // slices to E at the view: format/conventions/view_grid.h, energy correction.
  std::vector<float> albedo;
  bool operator==(const BrdfLobe&) const = default;
};

// A material: B = sum_k weight_k * B(L, V, lobe_k), weights RGB.
struct Material {
  std::string name;
  glm::vec3 base_color{0.8f};  // fallback glTF PBR parameters
  float metallic = 0.0f, roughness = 0.5f;
  std::vector<int> lobes;               // indices into ObjectArchive::lobes
  std::vector<glm::vec3> lobe_weights;  // constant weights (used when weight_texture < 0)
  int weight_texture = -1;              // per-texel weights (WeightTexture), or -1
  bool operator==(const Material&) const = default;
};

// Where a weight texture lies: over a primitive's atlas (one texel per visibility texel, read at
// the atlas texcoord) or over the material's own texture coordinates (Primitive::uv0, repeating
// like glTF's default sampler, at the resolution of the material's textures; since 1.3).
enum class WeightCoordinates : uint32_t { kAtlas = 0, kMaterial = 1 };

// Per-texel RGB weights of a material's lobes (float16 RGBA, lobe-major, rows from the top).
struct WeightTexture {
  uint32_t width = 0, height = 0, lobe_count = 0;
  WeightCoordinates coordinates = WeightCoordinates::kAtlas;
  std::vector<uint16_t> texels;  // lobe_count * height * width * 4 half floats
  bool operator==(const WeightTexture&) const = default;
};

struct ObjectArchive {
  int version_major = kFormatMajor, version_minor = kFormatMinor;
  BasisId basis;
  std::vector<Primitive> primitives;
  std::vector<VisibilityTexture> visibility;
  std::vector<BrdfLobe> lobes;
  std::vector<Material> materials;
  std::vector<WeightTexture> weights;
  nlohmann::json bake_info = nlohmann::json::object();  // settings and statistics, free-form
};

// The environment pre-rotated into sampled frames. Rotation sample s maps local to world
// directions; its lighting L_s(w) = L(R_s w). Items: 3 per sample (R, G, B), s-major.
//   "euler-zyz"   R = Rz(alpha) Ry(beta) Rz(gamma), alpha, gamma in [0, 2 pi) on dims[0], dims[2]
//                 steps, beta in [0, pi] on dims[1] nodes (the paper's grid)
//   "hopf-icosa"  uniform SO(3) grid: the axis R e_z at the vertices of the geodesic tree of depth
//                 dims[0], twist on dims[1] steps (format/spec/README.md)
struct RotationTable {
  std::string grid;
  std::vector<uint32_t> dims;
  CoefficientSet coefficients;  // dense
  // Rotation samples the grid defines (euler-zyz: dims[0] dims[1] dims[2]; hopf-icosa:
  // (10 4^dims[0] + 2) dims[1]); 0 for an unknown grid or wrong dims.
  uint64_t sample_count() const;
  bool operator==(const RotationTable&) const = default;
};

// Prefiltered environment for the per-pixel lookup: an equal-area octahedral map (Clarberg 2008)
// of size base x base with a full mip chain; each texel is the exact mean radiance over its
// (equal) solid angle. RGB float16, level-major, rows top to bottom; radiance = texel * scale.
// The scale (finite, > 0; 1 unless the radiance exceeds float16's 65504, e.g. a sun of 1e6 times
// the sky at the base level) keeps all-frequency maps representable (format/spec/README.md).
struct PrefilteredEnvironment {
  std::string mapping = "equal-area-octahedral";
  uint32_t base_size = 0;
  uint32_t mip_count = 0;
  std::vector<uint16_t> texels;
  float scale = 1.0f;
  // 3 * sum over mip m of max(1, base_size >> m)^2.
  uint64_t texel_value_count() const;
  bool operator==(const PrefilteredEnvironment&) const = default;
};

struct LightArchive {
  int version_major = kFormatMajor, version_minor = kFormatMinor;
  BasisId basis;
  // The data is the environment file's radiance, unrotated and unscaled; the runtime applies a
  // rotation about +Y and an intensity at render time. These are the defaults it starts from
  // (taken from the scene the archive was built for).
  double intensity = 1.0, rotation_deg = 0.0;
  std::optional<RotationTable> table;
  std::optional<PrefilteredEnvironment> prefiltered;
  nlohmann::json bake_info = nlohmann::json::object();
};

}  // namespace trillium::format
