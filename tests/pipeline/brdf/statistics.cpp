#include "tests/pipeline/brdf/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <sstream>

#include <glm/geometric.hpp>

namespace trillium::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Series for P(a, x), good for x < a + 1.
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 100000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a, x) (modified Lentz), good for x >= a + 1.
double gamma_q_fraction(double a, double x) {
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

double simpson_step(const std::function<double(double)>& f, double a, double b, double fa,
                    double fm, double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::abs(delta) <= 15.0 * tol) return left + right + delta / 15.0;
  return simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

glm::dvec3 direction(double c, double phi) {
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  return {s * std::cos(phi), s * std::sin(phi), c};
}

// Composite 5 x 5 Simpson estimate of f over a rectangle, with error estimates per axis (the
// change when that axis alone drops to the plain 3-point rule). The rules include the
// corners and edges, so a peak the caller placed on a corner or edge is always seen.
struct Region {
  double x0, x1, y0, y1, value, error;
  bool split_x;
  bool operator<(const Region& o) const { return error < o.error; }
};

Region evaluate_region(const std::function<double(double, double)>& f, double x0, double x1,
                       double y0, double y1) {
  double v[5][5];
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) v[i][j] = f(x0 + (x1 - x0) * i / 4.0, y0 + (y1 - y0) * j / 4.0);
  static constexpr double w5[5] = {1, 4, 2, 4, 1}, w3[5] = {2, 0, 8, 0, 2};  // both / 12
  double fine = 0.0, coarse_x = 0.0, coarse_y = 0.0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      fine += w5[i] * w5[j] * v[i][j];
      coarse_x += w3[i] * w5[j] * v[i][j];
      coarse_y += w5[i] * w3[j] * v[i][j];
    }
  const double scale = (x1 - x0) * (y1 - y0) / 144.0;
  fine *= scale;
  const double ex = std::abs(fine - coarse_x * scale) / 15.0;
  const double ey = std::abs(fine - coarse_y * scale) / 15.0;
  return {x0, x1, y0, y1, fine, ex + ey, ex >= ey};
}

// Globally adaptive: always bisect the region with the largest error estimate, along the axis
// that contributes most, until the summed estimates are below tol or the budget is spent.
// (Nested 1-D adaptive rules would chase the inner rule's noise in the outer one; splitting
// along one axis resolves peaks that are narrow in one coordinate only, e.g. at the pole.)
double integrate_rect(const std::function<double(double, double)>& f, double x0, double x1,
                      double y0, double y1, double tol, int max_regions = 20000) {
  std::priority_queue<Region> q;
  const Region r0 = evaluate_region(f, x0, x1, y0, y1);
  q.push(r0);
  double total_error = r0.error;
  int regions = 1;
  while (total_error > tol && regions < max_regions) {
    const Region r = q.top();
    q.pop();
    total_error -= r.error;
    Region a, b;
    if (r.split_x) {
      const double xm = 0.5 * (r.x0 + r.x1);
      a = evaluate_region(f, r.x0, xm, r.y0, r.y1);
      b = evaluate_region(f, xm, r.x1, r.y0, r.y1);
    } else {
      const double ym = 0.5 * (r.y0 + r.y1);
      a = evaluate_region(f, r.x0, r.x1, r.y0, ym);
      b = evaluate_region(f, r.x0, r.x1, ym, r.y1);
    }
    q.push(a);
    q.push(b);
    total_error += a.error + b.error;
    ++regions;
  }
  double sum = 0.0;
  while (!q.empty()) sum += q.top().value, q.pop();
  return sum;
}

