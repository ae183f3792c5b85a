// The GPU data layout, one header for C++ and GLSL: the std430 structs and binding points the
// shaders read, so the CPU side that fills the buffers (runtime/gpu) and the shaders cannot
// drift apart. In C++ (__cplusplus) the GLSL types map to glm / uint32_t inside namespace
// trillium::gpu and static_asserts pin every size and offset; GLSL includes it as
// `#include "gpu_layout.h"` (runtime/gl/shader_library.h). Keep it in the common subset:
// scalar, vec4/uvec4 and fixed arrays of them, no bools, no vec3 members (their std430
// alignment is 16 but their size 12), no methods.
//
// Buffers (std430 SSBOs; bindings below):
//
// TRILLIUM_BINDING_HAAR_NODES   TrilliumHaarNode[wavelet_count], by wavelet id (tree_shape.h):
//   what every sparse triple product reads per visited node. The 27 entries of
//   T_lmn = sum_i W_il W_im W_in / sqrt(a_i) are symmetric in (l, m, n), so 10 are stored
//   (index l <= m <= n, l, m, n in 0..2 for wavelets 1..3), in this order:
//     t_a = (T000, T001, T002, T011), t_b = (T012, T022, T111, T112), t_122, t_222.
//   psi[i].xyz = psi[i][0..2] (wavelet l + 1's value on child i), psi[i].w = a_i / A (float
//   quotient of the float areas, as the CPU form computes it).
//   tree_node: the node's id in the depth-L tree (geodesic_tree.h), whose child c is
//     tree_node + 1 + c * (4 * child_span + 1).
//   child_span: S(d + 1) of the wavelet numbering (tree of depth L - 1) for a node at depth d,
//     i.e. the size of each child subtree in wavelet ids: the subtree of node n is
//     [n, n + 4 * child_span + 1), child c of n is n + 1 + c * child_span (0 at depth L - 1).
// TRILLIUM_BINDING_LOOKUP_NODES TrilliumLookupNode[wavelet_count]: the four children of each
//   wavelet node for the per-pixel lookup strategy (docs/design.md §4): child[i].xyz its
//   centre direction (normalised vertex sum, local basis frame), child[i].w its solid angle a_i.
// TRILLIUM_BINDING_BASIS_ROOTS  TrilliumBasisInfo, then TrilliumRootNode[20].
// TRILLIUM_BINDING_SETS (+0: V, +1: rho) one sparse coefficient set each:
//   TrilliumSparseSetHeader, then uint words[] holding the set's regions, which mirror
//   format/container/coefficient_set.h so archive bytes can be streamed in unchanged:
//     roots      item i's 20 root codes at code index roots_base + 20 i
//     scales     snorm encodings: the archive's root_scales (floats at words scales_base + i)
//                then its scales (scales_base + item_count + i); a code c decodes as
//                max(c / 32767, -1) * scale (snorm16) or max(c / 127, -1) * scale (snorm8),
//                format::decode_code's formula. Float encodings: no region, codes are values.
//     band b     offsets  words offsets_base[b] + [0, item_count]: item i's entries of the band
//                         are [offsets[i], offsets[i + 1]) (relative to the band); or
//                         TRILLIUM_DENSE_BAND: every item has the band's dense_nodes[b] nodes
//                nodes    word nodes_base[b] + e: wavelet id of entry e (increasing within an
//                         item); dense bands list their ids once
//                codes    code index codes_base[b] + 3 e + l: coefficient l of entry e (dense:
//                         e = item * dense_nodes[b] + j)
//   A "code index" k addresses the words as an array of the encoding's scalars: float32 word k;
//   float16 / snorm16 half k (low half first); snorm8 byte k (lowest first).
//   Shaders read bands [0, band_count): the renderer raises band_count as bands arrive.
#ifndef TRILLIUM_GPU_LAYOUT_H
#define TRILLIUM_GPU_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace trillium::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
#endif

// SSBO binding points. Bindings from TRILLIUM_BINDING_FIRST_FREE on belong to the including
// shader (lighting buffers, outputs).
#define TRILLIUM_BINDING_HAAR_NODES 0
#define TRILLIUM_BINDING_LOOKUP_NODES 1
#define TRILLIUM_BINDING_BASIS_ROOTS 2
#define TRILLIUM_BINDING_SETS 3
#define TRILLIUM_SET_V 0
#define TRILLIUM_SET_RHO 1
#define TRILLIUM_BINDING_FIRST_FREE 5
// After the renderer's (render_layout.h, 5..11): vec4[] point-location planes of the basis
// (runtime/gpu/basis_tables.h `locate`).
#define TRILLIUM_BINDING_LOCATE 12
// Its regions: root r's edge normals at 3 r + k; root r's level-1 children (centre direction,
// solid angle) at TRILLIUM_LOCATE_ROOT_CHILDREN + 4 r + c (every level, level 0 included);
// wavelet w's inner normals at TRILLIUM_LOCATE_INNER + 3 w + k.
#define TRILLIUM_LOCATE_ROOT_CHILDREN 60
#define TRILLIUM_LOCATE_INNER 140

