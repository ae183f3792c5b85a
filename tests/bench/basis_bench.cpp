// Benchmarks of the spherical basis and the triple products, quality beside time.
//
// Test functions at level 5 (20,480 leaves), in a local frame with +Z the normal:
//   L    sky (1 + 0.5 y) plus a sun of 0.5 deg radius and 1e4 times the sky's radiance
//   V    the upper hemisphere minus two box-shaped occluders (a visibility function)
//   rho  a normalised Phong lobe (n = 64) about a reflection direction, times cos(theta)
// Each is truncated to its k largest nodes; "rel_err" is the product's error against the
// brute-force integral of the untruncated functions, "L2_L/V/rho" their truncation errors.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"
#include "format/basis/sparse_wavelets.h"
#include "tests/support/triple_product.h"

namespace {

using namespace trillium;

constexpr double kPi = 3.14159265358979323846;

double sky_sun(const glm::dvec3& d) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.4, 0.3, 0.8));
  const double cos_r = std::cos(0.5 * kPi / 180.0);
  return 1.0 + 0.5 * d.y + (glm::dot(d, sun) > cos_r ? 1e4 : 0.0);
}
double visibility(const glm::dvec3& d) {
  if (d.z <= 0) return 0.0;
  if (d.x > 0.2 && d.x < 0.7 && d.y > -0.3 && d.y < 0.4 && d.z < 0.6) return 0.0;
  if (d.x < -0.5 && d.y > 0.1 && d.z < 0.5) return 0.0;
  return 1.0;
}
double phong_lobe(const glm::dvec3& d) {
  if (d.z <= 0) return 0.0;
  const glm::dvec3 r = glm::normalize(glm::dvec3(0.3, 0.2, 0.9));
  const double c = std::max(0.0, glm::dot(d, r));
  return (64 + 2) / (2 * kPi) * std::pow(c, 64) * d.z;
}

struct Scene {
  const basis::HaarBasis* b;
  std::vector<double> lm, vm, rm;  // leaf means
  std::vector<double> lc, vc, rc;  // dense coefficients
  std::vector<double> l_pyramid;
  double exact;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.b = &basis::HaarBasis::at_level(5);
    const auto& t = s.b->tree();
    // 8 x 8 sub-triangles per leaf; the sun is small, so supersample it harder.
    s.lm = basis::project_leaf_means(t, sky_sun, 16);
    s.vm = basis::project_leaf_means(t, visibility, 8);
    s.rm = basis::project_leaf_means(t, phong_lobe, 8);
    s.lc = s.b->analyse_means(s.lm);
    s.vc = s.b->analyse_means(s.vm);
    s.rc = s.b->analyse_means(s.rm);
    s.l_pyramid = s.b->mean_pyramid(s.lm);
    s.exact = runtime::triple_brute_force<double, double>(t, s.lm, s.vm, s.rm);
    return s;
  }();
  return s;
}

