// The sparse triple products of tests/support/triple_product.h in GLSL: RGB lighting, scalar V
// (set TRILLIUM_SET_V) and rho (set TRILLIUM_SET_RHO), float. Same traversal as the CPU forms
// (merge of the two sorted lists, a stack of the listed ancestors, depth <= 7) and the same
// arithmetic order, term by term, so they agree to float rounding (drivers may still contract
// a * b + c into fma).
//
// Define before including, with the lighting callback each form calls:
//
//   TRILLIUM_TRIPLE_LOOKUP       vec3 trillium_light_mean(uint tree_node, vec4 centre_area)
//     the lighting's mean on a node of the depth-L tree; centre_area: the node's centre
//     direction (xyz, basis frame) and solid angle (w), for the per-pixel lookup strategy.
//     -> vec3 trillium_triple_sparse_lookup(uint v_item, uint rho_item)
//   TRILLIUM_TRIPLE_DENSE_LIGHT  vec3 trillium_light_coeff(uint index)
//     the lighting's dense coefficient vector (haar_basis.h layout: index r < 20 is root r's
//     scaling coefficient, 20 + 3 w + l wavelet w's coefficient l + 1).
//     -> vec3 trillium_triple_sparse_dense_light(uint v_item, uint rho_item)
//
// Buffers: the basis tables (TRILLIUM_BINDING_HAAR_NODES, _LOOKUP_NODES, _BASIS_ROOTS) built by
// runtime/gpu/basis_tables.h, and the two sets of sparse_set.glsl.
#ifndef TRILLIUM_TRIPLE_PRODUCT_GLSL
#define TRILLIUM_TRIPLE_PRODUCT_GLSL

#include "gpu_layout.h"
#include "sparse_set.glsl"

layout(std430, binding = TRILLIUM_BINDING_HAAR_NODES) readonly restrict buffer TrilliumHaarNodes {
  TrilliumHaarNode trillium_haar_nodes[];
};
layout(std430, binding = TRILLIUM_BINDING_BASIS_ROOTS) readonly restrict buffer TrilliumBasisRoots {
  TrilliumBasisInfo trillium_basis_info;
  TrilliumRootNode trillium_basis_roots[20];
};
#ifdef TRILLIUM_TRIPLE_LOOKUP
layout(std430, binding = TRILLIUM_BINDING_LOOKUP_NODES) readonly restrict buffer TrilliumLookupNodes {
  TrilliumLookupNode trillium_lookup_nodes[];
};
#endif

// Mean on child c given the parent's mean and wavelet coefficients (detail::push_down).
float trillium_push_down(uint node, uint c, float mean, vec3 coeff) {
  vec4 p = trillium_haar_nodes[node].psi[c];
  return mean + coeff.x * p.x + coeff.y * p.y + coeff.z * p.z;
}

vec3 trillium_push_down3(uint node, uint c, vec3 mean, vec3 f0, vec3 f1, vec3 f2) {
  vec4 p = trillium_haar_nodes[node].psi[c];
  return mean + f0 * p.x + f1 * p.y + f2 * p.z;
}

// sum_l (F_l G_l h + F_l H_l g + G_l H_l f) + sum_lmn T_lmn F_l G_m H_n (detail::node_term):
// F = (f0, f1, f2) RGB, fm its mean; G, H scalar triples with means gm, hm. The (m, k) loop
// runs in the CPU's order, T read from the 10 stored entries.
vec3 trillium_node_term(uint node, vec3 f0, vec3 f1, vec3 f2, vec3 fm, vec3 G, float gm, vec3 H,
                        float hm) {
  vec3 s = f0 * (G.x * hm + H.x * gm) + f1 * (G.y * hm + H.y * gm) + f2 * (G.z * hm + H.z * gm) +
           fm * (G.x * H.x + G.y * H.y + G.z * H.z);
  vec4 ta = trillium_haar_nodes[node].t_a;  // T000 T001 T002 T011
  vec4 tb = trillium_haar_nodes[node].t_b;  // T012 T022 T111 T112
  float t122 = trillium_haar_nodes[node].t_122;
  float t222 = trillium_haar_nodes[node].t_222;
  // Column (T_0mk, T_1mk, T_2mk) for each (m, k).
  vec3 c00 = vec3(ta.x, ta.y, ta.z);
  vec3 c01 = vec3(ta.y, ta.w, tb.x);
  vec3 c02 = vec3(ta.z, tb.x, tb.y);
  vec3 c11 = vec3(ta.w, tb.z, tb.w);
  vec3 c12 = vec3(tb.x, tb.w, t122);
  vec3 c22 = vec3(tb.y, t122, t222);
  // T is symmetric in (m, k); the terms in the order m, then k.
  vec3 c[3][3] = vec3[3][3](vec3[3](c00, c01, c02), vec3[3](c01, c11, c12), vec3[3](c02, c12, c22));
  for (int m = 0; m < 3; ++m) {
    for (int k = 0; k < 3; ++k) {
      float gh = G[m] * H[k];
      if (gh != 0.0) s = s + (f0 * c[m][k].x + f1 * c[m][k].y + f2 * c[m][k].z) * gh;
    }
  }
  return s;
}