// Texture units: the prefiltered environment as stored (octahedral_map.glsl; the background),
// its remainder below the cap that the lookup strategy reads (runtime/lighting/light_split.h),
// the remainder's irradiance map (runtime/lighting/irradiance_map.h), and the remainder above
// the horizon, mirrored below it (lighting::SplitEnvironment::remainder_above).
#define TRILLIUM_UNIT_ENVIRONMENT 0
#define TRILLIUM_UNIT_REMAINDER 1
#define TRILLIUM_UNIT_IRRADIANCE 2
#define TRILLIUM_UNIT_REMAINDER_ABOVE 3

// Sparse sets: bands per set (depth ranges, coarse to fine), encodings (the values of
// format::Encoding), and the offsets_base of a dense band.
#define TRILLIUM_MAX_BANDS 8
#define TRILLIUM_ENCODING_FLOAT32 0
#define TRILLIUM_ENCODING_FLOAT16 1
#define TRILLIUM_ENCODING_SNORM16 2
#define TRILLIUM_ENCODING_SNORM8 3
#define TRILLIUM_DENSE_BAND 0xffffffffu
// End-of-list marker in merged node-id streams (no wavelet id reaches it).
#define TRILLIUM_END_OF_LIST 0xffffffffu
// Deepest stack a traversal needs: listed ancestors of a node, depth <= kMaxLevel.
#define TRILLIUM_TRAVERSAL_STACK 8

struct TrilliumHaarNode {  // 112 bytes
  vec4 psi[4];
  vec4 t_a;
  vec4 t_b;
  float t_122;
  float t_222;
  uint tree_node;
  uint child_span;
};

struct TrilliumLookupNode {  // 64 bytes
  vec4 child[4];
};

struct TrilliumBasisInfo {  // 16 bytes
  uint level;
  uint wavelet_count;
  uint wavelet_root_span;  // S(0) of the wavelet numbering: root r's wavelet id is r * span
  uint tree_root_span;     // S(0) of the depth-L tree: root r's tree node id is r * span
};

struct TrilliumRootNode {  // 32 bytes
  vec4 centre_area;        // xyz centre direction, w area (float)
  float inv_sqrt_area;     // float(1 / sqrt(double area)), as the CPU forms compute it
  uint tree_node;
  uint pad0;
  uint pad1;
};

struct TrilliumSparseSetHeader {  // 160 bytes
  uint encoding;
  uint item_count;
  uint band_count;
  uint roots_base;
  uint scales_base;
  uint level;
  uint pad0;
  uint pad1;
  uint offsets_base[TRILLIUM_MAX_BANDS];
  uint nodes_base[TRILLIUM_MAX_BANDS];
  uint codes_base[TRILLIUM_MAX_BANDS];
  uint dense_nodes[TRILLIUM_MAX_BANDS];
};

#ifdef __cplusplus
static_assert(sizeof(TrilliumHaarNode) == 112);
static_assert(offsetof(TrilliumHaarNode, t_a) == 64);
static_assert(offsetof(TrilliumHaarNode, t_b) == 80);
static_assert(offsetof(TrilliumHaarNode, t_122) == 96);
static_assert(offsetof(TrilliumHaarNode, t_222) == 100);
static_assert(offsetof(TrilliumHaarNode, tree_node) == 104);
static_assert(offsetof(TrilliumHaarNode, child_span) == 108);
static_assert(sizeof(TrilliumLookupNode) == 64);
static_assert(sizeof(TrilliumBasisInfo) == 16);
static_assert(sizeof(TrilliumRootNode) == 32);
static_assert(offsetof(TrilliumRootNode, inv_sqrt_area) == 16);
static_assert(offsetof(TrilliumRootNode, tree_node) == 20);
static_assert(sizeof(TrilliumSparseSetHeader) == 160);
static_assert(offsetof(TrilliumSparseSetHeader, offsets_base) == 32);
static_assert(offsetof(TrilliumSparseSetHeader, nodes_base) == 64);
static_assert(offsetof(TrilliumSparseSetHeader, codes_base) == 96);
static_assert(offsetof(TrilliumSparseSetHeader, dense_nodes) == 128);
// std430 arrays of these structs have a stride of their size rounded up to their base
// alignment (16 for structs with vec4 members, 4 for all-scalar ones): no hidden padding.
static_assert(sizeof(TrilliumHaarNode) % 16 == 0 && sizeof(TrilliumLookupNode) % 16 == 0 &&
              sizeof(TrilliumRootNode) % 16 == 0);

}  // namespace trillium::gpu
#endif

#endif  // TRILLIUM_GPU_LAYOUT_H
