#include "pipeline/generate/ply_writer.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "format/io/atomic_file.h"

namespace trillium::generate {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the PLY writer stores native floats as binary_little_endian");

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

void write_ply(const std::filesystem::path& file, const pipeline::TriangleMesh& mesh,
               const std::vector<std::string>& comments) {
  const size_t n = mesh.vertex_count();
  const bool normals = !mesh.normals.empty(), uvs = !mesh.uvs.empty();
  if ((normals && mesh.normals.size() != n) || (uvs && mesh.uvs.size() != n))
    throw std::invalid_argument(file.string() + ": mesh attribute arrays differ in length");
  for (const glm::uvec3& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      throw std::invalid_argument(file.string() + ": triangle index out of range");
  }
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& c : comments) {
    if (c.find('\n') != std::string::npos)
      throw std::invalid_argument("PLY comment with a newline: " + c);
    out += "comment " + c + "\n";
  }
  out += "comment frame: glTF world, right-handed, +Y up, metres\n";
  out += "element vertex " + std::to_string(n) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (uvs) out += "property float u\nproperty float v\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar uint vertex_indices\nend_header\n";
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) put<float>(out, mesh.positions[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) put<float>(out, mesh.normals[i][k]);
    if (uvs) {
      put<float>(out, mesh.uvs[i].x);
      put<float>(out, 1.0f - mesh.uvs[i].y);
    }
  }
  for (const glm::uvec3& t : mesh.triangles) {
    put<uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) put<uint32_t>(out, t[k]);
  }
  format::write_file_atomically(file, out);
}

}  // namespace trillium::generate
