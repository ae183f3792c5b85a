// GLSL triple products (shaders/triple_product.glsl) against the CPU forms of tests/support,
// in float and in double, on the same inputs.
//
// Inputs per level 1..6: V and rho random sparse functions (k log-uniform in 1..256 nodes each,
// clustered subtrees and every depth, magnitudes 10^±1), stored in the GPU sparse-set layout
// with several bands (so the shader merges bands); RGB lights of random sparsity served as a
// mean pyramid (lookup form) or a dense coefficient vector (dense-light form).
//
// Tolerance: per colour channel c, |B_gpu - B_ref| <= 1e-4 * S_c with S_c = sum_t a_t
// |L_c,t V_t rho_t| (the integrand scale over the leaves, as in tests/runtime/triple), for the
// CPU float form and the CPU double form alike. The CPU forms see exactly the floats the shader
// decodes (gpu::decode_item), the double form those values widened.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "format/basis/haar_basis.h"
#include "runtime/gl/program.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/gpu/sparse_set.h"
#include "tests/runtime/gl/gl_test_context.h"
#include "tests/runtime/gpu/gpu_test_support.h"
#include "tests/support/triple_product.h"

namespace trillium::gpu {
namespace {

using basis::HaarBasis;
using basis::SparseWavelets;
using basis::SparseWaveletsF;
using format::Encoding;

constexpr double kTolerance = 1e-4;

struct Light {
  std::array<SparseWavelets, 3> channel;
  std::vector<std::vector<double>> leaf_means;  // [channel][leaf]
  std::vector<glm::dvec3> pyramid;              // by tree node id
  std::vector<glm::dvec3> dense;                // by coefficient index
  std::vector<glm::vec3> pyramid_f, dense_f;    // as uploaded
};

struct Problem {
  const HaarBasis* b = nullptr;
  std::vector<int> band_edges;
  Encoding encoding = Encoding::kFloat32;
  SparseSetLayout v_set, r_set;
  std::vector<SparseWaveletsF> vf, rf;  // as the shader decodes them
  std::vector<Light> lights;
  std::vector<glm::uvec4> cases;  // (v item, rho item, light, 0)
  std::vector<glm::dvec3> scale;  // S_c per case
};

std::vector<int> band_edges_for(int level) {
  switch (level) {
    case 1:
      return {0, 1};
    case 2:
      return {0, 1, 2};
    case 3:
      return {0, 1, 3};
    case 4:
      return {0, 2, 3, 4};
    case 5:
      return {0, 2, 4, 5};
    default:
      return {0, 2, 4, level};
  }
}

Problem make_problem(int level, int count, Encoding encoding, uint64_t seed, size_t k_min = 1) {
  std::mt19937_64 rng(seed);
  Problem p;
  p.b = &HaarBasis::at_level(level);
  const HaarBasis& b = *p.b;
  p.band_edges = band_edges_for(level);
  p.encoding = encoding;
  auto k = [&] { return std::max(k_min, testing::random_k(rng)); };
  std::vector<SparseWaveletsF> v_in, r_in;
  for (int i = 0; i < count; ++i) {
    v_in.push_back(basis::convert<float>(testing::random_function(b, rng, k(), 1.0)));
    r_in.push_back(basis::convert<float>(testing::random_function(b, rng, k(), 1.0)));
  }
  p.v_set = layout_coefficient_set(format::encode_set(level, v_in, encoding, p.band_edges, false));
  p.r_set = layout_coefficient_set(format::encode_set(level, r_in, encoding, p.band_edges, false));
  for (int i = 0; i < count; ++i) {
    p.vf.push_back(decode_item(p.v_set, uint32_t(i)));
    p.rf.push_back(decode_item(p.r_set, uint32_t(i)));
  }
  for (int l = 0; l < 4; ++l) {
    Light light;
    std::vector<std::vector<double>> dense(3);
    for (int c = 0; c < 3; ++c) {
      light.channel[c] = testing::random_function(b, rng, k(), 1.0, true);
      dense[c] = basis::densify(b, light.channel[c]);
      light.leaf_means.push_back(b.synthesise_means(dense[c]));
    }
    std::vector<std::vector<double>> pyr(3);
    for (int c = 0; c < 3; ++c) pyr[c] = b.mean_pyramid(light.leaf_means[c]);
    light.pyramid.resize(pyr[0].size());
    for (size_t n = 0; n < pyr[0].size(); ++n) light.pyramid[n] = {pyr[0][n], pyr[1][n], pyr[2][n]};
    light.dense.resize(dense[0].size());
    for (size_t n = 0; n < dense[0].size(); ++n) {
      light.dense[n] = {dense[0][n], dense[1][n], dense[2][n]};
    }
    light.pyramid_f.assign(light.pyramid.begin(), light.pyramid.end());
    light.dense_f.assign(light.dense.begin(), light.dense.end());
    p.lights.push_back(std::move(light));
  }
  const auto areas = b.tree().leaf_areas();
  for (int i = 0; i < count; ++i) {
    const uint32_t li = uint32_t(i % 4);
    p.cases.push_back({uint32_t(i), uint32_t(i), li, 0u});
    const auto vm = b.synthesise_means(basis::densify(b, basis::convert<double>(p.vf[size_t(i)])));
    const auto rm = b.synthesise_means(basis::densify(b, basis::convert<double>(p.rf[size_t(i)])));
    glm::dvec3 s(0.0);
    for (size_t t = 0; t < areas.size(); ++t) {
      const double vr = areas[t] * std::fabs(vm[t] * rm[t]);
      for (int c = 0; c < 3; ++c) s[c] += vr * std::fabs(p.lights[li].leaf_means[size_t(c)][t]);
    }
    p.scale.push_back(s);
  }
  return p;
}

enum class Form { kLookup, kDenseLight };

const char* form_name(Form f) {
  return f == Form::kLookup ? "lookup" : "dense-light";
}

// Problems have at most 3 bands; one program per form serves every level (llvmpipe compiles a
// program's machine code on its first dispatch, which dominates these tests' run time).
gl::Program parity_program(const gl::ShaderLibrary& lib, Form form) {
  const std::vector<gl::Define> defines = {
      {form == Form::kLookup ? "TRILLIUM_TRIPLE_LOOKUP" : "TRILLIUM_TRIPLE_DENSE_LIGHT", ""},
      {"TRILLIUM_SPARSE_BANDS", "3"}};
  return gl::Program::compute(lib, "triple_parity.comp.glsl", defines);
}

std::vector<glm::vec3> run_gpu(const gl::Program& program, const Problem& p, Form form) {
  if (p.band_edges.size() - 1 > 3) throw std::logic_error("parity program reads 3 bands");
  const GpuBasisTables tables(build_basis_tables(*p.b));
  const GpuSparseSet v(p.v_set), r(p.r_set);
  std::vector<glm::vec4> light;
  const size_t stride =
      form == Form::kLookup ? p.lights[0].pyramid.size() : p.lights[0].dense.size();
  for (const Light& l : p.lights) {
    for (const glm::vec3& x : form == Form::kLookup ? l.pyramid_f : l.dense_f) {
      light.emplace_back(x, 0.0f);
    }
  }
  const gl::Buffer cases = gl::Buffer::from(std::span<const glm::uvec4>(p.cases));
  const gl::Buffer lights = gl::Buffer::from(std::span<const glm::vec4>(light));
  const gl::Buffer results(p.cases.size() * sizeof(glm::vec4), 0);
  tables.bind();
  v.bind(TRILLIUM_SET_V);
  r.bind(TRILLIUM_SET_RHO);
  cases.bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  lights.bind_storage(TRILLIUM_BINDING_FIRST_FREE + 1);
  results.bind_storage(TRILLIUM_BINDING_FIRST_FREE + 2);
  program.set("u_case_count", uint32_t(p.cases.size()));
  program.set("u_light_stride", uint32_t(stride));
  program.dispatch(uint32_t((p.cases.size() + 31) / 32));
  const auto out = results.read_all<glm::vec4>();
  std::vector<glm::vec3> rgb;
  for (const glm::vec4& x : out) rgb.emplace_back(x);
  return rgb;
}

struct Agreement {
  double vs_float = 0.0, vs_double = 0.0;  // max |gpu - ref| / S over cases and channels
  double float_vs_double = 0.0;
  int products = 0;
};

Agreement compare(const Problem& p, Form form, const std::vector<glm::vec3>& gpu) {
  const HaarBasis& b = *p.b;
  Agreement a;
  for (size_t i = 0; i < p.cases.size(); ++i) {
    const Light& light = p.lights[p.cases[i].z];
    const SparseWaveletsF& vf = p.vf[i];
    const SparseWaveletsF& rf = p.rf[i];
    const SparseWavelets vd = basis::convert<double>(vf), rd = basis::convert<double>(rf);
    glm::vec3 cpu_f;
    glm::dvec3 cpu_d;
    if (form == Form::kLookup) {
      cpu_f = runtime::triple_sparse_lookup<glm::vec3, float>(
          b, [&](uint32_t n) { return light.pyramid_f[n]; }, vf, rf);
      cpu_d = runtime::triple_sparse_lookup<glm::dvec3, double>(
          b, [&](uint32_t n) { return light.pyramid[n]; }, vd, rd);
    } else {
      cpu_f = runtime::triple_sparse_dense_light<glm::vec3, float>(
          b, std::span<const glm::vec3>(light.dense_f), vf, rf);
      cpu_d = runtime::triple_sparse_dense_light<glm::dvec3, double>(
          b, std::span<const glm::dvec3>(light.dense), vd, rd);
    }
    for (int c = 0; c < 3; ++c) {
      const double s = std::max(p.scale[i][c], 1e-300);
      a.vs_float = std::max(a.vs_float, std::fabs(double(gpu[i][c]) - double(cpu_f[c])) / s);
      a.vs_double = std::max(a.vs_double, std::fabs(double(gpu[i][c]) - cpu_d[c]) / s);
      a.float_vs_double = std::max(a.float_vs_double, std::fabs(double(cpu_f[c]) - cpu_d[c]) / s);
    }
    ++a.products;
  }
  return a;
}

using gl::testing::GlTest;

TEST_F(GlTest, GlslTripleProductsMatchTheCpuFormsAtLevels1To6) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program programs[] = {parity_program(lib, Form::kLookup),
                                  parity_program(lib, Form::kDenseLight)};
  int total = 0;
  for (int level = 1; level <= 6; ++level) {
    const int count = level == 1 ? 100 : 180;
    const Problem p = make_problem(level, count, Encoding::kFloat32, 1000 + uint64_t(level));
    for (Form form : {Form::kLookup, Form::kDenseLight}) {
      const Agreement a = compare(p, form, run_gpu(programs[int(form)], p, form));
      total += a.products;
      std::printf(
          "level %d %-11s %4d products: max |gpu - cpu float| / S = %.2e, "
          "|gpu - cpu double| / S = %.2e (cpu float vs double %.2e)\n",
          level, form_name(form), a.products, a.vs_float, a.vs_double, a.float_vs_double);
      EXPECT_LE(a.vs_float, kTolerance) << "level " << level << ", " << form_name(form);
      EXPECT_LE(a.vs_double, kTolerance) << "level " << level << ", " << form_name(form);
    }
  }
  EXPECT_GE(total, 2000);  // 1000 per form
}

TEST_F(GlTest, GlslDecodesEveryArchiveEncodingLikeTheCpuMirror) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program programs[] = {parity_program(lib, Form::kLookup),
                                  parity_program(lib, Form::kDenseLight)};
  for (Encoding e : {Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    for (int level : {3, 5}) {
      const Problem p = make_problem(level, 48, e, 77 + uint64_t(level) * 10 + uint64_t(e));
      for (Form form : {Form::kLookup, Form::kDenseLight}) {
        const Agreement a = compare(p, form, run_gpu(programs[int(form)], p, form));
        EXPECT_LE(a.vs_float, kTolerance)
            << "encoding " << int(e) << " level " << level << " " << form_name(form);
        EXPECT_LE(a.vs_double, kTolerance)
            << "encoding " << int(e) << " level " << level << " " << form_name(form);
      }
    }
  }
}

// The comparison above can fail: each deliberate mistake in the shader is caught (one form
// per mutation where both would catch it, to keep the run short).
TEST_F(GlTest, ParityCatchesDeliberatelyBrokenShaders) {
  struct Mutation {
    const char* what;
    const char* from;
    const char* to;
    Form form;
  };
  const Mutation mutations[] = {
      {"sign of a mean term", "f0 * (G.x * hm + H.x * gm)", "f0 * (G.x * hm - H.x * gm)",
       Form::kDenseLight},
      {"one T entry", "vec3 c12 = vec3(tb.x, tb.w, t122);", "vec3 c12 = vec3(tb.x, tb.w, t222);",
       Form::kLookup},
      {"push-down weight", "coeff.y * p.y", "coeff.y * p.x", Form::kDenseLight},
      {"lookup analysis weight", "cm[1] * (p1.x * a.y)", "cm[1] * (p1.x * a.x)", Form::kLookup},
      {"dense light path", "lm = trillium_push_down3(node, c, lm,",
       "lm = trillium_push_down3(node, 0u, lm,", Form::kDenseLight},
  };
  // Dense overlapping lists at level 3 (420 wavelets) so every term is exercised.
  const Problem p = make_problem(3, 40, Encoding::kFloat32, 4242, 64);
  const gl::ShaderLibrary good = gl::testing::test_library();
  for (Form form : {Form::kLookup, Form::kDenseLight}) {
    ASSERT_LE(compare(p, form, run_gpu(parity_program(good, form), p, form)).vs_double, kTolerance);
  }
  for (const Mutation& m : mutations) {
    gl::ShaderLibrary lib = good;
    std::string src = lib.source("triple_product.glsl");
    const size_t at = src.find(m.from);
    ASSERT_NE(at, std::string::npos) << "mutation site gone: " << m.from;
    src.replace(at, std::string(m.from).size(), m.to);
    lib.add("triple_product.glsl", src);
    const Agreement a = compare(p, m.form, run_gpu(parity_program(lib, m.form), p, m.form));
    std::printf("mutation \"%s\" (%s form): max |gpu - cpu double| / S = %.2e\n", m.what,
                form_name(m.form), a.vs_double);
    EXPECT_GT(a.vs_double, kTolerance)
        << m.what << " not caught in the " << form_name(m.form) << " form";
  }
}

}  // namespace
}  // namespace trillium::gpu
