// The shading integrals of one sample, mirrored line by line by runtime/cpu/triple_kernel.cpp:
//
//   trillium_shade_wavelet  the sparse triple product of docs/design.md §3 fused over
//                           the sample's blends: V = sum_i w_i V_texel_i (up to 4 texels, scalar
//                           weights) and rho = sum_j c_j rho_slice_j (RGB weights), merged from
//                           their sorted node lists in one depth-first pass, with L from the
//                           split light of render_light.glsl (TRILLIUM_RENDER_MODE ==
//                           TRILLIUM_MODE_WAVELET_LOOKUP: the remainder's mass-conserving taps at
//                           each visited node, plus power x V x rho at each compact source's leaf)
//                           or from the blended table entries (_WAVELET_TABLE). Since B is linear
//                           in V and rho, this is sum_ij w_i c_j B(L, V_i, rho_j), computed once.
//   trillium_shade_paper    sum over the level-p leaves of L_t V_t rho_t / sqrt(a_t).
//
// Define TRILLIUM_RENDER_MODE and TRILLIUM_SPARSE_BANDS (V's band count) before including.
#ifndef TRILLIUM_RENDER_TRIPLE_GLSL
#define TRILLIUM_RENDER_TRIPLE_GLSL

#include "render_rotation.glsl"
#include "render_surface.glsl"

layout(binding = TRILLIUM_UNIT_ENVIRONMENT) uniform sampler2D u_environment;
layout(std430, binding = TRILLIUM_RENDER_BINDING_PAPER) readonly restrict buffer TrilliumPaper {
  uint paper[];
};

mat3 g_trillium_rotation = mat3(1.0);
// The shared light at g_trillium_rotation (render_light.glsl trillium_shared_light_at), or -1.
int g_trillium_shared = -1;

vec3 trillium_rotate(mat3 r, vec3 c) { return r[0] * c.x + r[1] * c.y + r[2] * c.z; }

#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
#define TRILLIUM_TRIPLE_LOOKUP
// triple_product.glsl's generic lookup form (not called by the renderer, which uses
// render_light.glsl's exact split light).
vec3 trillium_light_mean(uint tree_node, vec4 centre_area) {
  return trillium_octa_mean(u_environment, trillium_rotate(g_trillium_rotation, centre_area.xyz),
                            centre_area.w);
}
#endif
#include "triple_product.glsl"
// The occlusion form's unoccluded irradiance (both wavelet modes; included unconditionally, as
// the shader library includes a file once, where it first appears).
#include "render_irradiance.glsl"
#include "render_glossy.glsl"
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
#include "render_light.glsl"

// trillium_node_light at the pass's rotation, read from the shared light where there is one.
void trillium_pass_node_light(uint w, vec3 mean, uint pick, out vec3 f0, out vec3 f1,
                              out vec3 f2, out vec3 picked) {
  if (g_trillium_shared >= 0) {
    trillium_shared_node_light(g_trillium_shared, w, pick, f0, f1, f2, picked);
  } else {
    trillium_node_light(w, mean, pick, f0, f1, f2, picked);
  }
}
#endif

struct TrilliumTableBlend {
  int count;
  uint base[TRILLIUM_MAX_ROTATION_SAMPLES];
  float weight[TRILLIUM_MAX_ROTATION_SAMPLES];
};

TrilliumTableBlend trillium_table_blend(mat3 r) {
  TrilliumRotationBlend rb;
  trillium_rotation_lookup(r, frame.mode.table_interpolate != 0u, rb);
  TrilliumTableBlend t;
  t.count = 0;
  for (int i = 0; i < rb.count; ++i) {
    if (rb.weight[i] == 0.0) continue;
    t.base[t.count] = frame.table_layout.base + rb.sample_[i] * frame.table_layout.stride;
    t.weight[t.count] = rb.weight[i];
    t.count += 1;
  }
  return t;
}

