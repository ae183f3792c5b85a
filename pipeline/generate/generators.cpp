#include "pipeline/generate/generators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "format/io/atomic_file.h"
#include "pipeline/generate/environment_maps.h"
#include "pipeline/generate/environment_writer.h"
#include "pipeline/generate/floor_tiles.h"
#include "pipeline/generate/meshes.h"
#include "pipeline/generate/ply_writer.h"

namespace trillium::generate {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kSunOptions[] = {"sun-elevation", "sun-azimuth", "radius", "ratio", "sky"};

std::vector<std::string> with_sun(std::vector<std::string> v) {
  v.insert(v.end(), std::begin(kSunOptions), std::end(kSunOptions));
  return v;
}

// Defaults of the sun-bearing generators: the sun stands behind the scene, to the left of the
// camera (azimuth -120 deg: towards -X and -Z), so shadows fall towards the viewer.
struct SunDefaults {
  double elevation = 35.0, azimuth = -120.0, radius = 0.5, ratio, sky;
};

SunSky resolve_sun(const GenerateOptions& o, const SunDefaults& d) {
  SunSky s;
  s.elevation_deg = o.sun_elevation_deg.value_or(d.elevation);
  s.azimuth_deg = o.sun_azimuth_deg.value_or(d.azimuth);
  s.radius_deg = o.radius_deg.value_or(d.radius);
  s.ratio = o.ratio.value_or(d.ratio);
  s.sky = o.sky.value_or(glm::dvec3(d.sky));
  return s;
}

Json vec(const glm::dvec3& v) {
  return Json::array({v.x, v.y, v.z});
}

Json transform(double scale, const glm::dvec3& translate, const glm::dvec3& rotate_deg = {}) {
  return {{"scale", scale}, {"translate", vec(translate)}, {"rotate_deg", vec(rotate_deg)}};
}

Json camera(const glm::dvec3& position, const glm::dvec3& target, double fov_y_deg) {
  return {{"position", vec(position)},
          {"target", vec(target)},
          {"up", Json::array({0, 1, 0})},
          {"fov_y_deg", fov_y_deg}};
}

Json image_size(const glm::ivec2& s) {
  return {{"width", s.x}, {"height", s.y}};
}

Json lambert(const glm::dvec3& albedo) {
  return {{"type", "lambert"}, {"albedo", vec(albedo)}};
}

Json metal_rough(const glm::dvec3& base, double metallic, double roughness) {
  return {{"type", "metallic-roughness"},
          {"base_color", vec(base)},
          {"metallic", metallic},
          {"roughness", roughness}};
}

void check_size(const glm::ivec2& s, int max, const std::string& what) {
  if (s.x < 1 || s.y < 1 || s.x > max || s.y > max)
    throw std::invalid_argument(what + " must be in [1, " + std::to_string(max) +
                                "] per side, got " + std::to_string(s.x) + "x" +
                                std::to_string(s.y));
}

class Writer {
 public:
  Writer(fs::path dir, const GenerateOptions& o) : dir_(std::move(dir)), o_(o) {
    fs::create_directories(dir_);
  }

  void mesh(const std::string& file, const pipeline::TriangleMesh& m, const std::string& what) {
    write_ply(dir_ / file, m, {"trillium generate: " + what});
    GeneratedFile f{dir_ / file, "mesh"};
    f.vertices = m.vertex_count();
    f.triangles = m.triangles.size();
    files_.push_back(f);
  }

  void map(const std::string& file, const glm::ivec2& size, const RowFill& fill,
           const image::Metadata& meta) {
    write_map(dir_ / file, size, fill, meta, o_);
    GeneratedFile f{dir_ / file, "environment"};
    f.width = size.x;
    f.height = size.y;
    files_.push_back(f);
  }

  void textures(int size) {
    for (const fs::path& p : write_floor_tiles(dir_, "tiles", size)) {
      GeneratedFile f{p, "texture"};
      f.width = f.height = size;
      files_.push_back(f);
    }
  }

  void scene(const Json& j) {
    const fs::path p = dir_ / "scene.json";
    format::write_file_atomically(p, j.dump(2) + "\n");
    files_.push_back({p, "scene"});
  }

  std::vector<GeneratedFile> files() { return std::move(files_); }

  static void write_map(const fs::path& file, const glm::ivec2& size, const RowFill& fill,
                        image::Metadata meta, const GenerateOptions& o) {
    meta["convention"] =
        "equirectangular: u = 0.5 + atan2(z, x) / 2pi, v = acos(y) / pi, row 0 at the top; "
        "glTF world (+Y up)";
    StreamOptions s;
    s.threads = o.threads;
    if (o.progress) s.progress = [&](int rows) { o.progress(double(rows) / size.y); };
    write_environment_exr(file, size.x, size.y, fill, meta, s);
  }