// The traversal state shared by both forms: the listed ancestors of the current node, with V's
// and rho's coefficients (xyz) and means (w) on each.
struct TrilliumStack {
  uint id[TRILLIUM_TRAVERSAL_STACK];
  uint span[TRILLIUM_TRAVERSAL_STACK];
  vec4 g[TRILLIUM_TRAVERSAL_STACK];
  vec4 h[TRILLIUM_TRAVERSAL_STACK];
};

// Pops to the nearest listed ancestor of `id` and returns V's and rho's means on `id`.
void trillium_means(inout TrilliumStack st, inout int top, uint id, uint g_item, uint h_item,
                    vec2 gf, vec2 hf, out float gm, out float hm) {
  // Ancestors have smaller ids; `id` is in the subtree of a iff id - a < 4 span + 1.
  while (top > 0 && !(id - st.id[top - 1] < 4u * st.span[top - 1] + 1u)) --top;
  if (top == 0) {
    uint r = id / trillium_basis_info.wavelet_root_span;
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    gm = trillium_set_root(TRILLIUM_SET_V, g_item, r, gf.x) * inv;
    hm = trillium_set_root(TRILLIUM_SET_RHO, h_item, r, hf.x) * inv;
  } else {
    int a = top - 1;
    uint c = (id - st.id[a] - 1u) / st.span[a];
    gm = trillium_push_down(st.id[a], c, st.g[a].w, st.g[a].xyz);
    hm = trillium_push_down(st.id[a], c, st.h[a].w, st.h[a].xyz);
  }
}

// The walk both forms share: V's and rho's sparse lists read in id order (a tree's pre-order),
// with the listed ancestors of the current node on a stack.
struct TrilliumWalk {
  uint g_item, h_item;
  vec2 gf, hf;  // the sets' scales (trillium_set_scales)
  TrilliumCursor gc, hc;
  TrilliumStack st;
  int top;
};

TrilliumWalk trillium_walk_begin(uint g_item, uint h_item) {
  TrilliumWalk w;
  w.g_item = g_item;
  w.h_item = h_item;
  w.gf = trillium_set_scales(TRILLIUM_SET_V, g_item);
  w.hf = trillium_set_scales(TRILLIUM_SET_RHO, h_item);
  trillium_cursor_init(TRILLIUM_SET_V, g_item, w.gc);
  trillium_cursor_init(TRILLIUM_SET_RHO, h_item, w.hc);
  w.st.id[0] = 0u;  // entries are written before they are read; this keeps compilers quiet
  w.top = 0;
  return w;
}

// V's and rho's scaling coefficients on root r.
void trillium_walk_root(TrilliumWalk w, uint r, out float gr, out float hr) {
  gr = trillium_set_root(TRILLIUM_SET_V, w.g_item, r, w.gf.x);
  hr = trillium_set_root(TRILLIUM_SET_RHO, w.h_item, r, w.hf.x);
}

// The next node either function lists, with V's and rho's coefficients (G, H) and means (gm, hm)
// on it; false at the end.
bool trillium_next_node(inout TrilliumWalk w, out uint id, out vec3 G, out vec3 H, out float gm,
                        out float hm) {
  id = min(trillium_cursor_head(w.gc), trillium_cursor_head(w.hc));
  if (id == TRILLIUM_END_OF_LIST) return false;
  trillium_cursor_take(TRILLIUM_SET_V, w.gc, id, w.gf.y, G);
  trillium_cursor_take(TRILLIUM_SET_RHO, w.hc, id, w.hf.y, H);
  trillium_means(w.st, w.top, id, w.g_item, w.h_item, w.gf, w.hf, gm, hm);
  return true;
}

// Lists node `id` (child span `span`) as an ancestor of the nodes that follow it.
void trillium_walk_push(inout TrilliumWalk w, uint id, uint span, vec3 G, float gm, vec3 H,
                        float hm) {
  w.st.id[w.top] = id;
  w.st.span[w.top] = span;
  w.st.g[w.top] = vec4(G, gm);
  w.st.h[w.top] = vec4(H, hm);
  ++w.top;
}

