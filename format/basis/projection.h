// Projection of spherical functions onto the leaf means of a level.
//
// Quadrature (composite centroid rule on the flat triangle, radially projected): the flat
// triangle (a, b, c) is cut into m^2 congruent sub-triangles (m per edge); each is sampled once,
// at its centroid x, which is projected onto the sphere, x / |x|, and weighted by the solid angle
// its sub-triangle subtends, proportional to 1 / |x|^3 (the Jacobian of the radial projection of
// a plane). So
//   mean ~= sum_k f(x_k / |x_k|) |x_k|^-3 / sum_k |x_k|^-3,
// exact for constants, O(1/m^2) for smooth f, and accurate however small the triangle is.
#pragma once

#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "format/basis/geodesic_tree.h"

namespace trillium::basis {

// Visits the quadrature points of a tree node: visit(direction (unit), weight), weights summing
// to 1.
template <class Visit>
void for_each_quadrature_point(const GeodesicTree& tree, uint32_t node, int m, Visit&& visit) {
  const glm::dvec3 a = tree.corner(node, 0), b = tree.corner(node, 1), c = tree.corner(node, 2);
  const glm::dvec3 eu = (b - a) / double(m), ev = (c - a) / double(m);
  double total = 0.0;
  // Two passes: weights first (cheap), so visit() receives normalised weights.
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m - i; ++j) {
        // "Up" sub-triangle (i, j), (i+1, j), (i, j+1); then the "down" one beside it.
        for (int up = 1; up >= 0; --up) {
          if (!up && j == m - i - 1) break;
          const double s = up ? i + 1.0 / 3.0 : i + 2.0 / 3.0;
          const double t = up ? j + 1.0 / 3.0 : j + 2.0 / 3.0;
          const glm::dvec3 x = a + s * eu + t * ev;
          const double len = glm::length(x);
          const double w = 1.0 / (len * len * len);
          if (pass == 0) {
            total += w;
          } else {
            visit(x / len, w / total);
          }
        }
      }
    }
  }
}

// Mean of f over a tree node by the quadrature above; f(direction) returns double or any type
// with + and * by double (an RGB vector, say).
template <class F>
auto project_node_mean(const GeodesicTree& tree, uint32_t node, F&& f, int m) {
  using T = decltype(f(glm::dvec3{}));
  T sum{};
  bool first = true;
  for_each_quadrature_point(tree, node, m, [&](const glm::dvec3& d, double w) {
    if (first) {
      sum = f(d) * w;
      first = false;
    } else {
      sum = sum + f(d) * w;
    }
  });
  return sum;
}

// Leaf means of f at the tree's depth, m x m samples per leaf (m >= 1).
template <class F>
auto project_leaf_means(const GeodesicTree& tree, F&& f, int m) {
  if (m < 1) throw std::invalid_argument("projection needs at least 1x1 samples per leaf");
  using T = decltype(f(glm::dvec3{}));
  std::vector<T> means(tree.leaf_count());
  for (uint32_t i = 0; i < tree.leaf_count(); ++i) {
    means[i] = project_node_mean(tree, tree.leaf_node(i), f, m);
  }
  return means;
}

// Area-weighted means at a coarser level from leaf means at a finer one (levels of the same
// hierarchy: the 4^(fine - coarse) leaves under a coarse leaf are contiguous).
std::vector<double> coarsen_leaf_means(std::span<const double> fine_means, int fine_level,
                                       int coarse_level);

}  // namespace trillium::basis
