// The CPU evaluator against the reference triple products of tests/support (double) and
// against scenes that know their answer.
//
//   fused traversal   at sampled pixels, every mode's B (float, one fused pass over the texel
//                     and slice blends) equals sum_ij w_i c_j B_ref(L, V_i, rho_j) computed by
//                     triple_sparse_lookup / triple_sparse_dense_light / triple_dense_scaling in
//                     double on the same decoded inputs, to 1e-4 of the pixel's integrand scale
//                     sum_ij |w_i| |c_j| integral |L V_i rho_j| (float rounding; bounded a priori
//                     by ~1e-5 at these depths)
//   node cap          with a cap of k nodes, V_i is its first k nodes in band order
//   white furnace     V = 1, Lambert albedo 0.5, L = 1: B = 0.5 in every mode (5e-3: the
//                     crude 2 x 2 quadrature of the projected cosine)
//   SSAA              an N x N render is the box average of the N-times-larger render (1e-5)
//   background        the environment's base texel times the intensity, A = 0; or black
//   determinism       1 thread and all threads give the same bytes
#include <cmath>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/packing.hpp>

#include "format/basis/haar_basis.h"
#include "format/conventions/environment_mapping.h"
#include "format/conventions/octahedral_map.h"
#include "format/conventions/view_grid.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/cpu/rasterizer.h"
#include "runtime/cpu/shading_kernel.h"
#include "runtime/cpu/surface_kernel.h"
#include "runtime/scene/render_frame.h"
#include "tests/runtime/scene/analytic_scene.h"
#include "tests/support/triple_product.h"

