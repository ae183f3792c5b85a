// Mirrors shaders/render/render_light.glsl: keep the two in step.
#include "runtime/cpu/light_tree.h"

#include <algorithm>
#include <cmath>

#include "format/conventions/octahedral_map.h"
#include "runtime/lighting/light_split.h"

namespace trillium::cpu {
namespace {

using glm::vec3;
using glm::vec4;

static_assert(TRILLIUM_MAX_LIGHT_SOURCES == lighting::kMaxLightSources);

constexpr uint32_t kEnd = TRILLIUM_END_OF_LIST;

vec3 rotate(const glm::mat3& r, const vec3& c) {
  return r[0] * c.x + r[1] * c.y + r[2] * c.z;
}

float side(const vec4& n, const vec3& p) {
  return p.x * n.x + p.y * n.y + p.z * n.z;
}

// Per channel: the factor that takes `raw` to `target`, or -1 where raw holds nothing (the
// caller then spreads the target evenly).
vec3 mass_scale(const vec3& target, const vec3& raw) {
  return {raw.x > 0.0f ? target.x / raw.x : -1.0f, raw.y > 0.0f ? target.y / raw.y : -1.0f,
          raw.z > 0.0f ? target.z / raw.z : -1.0f};
}

float scaled(float value, float scale, float even) {
  return scale >= 0.0f ? value * scale : even;
}

// What a Lambert lobe of unit weight at the local normal rotation[2] receives from a source of
// `power` in (map-frame) direction d: power x max(n . d, 0) / pi. unoccluded_irradiance() and
// locate_sources() add the same terms, so that a fully occluded source cancels.
vec3 lambert_from_source(const glm::mat3& rotation, const vec3& d, const vec3& power) {
  const float c = glm::dot(rotation[2], d);
  return c > 0.0f ? power * (c * TRILLIUM_INV_PI) : vec3(0.0f);
}

vec3 scaled(const vec3& value, const vec3& scale, const vec3& even) {
  return {scaled(value.x, scale.x, even.x), scaled(value.y, scale.y, even.y),
          scaled(value.z, scale.z, even.z)};
}

}  // namespace

vec3 remainder_lookup(const LightView& l, const glm::mat3& rotation, const vec4& ca) {
  const vec3 dir = rotate(rotation, vec3(ca));
  const float lod = std::clamp(l.remainder->lod(ca.w) + TRILLIUM_TRIANGLE_LOD_BIAS, 0.0f,
                               float(l.remainder->levels() - 1));
  return l.remainder->bilinear(int(std::floor(lod + 0.5f)),
                               conventions::octahedral_uv_of_unit(dir));
}

uint32_t fine_light_span(const gpu::TrilliumBasisInfo& info) {
  // A node at depth d has child span (4^(L-1-d) - 1) / 3; depth < D means a span of at least
  // depth D - 1's, and children with children of their own a span of at least 1.
  const uint32_t rest =
      info.level >= TRILLIUM_FINE_LIGHT_DEPTH ? 2u * (info.level - TRILLIUM_FINE_LIGHT_DEPTH) : 0u;
  return std::max(1u, ((1u << rest) - 1u) / 3u);
}

vec3 fine_remainder(const LightView& l, const glm::mat3& rotation, uint32_t child_wavelet) {
  const gpu::TrilliumLookupNode& grand = l.basis->lookup[child_wavelet];
  vec3 sum(0.0f);
  float area = 0.0f;
  for (uint32_t g = 0u; g < 4u; ++g) {
    sum = sum + remainder_lookup(l, rotation, grand.child[g]) * grand.child[g].w;
    area = area + grand.child[g].w;
  }
  return sum / area;
}

vec3 unoccluded_irradiance(const LightView& l, const glm::mat3& rotation) {
  const vec3 n = rotation[2];
  vec3 e = l.irradiance->bilinear(0, conventions::octahedral_uv(n));
  const int count = std::min(int(l.sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES);
  for (int i = 0; i < count; ++i) {
    e = e + lambert_from_source(rotation, vec3(l.sources[size_t(1 + 2 * i)]),
                                vec3(l.sources[size_t(2 + 2 * i)]));
  }
  return e;
}

void root_light_means(const LightView& l, const glm::mat3& rotation, vec3 out[20]) {
  const gpu::BasisTables& bt = *l.basis;
  vec3 raw(0.0f);
  float area = 0.0f;
  // Root r's wavelet (levels >= 1) has the root's children as its own; every root's has the same
  // child span.
  const uint32_t span = bt.info.level > 0u ? bt.nodes[0].child_span : 0u;
  const bool fine = bt.info.level > 0u && span >= fine_light_span(bt.info);
  for (uint32_t r = 0; r < 20u; ++r) {
    const vec4 ca = bt.roots[r].centre_area;
    const uint32_t w = r * bt.info.wavelet_root_span;
    vec3 m(0.0f);
    for (uint32_t c = 0; c < 4u; ++c) {
      const vec4 cc = bt.locate[TRILLIUM_LOCATE_ROOT_CHILDREN + 4u * r + c];
      const vec3 cm =
          fine ? fine_remainder(l, rotation, w + 1u + c * span) : remainder_lookup(l, rotation, cc);
      m = m + cm * cc.w;
    }
    m = m / ca.w;
    out[r] = m;
    raw = raw + m * ca.w;
    area = area + ca.w;
  }
  const vec3 total = vec3(l.sources[0]);
  const vec3 s = mass_scale(total, raw);
  const vec3 even = total / area;
  for (uint32_t r = 0; r < 20u; ++r) out[r] = scaled(out[r], s, even);
}

namespace {

// node_light for every child at once: the coefficients, and each child's scaled mean.
NodeLight children_light(const LightView& l, const glm::mat3& rotation, uint32_t w,
                         const vec3& mean, vec3 picked[4]) {
  const gpu::TrilliumLookupNode& ln = l.basis->lookup[w];
  const gpu::TrilliumHaarNode& node = l.basis->nodes[w];
  NodeLight out;
  vec3 raw(0.0f), cms[4];
  float area = 0.0f;
  const uint32_t span = node.child_span;
  const bool fine = span >= fine_light_span(l.basis->info);
  for (uint32_t c = 0; c < 4u; ++c) {
    const vec4 ca = ln.child[c], p = node.psi[c];
    const vec3 cm =
        fine ? fine_remainder(l, rotation, w + 1u + c * span) : remainder_lookup(l, rotation, ca);
    raw = raw + cm * ca.w;
    area = area + ca.w;
    out.f0 = out.f0 + cm * (p.x * ca.w);
    out.f1 = out.f1 + cm * (p.y * ca.w);
    out.f2 = out.f2 + cm * (p.z * ca.w);
    cms[c] = cm;
  }
  const vec3 s = mass_scale(mean * area, raw);
  out.f0 = scaled(out.f0, s, vec3(0.0f));
  out.f1 = scaled(out.f1, s, vec3(0.0f));
  out.f2 = scaled(out.f2, s, vec3(0.0f));
  for (uint32_t c = 0; c < 4u; ++c) picked[c] = scaled(cms[c], s, mean);
  return out;
}

constexpr uint32_t kSharedHeader = TRILLIUM_SHARED_LIGHT_HEADER;
constexpr uint32_t kSharedPerWavelet = TRILLIUM_SHARED_LIGHT_PER_WAVELET;

}  // namespace

NodeLight node_light(const LightView& l, const glm::mat3& rotation, uint32_t w, const vec3& mean,
                     uint32_t pick) {
  vec3 picked[4];
  NodeLight out = children_light(l, rotation, w, mean, picked);
  out.picked = picked[pick];
  return out;
}

std::vector<vec4> pack_shared_lights(const LightView& l, std::span<const glm::mat3> rotations) {
  const gpu::BasisTables& bt = *l.basis;
  const uint32_t wavelets = uint32_t(bt.nodes.size());
  const uint32_t stride = kSharedHeader + kSharedPerWavelet * wavelets;
  std::vector<vec4> out(1u + stride * rotations.size(), vec4(0.0f));
  out[0] = vec4(float(rotations.size()), float(stride), 0.0f, 0.0f);
  for (size_t i = 0; i < rotations.size(); ++i) {
    const glm::mat3& rotation = rotations[i];
    vec4* at = out.data() + 1u + i * stride;
    for (int c = 0; c < 3; ++c) at[c] = vec4(rotation[c], 0.0f);
    vec3 roots[20];
    root_light_means(l, rotation, roots);
    for (uint32_t r = 0; r < 20u; ++r) at[3u + r] = vec4(roots[r], 0.0f);
    if (bt.info.level == 0u) continue;
    // Depth first from each root's wavelet, every node at the mean its parent gives it.
    struct Item {
      uint32_t wavelet;
      vec3 mean;
    };
    std::vector<Item> stack;
    for (uint32_t r = 0; r < 20u; ++r) stack.push_back({r * bt.info.wavelet_root_span, roots[r]});
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      vec3 picked[4];
      const NodeLight nl = children_light(l, rotation, it.wavelet, it.mean, picked);
      vec4* node = at + kSharedHeader + kSharedPerWavelet * it.wavelet;
      for (uint32_t c = 0; c < 4u; ++c) node[c] = vec4(picked[c], 0.0f);
      node[4] = vec4(nl.f0, 0.0f);
      node[5] = vec4(nl.f1, 0.0f);
      node[6] = vec4(nl.f2, 0.0f);
      const uint32_t span = bt.nodes[it.wavelet].child_span;
      if (span == 0u) continue;
      for (uint32_t c = 0; c < 4u; ++c) stack.push_back({it.wavelet + 1u + c * span, picked[c]});
    }
  }
  return out;
}

int shared_light_at(const LightView& l, const glm::mat3& rotation) {
  if (l.shared.empty()) return -1;
  const int count = int(l.shared[0].x), stride = int(l.shared[0].y);
  for (int i = 0; i < count; ++i) {
    const int at = 1 + i * stride;
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      const vec3 d = glm::abs(vec3(l.shared[size_t(at + c)]) - rotation[c]);
      same = same && std::max(d.x, std::max(d.y, d.z)) <= TRILLIUM_SHARED_ROTATION_EPSILON;
    }
    if (same) return at;
  }
  return -1;
}

