#include "pipeline/parameterize/fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

namespace trillium::pipeline::parameterize {
namespace {

class Fitter {
 public:
  Fitter(const ChartLayout& L, tbb::task_arena& arena) : L_(L), arena_(arena) {}

  std::vector<Raster> rasterize(double s) const {
    std::vector<Raster> rasters(L_.chart_count());
    arena_.execute([&] {
      tbb::parallel_for(uint32_t{0}, L_.chart_count(),
                        [&](uint32_t c) { rasters[c] = make_raster(L_, c, s); });
    });
    return rasters;
  }

  static size_t claimed(const std::vector<Raster>& rasters) {
    size_t n = 0;
    for (const Raster& r : rasters) n += r.item.texels;
    return n;
  }

  // Rasterizes every chart at s and packs them into width x height; fills `fit` on success.
  bool try_fit(double s, int width, int height, Fit& fit) {
    ++attempts_;
    std::vector<Raster> rasters = rasterize(s);
    if (claimed(rasters) > static_cast<size_t>(width) * height) return false;
    std::vector<PackItem> items(rasters.size());
    for (size_t c = 0; c < rasters.size(); ++c) items[c] = rasters[c].item;
    std::vector<Placement> placements;
    if (!pack_items(items, width, height, placements)) return false;
    fit.s = s;
    fit.width = width;
    fit.height = height;
    fit.rasters = std::move(rasters);
    fit.placements = std::move(placements);
    fit.attempts = attempts_;
    return true;
  }

  int attempts() const { return attempts_; }

 private:
  const ChartLayout& L_;
  tbb::task_arena& arena_;
  int attempts_ = 0;
};

}  // namespace

Raster make_raster(const ChartLayout& L, uint32_t chart, double s) {
  Raster r;
  r.fp = rasterize_footprint(L, chart, s);
  int x0 = r.fp.w, y0 = r.fp.h, x1 = -1, y1 = -1;
  for (int y = 0; y < r.fp.h; ++y) {
    for (int x = 0; x < r.fp.w; ++x) {
      if (!r.fp.at(x, y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) throw std::logic_error(fmt::format("chart {} claims no texel", chart));
  r.crop_x = x0;
  r.crop_y = y0;
  PackItem& it = r.item;
  it.w = x1 - x0 + 1;
  it.h = y1 - y0 + 1;
  it.bits.assign(static_cast<size_t>(it.w) * it.h, 0);
  for (int y = 0; y < it.h; ++y) {
    for (int x = 0; x < it.w; ++x) {
      if (!r.fp.at(x + x0, y + y0)) continue;
      it.bits[static_cast<size_t>(y) * it.w + x] = 1;
      ++it.texels;
    }
  }
  return r;
}

// The search starts near the answer: claimed texels grow as the covered ones (projected area
// times s^2) plus a gutter about proportional to s, a model fitted with one rasterization; the
// packer then fills 75-95% of the atlas with claimed texels, so the first try asks for 85%.
Fit fit_resolution(const ChartLayout& L, tbb::task_arena& arena, const std::string& name,
                   double projected_area, int resolution) {
  Fitter fitter(L, arena);
  const double texels = static_cast<double>(resolution) * resolution;
  const double s_full = std::sqrt(texels / projected_area);  // covered texels alone fill it
  const double claimed_full = static_cast<double>(Fitter::claimed(fitter.rasterize(s_full)));
  const double b = std::max(0.0, (claimed_full - projected_area * s_full * s_full) / s_full);
  auto scale_for = [&](double fraction) {
    const double a = projected_area, c = fraction * texels;
    return (-b + std::sqrt(b * b + 4.0 * a * c)) / (2.0 * a);
  };
  double hi = s_full, lo = scale_for(0.85);
  Fit best;
  while (!fitter.try_fit(lo, resolution, resolution, best)) {
    hi = lo;
    lo *= 0.93;
    if (lo < s_full * 1e-4)
      throw std::invalid_argument(fmt::format(
          "{}: a {}x{} atlas cannot hold its {} charts at any scale (each needs at least 2x2 "
          "texels); raise the resolution",
          name, resolution, resolution, L.chart_count()));
  }
  while (hi / lo > 1.003) {
    const double mid = std::sqrt(lo * hi);
    Fit f;
    if (fitter.try_fit(mid, resolution, resolution, f)) {
      lo = mid;
      best = std::move(f);
    } else {
      hi = mid;
    }
  }
  best.attempts = fitter.attempts();
  return best;
}

Fit fit_density(const ChartLayout& L, tbb::task_arena& arena, const std::string& name, double s,
                double projected_area, int max_resolution) {
  Fitter fitter(L, arena);
  auto round4 = [](double x) { return 4 * static_cast<int>(std::ceil(x / 4.0)); };
  const int limit = std::max(4, max_resolution / 4 * 4);
  int lo = 0;  // known not to fit (or nothing tried)
  int hi = std::clamp(round4(s * std::sqrt(projected_area)), 4, limit);
  Fit best;
  while (!fitter.try_fit(s, hi, hi, best)) {
    lo = hi;
    if (hi >= limit)
      throw std::invalid_argument(fmt::format(
          "{}: {} texels per metre needs an atlas over {}x{} (max_resolution); lower the density",
          name, s, limit, limit));
    hi = std::min(limit, round4(hi * 1.25));
  }
  while (hi - lo > 4) {
    const int mid = round4((lo + hi) / 2.0 - 2.0);
    if (mid <= lo || mid >= hi) break;
    Fit f;
    if (fitter.try_fit(s, mid, mid, f)) {
      hi = mid;
      best = std::move(f);
    } else {
      lo = mid;
    }
  }
  best.attempts = fitter.attempts();
  return best;
}

}  // namespace trillium::pipeline::parameterize