namespace trillium::cpu {
namespace {

using runtime::ShadingMode;
using runtime::ShadingOptions;

runtime::ImageSpec small_spec(int w = 40, int h = 30) {
  runtime::ImageSpec s;
  s.width = w;
  s.height = h;
  s.camera.position = {1.4, 1.2, 2.2};
  s.camera.target = {0.0, 0.4, 0.0};
  s.camera.fov_y_deg = 45;
  return s;
}

struct Fixture {
  runtime::ResidentScene scene = testing::analytic_resident_scene();
  gpu::BasisTables basis = gpu::build_basis_tables(basis::HaarBasis::at_level(scene.level));
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

KernelData kernel(const runtime::ResidentScene& scene, const gpu::BasisTables& bt,
                  const gpu::RenderFrame& f, const ShadingOptions& o) {
  return make_kernel_data(scene, bt, f, o);
}

// V's item as the shader reads it: bands [0, limit), first `cap` nodes in band order.
basis::SparseWavelets v_item(const runtime::VisibilityData& v, uint32_t item, int cap) {
  basis::SparseWaveletsF f = gpu::decode_item(v.layout, item);
  if (cap > 0) {
    // Keep the first `cap` nodes in band order: sort by (band, id) and cut.
    std::vector<std::pair<int, size_t>> order;
    for (size_t j = 0; j < f.nodes.size(); ++j) {
      const int depth = format::wavelet_depth(v.layout.level, f.nodes[j]);
      int band = 0;
      while (depth >= v.bands[size_t(band)].depth_end) ++band;
      order.push_back({band, j});
    }
    std::stable_sort(order.begin(), order.end());
    std::vector<bool> keep(f.nodes.size(), false);
    for (size_t q = 0; q < order.size() && q < size_t(cap); ++q) keep[order[q].second] = true;
    basis::SparseWaveletsF g;
    g.roots = f.roots;
    for (size_t j = 0; j < f.nodes.size(); ++j) {
      if (keep[j]) g.nodes.push_back(f.nodes[j]), g.details.push_back(f.details[j]);
    }
    f = g;
  }
  return basis::convert<double>(f);
}

struct Reference {
  glm::dvec3 value{0.0};
  glm::dvec3 scale{0.0};  // sum |w c| integral |L V rho|
};

// Blended table coefficients at the object's level (wavelet table) as a dense vector.
std::vector<glm::dvec3> dense_light(const KernelData& k, const SurfaceSample& s, int level) {
  const runtime::RotationBlend rb =
      runtime::rotation_lookup(*k.rotations, s.rotation, k.frame->mode.table_interpolate != 0u);
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(level);
  std::vector<glm::dvec3> d(hb.size(), glm::dvec3(0.0));
  const uint32_t stride = k.frame->table_layout.stride;
  for (int e = 0; e < rb.count; ++e) {
    const float* t = k.light_floats.data() + size_t(rb.sample[size_t(e)]) * stride;
    for (int r = 0; r < 20; ++r)
      d[size_t(r)] +=
          glm::dvec3(t[3 * r], t[3 * r + 1], t[3 * r + 2]) * double(rb.weight[size_t(e)]);
    for (uint32_t w = 0; w < hb.wavelet_count(); ++w) {
      for (int l = 0; l < 3; ++l) {
        const float* c = t + 60 + 9 * w + 3 * l;
        d[20 + 3 * w + size_t(l)] += glm::dvec3(c[0], c[1], c[2]) * double(rb.weight[size_t(e)]);
      }
    }
  }
  return d;
}

Reference reference(const runtime::ResidentScene& scene, const KernelData& k,
                    const SurfaceSample& s, const TexelBlend& tx, const RhoBlend& rb,
                    const ShadingOptions& o) {
  Reference ref;
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(scene.level);
  const basis::GeodesicTree& tree = hb.tree();
  const auto abs_means = [&](const basis::SparseWavelets& f) {
    std::vector<double> m = hb.synthesise_means(basis::densify(hb, f));
    for (double& x : m) x = std::fabs(x);
    return m;
  };
  for (int i = 0; i < tx.count; ++i) {
    const basis::SparseWavelets V = v_item(scene.visibility[s.atlas], tx.item[i], o.node_cap);
    for (int j = 0; j < rb.count; ++j) {
      const basis::SparseWavelets R = basis::convert<double>(scene.rho_functions[rb.item[j]]);
      const glm::dvec3 c = glm::dvec3(rb.weight[j]) * double(tx.weight[i]);
      glm::dvec3 b(0.0);
      std::vector<glm::dvec3> lmeans;  // |L| leaf means for the scale
      if (o.mode == ShadingMode::kWaveletLookup) {
        // The lookup mode's light is the split light's projection (light_tree.h): every node's
        // integral, consistent down to the leaves, so the triple product with its leaf means
        // (sources included) is what the fused traversal must reproduce.
        const LightProjection p = project_light(k.lookup_light, hb, s.rotation);
        auto mean = [&](uint32_t node) { return p.integral(node) / tree.area(node); };
        b = runtime::triple_sparse_lookup<glm::dvec3, double>(hb, mean, V, R);
        for (uint32_t t = 0; t < tree.leaf_count(); ++t)
          lmeans.push_back(glm::abs(mean(tree.leaf_node(t))));
      } else if (o.mode == ShadingMode::kWaveletTable) {
        const std::vector<glm::dvec3> d = dense_light(k, s, scene.level);
        b = runtime::triple_sparse_dense_light<glm::dvec3, double>(hb, d, V, R);
        std::vector<std::vector<double>> ch(3, std::vector<double>(d.size()));
        for (size_t q = 0; q < d.size(); ++q)
          for (int c3 = 0; c3 < 3; ++c3) ch[size_t(c3)][q] = d[q][c3];
        std::vector<std::vector<double>> m(3);
        for (int c3 = 0; c3 < 3; ++c3) m[size_t(c3)] = hb.synthesise_means(ch[size_t(c3)]);
        for (uint32_t t = 0; t < tree.leaf_count(); ++t)
          lmeans.push_back(glm::abs(glm::dvec3(m[0][t], m[1][t], m[2][t])));
      }
      const std::vector<double> vm = abs_means(V), rm = abs_means(R);
      glm::dvec3 sc(0.0);
      for (uint32_t t = 0; t < tree.leaf_count(); ++t)
        sc += tree.leaf_areas()[t] * vm[t] * rm[t] * lmeans[t];
      ref.value += c * b;
      ref.scale += glm::abs(c) * sc;
    }
  }
  return ref;
}

// Calls fn(x, y, sample) at every covered pixel of the grid x0, x0 + dx, ... by y0, y0 + dy, ...
template <class Fn>
void for_each_sample(const KernelData& k, const gpu::RenderFrame& f, const IdBuffer& ids, int x0,
                     int y0, int dx, int dy, Fn&& fn) {
  for (int y = y0; y < ids.height; y += dy) {
    for (int x = x0; x < ids.width; x += dx) {
      const uint32_t id = ids.at(x, y);
      if (id == 0) continue;
      fn(x, y, surface_sample(k, id - 1, camera_ray(f, x + 0.5f, y + 0.5f)));
    }
  }
}

void check_mode(ShadingOptions o) {
  Fixture& fx = fixture();
  const runtime::ImageSpec spec = small_spec();
  const gpu::RenderFrame f = runtime::make_render_frame(fx.scene, o, spec);
  const KernelData k = kernel(fx.scene, fx.basis, f, o);
  const IdBuffer ids = rasterize(fx.scene.vertices, fx.scene.triangles, f, near_plane(fx.scene));
  int checked = 0;
  double worst = 0.0;
  for_each_sample(k, f, ids, 2, 1, 5, 4, [&](int x, int y, const SurfaceSample& s) {
    const TexelBlend tx = texel_blend(k, s);
    const RhoBlend rb = rho_blend(k, s);
    const glm::dvec3 got(shade_wavelet(k, s, tx, rb));
    const Reference ref = reference(fx.scene, k, s, tx, rb, o);
    for (int c = 0; c < 3; ++c) {
      const double err = std::fabs(got[c] - ref.value[c]) / std::max(ref.scale[c], 1e-12);
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-4) << x << "," << y << " channel " << c << ": " << got[c] << " vs "
                           << ref.value[c];
    }
    ++checked;
  });
  EXPECT_GT(checked, 20);
  ::testing::Test::RecordProperty("worst_relative_to_scale", std::to_string(worst));
}

TEST(Evaluator, WaveletLookupEqualsTheReferenceTripleProduct) {
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletLookup;
  o.env_rotation_deg = 40;
  check_mode(o);
  o.texel_filter = runtime::TexelFilter::kNearest;
  o.node_cap = 12;
  check_mode(o);
}

// The ground is flat (one normal, one frame tangent) and the sphere is not, so the lookup mode
// shares the ground's light (light_tree.h pack_shared_lights) and every ground sample reads it,
// while sphere samples tap the remainder themselves. Both must shade as without the shared light,
// to the rounding that TRILLIUM_SHARED_ROTATION_EPSILON allows (the ground samples' rotations
// come from interpolated vertex attributes, equal to the shared one to an ulp or so).
TEST(Evaluator, FlatSurfacesReadTheirSharedLight) {
  Fixture& fx = fixture();
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletLookup;
  o.env_rotation_deg = 40;
  const runtime::ImageSpec spec = small_spec();
  const gpu::RenderFrame f = runtime::make_render_frame(fx.scene, o, spec);
  EXPECT_EQ(flat_surface_rotations(f, fx.scene.vertices, fx.scene.triangles).size(), 1u);
  const KernelData k = kernel(fx.scene, fx.basis, f, o);
  ASSERT_FALSE(k.lookup_light.shared.empty());
  KernelData plain = k;
  plain.lookup_light.shared = {};
  const IdBuffer ids = rasterize(fx.scene.vertices, fx.scene.triangles, f, near_plane(fx.scene));
  int shared = 0, own = 0;
  double worst = 0.0;
  for (int y = 0; y < ids.height; ++y) {
    for (int x = 0; x < ids.width; ++x) {
      const uint32_t id = ids.at(x, y);
      if (id == 0u) continue;
      const glm::vec3 dir = camera_ray(f, (float(x) + 0.5f) / float(f.target.ssaa),
                                       (float(y) + 0.5f) / float(f.target.ssaa));
      const SurfaceSample s = surface_sample(k, id - 1u, dir);
      const glm::uvec4 t = fx.scene.triangles[id - 1u];
      const bool ground = fx.scene.vertices[t.x].normal.y > 0.999f &&
                          fx.scene.vertices[t.y].normal.y > 0.999f &&
                          fx.scene.vertices[t.z].normal.y > 0.999f;
      const bool reads = shared_light_at(k.lookup_light, s.visibility_rotation) >= 0;
      (reads ? shared : own) += 1;
      if (!ground) {
        EXPECT_FALSE(reads) << x << "," << y;
      }
      const glm::uvec2 next = next_sample_ids(ids, x, y);
      const glm::vec4 a = shade_sample(k, id, uint32_t(x), uint32_t(y), next);
      const glm::vec4 b = shade_sample(plain, id, uint32_t(x), uint32_t(y), next);
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, double(std::fabs(a[c] - b[c])) / (std::fabs(b[c]) + 1e-3));
      }
    }
  }
  std::printf("[shared light] %d samples read it, %d their own; worst relative change %.2e\n",
              shared, own, worst);
  EXPECT_GT(shared, 100);
  EXPECT_GT(own, 100);
  EXPECT_LE(worst, 1e-5);
}

