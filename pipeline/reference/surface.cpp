#include "pipeline/reference/surface.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "pipeline/material/material_brdf.h"
#include "pipeline/material/texture.h"

namespace trillium::reference {

SurfacePoint make_surface_point(const pipeline::LoadedScene& scene, const pipeline::Hit& hit,
                                const glm::dvec3& ray_direction) {
  const pipeline::TriangleMesh& mesh = scene.meshes[hit.mesh];
  const glm::uvec3 tri = mesh.triangles[hit.triangle];
  const double b0 = 1.0 - hit.b1 - hit.b2, b1 = hit.b1, b2 = hit.b2;
  const glm::dvec3 p0(mesh.positions[tri[0]]), p1(mesh.positions[tri[1]]),
      p2(mesh.positions[tri[2]]);

  SurfacePoint s;
  s.position = b0 * p0 + b1 * p1 + b2 * p2;
  glm::dvec3 ng = glm::cross(p1 - p0, p2 - p0);
  const double ng_len = glm::length(ng);
  ng = ng_len > 0.0 ? ng / ng_len : -ray_direction;
  const bool back = glm::dot(ng, ray_direction) > 0.0;
  if (back) ng = -ng;
  s.geometric_normal = ng;

  glm::dvec3 ns = ng;
  if (!mesh.normals.empty()) {
    const glm::dvec3 n = b0 * glm::dvec3(mesh.normals[tri[0]]) +
                         b1 * glm::dvec3(mesh.normals[tri[1]]) +
                         b2 * glm::dvec3(mesh.normals[tri[2]]);
    const double len = glm::length(n);
    if (len > 0.0) ns = (back ? -n : n) / len;
  }
  const bool has_uv = !mesh.uvs.empty();
  glm::dvec2 uv(0.0);
  if (has_uv) {
    uv = b0 * glm::dvec2(mesh.uvs[tri[0]]) + b1 * glm::dvec2(mesh.uvs[tri[1]]) +
         b2 * glm::dvec2(mesh.uvs[tri[2]]);
  }
  glm::dvec3 tangent(0.0);
  double handedness = 1.0;
  if (!mesh.tangents.empty()) {
    const glm::dvec4 t = b0 * glm::dvec4(mesh.tangents[tri[0]]) +
                         b1 * glm::dvec4(mesh.tangents[tri[1]]) +
                         b2 * glm::dvec4(mesh.tangents[tri[2]]);
    tangent = glm::dvec3(t);
    handedness = t.w < 0.0 ? -1.0 : 1.0;
  }
  const pipeline::ResolvedMaterial& mat = scene.materials[mesh.material];
  if (mat.normal && has_uv && glm::length(tangent) > 0.0) {
    // glTF normal texture: n_ts = (2 rgb - 1) * (scale, scale, 1), in (T, B, N) with
    // B = w N x T; T orthogonalised against the (possibly flipped) shading normal.
    const glm::dvec4 t = material::sample_bilinear(*mat.normal, uv);
    const double sc = mat.desc.normal_scale;
    const glm::dvec3 nts{(2.0 * t.x - 1.0) * sc, (2.0 * t.y - 1.0) * sc, 2.0 * t.z - 1.0};
    const auto tbn = conventions::make_local_frame(ns, tangent);
    const glm::dvec3 b = handedness * glm::cross(tbn.n, tbn.t);
    const glm::dvec3 n = nts.x * tbn.t + nts.y * b + nts.z * tbn.n;
    const double len = glm::length(n);
    if (len > 0.0 && std::isfinite(len)) ns = n / len;
  }
  s.frame = conventions::make_local_frame(ns, tangent);
  s.brdf = material::material_brdf(mat, uv, has_uv);
  return s;
}

}  // namespace trillium::reference