void BM_ForwardTransform(benchmark::State& st) {
  const auto& b = basis::HaarBasis::at_level(static_cast<int>(st.range(0)));
  std::vector<double> x(b.size(), 1.0), c(b.size());
  std::mt19937_64 rng(1);
  for (double& v : x) v = std::uniform_real_distribution<double>(0, 1)(rng);
  for (auto _ : st) {
    b.forward(x, c);
    benchmark::DoNotOptimize(c.data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * b.size());
  st.counters["coeffs"] = b.size();
}
BENCHMARK(BM_ForwardTransform)->Arg(3)->Arg(5)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_InverseTransformFloat(benchmark::State& st) {
  const auto& b = basis::HaarBasis::at_level(static_cast<int>(st.range(0)));
  std::vector<float> c(b.size(), 0.5f), x(b.size());
  for (auto _ : st) {
    b.inverse(c, x);
    benchmark::DoNotOptimize(x.data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * b.size());
}
BENCHMARK(BM_InverseTransformFloat)->Arg(5)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_PointLocation(benchmark::State& st) {
  const auto& t = basis::GeodesicTree::at_level(static_cast<int>(st.range(0)));
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  std::vector<glm::dvec3> dirs(4096);
  for (auto& d : dirs) d = {g(rng), g(rng), g(rng)};
  size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(t.locate_leaf(dirs[i++ & 4095]));
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_PointLocation)->Arg(5)->Arg(7);

struct Truncated {
  basis::SparseWavelets l, v, r;
  double err_l, err_v, err_r;
};
Truncated truncate(size_t k) {
  const Scene& s = scene();
  Truncated t;
  basis::Truncation a, b, c;
  t.l = basis::keep_largest(*s.b, s.lc, k, &a);
  t.v = basis::keep_largest(*s.b, s.vc, k, &b);
  t.r = basis::keep_largest(*s.b, s.rc, k, &c);
  t.err_l = a.relative_error(), t.err_v = b.relative_error(), t.err_r = c.relative_error();
  return t;
}
void quality(benchmark::State& st, const Truncated& t, double value) {
  st.counters["rel_err"] = std::fabs(value - scene().exact) / scene().exact;
  st.counters["L2_L"] = t.err_l;
  st.counters["L2_V"] = t.err_v;
  st.counters["L2_rho"] = t.err_r;
}

void BM_TripleSparse(benchmark::State& st) {
  const Truncated t = truncate(size_t(st.range(0)));
  const auto& b = *scene().b;
  double v = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(v = runtime::triple_sparse<double, double>(b, t.l, t.v, t.r));
  quality(st, t, v);
}
void BM_TripleSparseFloat(benchmark::State& st) {
  const Truncated t = truncate(size_t(st.range(0)));
  const auto& b = *scene().b;
  const auto l = basis::convert<float>(t.l), v = basis::convert<float>(t.v),
             r = basis::convert<float>(t.r);
  float x = 0;
  for (auto _ : st) benchmark::DoNotOptimize(x = runtime::triple_sparse<float, float>(b, l, v, r));
  quality(st, t, x);
}
void BM_TripleDenseLight(benchmark::State& st) {
  const Truncated t = truncate(size_t(st.range(0)));
  const Scene& s = scene();
  double v = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        v = runtime::triple_sparse_dense_light<double, double>(*s.b, s.lc, t.v, t.r));
  }
  quality(st, t, v);
  st.counters["L2_L"] = 0;  // the light is not truncated in this form
}
void BM_TripleLookup(benchmark::State& st) {
  const Truncated t = truncate(size_t(st.range(0)));
  const Scene& s = scene();
  const double* pyr = s.l_pyramid.data();
  double v = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(v = runtime::triple_sparse_lookup<double, double>(
                                 *s.b, [pyr](uint32_t n) { return pyr[n]; }, t.v, t.r));
  }
  quality(st, t, v);
  st.counters["L2_L"] = 0;
}
BENCHMARK(BM_TripleSparse)->Arg(32)->Arg(80)->Arg(128)->Arg(256);
BENCHMARK(BM_TripleSparseFloat)->Arg(32)->Arg(80)->Arg(128)->Arg(256);
BENCHMARK(BM_TripleDenseLight)->Arg(32)->Arg(80)->Arg(128)->Arg(256);
BENCHMARK(BM_TripleLookup)->Arg(32)->Arg(80)->Arg(128)->Arg(256);

// The paper's dense scaling product: all 20 * 4^l scaling coefficients at level l.
void BM_TripleDenseScaling(benchmark::State& st) {
  const int l = static_cast<int>(st.range(0));
  const Scene& s = scene();
  const auto& tree = basis::GeodesicTree::at_level(l);
  const auto lm = basis::coarsen_leaf_means(s.lm, 5, l), vm = basis::coarsen_leaf_means(s.vm, 5, l),
             rm = basis::coarsen_leaf_means(s.rm, 5, l);
  std::vector<float> inv(tree.leaf_count()), lc(inv.size()), vc(inv.size()), rc(inv.size());
  for (size_t t = 0; t < inv.size(); ++t) {
    const double a = tree.leaf_areas()[t];
    inv[t] = float(1 / std::sqrt(a));
    lc[t] = float(std::sqrt(a) * lm[t]), vc[t] = float(std::sqrt(a) * vm[t]),
    rc[t] = float(std::sqrt(a) * rm[t]);
  }
  float v = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(v = runtime::triple_dense_scaling<float, float>(inv, lc, vc, rc));
  }
  st.counters["coeffs"] = double(inv.size());
  st.counters["rel_err"] = std::fabs(v - s.exact) / s.exact;
}
BENCHMARK(BM_TripleDenseScaling)->Arg(1)->Arg(2)->Arg(3);

void BM_TripleBruteForce(benchmark::State& st) {
  const Scene& s = scene();
  double v = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        v = runtime::triple_brute_force<double, double>(s.b->tree(), s.lm, s.vm, s.rm));
  }
  st.counters["rel_err"] = std::fabs(v - s.exact) / s.exact;
}
BENCHMARK(BM_TripleBruteForce)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
