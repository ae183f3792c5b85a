// Subdivision surfaces for the bake: OpenSubdiv 3.5 (Far), evaluated at the limit.
//
// Scheme: Loop for triangle sources, Catmull-Clark for polygon sources (TriangleMesh::quads_source;
// the polygons are rebuilt from TriangleMesh::source_face as control_cage.h describes; triangles
// among them are Catmull-Clark triangles). Boundaries: VTX_BOUNDARY_EDGE_AND_CORNER (boundary edges
// are B-spline curves through the corners, so an open flat patch keeps its corners); face-varying:
// FVAR_LINEAR_CORNERS_ONLY (uv seams stay seams; uv corners stay put). No creases: glTF has none,
// and normal splits in the source are smoothed like every subdivision tool does.
//
// Output (a TriangleMesh, replacing the input):
//   positions  the limit positions of the level-S vertices (PrimvarRefiner::Limit: the exact limit
//              stencils at those vertices), metres
//   normals    the limit normals normalize(dP/ds x dP/dt) from the limit tangent masks, unit,
//              on the side the faces wind counter-clockwise towards; where the tangents are
//              degenerate, the area-weighted normal of the incident limit triangles
//   uvs        where the input has uvs: the face-varying limit of the uvs
//   tangents   where the input has tangents: the face-varying limit of xyz, re-orthonormalised
//              against the limit normal; w = sign of the limit w (+1 at exactly 0)
//   triangles  Loop: the level-S triangles (4^S per input triangle). Catmull-Clark: the level-S
//              quads (4^(S-1)·n per cage n-gon), each split along its shorter limit diagonal
//              (the first diagonal on a tie), so 2·4^(S-1)·n triangles
//   vertices   one per level-S vertex without uvs/tangents; with them, one per level-S
//              face-varying value (a vertex on a uv seam is split, as the input was)
//   name, material, is_ground copied; subdivision = 0 (done); quads_source = false and
//   source_face empty (each limit triangle is a face of its own).
// Deterministic: no threads, same input, same output bits.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::subdivide {

inline constexpr int kMaxLevels = 8;  // 4^8 = 65,536 faces per cage face

struct SubdivisionReport {
  struct Entry {
    std::string mesh;
    std::string scheme;  // "loop", "catmull-clark" or "none" (not subdivided)
    int levels = 0;
    size_t vertices_in = 0, faces_in = 0;                         // the TriangleMesh given
    size_t cage_vertices = 0, cage_faces = 0, cage_polygons = 0;  // polygons: 4+ corners
    size_t vertices_out = 0, faces_out = 0;                       // triangles
    size_t collapsed_faces = 0;   // dropped: the cage's position weld joined two corners
    size_t normal_fallbacks = 0;  // vertices whose limit tangents were degenerate
    double seconds = 0.0;
  };
  std::vector<Entry> entries;
  // One line per mesh: "bunny.off: loop x2: 37706 v / 75408 f -> 603098 v / 1206528 f (0.41 s)".
  std::string summary() const;
};

// Subdivides `mesh` `levels` (1..kMaxLevels) times and returns the limit mesh. Throws
// std::invalid_argument "<mesh>: ..." for levels out of range, an output over 2^31 indices,
// invalid input (face index, non-finite position, array sizes) or topology that OpenSubdiv
// rejects (its message included).
TriangleMesh subdivide_mesh(const TriangleMesh& mesh, int levels,
                            SubdivisionReport::Entry* entry = nullptr);

struct SubdivisionOptions {
  // >= 0: the command line's --subdiv S, replacing the level of every mesh but the ground
  // (which is flat: refining it only adds faces). < 0: each mesh's own TriangleMesh::subdivision.
  int levels_override = -1;
};

// Subdivides, in place, each mesh whose level (see options) is > 0; the others are untouched.
// Every mesh gets a report entry (scheme "none" when left as it was).
SubdivisionReport subdivide_meshes(std::vector<TriangleMesh>& meshes,
                                   const SubdivisionOptions& options = {});

}  // namespace trillium::pipeline::subdivide
