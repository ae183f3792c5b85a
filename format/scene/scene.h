// The scene description shared by every tool (bake, reference, player): a JSON file that places
// meshes (OBJ, PLY, OFF, glTF), gives them materials, adds an optional ground plane, a camera,
// the image size and the lighting. The format is documented, with an example per feature, in
// format/scene/README.md. A .gltf/.glb file can also be given directly as a scene.
//
// Conventions: docs/design.md §1 (glTF world axes, metres). Paths are resolved relative to the
// scene file. Parsing only: no mesh or image is read here (pipeline/import does that).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace trillium::scene {

// Raised for invalid scenes. what() is "<file>: <JSON pointer or glTF index>: <problem>".
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::filesystem::path& file, const std::string& where, const std::string& what);
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// world = translate * rotate * scale; rotate_deg = (x, y, z) Euler angles in degrees applied X
// first, then Y, then Z (matrix Rz * Ry * Rx, as Blender's XYZ Euler).
struct Transform {
  double scale = 1.0;
  glm::dvec3 translate{0.0};
  glm::dvec3 rotate_deg{0.0};
  glm::dmat4 matrix() const;
};

enum class MaterialType { kLambert, kMetallicRoughness, kPhong };

struct Material {
  std::string name;
  MaterialType type = MaterialType::kLambert;
  // Lambert: albedo. Metallic-roughness: base colour factor. Phong: diffuse colour.
  glm::dvec3 base_color{0.8};
  double metallic = 0.0;     // metallic-roughness
  double roughness = 0.5;    // metallic-roughness, perceptual (alpha = roughness^2)
  glm::dvec3 specular{0.0};  // Phong: specular colour (k_s)
  double exponent = 32.0;    // Phong: normalised exponent n
  // Optional textures (glTF semantics: base colour sRGB, metallic in B and roughness in G).
  std::optional<std::filesystem::path> base_color_texture;
  std::optional<std::filesystem::path> metallic_roughness_texture;
  std::optional<std::filesystem::path> normal_texture;
  double normal_scale = 1.0;
  std::string json_pointer;  // where it was defined, for messages
};

struct MeshInstance {
  std::filesystem::path file;  // absolute
  std::string material;        // key into Scene::materials; empty for glTF's own materials
  Transform transform;
  int subdivision = 0;  // OpenSubdiv levels requested for this mesh (0: none)
  std::string json_pointer;
};

// A square of side 2 half_size at y = height, centred at x = z = 0, normal +Y, finite.
struct Ground {
  double height = 0.0;
  double half_size = 50.0;
  std::string material;
  double uv_scale = 1.0;  // texture coordinates = (x, z) / uv_scale
};

struct Camera {
  glm::dvec3 position{0.0, 1.0, 4.0};
  glm::dvec3 target{0.0, 0.5, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 35.0;  // full vertical field of view
};

struct Sun {
  glm::dvec3 direction{0.0, 1.0, 0.0};  // towards the sun, normalised on load
  double angular_radius_deg = 0.5;
  glm::dvec3 radiance{1.0};  // radiance of the disk (not irradiance)
};

struct Environment {
  std::optional<std::filesystem::path> file;  // equirectangular EXR or .hdr
  double rotation_deg = 0.0;
  double intensity = 1.0;
  std::optional<Sun> sun;              // analytic form (may be combined with constant)
  std::optional<glm::dvec3> constant;  // constant radiance in every direction
  std::string json_pointer;
};

struct Scene {
  std::filesystem::path file;  // the scene file, absolute
  std::vector<MeshInstance> meshes;
  std::map<std::string, Material> materials;
  std::optional<Ground> ground;
  Camera camera;
  int width = 512;
  int height = 512;
  Environment environment;
};

// The file a glTF buffer or image URI refers to: percent-escapes decoded ("my%20mesh.bin" ->
// "my mesh.bin"), relative to the glTF file's folder. Not for data: URIs.
std::filesystem::path gltf_uri_path(const std::filesystem::path& gltf_file, const std::string& uri);

// Parses and validates a scene file (.json, or .gltf/.glb taken as a scene of one mesh with its
// own materials and, if present, its first perspective camera; such a scene has no ground and a
// constant white environment of 1). Checks that referenced files exist. Throws SceneError; its
// file part is `file` as given, while every path in the Scene is absolute.
Scene load_scene(const std::filesystem::path& file);

}  // namespace trillium::scene