TEST(Evaluator, WaveletTableEqualsTheReferenceTripleProduct) {
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletTable;
  o.env_rotation_deg = -25;
  check_mode(o);
  o.table_lookup = runtime::TableLookup::kNearest;
  o.light = 1;
  check_mode(o);
}

TEST(Evaluator, PaperModeEqualsTheDenseScalingProduct) {
  Fixture& fx = fixture();
  for (int level : {1, 2}) {
    ShadingOptions o;
    o.mode = ShadingMode::kPaper;
    o.paper_level = level;
    const runtime::ImageSpec spec = small_spec();
    const gpu::RenderFrame f = runtime::make_render_frame(fx.scene, o, spec);
    const KernelData k = kernel(fx.scene, fx.basis, f, o);
    const IdBuffer ids = rasterize(fx.scene.vertices, fx.scene.triangles, f, near_plane(fx.scene));
    const basis::HaarBasis& hb = basis::HaarBasis::at_level(level);
    std::vector<double> inv(hb.size());
    for (uint32_t t = 0; t < hb.size(); ++t) inv[t] = 1.0 / std::sqrt(hb.tree().leaf_areas()[t]);
    const runtime::PaperData& pd = fx.scene.paper_data(level);
    int checked = 0;
    for_each_sample(k, f, ids, 2, 1, 5, 5, [&](int x, int y, const SurfaceSample& s) {
      const TexelBlend tx = texel_blend(k, s);
      const RhoBlend rb = rho_blend(k, s);
      const glm::dvec3 got(shade_paper(k, s, tx, rb));
      // Blended leaf scaling coefficients, then the dense scaling form in double.
      const runtime::RotationBlend rot = runtime::rotation_lookup(*k.rotations, s.rotation, true);
      std::vector<glm::dvec3> L(hb.size(), glm::dvec3(0.0));
      std::vector<double> V(hb.size(), 0.0);
      std::vector<glm::dvec3> R(hb.size(), glm::dvec3(0.0));
      glm::dvec3 scale(0.0);
      for (uint32_t t = 0; t < hb.size(); ++t) {
        for (int e = 0; e < rot.count; ++e) {
          const float* lt =
              k.light_floats.data() + size_t(rot.sample[size_t(e)]) * f.table_layout.stride + 3 * t;
          L[t] += glm::dvec3(lt[0], lt[1], lt[2]) * double(rot.weight[size_t(e)]);
        }
        for (int i = 0; i < tx.count; ++i) {
          const uint32_t w = pd.words[pd.words[s.atlas] + tx.item[i] * (hb.size() / 2) + t / 2];
          V[t] +=
              double((t & 1) ? glm::unpackHalf2x16(w).y : glm::unpackHalf2x16(w).x) * tx.weight[i];
        }
        for (int j = 0; j < rb.count; ++j) {
          const uint32_t w =
              pd.words[pd.words[fx.scene.visibility.size()] + rb.item[j] * hb.size() + t];
          R[t] += glm::dvec3(rb.weight[j]) * double(std::bit_cast<float>(w));
        }
        scale += glm::abs(L[t] * V[t] * R[t]) * inv[t];
      }
      glm::dvec3 ref(0.0);
      for (uint32_t t = 0; t < hb.size(); ++t) ref += L[t] * (V[t] * R[t] * inv[t]);
      // The same sum through tests/support's triple products, channel by channel.
      for (int c = 0; c < 3; ++c) {
        std::vector<double> lc(hb.size()), rc(hb.size());
        for (uint32_t t = 0; t < hb.size(); ++t) lc[t] = L[t][c], rc[t] = R[t][c];
        const double r = runtime::triple_dense_scaling<double, double>(inv, lc, V, rc);
        EXPECT_NEAR(r, ref[c], 1e-12 * std::max(1.0, scale[c]));
        EXPECT_LE(std::fabs(got[c] - r), 1e-4 * std::max(scale[c], 1e-12)) << x << "," << y;
      }
      ++checked;
    });
    EXPECT_GT(checked, 10);
  }
}