vec3 trillium_table_value(TrilliumTableBlend t, uint offset) {
  vec3 s = vec3(0.0);
  for (int e = 0; e < t.count; ++e) s = s + trillium_light_vec3(t.base[e] + offset) * t.weight[e];
  return s;
}

// A wavelet node's three coefficients (RGB each) from the blended entries.
void trillium_table_coeffs(TrilliumTableBlend t, uint node, out vec3 c0, out vec3 c1, out vec3 c2) {
  c0 = vec3(0.0);
  c1 = vec3(0.0);
  c2 = vec3(0.0);
  for (int e = 0; e < t.count; ++e) {
    uint f = t.base[e] + 60u + 9u * node;
    c0 = c0 + trillium_light_vec3(f) * t.weight[e];
    c1 = c1 + trillium_light_vec3(f + 3u) * t.weight[e];
    c2 = c2 + trillium_light_vec3(f + 6u) * t.weight[e];
  }
}

// V's cursor: sparse_set.glsl's, limited to frame.budget.band_limit bands and, with a cap, to the
// item's first frame.budget.node_cap nodes in band order.
void trillium_v_cursor_init(uint item, out TrilliumCursor c) {
  trillium_cursor_init_budget(TRILLIUM_SET_V, item, frame.budget.band_limit, frame.budget.node_cap,
                              c);
}

vec3 trillium_node_term_rgb(uint node, vec3 f0, vec3 f1, vec3 f2, vec3 fm, vec3 g, float gm, vec3 h0,
                            vec3 h1, vec3 h2, vec3 hm) {
  vec3 s = f0 * (g.x * hm + h0 * gm) + f1 * (g.y * hm + h1 * gm) + f2 * (g.z * hm + h2 * gm) +
           fm * (g.x * h0 + g.y * h1 + g.z * h2);
  vec4 ta = trillium_haar_nodes[node].t_a;
  vec4 tb = trillium_haar_nodes[node].t_b;
  float t122 = trillium_haar_nodes[node].t_122;
  float t222 = trillium_haar_nodes[node].t_222;
  vec3 col[9] = vec3[9](vec3(ta.x, ta.y, ta.z), vec3(ta.y, ta.w, tb.x), vec3(ta.z, tb.x, tb.y),
                        vec3(ta.y, ta.w, tb.x), vec3(ta.w, tb.z, tb.w), vec3(tb.x, tb.w, t122),
                        vec3(ta.z, tb.x, tb.y), vec3(tb.x, tb.w, t122), vec3(tb.y, t122, t222));
  vec3 hk[3] = vec3[3](h0, h1, h2);
  float gv[3] = float[3](g.x, g.y, g.z);
  for (int m = 0; m < 3; ++m) {
    for (int q = 0; q < 3; ++q) {
      vec3 gh = gv[m] * hk[q];
      if (gh == vec3(0.0)) continue;
      vec3 c = col[3 * m + q];
      s = s + (f0 * c.x + f1 * c.y + f2 * c.z) * gh;
    }
  }
  return s;
}

// One more than the largest child span whose V-constant subtrees the occlusion form takes as the
// product of their means (0: none); runtime/cpu/triple_kernel.cpp's mean_product_spans().
uint trillium_mean_product_spans(uint level) {
  uint d = max(TRILLIUM_MEAN_PRODUCT_DEPTH, level >= 2u ? level - 2u : 0u);
  if (d + 1u > level) return 0u;
  return ((1u << (2u * (level - 1u - d))) - 1u) / 3u + 1u;
}

struct TrilliumFusedEntry {
  uint id, span;
  vec3 g;
  float gm;
  vec3 h0, h1, h2, hm;
  vec3 f0, f1, f2, lm;
};

struct TrilliumRhoCursor {
  uint pos, end_, first, coeffs, roots;
  vec3 weight;
};

#if TRILLIUM_RENDER_MODE != TRILLIUM_MODE_PAPER
// The fused traversal of one sample (trillium_shade_wavelet) in steps, those of
// runtime/cpu/triple_kernel.cpp.

// L from the blended table entries, else the lookup mode's split light.
const bool trillium_table_mode = TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_TABLE;

