// The JSON scene format: every feature parsed to the documented values, every kind of error
// reported with its file and JSON pointer, and the golden scenes of tests/data/golden unchanged.
#include "format/scene/scene.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "tests/format/scene/scene_test_util.h"

namespace trillium::scene {
namespace {

using nlohmann::json;
using Scenes = testing::ScratchDir;

// A valid scene using every feature; tests below break one thing at a time.
json full_scene() {
  return json::parse(R"({
    "meshes": [
      {"file": "meshes/bunny.off", "material": "clay",
       "transform": {"scale": 2.0, "translate": [1, 2, 3], "rotate_deg": [10, 20, 30]},
       "subdivision": 2},
      {"file": "robot.glb"},
      {"file": "robot.glb", "material": "brass"}
    ],
    "materials": {
      "clay": {"type": "lambert", "albedo": [0.8, 0.7, 0.6], "albedo_texture": "tex/clay.png",
               "normal_texture": "tex/n.png", "normal_scale": 0.5},
      "brass": {"type": "metallic-roughness", "base_color": [0.9, 0.7, 0.3], "metallic": 1.0,
                "roughness": 0.3, "base_color_texture": "tex/bc.png",
                "metallic_roughness_texture": "tex/mr.png", "normal_texture": "tex/n.png"},
      "plastic": {"type": "phong", "diffuse": [0.5, 0.4, 0.3], "specular": [0.4, 0.4, 0.4],
                  "exponent": 64, "diffuse_texture": "tex/clay.png"},
      "floor": {"type": "lambert"}
    },
    "ground": {"height": -0.5, "half_size": 20, "material": "floor", "uv_scale": 4},
    "camera": {"position": [0, 1, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_y_deg": 40},
    "image": {"width": 640, "height": 360},
    "environment": {"file": "sky.hdr", "rotation_deg": 90, "intensity": 2.5,
                    "sun": {"direction": [0, 2, 0], "angular_radius_deg": 1.0,
                            "radiance": [1000, 900, 800]},
                    "constant": [0.1, 0.2, 0.3]}
  })");
}

class SceneFormat : public Scenes {
 protected:
  void SetUp() override {
    Scenes::SetUp();
    for (const char* f : {"meshes/bunny.off", "robot.glb", "tex/clay.png", "tex/n.png",
                          "tex/bc.png", "tex/mr.png", "sky.hdr", "sky.exr", "mesh.obj"}) {
      write(f, "placeholder");
    }
  }
  // Error message of the full scene after patch(j).
  template <class Patch>
  std::string error_after(Patch&& patch) {
    json j = full_scene();
    patch(j);
    write("scene.json", j.dump(1));
    return error_of("scene.json");
  }
};

TEST_F(SceneFormat, EveryFeatureParses) {
  write("scene.json", full_scene().dump(2));
  const Scene s = load_scene("scene.json");
  EXPECT_EQ(s.file, dir_ / "scene.json");
  ASSERT_EQ(s.meshes.size(), 3u);
  const MeshInstance& bunny = s.meshes[0];
  EXPECT_EQ(bunny.file, dir_ / "meshes/bunny.off");  // relative to the scene file, absolute
  EXPECT_EQ(bunny.material, "clay");
  EXPECT_EQ(bunny.transform.scale, 2.0);
  EXPECT_EQ(bunny.transform.translate, glm::dvec3(1, 2, 3));
  EXPECT_EQ(bunny.transform.rotate_deg, glm::dvec3(10, 20, 30));
  EXPECT_EQ(bunny.subdivision, 2);
  EXPECT_EQ(bunny.json_pointer, "/meshes/0");
  EXPECT_EQ(s.meshes[1].material, "");  // glTF: its own materials
  EXPECT_EQ(s.meshes[1].transform.scale, 1.0);
  EXPECT_EQ(s.meshes[2].material, "brass");  // glTF with an override

  ASSERT_EQ(s.materials.size(), 4u);
  const Material& clay = s.materials.at("clay");
  EXPECT_EQ(clay.type, MaterialType::kLambert);
  EXPECT_EQ(clay.base_color, glm::dvec3(0.8, 0.7, 0.6));
  EXPECT_EQ(clay.base_color_texture, dir_ / "tex/clay.png");
  EXPECT_EQ(clay.normal_texture, dir_ / "tex/n.png");
  EXPECT_EQ(clay.normal_scale, 0.5);
  EXPECT_EQ(clay.json_pointer, "/materials/clay");
  const Material& brass = s.materials.at("brass");
  EXPECT_EQ(brass.type, MaterialType::kMetallicRoughness);
  EXPECT_EQ(brass.base_color, glm::dvec3(0.9, 0.7, 0.3));
  EXPECT_EQ(brass.metallic, 1.0);
  EXPECT_EQ(brass.roughness, 0.3);
  EXPECT_EQ(brass.base_color_texture, dir_ / "tex/bc.png");
  EXPECT_EQ(brass.metallic_roughness_texture, dir_ / "tex/mr.png");
  EXPECT_EQ(brass.normal_scale, 1.0);
  const Material& plastic = s.materials.at("plastic");
  EXPECT_EQ(plastic.type, MaterialType::kPhong);
  EXPECT_EQ(plastic.base_color, glm::dvec3(0.5, 0.4, 0.3));
  EXPECT_EQ(plastic.specular, glm::dvec3(0.4));
  EXPECT_EQ(plastic.exponent, 64.0);
  EXPECT_EQ(plastic.base_color_texture, dir_ / "tex/clay.png");
  const Material& floor = s.materials.at("floor");  // defaults
  EXPECT_EQ(floor.base_color, glm::dvec3(0.8));
  EXPECT_FALSE(floor.base_color_texture.has_value());

  ASSERT_TRUE(s.ground.has_value());
  EXPECT_EQ(s.ground->height, -0.5);
  EXPECT_EQ(s.ground->half_size, 20.0);
  EXPECT_EQ(s.ground->material, "floor");
  EXPECT_EQ(s.ground->uv_scale, 4.0);

  EXPECT_EQ(s.camera.position, glm::dvec3(0, 1, 5));
  EXPECT_EQ(s.camera.target, glm::dvec3(0, 0.5, 0));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.camera.fov_y_deg, 40.0);
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 360);

