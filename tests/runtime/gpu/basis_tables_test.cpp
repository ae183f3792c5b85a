// The basis tables of shaders/gpu_layout.h: T's symmetry (10 entries hold all 27), every field
// against the basis it came from, GLSL reading the C++ layout, GPU bytes, and
// shaders/basis_numbering.glsl against format/basis/tree_shape.h.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/basis/haar_basis.h"
#include "runtime/gl/program.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/gpu/sparse_set.h"
#include "tests/runtime/gl/gl_test_context.h"
#include "tests/runtime/gpu/gpu_test_support.h"

namespace trillium::gpu {
namespace {

using basis::HaarBasis;

// T_lmn = sum_i W_il W_im W_in / sqrt(a_i) is a sum of products of the same three factors in
// different orders, so it is symmetric in (l, m, n) exactly; computed in double, the 27 entries
// may differ by the rounding of the products' order. Bound: 4 eps sum_i |W W W| / sqrt(a_i).
TEST(BasisTables, TIsSymmetricSoTenStoredEntriesHoldAll27) {
  double worst = 0.0;  // max asymmetry relative to its bound
  for (int level = 1; level <= 5; ++level) {
    const HaarBasis& b = HaarBasis::at_level(level);
    const BasisTables t = build_basis_tables(b);
    const auto nodes_f = b.nodes_f();
    for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
      const basis::HaarNode& n = b.node(w);
      for (int l = 0; l < 3; ++l) {
        for (int m = 0; m < 3; ++m) {
          for (int k = 0; k < 3; ++k) {
            int s[3] = {l, m, k};
            std::sort(s, s + 3);
            double bound = 0.0;
            for (int i = 0; i < 4; ++i) {
              bound += std::fabs(n.w[i][l + 1] * n.w[i][m + 1] * n.w[i][k + 1]) /
                       std::sqrt(n.child_area[i]);
            }
            bound *= 4 * DBL_EPSILON;
            const double asym = std::fabs(n.t[l][m][k] - n.t[s[0]][s[1]][s[2]]);
            ASSERT_LE(asym, bound) << "level " << level << " node " << w << " T" << l << m << k;
            if (bound > 0) worst = std::max(worst, asym / bound);
            // What the shader reads equals what the CPU float form reads, to float rounding of
            // that double asymmetry (at most one unit in the last place).
            const float stored = stored_t(t.nodes[w], l, m, k);
            EXPECT_EQ(stored, static_cast<float>(n.t[s[0]][s[1]][s[2]]));
            EXPECT_LE(std::fabs(stored - nodes_f[w].t[l][m][k]),
                      std::fabs(nodes_f[w].t[l][m][k]) * FLT_EPSILON + 1e-30f);
          }
        }
      }
    }
  }
  std::printf("largest asymmetry of T: %.2f of its rounding bound\n", worst);
}

TEST(BasisTables, FieldsDescribeTheTreeAndTheHaarNodes) {
  for (int level = 0; level <= 5; ++level) {
    const HaarBasis& b = HaarBasis::at_level(level);
    const basis::GeodesicTree& tree = b.tree();
    const basis::TreeShape ws = b.wavelet_shape();
    const BasisTables t = build_basis_tables(b);
    EXPECT_EQ(t.info.level, uint32_t(level));
    EXPECT_EQ(t.info.wavelet_count, b.wavelet_count());
    EXPECT_EQ(t.info.tree_root_span, tree.shape().subtree_size(0));
    for (int r = 0; r < 20; ++r) {
      const TrilliumRootNode& root = t.roots[size_t(r)];
      const uint32_t id = tree.shape().root_id(r);
      EXPECT_EQ(root.tree_node, id);
      EXPECT_EQ(root.centre_area.w, static_cast<float>(tree.area(id)));
      EXPECT_EQ(root.inv_sqrt_area, static_cast<float>(1.0 / std::sqrt(tree.area(id))));
      if (level > 0) {
        EXPECT_EQ(r * t.info.wavelet_root_span, ws.root_id(r));
      }
    }
    ASSERT_EQ(t.nodes.size(), b.wavelet_count());
    for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
      const TrilliumHaarNode& n = t.nodes[w];
      const basis::HaarNodeF& f = b.nodes_f()[w];
      const int d = b.wavelet_depth(w);
      EXPECT_EQ(n.tree_node, b.tree_node_of_wavelet(w));
      EXPECT_EQ(4 * n.child_span + 1, ws.subtree_size(d)) << "subtree of wavelet " << w;
      float weights = 0.0f;
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(n.psi[c].x, f.psi[c][0]);
        EXPECT_EQ(n.psi[c].y, f.psi[c][1]);
        EXPECT_EQ(n.psi[c].z, f.psi[c][2]);
        EXPECT_EQ(n.psi[c].w, f.child_area[c] / f.area);
        weights += n.psi[c].w;
        if (d + 1 < level) {
          EXPECT_EQ(w + 1 + c * n.child_span, ws.child_id(w, d, c));
        }
        EXPECT_EQ(n.tree_node + 1 + c * (4 * n.child_span + 1), tree.child(n.tree_node, c));
        const TrilliumLookupNode& l = t.lookup[w];
        const glm::dvec3 centre = glm::normalize(tree.centre(tree.child(n.tree_node, c)));
        EXPECT_NEAR(glm::length(glm::vec3(l.child[c])), 1.0f, 1e-6f);
        EXPECT_LT(glm::length(glm::dvec3(glm::vec3(l.child[c])) - centre), 1e-7);
        EXPECT_EQ(l.child[c].w, f.child_area[c]);
      }
      EXPECT_NEAR(weights, 1.0f, 4e-7f);
    }
  }
}