// The energy correction (format/conventions/view_grid.h): the blend of a lobe's slices has,
// whatever the view, the lobe's weight times its albedo at the view (the sphere's constant
// Phong weight 0.25), where the bare bilinear blend has the blend of the slice energies.
TEST(Evaluator, SliceBlendHasTheLobesAlbedoAtTheView) {
  Fixture& fx = fixture();
  ShadingOptions o;
  const gpu::RenderFrame f = runtime::make_render_frame(fx.scene, o, small_spec());
  const KernelData k = kernel(fx.scene, fx.basis, f, o);
  const IdBuffer ids = rasterize(fx.scene.vertices, fx.scene.triangles, f, near_plane(fx.scene));
  const runtime::LobeData& phong = fx.scene.lobes.at(1);
  ASSERT_EQ(phong.albedo.size(), 19u);
  ASSERT_EQ(phong.slice_energy.size(), phong.slice_count());
  int checked = 0;
  double corrected = 0;
  for_each_sample(k, f, ids, 0, 0, 2, 2, [&](int x, int y, const SurfaceSample& s) {
    if (s.material != 0) return;  // the sphere: constant weights
    const RhoBlend rb = rho_blend(k, s);
    double got = 0, bare = 0;
    for (int j = 0; j < rb.count; ++j) {
      if (rb.item[j] < phong.first_item) continue;
      got += double(rb.weight[j].x) * phong.slice_energy[rb.item[j] - phong.first_item];
    }
    const conventions::SliceWeights sw = conventions::slice_weights(glm::dvec3(s.view), 3);
    for (int q = 0; q < 4; ++q) bare += 0.25 * sw.weight[q] * phong.slice_energy[sw.slice[q]];
    const double want = 0.25 * conventions::albedo_at(phong.albedo.data(), 19, glm::dvec3(s.view));
    EXPECT_NEAR(got, want, 2e-5 * want) << x << "," << y;
    corrected = std::max(corrected, std::fabs(bare / want - 1));
    ++checked;
  });
  EXPECT_GT(checked, 30);
  // The correction does something here: the crude 3 x 3 grid's bare blend is off by percents.
  EXPECT_GT(corrected, 0.01);
  std::cout << "3 x 3 Phong grid: bare blend up to " << corrected * 100 << " % off the albedo\n";
}