// What the traversal of one sample reads and advances (triple_kernel.cpp WaveletPass), in one
// global: GLSL has no references, and passing its arrays to every step would copy them in and
// out.
struct TrilliumWaveletPass {
  TrilliumTexels tx;
  TrilliumRho rb;
  bool occlusion;  // the sum is the occlusion form's O L rho (see trillium_shade_wavelet)
  // The sorted streams the traversal merges: V per texel, rho per slice.
  TrilliumCursor vc[TRILLIUM_MAX_TEXELS];
  vec2 vs[TRILLIUM_MAX_TEXELS];
  TrilliumRhoCursor rc[TRILLIUM_MAX_RHO_STREAMS];
  // L: the table entries, or the split light's root means and its sources' leaves.
  TrilliumTableBlend tb;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  vec3 root_lm[20];
  TrilliumSourceLeaves src;
#endif
  // What the glossy lobes receive from each of the first `sources` sources (occlusion form).
  int sources;
  vec3 glossy_source[TRILLIUM_MAX_LIGHT_SOURCES];
  TrilliumFootprintFrames frames;  // a minified normal map's frames (unoccluded_light)
  float seen;  // the share of the footprint's facets the camera sees (triple_kernel.cpp)
  // The listed ancestors of the current node, nearest last.
  TrilliumFusedEntry st[TRILLIUM_TRAVERSAL_STACK];
  int top;
};
TrilliumWaveletPass g_trillium_pass;

// V's cursors per texel and rho's per slice, at their first entries.
void trillium_open_streams() {
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    g_trillium_pass.vs[i] = trillium_set_scales(TRILLIUM_SET_V, g_trillium_pass.tx.item[i]);
    trillium_v_cursor_init(g_trillium_pass.tx.item[i], g_trillium_pass.vc[i]);
  }
  for (int j = 0; j < g_trillium_pass.rb.count; ++j) {
    RhoItemRecord rec =
        trillium_rho_item_record(records[frame.records_b.rho_items + g_trillium_pass.rb.item[j]]);
    g_trillium_pass.rc[j].roots = rec.roots;
    g_trillium_pass.rc[j].first = rec.first_entry;
    g_trillium_pass.rc[j].pos = rec.first_entry;
    g_trillium_pass.rc[j].end_ = rec.first_entry + rec.entry_count;
    g_trillium_pass.rc[j].coeffs = rec.coefficients;
    g_trillium_pass.rc[j].weight = g_trillium_pass.rb.weight[j];
  }
}

// The blend's V and rho scaling coefficients on root r.
float trillium_v_root(uint r) {
  float g = 0.0;
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    g = g + trillium_set_root(TRILLIUM_SET_V, g_trillium_pass.tx.item[i], r,
                              g_trillium_pass.vs[i].x) * g_trillium_pass.tx.weight[i];
  }
  return g;
}
vec3 trillium_rho_root(uint r) {
  vec3 h = vec3(0.0);
  for (int j = 0; j < g_trillium_pass.rb.count; ++j) {
    h = h + g_trillium_pass.rc[j].weight * trillium_word_float(g_trillium_pass.rc[j].roots + r);
  }
  return h;
}

// V's mean as the sum reads it: V's, or in occlusion form O's = 1 - V's.
float trillium_occluded(float v) { return g_trillium_pass.occlusion ? 1.0 - v : v; }

