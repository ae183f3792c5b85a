// Internal: the two scene readers and the glTF helpers they share with each other.
#pragma once

#include <filesystem>
#include <string>

#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "format/scene/scene.h"

namespace trillium::scene::detail {

// `file` as the user gave it (for messages), `absolute` to read.
Scene load_json_scene(const std::filesystem::path& file, const std::filesystem::path& absolute);
Scene load_gltf_scene(const std::filesystem::path& file, const std::filesystem::path& absolute);

// The JSON document of a .gltf, or of a .glb's first chunk (errors name the byte offset).
nlohmann::json read_gltf_json(const std::filesystem::path& file,
                              const std::filesystem::path& absolute);

// Checks that every external buffer and image URI of a glTF document names an existing file
// (data: URIs and GLB-internal buffers need nothing). Errors name the glTF JSON pointer.
void check_gltf_references(const std::filesystem::path& file, const std::filesystem::path& absolute,
                           const nlohmann::json& doc);

// Decodes a glTF URI reference's percent-escapes ("my%20mesh.bin" -> "my mesh.bin").
std::string decode_uri(const std::string& uri);

}  // namespace trillium::scene::detail