using gl::testing::GlTest;

TEST_F(GlTest, GlslReadsTheStructsAtTheCppOffsets) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program probe = gl::Program::compute(lib, "layout_probe.comp.glsl");
  const HaarBasis& b = HaarBasis::at_level(3);
  const BasisTables t = build_basis_tables(b);
  const GpuBasisTables tables(t);
  // A set whose header fields are all distinct.
  std::mt19937_64 rng(5);
  std::vector<basis::SparseWaveletsF> items;
  for (int i = 0; i < 3; ++i)
    items.push_back(basis::convert<float>(testing::random_function(b, rng, 30, 1.0)));
  const int edges[] = {0, 1, 2, 3};
  const SparseSetLayout set = layout_coefficient_set(
      format::encode_set(3, items, format::Encoding::kSnorm16, edges, false));
  const GpuSparseSet gset(set);
  gl::Buffer out(4096, 0);
  tables.bind();
  gset.bind(TRILLIUM_SET_V);
  out.bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  for (uint32_t w : {0u, 7u, b.wavelet_count() - 1}) {
    probe.set("u_node", w);
    probe.dispatch(1);
    const auto got = out.read_all<uint32_t>();
    std::vector<uint32_t> want;
    auto put = [&](const auto& v) {
      uint32_t u;
      static_assert(sizeof(v) == 4);
      std::memcpy(&u, &v, 4);
      want.push_back(u);
    };
    auto put4 = [&](const glm::vec4& v) {
      for (int k = 0; k < 4; ++k) put(v[k]);
    };
    const TrilliumHaarNode& n = t.nodes[w];
    for (int i = 0; i < 4; ++i) put4(n.psi[i]);
    put4(n.t_a);
    put4(n.t_b);
    put(n.t_122);
    put(n.t_222);
    put(n.tree_node);
    put(n.child_span);
    for (int i = 0; i < 4; ++i) put4(t.lookup[w].child[i]);
    put(t.info.level);
    put(t.info.wavelet_count);
    put(t.info.wavelet_root_span);
    put(t.info.tree_root_span);
    for (const TrilliumRootNode& r : t.roots) {
      put4(r.centre_area);
      put(r.inv_sqrt_area);
      put(r.tree_node);
    }
    const TrilliumSparseSetHeader& h = set.header;
    for (uint32_t v :
         {h.encoding, h.item_count, h.band_count, h.roots_base, h.scales_base, h.level})
      put(v);
    for (uint32_t v : h.offsets_base) put(v);
    for (uint32_t v : h.nodes_base) put(v);
    for (uint32_t v : h.codes_base) put(v);
    for (uint32_t v : h.dense_nodes) put(v);
    put(set.words[0]);
    ASSERT_GE(got.size(), want.size());
    for (size_t k = 0; k < want.size(); ++k) EXPECT_EQ(got[k], want[k]) << "word " << k;
  }
}

TEST_F(GlTest, TablesOccupyTheDocumentedGpuMemory) {
  for (int level = 0; level <= 5; ++level) {
    const HaarBasis& b = HaarBasis::at_level(level);
    const BasisTables t = build_basis_tables(b);
    const GpuBasisTables full(t), no_lookup(t, false);
    const size_t w = b.wavelet_count();
    const size_t nodes = std::max<size_t>(w * 112, 16), lookup = std::max<size_t>(w * 64, 16);
    const size_t locate = 140 * 16 + w * 48;  // roots' edges and children, 3 normals a wavelet
    EXPECT_EQ(full.bytes(), nodes + lookup + locate + 656) << "level " << level;
    EXPECT_EQ(no_lookup.bytes(), nodes + 656);
    std::printf("level %d: %zu wavelets, basis tables %zu bytes (%zu without lookup)\n", level, w,
                full.bytes(), no_lookup.bytes());
  }
}

TEST_F(GlTest, GlslNumberingMatchesTreeShapeAtEveryLevel) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program probe = gl::Program::compute(lib, "numbering_probe.comp.glsl");
  std::mt19937_64 rng(11);
  std::vector<glm::uvec4> queries;
  std::vector<basis::TreeShape> shapes;
  for (int D = 0; D <= basis::kMaxLevel - 1; ++D) {
    const basis::TreeShape s{D};
    std::uniform_int_distribution<uint32_t> node(0, s.node_count() - 1);
    for (int k = 0; k < 400; ++k) {
      const uint32_t n = k < 20 ? s.root_id(k) : node(rng);
      const int d = basis::decode_node(s, n).depth;
      queries.push_back({uint32_t(D), n, uint32_t(d), uint32_t(k % 4)});
    }
  }
  const gl::Buffer q = gl::Buffer::from(std::span<const glm::uvec4>(queries));
  const gl::Buffer r(queries.size() * sizeof(glm::uvec4), 0);
  q.bind_storage(0);
  r.bind_storage(1);
  probe.set("u_count", uint32_t(queries.size()));
  probe.dispatch(uint32_t((queries.size() + 63) / 64));
  const auto got = r.read_all<glm::uvec4>();
  for (size_t i = 0; i < queries.size(); ++i) {
    const basis::TreeShape s{int(queries[i].x)};
    const uint32_t n = queries[i].y;
    const int d = int(queries[i].z), c = int(queries[i].w);
    EXPECT_EQ(got[i].x, s.subtree_size(d));
    if (d < s.depth) {
      EXPECT_EQ(got[i].y, s.child_id(n, d, c));
    }
    EXPECT_EQ(got[i].z, s.contains(n, d, n + uint32_t(c) * 7u) ? 1u : 0u);
    EXPECT_EQ(got[i].w, uint32_t(d));
  }
}

}  // namespace
}  // namespace trillium::gpu
