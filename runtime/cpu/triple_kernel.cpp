// Mirrors shaders/render/render_triple.glsl: keep the two in step (same operations, same order).
// The sparse-set cursor of V is shaders/sparse_set.glsl's, the triple-product node term
// shaders/triple_product.glsl's.
#include "runtime/cpu/triple_kernel.h"

#include <algorithm>
#include <cmath>

#include <glm/packing.hpp>

#include "format/container/coefficient_set.h"
#include "runtime/cpu/glossy.h"

namespace trillium::cpu {
namespace {

using glm::vec2;
using glm::vec3;
using glm::vec4;

constexpr uint32_t kEnd = TRILLIUM_END_OF_LIST;

// ---- The lighting of the sample.

struct TableBlend {
  int count = 0;
  uint32_t base[TRILLIUM_MAX_ROTATION_SAMPLES] = {};
  float weight[TRILLIUM_MAX_ROTATION_SAMPLES] = {};
};

TableBlend table_blend(const KernelData& k, const glm::mat3& r) {
  const runtime::RotationBlend rb =
      runtime::rotation_lookup(*k.rotations, r, k.frame->mode.table_interpolate != 0u);
  TableBlend t;
  for (int i = 0; i < rb.count; ++i) {
    if (rb.weight[i] == 0.0f) continue;
    t.base[t.count] = k.frame->table_layout.base + rb.sample[i] * k.frame->table_layout.stride;
    t.weight[t.count++] = rb.weight[i];
  }
  return t;
}

vec3 table_value(const KernelData& k, const TableBlend& t, uint32_t offset) {
  vec3 s(0.0f);
  for (int e = 0; e < t.count; ++e) s = s + light_vec3(k, t.base[e] + offset) * t.weight[e];
  return s;
}

void table_coeffs(const KernelData& k, const TableBlend& t, uint32_t node, vec3& c0, vec3& c1,
                  vec3& c2) {
  c0 = c1 = c2 = vec3(0.0f);
  for (int e = 0; e < t.count; ++e) {
    const uint32_t f = t.base[e] + 60u + 9u * node;
    c0 = c0 + light_vec3(k, f) * t.weight[e];
    c1 = c1 + light_vec3(k, f + 3u) * t.weight[e];
    c2 = c2 + light_vec3(k, f + 6u) * t.weight[e];
  }
}

// ---- V: the sparse-set cursor of shaders/sparse_set.glsl, with the band limit and node cap.

struct VCursor {
  uint32_t npos[TRILLIUM_MAX_BANDS], nend[TRILLIUM_MAX_BANDS], cdelta[TRILLIUM_MAX_BANDS],
      head[TRILLIUM_MAX_BANDS];
};

float set_code(const gpu::SparseSetLayout& s, uint32_t k, float scale) {
  const auto e = static_cast<format::Encoding>(s.header.encoding);
  const auto* bytes = reinterpret_cast<const uint8_t*>(s.words.data());
  return format::decode_code(e, bytes + size_t(k) * format::encoding_bytes(e), scale);
}

vec2 set_scales(const gpu::SparseSetLayout& s, uint32_t item) {
  const auto e = static_cast<format::Encoding>(s.header.encoding);
  if (!format::encoding_has_scales(e)) return vec2(1.0f);
  return vec2(gpu::uintBitsToFloat(s.words[s.header.scales_base + item]),
              gpu::uintBitsToFloat(s.words[s.header.scales_base + s.header.item_count + item]));
}

float set_root(const gpu::SparseSetLayout& s, uint32_t item, uint32_t r, float root_scale) {
  return set_code(s, s.header.roots_base + 20u * item + r, root_scale);
}

void v_cursor_init(const gpu::SparseSetLayout& s, uint32_t item, uint32_t band_limit, uint32_t cap,
                   VCursor& c) {
  const gpu::TrilliumSparseSetHeader& h = s.header;
  const uint32_t bands = std::min(h.band_count, band_limit);
  uint32_t remaining = cap;
  for (uint32_t b = 0; b < TRILLIUM_MAX_BANDS; ++b) {
    c.npos[b] = 0u;
    c.nend[b] = 0u;
    c.cdelta[b] = 0u;
    c.head[b] = kEnd;
    if (b >= bands) continue;
    uint32_t origin;
    if (h.offsets_base[b] == TRILLIUM_DENSE_BAND) {
      const uint32_t n = h.dense_nodes[b];
      c.npos[b] = h.nodes_base[b];
      c.nend[b] = h.nodes_base[b] + n;
      origin = h.codes_base[b] + 3u * item * n;
    } else {
      const uint32_t e0 = s.words[h.offsets_base[b] + item];
      const uint32_t e1 = s.words[h.offsets_base[b] + item + 1u];
      c.npos[b] = h.nodes_base[b] + e0;
      c.nend[b] = h.nodes_base[b] + e1;
      origin = h.codes_base[b] + 3u * e0;
    }
    c.cdelta[b] = origin - 3u * c.npos[b];
    if (cap > 0u) {
      const uint32_t take = std::min(c.nend[b] - c.npos[b], remaining);
      c.nend[b] = c.npos[b] + take;
      remaining -= take;
    }
    if (c.npos[b] < c.nend[b]) c.head[b] = s.words[c.npos[b]];
  }
}

uint32_t v_head(const VCursor& c) {
  uint32_t m = c.head[0];
  for (int b = 1; b < TRILLIUM_MAX_BANDS; ++b) m = std::min(m, c.head[b]);
  return m;
}

bool v_take(const gpu::SparseSetLayout& s, VCursor& c, uint32_t id, float scale, vec3& coeff) {
  coeff = vec3(0.0f);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) {
    if (c.head[b] != id) continue;
    const uint32_t k = 3u * c.npos[b] + c.cdelta[b];
    coeff = vec3(set_code(s, k, scale), set_code(s, k + 1u, scale), set_code(s, k + 2u, scale));
    c.npos[b] += 1u;
    c.head[b] = c.npos[b] < c.nend[b] ? s.words[c.npos[b]] : kEnd;
    return true;
  }
  return false;
}

// ---- rho: one merged float32 list per slice (render_layout.h rho items).

struct RhoCursor {
  uint32_t pos = 0, end = 0, first = 0, coeffs = 0, roots = 0;
  vec3 weight{0.0f};
};

// sum_l (F_l G_l hm + F_l H_l gm) + fm G.H + sum_lmn T_lmn F_l G_m H_n, RGB F and H.
vec3 node_term(const gpu::TrilliumHaarNode& n, const vec3& f0, const vec3& f1, const vec3& f2,
               const vec3& fm, const vec3& g, float gm, const vec3& h0, const vec3& h1,
               const vec3& h2, const vec3& hm) {
  vec3 s = f0 * (g.x * hm + h0 * gm) + f1 * (g.y * hm + h1 * gm) + f2 * (g.z * hm + h2 * gm) +
           fm * (g.x * h0 + g.y * h1 + g.z * h2);
  const vec4 ta = n.t_a, tb = n.t_b;
  // Column (T_0mk, T_1mk, T_2mk) for each (m, k), as shaders/triple_product.glsl reads them.
  const vec3 c00(ta.x, ta.y, ta.z), c01(ta.y, ta.w, tb.x), c02(ta.z, tb.x, tb.y);
  const vec3 c11(ta.w, tb.z, tb.w), c12(tb.x, tb.w, n.t_122), c22(tb.y, n.t_122, n.t_222);
  const vec3* col[3][3] = {{&c00, &c01, &c02}, {&c01, &c11, &c12}, {&c02, &c12, &c22}};
  const vec3 hk[3] = {h0, h1, h2};
  const float gv[3] = {g.x, g.y, g.z};
  for (int m = 0; m < 3; ++m) {
    for (int q = 0; q < 3; ++q) {
      const vec3 gh = gv[m] * hk[q];
      if (gh == vec3(0.0f)) continue;
      const vec3& c = *col[m][q];
      s = s + (f0 * c.x + f1 * c.y + f2 * c.z) * gh;
    }
  }
  return s;
}

// One more than the largest child span of the wavelet nodes whose V-constant subtrees the
// occlusion form takes as the product of their means (0: none): depth >= max(
// TRILLIUM_MEAN_PRODUCT_DEPTH, L - 2), where a node at depth d has span (4^(L-1-d) - 1) / 3.
uint32_t mean_product_spans(uint32_t level) {
  const uint32_t d = std::max(TRILLIUM_MEAN_PRODUCT_DEPTH, level >= 2u ? level - 2u : 0u);
  if (d + 1u > level) return 0u;
  return ((1u << (2u * (level - 1u - d))) - 1u) / 3u + 1u;
}

// ---- The fused traversal of one sample (shade_wavelet), in render_triple.glsl's steps.

struct StackEntry {
  uint32_t id = 0, span = 0;
  vec3 g{0.0f};
  float gm = 0.0f;
  vec3 h0{0.0f}, h1{0.0f}, h2{0.0f}, hm{0.0f};
  vec3 f0{0.0f}, f1{0.0f}, f2{0.0f}, lm{0.0f};
};

// What the traversal of one sample reads and advances. render_triple.glsl keeps the same state
// in a global (g_trillium_pass): GLSL has no references, and passing its arrays to every step
// would copy them in and out.
struct WaveletPass {
  const KernelData& k;
  const SurfaceSample& s;
  const TexelBlend& tx;
  const RhoBlend& rb;
  const gpu::SparseSetLayout& V;
  const gpu::BasisTables& bt;
  // The frame the triple product meets L, V and rho in (local -> map): the sample's, or V's own
  // where a normal map turned the sample's (SurfaceSample::visibility_rotation).
  glm::mat3 rotation{1.0f};
  bool table = false;      // L from the blended table entries, else the lookup mode's split light
  bool occlusion = false;  // the sum is the occlusion form's O L rho (see shade_wavelet)
  // The sorted streams the traversal merges: V per texel, rho per slice.
  VCursor vc[TRILLIUM_MAX_TEXELS];
  vec2 vs[TRILLIUM_MAX_TEXELS];
  RhoCursor rc[TRILLIUM_MAX_RHO_STREAMS];
  // L: the table entries, or the split light's root means and its sources' leaves.
  TableBlend tb;
  vec3 root_lm[20];
  int shared = -1;  // the shared light at this rotation (light_tree.h shared_light_at), or -1
  SourceLeaves src;
  // What the glossy lobes receive from each of the first `sources` sources (occlusion form).
  int sources = 0;
  FootprintFrames frames;  // a minified normal map's frames (unoccluded_light)
  // The share of the footprint's facets the camera sees (1 without frames): the occluded part,
  // taken in the sample's frame, is scaled by it as U is, so a hidden footprint receives nothing.
  float seen = 1.0f;
  vec3 glossy_source[TRILLIUM_MAX_LIGHT_SOURCES];
  // The listed ancestors of the current node, nearest last.
  StackEntry st[TRILLIUM_TRAVERSAL_STACK];
  int top = 0;
};

// V's cursors per texel and rho's per slice, at their first entries.
void open_streams(WaveletPass& p) {
  const gpu::RenderFrame& f = *p.k.frame;
  for (int i = 0; i < p.tx.count; ++i) {
    p.vs[i] = set_scales(p.V, p.tx.item[i]);
    v_cursor_init(p.V, p.tx.item[i], f.budget.band_limit, f.budget.node_cap, p.vc[i]);
  }
  for (int j = 0; j < p.rb.count; ++j) {
    const gpu::RhoItemRecord rec =
        gpu::trillium_rho_item_record(p.k.records[f.records_b.rho_items + p.rb.item[j]]);
    p.rc[j].roots = rec.roots;
    p.rc[j].first = rec.first_entry;
    p.rc[j].pos = rec.first_entry;
    p.rc[j].end = rec.first_entry + rec.entry_count;
    p.rc[j].coeffs = rec.coefficients;
    p.rc[j].weight = p.rb.weight[j];
  }
}

// The blend's V and rho scaling coefficients on root r.
float v_root(const WaveletPass& p, uint32_t r) {
  float g = 0.0f;
  for (int i = 0; i < p.tx.count; ++i)
    g = g + set_root(p.V, p.tx.item[i], r, p.vs[i].x) * p.tx.weight[i];
  return g;
}
vec3 rho_root(const WaveletPass& p, uint32_t r) {
  vec3 h(0.0f);
  for (int j = 0; j < p.rb.count; ++j)
    h = h + p.rc[j].weight * gpu::uintBitsToFloat(p.k.words[p.rc[j].roots + r]);
  return h;
}

// V's mean as the sum reads it: V's, or in occlusion form O's = 1 - V's.
float occluded(const WaveletPass& p, float v) {
  return p.occlusion ? 1.0f - v : v;
}

// What the sample's lobes receive unoccluded in one turned frame (rotation, view, V's normal),
// times `share`, in the surface factor's units (Lambert: the irradiance; the others: glossy.h);
// adds to p.glossy_source what the glossy lobes receive from each source, times `share`.
vec3 unoccluded_in_frame(WaveletPass& p, const glm::mat3& rotation, const vec3& view,
                         const vec3& horizon, float share) {
  const KernelData& k = p.k;
  const float irradiance_factor = k.frame->light.z;
  vec3 unoccluded = p.rb.lambert_weight *
                    (unoccluded_irradiance(k.lookup_light, rotation) * (irradiance_factor * share));
  const vec3 wo = lobe_view(view);
  for (int g = 0; g < p.rb.glossy; ++g) {
    const LobeShape shape =
        lobe_shape(k.records, k.frame->words_a.lobe_models, p.rb.glossy_lobe[g]);
    const vec3 u = lobe_remainder(k.lookup_light, rotation, shape, wo, p.s.footprint, horizon);
    unoccluded = unoccluded + p.rb.glossy_weight[g] * (u * (irradiance_factor * share));
    for (int i = 0; i < p.sources; ++i) {
      p.glossy_source[i] =
          p.glossy_source[i] +
          p.rb.glossy_weight[g] *
              (lobe_from_source(shape, rotation, wo, k.lookup_light.sources[size_t(1 + 2 * i)],
                                vec3(k.lookup_light.sources[size_t(2 + 2 * i)]), p.s.footprint,
                                horizon) *
               share);
    }
  }
  return unoccluded;
}

// What the sample's lobes receive unoccluded, and in p.glossy_source what the glossy lobes
// receive from each source (U adds them all; in lookup mode each source's leaf takes its own back
// where O occludes it): in the sample's frame, or the mean over its footprint's frames where a
// normal map is minified (surface_kernel.h footprint_frames).
vec3 unoccluded_light(WaveletPass& p) {
  const SurfaceSample& s = p.s;
  for (int i = 0; i < p.sources; ++i) p.glossy_source[i] = vec3(0.0f);
  vec3 unoccluded(0.0f);
  if (p.frames.count == 0) {
    unoccluded = unoccluded_in_frame(p, s.rotation, s.view, s.visibility_normal, 1.0f);
  } else {
    const float share = 1.0f / float(p.frames.count);
    p.seen = 0.0f;
    for (int j = 0; j < p.frames.count; ++j) {
      // A frame turned away from the camera is a facet it cannot see: it adds nothing (as the
      // reference's samples of such a facet return black), so the mean darkens by the share of
      // hidden facets under the footprint. The cut ramps over the views that lobe_view lifts,
      // so that rounding cannot flip a frame in or out.
      const float seen = std::clamp(p.frames.view[j].z / TRILLIUM_MIN_VIEW_COS, 0.0f, 1.0f);
      if (seen == 0.0f) continue;
      p.seen = p.seen + share * seen;
      unoccluded = unoccluded + unoccluded_in_frame(p, p.frames.rotation[j], p.frames.view[j],
                                                    p.frames.horizon[j], share * seen);
    }
  }
  const float irradiance_factor = p.k.frame->light.z;
  for (int i = 0; i < p.sources; ++i)
    unoccluded = unoccluded + p.glossy_source[i] * irradiance_factor;
  return unoccluded;
}

// Whether O = 1 - V is anywhere nonzero: V has a coefficient, or a root's mean is not 1.
bool occludes(const WaveletPass& p) {
  bool any = false;
  for (int i = 0; i < p.tx.count; ++i) any = any || v_head(p.vc[i]) != kEnd;
  for (uint32_t r = 0; r < 20u && !any; ++r) {
    any = std::abs(1.0f - v_root(p, r) * p.bt.roots[r].inv_sqrt_area) > TRILLIUM_OCCLUSION_EPSILON;
  }
  return any;
}

// L at the sample's rotation: the blended table entries, or the split light's root means and
// the leaves holding its compact sources.
void locate_light(WaveletPass& p) {
  if (p.table) {
    p.tb = table_blend(p.k, p.rotation);
  } else {
    p.shared = shared_light_at(p.k.lookup_light, p.rotation);
    if (p.shared >= 0) {
      shared_root_means(p.k.lookup_light, p.shared, p.root_lm);
    } else {
      root_light_means(p.k.lookup_light, p.rotation, p.root_lm);
    }
    p.src = locate_sources(p.k.lookup_light, p.rotation, p.s.rotation);
  }
}

// node_light at the pass's rotation, read from the shared light where there is one.
NodeLight pass_node_light(const WaveletPass& p, uint32_t w, const vec3& mean, uint32_t pick) {
  return p.shared >= 0 ? shared_node_light(p.k.lookup_light, p.shared, w, pick)
                       : node_light(p.k.lookup_light, p.rotation, w, mean, pick);
}

// The 20 roots' terms: L's, V's (or O's) and rho's means times the root's area.
void add_root_terms(const WaveletPass& p, vec3& sum) {
  for (uint32_t r = 0; r < 20u; ++r) {
    const float g = v_root(p, r);
    const vec3 h = rho_root(p, r);
    const float inv = p.bt.roots[r].inv_sqrt_area;
    if (p.table) {
      sum = sum + table_value(p.k, p.tb, 3u * r) * (occluded(p, g * inv) * h);
    } else {
      const vec4 ca = p.bt.roots[r].centre_area;
      sum = sum + p.root_lm[r] * (ca.w * occluded(p, g * inv) * (h * inv));
    }
  }
}

// Each source leaf starts from V's and rho's root means (the traversal adds their detail).
void seed_source_leaves(WaveletPass& p) {
  for (int u = 0; u < p.src.count; ++u) {
    const float inv = p.bt.roots[p.src.root[u]].inv_sqrt_area;
    p.src.v[u] = v_root(p, p.src.root[u]) * inv;
    p.src.h[u] = rho_root(p, p.src.root[u]) * inv;
  }
}

// The smallest node id either stream still lists (kEnd: both are exhausted).
uint32_t next_node(const WaveletPass& p) {
  const uint32_t rho_nodes = p.k.frame->words_a.rho_nodes;
  uint32_t id = kEnd;
  for (int i = 0; i < p.tx.count; ++i) id = std::min(id, v_head(p.vc[i]));
  for (int j = 0; j < p.rb.count; ++j) {
    if (p.rc[j].pos < p.rc[j].end) id = std::min(id, p.k.words[rho_nodes + p.rc[j].pos]);
  }
  return id;
}

// V's blended coefficients on node id, advancing the cursors that list it; `listed` when one
// does.
vec3 take_v_detail(WaveletPass& p, uint32_t id, bool& listed) {
  vec3 G(0.0f);
  listed = false;
  for (int i = 0; i < p.tx.count; ++i) {
    vec3 c;
    if (v_take(p.V, p.vc[i], id, p.vs[i].y, c)) {
      G = G + c * p.tx.weight[i];
      listed = true;
    }
  }
  return G;
}

// rho's blended coefficients on node id, advancing the cursors that list it.
void take_rho_detail(WaveletPass& p, uint32_t id, vec3& h0, vec3& h1, vec3& h2) {
  const uint32_t rho_nodes = p.k.frame->words_a.rho_nodes;
  h0 = h1 = h2 = vec3(0.0f);
  for (int j = 0; j < p.rb.count; ++j) {
    RhoCursor& c = p.rc[j];
    if (c.pos >= c.end || p.k.words[rho_nodes + c.pos] != id) continue;
    const uint32_t at = c.coeffs + 3u * (c.pos - c.first);
    h0 = h0 + c.weight * word_float(p.k, at);
    h1 = h1 + c.weight * word_float(p.k, at + 1u);
    h2 = h2 + c.weight * word_float(p.k, at + 2u);
    c.pos += 1u;
  }
}

// Pops the stack down to node id's nearest listed ancestor.
void pop_to_ancestor(WaveletPass& p, uint32_t id) {
  while (p.top > 0 && !(id - p.st[p.top - 1].id < 4u * p.st[p.top - 1].span + 1u)) --p.top;
}

// V's and rho's means on node id: its root's, or its nearest listed ancestor's child mean.
void node_means(const WaveletPass& p, uint32_t id, float& gm, vec3& hm) {
  if (p.top == 0) {
    const uint32_t r = id / p.bt.info.wavelet_root_span;
    const float inv = p.bt.roots[r].inv_sqrt_area;
    gm = v_root(p, r) * inv;
    hm = rho_root(p, r) * inv;
  } else {
    const StackEntry& a = p.st[p.top - 1];
    const uint32_t c = (id - a.id - 1u) / a.span;
    const vec4 psi = p.bt.nodes[a.id].psi[c];
    gm = a.gm + a.g.x * psi.x + a.g.y * psi.y + a.g.z * psi.z;
    hm = a.hm + a.h0 * psi.x + a.h1 * psi.y + a.h2 * psi.z;
  }
}

// In occlusion form, node id's subtree adds nothing beyond its ancestors' terms when V lists
// nothing in it and O is gm throughout: with gm 0 it adds nothing, and deep enough (span below
// mean_spans, TRILLIUM_MEAN_PRODUCT_DEPTH) it adds O L rho from the means alone. Then rho's
// entries in it are skipped and this returns true.
bool skip_subtree(WaveletPass& p, uint32_t id, uint32_t span, bool v_listed, float gm,
                  uint32_t mean_spans) {
  if (!(p.occlusion && !v_listed &&
        (std::abs(1.0f - gm) <= TRILLIUM_OCCLUSION_EPSILON || span < mean_spans))) {
    return false;
  }
  const uint32_t last = id + 4u * span;
  bool below = false;
  for (int i = 0; i < p.tx.count; ++i) below = below || v_head(p.vc[i]) <= last;
  if (below) return false;
  const uint32_t rho_nodes = p.k.frame->words_a.rho_nodes;
  for (int j = 0; j < p.rb.count; ++j) {
    while (p.rc[j].pos < p.rc[j].end && p.k.words[rho_nodes + p.rc[j].pos] <= last)
      p.rc[j].pos += 1u;
  }
  return true;
}

// L's mean on node id and its coefficients f0..f2: the root's mean, or the nearest listed
// ancestor's child mean, then down through the unlisted nodes between (table: with their
// coefficients; lookup: each a mass-conserving split of its mean).
vec3 light_on_node(const WaveletPass& p, uint32_t id, vec3& f0, vec3& f1, vec3& f2) {
  const gpu::BasisTables& bt = p.bt;
  const uint32_t root_span = bt.info.wavelet_root_span;
  vec3 lm(0.0f);
  uint32_t at;
  if (p.top == 0) {
    const uint32_t r = id / root_span;
    at = r * root_span;
    lm = p.table ? table_value(p.k, p.tb, 3u * r) * bt.roots[r].inv_sqrt_area : p.root_lm[r];
  } else {
    const StackEntry& a = p.st[p.top - 1];
    const uint32_t c = (id - a.id - 1u) / a.span;
    const vec4 psi = bt.nodes[a.id].psi[c];
    lm = a.lm + a.f0 * psi.x + a.f1 * psi.y + a.f2 * psi.z;
    at = a.id + 1u + c * a.span;
  }
  if (p.table) {
    table_coeffs(p.k, p.tb, id, f0, f1, f2);
    while (at != id) {
      const uint32_t ns = bt.nodes[at].child_span;
      const uint32_t c = (id - at - 1u) / ns;
      vec3 a0, a1, a2;
      table_coeffs(p.k, p.tb, at, a0, a1, a2);
      const vec4 psi = bt.nodes[at].psi[c];
      lm = lm + a0 * psi.x + a1 * psi.y + a2 * psi.z;
      at = at + 1u + c * ns;
    }
    return lm;
  }
  while (at != id) {
    const uint32_t ns = bt.nodes[at].child_span;
    const uint32_t c = (id - at - 1u) / ns;
    lm = pass_node_light(p, at, lm, c).picked;
    at = at + 1u + c * ns;
  }
  const NodeLight nl = pass_node_light(p, id, lm, 0u);
  f0 = nl.f0;
  f1 = nl.f1;
  f2 = nl.f2;
  return lm;
}

// The sources' leaves below node id take its V and rho detail on their child.
void add_source_detail(WaveletPass& p, uint32_t id, uint32_t span, const vec3& G, const vec3& H0,
                       const vec3& H1, const vec3& H2) {
  SourceLeaves& src = p.src;
  for (int u = 0; u < src.count; ++u) {
    const uint32_t rel = src.node[u] - id;
    if (!(rel < 4u * span + 1u)) continue;
    const uint32_t c = rel == 0u ? src.child[u] : (rel - 1u) / span;
    const vec4 psi = p.bt.nodes[id].psi[c];
    src.v[u] = src.v[u] + (G.x * psi.x + G.y * psi.y + G.z * psi.z);
    src.h[u] = src.h[u] + H0 * psi.x + H1 * psi.y + H2 * psi.z;
  }
}

// The terms of every node either stream lists, in one depth-first pass over their merged ids.
void add_node_terms(WaveletPass& p, vec3& sum) {
  // Lookup mode only: its L there is the split's remainder, whose contrast the split caps (the
  // sources, evaluated at their leaves, hold the rest). A table's L keeps a sun's peak, whose
  // covariance with the cosine inside a triangle is not small (sphere-sun: -1.8 dB).
  const uint32_t mean_spans = p.table ? 0u : mean_product_spans(p.bt.info.level);
  for (;;) {
    const uint32_t id = next_node(p);
    if (id == kEnd) break;
    bool v_listed;
    const vec3 G = take_v_detail(p, id, v_listed);
    vec3 H0, H1, H2;
    take_rho_detail(p, id, H0, H1, H2);
    pop_to_ancestor(p, id);
    float gm;
    vec3 hm;
    node_means(p, id, gm, hm);
    const gpu::TrilliumHaarNode& node = p.bt.nodes[id];
    const uint32_t span = node.child_span;
    if (skip_subtree(p, id, span, v_listed, gm, mean_spans)) continue;
    vec3 F0, F1, F2;
    const vec3 lm = light_on_node(p, id, F0, F1, F2);
    if (!p.table) add_source_detail(p, id, span, G, H0, H1, H2);
    sum = sum +
          node_term(node, F0, F1, F2, lm, p.occlusion ? -G : G, occluded(p, gm), H0, H1, H2, hm);
    if (p.top < TRILLIUM_TRAVERSAL_STACK) {
      p.st[p.top++] = StackEntry{id, span, G, gm, H0, H1, H2, hm, F0, F1, F2, lm};
    }
  }
}

// The compact sources' terms at their leaves. A source is a point: rho is exact there in
// occlusion form (the Lambert cosine that E(n) used, and each other lobe at its own direction,
// as U used them), else rho's leaf mean.
void add_source_terms(const WaveletPass& p, vec3& sum) {
  const SourceLeaves& src = p.src;
  vec3 exact[TRILLIUM_MAX_LIGHT_SOURCES];
  for (int u = 0; u < src.count; ++u) exact[u] = p.rb.lambert_weight * src.lambert[u];
  if (!p.table) {
    for (int i = 0; i < p.sources; ++i)
      exact[src.leaf[i]] = exact[src.leaf[i]] + p.glossy_source[i];
  }
  for (int u = 0; u < src.count; ++u) {
    const vec3 received = p.occlusion ? exact[u] : src.power[u] * src.h[u];
    sum = sum + received * occluded(p, src.v[u]);
  }
}

}  // namespace

