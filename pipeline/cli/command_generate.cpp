// trillium generate NAME -o OUT: inputs that need no download (pipeline/generate/generators.h):
// the generated scenes (a folder with scene.json and its meshes, maps and textures), the
// floor-tiles texture, and environment maps (an .exr, streamed, so 16384 x 8192 fits in a few
// MiB of memory).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pipeline/common/progress.h"
#include "pipeline/generate/generators.h"

namespace trillium::cli {
namespace {

struct GenerateArgs {
  std::string name, output, size, env_size, sky, radiance;
  int texture_size = 0, threads = 0;
  double sun_elevation = 0, sun_azimuth = 0, radius = 0, ratio = 0;
  bool json = false, quiet = false, progress = false;
};

int parse_int(const std::string& s, const std::string& flag) {
  size_t end = 0;
  int v = 0;
  try {
    v = std::stoi(s, &end);
  } catch (const std::exception&) {
    end = std::string::npos;
  }
  if (end != s.size() || v <= 0)
    throw std::invalid_argument(flag + ": expected a positive integer, got '" + s + "'");
  return v;
}

// "WxH", or "N": N x N for images and textures, N x N/2 (at least 1) for environment maps.
glm::ivec2 parse_size(const std::string& s, const std::string& flag, bool map) {
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos) {
    const int n = parse_int(s, flag);
    return {n, map ? std::max(1, n / 2) : n};
  }
  return {parse_int(s.substr(0, x), flag), parse_int(s.substr(x + 1), flag)};
}

// "v" (grey) or "r,g,b".
glm::dvec3 parse_colour(const std::string& s, const std::string& flag) {
  glm::dvec3 c;
  int n = 0;
  size_t start = 0;
  try {
    while (n < 3) {
      const size_t comma = s.find(',', start);
      const std::string part = s.substr(start, comma == std::string::npos ? comma : comma - start);
      size_t end = 0;
      c[n++] = std::stod(part, &end);
      if (end != part.size()) throw std::invalid_argument("junk");
      if (comma == std::string::npos) break;
      start = comma + 1;
      if (n == 3) throw std::invalid_argument("too many");
    }
  } catch (const std::exception&) {
    n = 0;
  }
  if (n == 1) return glm::dvec3(c[0]);
  if (n != 3) throw std::invalid_argument(flag + ": expected a value or R,G,B, got '" + s + "'");
  return c;
}

void run(const GenerateArgs& a, const CLI::App& cmd) {
  const auto start = std::chrono::steady_clock::now();
  const generate::GeneratorInfo* info = generate::find_generator(a.name);
  if (!info) generate::generate(a.name, a.output, {});  // throws, listing the known names
  const bool map = info->output == generate::OutputKind::kExrFile;
  auto given = [&](const char* flag) { return cmd.count(flag) > 0; };

  generate::GenerateOptions o;
  if (given("--size")) o.size = parse_size(a.size, "--size", map);
  if (given("--env-size")) o.env_size = parse_size(a.env_size, "--env-size", true);
  if (given("--texture-size")) o.texture_size = a.texture_size;
  if (given("--sun-elevation")) o.sun_elevation_deg = a.sun_elevation;
  if (given("--sun-azimuth")) o.sun_azimuth_deg = a.sun_azimuth;
  if (given("--radius")) o.radius_deg = a.radius;
  if (given("--ratio")) o.ratio = a.ratio;
  if (given("--sky")) o.sky = parse_colour(a.sky, "--sky");
  if (given("--radiance")) o.radiance = parse_colour(a.radiance, "--radiance");
  o.threads = a.threads;

  const auto mode = pipeline::Progress::mode_from_flags(a.quiet, a.progress);
  constexpr uint64_t kSteps = 1000;
  std::unique_ptr<pipeline::Progress> bar;
  o.progress = [&](double f) {
    if (!bar) bar = std::make_unique<pipeline::Progress>("generate " + a.name, kSteps, mode);
    bar->advance_to(f);
  };
  const std::vector<generate::GeneratedFile> files = generate::generate(a.name, a.output, o);
  if (bar) bar->finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (a.json) {
    nlohmann::ordered_json report = {
        {"generator", a.name}, {"output", a.output}, {"seconds", seconds}};
    report["files"] = nlohmann::ordered_json::array();
    for (const auto& f : files) {
      nlohmann::ordered_json j = {{"path", f.path.string()}, {"role", f.role}};
      if (f.role == "mesh") {
        j["vertices"] = f.vertices;
        j["triangles"] = f.triangles;
      }
      if (f.width > 0) {
        j["width"] = f.width;
        j["height"] = f.height;
      }
      report["files"].push_back(j);
    }
    std::printf("%s\n", report.dump(2).c_str());
  } else if (!a.quiet) {
    for (const auto& f : files) {
      std::string what;
      if (f.role == "mesh")
        what = fmt::format(": {} vertices, {} triangles", f.vertices, f.triangles);
      if (f.width > 0) what = fmt::format(": {}x{}", f.width, f.height);
      fmt::print(stderr, "{} {}{}\n", f.role, f.path.string(), what);
    }
    fmt::print(stderr, "generate {}: {} file{} in {:.2f} s\n", a.name, files.size(),
               files.size() == 1 ? "" : "s", seconds);
  }
}

std::string generator_list() {
  std::string s = "Generators (folder: -o names a directory; .exr: -o names the map):\n";
  for (const auto& g : generate::generators()) {
    std::string opts;
    for (const auto& o : g.options) opts += " --" + o;
    s += fmt::format("  {:<15} {} [{}]\n  {:<15} options:{}\n", g.name, g.summary,
                     g.output == generate::OutputKind::kFolder ? "folder" : ".exr", "", opts);
  }
  s += "Defaults: --size 512 (sphere-box, textured-floor, floor-tiles), 512x256 (direction-map),\n"
       "256 (furnace), 1024x512 (maps); --env-size 1024x512; --texture-size 512;\n"
       "sun-sky: --sun-elevation 30 --sun-azimuth 0 --radius 0.5 --ratio 1e5 --sky 1;\n"
       "sphere-box: 35, -120, 0.5, 5e4, 0.25; textured-floor: 35, -120, 0.5, 1e4, 0.5;\n"
       "constant: --radiance 1. Azimuth is measured from +X towards +Z (0: the map's centre).";
  return s;
}

}  // namespace

