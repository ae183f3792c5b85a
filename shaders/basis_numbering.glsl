// The node numbering of format/basis/tree_shape.h (depth-first pre-order over the 20 roots) in
// GLSL; tests/runtime/gpu checks every function against the C++ one at every level.
//
//   trillium_subtree_size(D, d)      nodes in the subtree of a depth-d node of a depth-D tree
//   trillium_root_id(D, r)           id of root r
//   trillium_child_id(D, n, d, c)    child c (0..3) of node n at depth d
//   trillium_contains(D, n, d, o)    is node n (depth d) o or an ancestor of o?
//   trillium_node_depth(D, n)        depth of node n, O(D)
// Wavelet ids of a level-L basis are node ids of the tree of depth L - 1.
#ifndef TRILLIUM_BASIS_NUMBERING_GLSL
#define TRILLIUM_BASIS_NUMBERING_GLSL

uint trillium_subtree_size(int D, int d) {
  // (4^(D - d + 1) - 1) / 3
  return ((1u << uint(2 * (D - d + 1))) - 1u) / 3u;
}

uint trillium_root_id(int D, int r) { return uint(r) * trillium_subtree_size(D, 0); }

uint trillium_child_id(int D, uint n, int d, int c) {
  return n + 1u + uint(c) * trillium_subtree_size(D, d + 1);
}

bool trillium_contains(int D, uint n, int d, uint o) {
  return o >= n && o < n + trillium_subtree_size(D, d);
}

int trillium_node_depth(int D, uint n) {
  uint rel = n % trillium_subtree_size(D, 0);
  int d = 0;
  while (rel != 0u) {
    rel -= 1u;
    rel %= trillium_subtree_size(D, d + 1);
    ++d;
  }
  return d;
}

#endif  // TRILLIUM_BASIS_NUMBERING_GLSL