// What the sample's lobes receive unoccluded in one turned frame, times `share`, in the surface
// factor's units; adds to glossy_source what the glossy lobes receive from each source, times
// `share` (triple_kernel.cpp unoccluded_in_frame).
vec3 trillium_unoccluded_in_frame(TrilliumSurface s, mat3 rotation, vec3 view, vec3 horizon,
                                  float share) {
  float irradiance_factor = frame.light.z;
  vec3 unoccluded = g_trillium_pass.rb.lambert_weight *
                    (trillium_unoccluded_irradiance(rotation) * (irradiance_factor * share));
  vec3 wo = trillium_lobe_view(view);
  for (int g = 0; g < g_trillium_pass.rb.glossy; ++g) {
    TrilliumLobeShape shape = trillium_lobe_shape(g_trillium_pass.rb.glossy_lobe[g]);
    vec3 u = trillium_lobe_remainder(rotation, shape, wo, s.footprint, horizon);
    unoccluded = unoccluded + g_trillium_pass.rb.glossy_weight[g] * (u * (irradiance_factor * share));
    for (int i = 0; i < g_trillium_pass.sources; ++i) {
      g_trillium_pass.glossy_source[i] =
          g_trillium_pass.glossy_source[i] +
          g_trillium_pass.rb.glossy_weight[g] *
              (trillium_lobe_from_source(shape, rotation, wo, light_sources[1 + 2 * i],
                                         light_sources[2 + 2 * i].xyz, s.footprint, horizon) *
               share);
    }
  }
  return unoccluded;
}

// What the sample's lobes receive unoccluded, and in glossy_source what the glossy lobes receive
// from each source: in the sample's frame, or the mean over its footprint's frames where a normal
// map is minified (triple_kernel.cpp unoccluded_light).
vec3 trillium_unoccluded_light(TrilliumSurface s) {
  for (int i = 0; i < g_trillium_pass.sources; ++i) g_trillium_pass.glossy_source[i] = vec3(0.0);
  vec3 unoccluded = vec3(0.0);
  if (g_trillium_pass.frames.count == 0) {
    unoccluded = trillium_unoccluded_in_frame(s, s.rotation, s.view, s.visibility_normal, 1.0);
  } else {
    float share = 1.0 / float(g_trillium_pass.frames.count);
    g_trillium_pass.seen = 0.0;
    for (int j = 0; j < g_trillium_pass.frames.count; ++j) {
      // A frame turned away from the camera is a facet it cannot see: it adds nothing (the cut
      // ramps over the views that lobe_view lifts; triple_kernel.cpp).
      float seen = clamp(g_trillium_pass.frames.view[j].z / TRILLIUM_MIN_VIEW_COS, 0.0, 1.0);
      if (seen == 0.0) continue;
      g_trillium_pass.seen = g_trillium_pass.seen + share * seen;
      unoccluded = unoccluded + trillium_unoccluded_in_frame(s, g_trillium_pass.frames.rotation[j],
                                                             g_trillium_pass.frames.view[j],
                                                             g_trillium_pass.frames.horizon[j],
                                                             share * seen);
    }
  }
  float irradiance_factor = frame.light.z;
  for (int i = 0; i < g_trillium_pass.sources; ++i) {
    unoccluded = unoccluded + g_trillium_pass.glossy_source[i] * irradiance_factor;
  }
  return unoccluded;
}

// Whether O = 1 - V is anywhere nonzero: V has a coefficient, or a root's mean is not 1.
bool trillium_occludes() {
  bool any = false;
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    any = any || trillium_cursor_head(g_trillium_pass.vc[i]) != TRILLIUM_END_OF_LIST;
  }
  for (uint r = 0u; r < 20u && !any; ++r) {
    any = abs(1.0 - trillium_v_root(r) * trillium_basis_roots[r].inv_sqrt_area) >
          TRILLIUM_OCCLUSION_EPSILON;
  }
  return any;
}

// L at the triple product's rotation (g_trillium_rotation): the blended table entries, or the
// split light's root means and the leaves holding its compact sources.
void trillium_locate_light(TrilliumSurface s) {
  g_trillium_pass.tb.count = 0;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_TABLE
  g_trillium_pass.tb = trillium_table_blend(g_trillium_rotation);
#else
  g_trillium_shared = trillium_shared_light_at(g_trillium_rotation);
  if (g_trillium_shared >= 0) {
    trillium_shared_root_means(g_trillium_shared, g_trillium_pass.root_lm);
  } else {
    trillium_root_light_means(g_trillium_pass.root_lm);
  }
  trillium_locate_sources(g_trillium_rotation, s.rotation, g_trillium_pass.src);
#endif
}

