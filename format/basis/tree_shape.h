// Node numbering of the icosahedral geodesic hierarchy: pure integer arithmetic, no geometry.
//
// A tree of depth D is the forest of the 20 icosahedron faces (depth 0), each split 1 -> 4 down to
// depth D (the leaves). Nodes are numbered in depth-first pre-order over the whole forest:
//
//   root r                      : id = r * S(0)
//   child c (0..3) of node n    : id = n + 1 + c * S(d + 1)      (n at depth d < D)
//   S(d) = (4^(D - d + 1) - 1) / 3   nodes in the subtree of a depth-d node
//
// so every subtree is the contiguous id range [n, n + S(d)). Leaves are also numbered on their
// own, in the same depth-first order (leaf index = r * 4^D + base-4 path digits), so the leaves
// under a depth-d node form a contiguous run of 4^(D - d) leaf indices.
//
// Wavelets live on internal nodes (depth < D). Their "wavelet id" is the pre-order index among
// internal nodes, which is exactly the node id in the tree of depth D - 1.
//
// This header is mirrored in shaders/basis_numbering.glsl; tests check they agree.
#pragma once

#include <cstdint>

namespace trillium::basis {

inline constexpr int kRootCount = 20;
// Level 7 (327,680 leaves) is the deepest the issues need; 8 keeps ids below 2^21.
inline constexpr int kMaxLevel = 8;

constexpr uint64_t pow4(int e) {
  return uint64_t{1} << (2 * e);
}

struct TreeShape {
  int depth = 0;  // D: leaves are at this depth

  // Nodes in the subtree of a node at depth d (itself included).
  constexpr uint32_t subtree_size(int d) const {
    return static_cast<uint32_t>((pow4(depth - d + 1) - 1) / 3);
  }
  constexpr uint32_t node_count() const { return kRootCount * subtree_size(0); }
  constexpr uint32_t leaf_count() const { return static_cast<uint32_t>(kRootCount * pow4(depth)); }
  // Internal nodes (depth < D): the number of wavelet triples.
  constexpr uint32_t internal_count() const {
    return depth == 0 ? 0u : TreeShape{depth - 1}.node_count();
  }
  constexpr uint32_t root_id(int r) const { return static_cast<uint32_t>(r) * subtree_size(0); }
  constexpr uint32_t child_id(uint32_t node, int node_depth, int c) const {
    return node + 1 + static_cast<uint32_t>(c) * subtree_size(node_depth + 1);
  }
  // Is `node` (at depth d) an ancestor of, or equal to, `other`?
  constexpr bool contains(uint32_t node, int d, uint32_t other) const {
    return other >= node && other < node + subtree_size(d);
  }
};

// The path of a node: its root, depth, and the child digits from the root down.
struct NodePath {
  int root = 0;
  int depth = 0;
  uint8_t digits[kMaxLevel] = {};  // digits[j]: child index taken at depth j -> j + 1
};

// Decodes a node id of a depth-D tree in O(D).
constexpr NodePath decode_node(const TreeShape& shape, uint32_t id) {
  NodePath p;
  const uint32_t root_size = shape.subtree_size(0);
  p.root = static_cast<int>(id / root_size);
  uint32_t rel = id % root_size;  // 0 = the root itself
  int d = 0;
  while (rel != 0) {
    rel -= 1;
    const uint32_t child_size = shape.subtree_size(d + 1);
    p.digits[d] = static_cast<uint8_t>(rel / child_size);
    rel %= child_size;
    ++d;
  }
  p.depth = d;
  return p;
}

// Encodes a path into a node id of the depth-D tree (the path's depth must be <= D).
constexpr uint32_t encode_node(const TreeShape& shape, const NodePath& p) {
  uint32_t id = shape.root_id(p.root);
  for (int j = 0; j < p.depth; ++j) id = shape.child_id(id, j, p.digits[j]);
  return id;
}

// Leaf index (depth-first order among leaves) of a depth-D path.
constexpr uint32_t leaf_index_of(const TreeShape& shape, const NodePath& p) {
  uint64_t index = static_cast<uint64_t>(p.root);
  for (int j = 0; j < shape.depth; ++j) index = index * 4 + p.digits[j];
  return static_cast<uint32_t>(index);
}

}  // namespace trillium::basis
