// Loads everything a scene description refers to: meshes (OBJ, PLY, OFF, glTF/GLB with
// KHR_draco_mesh_compression), their transforms, materials with decoded textures, and the
// ground plane as a mesh of its own.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "format/image/image.h"
#include "format/scene/scene.h"
#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline {

// A material with its textures decoded (base colour converted from sRGB to linear).
struct ResolvedMaterial {
  scene::Material desc;
  std::shared_ptr<const image::Image> base_color;          // linear RGB(A), or null
  std::shared_ptr<const image::Image> metallic_roughness;  // linear: G roughness, B metallic
  std::shared_ptr<const image::Image> normal;              // tangent-space normal map
  bool spatially_varying() const { return base_color || metallic_roughness || normal; }
};

// What the import changed, per mesh, so the tools can report it.
struct ImportReport {
  struct Entry {
    std::string mesh;
    size_t vertices_in = 0, vertices_out = 0;     // before and after welding
    size_t faces_in = 0, faces_out = 0;           // before and after dropping degenerates
    size_t degenerate_faces = 0, duplicate_faces = 0;
    bool normals_generated = false;
    size_t normals_repaired = 0;                  // zero-length or non-finite normals replaced
  };
  std::vector<Entry> entries;
  std::string summary() const;  // one line per mesh
};

struct LoadedScene {
  scene::Scene desc;
  std::vector<TriangleMesh> meshes;  // the ground, when present, is the last mesh
  std::vector<ResolvedMaterial> materials;
  ImportReport report;
};

// Throws scene::SceneError (file + JSON pointer or glTF index) or image::ImageError.
LoadedScene import_scene(const scene::Scene& scene);

// Single mesh files (OBJ, PLY, OFF), in file coordinates, before welding.
TriangleMesh read_mesh_file(const std::filesystem::path& file);

// Welds vertices with identical position (and normal/uv when present, within a relative
// tolerance of the bounding box), drops zero-area and duplicate faces, repairs normals.
void clean_mesh(TriangleMesh& mesh, ImportReport::Entry& entry);

}  // namespace trillium::pipeline