// The 20 roots' terms: L's, V's (or O's) and rho's means times the root's area.
void trillium_add_root_terms(inout vec3 sum) {
  for (uint r = 0u; r < 20u; ++r) {
    float g = trillium_v_root(r);
    vec3 h = trillium_rho_root(r);
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    if (trillium_table_mode) {
      vec3 l = trillium_table_value(g_trillium_pass.tb, 3u * r);
      sum = sum + l * (trillium_occluded(g * inv) * h);
    } else {
      vec4 ca = trillium_basis_roots[r].centre_area;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
      sum = sum + g_trillium_pass.root_lm[r] * (ca.w * trillium_occluded(g * inv) * (h * inv));
#endif
    }
  }
}

#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
// Each source leaf starts from V's and rho's root means (the traversal adds their detail).
void trillium_seed_source_leaves() {
  for (int u = 0; u < g_trillium_pass.src.count; ++u) {
    uint r = g_trillium_pass.src.root[u];
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    g_trillium_pass.src.v[u] = trillium_v_root(r) * inv;
    g_trillium_pass.src.h[u] = trillium_rho_root(r) * inv;
  }
}
#endif

// The smallest node id either stream still lists (TRILLIUM_END_OF_LIST: both are exhausted).
uint trillium_next_node() {
  uint rho_nodes = frame.words_a.rho_nodes;
  uint id = TRILLIUM_END_OF_LIST;
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    id = min(id, trillium_cursor_head(g_trillium_pass.vc[i]));
  }
  for (int j = 0; j < g_trillium_pass.rb.count; ++j) {
    if (g_trillium_pass.rc[j].pos < g_trillium_pass.rc[j].end_) {
      id = min(id, words[rho_nodes + g_trillium_pass.rc[j].pos]);
    }
  }
  return id;
}

// V's blended coefficients on node id, advancing the cursors that list it; `listed` when one
// does.
vec3 trillium_take_v_detail(uint id, out bool listed) {
  vec3 G = vec3(0.0);
  listed = false;
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    vec3 c;
    if (trillium_cursor_take(TRILLIUM_SET_V, g_trillium_pass.vc[i], id, g_trillium_pass.vs[i].y,
                             c)) {
      G = G + c * g_trillium_pass.tx.weight[i];
      listed = true;
    }
  }
  return G;
}

// rho's blended coefficients on node id, advancing the cursors that list it.
void trillium_take_rho_detail(uint id, out vec3 h0, out vec3 h1, out vec3 h2) {
  uint rho_nodes = frame.words_a.rho_nodes;
  h0 = vec3(0.0);
  h1 = vec3(0.0);
  h2 = vec3(0.0);
  for (int j = 0; j < g_trillium_pass.rb.count; ++j) {
    if (g_trillium_pass.rc[j].pos >= g_trillium_pass.rc[j].end_ ||
        words[rho_nodes + g_trillium_pass.rc[j].pos] != id) {
      continue;
    }
    uint at = g_trillium_pass.rc[j].coeffs +
              3u * (g_trillium_pass.rc[j].pos - g_trillium_pass.rc[j].first);
    vec3 weight = g_trillium_pass.rc[j].weight;
    h0 = h0 + weight * trillium_word_float(at);
    h1 = h1 + weight * trillium_word_float(at + 1u);
    h2 = h2 + weight * trillium_word_float(at + 2u);
    g_trillium_pass.rc[j].pos += 1u;
  }
}

// Pops the stack down to node id's nearest listed ancestor.
void trillium_pop_to_ancestor(uint id) {
  while (g_trillium_pass.top > 0 &&
         !(id - g_trillium_pass.st[g_trillium_pass.top - 1].id <
           4u * g_trillium_pass.st[g_trillium_pass.top - 1].span + 1u)) {
    --g_trillium_pass.top;
  }
}

