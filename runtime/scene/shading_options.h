// What a user picks at run time, shared by the GL renderer (runtime/render) and the CPU
// evaluator (runtime/cpu), so both compute the same image from the same settings.
//
// Modes (B = integral of L V rho over the local hemisphere's sphere of directions):
//   paper           dense level-p (p = paper_level, 1: the paper's 80 coefficients, or 2: 320)
//                   projections of V and rho, the table entry (nearest or interpolated) of the
//                   pixel's rotation projected at level p: B = sum_t L_t V_t rho_t / sqrt(a_t)
//                   over the level-p leaves (scaling coefficients).
//   wavelet-lookup  sparse V and rho at the object's level with the sparse triple product;
//                   L from the split light: the remainder's mass-conserving taps at each
//                   visited node and the compact sources at their leaves, in occlusion form
//                   (docs/design.md §4, per-pixel lookup).
//   wavelet-table   sparse V and rho as above, L's dense coefficients from the table entry
//                   (nearest or interpolated), re-indexed to the object's level.
//
// Budgets: V reads bands [0, min(resident, band_limit)) of each texel and, with node_cap > 0,
// only the texel's first node_cap nodes in band order (coarse bands whole, then a prefix by id
// of the band where the cap falls).
#pragma once

#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "format/image/tonemap.h"

namespace trillium::runtime {

enum class ShadingMode { kPaper = 0, kWaveletLookup = 1, kWaveletTable = 2 };
enum class TableLookup { kNearest = 0, kInterpolate = 1 };
enum class TexelFilter { kNearest = 0, kBilinear = 1 };
enum class Background { kBlack = 0, kEnvironment = 1 };

// "paper", "wavelet-lookup", "wavelet-table"; throws std::invalid_argument listing the names.
ShadingMode parse_shading_mode(std::string_view name);
std::string_view shading_mode_name(ShadingMode m);
TableLookup parse_table_lookup(std::string_view name);  // "nearest", "interpolate"
std::string_view table_lookup_name(TableLookup t);
TexelFilter parse_texel_filter(std::string_view name);  // "nearest", "bilinear"
std::string_view texel_filter_name(TexelFilter t);
Background parse_background(std::string_view name);  // "black", "environment"

// A camera in the convention of format/conventions/camera.h (full vertical field of view).
struct CameraSpec {
  glm::dvec3 position{0.0, 1.0, 4.0};
  glm::dvec3 target{0.0, 0.5, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 35.0;
};

struct ShadingOptions {
  ShadingMode mode = ShadingMode::kWaveletLookup;
  TableLookup table_lookup = TableLookup::kInterpolate;
  TexelFilter texel_filter = TexelFilter::kBilinear;
  Background background = Background::kEnvironment;
  int paper_level = 1;  // 1 or 2
  int light = 0;        // index into ResidentScene::lights
  // Environment rotation (degrees, about +Y, docs/design.md §1) and intensity.
  double env_rotation_deg = 0.0;
  double intensity = 1.0;
  int band_limit = 8;  // V bands read (at most TRILLIUM_MAX_BANDS)
  int node_cap = 0;    // 0: every node
  bool normal_maps = true;
  // Glossy lobes with an analytic form take the occlusion form: the exact lobe against the
  // unoccluded light, the slices only where V occludes (runtime/cpu/glossy.h). Off: the slices'
  // blend alone (the paper's form, for comparison).
  bool exact_lobes = true;
  // Display (PNG / window only; linear outputs are not tone-mapped).
  double exposure_stops = 0.0;
  image::ToneMapper tone_mapper = image::ToneMapper::kPbrNeutral;
};

struct ImageSpec {
  int width = 512, height = 512;
  int ssaa = 1;  // N x N samples per pixel, box-averaged
  CameraSpec camera;
};

std::string describe(const ShadingOptions& o);  // "wavelet-lookup, bilinear texels, ..."

}  // namespace trillium::runtime
