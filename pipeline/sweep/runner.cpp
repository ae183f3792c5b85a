#include "pipeline/sweep/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "format/image/image.h"
#include "format/io/atomic_file.h"
#include "format/scene/scene.h"
#include "format/statistics/median.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/metrics/metrics.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/sweep/convergence.h"
#include "pipeline/sweep/mask.h"
#include "pipeline/sweep/pareto.h"
#include "pipeline/sweep/plot.h"
#include "pipeline/sweep/sh.h"
#include "pipeline/sweep/subprocess.h"

namespace trillium::sweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::invalid_argument(p.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fnv_hex(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string tail_of(const fs::path& log, size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  std::string l;
  while (std::getline(in, l)) all.push_back(l);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += "\n    " + all[i];
  return out;
}

class Sweep {
 public:
  explicit Sweep(const SweepOptions& o) : o_(o) {}
  SweepResult run();

 private:
  const SweepOptions& o_;
  fs::path tools_, dir_;
  std::string scene_key_;
  scene::Scene desc_;
  int width_ = 0, height_ = 0, spp_ = 0;  // spp_: fixed (reference_spp) or the last render's
  image::Image reference_;
  image::Image mask_;  // score_meshes: the pixels scored (mask.h); else empty
  size_t mask_pixels_ = 0;
  double ref_samples_per_s_ = 0;
  double ref_noise_db_ = NAN;  // the truth's noise estimate (NaN: a fixed-spp truth)
  double ref_noise_rmse_ = NAN;
  double best_psnr_db_ = NAN;  // the best row's PSNR against the final truth
  int max_spp_ = 0;
  std::vector<fs::path> row_images_;  // the image each row was scored on, in row order
  std::string gl_device_;

  void say(const std::string& s) const {
    if (o_.log) o_.log(s);
  }
  fs::path tool(const char* name) const { return tools_ / name; }
  std::string size_arg() const { return fmt::format("{}x{}", width_, height_); }
  // The scene as the titles name it: a scene.json by its folder too (tests/data/golden/*).
  std::string scene_name() const {
    const fs::path folder = o_.scene.parent_path().filename();
    return folder.empty() ? o_.scene.filename().string() : (folder / o_.scene.filename()).string();
  }
  std::string threads_arg() const { return std::to_string(o_.threads); }
  std::string scored_on() const {
    return o_.score_meshes
               ? fmt::format(
                     "the meshes' interior ({} pixels: every sample on a mesh with the ground "
                     "left out, 2 px from the edges; the truth's noise is estimated there too)",
                     mask_pixels_)
               : std::string("covered pixels (coverage > 0)");
  }

  json run_tool(const std::string& who, std::vector<std::string> argv, const fs::path& log,
                double* seconds = nullptr) const {
    {
      std::ofstream l(log, std::ios::app);
      l << "$ " << command_line(argv) << "\n";
    }
    const ProcessResult r = run_process(argv, log);
    if (r.exit_code != 0) {
      throw std::runtime_error(fmt::format("{}: {} failed (exit {}); log {}:{}", who,
                                           fs::path(argv[0]).filename().string(), r.exit_code,
                                           log.string(), tail_of(log, 6)));
    }
    if (seconds) *seconds = r.seconds;
    try {
      return json::parse(r.out);
    } catch (const json::exception& e) {
      throw std::runtime_error(fmt::format("{}: {} printed no JSON report ({}); log {}", who,
                                           fs::path(argv[0]).filename().string(), e.what(),
                                           log.string()));
    }
  }

  bool noise_driven() const { return o_.reference_spp <= 0; }
  // The truth's noise as a relative MSE over its covered pixels: rmse^2 / mean(r^2), rmse the
  // one its noise estimate reports.
  double noise_relmse() const {
    double sum2 = 0.0;
    size_t n = 0;
    for (int y = 0; y < reference_.height; ++y)
      for (int x = 0; x < reference_.width; ++x) {
        if (reference_.channels == 4 && !(reference_.at(x, y, 3) > 0.0f)) continue;
        if (o_.score_meshes && !(mask_.at(x, y, 0) > 0.5f)) continue;
        for (int c = 0; c < 3; ++c, ++n) {
          const double v = reference_.at(x, y, std::min(c, reference_.channels - 1));
          sum2 += v * v;
        }
      }
    return n > 0 && sum2 > 0.0 ? ref_noise_rmse_ * ref_noise_rmse_ / (sum2 / double(n)) : 0.0;
  }
  // Renders the truth (or reuses DIR's): noise-driven to target_db, or at the fixed spp.
  void reference(double target_db);
  // Raises the truth's noise to margin_db under the best row, re-scoring every row.
  void refine_reference(std::vector<Row>& rows);
  // The cached artefact (.glb) and its report (.json with "wall_seconds").
  json cached(const std::string& who, const std::string& kind, const std::vector<std::string>& args,
              const fs::path& log, fs::path* glb, bool* hit);
  Row measure(const Setting& s, size_t index, size_t count);
  void baselines(const Grid& g, std::vector<Row>& rows, double default_frame_ms);
  // The meshes' interior mask, from their coverage with the ground left out; written to
  // mask_file() for the truth's noise estimate.
  void mesh_mask();
  fs::path mask_file() const { return dir_ / "cache" / "mesh-mask.exr"; }
  metrics::Report compare(const fs::path& image) const {
    metrics::Options o;
    if (o_.score_meshes) {
      o.mask = &mask_;
      o.mask_channel = 0;
    }
    return metrics::compare(image::read_image(image), reference_, o);
  }
  static void put_metrics(Row& r, const metrics::Report& m) {
    r.set("relmse", m.relmse);
    r.set("psnr_linear_db", m.psnr_db);
    r.set("psnr_srgb_db", m.psnr_display_db);
    r.set("ssim", m.ssim);
    r.set("mean_ratio", m.mean_ratio);
  }
};

void Sweep::reference(double target_db) {
  const fs::path exr = dir_ / "reference.exr", key_file = dir_ / "reference.key",
                 report_file = dir_ / "reference.json";
  json key = {{"scene", desc_.file.string()},
              {"scene_key", scene_key_},
              {"width", width_},
              {"height", height_},
              {"seed", 0}};
  if (noise_driven())
    key["noise"] = true;
  else
    key["spp"] = spp_;
  // A truth made clean on the meshes is not one made clean over every pixel, nor the reverse.
  if (o_.score_meshes && noise_driven()) key["noise_mask"] = fnv_hex(read_file(mask_file()));
  json report;
  bool reuse = false;
  if (fs::exists(exr) && fs::exists(key_file) && fs::exists(report_file)) {
    try {
      reuse = json::parse(read_file(key_file)) == key;
      if (reuse) report = json::parse(read_file(report_file));
      // A noise-driven truth is reused when it is at least as clean as asked, or when it is
      // the most the spp cap allows.
      if (reuse && noise_driven())
        reuse = report["noise_estimate"].value("psnr_db", 0.0) >= target_db ||
                report.value("spp", 0) >= max_spp_;
    } catch (const std::exception&) {
      reuse = false;
    }
  }
  const std::string what = noise_driven() ? fmt::format("to a noise of {:.1f} dB", target_db)
                                          : fmt::format("at {} spp", spp_);
  if (reuse) {
    say(fmt::format("reference: {} ({}x{}, {} spp) reused (key matches)", exr.string(), width_,
                    height_, report.value("spp", 0)));
  } else {
    say(fmt::format("reference: rendering {}x{} {} ...", width_, height_, what));
    std::vector<std::string> argv = {tool("trillium"),
                                     "reference",
                                     desc_.file.string(),
                                     "-o",
                                     exr.string(),
                                     "--size",
                                     size_arg(),
                                     "--seed",
                                     "0",
                                     "--threads",
                                     threads_arg(),
                                     "--json",
                                     "-q"};
    if (!noise_driven())
      argv.insert(argv.end(), {"--spp", std::to_string(spp_)});
    else
      argv.insert(argv.end(), {"--target-psnr", fmt::format("{:.3f}", target_db), "--max-spp",
                               std::to_string(max_spp_)});
    if (noise_driven() && o_.score_meshes)
      argv.insert(argv.end(), {"--noise-mask", mask_file().string()});
    report = run_tool("reference", argv, dir_ / "logs" / "reference.log");
    format::write_file_atomically(report_file, report.dump(2));
    format::write_file_atomically(key_file, key.dump(2));  // last: marks the reference complete
    say(fmt::format(
        "reference: {} spp in {:.1f} s, {:.3g} samples/s{}", report.value("spp", 0),
        report.value("render_seconds", 0.0), report.value("samples_per_second", 0.0),
        report.contains("noise_estimate")
            ? fmt::format(", noise {:.2f} dB", report["noise_estimate"].value("psnr_db", 0.0))
            : std::string()));
  }
  ref_samples_per_s_ = report.value("samples_per_second", 0.0);
  spp_ = report.value("spp", spp_);
  if (report.contains("noise_estimate")) {
    ref_noise_db_ = report["noise_estimate"].value("psnr_db", NAN);
    ref_noise_rmse_ = report["noise_estimate"].value("rmse", NAN);
  }
  reference_ = image::read_image(exr);
}

void Sweep::mesh_mask() {
  const fs::path exr = dir_ / "cache" / "mesh-coverage.exr";
  // Coverage only needs the camera rays; 16 samples make a partly covered pixel read below 1.
  run_tool("mesh mask",
           {tool("trillium").string(), "reference", o_.scene.string(), "--no-ground", "--spp", "16",
            "--size", size_arg(), "--threads", threads_arg(), "-o", exr.string(), "--json", "-q"},
           dir_ / "logs" / "mesh-coverage.log");
  mask_ = interior_mask(image::read_image(exr), 2);
  mask_pixels_ = mask_pixels(mask_);
  image::write_exr(mask_file(), mask_);
  if (mask_pixels_ == 0)
    throw std::invalid_argument(
        fmt::format("{}: --score-on meshes: no pixel of the {}x{} image is inside a mesh",
                    o_.scene.string(), width_, height_));
  say(fmt::format("scoring the meshes' interior: {} pixels", mask_pixels_));
}

void Sweep::refine_reference(std::vector<Row>& rows) {
  if (!noise_driven()) return;
  auto best_of = [&rows] {
    double best = -INFINITY;
    for (const Row& r : rows)
      if (std::isfinite(r.number("psnr_linear_db")))
        best = std::max(best, r.number("psnr_linear_db"));
    return best;
  };
  // A row scored against a noisy truth has MSE = e^2 + s^2 (its own error e, the truth's noise
  // s, independent), so its score rises as the truth gets cleaner. The target is therefore the
  // best row's score with the truth's noise taken out (10 log10 of P^2 / (MSE - s^2)), plus the
  // margin; where a row is too close to the noise to tell, the truth is raised by the margin
  // and the rows looked at again.
  for (int round = 0; round < 4; ++round) {
    best_psnr_db_ = best_of();
    if (!std::isfinite(best_psnr_db_) || ref_noise_db_ >= best_psnr_db_ + o_.reference_margin_db ||
        spp_ >= max_spp_)
      return;
    double best_clean = -INFINITY;
    for (const Row& r : rows) {
      const double db = r.number("psnr_linear_db");
      if (!std::isfinite(db)) continue;
      const double excess = std::pow(10.0, -db / 10.0) - std::pow(10.0, -ref_noise_db_ / 10.0);
      const double clean = db < ref_noise_db_ - 1.0 ? -10.0 * std::log10(excess) : ref_noise_db_;
      best_clean = std::max(best_clean, clean);
    }
    const double needed = best_clean + o_.reference_margin_db + 0.25;
    say(fmt::format(
        "reference: best setting {:.2f} dB ({:.2f} dB without the truth's noise), truth noise "
        "{:.2f} dB: refining to {:.2f} dB",
        best_psnr_db_, best_clean, ref_noise_db_, needed));
    reference(needed);
    for (size_t i = 0; i < rows.size(); ++i) put_metrics(rows[i], compare(row_images_[i]));
  }
  best_psnr_db_ = best_of();
}

json Sweep::cached(const std::string& who, const std::string& kind,
                   const std::vector<std::string>& args, const fs::path& log, fs::path* glb,
                   bool* hit) {
  const std::string key = fnv_hex(scene_key_ + "\n" + kind + "\n" + command_line(args));
  *glb = dir_ / "cache" / (kind + "-" + key + ".glb");
  const fs::path report_file = dir_ / "cache" / (kind + "-" + key + ".json");
  if (fs::exists(*glb) && fs::exists(report_file)) {
    try {
      const json j = json::parse(read_file(report_file));
      if (j.value("command", "") == command_line(args)) {
        *hit = true;
        return j;
      }
    } catch (const std::exception&) {
    }
  }
  *hit = false;
  std::vector<std::string> argv = {tool("trillium"), kind, desc_.file.string(), "-o",
                                   glb->string()};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--threads", threads_arg(), "--json", "-q"});
  double seconds = 0;
  json j = {{"report", run_tool(who, argv, log, &seconds)},
            {"wall_seconds", seconds},
            {"command", command_line(args)}};
  format::write_file_atomically(report_file, j.dump(2));
  return j;
}

Row Sweep::measure(const Setting& s, size_t index, size_t count) {
  const std::string who = "setting '" + s.name + "'";
  const fs::path log = dir_ / "logs" / (s.name + ".log");
  std::error_code ec;
  fs::remove(log, ec);
  Row r;
  r.set("name", s.name);
  r.set("kind", std::string("prt"));
  r.set("level", double(s.bake.level));
  r.set("budget", s.bake.budget_label());
  r.set("encoding", s.bake.encoding);
  r.set("atlas_res", double(s.bake.atlas_res));
  if (s.bake.subdiv) r.set("subdiv", double(*s.bake.subdiv));
  r.set("views", double(s.bake.views));
  r.set("mode", s.render.mode +
                    (s.render.mode == "paper" ? fmt::format(" L{}", s.render.paper_level) : ""));
  if (s.render.mode != "wavelet-lookup") {
    r.set("table_lookup", s.render.table_lookup);
    r.set("rotation_grid", s.light.grid + (s.light.grid_dims.empty() ? std::string(" (default)")
                                                                     : " " + s.light.grid_dims));
  } else {
    r.set("lookup_size", double(s.light.lookup_size));
  }
  r.set("ssaa", double(s.render.ssaa));
  r.set("paper", s.paper);

  fs::path obj, light;
  bool bake_hit = false, light_hit = false;
  const json bake = cached(who, "bake", s.bake.args(), log, &obj, &bake_hit);
  const json lt = cached(who, "light", s.light.args(), log, &light, &light_hit);
  r.set("bake_s", bake.value("wall_seconds", NAN));
  const json& br = bake["report"];
  double geometry = 0, visibility = 0, lobes = 0, other = 0;
  for (const json& p : br["sizes"]["parts"]) {
    const std::string part = p.value("part", "");
    const double b = p.value("stored_bytes", 0.0);
    if (part == "geometry")
      geometry += b;
    else if (part.rfind("visibility", 0) == 0)
      visibility += b;
    else if (part.rfind("lobes", 0) == 0)
      lobes += b;
    else
      other += b;
  }
  const double obj_bytes = br["sizes"].value("file_bytes", double(fs::file_size(obj)));
  const double light_bytes = lt["report"].value("file_bytes", double(fs::file_size(light)));
  r.set("object_bytes", obj_bytes);
  r.set("geometry_bytes", geometry);
  r.set("visibility_bytes", visibility);
  r.set("lobes_bytes", lobes);
  r.set("other_bytes", other);
  r.set("light_bytes", light_bytes);
  r.set("total_bytes", obj_bytes + light_bytes);

  const fs::path image = dir_ / "renders" / (s.name + ".exr");
  std::vector<std::string> player = {tool("trillium-player"),
                                     obj.string(),
                                     "--light",
                                     light.string(),
                                     "--scene",
                                     desc_.file.string(),
                                     "--headless",
                                     "--size",
                                     size_arg(),
                                     "--json",
                                     "-q"};
  const std::vector<std::string> mode = s.render.args();
  player.insert(player.end(), mode.begin(), mode.end());
  std::vector<std::string> gl = player;
  gl.insert(gl.end(), {"--frames", std::to_string(o_.gl_frames), "--out", image.string()});
  const json glr = run_tool(who, gl, log);
  const double gl_ms = glr.value("gpu_ms_median", NAN);
  if (gl_device_.empty()) gl_device_ = glr.value("device", "");
  std::vector<std::string> cpu = player;
  cpu.insert(cpu.end(), {"--cpu", "--frames", std::to_string(o_.cpu_frames)});
  const json cpur = run_tool(who, cpu, log);
  const double cpu_ms = cpur.value("cpu_ms_median", NAN);
  r.set("gl_frame_ms", gl_ms);
  r.set("cpu_frame_ms", cpu_ms);
  r.set("frame_ms", gl_ms);
  r.set("frame_clock", std::string("gl"));
  const metrics::Report m = compare(image);
  put_metrics(r, m);
  row_images_.push_back(image);
  std::string note;
  if (bake_hit) note += "bake cached; ";
  if (!note.empty()) note.resize(note.size() - 2);
  r.set("note", note);
  say(
      fmt::format("[{}/{}] {}: bake {:.1f} s{}, {:.0f} KiB + light {:.0f} KiB{}; GL {:.2f} ms, CPU "
                  "{:.2f} ms; relMSE {:.4g}, PSNR {:.2f} dB",
                  index + 1, count, s.name, bake.value("wall_seconds", 0.0),
                  bake_hit ? " (cached)" : "", obj_bytes / 1024, light_bytes / 1024,
                  light_hit ? " (cached)" : "", gl_ms, cpu_ms, m.relmse, m.psnr_db));
  return r;
}

void Sweep::baselines(const Grid& g, std::vector<Row>& rows, double default_frame_ms) {
  const Baselines& b = g.baselines;
  const bool need_sh = !b.sh_orders.empty() || b.ibl;
  if (need_sh) {
    pipeline::LoadedScene scene = pipeline::import_scene(desc_);
    const reference::Lighting lighting = reference::Lighting::load(desc_.environment);
    int max_order = 1;
    for (int n : b.sh_orders) max_order = std::max(max_order, n);
    if (b.ibl) max_order = std::max(max_order, kMaxShOrder);
    const std::vector<glm::dvec3> light =
        project_environment(desc_.environment, lighting, max_order);
    auto run = [&](bool shadows, const std::vector<int>& orders, const std::string& kind) {
      TransferOptions to;
      to.width = width_;
      to.height = height_;
      to.order = *std::max_element(orders.begin(), orders.end());
      to.rays_per_side = b.sh_rays_per_side;
      to.shadows = shadows;
      to.threads = o_.threads;
      const TransferImage t = compute_transfer(scene, lighting, to);
      size_t covered = 0;
      for (uint8_t h : t.hit) covered += h;
      for (int n : orders) {
        std::vector<double> ms;
        image::Image img;
        for (int k = 0; k < 5; ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          img = shade(t, light, n);
          ms.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        }
        const std::string name =
            kind == "sh" ? fmt::format("sh-order{}", n) : std::string("ibl-unshadowed");
        const fs::path file = dir_ / "renders" / (name + ".exr");
        image::write_exr(file, img, {{"software", "trillium sweep"}, {"content", name}});
        Row r;
        r.set("name", name);
        r.set("kind", kind);
        r.set("budget", fmt::format("SH order {} ({} coeffs)", n, n * n));
        r.set("bake_s", t.seconds);
        r.set("object_bytes", double(covered) * n * n * 4);
        r.set("light_bytes", double(n) * n * 3 * 4);
        r.set("total_bytes", double(covered) * n * n * 4 + double(n) * n * 3 * 4);
        r.set("cpu_frame_ms", statistics::median(ms).value_or(NAN));
        r.set("frame_ms", statistics::median(ms).value_or(NAN));
        r.set("frame_clock", std::string("cpu"));
        put_metrics(r, compare(file));
        row_images_.push_back(file);
        std::string note = fmt::format(
            "{}diffuse transfer per pixel ({}x{} stratified cosine rays, computed once at order "
            "{}), 1-thread CPU dot product: an upper bound of SH PRT accuracy",
            shadows ? "" : "no visibility, SH-prefiltered irradiance environment; ",
            b.sh_rays_per_side, b.sh_rays_per_side, t.order);
        if (t.diffuse_only) note += "; non-Lambert materials: diffuse part only";
        r.set("note", note);
        say(fmt::format("baseline {}: relMSE {:.4g}, PSNR {:.2f} dB, {:.3f} ms (CPU)", name,
                        r.number("relmse"), r.number("psnr_linear_db"),
                        statistics::median(ms).value_or(NAN)));
        rows.push_back(r);
      }
    };
    if (!b.sh_orders.empty()) {
      std::vector<int> orders = b.sh_orders;
      std::sort(orders.begin(), orders.end());
      orders.erase(std::unique(orders.begin(), orders.end()), orders.end());
      run(true, orders, "sh");
    }
    if (b.ibl) run(false, {kMaxShOrder}, "ibl");
  }
  if (b.equal_time) {
    const double pixels = double(width_) * height_;
    const int spp =
        std::max(1, int(std::floor(default_frame_ms / 1000.0 * ref_samples_per_s_ / pixels)));
    const fs::path file = dir_ / "renders" / "mc-equal-time.exr";
    const json rep = run_tool("baseline mc-equal-time",
                              {tool("trillium"), "reference", desc_.file.string(), "-o",
                               file.string(), "--spp", std::to_string(spp), "--size", size_arg(),
                               "--seed", "1", "--threads", threads_arg(), "--json", "-q"},
                              dir_ / "logs" / "mc-equal-time.log");
    Row r;
    r.set("name", std::string("mc-equal-time"));
    r.set("kind", std::string("mc"));
    r.set("budget", fmt::format("{} spp", spp));
    const double ms = rep.value("render_seconds", NAN) * 1000.0;
    r.set("cpu_frame_ms", ms);
    r.set("frame_ms", ms);
    r.set("frame_clock", std::string("cpu"));
    put_metrics(r, compare(file));
    row_images_.push_back(file);
    r.set("note",
          fmt::format("trillium reference, seed 1: {} spp fit the default setting's {:.3g} ms "
                      "at the reference's {:.3g} samples/s ({} threads); no precomputed data",
                      spp, default_frame_ms, ref_samples_per_s_, rep.value("threads", 0)));
    say(fmt::format("baseline mc-equal-time: {} spp, relMSE {:.4g}, PSNR {:.2f} dB, {:.1f} ms", spp,
                    r.number("relmse"), r.number("psnr_linear_db"), ms));
    rows.push_back(r);
  }
}

SweepResult Sweep::run() {
  const auto t_start = std::chrono::steady_clock::now();
  tools_ = o_.tools_dir.empty() ? executable_dir() : o_.tools_dir;
  for (const char* t : {"trillium", "trillium-player"}) {
    if (!fs::exists(tool(t)))
      throw std::runtime_error(
          fmt::format("{}: not found (the sweep runs the tools next to itself)", tool(t).string()));
  }
  if (!fs::exists(o_.scene))
    throw std::invalid_argument(o_.scene.string() + ": no such scene file");
  try {
    desc_ = scene::load_scene(o_.scene);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  scene_key_ = desc_.file.string() + "\n" + fnv_hex(read_file(desc_.file));
  const Grid grid = o_.quick       ? quick_grid()
                    : o_.grid_file ? load_grid(*o_.grid_file)
                                   : default_grid();
  width_ = o_.width > 0 ? o_.width : o_.quick ? 96 : desc_.width;
  height_ = o_.height > 0 ? o_.height : o_.quick ? 96 : desc_.height;
  spp_ = o_.reference_spp;
  max_spp_ = o_.reference_max_spp > 0 ? o_.reference_max_spp : o_.quick ? 8192 : 65536;
  const double start_db = o_.reference_start_db > 0 ? o_.reference_start_db : o_.quick ? 34 : 40;
  dir_ = o_.out_dir;
  for (const char* sub : {"", "cache", "renders", "logs"}) {
    std::error_code ec;
    fs::create_directories(dir_ / sub, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("{}: cannot create ({})", (dir_ / sub).string(), ec.message()));
  }
  say(fmt::format("sweep {}: {} settings{}, {}x{}, output {}", o_.scene.string(),
                  grid.settings.size(), o_.quick ? " (quick)" : "", width_, height_,
                  dir_.string()));
  if (o_.score_meshes) mesh_mask();
  reference(start_db);
  std::vector<Row> rows;
  double default_ms = NAN;
  for (size_t i = 0; i < grid.settings.size(); ++i) {
    rows.push_back(measure(grid.settings[i], i, grid.settings.size()));
    if (grid.settings[i].is_default) default_ms = rows.back().number("gl_frame_ms");
  }
  if (std::isnan(default_ms)) {
    for (size_t i = 0; i < grid.settings.size() && std::isnan(default_ms); ++i)
      if (grid.settings[i].paper) default_ms = rows[i].number("gl_frame_ms");
    if (std::isnan(default_ms)) default_ms = rows.front().number("gl_frame_ms");
  }
  baselines(grid, rows, default_ms);
  refine_reference(rows);

  std::vector<Point2> by_time, by_size;
  for (const Row& r : rows) {
    by_time.push_back({r.number("frame_ms"), r.number("relmse"), true});
    by_size.push_back({r.number("total_bytes"), r.number("relmse"), r.text("kind") != "mc"});
  }
  const std::vector<bool> ft = pareto_front(by_time), fsz = pareto_front(by_size);
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].set("pareto_time", bool(ft[i]));
    rows[i].set("pareto_size", bool(fsz[i]));
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::string truth =
      std::isnan(ref_noise_db_)
          ? std::string()
          : fmt::format(
                ", its own noise {:.1f} dB (estimated from two independent halves; "
                "best setting {:.1f} dB, margin asked {:.0f} dB{})",
                ref_noise_db_, best_psnr_db_, o_.reference_margin_db,
                ref_noise_db_ >= best_psnr_db_ + o_.reference_margin_db
                    ? ""
                    : ", not met within --reference-max-spp");
  const std::string notes = fmt::format(
      "Scene `{}`, {}x{} pixels; converged reference: `trillium reference`, {} spp, seed 0 "
      "(`reference.exr`){}. Errors over {}, tone mapper pbr-neutral for "
      "the sRGB PSNR and SSIM; relMSE = sum (t - r)^2 / sum r^2. GL frame times: median GPU time "
      "of `trillium-player --headless` ({} frames, first left out) on `{}`; CPU: `trillium-player "
      "--headless --cpu` ({} frames). Baselines are timed on the CPU: SH PRT and IBL as the "
      "per-pixel dot product (1 thread), Monte Carlo as its render time. SH transfer is per pixel "
      "(an upper bound of SH PRT's accuracy); glossy materials are covered by their diffuse part "
      "only. Sizes: object archive (per part in results.csv) + light archive; SH: float32 transfer "
      "per covered pixel + float32 RGB light. Front t / s: Pareto front of relMSE against frame "
      "time / total size. Sweep wall time {:.0f} s.\n",
      o_.scene.string(), width_, height_, spp_, truth, scored_on(), o_.gl_frames, gl_device_,
      o_.cpu_frames, wall);
  SweepResult res;
  res.rows = rows;
  res.report = {
      {"scene", desc_.file.string()},
      {"width", width_},
      {"height", height_},
      {"reference_spp", spp_},
      {"reference_samples_per_second", ref_samples_per_s_},
      {"reference_noise_psnr_db", std::isnan(ref_noise_db_) ? json(nullptr) : json(ref_noise_db_)},
      {"reference_margin_db", o_.reference_margin_db},
      {"scored_on", o_.score_meshes ? "meshes" : "covered"},
      {"scored_pixels", o_.score_meshes ? json(mask_pixels_) : json(nullptr)},
      {"best_psnr_linear_db", std::isnan(best_psnr_db_) ? json(nullptr) : json(best_psnr_db_)},
      {"gl_device", gl_device_},
      {"gl_frames", o_.gl_frames},
      {"cpu_frames", o_.cpu_frames},
      {"quick", o_.quick},
      {"wall_seconds", wall},
      {"columns", json::array()},
      {"rows", to_json(rows)}};
  for (const Column& c : columns())
    res.report["columns"].push_back({{"name", c.name}, {"description", c.description}});
  format::write_file_atomically(dir_ / "results.csv", to_csv(rows));
  format::write_file_atomically(dir_ / "results.md",
                                to_markdown(rows, "trillium sweep: " + scene_name(), notes));
  format::write_file_atomically(dir_ / "results.json", res.report.dump(2));
  PlotSpec pt, ps;
  pt.title = "Error vs frame time: " + scene_name();
  pt.x_label = "frame time, ms (settings: GL; baselines: CPU)";
  pt.y_label = "relative MSE";
  ps.title = "Error vs size: " + scene_name();
  ps.x_label = "object + light archive, bytes";
  ps.y_label = "relative MSE";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    pt.points.push_back({r.number("frame_ms"), r.number("relmse"), r.text("name"), r.text("kind"),
                         r.flag("pareto_time"), r.flag("paper")});
    if (r.text("kind") != "mc")
      ps.points.push_back({r.number("total_bytes"), r.number("relmse"), r.text("name"),
                           r.text("kind"), r.flag("pareto_size"), r.flag("paper")});
  }
  if (!std::isnan(ref_noise_db_)) {
    pt.floor_y = ps.floor_y = noise_relmse();
    pt.floor_label = ps.floor_label =
        fmt::format("the reference's own noise ({:.1f} dB)", ref_noise_db_);
  }
  write_plot(pt, dir_ / "error-vs-frame-time");
  write_plot(ps, dir_ / "error-vs-size");
  PlotSpec pl;
  pl.series = level_series(rows);
  if (!pl.series.empty()) {
    pl.title = "Error vs level: " + scene_name();
    pl.x_label = "basis level of the bake";
    pl.y_label = "relative MSE";
    pl.log_x = false;
    pl.floor_y = pt.floor_y;
    pl.floor_label = pt.floor_label;
    write_plot(pl, dir_ / "error-vs-level");
  }
  say(fmt::format("wrote {}/results.csv, results.md, results.json and the plots ({:.0f} s)",
                  dir_.string(), wall));
  return res;
}

}  // namespace

SweepResult run_sweep(const SweepOptions& options) {
  Sweep s(options);
  return s.run();
}

}  // namespace trillium::sweep