  const Environment& e = s.environment;
  EXPECT_EQ(e.file, dir_ / "sky.hdr");
  EXPECT_EQ(e.rotation_deg, 90.0);
  EXPECT_EQ(e.intensity, 2.5);
  ASSERT_TRUE(e.sun.has_value());
  EXPECT_EQ(e.sun->direction, glm::dvec3(0, 1, 0));  // normalised
  EXPECT_EQ(e.sun->angular_radius_deg, 1.0);
  EXPECT_EQ(e.sun->radiance, glm::dvec3(1000, 900, 800));
  EXPECT_EQ(e.constant, glm::dvec3(0.1, 0.2, 0.3));
}

TEST_F(SceneFormat, DefaultsOfOptionalParts) {
  write("scene.json", R"({"meshes": [{"file": "mesh.obj", "material": "m"}],
                          "materials": {"m": {"type": "metallic-roughness"}},
                          "environment": {"constant": [1, 1, 1]}})");
  const Scene s = load_scene("scene.json");
  EXPECT_FALSE(s.ground.has_value());
  EXPECT_EQ(s.width, 512);
  EXPECT_EQ(s.height, 512);
  EXPECT_EQ(s.camera.fov_y_deg, 35.0);
  EXPECT_EQ(s.camera.position, glm::dvec3(0, 1, 4));
  EXPECT_EQ(s.materials.at("m").metallic, 0.0);
  EXPECT_EQ(s.materials.at("m").roughness, 0.5);
  EXPECT_FALSE(s.environment.file.has_value());
  EXPECT_FALSE(s.environment.sun.has_value());
  EXPECT_EQ(s.environment.constant, glm::dvec3(1.0));
  EXPECT_EQ(s.meshes[0].transform.matrix(), glm::dmat4(1.0));
}

TEST_F(SceneFormat, SunIrradianceIsConvertedToDiskRadiance) {
  json j = full_scene();
  j["environment"] = json::parse(R"({"sun": {"direction": [1, 1, 0], "angular_radius_deg": 0.5,
                                             "irradiance": [3, 3, 3]}})");
  write("scene.json", j.dump());
  const Scene s = load_scene("scene.json");
  const double r = 0.5 * std::numbers::pi / 180;
  // A uniform disk: E = L * pi * sin^2(r) at normal incidence.
  EXPECT_NEAR(s.environment.sun->radiance.x * std::numbers::pi * std::sin(r) * std::sin(r), 3.0,
              1e-12);
  EXPECT_NEAR(s.environment.sun->direction.x, std::sqrt(0.5), 1e-15);
}

