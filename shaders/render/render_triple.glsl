// The shading integrals of one sample, mirrored line by line by runtime/cpu/shading_kernel.cpp:
//
//   trillium_shade_wavelet  the sparse triple product of ../shared/DESIGN.md section 3 fused over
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
// product of their means (0: none); runtime/cpu/shading_kernel.cpp's mean_product_spans().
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

// V's mean as the sum reads it: V's, or in occlusion form O's = 1 - V's.
float trillium_occluded(bool occlusion, float v) { return occlusion ? 1.0 - v : v; }

struct TrilliumRhoCursor {
  uint pos, end_, first, coeffs, roots;
  vec3 weight;
};

#if TRILLIUM_RENDER_MODE != TRILLIUM_MODE_PAPER
vec3 trillium_shade_wavelet(TrilliumSurface s, TrilliumTexels tx, TrilliumRho rb) {
  const bool table = TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_TABLE;
  g_trillium_rotation = s.rotation;
  TrilliumCursor vc[TRILLIUM_MAX_TEXELS];
  vec2 vs[TRILLIUM_MAX_TEXELS];
  for (int i = 0; i < tx.count; ++i) {
    vs[i] = trillium_set_scales(TRILLIUM_SET_V, tx.item[i]);
    trillium_v_cursor_init(tx.item[i], vc[i]);
  }
  TrilliumRhoCursor rc[TRILLIUM_MAX_RHO_STREAMS];
  for (int j = 0; j < rb.count; ++j) {
    RhoItemRecord rec = trillium_rho_item_record(records[frame.records_b.rho_items + rb.item[j]]);
    rc[j].roots = rec.roots;
    rc[j].first = rec.first_entry;
    rc[j].pos = rec.first_entry;
    rc[j].end_ = rec.first_entry + rec.entry_count;
    rc[j].coeffs = rec.coefficients;
    rc[j].weight = rb.weight[j];
  }
  TrilliumTableBlend tb;
  tb.count = 0;
  if (table) tb = trillium_table_blend(s.rotation);
  // Occlusion form (every lobe Lambert or analytic, and a prefiltered map to take the exact
  // unoccluded light from): the sample receives what its lobes receive unoccluded (Lambert: the
  // irradiance; the others: render_glossy.glsl) minus the triple product of L, O = 1 - V and
  // rho, which is 0 wherever nothing occludes. Both wavelet modes use it: they differ only in
  // where L's coefficients come from.
  bool occlusion = frame.light.z > 0.0 && rb.analytic && rb.count > 0;
  vec3 unoccluded = vec3(0.0);
  // What the glossy lobes receive from each source, once: U adds them all, and in lookup mode
  // each source's leaf takes its own back where O occludes it.
  vec3 glossy_source[TRILLIUM_MAX_LIGHT_SOURCES];
  int sources = occlusion && rb.glossy > 0 ? min(int(light_sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES)
                                           : 0;
  if (occlusion) {
    unoccluded = rb.lambert_weight * (trillium_unoccluded_irradiance(s.rotation) * frame.light.z);
    vec3 wo = trillium_lobe_view(s.view);
    for (int i = 0; i < sources; ++i) glossy_source[i] = vec3(0.0);
    for (int g = 0; g < rb.glossy; ++g) {
      TrilliumLobeShape p = trillium_lobe_shape(rb.glossy_lobe[g]);
      vec3 u = trillium_lobe_remainder(s.rotation, p, wo, s.footprint);
      unoccluded = unoccluded + rb.glossy_weight[g] * (u * frame.light.z);
      for (int i = 0; i < sources; ++i) {
        glossy_source[i] = glossy_source[i] +
                           rb.glossy_weight[g] * trillium_lobe_from_source(p, s.rotation, wo,
                                                                           light_sources[1 + 2 * i],
                                                                           light_sources[2 + 2 * i].xyz,
                                                                           s.footprint);
      }
    }
    for (int i = 0; i < sources; ++i) unoccluded = unoccluded + glossy_source[i] * frame.light.z;
    // Without a V coefficient and with every root's mean 1, O is 0 everywhere.
    bool any = false;
    for (int i = 0; i < tx.count; ++i) any = any || trillium_cursor_head(vc[i]) != TRILLIUM_END_OF_LIST;
    for (uint r = 0u; r < 20u && !any; ++r) {
      float g = 0.0;
      for (int i = 0; i < tx.count; ++i) {
        g = g + trillium_set_root(TRILLIUM_SET_V, tx.item[i], r, vs[i].x) * tx.weight[i];
      }
      any = abs(1.0 - g * trillium_basis_roots[r].inv_sqrt_area) > TRILLIUM_OCCLUSION_EPSILON;
    }
    if (!any) return unoccluded;
  }
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  vec3 root_lm[20];
  trillium_root_light_means(root_lm);
  TrilliumSourceLeaves src;
  trillium_locate_sources(s.rotation, src);
#endif
  vec3 sum = vec3(0.0);
  for (uint r = 0u; r < 20u; ++r) {
    float g = 0.0;
    for (int i = 0; i < tx.count; ++i) {
      g = g + trillium_set_root(TRILLIUM_SET_V, tx.item[i], r, vs[i].x) * tx.weight[i];
    }
    vec3 h = vec3(0.0);
    for (int j = 0; j < rb.count; ++j) h = h + rc[j].weight * trillium_word_float(rc[j].roots + r);
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    if (table) {
      sum = sum + trillium_table_value(tb, 3u * r) * (trillium_occluded(occlusion, g * inv) * h);
    } else {
      vec4 ca = trillium_basis_roots[r].centre_area;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
      sum = sum + root_lm[r] * (ca.w * trillium_occluded(occlusion, g * inv) * (h * inv));
#endif
    }
  }
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  // Each source leaf starts from V's and rho's root means (the traversal adds their detail).
  for (int u = 0; u < src.count; ++u) {
    uint r = src.root[u];
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    float g = 0.0;
    for (int i = 0; i < tx.count; ++i) {
      g = g + trillium_set_root(TRILLIUM_SET_V, tx.item[i], r, vs[i].x) * tx.weight[i];
    }
    vec3 h = vec3(0.0);
    for (int j = 0; j < rb.count; ++j) h = h + rc[j].weight * trillium_word_float(rc[j].roots + r);
    src.v[u] = g * inv;
    src.h[u] = h * inv;
  }
#endif
  TrilliumFusedEntry st[TRILLIUM_TRAVERSAL_STACK];
  int top = 0;
  uint root_span = trillium_basis_info.wavelet_root_span;
  // Lookup mode only: its L there is the split's remainder, whose contrast the split caps (the
  // sources, evaluated at their leaves, hold the rest). A table's L keeps a sun's peak.
  uint mean_spans = table ? 0u : trillium_mean_product_spans(trillium_basis_info.level);
  uint rho_nodes = frame.words_a.rho_nodes;
  for (;;) {
    uint id = TRILLIUM_END_OF_LIST;
    for (int i = 0; i < tx.count; ++i) id = min(id, trillium_cursor_head(vc[i]));
    for (int j = 0; j < rb.count; ++j) {
      if (rc[j].pos < rc[j].end_) id = min(id, words[rho_nodes + rc[j].pos]);
    }
    if (id == TRILLIUM_END_OF_LIST) break;
    vec3 G = vec3(0.0);
    bool v_listed = false;
    for (int i = 0; i < tx.count; ++i) {
      vec3 c;
      if (trillium_cursor_take(TRILLIUM_SET_V, vc[i], id, vs[i].y, c)) {
        G = G + c * tx.weight[i];
        v_listed = true;
      }
    }
    vec3 H0 = vec3(0.0), H1 = vec3(0.0), H2 = vec3(0.0);
    for (int j = 0; j < rb.count; ++j) {
      if (rc[j].pos >= rc[j].end_ || words[rho_nodes + rc[j].pos] != id) continue;
      uint c = rc[j].coeffs + 3u * (rc[j].pos - rc[j].first);
      H0 = H0 + rc[j].weight * trillium_word_float(c);
      H1 = H1 + rc[j].weight * trillium_word_float(c + 1u);
      H2 = H2 + rc[j].weight * trillium_word_float(c + 2u);
      rc[j].pos += 1u;
    }
    while (top > 0 && !(id - st[top - 1].id < 4u * st[top - 1].span + 1u)) --top;
    float gm;
    vec3 hm;
    if (top == 0) {
      uint r = id / root_span;
      float inv = trillium_basis_roots[r].inv_sqrt_area;
      float g = 0.0;
      for (int i = 0; i < tx.count; ++i) {
        g = g + trillium_set_root(TRILLIUM_SET_V, tx.item[i], r, vs[i].x) * tx.weight[i];
      }
      vec3 h = vec3(0.0);
      for (int j = 0; j < rb.count; ++j) h = h + rc[j].weight * trillium_word_float(rc[j].roots + r);
      gm = g * inv;
      hm = h * inv;
    } else {
      int a = top - 1;
      uint c = (id - st[a].id - 1u) / st[a].span;
      vec4 p = trillium_haar_nodes[st[a].id].psi[c];
      gm = st[a].gm + st[a].g.x * p.x + st[a].g.y * p.y + st[a].g.z * p.z;
      hm = st[a].hm + st[a].h0 * p.x + st[a].h1 * p.y + st[a].h2 * p.z;
    }
    uint span = trillium_haar_nodes[id].child_span;
    if (occlusion && !v_listed &&
        (abs(1.0 - gm) <= TRILLIUM_OCCLUSION_EPSILON || span < mean_spans)) {
      // Unless V has a coefficient below, O is gm over the subtree: with gm 0 it adds nothing,
      // and deep enough (TRILLIUM_MEAN_PRODUCT_DEPTH) it adds O L rho from the means alone.
      uint last = id + 4u * span;
      bool below = false;
      for (int i = 0; i < tx.count; ++i) below = below || trillium_cursor_head(vc[i]) <= last;
      if (!below) {
        for (int j = 0; j < rb.count; ++j) {
          while (rc[j].pos < rc[j].end_ && words[rho_nodes + rc[j].pos] <= last) rc[j].pos += 1u;
        }
        continue;
      }
    }
    vec3 F0, F1, F2, lm = vec3(0.0);
    // L's mean on the node: the root's, or the nearest listed ancestor's child mean, then down
    // through the unlisted nodes between (table: with their coefficients; lookup: each a
    // mass-conserving split of its mean).
    uint at;
    if (top == 0) {
      uint r = id / root_span;
      at = r * root_span;
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
      lm = root_lm[r];
#else
      lm = trillium_table_value(tb, 3u * r) * trillium_basis_roots[r].inv_sqrt_area;
#endif
    } else {
      int a = top - 1;
      uint c = (id - st[a].id - 1u) / st[a].span;
      vec4 p = trillium_haar_nodes[st[a].id].psi[c];
      lm = st[a].lm + st[a].f0 * p.x + st[a].f1 * p.y + st[a].f2 * p.z;
      at = st[a].id + 1u + c * st[a].span;
    }
    if (table) {
      trillium_table_coeffs(tb, id, F0, F1, F2);
      while (at != id) {
        uint ns = trillium_haar_nodes[at].child_span;
        uint c = (id - at - 1u) / ns;
        vec3 a0, a1, a2;
        trillium_table_coeffs(tb, at, a0, a1, a2);
        vec4 p = trillium_haar_nodes[at].psi[c];
        lm = lm + a0 * p.x + a1 * p.y + a2 * p.z;
        at = at + 1u + c * ns;
      }
    } else {
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
      vec3 d0, d1, d2;
      while (at != id) {
        uint ns = trillium_haar_nodes[at].child_span;
        uint c = (id - at - 1u) / ns;
        vec3 picked;
        trillium_node_light(at, lm, c, d0, d1, d2, picked);
        lm = picked;
        at = at + 1u + c * ns;
      }
      vec3 unused;
      trillium_node_light(id, lm, 0u, F0, F1, F2, unused);
      // The sources' leaves below this node take its V and rho detail on their child.
      for (int u = 0; u < src.count; ++u) {
        uint rel = src.node[u] - id;
        if (!(rel < 4u * span + 1u)) continue;
        uint c = rel == 0u ? src.child[u] : (rel - 1u) / span;
        vec4 p = trillium_haar_nodes[id].psi[c];
        src.v[u] = src.v[u] + (G.x * p.x + G.y * p.y + G.z * p.z);
        src.h[u] = src.h[u] + H0 * p.x + H1 * p.y + H2 * p.z;
      }
#endif
    }
    sum = sum + trillium_node_term_rgb(id, F0, F1, F2, lm, occlusion ? -G : G,
                                       trillium_occluded(occlusion, gm), H0, H1, H2, hm);
    if (top < TRILLIUM_TRAVERSAL_STACK) {
      st[top].id = id;
      st[top].span = span;
      st[top].g = G;
      st[top].gm = gm;
      st[top].h0 = H0;
      st[top].h1 = H1;
      st[top].h2 = H2;
      st[top].hm = hm;
      st[top].f0 = F0;
      st[top].f1 = F1;
      st[top].f2 = F2;
      st[top].lm = lm;
      ++top;
    }
  }
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_WAVELET_LOOKUP
  // A source is a point: rho is exact there in occlusion form (the Lambert cosine that E(n) used,
  // and each other lobe at its own direction, as U used them), else rho's leaf mean.
  vec3 exact[TRILLIUM_MAX_LIGHT_SOURCES];
  for (int u = 0; u < src.count; ++u) exact[u] = rb.lambert_weight * src.lambert[u];
  for (int i = 0; i < sources; ++i) exact[src.leaf[i]] = exact[src.leaf[i]] + glossy_source[i];
  for (int u = 0; u < src.count; ++u) {
    vec3 received = occlusion ? exact[u] : src.power[u] * src.h[u];
    sum = sum + received * trillium_occluded(occlusion, src.v[u]);
  }
#endif
  return occlusion ? unoccluded - sum : sum;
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
