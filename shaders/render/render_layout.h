// The renderer's data layout, one header for C++ and GLSL (after shaders/gpu_layout.h): the
// per-frame block and the packed scene arrays that runtime/scene builds on the CPU, that
// runtime/render uploads unchanged and that the CPU evaluator (runtime/cpu) reads, so GL and CPU
// shade from the same bytes. In C++ it lives in namespace trillium::gpu with glm types; GLSL
// includes it as `#include "render_layout.h"`. vec4 / uvec4 members only (std140 = std430).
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
//   lobe model k    2 records per lobe at RenderFrame.words_a.z + 2 k, the lobe's analytic form
//                   (runtime/scene/lobe_models.h), which the occlusion form integrates exactly
//                   against the unoccluded light:
//                   (known (0/1), alpha, lambert, diffuse) and (c0, c1, cosine fraction, 0),
//                   floats as bits: P(wi; wo) = cos(theta_i) [lambert / pi
//                   + diffuse (1 - F_d) / pi + D Vis (c0 + c1 F_s)], F_s = (1 - |wo.h|)^5,
//                   F_d = 0.04 + 0.96 F_s, D Vis the height-correlated GGX term at alpha
//   atlas t         (width, height, item-map word base, paper V word base)
//   weight texture  2 records per texture, at RenderFrame.records_b.y + 2 t:
//                   (width, height, lobe count, word base) and (coordinates (0 atlas, 1 the
//                   material's texcoords), levels, words, 0): per texel and lobe 2 words of
//                   packed half floats (r | g << 16, b | a << 16), lobe-major as format's
//                   WeightTexture, level-major when the material's texcoords carry a mip chain
//                   (runtime/scene/weight_texture.h)
//   normal map      (width, height, word base, scale bits): 1 word RGBA8 per texel, row 0 = v 0
//   rho item i      (root word base, first entry, entry count, coefficient word base): a BRDF
//                   slice as one merged sparse function in float32 (node ids at RenderFrame
//                   words_a.x + entry, 20 roots and 3 coefficients per entry as float bits)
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
#include <cstddef>
#include <cstdint>

#include <glm/vec4.hpp>

namespace trillium::gpu {
using uint = uint32_t;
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
// mip whose texels have the sample's share of the sphere, 1 / (N pdf), plus this bias.
#define TRILLIUM_GLOSSY_SAMPLES 64
#define TRILLIUM_GLOSSY_LOD_BIAS (-0.5f)
// The view a lobe is evaluated at is lifted to at most 89.9 degrees from the normal, like the
// bake's horizon slices (format/conventions/view_grid.h): cos(89.9 degrees).
#define TRILLIUM_MIN_VIEW_COS 0.00174532837f
// The most a sample's footprint widens a lobe by (alpha^2 + variance; shading_kernel.h
// footprint_variance): a normal spread of about 18 degrees, where the footprint leaves the
// triangle's plane (a silhouette) and its extrapolated normals mean nothing.
#define TRILLIUM_MAX_NORMAL_VARIANCE 0.1f
// A weight texture over the material's texcoords is read over each sample's footprint with up to
// this many trilinear taps along its longer side (runtime/cpu/shading_kernel.cpp
// material_weight), each at the level whose filter has a box's second moment across the
// shorter side: log2(width) + this bias, 0.5 log2(1 / 3).
#define TRILLIUM_WEIGHT_TAPS 8
#define TRILLIUM_WEIGHT_LOD_BIAS (-0.79f)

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
#define TRILLIUM_RENDER_UBO_FRAME 0
// Image units of the shading pass: the id buffer (r32ui) and the shaded samples (rgba32f).
#define TRILLIUM_RENDER_IMAGE_IDS 0
#define TRILLIUM_RENDER_IMAGE_SHADED 1
#define TRILLIUM_RENDER_IMAGE_RESOLVED 2

#define TRILLIUM_RENDER_NONE 0xffffffffu

// Modes (RenderFrame.mode.x): values of runtime::ShadingMode.
#define TRILLIUM_MODE_PAPER 0
#define TRILLIUM_MODE_WAVELET_LOOKUP 1
#define TRILLIUM_MODE_WAVELET_TABLE 2

// Rotation grids (RenderFrame.table.x).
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

struct RenderVertex {  // 80 bytes
  vec4 position;       // xyz world (metres)
  vec4 normal;         // xyz shading normal
  vec4 frame_tangent;  // xyz local-frame tangent reference
  vec4 uv;             // xy atlas uv (TEXCOORD_1), zw uv0 (TEXCOORD_0, 0 when absent)
  vec4 tangent;        // glTF tangent (xyz, w = +-1; 0 when absent)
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
  uvec4 target;  // (ssaa N, sample width N W, sample height N H, 0)
  uvec4 mode;    // (mode, table interpolate (0/1), texel bilinear (0/1), background env (0/1))
  uvec4 budget;  // (V band limit, per-texel node cap (0: none), paper level, V level)
  uvec4 table;   // (grid kind or NONE, dims[0], dims[1], dims[2])
  uvec4 table_layout;  // (rotation samples, entry stride (floats), table base (floats), 0)
  uvec4 hopf;          // light-record offsets: (root edge normals, inner normals, leaf corners,
                       //  vertex frames); rotations start at light record 0
  uvec4 records_a;     // record offsets: (primitives, materials, material lobes, lobes)
  uvec4 records_b;     // record offsets: (atlases, weight textures, normal maps, rho items)
  uvec4 words_a;       // (word offset of the rho node ids, atlas count, lobe-model
                       //  records, exact lobes (0/1): ShadingOptions::exact_lobes)
};

#ifdef __cplusplus
static_assert(sizeof(RenderVertex) == 80);
static_assert(sizeof(RenderFrame) == 18 * 16);
static_assert(offsetof(RenderFrame, target) == 9 * 16);
static_assert(offsetof(RenderFrame, words_a) == 17 * 16);
}  // namespace trillium::gpu
#endif

#endif  // TRILLIUM_RENDER_LAYOUT_H