// V's and rho's means on node id: its root's, or its nearest listed ancestor's child mean.
void trillium_node_means(uint id, out float gm, out vec3 hm) {
  if (g_trillium_pass.top == 0) {
    uint r = id / trillium_basis_info.wavelet_root_span;
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    gm = trillium_v_root(r) * inv;
    hm = trillium_rho_root(r) * inv;
  } else {
    int a = g_trillium_pass.top - 1;
    uint c = (id - g_trillium_pass.st[a].id - 1u) / g_trillium_pass.st[a].span;
    vec4 psi = trillium_haar_nodes[g_trillium_pass.st[a].id].psi[c];
    gm = g_trillium_pass.st[a].gm + g_trillium_pass.st[a].g.x * psi.x +
         g_trillium_pass.st[a].g.y * psi.y + g_trillium_pass.st[a].g.z * psi.z;
    hm = g_trillium_pass.st[a].hm + g_trillium_pass.st[a].h0 * psi.x +
         g_trillium_pass.st[a].h1 * psi.y + g_trillium_pass.st[a].h2 * psi.z;
  }
}

// In occlusion form, node id's subtree adds nothing beyond its ancestors' terms when V lists
// nothing in it and O is gm throughout: with gm 0 it adds nothing, and deep enough (span below
// mean_spans, TRILLIUM_MEAN_PRODUCT_DEPTH) it adds O L rho from the means alone. Then rho's
// entries in it are skipped and this returns true.
bool trillium_skip_subtree(uint id, uint span, bool v_listed, float gm, uint mean_spans) {
  if (!(g_trillium_pass.occlusion && !v_listed &&
        (abs(1.0 - gm) <= TRILLIUM_OCCLUSION_EPSILON || span < mean_spans))) {
    return false;
  }
  uint last = id + 4u * span;
  bool below = false;
  for (int i = 0; i < g_trillium_pass.tx.count; ++i) {
    below = below || trillium_cursor_head(g_trillium_pass.vc[i]) <= last;
  }
  if (below) return false;
  uint rho_nodes = frame.words_a.rho_nodes;
  for (int j = 0; j < g_trillium_pass.rb.count; ++j) {
    while (g_trillium_pass.rc[j].pos < g_trillium_pass.rc[j].end_ &&
           words[rho_nodes + g_trillium_pass.rc[j].pos] <= last) {
      g_trillium_pass.rc[j].pos += 1u;
    }
  }
  return true;
}

// L's mean on node id and its coefficients f0..f2: the root's mean, or the nearest listed
// ancestor's child mean, then down through the unlisted nodes between (table: with their
// coefficients; lookup: each a mass-conserving split of its mean).
vec3 trillium_light_on_node(uint id, out vec3 f0, out vec3 f1, out vec3 f2) {
  uint root_span = trillium_basis_info.wavelet_root_span;
  vec3 lm = vec3(0.0);
  uint at;
  if (g_trillium_pass.top == 0) {
    uint r = id / root_span;
    at = r * root_span;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
    lm = g_trillium_pass.root_lm[r];
#else
    lm = trillium_table_value(g_trillium_pass.tb, 3u * r) * trillium_basis_roots[r].inv_sqrt_area;
#endif
  } else {
    int a = g_trillium_pass.top - 1;
    uint c = (id - g_trillium_pass.st[a].id - 1u) / g_trillium_pass.st[a].span;
    vec4 psi = trillium_haar_nodes[g_trillium_pass.st[a].id].psi[c];
    lm = g_trillium_pass.st[a].lm + g_trillium_pass.st[a].f0 * psi.x +
         g_trillium_pass.st[a].f1 * psi.y + g_trillium_pass.st[a].f2 * psi.z;
    at = g_trillium_pass.st[a].id + 1u + c * g_trillium_pass.st[a].span;
  }
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_TABLE
  trillium_table_coeffs(g_trillium_pass.tb, id, f0, f1, f2);
  while (at != id) {
    uint ns = trillium_haar_nodes[at].child_span;
    uint c = (id - at - 1u) / ns;
    vec3 a0, a1, a2;
    trillium_table_coeffs(g_trillium_pass.tb, at, a0, a1, a2);
    vec4 psi = trillium_haar_nodes[at].psi[c];
    lm = lm + a0 * psi.x + a1 * psi.y + a2 * psi.z;
    at = at + 1u + c * ns;
  }
#else
  vec3 d0, d1, d2;
  while (at != id) {
    uint ns = trillium_haar_nodes[at].child_span;
    uint c = (id - at - 1u) / ns;
    vec3 picked;
    trillium_pass_node_light(at, lm, c, d0, d1, d2, picked);
    lm = picked;
    at = at + 1u + c * ns;
  }
  vec3 unused;
  trillium_pass_node_light(id, lm, 0u, f0, f1, f2, unused);
#endif
  return lm;
}

