// Writes a pipeline::TriangleMesh as a binary little-endian PLY that pipeline/import reads back
// exactly (same float positions and normals, same triangles).
//
// Layout: "vertex" with float x y z, float nx ny nz when the mesh has normals, float u v when it
// has uvs (stored v-up, u, 1 - v, as PLY tools expect; the importer flips them back to glTF's
// top-left origin), then "face" with a uchar count and uint indices. Comment lines carry
// `comments` (one per entry, newlines not allowed) and the frame. Written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::generate {

void write_ply(const std::filesystem::path& file, const pipeline::TriangleMesh& mesh,
               const std::vector<std::string>& comments = {});

}  // namespace trillium::generate
