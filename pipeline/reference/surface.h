// What the renderer knows about a ray's hit point: position, normals, the local shading frame
// and the BRDF with the material's textures applied.
//
//   position   on the triangle as stored (float vertices), interpolated in double from the
//              hit's barycentrics, so it lies on the triangle's plane to double rounding
//   geometric  the face normal normalize((v1 - v0) x (v2 - v0)), flipped to the side the ray
//              came from (an opaque surface is shaded on the side it is seen from)
//   shading    the interpolated vertex normal (flipped with the geometric one), then, with a
//              normal map, perturbed in the tangent frame of the interpolated glTF tangent
//              (T, B = w N x T, N); the local frame is format/conventions/local_frame.h's
//              frame of that normal and the interpolated tangent (any tangent when the mesh has
//              none: the BRDFs are isotropic)
//   material   base colour factor x base colour texture (linear), roughness factor x texture G,
//              metallic factor x texture B, all at the hit's TEXCOORD_0
//              (pipeline/material/material_brdf.h)
#pragma once

#include <glm/vec3.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/brdf/brdf.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/raytrace/embree_scene.h"

namespace trillium::reference {

struct SurfacePoint {
  glm::dvec3 position{0.0};
  glm::dvec3 geometric_normal{0.0, 1.0, 0.0};  // unit, on the incoming ray's side
  conventions::LocalFrame frame;               // shading frame, frame.n the shading normal
  brdf::Brdf brdf = brdf::Brdf::lambert(glm::dvec3(0.0));
};

// ray_direction: the unit direction of the ray that found the hit.
SurfacePoint make_surface_point(const pipeline::LoadedScene& scene, const pipeline::Hit& hit,
                                const glm::dvec3& ray_direction);

}  // namespace trillium::reference