#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
// The sources' leaves below node id take its V and rho detail on their child.
void trillium_add_source_detail(uint id, uint span, vec3 G, vec3 H0, vec3 H1, vec3 H2) {
  for (int u = 0; u < g_trillium_pass.src.count; ++u) {
    uint rel = g_trillium_pass.src.node[u] - id;
    if (!(rel < 4u * span + 1u)) continue;
    uint c = rel == 0u ? g_trillium_pass.src.child[u] : (rel - 1u) / span;
    vec4 psi = trillium_haar_nodes[id].psi[c];
    g_trillium_pass.src.v[u] =
        g_trillium_pass.src.v[u] + (G.x * psi.x + G.y * psi.y + G.z * psi.z);
    g_trillium_pass.src.h[u] = g_trillium_pass.src.h[u] + H0 * psi.x + H1 * psi.y + H2 * psi.z;
  }
}
#endif

// The terms of every node either stream lists, in one depth-first pass over their merged ids.
void trillium_add_node_terms(inout vec3 sum) {
  // Lookup mode only: its L there is the split's remainder, whose contrast the split caps (the
  // sources, evaluated at their leaves, hold the rest). A table's L keeps a sun's peak.
  uint mean_spans =
      trillium_table_mode ? 0u : trillium_mean_product_spans(trillium_basis_info.level);
  for (;;) {
    uint id = trillium_next_node();
    if (id == TRILLIUM_END_OF_LIST) break;
    bool v_listed;
    vec3 G = trillium_take_v_detail(id, v_listed);
    vec3 H0, H1, H2;
    trillium_take_rho_detail(id, H0, H1, H2);
    trillium_pop_to_ancestor(id);
    float gm;
    vec3 hm;
    trillium_node_means(id, gm, hm);
    uint span = trillium_haar_nodes[id].child_span;
    if (trillium_skip_subtree(id, span, v_listed, gm, mean_spans)) continue;
    vec3 F0, F1, F2;
    vec3 lm = trillium_light_on_node(id, F0, F1, F2);
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
    trillium_add_source_detail(id, span, G, H0, H1, H2);
#endif
    sum = sum + trillium_node_term_rgb(id, F0, F1, F2, lm, g_trillium_pass.occlusion ? -G : G,
                                       trillium_occluded(gm), H0, H1, H2, hm);
    if (g_trillium_pass.top < TRILLIUM_TRAVERSAL_STACK) {
      g_trillium_pass.st[g_trillium_pass.top++] =
          TrilliumFusedEntry(id, span, G, gm, H0, H1, H2, hm, F0, F1, F2, lm);
    }
  }
}

#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
// The compact sources' terms at their leaves. A source is a point: rho is exact there in
// occlusion form (the Lambert cosine that E(n) used, and each other lobe at its own direction,
// as U used them), else rho's leaf mean.
void trillium_add_source_terms(inout vec3 sum) {
  vec3 exact[TRILLIUM_MAX_LIGHT_SOURCES];
  for (int u = 0; u < g_trillium_pass.src.count; ++u) {
    exact[u] = g_trillium_pass.rb.lambert_weight * g_trillium_pass.src.lambert[u];
  }
  for (int i = 0; i < g_trillium_pass.sources; ++i) {
    int leaf = g_trillium_pass.src.leaf[i];
    exact[leaf] = exact[leaf] + g_trillium_pass.glossy_source[i];
  }
  for (int u = 0; u < g_trillium_pass.src.count; ++u) {
    vec3 received = g_trillium_pass.occlusion
                        ? exact[u]
                        : g_trillium_pass.src.power[u] * g_trillium_pass.src.h[u];
    sum = sum + received * trillium_occluded(g_trillium_pass.src.v[u]);
  }
}
#endif

