// The lookup mode's lighting in a sample's local frame, mirrored line by line by
// shaders/render/render_light.glsl (same float operations, same order). The light is the split
// of runtime/lighting/light_split.h: a remainder R read from its prefiltered chain and compact
// sources. What the traversal of triple_kernel.cpp sees of it is exact by construction:
//
//   roots      the 20 roots' means of R: each root's four child lookups (area-weighted), then
//              one factor per channel so that sum_r A_r mean_r = the integral of R;
//   children   a visited node's four child lookups, scaled per channel so that their
//              area-weighted sum is the node's own integral (mass-conserving refinement);
//              a child of a root or of a node shallower than TRILLIUM_FINE_LIGHT_DEPTH is
//              looked up as four taps at its own children's centres (fine_remainder);
//   sources    each located in the basis (root, then one plane test per level), so it lies in
//              exactly one node per level; the traversal adds power x V x rho at its leaf.
//
// So children's integrals add up to their parent's, the roots add up to the integral of L, and
// a leaf's integral differs from the exact one only by how the lookups share a parent's
// remainder among its children and by where a source texel is cut by the leaf's edges.
#pragma once

#include <cstdint>
#include <span>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <vector>

#include "format/basis/haar_basis.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/lighting/octahedral_sampler.h"
#include "shaders/render/render_layout.h"

