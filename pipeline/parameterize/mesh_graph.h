// Face adjacency and per-face geometry of a TriangleMesh, in double (internal to parameterize/).
//
//   normal[f], area[f], centroid[f]  unit geometric normal (counter-clockwise side), m^2, m
//   neighbour[f][k]                  the face across edge k (corner k -> corner k+1), or kNone
//                                    when that edge is a boundary, non-manifold (more than two
//                                    faces) or joins faces of opposite orientation
//   vertex_faces(v)                  the faces using vertex v, in increasing order
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::parameterize {

inline constexpr uint32_t kNone = 0xffffffffu;

struct MeshGraph {
  std::vector<glm::dvec3> position;  // per vertex
  std::vector<glm::dvec3> normal, centroid;
  std::vector<double> area;
  std::vector<std::array<uint32_t, 3>> corners;
  std::vector<std::array<uint32_t, 3>> neighbour;
  std::vector<uint32_t> vertex_face_offsets, vertex_face_list;  // CSR

  size_t face_count() const { return corners.size(); }
  std::span<const uint32_t> vertex_faces(uint32_t v) const {
    return {vertex_face_list.data() + vertex_face_offsets[v],
            vertex_face_list.data() + vertex_face_offsets[v + 1]};
  }
};

// Throws std::invalid_argument "<mesh>: face <i>: ..." for an index out of range, a zero-area or
// non-finite face, and "<mesh>: no faces".
MeshGraph build_mesh_graph(const TriangleMesh& mesh);

}  // namespace trillium::pipeline::parameterize
