// Procedural meshes for the generated scenes: spheres (subdivided icosahedra) and boxes, as
// pipeline::TriangleMesh (triangle_mesh.h: positions in metres, unit normals, triangles
// counter-clockwise seen from the side the normals point to, no uvs).
//
// Counts (s = subdivisions, each splitting every triangle into 4 through edge midpoints pushed
// onto the sphere):
//   make_sphere, smooth   10 * 4^s + 2 vertices, 20 * 4^s triangles; normals radial (exact)
//   make_sphere, faceted  3 * 20 * 4^s vertices (3 per triangle), normals = the face normal, so
//                         the shading normal equals the geometric one on every face
//   make_box              24 vertices (4 per side, normal = the side's), 12 triangles
// Faceted spheres are what a white furnace needs: the renderers block light below the geometric
// tangent plane, so a smooth normal that differs from the face's loses a sliver of the
// hemisphere (about 1e-3 at 4 degree facets) and the furnace would not give exactly 1.
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::generate {

enum class Shading { kSmooth, kFaceted };

// A sphere of `radius` (> 0) metres around `centre`, from an icosahedron subdivided
// `subdivisions` times (0..8). Every vertex lies on the sphere (to float rounding).
pipeline::TriangleMesh make_sphere(const glm::dvec3& centre, double radius, int subdivisions,
                                   Shading shading);

// An axis-aligned box centred on `centre` with half-extents `half` (each > 0), flat sides.
pipeline::TriangleMesh make_box(const glm::dvec3& centre, const glm::dvec3& half);

}  // namespace trillium::generate
