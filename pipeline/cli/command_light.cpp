// trillium light ENV -o LIGHT.glb: an environment becomes a light archive (pipeline/lighting):
// a rotation table (the paper's strategy) and/or the prefiltered environment of the per-pixel
// lookup. ENV is an environment map (.exr, .hdr), a scene file (its environment, analytic parts
// included), or a generated light: "constant:R[,G,B]" or
// "sun:DX,DY,DZ,RADIUS_DEG,RADIANCE[,SKY]" (a disk of RADIANCE in a constant SKY, map frame).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "format/container/archive_io.h"
#include "format/conventions/rotation_grid.h"
#include "format/scene/scene.h"
#include "pipeline/common/depfile.h"
#include "pipeline/common/progress.h"
#include "pipeline/lighting/environment_source.h"
#include "pipeline/lighting/light_table.h"
#include "pipeline/lighting/prefilter.h"

namespace trillium::cli {
namespace {

struct LightArgs {
  std::string env, output, strategy = "both", grid = "hopf", dims, encoding = "snorm16", depfile;
  int level = 5, table_level = 1, lookup_size = 0, threads = 0;
  bool clamp = false, json = false, quiet = false;
};

std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  for (const std::string& s : CLI::detail::split(text, ',')) {
    try {
      v.push_back(std::stod(s));
    } catch (const std::exception&) {
      throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, s));
    }
  }
  return v;
}

// The files load() reads: none for the analytic forms, the scene file and its map, or the map.
std::vector<std::filesystem::path> input_files(const LightArgs& a) {
  if (a.env.rfind("constant:", 0) == 0 || a.env.rfind("sun:", 0) == 0) return {};
  const std::filesystem::path env = std::filesystem::absolute(a.env).lexically_normal();
  const std::string ext = env.extension().string();
  if (ext == ".json" || ext == ".gltf" || ext == ".glb") {
    const scene::Scene sc = scene::load_scene(a.env);
    std::vector<std::filesystem::path> files = {env};
    if (sc.environment.file) files.push_back(sc.environment.file->lexically_normal());
    return files;
  }
  return {env};
}

pipeline::EnvironmentSource load(const LightArgs& a, std::vector<std::string>* warnings,
                                 double* rotation, double* intensity) {
  pipeline::EnvironmentLoadOptions opt{a.clamp, warnings};
  if (a.env.rfind("constant:", 0) == 0) {
    const auto v = numbers(a.env.substr(9), "constant");
    pipeline::EnvironmentSource s;
    s.name = a.env;
    s.constant = v.size() == 1 ? glm::dvec3(v[0]) : glm::dvec3(v.at(0), v.at(1), v.at(2));
    return s;
  }
  if (a.env.rfind("sun:", 0) == 0) {
    const auto v = numbers(a.env.substr(4), "sun");
    if (v.size() < 5)
      throw std::invalid_argument("sun: expected DX,DY,DZ,RADIUS_DEG,RADIANCE[,SKY]");
    pipeline::EnvironmentSource s;
    s.name = a.env;
    pipeline::EnvironmentSource::Disk d;
    d.direction = glm::normalize(glm::dvec3(v[0], v[1], v[2]));
    d.angular_radius = v[3] * 3.14159265358979323846 / 180.0;
    d.radiance = glm::dvec3(v[4]);
    s.sun = d;
    if (v.size() > 5) s.constant = glm::dvec3(v[5]);
    return s;
  }
  const std::string ext = std::filesystem::path(a.env).extension().string();
  if (ext == ".json" || ext == ".gltf" || ext == ".glb") {
    const scene::Scene sc = scene::load_scene(a.env);
    *rotation = sc.environment.rotation_deg;
    *intensity = sc.environment.intensity;
    return pipeline::load_environment(sc.environment, opt);
  }
  return pipeline::load_environment_file(a.env, opt);
}