TEST(Transform, ScaleThenXYZEulerThenTranslate) {
  auto apply = [](const Transform& t, glm::dvec3 p) {
    return glm::dvec3(t.matrix() * glm::dvec4(p, 1.0));
  };
  auto near = [](glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) < 1e-12; };
  Transform t;
  t.rotate_deg = {90, 0, 0};  // +Y -> +Z (right-hand rule about +X)
  EXPECT_TRUE(near(apply(t, {0, 1, 0}), {0, 0, 1}));
  t.rotate_deg = {0, 90, 0};  // +Z -> +X
  EXPECT_TRUE(near(apply(t, {0, 0, 1}), {1, 0, 0}));
  t.rotate_deg = {0, 0, 90};  // +X -> +Y
  EXPECT_TRUE(near(apply(t, {1, 0, 0}), {0, 1, 0}));
  // X first, then Y: +Y -(Rx 90)-> +Z -(Ry 90)-> +X. (Y first would give Rx(+Y) = +Z.)
  t.rotate_deg = {90, 90, 0};
  EXPECT_TRUE(near(apply(t, {0, 1, 0}), {1, 0, 0}));
  // Scale first, translate last.
  t.rotate_deg = {0, 0, 90};
  t.scale = 2;
  t.translate = {10, 20, 30};
  EXPECT_TRUE(near(apply(t, {1, 0, 0}), {10, 22, 30}));
}

TEST_F(SceneFormat, GoldenScenesParseUnchanged) {
  const std::filesystem::path golden =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden";
  for (const char* name : {"bunny-forest", "sphere-sun"}) {
    const Scene s = load_scene(golden / name / "scene.json");
    ASSERT_EQ(s.meshes.size(), 1u) << name;
    EXPECT_EQ(s.meshes[0].file.filename(), "mesh.ply");
    EXPECT_EQ(s.meshes[0].material, "m");
    EXPECT_EQ(s.materials.at("m").type, MaterialType::kLambert);
    EXPECT_EQ(s.materials.at("m").base_color, glm::dvec3(0.8));
    EXPECT_EQ(s.materials.at("g").base_color, glm::dvec3(0.5));
    ASSERT_TRUE(s.ground.has_value());
    EXPECT_EQ(s.ground->height, 0.0);
    EXPECT_EQ(s.ground->half_size, 50.0);
    EXPECT_EQ(s.ground->material, "g");
    EXPECT_EQ(s.width, 256);
    EXPECT_EQ(s.height, 256);
    EXPECT_TRUE(s.environment.file.has_value());
    EXPECT_EQ(s.environment.rotation_deg, 0.0);
    EXPECT_EQ(s.environment.intensity, 1.0);
  }
  const Scene bunny = load_scene(golden / "bunny-forest/scene.json");
  EXPECT_EQ(bunny.camera.position, glm::dvec3(-2.4, 1.7, 2.2));
  EXPECT_EQ(bunny.camera.fov_y_deg, 32.0);
  EXPECT_EQ(bunny.environment.file->filename(), "forest.exr");
  const Scene sun = load_scene(golden / "sphere-sun/scene.json");
  EXPECT_EQ(sun.camera.target, glm::dvec3(-0.3, 0.35, 0.0 - 0.2));
  EXPECT_EQ(sun.environment.file->filename(), "sun_sky.exr");
}

TEST_F(SceneFormat, NegativeScaleMessageIsExact) {
  EXPECT_EQ(error_after([](json& j) { j["meshes"][0]["transform"]["scale"] = -1; }),
            "scene.json: /meshes/0/transform/scale: expected a positive number, got -1");
}

