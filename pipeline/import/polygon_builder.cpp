#include "format/scene/scene.h"
#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline::detail {

void fail(const std::filesystem::path& file, const std::string& where, const std::string& what) {
  throw scene::SceneError(file, where, what);
}

void PolygonBuilder::add(std::span<const int64_t> idx, const std::string& where) {
  if (idx.size() < 3) {
    fail(file_, where, "a face needs at least 3 vertices, got " + std::to_string(idx.size()));
  }
  for (int64_t i : idx) {
    if (i < 0 || i > int64_t(UINT32_MAX - 1)) {
      fail(file_, where,
           "vertex index " + std::to_string(i) + " out of range (" +
               std::to_string(mesh_.positions.size()) + " vertices)");
    }
  }
  if (idx.size() > 3) polygons_ = true;
  for (size_t k = 1; k + 1 < idx.size(); ++k) {
    mesh_.triangles.push_back({uint32_t(idx[0]), uint32_t(idx[k]), uint32_t(idx[k + 1])});
    mesh_.source_face.push_back(faces_);
  }
  where_.push_back(where);
  ++faces_;
}

void PolygonBuilder::finish() {
  const size_t n = mesh_.positions.size();
  for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh_.triangles[t][k] >= n) {
        fail(file_, where_[mesh_.source_face[t]],
             "vertex index " + std::to_string(mesh_.triangles[t][k]) + " out of range (" +
                 std::to_string(n) + " vertices)");
      }
    }
  }
  if (mesh_.triangles.empty()) fail(file_, "", "the mesh has no faces");
  mesh_.quads_source = polygons_;
  if (!polygons_) mesh_.source_face.clear();
}

}  // namespace trillium::pipeline::detail
