// The control cage OpenSubdiv refines, built from a pipeline::TriangleMesh.
//
// Why a cage differs from the mesh: the importer welds vertices by position *and* attributes, so a
// vertex on a uv seam (or a normal split) is several mesh vertices at one position. Refining those
// as separate vertices would open the surface along the seam (two boundary curves, a crease in the
// normals). The cage therefore has one vertex per position (welded within kWeldTolerance of the
// bounding-box diagonal, the importer's tolerance), and the per-vertex attributes that may differ
// across a seam (uvs, tangents) become face-varying values, one per distinct (cage vertex,
// attribute tuple), which OpenSubdiv interpolates with seams kept. A triangle whose corners the
// weld joins is dropped (counted in collapsed_faces).
//
// Layout:
//   positions[v]          cage vertex v (metres), one per distinct referenced position
//   face_sizes[f]         3, or more for a polygon rebuilt from its triangles
//   face_offsets[f]       start of face f's corners in face_vertices / face_values
//   face_vertices[c]      cage vertex of corner c, counter-clockwise like the mesh's triangles
//   face_values[c]        face-varying value of corner c (into value_source); empty when the
//                         mesh has neither uvs nor tangents
//   value_source[k]       the mesh vertex whose uv/tangent face-varying value k carries
// Unreferenced mesh vertices are dropped. Cage vertices are numbered by the first mesh vertex
// (in index order) that carries their position, values by the mesh vertex index: deterministic.
//
// Polygons (only for quads_source meshes; Loop cages are the triangles as they are):
//   source_face given (TriangleMesh::source_face): each run of consecutive triangles with the same
//     source face is one polygon, rebuilt as the boundary loop of those triangles (so either fan
//     orientation works, and a polygon the importer cut down to a non-disc stays triangles);
//   source_face empty: consecutive triangles (2k, 2k+1) that share an edge (in opposite
//     directions, four distinct corners) form one quad; any other triangle stays a triangle.
//     This recovers the fan triangulation (a,b,c),(a,c,d) of every quad, either diagonal.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::subdivide {

inline constexpr double kWeldTolerance = 1e-6;

struct ControlCage {
  std::vector<glm::dvec3> positions;
  std::vector<int> face_sizes;
  std::vector<int> face_offsets;
  std::vector<int> face_vertices;
  std::vector<int> face_values;
  std::vector<uint32_t> value_source;
  size_t collapsed_faces = 0;

  size_t face_count() const { return face_sizes.size(); }
  size_t polygon_count() const;  // faces of more than 3 corners
};

// Throws std::invalid_argument "<mesh>: face <i>: ..." for an index out of range, "<mesh>:
// vertex <i>: ..." for a non-finite position, and "<mesh>: ..." for attribute or source_face
// arrays of the wrong length or when no face is left.
ControlCage build_control_cage(const TriangleMesh& mesh);

}  // namespace trillium::pipeline::subdivide
