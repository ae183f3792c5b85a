#include <cmath>

#include "pipeline/metrics/metrics.h"

namespace trillium::metrics {
namespace {

// JSON has no infinity: an exact match has no PSNR.
nlohmann::json db(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json to_json(const Report& r) {
  const std::string mapper(image::tone_mapper_name(r.tone_mapper));
  return {
      {"width", r.width},
      {"height", r.height},
      {"pixels", r.pixels},
      {"identical", r.mse == 0},
      {"rmse", r.rmse},
      {"mse", r.mse},
      {"relmse", r.relmse},
      {"relmse_definition", "sum (t - r)^2 / sum r^2 over the mask, RGB"},
      {"psnr_linear",
       {{"db", db(r.psnr_db)},
        {"peak", r.peak},
        {"peak_definition",
         r.peak_given ? "given (--peak)"
                      : "99.5th percentile of the reference's RGB values over the mask"}}},
      {"psnr_display",
       {{"db", db(r.psnr_display_db)},
        {"mse", r.mse_display},
        {"tone_mapper", mapper},
        {"exposure_stops", r.exposure_stops},
        {"transfer", "sRGB"},
        {"peak", 1.0}}},
      {"ssim",
       {{"value", std::isfinite(r.ssim) ? nlohmann::json(r.ssim) : nlohmann::json(nullptr)},
        {"pixels", r.ssim_pixels},
        {"definition",
         "Wang et al. 2004 on the display luminance 0.2126 R' + 0.7152 G' + 0.0722 B', "
         "11x11 Gaussian window sigma 1.5, K1 0.01, K2 0.03, L 1, valid region"}}},
      {"worst_pixel",
       {{"x", r.worst.x},
        {"y", r.worst.y},
        {"error", r.worst.error},
        {"test", {r.worst.test.x, r.worst.test.y, r.worst.test.z}},
        {"reference", {r.worst.reference.x, r.worst.reference.y, r.worst.reference.z}}}},
      {"mean",
       {{"test", r.mean_test_rgb},
        {"reference", r.mean_reference_rgb},
        {"ratio", r.mean_ratio},
        {"test_rgb", {r.mean_test.x, r.mean_test.y, r.mean_test.z}},
        {"reference_rgb", {r.mean_reference.x, r.mean_reference.y, r.mean_reference.z}}}},
  };
}

}  // namespace trillium::metrics