TEST(Evaluator, WhiteFurnaceGivesTheAlbedoInEveryMode) {
  testing::AnalyticSceneOptions fo;
  fo.furnace = true;
  runtime::ResidentScene scene = testing::analytic_resident_scene(fo);
  CpuEvaluator ev(scene);
  for (ShadingMode m :
       {ShadingMode::kPaper, ShadingMode::kWaveletLookup, ShadingMode::kWaveletTable}) {
    for (int light : {0, 1}) {
      if (m == ShadingMode::kWaveletLookup && light == 1) continue;  // light 1 has no map
      ShadingOptions o;
      o.mode = m;
      o.light = light;
      o.env_rotation_deg = 70;
      const image::Image img = ev.render(o, small_spec(24, 18));
      int covered = 0;
      for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
          if (img.at(x, y, 3) < 1.0f) continue;
          ++covered;
          for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(img.at(x, y, c), 0.5, 5e-3)
                << runtime::shading_mode_name(m) << " light " << light << " at " << x << "," << y;
          }
        }
      }
      EXPECT_GT(covered, 100);
    }
  }
}

TEST(Evaluator, SupersamplingIsTheBoxAverageOfTheLargerImage) {
  CpuEvaluator ev(fixture().scene);
  ShadingOptions o;
  runtime::ImageSpec a = small_spec(20, 15), b = small_spec(40, 30);
  a.ssaa = 2;
  const image::Image small = ev.render(o, a), large = ev.render(o, b);
  for (int y = 0; y < 15; ++y) {
    for (int x = 0; x < 20; ++x) {
      for (int c = 0; c < 4; ++c) {
        double sum = 0;
        for (int q = 0; q < 4; ++q) sum += large.at(2 * x + q % 2, 2 * y + q / 2, c);
        EXPECT_NEAR(small.at(x, y, c), sum / 4, 1e-5 * std::max(1.0, std::fabs(sum)))
            << x << "," << y;
      }
    }
  }
}

