// Triangle meshes as the pipeline sees them: world space, welded, no degenerate faces.
//
// Layout (per vertex, all arrays of vertex_count() entries unless empty):
//   positions  world space, metres
//   normals    unit shading normals (generated, area-weighted, when the file has none)
//   uvs        the material's texture coordinates (TEXCOORD_0); empty when the source has none
//   tangents   glTF tangents (xyz, w = handedness) for normal maps; empty when absent
// triangles: counter-clockwise seen from the side the normals point to.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace trillium::pipeline {

struct TriangleMesh {
  std::string name;  // "<file>" or "<file>#mesh/3/primitive/0", for messages
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> tangents;
  std::vector<glm::uvec3> triangles;
  uint32_t material = 0;   // index into LoadedScene::materials
  int subdivision = 0;     // OpenSubdiv levels the scene asks for
  bool is_ground = false;  // the scene's ground plane
  bool quads_source = false;  // the source faces were quads (Catmull-Clark applies)

  size_t vertex_count() const { return positions.size(); }
};

}  // namespace trillium::pipeline
