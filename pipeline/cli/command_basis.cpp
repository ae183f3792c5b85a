// trillium basis: prints the spherical basis' self-check (areas, orthonormality, point location)
// for levels 0..L, so a user can see on their own machine what a coefficient means.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/icosahedron.h"
#include "pipeline/cli/exit_status.h"

namespace trillium::cli {
namespace {

struct LevelCheck {
  int level;
  uint32_t leaves;
  double area_error;       // |sum of leaf areas - 4 pi|
  double sibling_ratio;    // largest / smallest leaf area
  double roundtrip_error;  // max |inverse(forward(x)) - x|
  double parseval_error;   // | |c|^2 / |x|^2 - 1 |
  double locate_ns;        // per query
  uint32_t locate_misses;  // random directions not inside their leaf
};

LevelCheck check_level(int level) {
  const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
  const basis::GeodesicTree& t = b.tree();
  LevelCheck c{};
  c.level = level;
  c.leaves = t.leaf_count();
  long double total = 0;
  double lo = INFINITY, hi = 0;
  for (double a : t.leaf_areas()) total += a, lo = std::min(lo, a), hi = std::max(hi, a);
  c.area_error = std::fabs(static_cast<double>(total) - 4 * std::numbers::pi);
  c.sibling_ratio = hi / lo;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  std::vector<double> x(b.size()), co(b.size()), y(b.size());
  for (double& v : x) v = g(rng);
  b.forward(x, co);
  b.inverse(co, y);
  double ex = 0, ec = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    c.roundtrip_error = std::max(c.roundtrip_error, std::fabs(x[i] - y[i]));
    ex += x[i] * x[i], ec += co[i] * co[i];
  }
  c.parseval_error = std::fabs(ec / ex - 1);
  constexpr int kQueries = 100000;
  std::vector<glm::dvec3> dirs(kQueries);
  for (auto& d : dirs) d = {g(rng), g(rng), g(rng)};
  const auto start = std::chrono::steady_clock::now();
  std::vector<uint32_t> found(kQueries);
  for (int i = 0; i < kQueries; ++i) found[i] = t.locate(dirs[i], level);
  c.locate_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
      kQueries;
  for (int i = 0; i < kQueries; ++i) {
    const glm::dvec3 d = glm::normalize(dirs[i]);
    const glm::dvec3 p = t.corner(found[i], 0), q = t.corner(found[i], 1),
                     r = t.corner(found[i], 2);
    const double tol = -1e-12 * glm::length(p - q);
    if (!(glm::dot(d, glm::cross(p, q)) >= tol && glm::dot(d, glm::cross(q, r)) >= tol &&
          glm::dot(d, glm::cross(r, p)) >= tol)) {
      ++c.locate_misses;
    }
  }
  return c;
}

}  // namespace

void register_basis(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "basis", "Self-check of the spherical Haar basis on the icosahedral hierarchy");
  auto max_level = std::make_shared<int>(7);
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--max-level", *max_level, "Deepest level to check")
      ->check(CLI::Range(0, basis::kMaxLevel))
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print a JSON report instead of a table");
  cmd->callback([max_level, json] {
    nlohmann::json report = {{"orientation", basis::kOrientationName},
                             {"numbering", basis::kNumberingName},
                             {"wavelet", basis::kWaveletName},
                             {"levels", nlohmann::json::array()}};
    bool ok = true;
    if (!*json) {
      fmt::print("basis {} / {} / {}\n", basis::kOrientationName, basis::kNumberingName,
                 basis::kWaveletName);
      fmt::print("{:>5} {:>8} {:>12} {:>8} {:>12} {:>12} {:>10} {:>7}\n", "level", "leaves",
                 "|sum a-4pi|", "max/min", "roundtrip", "parseval", "locate ns", "misses");
    }
    for (int l = 0; l <= *max_level; ++l) {
      const LevelCheck c = check_level(l);
      ok = ok && c.area_error < 1e-12 && c.roundtrip_error < 1e-12 && c.parseval_error < 1e-12 &&
           c.locate_misses == 0;
      if (*json) {
        report["levels"].push_back({{"level", c.level},
                                    {"leaves", c.leaves},
                                    {"area_error", c.area_error},
                                    {"area_ratio", c.sibling_ratio},
                                    {"roundtrip_error", c.roundtrip_error},
                                    {"parseval_error", c.parseval_error},
                                    {"locate_ns", c.locate_ns},
                                    {"locate_misses", c.locate_misses}});
      } else {
        fmt::print("{:>5} {:>8} {:>12.2e} {:>8.3f} {:>12.2e} {:>12.2e} {:>10.1f} {:>7}\n", c.level,
                   c.leaves, c.area_error, c.sibling_ratio, c.roundtrip_error, c.parseval_error,
                   c.locate_ns, c.locate_misses);
      }
    }
    report["ok"] = ok;
    if (*json)
      fmt::print("{}\n", report.dump(2));
    else
      fmt::print("{}\n", ok ? "basis self-check: ok" : "basis self-check: FAILED");
    if (!ok) throw ExitStatus{1};
  });
}

}  // namespace trillium::cli
