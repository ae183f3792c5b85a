// Geometry and numbering of the icosahedral hierarchy.
#include "format/basis/geodesic_tree.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/basis/icosahedron.h"
#include "format/basis/spherical_triangle.h"

namespace trillium::basis {
namespace {

TEST(TreeShape, CountsMatchTheDesignNotes) {
  EXPECT_EQ(TreeShape{1}.leaf_count(), 80u);
  EXPECT_EQ(TreeShape{3}.leaf_count(), 1280u);
  EXPECT_EQ(TreeShape{5}.leaf_count(), 20480u);
  EXPECT_EQ(TreeShape{6}.leaf_count(), 81920u);
  EXPECT_EQ(TreeShape{7}.leaf_count(), 327680u);
  for (int d = 0; d <= kMaxLevel; ++d) {
    const TreeShape s{d};
    // internal nodes + leaves = all nodes; the dense vector (20 + 3 * internal) = leaves.
    EXPECT_EQ(s.internal_count() + s.leaf_count(), s.node_count());
    EXPECT_EQ(20u + 3u * s.internal_count(), s.leaf_count());
  }
}

TEST(TreeShape, EncodeDecodeRoundTripsEveryNode) {
  for (int depth = 0; depth <= 4; ++depth) {
    const TreeShape s{depth};
    const GeodesicTree& t = GeodesicTree::at_level(depth);
    for (uint32_t n = 0; n < s.node_count(); ++n) {
      const NodePath p = decode_node(s, n);
      ASSERT_EQ(p.depth, t.node_depth(n));
      ASSERT_EQ(encode_node(s, p), n);
    }
  }
}

TEST(Icosahedron, FacesAreCounterClockwiseAndTileTheSphere) {
  const GeodesicTree& t = GeodesicTree::at_level(0);
  double total = 0.0;
  for (int r = 0; r < 20; ++r) {
    const glm::dvec3 a = t.corner(r, 0), b = t.corner(r, 1), c = t.corner(r, 2);
    EXPECT_GT(glm::dot(a, glm::cross(b, c)), 0.0) << "face " << r;
    total += t.area(r);
    EXPECT_NEAR(t.area(r), 4.0 * std::numbers::pi / 20.0, 1e-15);
  }
  EXPECT_NEAR(total, 4.0 * std::numbers::pi, 1e-13);
  for (uint32_t v = 0; v < t.vertex_count(); ++v) EXPECT_NEAR(glm::length(t.vertex(v)), 1.0, 2e-16);
}

TEST(GeodesicTree, VertexCountAndUnitLength) {
  for (int d = 0; d <= 7; ++d) {
    const GeodesicTree& t = GeodesicTree::at_level(d);
    EXPECT_EQ(t.vertex_count(), 10u * static_cast<uint32_t>(pow4(d)) + 2u);
    double worst = 0.0;
    for (uint32_t v = 0; v < t.vertex_count(); ++v) {
      worst = std::max(worst, std::fabs(glm::length(t.vertex(v)) - 1.0));
    }
    EXPECT_LT(worst, 3e-16) << "level " << d;  // one rounding of the exact position
  }
}

TEST(GeodesicTree, AreasSumTo4PiAndChildrenSumToParent) {
  for (int d = 0; d <= 7; ++d) {
    const GeodesicTree& t = GeodesicTree::at_level(d);
    long double total = 0.0L;  // 327,680 terms: a double sum alone would drift by ~1e-12
    for (double a : t.leaf_areas()) total += a;
    EXPECT_NEAR(static_cast<double>(total), 4.0 * std::numbers::pi, 1e-12) << "level " << d;
    double worst = 0.0;
    for (uint32_t n = 0; n < t.node_count(); ++n) {
      if (t.node_depth(n) == d) continue;
      double s = 0.0;
      for (int c = 0; c < 4; ++c) s += t.area(t.child(n, c));
      worst = std::max(worst, std::fabs(s - t.area(n)) / t.area(n));
    }
    EXPECT_LT(worst, 1e-13) << "level " << d;
  }
}

TEST(GeodesicTree, SiblingAreaRatiosAreThoseOfTheDesignNotes) {
  const GeodesicTree& t1 = GeodesicTree::at_level(1);
  const double r1 = t1.area(t1.child(0, 3)) / t1.area(t1.child(0, 0));
  EXPECT_NEAR(r1, 1.20, 0.01);
  const GeodesicTree& t5 = GeodesicTree::at_level(5);
  double lo = 1e9, hi = 0;
  for (double a : t5.leaf_areas()) lo = std::min(lo, a), hi = std::max(hi, a);
  EXPECT_GT(hi / lo, 1.25);
  EXPECT_LT(hi / lo, 1.40);
}

// Solid angle against L'Huilier's theorem in long double, for triangles from 1 rad to 1e-7 rad.
TEST(SphericalTriangle, SolidAngleIsAccurateForTinyTriangles) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200; ++k) {
    const double size = std::pow(10.0, -7.0 * (k % 50) / 49.0);
    glm::dvec3 c0 = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    glm::dvec3 t1 = glm::normalize(glm::cross(c0, glm::dvec3(0.3, 1, 0.1)));
    glm::dvec3 t2 = glm::cross(c0, t1);
    const glm::dvec3 a = c0;
    const glm::dvec3 b = glm::normalize(c0 + size * t1);
    const glm::dvec3 c = glm::normalize(c0 + size * (0.4 * t1 + 0.9 * t2));
    auto arc = [](glm::dvec3 u, glm::dvec3 v) {
      using ld = long double;
      const ld cx = ld(u.y) * v.z - ld(u.z) * v.y, cy = ld(u.z) * v.x - ld(u.x) * v.z,
               cz = ld(u.x) * v.y - ld(u.y) * v.x;
      return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz),
                        ld(u.x) * v.x + ld(u.y) * v.y + ld(u.z) * v.z);
    };
    const long double ea = arc(b, c), eb = arc(c, a), ec = arc(a, b), s = (ea + eb + ec) / 2;
    const long double e = 4 * std::atan(std::sqrt(std::tan(s / 2) * std::tan((s - ea) / 2) *
                                                  std::tan((s - eb) / 2) * std::tan((s - ec) / 2)));
    const double got = solid_angle(a, b, c);
    // The triangle's corners are doubles, so the exact area is only defined to about
    // 1e-16 / size relative; both formulas see the same corners.
    EXPECT_NEAR(got / static_cast<double>(e), 1.0, 1e-9 + 1e-15 / size) << "size " << size;
  }
}

