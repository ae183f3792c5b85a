// The renderer's data layout, one header for C++ and GLSL (after shaders/gpu_layout.h): the
// per-frame block and the packed scene arrays that runtime/scene builds on the CPU, that
// runtime/render uploads unchanged and that the CPU evaluator (runtime/cpu) reads, so GL and CPU
// shade from the same bytes. In C++ it lives in namespace trillium::gpu with glm types; GLSL
// includes it as `#include "render_layout.h"`. vec4 members and structs of four uints only
// (std140 = std430); the packed records are uvec4s that both languages decode with the same
// functions (trillium_*_record below) into named fields.
//
// Buffers (bindings after gpu_layout.h's, which uses 0..4 for the basis tables and sparse sets):
//
// TRILLIUM_RENDER_BINDING_VERTICES   RenderVertex[]: every primitive's vertices, concatenated.
// TRILLIUM_RENDER_BINDING_TRIANGLES  uvec4[]: (i0, i1, i2, primitive) with global vertex indices;
//                                    the id pass writes triangle index + 1 (0: background).
// TRILLIUM_RENDER_BINDING_RECORDS    uvec4[]: small fixed-size records, float fields as bits,
//                                    in tables at the offsets of RenderFrame.records_a/_b:
//   primitive p     (material, visibility texture, flags, normal map or NONE)
//                   flags: bit 0 has uv0, bit 1 has tangents
//   material m      (first material-lobe record, lobe count, weight texture or NONE, 0)
//   material lobe   (lobe index, r, g, b): the constant weight (used without a weight texture)
//   lobe k          (first rho item, view grid resolution (1: constant), energy word base or
//                    TRILLIUM_LOBE_LAMBERT, albedo sample count m (0: blend uncorrected));
//                    TRILLIUM_LOBE_LAMBERT marks a Lambert lobe (one constant slice, 1/pi cos),
//                    which the lookup mode shades in occlusion form; the lobe's slices are rho
//                    items first .. first + res^2 - 1 (slice j * res + i,
//                    format/conventions/view_grid.h); at the energy word base res^2 slice
//                    energies then m albedo samples, float bits (view_grid.h energy correction)
//   lobe model k    2 records per lobe at RenderFrame.words_a.lobe_models + 2 k, the lobe's
//                   analytic form (runtime/scene/lobe_models.h), which the occlusion form
//                   integrates exactly against the unoccluded light: (known (0/1), alpha, lambert,
//                   diffuse) and (c0, c1, cosine fraction, 0), floats as bits: P(wi; wo) =
//                   cos(theta_i) [lambert / pi
//                   + diffuse (1 - F_d) / pi + D Vis (c0 + c1 F_s)], F_s = (1 - |wo.h|)^5,
//                   F_d = 0.04 + 0.96 F_s, D Vis the height-correlated GGX term at alpha
//   atlas t         (width, height, item-map word base, covered texels (items))
//   weight texture  2 records per texture, at RenderFrame.records_b.weight_textures + 2 t:
//                   WeightTextureRecord (width, height, lobe count, word base) and
//                   WeightLevelsRecord (coordinates: 0 the atlas, 1 the material's texcoords;
//                   levels; words; 0): per texel and lobe 2 words of packed half floats
//                   (r | g << 16, b | a << 16), lobe-major as format's WeightTexture,
//                   level-major when the material's texcoords carry a mip chain
//                   (runtime/scene/weight_texture.h)
//   normal map      (width, height, word base, scale bits): 1 word RGBA8 per texel, row 0 = v 0
//   rho item i      (root word base, first entry, entry count, coefficient word base): a BRDF
//                   slice as one merged sparse function in float32 (node ids at RenderFrame
//                   words_a.rho_nodes + entry, 20 roots and 3 coefficients per entry as float bits)
// TRILLIUM_RENDER_BINDING_WORDS      uint[]: item maps (per texel the covered item whose
//                                    coefficients it uses, gutters dilated to their nearest
//                                    covered texel), weight and normal-map texels, rho node ids
//                                    and floats, paper-mode V (leaf scaling coefficients at the
//                                    paper level, float16 pairs) and rho (float).
// TRILLIUM_RENDER_BINDING_LIGHT_FLOATS float[]: the active light's table, at the offsets of
//                                    RenderFrame.table_layout:
//   wavelet table  entry s at base + s * stride: 20 root scaling coefficients RGB (60 floats),
//                  then per wavelet id w of the shading level its three coefficients RGB at
//                  60 + 9 w + 3 l + c (the light's coefficients re-indexed to the object's level)
//   paper table    entry s at base + s * stride: leaf scaling coefficients RGB at the paper level,
//                  3 t + c by leaf index t
// TRILLIUM_RENDER_BINDING_LIGHT_RECORDS vec4[]: the rotation grid of the table: per sample its
//                                    rotation (3 columns), and for "hopf-icosa" the point-location
//                                    tables of the geodesic tree of depth D (RenderFrame.hopf).
// TRILLIUM_RENDER_BINDING_PAPER      uint[]: paper mode at level p (leaves = 20 4^p):
//   [t]              for atlas t the word base of its V: item i's leaf scaling coefficients as
//                    float16 pairs at base + i leaves / 2 + t / 2 (low half: even t)
//   [atlas count]    the rho base: rho item j's leaf scaling coefficients (float bits) at
//                    base + j leaves + t
//   [atlas count + 1] the base of 1 / sqrt(a_t) by leaf (float bits)
//
// The uniform block TRILLIUM_RENDER_UBO_FRAME holds RenderFrame.
#ifndef TRILLIUM_RENDER_LAYOUT_H
#define TRILLIUM_RENDER_LAYOUT_H