// Integral of f(cos, phi) over a (cos, phi) cell, split along the given lines first.
double integrate_cell(const std::function<double(double, double)>& f, double c0, double c1,
                      double p0, double p1, const std::vector<double>& cos_splits,
                      const std::vector<double>& phi_splits, double tol) {
  std::vector<double> cs{c0}, ps{p0};
  for (double c : cos_splits)
    if (c > c0 && c < c1) cs.push_back(c);
  for (double p : phi_splits)
    if (p > p0 && p < p1) ps.push_back(p);
  cs.push_back(c1);
  ps.push_back(p1);
  std::sort(cs.begin(), cs.end());
  std::sort(ps.begin(), ps.end());
  const double parts = double((cs.size() - 1) * (ps.size() - 1));
  double sum = 0.0;
  for (size_t i = 0; i + 1 < cs.size(); ++i)
    for (size_t j = 0; j + 1 < ps.size(); ++j)
      sum += integrate_rect(f, cs[i], cs[i + 1], ps[j], ps[j + 1], tol / parts);
  return sum;
}

void peak_splits(const std::vector<glm::dvec3>& peaks, std::vector<double>& cos_splits,
                 std::vector<double>& phi_splits) {
  for (const glm::dvec3& p : peaks) {
    const glm::dvec3 q = glm::normalize(p);
    cos_splits.push_back(q.z);
    double phi = std::atan2(q.y, q.x);
    if (phi < 0.0) phi += 2.0 * kPi;
    phi_splits.push_back(phi);
  }
}

}  // namespace

double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  return x < a + 1.0 ? gamma_p_series(a, x) : 1.0 - gamma_q_fraction(a, x);
}

double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  return x < a + 1.0 ? 1.0 - gamma_p_series(a, x) : gamma_q_fraction(a, x);
}

double adaptive_simpson(const std::function<double(double)>& f, double a, double b, double tol,
                        int max_depth) {
  if (!(b > a)) return 0.0;
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  return simpson_step(f, a, b, fa, fm, fb, whole, tol, max_depth);
}