void shared_root_means(const LightView& l, int at, vec3 out[20]) {
  for (uint32_t r = 0; r < 20u; ++r) out[r] = vec3(l.shared[size_t(at) + 3u + r]);
}

NodeLight shared_node_light(const LightView& l, int at, uint32_t w, uint32_t pick) {
  const size_t node = size_t(at) + kSharedHeader + kSharedPerWavelet * w;
  NodeLight out;
  out.picked = vec3(l.shared[node + pick]);
  out.f0 = vec3(l.shared[node + 4u]);
  out.f1 = vec3(l.shared[node + 5u]);
  out.f2 = vec3(l.shared[node + 6u]);
  return out;
}

uint32_t locate_root(const gpu::BasisTables& bt, const vec3& p) {
  uint32_t best_root = 0u;
  float best = -INFINITY;
  for (uint32_t r = 0; r < 20u; ++r) {
    const float m = std::min(side(bt.locate[3u * r], p), std::min(side(bt.locate[3u * r + 1u], p),
                                                                  side(bt.locate[3u * r + 2u], p)));
    if (m >= 0.0f) return r;
    if (m > best) {
      best = m;
      best_root = r;
    }
  }
  return best_root;
}

uint32_t locate_child(const gpu::BasisTables& bt, uint32_t w, const vec3& p) {
  const uint32_t at = TRILLIUM_LOCATE_INNER + 3u * w;
  if (side(bt.locate[at], p) < 0.0f) return 0u;
  if (side(bt.locate[at + 1u], p) < 0.0f) return 1u;
  if (side(bt.locate[at + 2u], p) < 0.0f) return 2u;
  return 3u;
}

