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

// A material with its textures decoded (base colour converted from sRGB to linear). As in glTF,
// the factors of desc (base_color, metallic, roughness) multiply the textures' values. A glTF
// primitive without a material gets glTF's default (base colour 1, metallic 1, roughness 1).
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
    size_t vertices_in = 0, vertices_out = 0;  // before and after welding
    size_t faces_in = 0, faces_out = 0;        // before and after dropping degenerates
    size_t degenerate_faces = 0, duplicate_faces = 0;
    bool normals_generated = false;
    size_t normals_repaired = 0;  // zero-length or non-finite normals replaced
  };
  std::vector<Entry> entries;
  std::string summary() const;  // one line per mesh
};

struct LoadedScene {
  scene::Scene desc;
  std::vector<TriangleMesh> meshes;  // the ground, when present, is the last mesh
  // In order of first use: the scene's named materials, then each glTF instance's own.
  std::vector<ResolvedMaterial> materials;
  ImportReport report;
  // Every file the import read: the scene file, meshes, glTF buffers and images, textures;
  // absolute, in first-read order, each once (what a build system's depfile lists).
  std::vector<std::filesystem::path> inputs;
};

// Throws scene::SceneError (file + JSON pointer or glTF index) or image::ImageError.
LoadedScene import_scene(const scene::Scene& scene);

// Single mesh files (OBJ, PLY, OFF), in file coordinates, before welding. Polygons are cut
// into triangle fans (source_face, quads_source). Missing per-vertex normals of an OBJ face
// are left zero (clean_mesh repairs them). Throws scene::SceneError naming the file and the
// face, vertex, line or byte offset.
TriangleMesh read_mesh_file(const std::filesystem::path& file);

// Welds vertices with identical position (and normal/uv when present, within a relative
// tolerance of the bounding box), drops zero-area and duplicate faces, repairs normals.
// Tolerances: positions 1e-6 of the bounding-box diagonal, normals and tangents 1e-4, uvs 1e-6;
// a face is zero-area when its area is at most 1e-14 diagonal^2 or not finite; duplicates are
// faces with the same three vertices in either orientation (the first is kept). Vertices no face
// uses are dropped. Normals that are missing, zero or not finite become the area-weighted mean
// of the adjacent face normals; the others are normalised. Throws scene::SceneError naming
// mesh.name when no face is left.
void clean_mesh(TriangleMesh& mesh, ImportReport::Entry& entry);

// Applies a world transform: positions by m, normals by the inverse transpose of its upper 3x3
// (renormalised), tangents by the 3x3 (renormalised; w flips with a mirroring m, whose triangles
// are also reversed so they stay counter-clockwise about the normals).
void apply_transform(TriangleMesh& mesh, const glm::dmat4& m);

// The ground plane: a square of side 2 half_size at y = height centred on the origin, normal +Y,
// uvs (x, z) / uv_scale, tangents (1, 0, 0, 1) (bitangent cross(N, T) = -Z, up the image), as
// two counter-clockwise triangles (one quad). is_ground is set; the bake picks its own sampling.
TriangleMesh make_ground_mesh(const scene::Ground& ground, uint32_t material);

// Tangents from the uv parameterisation (the convention of triangle_mesh.h): per vertex, the
// area-weighted dP/du of the adjacent faces, orthogonalised against the normal; w from the
// side dP/dv falls on. Where the uvs give no direction, any unit vector perpendicular to the
// normal (w = 1). Needs normals and uvs.
void generate_tangents(TriangleMesh& mesh);

}  // namespace trillium::pipeline