 private:
  fs::path dir_;
  const GenerateOptions& o_;
  std::vector<GeneratedFile> files_;
};

image::Metadata sun_metadata(const SunSky& s) {
  const glm::dvec3 d = sun_direction(s.elevation_deg, s.azimuth_deg);
  return {{"generator", "trillium generate sun-sky"},
          {"content",
           "RGB radiance: constant sky + sun disk (texels the disk's edge crosses hold "
           "sky + sun * covered solid-angle fraction)"},
          {"sky",
           std::to_string(s.sky.x) + " " + std::to_string(s.sky.y) + " " + std::to_string(s.sky.z)},
          {"sun_direction",
           std::to_string(d.x) + " " + std::to_string(d.y) + " " + std::to_string(d.z)},
          {"sun_elevation_deg", std::to_string(s.elevation_deg)},
          {"sun_azimuth_deg", std::to_string(s.azimuth_deg)},
          {"sun_radius_deg", std::to_string(s.radius_deg)},
          {"sun_sky_ratio", std::to_string(s.ratio)}};
}

// --- scenes -----------------------------------------------------------------------------------

std::vector<GeneratedFile> sphere_box(const fs::path& dir, const GenerateOptions& o) {
  const glm::ivec2 size = o.size.value_or(glm::ivec2(512, 512));
  check_size(size, 32768, "sphere-box: --size");
  // Sun radiance 5e4 x sky 0.25: irradiance about 3 facing the sun, the sky gives pi * 0.25.
  const SunSky sun = resolve_sun(o, {.ratio = 5e4, .sky = 0.25});
  check_sun_sky(sun);
  Writer w(dir, o);
  w.mesh("sphere.ply", make_sphere({0, 0, 0}, 1.0, 5, Shading::kSmooth),
         "unit sphere at the origin, smooth normals (icosahedron subdivided 5 times)");
  w.mesh("box.ply", make_box({0, 0, 0}, {0.5, 0.5, 0.5}), "unit cube centred on the origin");
  Json j;
  j["meshes"] = Json::array({{{"file", "sphere.ply"},
                              {"material", "white"},
                              {"transform", transform(0.5, {-0.65, 0.5, 0.0})}},
                             {{"file", "box.ply"},
                              {"material", "red"},
                              {"transform", transform(0.7, {0.6, 0.35, 0.2}, {0, 30, 0})}}});
  j["materials"] = {{"white", lambert({0.8, 0.8, 0.8})},
                    {"red", metal_rough({0.8, 0.2, 0.15}, 0.0, 0.4)},
                    {"floor", lambert({0.5, 0.5, 0.5})}};
  j["ground"] = {{"height", 0.0}, {"half_size", 10.0}, {"material", "floor"}};
  j["camera"] = camera({0.9, 1.7, 3.6}, {0.0, 0.35, 0.0}, 35.0);
  j["image"] = image_size(size);
  j["environment"] = {{"sun",
                       {{"direction", vec(sun_direction(sun.elevation_deg, sun.azimuth_deg))},
                        {"angular_radius_deg", sun.radius_deg},
                        {"radiance", vec(sun.sun_radiance())}}},
                      {"constant", vec(sun.sky)}};
  w.scene(j);
  return w.files();
}

std::vector<GeneratedFile> direction_scene(const fs::path& dir, const GenerateOptions& o) {
  const glm::ivec2 size = o.size.value_or(glm::ivec2(512, 256));
  const glm::ivec2 env = o.env_size.value_or(glm::ivec2(1024, 512));
  check_size(size, 32768, "direction-map: --size");
  check_size(env, 65536, "direction-map: --env-size");
  Writer w(dir, o);
  w.map("direction.exr", env, direction_map(env.x, env.y),
        {{"generator", "trillium generate direction"},
         {"content", "RGB = 0.5 + 0.5 d, d the unit direction of the texel centre"}});
  w.mesh("sphere.ply", make_sphere({0, 0, 0}, 1.0, 5, Shading::kSmooth),
         "unit sphere at the origin, smooth normals (icosahedron subdivided 5 times)");
  Json j;
  j["meshes"] = Json::array({{{"file", "sphere.ply"},
                              {"material", "mirror"},
                              {"transform", transform(0.8, {4.0, -1.3, -1.6})}},
                             {{"file", "sphere.ply"},
                              {"material", "white"},
                              {"transform", transform(0.8, {4.0, -1.3, 1.6})}}});
  j["materials"] = {{"mirror", metal_rough({1.0, 1.0, 1.0}, 1.0, 0.05)},
                    {"white", lambert({1.0, 1.0, 1.0})}};
  j["camera"] = camera({0, 0, 0}, {1, 0, 0}, 90.0);
  j["image"] = image_size(size);
  j["environment"] = {{"file", "direction.exr"}, {"rotation_deg", 0.0}, {"intensity", 1.0}};
  w.scene(j);
  return w.files();
}

std::vector<GeneratedFile> furnace(const fs::path& dir, const GenerateOptions& o) {
  const glm::ivec2 size = o.size.value_or(glm::ivec2(256, 256));
  check_size(size, 32768, "furnace: --size");
  Writer w(dir, o);
  w.mesh("sphere.ply", make_sphere({0, 0, 0}, 1.0, 3, Shading::kFaceted),
         "unit sphere at the origin, faceted (normal = face normal; icosahedron subdivided 3 "
         "times)");
  Json j;
  j["meshes"] = Json::array({{{"file", "sphere.ply"},
                              {"material", "white"},
                              {"transform", transform(0.5, {0.0, 0.5, 0.0})}}});
  j["materials"] = {{"white", lambert({1.0, 1.0, 1.0})}};
  j["camera"] = camera({0.0, 0.5, 3.0}, {0.0, 0.5, 0.0}, 30.0);
  j["image"] = image_size(size);
  j["environment"] = {{"constant", Json::array({1.0, 1.0, 1.0})}};
  w.scene(j);
  return w.files();
}

std::vector<GeneratedFile> textured_floor(const fs::path& dir, const GenerateOptions& o) {
  const glm::ivec2 size = o.size.value_or(glm::ivec2(512, 512));
  const glm::ivec2 env = o.env_size.value_or(glm::ivec2(1024, 512));
  const int tex = o.texture_size.value_or(512);
  check_size(size, 32768, "textured-floor: --size");
  check_size(env, 65536, "textured-floor: --env-size");
  const SunSky sun = resolve_sun(o, {.ratio = 1e4, .sky = 0.5});
  const RowFill sky = sun_sky_map(env.x, env.y, sun);
  Writer w(dir, o);
  w.textures(tex);
  w.map("sky.exr", env, sky, sun_metadata(sun));
  w.mesh("sphere.ply", make_sphere({0, 0, 0}, 1.0, 5, Shading::kSmooth),
         "unit sphere at the origin, smooth normals (icosahedron subdivided 5 times)");
  Json j;
  j["meshes"] = Json::array({{{"file", "sphere.ply"},
                              {"material", "chrome"},
                              {"transform", transform(0.5, {0.0, 0.5, 0.0})}}});
  j["materials"] = {{"chrome", metal_rough({0.95, 0.93, 0.88}, 1.0, 0.08)},
                    {"tiles",
                     {{"type", "metallic-roughness"},
                      {"base_color", Json::array({1.0, 1.0, 1.0})},
                      {"metallic", 1.0},
                      {"roughness", 1.0},
                      {"base_color_texture", "tiles_base_color.png"},
                      {"metallic_roughness_texture", "tiles_metallic_roughness.png"}}}};
  j["ground"] = {{"height", 0.0}, {"half_size", 8.0}, {"material", "tiles"}, {"uv_scale", 2.0}};
  j["camera"] = camera({1.7, 1.2, 2.7}, {0.0, 0.4, 0.0}, 40.0);
  j["image"] = image_size(size);
  j["environment"] = {{"file", "sky.exr"}, {"rotation_deg", 0.0}, {"intensity", 1.0}};
  w.scene(j);
  return w.files();
}

std::vector<GeneratedFile> floor_tiles(const fs::path& dir, const GenerateOptions& o) {
  const int size = o.size ? o.size->x : 512;
  if (o.size && o.size->x != o.size->y)
    throw std::invalid_argument("floor-tiles: --size is the texture's side (one number)");
  Writer w(dir, o);
  w.textures(size);
  return w.files();
}

// --- maps -------------------------------------------------------------------------------------

glm::ivec2 map_size(const GenerateOptions& o, const std::string& name) {
  const glm::ivec2 s = o.size.value_or(glm::ivec2(1024, 512));
  check_size(s, 65536, name + ": --size");
  return s;
}

GeneratedFile one_map(const fs::path& file, const glm::ivec2& s, const RowFill& fill,
                      const image::Metadata& meta, const GenerateOptions& o) {
  if (file.extension() != ".exr")
    throw std::invalid_argument("-o " + file.string() + ": an environment map is an .exr file");
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  Writer::write_map(file, s, fill, meta, o);
  GeneratedFile f{file, "environment"};
  f.width = s.x;
  f.height = s.y;
  return f;
}

std::vector<GeneratedFile> constant_env(const fs::path& file, const GenerateOptions& o) {
  const glm::ivec2 s = map_size(o, "constant");
  const glm::dvec3 c = o.radiance.value_or(glm::dvec3(1.0));
  return {one_map(file, s, constant_map(s.x, s.y, c),
                  {{"generator", "trillium generate constant"},
                   {"content", "RGB radiance, every texel " + std::to_string(c.x) + " " +
                                   std::to_string(c.y) + " " + std::to_string(c.z)}},
                  o)};
}

std::vector<GeneratedFile> sun_sky_env(const fs::path& file, const GenerateOptions& o) {
  const glm::ivec2 s = map_size(o, "sun-sky");
  const SunSky sun = resolve_sun(o, {.elevation = 30.0, .azimuth = 0.0, .ratio = 1e5, .sky = 1.0});
  return {one_map(file, s, sun_sky_map(s.x, s.y, sun), sun_metadata(sun), o)};
}

std::vector<GeneratedFile> direction_env(const fs::path& file, const GenerateOptions& o) {
  const glm::ivec2 s = map_size(o, "direction");
  return {one_map(file, s, direction_map(s.x, s.y),
                  {{"generator", "trillium generate direction"},
                   {"content", "RGB = 0.5 + 0.5 d, d the unit direction of the texel centre"}},
                  o)};
}

using Run = std::vector<GeneratedFile> (*)(const fs::path&, const GenerateOptions&);

struct Entry {
  GeneratorInfo info;
  Run run;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = {
      {{"sphere-box", OutputKind::kFolder,
        "a sphere and a box on a ground plane under a small sun in a constant sky",
        with_sun({"size"})},
       sphere_box},
      {{"direction-map",
        OutputKind::kFolder,
        "the colour-coded direction map seen from the origin, with a mirror and a Lambert "
        "sphere: the conventions in one picture",
        {"size", "env-size"}},
       direction_scene},
      {{"furnace",
        OutputKind::kFolder,
        "white furnace: constant environment 1, faceted Lambert sphere of albedo 1 (answer: 1)",
        {"size"}},
       furnace},
      {{"textured-floor", OutputKind::kFolder,
        "a chrome sphere on a tiled floor whose base colour, roughness and metallic come from "
        "textures, under a sun-sky map",
        with_sun({"size", "env-size", "texture-size"})},
       textured_floor},
      {{"floor-tiles",
        OutputKind::kFolder,
        "the tiled floor's base colour and metallic-roughness PNGs",
        {"size"}},
       floor_tiles},
      {{"constant", OutputKind::kExrFile, "a constant environment map", {"size", "radiance"}},
       constant_env},
      {{"sun-sky", OutputKind::kExrFile, "a constant sky with a sun disk", with_sun({"size"})},
       sun_sky_env},
      {{"direction",
        OutputKind::kExrFile,
        "the colour-coded direction map (RGB = 0.5 + 0.5 d)",
        {"size"}},
       direction_env},
  };
  return kEntries;
}

void check_options(const GeneratorInfo& g, const GenerateOptions& o) {
  const std::pair<const char*, bool> given[] = {{"size", o.size.has_value()},
                                                {"env-size", o.env_size.has_value()},
                                                {"texture-size", o.texture_size.has_value()},
                                                {"sun-elevation", o.sun_elevation_deg.has_value()},
                                                {"sun-azimuth", o.sun_azimuth_deg.has_value()},
                                                {"radius", o.radius_deg.has_value()},
                                                {"ratio", o.ratio.has_value()},
                                                {"sky", o.sky.has_value()},
                                                {"radiance", o.radiance.has_value()}};
  for (const auto& [name, set] : given) {
    if (!set || std::find(g.options.begin(), g.options.end(), name) != g.options.end()) continue;
    std::string takes;
    for (const std::string& t : g.options) takes += (takes.empty() ? "--" : ", --") + t;
    throw std::invalid_argument(g.name + ": --" + name + " does not apply (" + g.name + " takes " +
                                (takes.empty() ? "no options" : takes) + ")");
  }
}

}  // namespace

const std::vector<GeneratorInfo>& generators() {
  static const std::vector<GeneratorInfo> kInfos = [] {
    std::vector<GeneratorInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return kInfos;
}

const GeneratorInfo* find_generator(const std::string& name) {
  for (const GeneratorInfo& g : generators())
    if (g.name == name) return &g;
  return nullptr;
}

std::vector<GeneratedFile> generate(const std::string& name, const fs::path& output,
                                    const GenerateOptions& options) {
  for (const Entry& e : entries()) {
    if (e.info.name != name) continue;
    check_options(e.info, options);
    return e.run(output, options);
  }
  std::string names;
  for (const GeneratorInfo& g : generators()) names += (names.empty() ? "" : ", ") + g.name;
  throw std::invalid_argument("unknown generator '" + name + "' (known: " + names + ")");
}

}  // namespace trillium::generate