namespace trillium::cpu {

// What the lookup mode reads of the light (the GL renderer binds the same).
struct LightView {
  const lighting::OctahedralMipChain* remainder = nullptr;
  std::span<const glm::vec4> sources;  // lighting::SplitEnvironment::packed()
  const gpu::BasisTables* basis = nullptr;
  const lighting::OctahedralMipChain* irradiance = nullptr;  // R's (lighting/irradiance_map.h)
  // R above the horizon and mirrored below it (SplitEnvironment::remainder_above), for glossy
  // lobes clipped at the horizon's plane (glossy.h lobe_remainder).
  const lighting::OctahedralMipChain* remainder_above = nullptr;
  // The light of whole flat surfaces at this frame's rotation (pack_shared_lights); empty: none.
  std::span<const glm::vec4> shared;
};

// R's filtered mean over the triangle (centre, solid angle) of the local frame, at `rotation`
// (local -> map frame): one bilinear read of the mip level nearest to the triangle's lod plus
// TRILLIUM_TRIANGLE_LOD_BIAS. Blending the two nearest levels (trilinear) read twice the texels
// and scored lower on every golden (docs/all-frequency-lighting.md, "One level per tap").
glm::vec3 remainder_lookup(const LightView& l, const glm::mat3& rotation, const glm::vec4& ca);

// The smallest child span of a wavelet node whose children's means are read finely: depth below
// TRILLIUM_FINE_LIGHT_DEPTH, and children that have children.
uint32_t fine_light_span(const gpu::TrilliumBasisInfo& info);

// R's mean over the triangle of wavelet `child_wavelet` (a coarse node's child, see
// fine_light_span): the area-weighted mean of four taps at its own children's centres (its
// lookup entry). Other children are read with one remainder_lookup at their centre.
glm::vec3 fine_remainder(const LightView& l, const glm::mat3& rotation, uint32_t child_wavelet);

// What a Lambert lobe (1/pi cos) at local normal `rotation[2]` receives unoccluded: R's
// irradiance map, bilinear, plus every source's power x max(n . d, 0) / pi, exactly.
glm::vec3 unoccluded_irradiance(const LightView& l, const glm::mat3& rotation);

// The 20 roots' means of R, normalised to R's integral.
void root_light_means(const LightView& l, const glm::mat3& rotation, glm::vec3 out[20]);

// L's wavelet coefficients at wavelet node w whose mean is `mean`, from its four children's
// lookups scaled to the node's integral, and the scaled mean of child `pick`.
struct NodeLight {
  glm::vec3 f0{0.0f}, f1{0.0f}, f2{0.0f};
  glm::vec3 picked{0.0f};
};
NodeLight node_light(const LightView& l, const glm::mat3& rotation, uint32_t w,
                     const glm::vec3& mean, uint32_t pick);

// The light that every sample of a flat surface reads, once per frame. All texels of a flat,
// constant-frame surface (a floor) share one local frame, so their samples ask root_light_means
// and node_light the same questions at the same rotation; a sample whose rotation is within
// TRILLIUM_SHARED_ROTATION_EPSILON of a shared one reads the answers instead of tapping the
// remainder (triple_kernel.cpp, render_triple.glsl). Layout, vec4 (the GL buffer's too):
//   [0]                       (count, stride, 0, 0)
//   per shared light, at 1 + i * stride:
//     [0, 3)                  the rotation's columns (local -> map frame)
//     [3, 23)                 the 20 roots' means (root_light_means)
//     23 + 7 w + [0, 4)       wavelet w's four children's means (node_light's picked, at the mean
//                             its parent gives it), then + [4, 7) its f0, f1, f2
// stride = 23 + 7 x wavelets (TRILLIUM_SHARED_LIGHT_HEADER, _PER_WAVELET in render_layout.h).
std::vector<glm::vec4> pack_shared_lights(const LightView& l, std::span<const glm::mat3> rotations);
// The offset of the shared light at `rotation` in l.shared, or -1.
int shared_light_at(const LightView& l, const glm::mat3& rotation);
// What root_light_means and node_light give at that shared light.
void shared_root_means(const LightView& l, int at, glm::vec3 out[20]);
NodeLight shared_node_light(const LightView& l, int at, uint32_t w, uint32_t pick);

// The sources in a sample's local frame, merged by the leaf that holds them. At level L >= 1 a
// leaf is (node: its parent's wavelet id, child: its digit); at level 0 node is END and the
// root alone places it. `lambert` is what a Lambert lobe of unit weight receives from the
// leaf's sources, exactly: the sum of power x max(n . d, 0) / pi, as unoccluded_irradiance()
// adds it (the occlusion form takes the same sum away where O is 1). v and h accumulate
// V's and rho's values on the leaf during the traversal (triple_kernel.cpp).
struct SourceLeaves {
  int count = 0;
  uint32_t root[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  uint32_t node[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  uint32_t child[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  glm::vec3 power[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  glm::vec3 lambert[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  float v[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  glm::vec3 h[TRILLIUM_MAX_LIGHT_SOURCES] = {};
  int leaf[TRILLIUM_MAX_LIGHT_SOURCES] = {};  // by source (packed order): the leaf holding it
};
// `lambert_rotation` is the frame whose normal the Lambert sums take (the sample's, where the
// sources are located in V's frame: triple_kernel.cpp).
SourceLeaves locate_sources(const LightView& l, const glm::mat3& rotation,
                            const glm::mat3& lambert_rotation);

// Every node's integral of L as the lookup mode defines it at `rotation`, by node id of the
// basis's tree (its depth-L geodesic tree): the remainder's (mean x area) and the source power
// that the traversal's range tests place in the node. What the traversal reads at the nodes it
// visits is exactly this (tests/runtime/cpu check it); for tests and tools, O(nodes).
struct LightProjection {
  std::vector<glm::dvec3> remainder;
  std::vector<glm::dvec3> sources;
  glm::dvec3 integral(uint32_t node) const { return remainder[node] + sources[node]; }
};
LightProjection project_light(const LightView& l, const basis::HaarBasis& basis,
                              const glm::mat3& rotation);

// The root holding local direction p, and the digit of the child holding it below wavelet w
// (basis::GeodesicTree::locate's tests in float).
uint32_t locate_root(const gpu::BasisTables& bt, const glm::vec3& p);
uint32_t locate_child(const gpu::BasisTables& bt, uint32_t w, const glm::vec3& p);

}  // namespace trillium::cpu
