// Internal: glTF 2.0 (.gltf/.glb) through TinyGLTF, with KHR_draco_mesh_compression decoded by
// Draco here (Debian's TinyGLTF is built without it).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "format/scene/scene.h"
#include "pipeline/import/scene_import.h"

namespace trillium::pipeline::detail {

// Appends one mesh per (node, mesh, triangle primitive) of the default scene, in world space
// (instance.transform.matrix() * node world matrix), not yet cleaned. Materials: with
// `override_material`, every primitive uses it; otherwise the file's materials are appended to
// `materials` and referenced from there. Appends to `files` the glTF file and every external
// buffer and image it refers to (data: URIs are not files).
void import_gltf(const scene::MeshInstance& instance, std::optional<uint32_t> override_material,
                 std::vector<TriangleMesh>& meshes, std::vector<ResolvedMaterial>& materials,
                 std::vector<std::filesystem::path>& files);

}  // namespace trillium::pipeline::detail