void run_light(const LightArgs& a) {
  if (a.quiet) pipeline::Progress::set_default_mode(pipeline::Progress::Mode::kNever);
  const bool table = a.strategy == "table" || a.strategy == "both";
  const bool lookup = a.strategy == "lookup" || a.strategy == "both";
  if (!table && !lookup)
    throw std::invalid_argument("--strategy: '" + a.strategy + "' is not table, lookup or both");
  std::vector<std::string> warnings;
  double rotation = 0, intensity = 1;
  const pipeline::EnvironmentSource env = load(a, &warnings, &rotation, &intensity);
  for (const std::string& w : warnings) fmt::print(stderr, "trillium: warning: {}\n", w);

  format::LightArchive archive;
  archive.basis = format::BasisId::current(table ? a.table_level : a.level);
  archive.rotation_deg = rotation;
  archive.intensity = intensity;
  const int n = a.lookup_size > 0 ? a.lookup_size : pipeline::default_base_size(env);
  const auto chain = pipeline::octahedral_mip_chain(pipeline::octahedral_base_means(env, n), n);
  nlohmann::json info = {{"environment", env.name}, {"prefiltered_size", n}};
  if (lookup) archive.prefiltered = pipeline::encode_prefiltered(chain, n, env.name);
  if (table) {
    pipeline::LightTableOptions to;
    to.level = a.table_level;
    to.threads = a.threads;
    std::vector<uint32_t> dims;
    for (double d : numbers(a.dims.empty() ? (a.grid == "hopf" ? "2,42" : "24,12,24") : a.dims,
                            "--grid-dims")) {
      dims.push_back(static_cast<uint32_t>(d));
    }
    to.grid = conventions::RotationGrid::from_name(a.grid == "hopf"    ? "hopf-icosa"
                                                   : a.grid == "euler" ? "euler-zyz"
                                                                       : a.grid,
                                                   dims);
    if (!format::parse_encoding(a.encoding, &to.encoding))
      throw std::invalid_argument("--encoding: unknown '" + a.encoding + "'");
    archive.table = pipeline::build_light_table(chain, n, to);
    info["table"] = {
        {"grid", to.grid.name()},
        {"dims", dims},
        {"samples", to.grid.size()},
        {"level", to.level},
        {"covering_radius_deg", to.grid.covering_radius(4000) * 180 / 3.14159265358979323846}};
  }
  const glm::dvec3 power = env.total_power();
  info["total_power"] = {power.x, power.y, power.z};
  archive.bake_info = {{"generator", "trillium light"}, {"strategy", a.strategy}};
  const format::ArchiveStats stats = format::write_light_archive(a.output, archive);
  info["file_bytes"] = stats.file_bytes;
  if (!a.depfile.empty()) pipeline::write_depfile(a.depfile, a.output, input_files(a));
  if (a.json) {
    fmt::print("{}\n", info.dump(2));
  } else if (!a.quiet) {
    fmt::print("light {} -> {} ({} bytes): {}\n", env.name, a.output, stats.file_bytes,
               info.dump());
  }
}

}  // namespace

void register_light(CLI::App& app) {
  auto a = std::make_shared<LightArgs>();
  auto* cmd = app.add_subcommand(
      "light", "Turn an environment into a light archive (rotation table and/or prefiltered map)");
  cmd->add_option("env", a->env,
                  "Environment: .exr/.hdr map, scene file, constant:R[,G,B] or "
                  "sun:DX,DY,DZ,RADIUS_DEG,RADIANCE[,SKY]")
      ->required();
  cmd->add_option("-o,--output", a->output, "Light archive to write (.glb)")->required();
  cmd->add_option("--strategy", a->strategy,
                  "table (the paper), lookup (per-pixel) or both (the default: an archive that "
                  "serves both presets)")
      ->capture_default_str();
  cmd->add_option("--level", a->level, "Basis level the archive is marked for (lookup only)")
      ->check(CLI::Range(0, 7))
      ->capture_default_str();
  cmd->add_option("--table-level", a->table_level, "Basis level of the rotation table")
      ->check(CLI::Range(0, 5))
      ->capture_default_str();
  cmd->add_option("--grid", a->grid,
                  "Rotation grid: hopf (uniform SO(3)) or euler (the paper's ZYZ grid)")
      ->capture_default_str();
  cmd->add_option("--grid-dims", a->dims,
                  "Grid dimensions: hopf D,M (default 2,42); euler Na,Nb,Ng (default 24,12,24)");
  cmd->add_option("--lookup-size", a->lookup_size,
                  "Prefiltered octahedral map size (power of two; 0: from the map)")
      ->capture_default_str();
  cmd->add_option("--encoding", a->encoding, "Table encoding: snorm16, snorm8, float16, float32")
      ->capture_default_str();
  cmd->add_flag("--clamp", a->clamp,
                "Repair NaN, infinite and negative map values (with a warning) instead of failing");
  cmd->add_option("--threads", a->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--depfile", a->depfile,
                  "Also write a Make/Ninja depfile naming the output and every file read");
  cmd->add_flag("--json", a->json, "Print a JSON report");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bars or report");
  cmd->callback([a] { run_light(*a); });
}

}  // namespace trillium::cli