void register_generate(CLI::App& app) {
  auto a = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand(
      "generate", "Write inputs that need no download: test scenes, textures, environment maps");
  std::vector<std::string> names;
  for (const auto& g : generate::generators()) names.push_back(g.name);
  cmd->add_option("name", a->name, "What to generate (listed below)")
      ->required()
      ->check(CLI::IsMember(names));
  cmd->add_option("-o,--output", a->output, "Output folder (scenes, textures) or .exr file (maps)")
      ->required();
  cmd->add_option("--size", a->size,
                  "Scene image size or map size: N or WxH (a map of width N is N x N/2; default "
                  "per generator, below)");
  cmd->add_option("--env-size", a->env_size, "Size of a scene's map: W or WxH (default 1024x512)");
  cmd->add_option("--texture-size", a->texture_size, "Side of the floor texture (default 512)")
      ->check(CLI::Range(8, 16384));
  cmd->add_option("--sun-elevation", a->sun_elevation,
                  "Sun elevation above the horizon, degrees (default per generator)");
  cmd->add_option("--sun-azimuth", a->sun_azimuth,
                  "Sun azimuth from +X towards +Z, degrees (default per generator)");
  cmd->add_option("--radius", a->radius, "Sun angular radius, degrees (default 0.5)");
  cmd->add_option("--ratio", a->ratio, "Sun radiance / sky radiance (default per generator)");
  cmd->add_option("--sky", a->sky, "Sky radiance: V or R,G,B (default per generator)");
  cmd->add_option("--radiance", a->radiance, "Constant map radiance: V or R,G,B (default 1)");
  cmd->add_option("--threads", a->threads,
                  "Worker threads (0: all cores); bytes do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "Print a JSON report of the files written on stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing but errors (and --json)");
  cmd->add_flag("--progress", a->progress,
                "Draw the progress bar even when stderr is not a terminal");
  cmd->footer(generator_list());
  cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace trillium::cli
