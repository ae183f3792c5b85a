// Triangle meshes as the pipeline sees them: world space, welded, no degenerate faces.
//
// Layout (per vertex, all arrays of vertex_count() entries unless empty):
//   positions  world space, metres
//   normals    unit shading normals (generated, area-weighted, when the file has none)
//   uvs        the material's texture coordinates (TEXCOORD_0), glTF's convention: (0, 0) is the
//              top-left of the image (OBJ/PLY/OFF's upward v is flipped: v = 1 - v_file);
//              empty when the source has none
//   tangents   glTF tangents (xyz unit, w = +-1) for normal maps: T along increasing u, and the
//              bitangent cross(N, T) w along decreasing v (up the image: a normal map's +Y);
//              empty when the source has none and no material needs them
// triangles: counter-clockwise seen from the side the normals point to.
// source_face: per triangle, the index of the source polygon it was cut from (a polygon of n
//   vertices becomes the fan (v0, v_i, v_i+1), i = 1..n-2, in order); empty when every source
//   face was a triangle. With quads_source, a subdivider rebuilds the polygons from it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace trillium::pipeline {

struct TriangleMesh {
  std::string name;  // "<file>" or "<file>#node/2/mesh/3/primitive/0", for messages
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> tangents;
  std::vector<glm::uvec3> triangles;
  std::vector<uint32_t> source_face;  // empty, or one entry per triangle (see above)
  uint32_t material = 0;              // index into LoadedScene::materials
  int subdivision = 0;                // OpenSubdiv levels the scene asks for
  bool is_ground = false;             // the scene's ground plane
  bool quads_source = false;          // some source faces had 4+ vertices (Catmull-Clark applies)

  size_t vertex_count() const { return positions.size(); }
};

}  // namespace trillium::pipeline