vec3 shade_wavelet(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                   const RhoBlend& rb) {
  const gpu::RenderFrame& f = *k.frame;
  // Occlusion form (every lobe Lambert or analytic, and a prefiltered map to take the exact
  // unoccluded light from): the sample receives what its lobes receive unoccluded minus the
  // triple product of L, O = 1 - V and rho, which is 0 wherever nothing occludes. Both wavelet
  // modes use it: they differ only in where L's coefficients come from.
  const bool occlusion = f.light.z > 0.0f && rb.analytic && rb.count > 0;
  // Under a normal map the exact side follows the turned lobe, and the triple product meets V in
  // V's own frame: L turned there, rho's slices at the view that puts their peak where the turned
  // lobe's is. V turned with the lobe would move an occluder's reflection by the bump's tilt.
  const bool in_visibility_frame = occlusion && s.normal_mapped;
  RhoBlend rb_visibility;
  if (in_visibility_frame) rb_visibility = rho_blend(k, s, s.visibility_view);
  WaveletPass p{k,       s, tx, in_visibility_frame ? rb_visibility : rb, *k.visibility[s.atlas],
                *k.basis};
  p.rotation = in_visibility_frame ? s.visibility_rotation : s.rotation;
  p.table = f.mode.shading == TRILLIUM_MODE_WAVELET_TABLE;
  open_streams(p);
  p.occlusion = occlusion;
  if (in_visibility_frame && s.uv0_gradient != vec4(0.0f)) p.frames = footprint_frames(k, s);
  p.sources = p.occlusion && rb.glossy > 0
                  ? std::min(int(k.lookup_light.sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES)
                  : 0;
  vec3 unoccluded(0.0f);
  if (p.occlusion) {
    unoccluded = unoccluded_light(p);
    if (!occludes(p)) return unoccluded;
  }
  locate_light(p);
  vec3 sum(0.0f);
  add_root_terms(p, sum);
  seed_source_leaves(p);
  add_node_terms(p, sum);
  add_source_terms(p, sum);
  return p.occlusion ? unoccluded - sum * p.seen : sum;
}

vec3 shade_paper(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                 const RhoBlend& rb) {
  const gpu::RenderFrame& f = *k.frame;
  const uint32_t atlases = f.words_a.atlas_count;
  const uint32_t leaves = 20u << (2u * f.budget.paper_level);
  const uint32_t v_base = k.paper[s.atlas];
  const uint32_t rho_base = k.paper[atlases];
  const uint32_t inv_base = k.paper[atlases + 1u];
  const TableBlend tb = table_blend(k, s.rotation);
  vec3 sum(0.0f);
  for (uint32_t t = 0; t < leaves; ++t) {
    float v = 0.0f;
    for (int i = 0; i < tx.count; ++i) {
      const vec2 pair = glm::unpackHalf2x16(k.paper[v_base + tx.item[i] * (leaves / 2u) + t / 2u]);
      v = v + ((t & 1u) == 0u ? pair.x : pair.y) * tx.weight[i];
    }
    vec3 h(0.0f);
    for (int j = 0; j < rb.count; ++j)
      h = h + rb.weight[j] * gpu::uintBitsToFloat(k.paper[rho_base + rb.item[j] * leaves + t]);
    const vec3 l = table_value(k, tb, 3u * t);
    sum = sum + l * (v * h * gpu::uintBitsToFloat(k.paper[inv_base + t]));
  }
  return sum;
}
}  // namespace trillium::cpu