TEST_F(SceneFormat, EachErrorNamesItsPointer) {
  struct Case {
    const char* what;
    std::function<void(json&)> patch;
    std::string expected;  // the message after "scene.json: "
  };
  const std::vector<Case> cases = {
      {"unknown top-level key", [](json& j) { j["enviroment"] = j["environment"]; },
       "/enviroment: unknown key 'enviroment' (did you mean 'environment'?); allowed here: meshes, "
       "materials, ground, camera, image, environment"},
      {"unknown nested key", [](json& j) { j["meshes"][0]["transform"]["scael"] = 2; },
       "/meshes/0/transform/scael: unknown key 'scael' (did you mean 'scale'?); allowed here: "
       "scale, translate, rotate_deg"},
      {"key of another material type", [](json& j) { j["materials"]["clay"]["metallic"] = 1; },
       "/materials/clay/metallic: unknown key 'metallic'; allowed here: type, albedo, "
       "albedo_texture, normal_texture, normal_scale"},
      {"wrong type", [](json& j) { j["camera"]["fov_y_deg"] = "wide"; },
       "/camera/fov_y_deg: expected a vertical field of view (degrees) in (0, 180), got a string "
       "(\"wide\")"},
      {"bad fov", [](json& j) { j["camera"]["fov_y_deg"] = 180; },
       "/camera/fov_y_deg: expected a vertical field of view (degrees) in (0, 180), got 180"},
      {"zero fov", [](json& j) { j["camera"]["fov_y_deg"] = 0; },
       "/camera/fov_y_deg: expected a vertical field of view (degrees) in (0, 180), got 0"},
      {"vector length",
       [](json& j) {
         j["camera"]["position"] = {0, 1};
       },
       "/camera/position: expected an array of 3 numbers, got an array of 2"},
      {"vector element", [](json& j) { j["meshes"][0]["transform"]["translate"][2] = nullptr; },
       "/meshes/0/transform/translate/2: expected a number, got null"},
      {"missing mesh file", [](json& j) { j["meshes"][0]["file"] = "nope.ply"; },
       "/meshes/0/file: file not found: " +
           (std::filesystem::current_path() / "nope.ply").string()},
      {"unsupported mesh format", [](json& j) { j["meshes"][0]["file"] = "sky.exr"; },
       "/meshes/0/file: unsupported file type 'sky.exr' (expected .obj, .ply, .off, .gltf, .glb)"},
      {"missing texture", [](json& j) { j["materials"]["brass"]["normal_texture"] = "tex/x.png"; },
       "/materials/brass/normal_texture: file not found: " +
           (std::filesystem::current_path() / "tex/x.png").string()},
      {"missing environment file", [](json& j) { j["environment"]["file"] = "none.exr"; },
       "/environment/file: file not found: " +
           (std::filesystem::current_path() / "none.exr").string()},
      {"environment format", [](json& j) { j["environment"]["file"] = "tex/n.png"; },
       "/environment/file: unsupported file type 'n.png' (expected .exr, .hdr)"},
      {"unknown material", [](json& j) { j["meshes"][0]["material"] = "steel"; },
       "/meshes/0/material: unknown material \"steel\" (defined: brass, clay, floor, plastic)"},
      {"ground material", [](json& j) { j["ground"].erase("material"); },
       "/ground: missing key 'material'"},
      {"mesh without material", [](json& j) { j["meshes"][0].erase("material"); },
       "/meshes/0: missing key 'material' (only glTF files bring their own materials)"},
      {"no meshes", [](json& j) { j["meshes"] = json::array(); },
       "/meshes: expected a non-empty array of meshes, got an array of 0"},
      {"meshes missing", [](json& j) { j.erase("meshes"); }, "/: missing key 'meshes'"},
      {"material type", [](json& j) { j["materials"]["clay"]["type"] = "glass"; },
       "/materials/clay/type: unknown material type \"glass\" (expected \"lambert\", "
       "\"metallic-roughness\" or \"phong\")"},
      {"albedo range", [](json& j) { j["materials"]["clay"]["albedo"][1] = 1.5; },
       "/materials/clay/albedo/1: expected a value in [0, 1], got 1.5"},
      {"roughness range", [](json& j) { j["materials"]["brass"]["roughness"] = -0.1; },
       "/materials/brass/roughness: expected a roughness in [0, 1], got -0.1"},
      {"phong energy",
       [](json& j) {
         j["materials"]["plastic"]["specular"] = {0.6, 0.4, 0.4};
       },
       "/materials/plastic/specular: diffuse + specular exceeds 1 in channel 0 (the material would "
       "reflect more light than it receives)"},
      {"phong exponent", [](json& j) { j["materials"]["plastic"]["exponent"] = -1; },
       "/materials/plastic/exponent: expected a non-negative number, got -1"},
      {"normal scale alone",
       [](json& j) {
         j["materials"]["brass"].erase("normal_texture");
         j["materials"]["brass"]["normal_scale"] = 2;
       },
       "/materials/brass/normal_scale: 'normal_scale' needs a 'normal_texture'"},
      {"half size", [](json& j) { j["ground"]["half_size"] = 0; },
       "/ground/half_size: expected a positive number, got 0"},
      {"uv scale", [](json& j) { j["ground"]["uv_scale"] = -2; },
       "/ground/uv_scale: expected a positive number, got -2"},
      {"image width", [](json& j) { j["image"]["width"] = 0; },
       "/image/width: expected an integer in [1, 32768], got 0"},
      {"image height fraction", [](json& j) { j["image"]["height"] = 10.5; },
       "/image/height: expected an integer in [1, 32768], got 10.5"},
      {"subdivision", [](json& j) { j["meshes"][0]["subdivision"] = 9; },
       "/meshes/0/subdivision: expected an integer in [0, 6], got 9"},
      {"camera target",
       [](json& j) {
         j["camera"]["target"] = {0, 1, 5};
       },
       "/camera/target: the camera's target equals its position"},
      {"camera up",
       [](json& j) {
         j["camera"]["up"] = {0, 1, 10};
       },
       "/camera/up: 'up' is zero or parallel to the view direction"},
      {"no light", [](json& j) { j["environment"] = json::object(); },
       "/environment: no light: give a 'file', a 'sun' or a 'constant'"},
      {"environment missing", [](json& j) { j.erase("environment"); },
       "/: missing key 'environment'"},
      {"rotation without a map", [](json& j) { j["environment"].erase("file"); },
       "/environment/rotation_deg: 'rotation_deg' applies to an environment 'file' only"},
      {"negative intensity", [](json& j) { j["environment"]["intensity"] = -1; },
       "/environment/intensity: expected a non-negative number, got -1"},
      {"sun radius", [](json& j) { j["environment"]["sun"]["angular_radius_deg"] = 0; },
       "/environment/sun/angular_radius_deg: expected an angular radius (degrees) in (0, 90], got "
       "0"},
      {"sun radiance and irradiance",
       [](json& j) {
         j["environment"]["sun"]["irradiance"] = {1, 1, 1};
       },
       "/environment/sun: give exactly one of 'radiance' and 'irradiance'"},
      {"sun direction",
       [](json& j) {
         j["environment"]["sun"]["direction"] = {0, 0, 0};
       },
       "/environment/sun/direction: the sun direction is zero"},
      {"negative constant", [](json& j) { j["environment"]["constant"][0] = -0.1; },
       "/environment/constant/0: expected a non-negative number, got -0.1"},
      {"not an object",
       [](json& j) {
         j["camera"] = json::array({1, 2});
       },
       "/camera: expected an object, got an array of 2"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(error_after(c.patch), "scene.json: " + c.expected) << c.what;
  }
}

TEST_F(SceneFormat, JsonSyntaxAndDuplicateKeys) {
  write("scene.json", "{\n  \"meshes\": [\n    {\"file\": \"mesh.obj\",}\n  ]\n}\n");
  const std::string syntax = error_of("scene.json");
  EXPECT_EQ(syntax.rfind("scene.json: line 3, column ", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("invalid JSON: syntax error"), std::string::npos) << syntax;
  write("scene.json", R"({"meshes": [{"file": "mesh.obj", "material": "m"},
                                      {"file": "mesh.obj", "material": "m", "material": "n"}],
                          "materials": {"m": {"type": "lambert"}}, "environment": {"constant": [1, 1, 1]}})");
  EXPECT_EQ(error_of("scene.json"), "scene.json: /meshes/1/material: duplicate key");
  EXPECT_EQ(error_of("missing.json"), "missing.json: file not found");
}