// Is d inside node n's closed spherical triangle, within a relative tolerance?
bool contains(const GeodesicTree& t, uint32_t n, glm::dvec3 d, double tol) {
  d = glm::normalize(d);
  const glm::dvec3 a = t.corner(n, 0), b = t.corner(n, 1), c = t.corner(n, 2);
  const double edge = glm::length(a - b);
  return orient(a, b, d) >= -tol * edge && orient(b, c, d) >= -tol * edge &&
         orient(c, a, d) >= -tol * edge && glm::dot(d, a + b + c) > 0.0;
}

TEST(PointLocation, MillionRandomDirectionsLandInTheirLeaf) {
  const GeodesicTree& t = GeodesicTree::at_level(7);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int k = 0; k < 1000000; ++k) {
    const glm::dvec3 d(g(rng), g(rng), g(rng));
    const uint32_t leaf = t.locate_leaf(d);
    ASSERT_NE(leaf, kInvalidNode);
    ASSERT_TRUE(contains(t, t.leaf_node(leaf), d, 1e-12)) << "direction " << k;
    if (k % 1000 == 0) {
      ASSERT_EQ(t.locate_leaf(d), leaf);           // the same every time
      ASSERT_EQ(t.locate_leaf(d * 1e-300), leaf);  // scale-free, denormal-safe
      ASSERT_EQ(t.locate_leaf(d * 1e300), leaf);
      // Hierarchy: locating at a coarser level gives the ancestor.
      const uint32_t node = t.leaf_node(leaf);
      for (int lv = 0; lv < 7; ++lv) {
        const uint32_t anc = t.locate(d, lv);
        ASSERT_TRUE(t.shape().contains(anc, lv, node));
      }
    }
  }
}

TEST(PointLocation, VerticesEdgeMidpointsAndPerturbations) {
  const GeodesicTree& t = GeodesicTree::at_level(6);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::vector<glm::dvec3> probes;
  for (uint32_t v = 0; v < t.vertex_count(); ++v) probes.push_back(t.vertex(v));
  for (uint32_t i = 0; i < t.leaf_count(); i += 3) {
    const uint32_t n = t.leaf_node(i);
    for (int k = 0; k < 3; ++k) {
      probes.push_back(glm::normalize(t.corner(n, k) + t.corner(n, (k + 1) % 3)));
    }
  }
  const size_t exact = probes.size();
  for (size_t i = 0; i < exact; i += 7) {
    for (double eps : {1e-15, 1e-12, 1e-9}) {
      probes.push_back(probes[i] + eps * glm::dvec3(g(rng), g(rng), g(rng)));
    }
  }
  for (size_t i = 0; i < probes.size(); ++i) {
    const uint32_t leaf = t.locate_leaf(probes[i]);
    ASSERT_NE(leaf, kInvalidNode);
    ASSERT_EQ(t.locate_leaf(probes[i]), leaf);
    ASSERT_TRUE(contains(t, t.leaf_node(leaf), probes[i], 1e-12)) << "probe " << i;
  }
}

TEST(PointLocation, SignedZerosAndInvalidInput) {
  const GeodesicTree& t = GeodesicTree::at_level(3);
  const uint32_t a = t.locate_leaf({0.0, 1.0, 0.0});
  EXPECT_EQ(t.locate_leaf({-0.0, 1.0, -0.0}), a);
  EXPECT_EQ(t.locate_leaf({std::ldexp(0.49, -1060), std::ldexp(1.0, -1060), -0.0}),
            t.locate_leaf({0.49, 1.0, 0.0}));  // denormal components, scaled exactly
  EXPECT_EQ(t.locate_leaf({0.0, 0.0, 0.0}), kInvalidNode);
  EXPECT_EQ(t.locate_leaf({-0.0, 0.0, -0.0}), kInvalidNode);
  EXPECT_EQ(t.locate_leaf({NAN, 1.0, 0.0}), kInvalidNode);
  EXPECT_EQ(t.locate_leaf({INFINITY, 1.0, 0.0}), kInvalidNode);
  EXPECT_EQ(t.locate({0, 1, 0}, 4), kInvalidNode);  // deeper than the tree
}

}  // namespace
}  // namespace trillium::basis
