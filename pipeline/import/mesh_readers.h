// Internal: the OFF, PLY and OBJ readers, and the polygon builder they share (index checks with
// the face number in the message, fan triangulation, source_face bookkeeping).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "format/scene/scene.h"
#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::detail {

TriangleMesh read_off(const std::filesystem::path& file);
TriangleMesh read_ply(const std::filesystem::path& file);
TriangleMesh read_obj(const std::filesystem::path& file);

// Appends polygons to mesh.triangles as fans. Call finish() once all vertices are known: it
// checks every index against the vertex count and drops source_face when all were triangles.
class PolygonBuilder {
 public:
  PolygonBuilder(TriangleMesh& mesh, std::filesystem::path file)
      : mesh_(mesh), file_(std::move(file)) {}
  // `where` names the face in messages ("face 12", "face 12 (line 40)").
  void add(std::span<const int64_t> indices, const std::string& where);
  void finish();

 private:
  TriangleMesh& mesh_;
  std::filesystem::path file_;
  uint32_t faces_ = 0;
  bool polygons_ = false;
  std::vector<std::string> where_;  // per face, for deferred index errors
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& where,
                       const std::string& what);

}  // namespace trillium::pipeline::detail
