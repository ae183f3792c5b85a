// Triple product integrals B = integral of f g h over the sphere, for functions in the spherical
// Haar basis (format/basis). Forms:
//
//   triple_brute_force     sum over leaves of a_t f_t g_t h_t (leaf means): the test reference
//   triple_dense_scaling   dense scaling coefficients at one level: sum_t c^f c^g c^h / sqrt(a_t)
//                          (the paper's 80 coefficients at level 1)
//   triple_sparse          three sparse wavelet functions
//   triple_sparse_dense_light   lighting as a dense coefficient vector, V and rho sparse
//   triple_sparse_lookup   lighting as a callback giving its mean on a tree node, V and rho sparse
//                          (the generic form of the per-pixel lookup, docs/design.md §3-§4;
//                          the renderer's is runtime/cpu/light_tree.h)
//
// The sparse forms evaluate, after Ng et al. 2004 but exact for unequal areas (docs/design.md §3):
//
//   B = sum_roots A_r f_r g_r h_r
//     + sum_nodes [ sum_l (F_l G_l h + F_l H_l g + G_l H_l f) + sum_lmn T_lmn F_l G_m H_n ]
//
// where F, G, H are a node's wavelet coefficients and f, g, h (the "means") are the means on the
// node of each function's reconstruction from strictly coarser nodes. Only nodes where at least
// two functions have detail contribute, so the sparse forms visit the union of the inputs' node
// lists (of V's and rho's when the lighting is dense) in depth-first order, keeping a stack of
// the listed ancestors (depth <= L) to push the means down: O(kept nodes x level).
//
// Colour: the lighting (first argument) may be any type with + and * by a scalar (double, float,
// glm::dvec3, glm::vec3: RGB); V and rho are scalar (a material is a sum of scalar lobes with RGB
// weights, so rho RGB is never needed). The brute-force and dense forms are scalar or RGB alike.
//
// Only the tests and benchmarks use these forms: they are the CPU reference that the evaluator
// (runtime/cpu) and the GLSL triple products (shaders/triple_product.glsl) are checked and timed
// against.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include "format/basis/haar_basis.h"
#include "format/basis/sparse_wavelets.h"