TEST_F(SceneFormat, PathsAreRelativeToTheSceneFile) {
  write("scenes/deep/scene.json",
        R"({"meshes": [{"file": "../../meshes/bunny.off", "material": "m"}],
      "materials": {"m": {"type": "lambert", "albedo_texture": "/)" +
            (dir_ / "tex/clay.png").string().substr(1) + R"("}},
      "environment": {"file": "../../sky.exr"}})");
  const Scene s = load_scene("scenes/deep/scene.json");
  EXPECT_EQ(s.file, dir_ / "scenes/deep/scene.json");
  EXPECT_EQ(s.meshes[0].file, dir_ / "meshes/bunny.off");
  EXPECT_EQ(s.materials.at("m").base_color_texture, dir_ / "tex/clay.png");  // absolute stays
  EXPECT_EQ(s.environment.file, dir_ / "sky.exr");
  // The message names the scene file as it was given.
  write("scenes/deep/bad.json", R"({"meshes": [{"file": "bunny.off", "material": "m"}],
      "materials": {"m": {"type": "lambert"}}, "environment": {"constant": [1, 1, 1]}})");
  EXPECT_EQ(error_of("scenes/deep/bad.json"),
            "scenes/deep/bad.json: /meshes/0/file: file not found: " +
                (dir_ / "scenes/deep/bunny.off").string());
}

}  // namespace
}  // namespace trillium::scene
