// trillium compare TEST REF: how far an image is from a reference (pipeline/metrics/metrics.h
// defines every number). Prints a report (or --json), writes a false-colour error picture
// (-o), and exits with status 1 when a --fail-* threshold is crossed.
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "format/image/image.h"
#include "format/image/tonemap.h"
#include "pipeline/cli/exit_status.h"
#include "pipeline/metrics/metrics.h"

namespace trillium::cli {
namespace {

struct CompareArgs {
  std::string test, reference, mask, mask_channel = "G", output;
  bool json = false, include_background = false;
  std::string tonemap = "pbr-neutral";
  double exposure = 0.0;
  double diff_scale = 0.0;  // 0: automatic
  double peak = 0.0;        // 0: automatic
  double fail_psnr = NAN, fail_relmse = NAN, fail_ssim = NAN, fail_mean_ratio = NAN;
};

int channel_index(const std::string& name) {
  if (name == "R" || name == "r" || name == "0" || name == "Y" || name == "y") return 0;
  if (name == "G" || name == "g" || name == "1") return 1;
  if (name == "B" || name == "b" || name == "2") return 2;
  if (name == "A" || name == "a" || name == "3") return 3;
  throw std::invalid_argument("--mask-channel: '" + name + "' is not R, G, B, A or Y");
}

std::string db_text(double db) {
  return std::isfinite(db) ? fmt::format("{:.2f} dB", db) : "inf (identical)";
}

void run(const CompareArgs& a) {
  const image::Image test = image::read_image(a.test);
  const image::Image ref = image::read_image(a.reference);
  metrics::Options o;
  image::Image mask;
  if (!a.mask.empty()) {
    mask = image::read_image(a.mask, /*srgb_to_linear=*/false);
    o.mask = &mask;
    o.mask_channel = channel_index(a.mask_channel);
  }
  o.include_background = a.include_background;
  o.tone_mapper = image::parse_tone_mapper(a.tonemap);
  o.exposure_stops = a.exposure;
  o.peak = a.peak;
  const metrics::Report r = metrics::compare(test, ref, o);

  std::string coverage;
  if (a.include_background) {
    coverage = "background included";
  } else if (test.channels == 4 || ref.channels == 4) {
    coverage =
        std::string("coverage A > 0 of ") + (test.channels == 4 && ref.channels == 4 ? "both images"
                                             : test.channels == 4 ? "the test image"
                                                                  : "the reference");
  } else {
    coverage = "no coverage channel";
  }
  const std::string mask_text =
      a.mask.empty() ? "no mask" : "mask " + a.mask + " channel " + a.mask_channel;

  double scale = 0;
  if (!a.output.empty()) {
    const std::vector<uint8_t> m = metrics::compare_mask(test, ref, o);
    scale = a.diff_scale > 0 ? a.diff_scale : metrics::default_error_scale(test, ref, m);
    image::write_png(a.output, metrics::error_picture(test, ref, m, scale, o),
                     {{"error", "max over RGB of |test - reference|"},
                      {"scale", fmt::format("{:.6g}", scale)},
                      {"colormap", "black 0, purple, red, orange, pale yellow at scale"},
                      {"outside", "reference display luminance x 0.25"},
                      {"tonemap", a.tonemap}});
  }

  // Thresholds, each named when crossed.
  std::vector<std::string> failed;
  if (!std::isnan(a.fail_psnr) && r.psnr_db < a.fail_psnr) {
    failed.push_back(fmt::format("PSNR {:.2f} dB < --fail-psnr {}", r.psnr_db, a.fail_psnr));
  }
  if (!std::isnan(a.fail_relmse) && r.relmse > a.fail_relmse) {
    failed.push_back(
        fmt::format("relative MSE {:.4g} > --fail-relmse {}", r.relmse, a.fail_relmse));
  }
  if (!std::isnan(a.fail_ssim) && !(r.ssim >= a.fail_ssim)) {
    failed.push_back(fmt::format("SSIM {:.5f} < --fail-ssim {}", r.ssim, a.fail_ssim));
  }
  if (!std::isnan(a.fail_mean_ratio) && !(std::fabs(r.mean_ratio - 1.0) <= a.fail_mean_ratio)) {
    failed.push_back(fmt::format("mean ratio {:.5f} is off 1 by more than --fail-mean-ratio {}",
                                 r.mean_ratio, a.fail_mean_ratio));
  }

  if (a.json) {
    nlohmann::json j = metrics::to_json(r);
    j["test"] = a.test;
    j["reference"] = a.reference;
    j["mask"] = a.mask.empty() ? nlohmann::json(nullptr)
                               : nlohmann::json({{"file", a.mask}, {"channel", a.mask_channel}});
    j["include_background"] = a.include_background;
    if (!a.output.empty()) j["error_picture"] = {{"file", a.output}, {"scale", scale}};
    j["failed"] = failed;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    fmt::print("compare {} against {} ({}x{}): {} pixels ({}; {})\n", a.test, a.reference, r.width,
               r.height, r.pixels, mask_text, coverage);
    fmt::print("  RMSE            {:.6g}\n", r.rmse);
    fmt::print("  relative MSE    {:.6g}  (sum (t-r)^2 / sum r^2, RGB)\n", r.relmse);
    fmt::print(
        "  PSNR linear     {}  (peak {:.6g}{})\n", db_text(r.psnr_db), r.peak,
        r.peak_given ? ", given" : " = 99.5th percentile of the reference's RGB over the mask");
    fmt::print("  PSNR display    {}  ({}, exposure {:+g}, sRGB, peak 1)\n",
               db_text(r.psnr_display_db), a.tonemap, a.exposure);
    fmt::print(
        "  SSIM            {:.5f}  (display luminance, 11x11 Gaussian sigma 1.5, {} pixels)\n",
        r.ssim, r.ssim_pixels);
    fmt::print(
        "  worst pixel     x {} y {}: |error| {:.6g} (test {:.5g} {:.5g} {:.5g}, reference {:.5g} "
        "{:.5g} {:.5g})\n",
        r.worst.x, r.worst.y, r.worst.error, r.worst.test.x, r.worst.test.y, r.worst.test.z,
        r.worst.reference.x, r.worst.reference.y, r.worst.reference.z);
    fmt::print("  mean radiance   test {:.6g}, reference {:.6g}, ratio {:.6f}\n", r.mean_test_rgb,
               r.mean_reference_rgb, r.mean_ratio);
    if (!a.output.empty())
      fmt::print("  error picture   {} (max |t-r| over RGB, full scale {:.4g})\n", a.output, scale);
  }
  for (const std::string& f : failed)
    std::fprintf(stderr, "trillium compare: FAIL: %s\n", f.c_str());
  if (!failed.empty()) throw ExitStatus{1};
}

}  // namespace

void register_compare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare",
                                     "Compare an image with a reference: RMSE, relative MSE, PSNR "
                                     "(linear and display), SSIM, worst pixel, mean radiance");
  sub->add_option("test", args->test, "The image to judge (.exr, .hdr, .png)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("reference", args->reference, "The reference image")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--mask", args->mask, "Compare only where this image's --mask-channel is > 0.5")
      ->check(CLI::ExistingFile);
  sub->add_option("--mask-channel", args->mask_channel,
                  "Mask channel: R, G, B, A (Y for 1-channel masks)")
      ->capture_default_str();
  sub->add_flag("--include-background", args->include_background,
                "Also compare pixels whose coverage (alpha) is 0 in an input");
  sub->add_flag("--json", args->json, "Print the report as JSON");
  sub->add_option("-o,--output", args->output, "Write a false-colour error picture (PNG)");
  sub->add_option("--diff-scale", args->diff_scale,
                  "Error at full scale in the picture (0: the 99th percentile of the errors)")
      ->capture_default_str();
  sub->add_option("--tonemap", args->tonemap,
                  "Tone mapper of the display metrics: pbr-neutral, aces, linear")
      ->capture_default_str()
      ->check(CLI::IsMember({"pbr-neutral", "aces", "linear"}));
  sub->add_option("--exposure", args->exposure, "Exposure in stops before tone mapping")
      ->capture_default_str();
  sub->add_option(
         "--peak", args->peak,
         "PSNR peak (0: the 99.5th percentile of the reference's RGB values over the mask)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--fail-psnr", args->fail_psnr,
                  "Exit 1 when the linear PSNR (dB) is below this (default: off)");
  sub->add_option("--fail-relmse", args->fail_relmse,
                  "Exit 1 when the relative MSE is above this (default: off)");
  sub->add_option("--fail-ssim", args->fail_ssim,
                  "Exit 1 when the SSIM is below this (default: off)");
  sub->add_option("--fail-mean-ratio", args->fail_mean_ratio,
                  "Exit 1 when |mean ratio - 1| is above this, e.g. 0.005 (default: off)");
  sub->callback([args] { run(*args); });
}

}  // namespace trillium::cli