#ifdef __cplusplus
#include <bit>
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace trillium::gpu {
using uint = uint32_t;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
#endif

// The energy-word field of a Lambert lobe's record (a constant lobe has no energy words).
#define TRILLIUM_LOBE_LAMBERT 0xffffffffu
// Occlusion form (docs/all-frequency-lighting.md, docs/glossy.md): a sample whose lobes are all
// Lambert or analytic is shaded as what they receive unoccluded minus the triple product of L,
// O = 1 - V and rho. A subtree where V has no coefficient and V's mean is within this of 1 (the
// float16 precision V's root means are stored with) holds no occlusion and is skipped.
#define TRILLIUM_OCCLUSION_EPSILON 1e-3f
// Lookup mode: a subtree where V has no coefficient, rooted at depth >= max(this, L - 2), is
// taken in occlusion form as the product of O's, L's and rho's means over it (which its
// ancestors' terms already hold). What is dropped is the covariance of the split's remainder
// (contrast capped; the sources are exact at their leaves) and the cosine inside a triangle of
// at most 1/320 of the sphere, which shrinks with the level (docs/all-frequency-lighting.md).
#define TRILLIUM_MEAN_PRODUCT_DEPTH 2u
#define TRILLIUM_INV_PI 0.318309886183790671538f
// Glossy occlusion form (runtime/cpu/glossy.h): the unoccluded light a lobe with an analytic
// form receives is the compact sources' power times the exact lobe at each, plus the
// remainder R integrated by this many lobe-distributed samples, each reading R's chain at the
// mip whose texels have the sample's share of the sphere, 1 / (N pdf), plus this bias. 256, not
// 64: at 64 a sample's mip is two levels coarser, and on a floor under a sunset its texels mix
// the bright glow above the horizon with the dark ground below it, where the lobe is cut off
// (tiles-city under sunset.exr: ground 36.07 -> 38.59 dB, 2.4 % -> 1.2 % dark; frame 1.67 x on
// its 10 lobes, 1.10 x on the metal bunny's one; docs/glossy.md).
#define TRILLIUM_GLOSSY_SAMPLES 256
#define TRILLIUM_GLOSSY_LOD_BIAS (-0.5f)
// The view a lobe is evaluated at is lifted to at most 89.9 degrees from the normal, like the
// bake's horizon slices (format/conventions/view_grid.h): cos(89.9 degrees).
#define TRILLIUM_MIN_VIEW_COS 0.00174532837f
// The most a sample's footprint widens a lobe by (alpha^2 + variance; runtime/cpu/surface_kernel.h
// footprint_covariance): a normal spread of about 18 degrees, where the footprint leaves the
// triangle's plane (a silhouette) and its extrapolated normals mean nothing.
#define TRILLIUM_MAX_NORMAL_VARIANCE 0.1f
// A weight texture over the material's texcoords is read over each sample's footprint with up to
// this many trilinear taps along its longer side (runtime/cpu/shading_kernel.cpp
// material_weight), each at the level whose filter has a box's second moment across the
// shorter side: log2(width) + this bias, 0.5 log2(1 / 3).
#define TRILLIUM_WEIGHT_TAPS 8
#define TRILLIUM_WEIGHT_LOD_BIAS (-0.79f)
// A normal-mapped sample whose footprint's longer side spans this many texels of the normal map
// or more receives, unoccluded, the mean over up to TRILLIUM_NORMAL_FOOTPRINT_FRAMES frames the
// map turns at points along that side, one per this many texels (runtime/cpu/surface_kernel.h
// footprint_frames; docs/glossy.md).
#define TRILLIUM_NORMAL_FOOTPRINT_TEXELS 8.0f
#define TRILLIUM_NORMAL_FOOTPRINT_FRAMES 8

#define TRILLIUM_RENDER_BINDING_VERTICES 5
#define TRILLIUM_RENDER_BINDING_TRIANGLES 6
#define TRILLIUM_RENDER_BINDING_RECORDS 7
#define TRILLIUM_RENDER_BINDING_WORDS 8
#define TRILLIUM_RENDER_BINDING_LIGHT_FLOATS 9
#define TRILLIUM_RENDER_BINDING_LIGHT_RECORDS 10
#define TRILLIUM_RENDER_BINDING_PAPER 11
// vec4[]: the active light's compact sources for the lookup mode (runtime/lighting/light_split.h
// packed(): (remainder integral RGB, count), then per source (direction, spread), (power RGB, 0)).
#define TRILLIUM_RENDER_BINDING_SOURCES 13
// vec4[]: the light of whole flat surfaces at this frame's rotation, for the lookup mode
// (runtime/cpu/light_tree.h pack_shared_lights; (0, 0, 0, 0) when there is none).
#define TRILLIUM_RENDER_BINDING_SHARED_LIGHT 14
// Its vec4s per shared light before the wavelets (the rotation's 3 columns, the 20 root means),
// and per wavelet (four children's means, then f0, f1, f2).
#define TRILLIUM_SHARED_LIGHT_HEADER 23
#define TRILLIUM_SHARED_LIGHT_PER_WAVELET 7
// A sample reads a shared light when its rotation's entries are within this of the shared one's.
#define TRILLIUM_SHARED_ROTATION_EPSILON 1e-6f
#define TRILLIUM_RENDER_UBO_FRAME 0
// Image units of the shading pass: the id buffer (r32ui) and the shaded samples (rgba32f).
#define TRILLIUM_RENDER_IMAGE_IDS 0
#define TRILLIUM_RENDER_IMAGE_SHADED 1
#define TRILLIUM_RENDER_IMAGE_RESOLVED 2
// The fragment shading pass's id texture: a unit of its own, after gpu_layout.h's light units.
#define TRILLIUM_RENDER_UNIT_IDS 4

#define TRILLIUM_RENDER_NONE 0xffffffffu

// Modes (RenderFrame.mode.shading): values of runtime::ShadingMode.
#define TRILLIUM_MODE_PAPER 0
#define TRILLIUM_MODE_WAVELET_LOOKUP 1
#define TRILLIUM_MODE_WAVELET_TABLE 2

// Rotation grids (RenderFrame.table.grid).
#define TRILLIUM_GRID_EULER_ZYZ 0
#define TRILLIUM_GRID_HOPF_ICOSA 1

// Per-pixel limits: texels blended (bilinear: 4), rho streams (lobes x slices with a weight).
// 40 streams: the bake's largest material, a textured metallic-roughness one with three sampled
// roughnesses (1 + 3 x 3 view-dependent lobes, 4 slices each; pipeline/bake/material_plan.h).
#define TRILLIUM_MAX_TEXELS 4
#define TRILLIUM_MAX_RHO_STREAMS 40
// Rotation samples a table lookup blends (RotationWeights: 8).
#define TRILLIUM_MAX_ROTATION_SAMPLES 8
// Compact light sources a lookup-mode sample evaluates (lighting::kMaxLightSources).
#define TRILLIUM_MAX_LIGHT_SOURCES 32
// The lookup mode reads a triangle of solid angle a at mip lod(a) + this bias: a bilinear tap of
// a mip of texel area h^2 averages with the second moment of a box 1.73 h wide, an equilateral
// triangle of area a has that of a box 1.075 sqrt(a) wide, so h^2 = 0.385 a, i.e.
// 0.5 log2(0.385) = -0.69 levels.
#define TRILLIUM_TRIANGLE_LOD_BIAS (-0.69f)
// Nodes shallower than this depth (and the roots) read each child's mean of the remainder as the
// area-weighted mean of four taps at the grandchildren's centres instead of one tap at the
// child's: a coarse child is too large for one isotropic tap, whose footprint leaks light across
// its edges (on the forest map it moved 1.5 % of the power towards the horizon). Measured on
// bunny-forest (docs/all-frequency-lighting.md): depth 0 only 45.0 dB, 2 45.9 dB, every depth
// 46.0 dB at 3.4x the frame time; 2 costs a few per cent.
#define TRILLIUM_FINE_LIGHT_DEPTH 2u
// A glossy lobe clipped at a plane whose normal, in the map frame, has y at least this (within
// 0.26 degrees of the environment's up, about which it rotates: a floor) reads U's remainder from
// the chain mirrored below the horizon (docs/glossy.md, "The horizon's mirror").
#define TRILLIUM_HORIZON_ALIGNED 0.99999f

struct RenderVertex {  // 80 bytes
  vec4 position;       // xyz world (metres)
  vec4 normal;         // xyz shading normal
  vec4 frame_tangent;  // xyz local-frame tangent reference
  vec4 uv;             // xy atlas uv (TEXCOORD_1), zw uv0 (TEXCOORD_0, 0 when absent)
  vec4 tangent;        // glTF tangent (xyz, w = +-1; 0 when absent)
};

// RenderFrame's integer blocks: four named uints each, 16 bytes (std140 aligns a struct to 16,
// C++ packs four uint32_t in 16), so the frame's offsets are those of a uvec4 in both languages.
struct RenderTarget {
  uint ssaa;           // N: N x N samples per output pixel
  uint width, height;  // the sample target: N W x N H
  uint normal_maps;    // 0/1: ShadingOptions::normal_maps (switched off without repacking)
};
struct RenderModes {
  uint shading;            // TRILLIUM_MODE_*
  uint table_interpolate;  // 0/1: rotation table lookup interpolates (else nearest)
  uint texel_bilinear;     // 0/1: visibility texels bilinear (else nearest)
  uint background;         // 0/1: the environment behind the object (else black)
};
struct RenderBudget {
  uint band_limit;   // V bands read
  uint node_cap;     // per-texel node cap (0: none)
  uint paper_level;  // the paper mode's level p
  uint v_level;      // the object's (V's) basis level
};
struct RenderTable {
  uint grid;              // TRILLIUM_GRID_* or TRILLIUM_RENDER_NONE
  uint dim0, dim1, dim2;  // the grid's dimensions (hopf-icosa: depth D, M, unused)
};
struct RenderTableLayout {
  uint samples;  // rotation samples
  uint stride;   // floats per table entry
  uint base;     // the table's first float
  uint unused;
};
// Light-record offsets of the hopf-icosa point location; rotations start at light record 0.
struct RenderHopfTables {
  uint root_edges, inner, leaf_corners, vertex_frames;
};
// Record offsets of the packed tables (see the records above).
struct RenderRecordsA {
  uint primitives, materials, material_lobes, lobes;
};
struct RenderRecordsB {
  uint atlases, weight_textures, normal_maps, rho_items;
};
struct RenderWordsA {
  uint rho_nodes;    // word offset of the rho node ids
  uint atlas_count;  // visibility textures
  uint lobe_models;  // record offset of the lobe-model records (2 per lobe)
  uint exact_lobes;  // 0/1: ShadingOptions::exact_lobes
};

struct RenderFrame {
  vec4 camera_position;  // xyz
  vec4 camera_forward;   // xyz: f
  vec4 camera_right;     // xyz: r
  vec4 camera_up;        // xyz: u
  vec4 image;            // (tan(fov_x / 2), tan(fov_y / 2), output width, output height)
  vec4 env_rotation0;    // columns of R_y(phi) (xyz)
  vec4 env_rotation1;
  vec4 env_rotation2;
  // (surface factor, background factor, irradiance factor, 0): the intensity, times the
  // prefiltered map's scale where the prefiltered map is what is read (format
  // PrefilteredEnvironment::scale); the irradiance factor takes the occlusion form's unoccluded
  // irradiance (from the prefiltered map) to the surface factor's units, 0 without a map.
  vec4 light;
  RenderTarget target;
  RenderModes mode;
  RenderBudget budget;
  RenderTable table;
  RenderTableLayout table_layout;
  RenderHopfTables hopf;
  RenderRecordsA records_a;
  RenderRecordsB records_b;
  RenderWordsA words_a;
};

// The packed records (uvec4 each, see the top of this file), decoded to their fields by the same
// functions in both languages. Float fields are stored as their bits.
#ifdef __cplusplus
#define TRILLIUM_LAYOUT_FUNCTION inline
inline float uintBitsToFloat(uint w) {
  return std::bit_cast<float>(w);
}
#else
#define TRILLIUM_LAYOUT_FUNCTION
#endif

#define TRILLIUM_PRIMITIVE_HAS_UV0 1u
#define TRILLIUM_PRIMITIVE_HAS_TANGENTS 2u

struct PrimitiveRecord {
  uint material, atlas;  // the material and the visibility texture
  uint flags;            // TRILLIUM_PRIMITIVE_HAS_*
  uint normal_map;       // or TRILLIUM_RENDER_NONE
};
struct MaterialRecord {
  uint first_lobe;  // the first material-lobe record
  uint lobe_count;
  uint weight_texture;  // or TRILLIUM_RENDER_NONE (the material lobes' constant weights)
};
struct MaterialLobeRecord {
  uint lobe;
  vec3 weight;  // the constant weight (used without a weight texture)
};
struct LobeRecord {
  uint first_rho_item;
  uint view_resolution;  // 1: constant
  uint energy_base;      // or TRILLIUM_LOBE_LAMBERT
  uint albedo_samples;   // 0: blend uncorrected
};
struct AtlasRecord {
  uint width, height;
  uint item_map;  // word base
  uint items;     // covered texels (the visibility set's items)
};
struct WeightTextureRecord {
  uint width, height, lobe_count;
  uint texels;  // word base
};
struct WeightLevelsRecord {
  uint material_coordinates;  // 0: over the atlas, 1: over the material's texcoords (wrapping)
  uint levels;                // the mip chain's (1 over the atlas)
  uint words;                 // every level's
};
struct NormalMapRecord {
  uint width, height;
  uint texels;  // word base
  float scale;
};
struct RhoItemRecord {
  uint roots;        // word base of the 20 roots
  uint first_entry;  // of the node ids at RenderFrame.words_a.rho_nodes
  uint entry_count;
  uint coefficients;  // word base, 3 per entry
};

TRILLIUM_LAYOUT_FUNCTION PrimitiveRecord trillium_primitive_record(uvec4 r) {
  PrimitiveRecord p;
  p.material = r.x;
  p.atlas = r.y;
  p.flags = r.z;
  p.normal_map = r.w;
  return p;
}
TRILLIUM_LAYOUT_FUNCTION MaterialRecord trillium_material_record(uvec4 r) {
  MaterialRecord m;
  m.first_lobe = r.x;
  m.lobe_count = r.y;
  m.weight_texture = r.z;
  return m;
}
TRILLIUM_LAYOUT_FUNCTION MaterialLobeRecord trillium_material_lobe_record(uvec4 r) {
  MaterialLobeRecord m;
  m.lobe = r.x;
  m.weight = vec3(uintBitsToFloat(r.y), uintBitsToFloat(r.z), uintBitsToFloat(r.w));
  return m;
}
TRILLIUM_LAYOUT_FUNCTION LobeRecord trillium_lobe_record(uvec4 r) {
  LobeRecord l;
  l.first_rho_item = r.x;
  l.view_resolution = r.y;
  l.energy_base = r.z;
  l.albedo_samples = r.w;
  return l;
}
TRILLIUM_LAYOUT_FUNCTION AtlasRecord trillium_atlas_record(uvec4 r) {
  AtlasRecord a;
  a.width = r.x;
  a.height = r.y;
  a.item_map = r.z;
  a.items = r.w;
  return a;
}
TRILLIUM_LAYOUT_FUNCTION WeightTextureRecord trillium_weight_texture_record(uvec4 r) {
  WeightTextureRecord w;
  w.width = r.x;
  w.height = r.y;
  w.lobe_count = r.z;
  w.texels = r.w;
  return w;
}
TRILLIUM_LAYOUT_FUNCTION WeightLevelsRecord trillium_weight_levels_record(uvec4 r) {
  WeightLevelsRecord w;
  w.material_coordinates = r.x;
  w.levels = r.y;
  w.words = r.z;
  return w;
}
TRILLIUM_LAYOUT_FUNCTION NormalMapRecord trillium_normal_map_record(uvec4 r) {
  NormalMapRecord n;
  n.width = r.x;
  n.height = r.y;
  n.texels = r.z;
  n.scale = uintBitsToFloat(r.w);
  return n;
}
TRILLIUM_LAYOUT_FUNCTION RhoItemRecord trillium_rho_item_record(uvec4 r) {
  RhoItemRecord h;
  h.roots = r.x;
  h.first_entry = r.y;
  h.entry_count = r.z;
  h.coefficients = r.w;
  return h;
}
// Whether a lobe's first lobe-model record gives it an analytic form.
TRILLIUM_LAYOUT_FUNCTION bool trillium_lobe_model_known(uvec4 first) {
  return first.x != 0u;
}

#ifdef __cplusplus
static_assert(sizeof(RenderVertex) == 80);
static_assert(sizeof(RenderFrame) == 18 * 16);
static_assert(offsetof(RenderFrame, light) == 8 * 16);
static_assert(offsetof(RenderFrame, target) == 9 * 16);
static_assert(offsetof(RenderFrame, mode) == 10 * 16);
static_assert(offsetof(RenderFrame, budget) == 11 * 16);
static_assert(offsetof(RenderFrame, table) == 12 * 16);
static_assert(offsetof(RenderFrame, table_layout) == 13 * 16);
static_assert(offsetof(RenderFrame, hopf) == 14 * 16);
static_assert(offsetof(RenderFrame, records_a) == 15 * 16);
static_assert(offsetof(RenderFrame, records_b) == 16 * 16);
static_assert(offsetof(RenderFrame, words_a) == 17 * 16);
static_assert(sizeof(RenderTarget) == 16 && sizeof(RenderModes) == 16 &&
              sizeof(RenderBudget) == 16 && sizeof(RenderTable) == 16 &&
              sizeof(RenderTableLayout) == 16 && sizeof(RenderHopfTables) == 16 &&
              sizeof(RenderRecordsA) == 16 && sizeof(RenderRecordsB) == 16 &&
              sizeof(RenderWordsA) == 16);

// The records' encodings, for the CPU side that packs them (runtime/scene).
inline uvec4 pack_record(const PrimitiveRecord& p) {
  return {p.material, p.atlas, p.flags, p.normal_map};
}
inline uvec4 pack_record(const MaterialRecord& m) {
  return {m.first_lobe, m.lobe_count, m.weight_texture, 0u};
}
inline uvec4 pack_record(const MaterialLobeRecord& m) {
  return {m.lobe, std::bit_cast<uint>(m.weight.x), std::bit_cast<uint>(m.weight.y),
          std::bit_cast<uint>(m.weight.z)};
}
inline uvec4 pack_record(const LobeRecord& l) {
  return {l.first_rho_item, l.view_resolution, l.energy_base, l.albedo_samples};
}
inline uvec4 pack_record(const AtlasRecord& a) {
  return {a.width, a.height, a.item_map, a.items};
}
inline uvec4 pack_record(const WeightTextureRecord& w) {
  return {w.width, w.height, w.lobe_count, w.texels};
}
inline uvec4 pack_record(const WeightLevelsRecord& w) {
  return {w.material_coordinates, w.levels, w.words, 0u};
}
inline uvec4 pack_record(const NormalMapRecord& n) {
  return {n.width, n.height, n.texels, std::bit_cast<uint>(n.scale)};
}
inline uvec4 pack_record(const RhoItemRecord& h) {
  return {h.roots, h.first_entry, h.entry_count, h.coefficients};
}
}  // namespace trillium::gpu
#endif

#endif  // TRILLIUM_RENDER_LAYOUT_H
