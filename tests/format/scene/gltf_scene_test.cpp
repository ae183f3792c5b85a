// A glTF file given directly as a scene: one instance with its own materials, the camera of its
// first perspective camera node from the node's world transform, and errors by glTF pointer.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numbers>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "format/scene/scene.h"
#include "tests/format/scene/scene_test_util.h"

namespace trillium::scene {
namespace {

using nlohmann::json;
using GltfScene = testing::ScratchDir;

// Root node 0: translate (1, 2, 3), scale 2, children [2, 1]. Node 2 has an orthographic camera
// (skipped); node 1 translates (1, 0, 0) and turns +90 degrees about +Y, with the perspective
// camera: world position (1, 2, 3) + 2 (1, 0, 0) = (3, 2, 3), looking down R_y(90) (0, 0, -1) =
// (-1, 0, 0), up +Y.
json camera_gltf() {
  const double s = std::sqrt(0.5);
  return {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes",
       {{{"translation", {1, 2, 3}}, {"scale", {2, 2, 2}}, {"children", {2, 1}}},
        {{"translation", {1, 0, 0}}, {"rotation", {0, s, 0, s}}, {"camera", 1}},
        {{"camera", 0}}}},
      {"cameras",
       {{{"type", "orthographic"},
         {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
        {{"type", "perspective"},
         {"perspective", {{"yfov", 0.8}, {"aspectRatio", 1.5}, {"znear", 0.1}}}}}},
      {"buffers", {{{"uri", "robot%20data.bin"}, {"byteLength", 4}}}},
  };
}

void expect_camera_of_camera_gltf(const Scene& s) {
  EXPECT_NEAR(glm::length(s.camera.position - glm::dvec3(3, 2, 3)), 0, 1e-12);
  EXPECT_NEAR(
      glm::length(glm::normalize(s.camera.target - s.camera.position) - glm::dvec3(-1, 0, 0)), 0,
      1e-12);
  EXPECT_NEAR(glm::length(s.camera.up - glm::dvec3(0, 1, 0)), 0, 1e-12);
  EXPECT_NEAR(s.camera.fov_y_deg, 0.8 * 180 / std::numbers::pi, 1e-12);
  EXPECT_EQ(s.height, 512);
  EXPECT_EQ(s.width, 768);  // aspect ratio 1.5
}

TEST_F(GltfScene, CameraFromTheFirstPerspectiveCameraNode) {
  write("robot.gltf", camera_gltf().dump());
  write("robot data.bin", "1234");  // percent-decoded URI
  const Scene s = load_scene("robot.gltf");
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].file, dir_ / "robot.gltf");
  EXPECT_EQ(s.meshes[0].material, "");
  EXPECT_EQ(s.meshes[0].transform.matrix(), glm::dmat4(1.0));
  EXPECT_TRUE(s.materials.empty());
  EXPECT_FALSE(s.ground.has_value());
  EXPECT_EQ(s.environment.constant, glm::dvec3(1.0));  // a white furnace unless a tool overrides
  expect_camera_of_camera_gltf(s);
}

TEST_F(GltfScene, GlbContainer) {
  std::string text = camera_gltf().dump();
  while (text.size() % 4) text += ' ';
  std::string glb = "glTF";
  auto u32 = [&](uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    glb.append(b, 4);
  };
  u32(2);
  u32(uint32_t(12 + 8 + text.size()));
  u32(uint32_t(text.size()));
  u32(0x4E4F534A);
  glb += text;
  write("robot.glb", glb);
  write("robot data.bin", "1234");
  expect_camera_of_camera_gltf(load_scene("robot.glb"));
  write("bad.glb", glb.substr(0, 4) + std::string("\x01\0\0\0", 4) + glb.substr(8));
  EXPECT_EQ(error_of("bad.glb"), "bad.glb: byte 4: GLB version 1 (expected 2)");
}

TEST_F(GltfScene, DefaultsWithoutACameraAndRootsWithoutScenes) {
  json j = camera_gltf();
  j.erase("scenes");
  j.erase("scene");
  j["nodes"][1].erase("camera");
  j["nodes"][2].erase("camera");
  j.erase("buffers");
  write("plain.gltf", j.dump());
  const Scene s = load_scene("plain.gltf");
  const Camera defaults;
  EXPECT_EQ(s.camera.position, defaults.position);
  EXPECT_EQ(s.camera.fov_y_deg, defaults.fov_y_deg);
  EXPECT_EQ(s.width, 512);
  // Without "scenes" the roots are the nodes nobody lists as a child: node 0 here.
  j["nodes"][1]["camera"] = 1;
  write("plain.gltf", j.dump());
  expect_camera_of_camera_gltf(load_scene("plain.gltf"));
}

TEST_F(GltfScene, ErrorsNameTheGltfPointer) {
  json j = camera_gltf();
  write("robot.gltf", j.dump());
  EXPECT_EQ(error_of("robot.gltf"),
            "robot.gltf: /buffers/0/uri: file not found: " + (dir_ / "robot data.bin").string());
  write("robot data.bin", "1234");
  j["nodes"][1]["camera"] = 7;
  write("robot.gltf", j.dump());
  EXPECT_EQ(error_of("robot.gltf"),
            "robot.gltf: /nodes/1/camera: camera index 7 out of range (2 cameras)");
  j = camera_gltf();
  j["nodes"][0]["children"] = {5};
  write("robot.gltf", j.dump());
  EXPECT_EQ(error_of("robot.gltf"),
            "robot.gltf: /nodes/0/children/0: node index 5 out of range (3 nodes)");
  j = camera_gltf();
  j["nodes"][2]["children"] = {0};  // node 2 is visited before the camera of node 1
  write("robot.gltf", j.dump());
  EXPECT_EQ(error_of("robot.gltf"),
            "robot.gltf: /nodes/2/children/0: the node hierarchy has a cycle");
  j = camera_gltf();
  j["cameras"][1]["perspective"]["yfov"] = 4;
  write("robot.gltf", j.dump());
  EXPECT_EQ(
      error_of("robot.gltf"),
      "robot.gltf: /cameras/1/perspective/yfov: expected a vertical field of view (radians) in "
      "(0, 3.141592654), got 4");
  j = camera_gltf();
  j["asset"]["version"] = "1.0";
  write("robot.gltf", j.dump());
  EXPECT_EQ(error_of("robot.gltf"), "robot.gltf: /asset/version: glTF version 1.0 (expected 2.x)");
}

}  // namespace
}  // namespace trillium::scene
