// trillium reference SCENE -o ref.exr: the Monte Carlo reference render of a scene (direct
// lighting only: environment x visibility x BRDF x cosine; pipeline/reference/renderer.h).
// Writes a linear RGBA EXR (A = coverage) and, beside it, an sRGB PNG preview through the
// named tone mapper; both name the tone mapper, spp and seed in their metadata.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "format/image/tonemap.h"
#include "format/scene/scene.h"
#include "pipeline/common/progress.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"

namespace trillium::cli {
namespace {

struct ReferenceArgs {
  std::string scene, output, size, noise_mask, tonemap = "pbr-neutral", sampler = "sobol",
                                               map_sampling = "compensated";
  int spp = 64;
  double target_psnr = 0.0, time_limit = 0.0;
  int max_spp = 1 << 16;
  uint64_t seed = 0;
  int threads = 0;
  double exposure = 0.0;
  bool json = false, quiet = false, progress = false, no_ground = false;
};

// "WxH" -> (W, H), both positive.
void parse_size(const std::string& s, int* w, int* h) {
  const size_t x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t end_w = 0, end_h = 0;
    *w = std::stoi(s.substr(0, x), &end_w);
    *h = std::stoi(s.substr(x + 1), &end_h);
    if (end_w != x || end_h != s.size() - x - 1 || *w <= 0 || *h <= 0)
      throw std::invalid_argument("bad");
  } catch (const std::exception&) {
    throw std::invalid_argument("--size: expected WIDTHxHEIGHT with positive integers, got '" + s +
                                "'");
  }
}

// --noise-mask: the pixels whose first channel is > 0.5, as the 1-channel mask estimate_noise
// takes (empty without the flag).
image::Image load_noise_mask(const ReferenceArgs& a, bool to_noise, int width, int height) {
  if (a.noise_mask.empty()) return {};
  if (!to_noise)
    throw std::invalid_argument("--noise-mask " + a.noise_mask +
                                ": only with --target-psnr or --time (a fixed-spp render "
                                "estimates no noise)");
  const image::Image m = image::read_image(a.noise_mask, false);
  if (m.width != width || m.height != height)
    throw std::invalid_argument(fmt::format("--noise-mask {}: {}x{}, the render is {}x{}",
                                            a.noise_mask, m.width, m.height, width, height));
  image::Image out(width, height, 1);
  size_t kept = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      out.at(x, y, 0) = m.at(x, y, 0) > 0.5f ? 1.0f : 0.0f;
      kept += out.at(x, y, 0) > 0.5f;
    }
  if (kept == 0) throw std::invalid_argument("--noise-mask " + a.noise_mask + ": keeps no pixel");
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void run(const ReferenceArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::filesystem::path out(a.output);
  if (out.extension() != ".exr")
    throw std::invalid_argument("-o " + a.output + ": the output must be an .exr file");
  const image::ToneMapper mapper = image::parse_tone_mapper(a.tonemap);
  std::filesystem::path png = out;
  png.replace_extension(".png");

  scene::Scene desc = scene::load_scene(a.scene);
  if (a.no_ground) desc.ground.reset();
  const pipeline::LoadedScene scene = pipeline::import_scene(desc);
  const reference::Lighting lighting =
      reference::Lighting::load(desc.environment, a.map_sampling == "compensated");
  const double load_seconds = seconds_since(t_start);
  const bool log = !a.quiet && !a.json;
  if (log) fmt::print(stderr, "{}", scene.report.summary());

  reference::RenderOptions o;
  if (!a.size.empty()) parse_size(a.size, &o.width, &o.height);
  o.spp = a.spp;
  o.seed = a.seed;
  o.threads = a.threads;
  o.sampler = reference::parse_sampler(a.sampler.c_str());
  pipeline::Progress bar("reference", 1000,
                         pipeline::Progress::mode_from_flags(a.quiet, a.progress));
  o.progress = [&bar](double f) { bar.advance_to(f); };
  const bool to_noise = a.target_psnr > 0.0 || a.time_limit > 0.0;
  const image::Image noise_mask = load_noise_mask(a, to_noise, o.width > 0 ? o.width : desc.width,
                                                  o.height > 0 ? o.height : desc.height);
  reference::RenderStats stats;
  image::Image img;
  std::optional<reference::NoiseRender> noisy;
  if (to_noise) {
    reference::NoiseTarget target;
    target.psnr_db = a.target_psnr;
    target.seconds = a.time_limit;
    target.max_spp = a.max_spp;
    if (!a.noise_mask.empty()) target.mask = &noise_mask;
    noisy = reference::render_to_noise(scene, lighting, o, target);
    img = std::move(noisy->image);
    stats = noisy->stats;
  } else {
    img = reference::render(scene, lighting, o, &stats);
  }
  bar.finish();

  const image::Metadata meta = {
      {"software", "trillium reference"},
      {"integrator",
       "direct lighting; environment importance sampling + BRDF sampling, MIS (power)"},
      {"spp", std::to_string(stats.spp)},
      {"seed", std::to_string(a.seed)},
      {"sampler", a.sampler},
      {"map_sampling", a.map_sampling},
      {"scene", std::filesystem::absolute(a.scene).string()},
      {"content", "RGB linear radiance, A coverage"},
      {"tonemap", std::string(image::tone_mapper_name(mapper))},
      {"exposure", fmt::format("{}", a.exposure)}};
  image::Metadata exr_meta = meta;
  if (noisy) exr_meta["noise_psnr_db"] = fmt::format("{:.3f}", noisy->noise.psnr_db);
  image::write_exr(out, img, exr_meta);
  image::Metadata png_meta = meta;
  png_meta["transfer"] = "sRGB";
  image::write_png(png, image::tonemap_to_display(img, mapper, a.exposure), png_meta);

  const double total = seconds_since(t_start);
  if (a.json) {
    nlohmann::json report = {{"scene", a.scene},
                             {"output", out.string()},
                             {"preview", png.string()},
                             {"width", stats.width},
                             {"height", stats.height},
                             {"spp", stats.spp},
                             {"seed", a.seed},
                             {"threads", stats.threads},
                             {"tonemap", std::string(image::tone_mapper_name(mapper))},
                             {"exposure", a.exposure},
                             {"camera_samples", stats.camera_samples},
                             {"render_seconds", stats.seconds},
                             {"build_seconds", stats.build_seconds},
                             {"load_seconds", load_seconds},
                             {"total_seconds", total},
                             {"samples_per_second", stats.samples_per_second()},
                             {"sampler", a.sampler},
                             {"map_sampling", a.map_sampling}};
    if (noisy) {
      report["noise_estimate"] = {{"rmse", noisy->noise.rmse},
                                  {"peak", noisy->noise.peak},
                                  {"psnr_db", noisy->noise.psnr_db},
                                  {"values", noisy->noise.values}};
      report["target_psnr_db"] = a.target_psnr;
      report["time_limit_seconds"] = a.time_limit;
      report["target_reached"] = noisy->reached;
      report["passes"] = noisy->passes;
    }
    std::printf("%s\n", report.dump(2).c_str());
  } else if (!a.quiet) {
    if (noisy)
      fmt::print(
          stderr, "noise estimate {:.2f} dB (RMSE {:.3g}, P {:.4g}){} after {} passes\n",
          noisy->noise.psnr_db, noisy->noise.rmse, noisy->noise.peak,
          a.target_psnr > 0.0 ? (noisy->reached ? ": target reached" : ": target NOT reached") : "",
          noisy->passes);
    fmt::print(stderr,
               "{}x{} at {} spp: rendered in {:.2f} s ({:.3g} camera samples/s; BVH {:.2f} s, "
               "load {:.2f} s) -> {}, {} ({})\n",
               stats.width, stats.height, stats.spp, stats.seconds, stats.samples_per_second(),
               stats.build_seconds, load_seconds, out.string(), png.string(),
               image::tone_mapper_name(mapper));
  }
}

}  // namespace