namespace trillium::runtime {

// sum_t a_t f_t g_t h_t over the leaves of `tree` (arrays by leaf index).
template <class T, class Real>
T triple_brute_force(const basis::GeodesicTree& tree, std::span<const T> f, std::span<const Real> g,
                     std::span<const Real> h) {
  T sum{};
  const auto areas = tree.leaf_areas();
  for (size_t t = 0; t < areas.size(); ++t)
    sum = sum + f[t] * static_cast<Real>(areas[t] * g[t] * h[t]);
  return sum;
}

// Scaling coefficients c = sqrt(a) * mean at the leaves of `tree`; inv_sqrt_area[t] = 1/sqrt(a_t).
template <class T, class Real>
T triple_dense_scaling(std::span<const Real> inv_sqrt_area, std::span<const T> f,
                       std::span<const Real> g, std::span<const Real> h) {
  T sum{};
  for (size_t t = 0; t < inv_sqrt_area.size(); ++t)
    sum = sum + f[t] * (g[t] * h[t] * inv_sqrt_area[t]);
  return sum;
}

namespace detail {

// Per-function state of a listed node on the traversal stack.
template <class T>
struct Listed {
  std::array<T, 3> coeff{};  // zero when the function has no detail at the node
  T mean{};                  // mean on the node of the reconstruction from coarser nodes
};

// The tables the traversal needs: node geometry in float or double.
template <class Real>
struct Tables {
  std::span<const basis::HaarNodeT<Real>> nodes;
  basis::TreeShape shape;  // wavelet-id numbering (tree of depth L - 1)
  const basis::HaarBasis* basis;
};

template <class Real>
Tables<Real> tables(const basis::HaarBasis& b) {
  if constexpr (std::is_same_v<Real, float>) {
    return {b.nodes_f(), b.wavelet_shape(), &b};
  } else {
    return {b.nodes(), b.wavelet_shape(), &b};
  }
}

// Contribution of one node: sum_l (F G h + F H g + G H f) + sum_lmn T F G H.
template <class T, class Real>
T node_term(const basis::HaarNodeT<Real>& n, const std::array<T, 3>& F, const T& fm,
            const std::array<Real, 3>& G, Real gm, const std::array<Real, 3>& H, Real hm) {
  T s = F[0] * (G[0] * hm + H[0] * gm) + F[1] * (G[1] * hm + H[1] * gm) +
        F[2] * (G[2] * hm + H[2] * gm) + fm * (G[0] * H[0] + G[1] * H[1] + G[2] * H[2]);
  for (int m = 0; m < 3; ++m) {
    for (int k = 0; k < 3; ++k) {
      const Real gh = G[m] * H[k];
      if (gh == Real(0)) continue;
      s = s + (F[0] * n.t[0][m][k] + F[1] * n.t[1][m][k] + F[2] * n.t[2][m][k]) * gh;
    }
  }
  return s;
}

// Mean on child `i` given the parent's mean and wavelet coefficients.
template <class T, class Real>
T push_down(const basis::HaarNodeT<Real>& n, int i, const T& mean, const std::array<T, 3>& c) {
  return mean + c[0] * n.psi[i][0] + c[1] * n.psi[i][1] + c[2] * n.psi[i][2];
}

// 1/sqrt(a_r) for each root of `tree`, as every form weighs the root terms and root means.
template <class Real>
std::array<Real, basis::kRootCount> inv_sqrt_root_areas(const basis::GeodesicTree& tree) {
  std::array<Real, basis::kRootCount> out{};
  for (int r = 0; r < basis::kRootCount; ++r)
    out[r] = static_cast<Real>(1.0 / std::sqrt(tree.area(tree.shape().root_id(r))));
  return out;
}

// A node of the merged walk: per function its coefficients (zero where it has no detail) and
// its mean on the node.
template <class... Ts>
struct WalkNode {
  uint32_t id = 0;
  int depth = 0;
  int root = 0;     // the root the node lies under
  int present = 0;  // how many of the functions have detail at the node
  std::tuple<Listed<Ts>...> fn;
};

// Calls op(std::integral_constant<size_t, I>{}) for I = 0 .. N - 1, in order.
template <size_t N, class Op>
void for_each_index(Op&& op) {
  [&]<size_t... I>(std::index_sequence<I...>) {
    (op(std::integral_constant<size_t, I>{}), ...);
  }
  (std::make_index_sequence<N>{});
}

// The walk every sparse form shares: the union of the functions' node lists (each sorted, as
// SparseWaveletsT keeps them) in depth-first order, with a stack of the visited ancestors
// (depth <= L) to push each function's mean down. visit(const WalkNode<Ts...>&) per node.
template <class Real, class Visit, class... Ts>
void walk_union(const basis::HaarBasis& basis, const Tables<Real>& tb,
                const std::array<Real, basis::kRootCount>& inv_sqrt_root, Visit&& visit,
                const basis::SparseWaveletsT<Ts>&... fns) {
  constexpr size_t kCount = sizeof...(Ts);
  const auto lists = std::forward_as_tuple(fns...);
  std::array<size_t, kCount> next{};  // each list's next entry
  WalkNode<Ts...> stack[basis::kMaxLevel + 1];
  int top = 0;
  const uint32_t kEnd = 0xffffffffu;
  for (;;) {
    std::array<uint32_t, kCount> ids{};
    for_each_index<kCount>([&](auto i) {
      const auto& list = std::get<i>(lists);
      ids[i] = next[i] < list.nodes.size() ? list.nodes[next[i]] : kEnd;
    });
    const uint32_t id = *std::min_element(ids.begin(), ids.end());
    if (id == kEnd) break;
    WalkNode<Ts...> e;
    e.id = id;
    e.depth = basis.wavelet_depth(id);
    e.root = static_cast<int>(id / tb.shape.subtree_size(0));
    for_each_index<kCount>([&](auto i) {
      if (ids[i] != id) return;
      std::get<i>(e.fn).coeff = std::get<i>(lists).details[next[i]++];
      ++e.present;
    });
    while (top > 0 && !tb.shape.contains(stack[top - 1].id, stack[top - 1].depth, id)) --top;
    if (top == 0) {
      for_each_index<kCount>([&](auto i) {
        std::get<i>(e.fn).mean = std::get<i>(lists).roots[e.root] * inv_sqrt_root[e.root];
      });
    } else {
      const WalkNode<Ts...>& a = stack[top - 1];
      const int c = static_cast<int>((id - a.id - 1) / tb.shape.subtree_size(a.depth + 1));
      const auto& an = tb.nodes[a.id];
      for_each_index<kCount>([&](auto i) {
        const auto& parent = std::get<i>(a.fn);
        std::get<i>(e.fn).mean = push_down(an, c, parent.mean, parent.coeff);
      });
    }
    visit(static_cast<const WalkNode<Ts...>&>(e));
    stack[top++] = e;
  }
}

}  // namespace detail

// Three sparse functions at the basis' level (their node lists sorted, as SparseWaveletsT keeps
// them).
template <class T, class Real>
T triple_sparse(const basis::HaarBasis& basis, const basis::SparseWaveletsT<T>& f,
                const basis::SparseWaveletsT<Real>& g, const basis::SparseWaveletsT<Real>& h) {
  const auto tb = detail::tables<Real>(basis);
  const auto inv_sqrt_root = detail::inv_sqrt_root_areas<Real>(basis.tree());
  T sum{};
  for (int r = 0; r < basis::kRootCount; ++r)
    sum = sum + f.roots[r] * (g.roots[r] * h.roots[r] * inv_sqrt_root[r]);
  detail::walk_union(
      basis, tb, inv_sqrt_root,
      [&](const detail::WalkNode<T, Real, Real>& e) {
        if (e.present < 2) return;
        const auto& [fe, ge, he] = e.fn;
        sum = sum + detail::node_term(tb.nodes[e.id], fe.coeff, fe.mean, ge.coeff, ge.mean,
                                      he.coeff, he.mean);
      },
      f, g, h);
  return sum;
}

// Lighting as a dense coefficient vector (20 * 4^L entries, layout of haar_basis.h).
template <class T, class Real>
T triple_sparse_dense_light(const basis::HaarBasis& basis, std::span<const T> light,
                            const basis::SparseWaveletsT<Real>& g,
                            const basis::SparseWaveletsT<Real>& h) {
  const auto tb = detail::tables<Real>(basis);
  const auto inv_sqrt_root = detail::inv_sqrt_root_areas<Real>(basis.tree());
  T sum{};
  for (int r = 0; r < basis::kRootCount; ++r)
    sum = sum + light[r] * (g.roots[r] * h.roots[r] * inv_sqrt_root[r]);
  auto coeffs = [&](uint32_t w) {
    const size_t o = basis::kRootCount + 3 * size_t{w};
    return std::array<T, 3>{light[o], light[o + 1], light[o + 2]};
  };
  detail::walk_union(
      basis, tb, inv_sqrt_root,
      [&](const detail::WalkNode<Real, Real>& e) {
        const auto& [ge, he] = e.fn;
        // The light has detail everywhere: its mean comes down the whole path from the root.
        T lm = light[e.root] * inv_sqrt_root[e.root];
        uint32_t node = tb.shape.root_id(e.root);
        for (int d = 0; d < e.depth; ++d) {
          const int c = static_cast<int>((e.id - node - 1) / tb.shape.subtree_size(d + 1));
          lm = detail::push_down(tb.nodes[node], c, lm, coeffs(node));
          node = tb.shape.child_id(node, d, c);
        }
        sum = sum + detail::node_term(tb.nodes[e.id], coeffs(e.id), lm, ge.coeff, ge.mean, he.coeff,
                                      he.mean);
      },
      g, h);
  return sum;
}

// Lighting given by its mean on tree nodes: light_mean(tree_node_id) with ids of the depth-L
// tree (geodesic_tree.h). Per visited node the lighting's coefficients follow exactly from its
// four children's means (analysis of haar_basis.h); its mean on the node is their area-weighted
// average. Root terms use light_mean(root).
template <class T, class Real, class LightMean>
T triple_sparse_lookup(const basis::HaarBasis& basis, LightMean&& light_mean,
                       const basis::SparseWaveletsT<Real>& g,
                       const basis::SparseWaveletsT<Real>& h) {
  const auto tb = detail::tables<Real>(basis);
  const basis::GeodesicTree& tree = basis.tree();
  const auto inv_sqrt_root = detail::inv_sqrt_root_areas<Real>(tree);
  T sum{};
  for (int r = 0; r < basis::kRootCount; ++r) {
    const uint32_t root = tree.shape().root_id(r);
    const Real a = static_cast<Real>(tree.area(root));
    sum = sum + T(light_mean(root)) *
                    (a * (g.roots[r] * inv_sqrt_root[r]) * (h.roots[r] * inv_sqrt_root[r]));
  }
  detail::walk_union(
      basis, tb, inv_sqrt_root,
      [&](const detail::WalkNode<Real, Real>& e) {
        const auto& [ge, he] = e.fn;
        const auto& n = tb.nodes[e.id];
        const uint32_t tree_node = basis.tree_node_of_wavelet(e.id);
        T cm[4];
        T lm{};
        for (int c = 0; c < 4; ++c) {
          cm[c] = T(light_mean(tree.child(tree_node, c)));
          lm = lm + cm[c] * (n.child_area[c] / n.area);
        }
        // L_l = sum_i W[i][l] c_i with c_i = sqrt(a_i) m_i, i.e. sum_i psi[i][l] a_i m_i.
        std::array<T, 3> F{};
        for (int l = 0; l < 3; ++l) {
          F[l] = cm[0] * (n.psi[0][l] * n.child_area[0]) + cm[1] * (n.psi[1][l] * n.child_area[1]) +
                 cm[2] * (n.psi[2][l] * n.child_area[2]) + cm[3] * (n.psi[3][l] * n.child_area[3]);
        }
        sum = sum + detail::node_term(n, F, lm, ge.coeff, ge.mean, he.coeff, he.mean);
      },
      g, h);
  return sum;
}

}  // namespace trillium::runtime
