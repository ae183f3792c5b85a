#include "format/scene/scene.h"

#include <algorithm>
#include <cctype>

#include <glm/gtc/matrix_transform.hpp>

#include "format/scene/scene_detail.h"

namespace trillium::scene {
namespace {

std::string compose(const std::filesystem::path& file, const std::string& where,
                    const std::string& what) {
  return file.string() + ": " + (where.empty() ? "" : where + ": ") + what;
}

}  // namespace

SceneError::SceneError(const std::filesystem::path& file, const std::string& where,
                       const std::string& what)
    : std::runtime_error(compose(file, where, what)), where_(where) {}

glm::dmat4 Transform::matrix() const {
  const glm::dvec3 r = glm::radians(rotate_deg);
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translate);
  m = glm::rotate(m, r.z, glm::dvec3(0, 0, 1));
  m = glm::rotate(m, r.y, glm::dvec3(0, 1, 0));
  m = glm::rotate(m, r.x, glm::dvec3(1, 0, 0));
  return glm::scale(m, glm::dvec3(scale));
}

Scene load_scene(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw SceneError(file, "", "file not found");
  const std::filesystem::path absolute = std::filesystem::absolute(file).lexically_normal();
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".gltf" || ext == ".glb") return detail::load_gltf_scene(file, absolute);
  return detail::load_json_scene(file, absolute);
}

}  // namespace trillium::scene
