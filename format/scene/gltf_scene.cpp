// A .gltf/.glb given directly as a scene: one mesh instance (the file, with its own materials),
// the camera of its first perspective camera node (depth-first over the default scene), a
// constant white environment. Only the JSON is read here; pipeline/import reads the geometry.
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "format/container/glb.h"
#include "format/scene/json_reader.h"
#include "format/scene/scene_detail.h"

namespace trillium::scene::detail {
namespace {

uint32_t le32(const std::string& s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);  // GLB is little-endian, as is every supported host
  return v;
}

glm::dmat4 node_local_matrix(const Value& node) {
  if (node.has("matrix")) {
    const Value m = node["matrix"];
    if (!m.raw().is_array() || m.size() != 16)
      m.fail("expected 16 numbers, got " + describe(m.raw()));
    glm::dmat4 out;
    for (int i = 0; i < 16; ++i) glm::value_ptr(out)[i] = m.at(i).number();  // column-major
    return out;
  }
  glm::dvec3 t(0.0), s(1.0);
  glm::dquat r(1.0, 0.0, 0.0, 0.0);
  if (node.has("translation")) t = node["translation"].vec3();
  if (node.has("scale")) s = node["scale"].vec3();
  if (node.has("rotation")) {
    const Value q = node["rotation"];
    if (!q.raw().is_array() || q.size() != 4)
      q.fail("expected a quaternion [x, y, z, w], got " + describe(q.raw()));
    r = glm::dquat(q.at(3).number(), q.at(0).number(), q.at(1).number(), q.at(2).number());
    if (glm::length(r) < 1e-12) q.fail("zero quaternion");
    r = glm::normalize(r);
  }
  glm::dmat4 m = glm::mat4_cast(r);
  for (int c = 0; c < 3; ++c) m[c] *= s[c];
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

struct FoundCamera {
  bool found = false;
  glm::dmat4 world{1.0};
  double yfov = 0.0;
  double aspect = 0.0;  // 0: not given
};

void find_camera(const Value& doc, size_t node_count, int node, const glm::dmat4& parent,
                 std::set<int>& on_path, FoundCamera& out) {
  const Value n = doc["nodes"].at(node);
  if (!n.raw().is_object()) n.fail("expected an object, got " + describe(n.raw()));
  const glm::dmat4 world = parent * node_local_matrix(n);
  if (n.has("camera")) {
    const Value cam_index = n["camera"];
    const size_t cameras = doc.has("cameras") ? doc["cameras"].size() : 0;
    const int k = cam_index.integer(0, 1 << 30);
    if (size_t(k) >= cameras) {
      cam_index.fail("camera index " + std::to_string(k) + " out of range (" +
                     std::to_string(cameras) + " cameras)");
    }
    const Value cam = doc["cameras"].at(k);
    if (cam.has("type") && cam["type"].string() == "perspective") {
      const Value p = cam["perspective"];
      out.found = true;
      out.world = world;
      out.yfov =
          p["yfov"].in_range(0, std::numbers::pi, true, true, "a vertical field of view (radians)");
      if (p.has("aspectRatio")) out.aspect = p["aspectRatio"].positive();
      return;
    }
  }
  if (!n.has("children")) return;
  const Value children = n["children"];
  for (size_t i = 0; i < children.size() && !out.found; ++i) {
    const int c = children.at(i).integer(0, 1 << 30);
    if (size_t(c) >= node_count) {
      children.at(i).fail("node index " + std::to_string(c) + " out of range (" +
                          std::to_string(node_count) + " nodes)");
    }
    if (!on_path.insert(c).second) children.at(i).fail("the node hierarchy has a cycle");
    find_camera(doc, node_count, c, world, on_path, out);
    on_path.erase(c);
  }
}

}  // namespace

std::string decode_uri(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

nlohmann::json read_gltf_json(const std::filesystem::path& file,
                              const std::filesystem::path& absolute) {
  std::ifstream in(absolute, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw SceneError(file, "", "cannot read the file");
  const std::string bytes = ss.str();
  // The layout of format/container/glb.h; only its constants, as the scene reads a JSON chunk
  // and needs none of the container's readers.
  if (bytes.size() >= 4 && le32(bytes, 0) == format::kGlbMagic) {
    if (bytes.size() < 20) throw SceneError(file, "byte 0", "truncated GLB header");
    if (le32(bytes, 4) != format::kGlbVersion) {
      throw SceneError(file, "byte 4",
                       "GLB version " + std::to_string(le32(bytes, 4)) + " (expected 2)");
    }
    const uint32_t length = le32(bytes, 8);
    if (length > bytes.size()) {
      throw SceneError(file, "byte 8",
                       "GLB length " + std::to_string(length) + " exceeds the file size " +
                           std::to_string(bytes.size()));
    }
    const uint32_t chunk = le32(bytes, 12);
    if (le32(bytes, 16) != format::kChunkJson)
      throw SceneError(file, "byte 16", "the first GLB chunk is not JSON");
    if (size_t(chunk) + 20 > length)
      throw SceneError(file, "byte 12", "the JSON chunk runs past the GLB length");
    return parse_json_strict(file, std::string_view(bytes).substr(20, chunk));
  }
  return parse_json_strict(file, bytes);
}

void check_gltf_references(const std::filesystem::path& file, const std::filesystem::path& absolute,
                           const nlohmann::json& doc) {
  const Value root(file, doc, "");
  for (const char* list : {"buffers", "images"}) {
    if (!root.has(list)) continue;
    const Value arr = root[list];
    if (!arr.raw().is_array()) arr.fail("expected an array, got " + describe(arr.raw()));
    for (size_t i = 0; i < arr.size(); ++i) {
      const Value item = arr.at(i);
      if (!item.has("uri")) continue;
      const std::string uri = item["uri"].string();
      if (uri.rfind("data:", 0) == 0) continue;
      const std::filesystem::path p = gltf_uri_path(absolute, uri);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec))
        item["uri"].fail("file not found: " + p.string());
    }
  }
}

Scene load_gltf_scene(const std::filesystem::path& file, const std::filesystem::path& absolute) {
  const nlohmann::json doc = read_gltf_json(file, absolute);
  const Value root(file, doc, "");
  if (!doc.is_object()) root.fail("expected a glTF object, got " + describe(doc));
  const std::string version = root["asset"]["version"].string();
  if (version.rfind("2.", 0) != 0)
    root["asset"]["version"].fail("glTF version " + version + " (expected 2.x)");
  check_gltf_references(file, absolute, doc);

  Scene s;
  s.file = absolute;
  MeshInstance m;
  m.file = absolute;
  s.meshes.push_back(m);
  s.environment.constant = glm::dvec3(1.0);

  const size_t node_count = root.has("nodes") ? root["nodes"].size() : 0;
  std::vector<int> roots;
  if (root.has("scenes") && root["scenes"].size() > 0) {
    const int scene = root.has("scene") ? root["scene"].integer(0, 1 << 30) : 0;
    if (size_t(scene) >= root["scenes"].size()) {
      root["scene"].fail("scene index " + std::to_string(scene) + " out of range");
    }
    const Value sc = root["scenes"].at(scene);
    if (sc.has("nodes")) {
      const Value nodes = sc["nodes"];
      for (size_t i = 0; i < nodes.size(); ++i) {
        const int n = nodes.at(i).integer(0, 1 << 30);
        if (size_t(n) >= node_count) {
          nodes.at(i).fail("node index " + std::to_string(n) + " out of range (" +
                           std::to_string(node_count) + " nodes)");
        }
        roots.push_back(n);
      }
    }
  } else {
    // No scenes: every node that is nobody's child is a root.
    std::vector<bool> is_child(node_count, false);
    for (size_t i = 0; i < node_count; ++i) {
      const Value n = root["nodes"].at(i);
      if (!n.has("children")) continue;
      for (size_t c = 0; c < n["children"].size(); ++c) {
        const int k = n["children"].at(c).integer(0, 1 << 30);
        if (size_t(k) < node_count) is_child[k] = true;
      }
    }
    for (size_t i = 0; i < node_count; ++i) {
      if (!is_child[i]) roots.push_back(int(i));
    }
  }
  FoundCamera cam;
  for (int r : roots) {
    std::set<int> on_path{r};
    find_camera(root, node_count, r, glm::dmat4(1.0), on_path, cam);
    if (cam.found) break;
  }
  if (cam.found) {
    // glTF cameras look down their local -Z with +Y up.
    const glm::dvec3 position(cam.world[3]);
    const glm::dvec3 forward = glm::normalize(glm::dvec3(cam.world * glm::dvec4(0, 0, -1, 0)));
    s.camera.position = position;
    s.camera.target = position + forward;
    s.camera.up = glm::normalize(glm::dvec3(cam.world * glm::dvec4(0, 1, 0, 0)));
    s.camera.fov_y_deg = cam.yfov * 180.0 / std::numbers::pi;
    if (cam.aspect > 0) {
      s.height = 512;
      s.width = std::max(1, static_cast<int>(std::lround(512 * cam.aspect)));
    }
  }
  return s;
}

}  // namespace trillium::scene::detail

namespace trillium::scene {

std::filesystem::path gltf_uri_path(const std::filesystem::path& gltf_file,
                                    const std::string& uri) {
  return (gltf_file.parent_path() / detail::decode_uri(uri)).lexically_normal();
}

}  // namespace trillium::scene
