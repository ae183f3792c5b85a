// Scenes built in code for the reference renderer's analytic tests (no files involved, so each
// test states its whole geometry).
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/import/scene_import.h"

namespace trillium::testing {

// A geodesic sphere (icosahedron split `levels` times). smooth: vertex normals are the exact
// sphere normals; otherwise the mesh has no normals and shades with its face normals.
pipeline::TriangleMesh make_sphere(const glm::dvec3& centre, double radius, int levels,
                                   bool smooth);
// An axis-aligned rectangle as two triangles, normal +Y (horizontal at height y), with
// face normals as vertex normals.
pipeline::TriangleMesh make_horizontal_quad(double x0, double x1, double z0, double z1, double y);
// A closed axis-aligned box (12 triangles, outward normals, flat: normals per face corner).
pipeline::TriangleMesh make_box(const glm::dvec3& lo, const glm::dvec3& hi);

// A scene of the given meshes, every mesh with material `material` (an index into `materials`
// set by the caller), camera and image size defaults of scene::Scene.
struct SceneBuilder {
  pipeline::LoadedScene scene;
  uint32_t add_lambert(const glm::dvec3& albedo);
  void add_mesh(pipeline::TriangleMesh mesh, uint32_t material);
};

}  // namespace trillium::testing