SourceLeaves locate_sources(const LightView& l, const glm::mat3& rotation,
                            const glm::mat3& lambert_rotation) {
  const gpu::BasisTables& bt = *l.basis;
  SourceLeaves s;
  const int n = std::min(int(l.sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES);
  const uint32_t level = bt.info.level;
  for (int i = 0; i < n; ++i) {
    const vec3 d = vec3(l.sources[size_t(1 + 2 * i)]);
    const vec3 power = vec3(l.sources[size_t(2 + 2 * i)]);
    // Into the local frame: rotation's columns are the local axes in the map frame.
    const vec3 p(glm::dot(rotation[0], d), glm::dot(rotation[1], d), glm::dot(rotation[2], d));
    const uint32_t r = locate_root(bt, p);
    uint32_t node = kEnd, child = 0u;
    if (level > 0u) {
      uint32_t w = r * bt.info.wavelet_root_span;
      for (uint32_t lv = 0u; lv < level; ++lv) {
        const uint32_t c = locate_child(bt, w, p);
        if (lv + 1u == level) {
          node = w;
          child = c;
        } else {
          w = w + 1u + c * bt.nodes[w].child_span;
        }
      }
    }
    int at = 0;
    while (at < s.count && !(s.root[at] == r && s.node[at] == node && s.child[at] == child)) ++at;
    if (at == s.count) {
      s.root[at] = r;
      s.node[at] = node;
      s.child[at] = child;
      s.power[at] = vec3(0.0f);
      s.lambert[at] = vec3(0.0f);
      s.count += 1;
    }
    s.leaf[i] = at;
    s.power[at] = s.power[at] + power;
    s.lambert[at] = s.lambert[at] + lambert_from_source(lambert_rotation, d, power);
  }
  return s;
}

LightProjection project_light(const LightView& l, const basis::HaarBasis& hb,
                              const glm::mat3& rotation) {
  const basis::GeodesicTree& tree = hb.tree();
  const gpu::BasisTables& bt = *l.basis;
  LightProjection p;
  p.remainder.assign(tree.node_count(), glm::dvec3(0.0));
  p.sources.assign(tree.node_count(), glm::dvec3(0.0));
  std::vector<vec3> mean(tree.node_count(), vec3(0.0f));
  vec3 roots[20];
  root_light_means(l, rotation, roots);
  const SourceLeaves src = locate_sources(l, rotation, rotation);
  const int level = hb.level();
  struct Item {
    uint32_t wavelet, node;
  };
  std::vector<Item> stack;
  for (uint32_t r = 0; r < 20u; ++r) {
    const uint32_t node = tree.shape().root_id(int(r));
    mean[node] = roots[r];
    for (int u = 0; u < src.count; ++u) {
      if (src.root[u] == r) p.sources[node] += glm::dvec3(src.power[u]);
    }
    if (level > 0) stack.push_back({r * bt.info.wavelet_root_span, node});
  }
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const uint32_t span = bt.nodes[it.wavelet].child_span;
    for (uint32_t c = 0; c < 4u; ++c) {
      const uint32_t child = tree.child(it.node, int(c));
      mean[child] = node_light(l, rotation, it.wavelet, mean[it.node], c).picked;
      // The traversal's test (triple_kernel.cpp): a source leaf lies in child c of this node.
      for (int u = 0; u < src.count; ++u) {
        const uint32_t rel = src.node[u] - it.wavelet;
        if (!(rel < 4u * span + 1u)) continue;
        if ((rel == 0u ? src.child[u] : (rel - 1u) / span) == c) {
          p.sources[child] += glm::dvec3(src.power[u]);
        }
      }
      if (tree.node_depth(child) < level) stack.push_back({it.wavelet + 1u + c * span, child});
    }
  }
  for (uint32_t n = 0; n < tree.node_count(); ++n) {
    p.remainder[n] = glm::dvec3(mean[n]) * tree.area(n);
  }
  return p;
}

}  // namespace trillium::cpu
