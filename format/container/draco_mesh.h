// Draco mesh compression of any glTF mesh (the importer's KHR_draco_mesh_compression
// primitives) behind a narrow interface. Built, with the archive's codec (draco_codec.h), into
// one shared library (libtrillium_format_draco.so) from Debian's static libdraco.a with every
// Draco symbol hidden.
//
// Why a separate library: Debian's Draco bundles its own, differently built copies of TinyGLTF
// and stb (exported by libdraco.so, and in libdraco.a's tiny_gltf_utils.cc.o, which a linker
// pulls in for any tinygltf or stbi symbol still undefined when it reaches the archive). Either
// way they can replace Debian's libtinygltf in a program that uses both; seen: TinyGLTF's
// LoadASCIIFromFile reading a null file-system callback. Inside this library nothing asks for
// those symbols and nothing of Draco is exported, so no link order can mix the two.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "format/container/draco_api.h"

namespace trillium::format::draco_mesh {

// A decoded mesh: `points` vertices, triangles indexing them, and each attribute's values as
// floats (dequantised, normalised integer types mapped to [0, 1] / [-1, 1] as Draco does).
struct Mesh {
  struct Attribute {
    uint32_t unique_id = 0;  // the id glTF's KHR_draco_mesh_compression "attributes" names
    int components = 0;
    std::vector<float> values;  // points * components
  };
  uint32_t points = 0;
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<Attribute> attributes;
  const Attribute* find(uint32_t unique_id) const {
    for (const Attribute& a : attributes) {
      if (a.unique_id == unique_id) return &a;
    }
    return nullptr;
  }
};

// Decodes a Draco triangle mesh. Returns false with a message (Draco's status) on failure.
TRILLIUM_FORMAT_DRACO_API bool decode(const void* data, size_t size, Mesh* out, std::string* error);

// Encodes a triangle soup-free indexed mesh: positions (3 floats per vertex) and optional
// normals (3) and texture coordinates (2), with the given quantisation bits (0: lossless
// floats are not supported by Draco's mesh coder, so 8..30). Returns the bitstream and each
// attribute's unique id (position, normal, uv; -1 when absent). For writers and tests.
struct Encoded {
  std::string bytes;
  int position_id = -1, normal_id = -1, uv_id = -1;
};
TRILLIUM_FORMAT_DRACO_API bool encode(const std::vector<float>& positions,
                                      const std::vector<float>& normals,
                                      const std::vector<float>& uvs,
                                      const std::vector<uint32_t>& indices, int position_bits,
                                      Encoded* out, std::string* error);

}  // namespace trillium::format::draco_mesh