#ifdef TRILLIUM_TRIPLE_LOOKUP
vec3 trillium_triple_sparse_lookup(uint g_item, uint h_item) {
  TrilliumWalk w = trillium_walk_begin(g_item, h_item);
  vec3 sum = vec3(0.0);
  for (uint r = 0u; r < 20u; ++r) {
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    vec4 ca = trillium_basis_roots[r].centre_area;
    float gr, hr;
    trillium_walk_root(w, r, gr, hr);
    sum = sum + trillium_light_mean(trillium_basis_roots[r].tree_node, ca) *
                    (ca.w * (gr * inv) * (hr * inv));
  }
  for (;;) {
    uint id;
    vec3 G, H;
    float gm, hm;
    if (!trillium_next_node(w, id, G, H, gm, hm)) break;
    uint tree_node = trillium_haar_nodes[id].tree_node;
    uint span = trillium_haar_nodes[id].child_span;
    uint tree_step = 4u * span + 1u;
    vec3 cm[4];
    vec3 lm = vec3(0.0);
    for (uint c = 0u; c < 4u; ++c) {
      cm[c] = trillium_light_mean(tree_node + 1u + c * tree_step, trillium_lookup_nodes[id].child[c]);
      lm = lm + cm[c] * trillium_haar_nodes[id].psi[c].w;
    }
    // L_l = sum_i psi[i][l] a_i m_i (analysis from the children's means).
    vec4 a = vec4(trillium_lookup_nodes[id].child[0].w, trillium_lookup_nodes[id].child[1].w,
                  trillium_lookup_nodes[id].child[2].w, trillium_lookup_nodes[id].child[3].w);
    vec4 p0 = trillium_haar_nodes[id].psi[0], p1 = trillium_haar_nodes[id].psi[1];
    vec4 p2 = trillium_haar_nodes[id].psi[2], p3 = trillium_haar_nodes[id].psi[3];
    vec3 f0 = cm[0] * (p0.x * a.x) + cm[1] * (p1.x * a.y) + cm[2] * (p2.x * a.z) + cm[3] * (p3.x * a.w);
    vec3 f1 = cm[0] * (p0.y * a.x) + cm[1] * (p1.y * a.y) + cm[2] * (p2.y * a.z) + cm[3] * (p3.y * a.w);
    vec3 f2 = cm[0] * (p0.z * a.x) + cm[1] * (p1.z * a.y) + cm[2] * (p2.z * a.z) + cm[3] * (p3.z * a.w);
    sum = sum + trillium_node_term(id, f0, f1, f2, lm, G, gm, H, hm);
    trillium_walk_push(w, id, span, G, gm, H, hm);
  }
  return sum;
}
#endif  // TRILLIUM_TRIPLE_LOOKUP

#ifdef TRILLIUM_TRIPLE_DENSE_LIGHT
vec3 trillium_triple_sparse_dense_light(uint g_item, uint h_item) {
  TrilliumWalk w = trillium_walk_begin(g_item, h_item);
  vec3 sum = vec3(0.0);
  for (uint r = 0u; r < 20u; ++r) {
    float inv = trillium_basis_roots[r].inv_sqrt_area;
    float gr, hr;
    trillium_walk_root(w, r, gr, hr);
    sum = sum + trillium_light_coeff(r) * (gr * hr * inv);
  }
  uint root_span = trillium_basis_info.wavelet_root_span;
  for (;;) {
    uint id;
    vec3 G, H;
    float gm, hm;
    if (!trillium_next_node(w, id, G, H, gm, hm)) break;
    // The light has detail everywhere: its mean comes down the whole path from the root.
    uint r = id / root_span;
    vec3 lm = trillium_light_coeff(r) * trillium_basis_roots[r].inv_sqrt_area;
    uint node = r * root_span;
    while (node != id) {
      uint node_span = trillium_haar_nodes[node].child_span;
      uint c = (id - node - 1u) / node_span;
      uint o = 20u + 3u * node;
      lm = trillium_push_down3(node, c, lm, trillium_light_coeff(o), trillium_light_coeff(o + 1u),
                               trillium_light_coeff(o + 2u));
      node = node + 1u + c * node_span;
    }
    uint o = 20u + 3u * id;
    sum = sum + trillium_node_term(id, trillium_light_coeff(o), trillium_light_coeff(o + 1u),
                                   trillium_light_coeff(o + 2u), lm, G, gm, H, hm);
    trillium_walk_push(w, id, trillium_haar_nodes[id].child_span, G, gm, H, hm);
  }
  return sum;
}
#endif  // TRILLIUM_TRIPLE_DENSE_LIGHT

#endif  // TRILLIUM_TRIPLE_PRODUCT_GLSL