void register_reference(CLI::App& app) {
  auto a = std::make_shared<ReferenceArgs>();
  auto* cmd = app.add_subcommand(
      "reference",
      "Monte Carlo reference render (direct lighting: environment x visibility x BRDF x cosine)");
  cmd->add_option("scene", a->scene, "Scene file (.json, .gltf, .glb)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "-o,--output", a->output,
         "Linear RGBA EXR to write (A = coverage); a tone-mapped sRGB PNG is written beside it")
      ->required();
  cmd->add_option("--spp", a->spp, "Camera samples per pixel (each: one light and one BRDF sample)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--target-psnr", a->target_psnr,
                  "Render until the image's own noise, estimated from two independent halves, "
                  "is this many dB under its 99.5th percentile (ignores --spp)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time", a->time_limit,
                  "Render for at most this many seconds, estimating the noise as --target-psnr "
                  "does (with --target-psnr: whichever comes first)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-spp", a->max_spp, "With --target-psnr or --time: the most spp to take")
      ->check(CLI::Range(2, 1 << 24))
      ->capture_default_str();
  cmd->add_option("--sampler", a->sampler,
                  "Uniforms: sobol (Owen-scrambled, stratified) or independent (plain Monte "
                  "Carlo; for measuring the difference)")
      ->check(CLI::IsMember({"sobol", "independent"}))
      ->capture_default_str();
  cmd->add_option("--map-sampling", a->map_sampling,
                  "Environment map importance: compensated (texel value above the map's mean, "
                  "MIS compensation) or radiance (texel value)")
      ->check(CLI::IsMember({"compensated", "radiance"}))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Random seed (same seed, same bytes, any thread count)")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads (0: all hardware threads)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--size", a->size, "Image size WIDTHxHEIGHT (default: the scene's)");
  cmd->add_option("--noise-mask", a->noise_mask,
                  "With --target-psnr or --time: estimate the noise over this mask's pixels alone "
                  "(an image of the render's size; first channel > 0.5), the pixels a comparison "
                  "will score");
  cmd->add_option("--tonemap", a->tonemap, "Tone mapper of the PNG preview")
      ->check(CLI::IsMember({"pbr-neutral", "aces", "linear"}))
      ->capture_default_str();
  cmd->add_option("--exposure", a->exposure, "Exposure of the PNG preview, in stops")
      ->capture_default_str();
  cmd->add_flag("--no-ground", a->no_ground,
                "Leave the scene's ground plane out: A then says which pixels see the meshes "
                "(trillium sweep --score-on meshes masks with it)");
  cmd->add_flag("--json", a->json, "Print a JSON report (time, samples/s, spp, size) on stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing but errors (and --json)");
  cmd->add_flag("--progress", a->progress,
                "Draw the progress bar even when stderr is not a terminal");
  cmd->callback([a] { run(*a); });
}

}  // namespace trillium::cli