TEST(Evaluator, BackgroundIsTheEnvironmentOrBlack) {
  runtime::ResidentScene& scene = fixture().scene;
  CpuEvaluator ev(scene);
  ShadingOptions o;
  o.intensity = 2.0;
  o.env_rotation_deg = 90;
  runtime::ImageSpec spec = small_spec(16, 12);
  spec.camera.position = {0, 5, 0.01};
  spec.camera.target = {0, 10, 0};  // looking up: sky only
  const image::Image img = ev.render(o, spec);
  const gpu::RenderFrame f = runtime::make_render_frame(scene, o, spec);
  const auto& chain = scene.lights[0].chain;
  for (int y = 0; y < 12; y += 3) {
    for (int x = 0; x < 16; x += 3) {
      EXPECT_EQ(img.at(x, y, 3), 0.0f);
      const glm::dvec3 d(camera_ray(f, x + 0.5f, y + 0.5f));
      const glm::dvec3 m = conventions::rotate_y(d, 90.0);
      const glm::dvec2 uv = conventions::octahedral_uv(m);
      const int n = chain.size(0);
      const glm::vec3 t =
          chain.texel(0, std::min(int(uv.x * n), n - 1), std::min(int(uv.y * n), n - 1));
      EXPECT_NEAR(img.at(x, y, 0), 2.0 * t.x, 1e-5);
    }
  }
  o.background = runtime::Background::kBlack;
  const image::Image black = ev.render(o, spec);
  for (float v : black.data) EXPECT_EQ(v, 0.0f);
}

TEST(Evaluator, AnyThreadCountGivesTheSameBytes) {
  CpuEvaluator ev(fixture().scene);
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletTable;
  image::Image one, all;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = ev.render(o, small_spec());
  }
  all = ev.render(o, small_spec());
  EXPECT_EQ(one.data, all.data);
}

}  // namespace
}  // namespace trillium::cpu
