// The JSON scene format (documented in README.md). Every key is checked against the keys its
// object may have, so a typo is an error rather than a silently ignored setting.
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <glm/geometric.hpp>

#include "format/scene/json_reader.h"
#include "format/scene/scene_detail.h"

namespace trillium::scene::detail {
namespace {

constexpr std::initializer_list<const char*> kMeshExtensions = {".obj", ".ply", ".off", ".gltf",
                                                                ".glb"};
constexpr std::initializer_list<const char*> kTextureExtensions = {".png", ".jpg", ".jpeg", ".exr",
                                                                   ".hdr"};
constexpr std::initializer_list<const char*> kEnvironmentExtensions = {".exr", ".hdr"};

bool is_gltf(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gltf" || ext == ".glb";
}

Material read_material(const Value& v, const std::string& name, const std::filesystem::path& dir) {
  Material m;
  m.name = name;
  m.json_pointer = v.pointer();
  const std::string type = v["type"].string();
  auto texture = [&](const char* key) -> std::optional<std::filesystem::path> {
    if (!v.has(key)) return std::nullopt;
    return v[key].existing_file(dir, kTextureExtensions);
  };
  auto normal_map = [&] {
    m.normal_texture = texture("normal_texture");
    if (v.has("normal_scale")) {
      if (!m.normal_texture) v["normal_scale"].fail("'normal_scale' needs a 'normal_texture'");
      m.normal_scale = v["normal_scale"].non_negative();
    }
  };
  if (type == "lambert") {
    v.expect_object({"type", "albedo", "albedo_texture", "normal_texture", "normal_scale"});
    m.type = MaterialType::kLambert;
    if (v.has("albedo")) m.base_color = v["albedo"].colour(1.0);
    m.base_color_texture = texture("albedo_texture");
    normal_map();
  } else if (type == "metallic-roughness") {
    v.expect_object({"type", "base_color", "metallic", "roughness", "base_color_texture",
                     "metallic_roughness_texture", "normal_texture", "normal_scale"});
    m.type = MaterialType::kMetallicRoughness;
    if (v.has("base_color")) m.base_color = v["base_color"].colour(1.0);
    if (v.has("metallic"))
      m.metallic = v["metallic"].in_range(0, 1, false, false, "a metallic value");
    if (v.has("roughness")) {
      m.roughness = v["roughness"].in_range(0, 1, false, false, "a roughness");
    }
    m.base_color_texture = texture("base_color_texture");
    m.metallic_roughness_texture = texture("metallic_roughness_texture");
    normal_map();
  } else if (type == "phong") {
    v.expect_object({"type", "diffuse", "specular", "exponent", "diffuse_texture", "normal_texture",
                     "normal_scale"});
    m.type = MaterialType::kPhong;
    if (v.has("diffuse")) m.base_color = v["diffuse"].colour(1.0);
    if (v.has("specular")) m.specular = v["specular"].colour(1.0);
    if (v.has("exponent")) m.exponent = v["exponent"].non_negative();
    m.base_color_texture = texture("diffuse_texture");
    normal_map();
    // Normalised Phong reflects k_d + k_s of the light at most: above 1 it creates energy.
    for (int c = 0; c < 3; ++c) {
      if (m.base_color[c] + m.specular[c] > 1.0) {
        v[v.has("specular") ? "specular" : "diffuse"].fail(
            "diffuse + specular exceeds 1 in channel " + std::to_string(c) +
            " (the material would reflect more light than it receives)");
      }
    }
  } else {
    v["type"].fail("unknown material type \"" + type +
                   "\" (expected \"lambert\", \"metallic-roughness\" or \"phong\")");
  }
  return m;
}

std::string material_ref(const Value& v, const Scene& s) {
  const std::string name = v.string();
  if (s.materials.count(name)) return name;
  std::string known;
  for (const auto& [k, m] : s.materials) known += (known.empty() ? "" : ", ") + k;
  v.fail("unknown material \"" + name + "\" (defined: " + (known.empty() ? "none" : known) + ")");
}

Transform read_transform(const Value& v) {
  v.expect_object({"scale", "translate", "rotate_deg"});
  Transform t;
  if (v.has("scale")) t.scale = v["scale"].positive();
  if (v.has("translate")) t.translate = v["translate"].vec3();
  if (v.has("rotate_deg")) t.rotate_deg = v["rotate_deg"].vec3();
  return t;
}

Camera read_camera(const Value& v) {
  v.expect_object({"position", "target", "up", "fov_y_deg"});
  Camera c;
  if (v.has("position")) c.position = v["position"].vec3();
  if (v.has("target")) c.target = v["target"].vec3();
  if (v.has("up")) c.up = v["up"].vec3();
  if (v.has("fov_y_deg")) {
    c.fov_y_deg = v["fov_y_deg"].in_range(0, 180, true, true, "a vertical field of view (degrees)");
  }
  const glm::dvec3 f = c.target - c.position;
  if (glm::length(f) < 1e-9) {
    (v.has("target") ? v["target"] : v).fail("the camera's target equals its position");
  }
  if (glm::length(c.up) < 1e-9 ||
      glm::length(glm::cross(glm::normalize(f), glm::normalize(c.up))) < 1e-6) {
    (v.has("up") ? v["up"] : v).fail("'up' is zero or parallel to the view direction");
  }
  return c;
}

Environment read_environment(const Value& v, const std::filesystem::path& dir) {
  v.expect_object({"file", "rotation_deg", "intensity", "sun", "constant"});
  Environment e;
  e.json_pointer = v.pointer();
  if (v.has("file")) e.file = v["file"].existing_file(dir, kEnvironmentExtensions);
  for (const char* key : {"rotation_deg", "intensity"}) {
    if (v.has(key) && !e.file)
      v[key].fail(std::string("'") + key + "' applies to an environment 'file' only");
  }
  if (v.has("rotation_deg")) e.rotation_deg = v["rotation_deg"].number();
  if (v.has("intensity")) e.intensity = v["intensity"].non_negative();
  if (v.has("sun")) {
    const Value s = v["sun"];
    s.expect_object({"direction", "angular_radius_deg", "radiance", "irradiance"});
    Sun sun;
    sun.direction = s["direction"].vec3();
    if (glm::length(sun.direction) < 1e-12) s["direction"].fail("the sun direction is zero");
    sun.direction = glm::normalize(sun.direction);
    if (s.has("angular_radius_deg")) {
      sun.angular_radius_deg =
          s["angular_radius_deg"].in_range(0, 90, true, false, "an angular radius (degrees)");
    }
    if (s.has("radiance") == s.has("irradiance"))
      s.fail("give exactly one of 'radiance' and 'irradiance'");
    if (s.has("radiance")) {
      sun.radiance = s["radiance"].colour(INFINITY);
    } else {
      // A uniform disk of angular radius r and radiance L gives irradiance pi sin^2(r) L at
      // normal incidence.
      const double r = sun.angular_radius_deg * std::numbers::pi / 180.0;
      sun.radiance =
          s["irradiance"].colour(INFINITY) / (std::numbers::pi * std::sin(r) * std::sin(r));
    }
    e.sun = sun;
  }
  if (v.has("constant")) e.constant = v["constant"].colour(INFINITY);
  if (!e.file && !e.sun && !e.constant) v.fail("no light: give a 'file', a 'sun' or a 'constant'");
  return e;
}

}  // namespace

Scene load_json_scene(const std::filesystem::path& file, const std::filesystem::path& absolute) {
  std::ifstream in(absolute, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw SceneError(file, "", "cannot read the file");
  const json doc = parse_json_strict(file, text.str());
  const std::filesystem::path dir = absolute.parent_path();
  const Value root(file, doc, "");
  root.expect_object({"meshes", "materials", "ground", "camera", "image", "environment"});

  Scene s;
  s.file = absolute;
  // Materials first: meshes and the ground refer to them by name.
  if (root.has("materials")) {
    const Value mats = root["materials"];
    if (!mats.raw().is_object())
      mats.fail("expected an object of named materials, got " + describe(mats.raw()));
    for (const auto& [name, value] : mats.raw().items()) {
      const Value mv(file, value, mats.pointer() + "/" + pointer_token(name));
      if (name.empty()) mv.fail("a material name must not be empty");
      s.materials[name] = read_material(mv, name, dir);
    }
  }

  const Value meshes = root["meshes"];
  if (!meshes.raw().is_array() || meshes.size() == 0) {
    meshes.fail("expected a non-empty array of meshes, got " + describe(meshes.raw()));
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Value mv = meshes.at(i);
    mv.expect_object({"file", "material", "transform", "subdivision"});
    MeshInstance m;
    m.json_pointer = mv.pointer();
    m.file = mv["file"].existing_file(dir, kMeshExtensions);
    if (mv.has("material")) {
      m.material = material_ref(mv["material"], s);
    } else if (!is_gltf(m.file)) {
      mv.fail("missing key 'material' (only glTF files bring their own materials)");
    }
    if (mv.has("transform")) m.transform = read_transform(mv["transform"]);
    if (mv.has("subdivision")) m.subdivision = mv["subdivision"].integer(0, 6);
    s.meshes.push_back(std::move(m));
  }

  if (root.has("ground")) {
    const Value g = root["ground"];
    g.expect_object({"height", "half_size", "material", "uv_scale"});
    Ground ground;
    if (g.has("height")) ground.height = g["height"].number();
    if (g.has("half_size")) ground.half_size = g["half_size"].positive();
    ground.material = material_ref(g["material"], s);
    if (g.has("uv_scale")) ground.uv_scale = g["uv_scale"].positive();
    s.ground = ground;
  }
  if (root.has("camera")) s.camera = read_camera(root["camera"]);
  if (root.has("image")) {
    const Value im = root["image"];
    im.expect_object({"width", "height"});
    if (im.has("width")) s.width = im["width"].integer(1, 32768);
    if (im.has("height")) s.height = im["height"].integer(1, 32768);
  }
  s.environment = read_environment(root["environment"], dir);
  return s;
}

}  // namespace trillium::scene::detail