vec3 trillium_shade_wavelet(TrilliumSurface s, TrilliumTexels tx, TrilliumRho rb) {
  // Occlusion form (every lobe Lambert or analytic, and a prefiltered map to take the exact
  // unoccluded light from): the sample receives what its lobes receive unoccluded minus the
  // triple product of L, O = 1 - V and rho, which is 0 wherever nothing occludes. Both wavelet
  // modes use it: they differ only in where L's coefficients come from.
  bool occlusion = frame.light.z > 0.0 && rb.analytic && rb.count > 0;
  // Under a normal map the triple product meets V in V's own frame (triple_kernel.cpp).
  bool in_visibility_frame = occlusion && s.normal_mapped;
  g_trillium_rotation = in_visibility_frame ? s.visibility_rotation : s.rotation;
  g_trillium_pass.tx = tx;
  g_trillium_pass.rb = in_visibility_frame ? trillium_rho_blend_at(s, s.visibility_view) : rb;
  g_trillium_pass.top = 0;
  trillium_open_streams();
  g_trillium_pass.occlusion = occlusion;
  g_trillium_pass.frames.count = 0;
  g_trillium_pass.seen = 1.0;
  if (in_visibility_frame && s.uv0_gradient != vec4(0.0))
    g_trillium_pass.frames = trillium_footprint_frames(s);
  g_trillium_pass.sources = g_trillium_pass.occlusion && rb.glossy > 0
                                ? min(int(light_sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES)
                                : 0;
  vec3 unoccluded = vec3(0.0);
  if (g_trillium_pass.occlusion) {
    unoccluded = trillium_unoccluded_light(s);
    if (!trillium_occludes()) return unoccluded;
  }
  trillium_locate_light(s);
  vec3 sum = vec3(0.0);
  trillium_add_root_terms(sum);
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  trillium_seed_source_leaves();
#endif
  trillium_add_node_terms(sum);
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  trillium_add_source_terms(sum);
#endif
  return g_trillium_pass.occlusion ? unoccluded - sum * g_trillium_pass.seen : sum;
}
#endif

#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_PAPER
vec3 trillium_shade_paper(TrilliumSurface s, TrilliumTexels tx, TrilliumRho rb) {
  uint atlases = frame.words_a.atlas_count;
  uint leaves = 20u << (2u * frame.budget.paper_level);
  uint v_base = paper[s.atlas];
  uint rho_base = paper[atlases];
  uint inv_base = paper[atlases + 1u];
  TrilliumTableBlend tb = trillium_table_blend(s.rotation);
  vec3 sum = vec3(0.0);
  for (uint t = 0u; t < leaves; ++t) {
    float v = 0.0;
    for (int i = 0; i < tx.count; ++i) {
      vec2 pair = unpackHalf2x16(paper[v_base + tx.item[i] * (leaves / 2u) + t / 2u]);
      v = v + ((t & 1u) == 0u ? pair.x : pair.y) * tx.weight[i];
    }
    vec3 h = vec3(0.0);
    for (int j = 0; j < rb.count; ++j) {
      h = h + rb.weight[j] * uintBitsToFloat(paper[rho_base + rb.item[j] * leaves + t]);
    }
    vec3 l = trillium_table_value(tb, 3u * t);
    sum = sum + l * (v * h * uintBitsToFloat(paper[inv_base + t]));
  }
  return sum;
}
#endif

#endif  // TRILLIUM_RENDER_TRIPLE_GLSL