void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[i] = -x;
    nodes[n - 1 - i] = x;
    weights[i] = weights[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

double sidak_significance(double overall, int tests) {
  return 1.0 - std::pow(1.0 - overall, 1.0 / std::max(1, tests));
}

double integrate_sphere(const std::function<double(const glm::dvec3&)>& f,
                        const std::vector<glm::dvec3>& peaks, double cos_min, int cos_bins,
                        int phi_bins, double tol_per_cell, const std::vector<double>& cos_lines) {
  std::vector<double> cos_splits = cos_lines, phi_splits;
  peak_splits(peaks, cos_splits, phi_splits);
  auto g = [&f](double c, double phi) { return f(direction(c, phi)); };
  double sum = 0.0;
  for (int ci = 0; ci < cos_bins; ++ci) {
    const double c0 = cos_min + (1.0 - cos_min) * ci / cos_bins;
    const double c1 = cos_min + (1.0 - cos_min) * (ci + 1) / cos_bins;
    for (int pi = 0; pi < phi_bins; ++pi) {
      const double p0 = 2.0 * kPi * pi / phi_bins, p1 = 2.0 * kPi * (pi + 1) / phi_bins;
      sum += integrate_cell(g, c0, c1, p0, p1, cos_splits, phi_splits, tol_per_cell);
    }
  }
  return sum;
}

Chi2Options window_around(const glm::dvec3& axis, double radius, Chi2Options o) {
  const glm::dvec3 a = glm::normalize(axis);
  const double theta = std::acos(std::clamp(a.z, -1.0, 1.0));
  if (theta <= radius) {
    o.cos_min = std::cos(theta + radius);
    o.cos_max = 1.0;
    o.phi_min = 0.0;
    o.phi_max = 2.0 * kPi;
    return o;
  }
  o.cos_min = std::max(-1.0, std::cos(std::min(kPi, theta + radius)));
  o.cos_max = std::cos(theta - radius);
  double phi = std::atan2(a.y, a.x);
  if (phi < 0.0) phi += 2.0 * kPi;
  const double dphi = std::min(kPi, radius / std::sin(theta) * 1.05);
  // Kept inside [0, 2 pi]: the callers' axes stay clear of phi = 0.
  o.phi_min = std::max(0.0, phi - dphi);
  o.phi_max = std::min(2.0 * kPi, phi + dphi);
  return o;
}

Chi2Result chi2_test(const DirectionSampler& s, const Chi2Options& o) {
  const int nc = o.cos_bins, np = o.phi_bins;
  std::vector<double> observed(size_t(nc) * np, 0.0), expected(size_t(nc) * np, 0.0);
  Chi2Result r;

  // Histogram.
  std::mt19937_64 rng(o.seed);
  auto uniform = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };
  for (int64_t i = 0; i < o.samples; ++i) {
    const double a = uniform(), b = uniform(), c = uniform();
    const auto [wi, pdf] = s.sample(a, b, c);
    if (!(pdf > 0.0)) {
      ++r.no_sample;
      continue;
    }
    const double p = s.pdf(wi);
    r.worst_pdf_mismatch =
        std::max(r.worst_pdf_mismatch, p > 0.0 ? std::abs(pdf / p - 1.0) : INFINITY);
    const double z = std::clamp(wi.z, -1.0, 1.0);
    double phi = std::atan2(wi.y, wi.x);
    if (phi < 0.0) phi += 2.0 * kPi;
    if (z < o.cos_min || z > o.cos_max || phi < o.phi_min || phi > o.phi_max) {
      ++r.outside;
      continue;
    }
    const int ci = std::clamp(int((z - o.cos_min) / (o.cos_max - o.cos_min) * nc), 0, nc - 1);
    const int pi = std::clamp(int((phi - o.phi_min) / (o.phi_max - o.phi_min) * np), 0, np - 1);
    observed[size_t(ci) * np + pi] += 1.0;
  }

  // Expected counts: the density integrated over each bin (d omega = d cos d phi), the bins
  // split at the peaks so the adaptive rule always sees them.
  std::vector<double> cos_splits = s.cos_lines, phi_splits;
  peak_splits(s.peaks, cos_splits, phi_splits);
  auto g = [&s](double c, double phi) { return s.pdf(direction(c, phi)); };
  for (int ci = 0; ci < nc; ++ci) {
    const double c0 = o.cos_min + (o.cos_max - o.cos_min) * ci / nc;
    const double c1 = o.cos_min + (o.cos_max - o.cos_min) * (ci + 1) / nc;
    for (int pi = 0; pi < np; ++pi) {
      const double p0 = o.phi_min + (o.phi_max - o.phi_min) * pi / np;
      const double p1 = o.phi_min + (o.phi_max - o.phi_min) * (pi + 1) / np;
      const double e = integrate_cell(g, c0, c1, p0, p1, cos_splits, phi_splits, o.quadrature_tol);
      expected[size_t(ci) * np + pi] = e;
      r.density_integral += e;
    }
  }

  // Chi-square over the bins expected at least min_expected; the rest pooled into one cell,
  // which joins the statistic if it is large enough and otherwise gets a Poisson tail test.
  // Samples with pdf 0 are their own cell, expected N (1 - integral).
  const double n = double(o.samples);
  double pooled_o = double(r.no_sample + r.outside),
         pooled_e = std::max(0.0, n * (1.0 - r.density_integral));
  int cells = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    const double e = expected[i] * n;
    if (e < o.min_expected) {
      pooled_o += observed[i];
      pooled_e += e;
      continue;
    }
    r.statistic += (observed[i] - e) * (observed[i] - e) / e;
    ++cells;
  }
  if (pooled_e >= o.min_expected) {
    r.statistic += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++cells;
  } else if (pooled_o > pooled_e) {
    r.pooled_p_value = poisson_at_least(pooled_o, std::max(pooled_e, 1e-300));
  }
  r.dof = std::max(1, cells - 1);
  r.p_value = cells > 1 ? chi2_survival(r.statistic, r.dof) : 1.0;

  std::ostringstream os;
  os << "chi2 = " << r.statistic << " (dof " << r.dof << ", p = " << r.p_value << "), pooled cell "
     << pooled_o << " observed vs " << pooled_e << " expected (p = " << r.pooled_p_value
     << "), density integral " << r.density_integral << ", no-sample " << r.no_sample
     << ", outside " << r.outside << ", worst pdf mismatch " << r.worst_pdf_mismatch;
  r.summary = os.str();
  return r;
}

}  // namespace trillium::testing
