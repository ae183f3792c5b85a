// The per-texel local frame in which visibility and BRDFs are baked (both at bake and at render
// time, from the same interpolated inputs, so the two agree).
//
// Inputs: the interpolated shading normal n and the interpolated frame tangent t_ref (a vertex
// attribute of the archive, constant over a chart of the atlas and never parallel to n there).
//   normal    N = normalize(n)
//   tangent   T = normalize(t_ref - (t_ref . N) N)
//   bitangent B = N x T
// Local coordinates of a world direction w: (w . T, w . B, w . N), i.e. the local frame's +Z is
// the normal. The basis (and so every coefficient) lives in local coordinates. The map from local
// to world is the rotation with columns (T, B, N).
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace trillium::conventions {

template <class Real>
struct LocalFrameT {
  glm::vec<3, Real> t, b, n;

  glm::vec<3, Real> to_local(const glm::vec<3, Real>& w) const {
    return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)};
  }
  glm::vec<3, Real> to_world(const glm::vec<3, Real>& l) const {
    return l.x * t + l.y * b + l.z * n;
  }
  // Rotation local -> world (columns T, B, N).
  glm::mat<3, 3, Real> local_to_world() const { return glm::mat<3, 3, Real>(t, b, n); }
};
using LocalFrame = LocalFrameT<double>;
using LocalFrameF = LocalFrameT<float>;

// Any unit vector perpendicular to n, continuous except at n = (0, 0, -1) (Duff et al. 2017);
// used only where no frame tangent exists (a fallback, never across a filtered texture).
template <class Real>
glm::vec<3, Real> any_perpendicular(const glm::vec<3, Real>& n) {
  const Real sign = std::copysign(Real(1), n.z);
  const Real a = Real(-1) / (sign + n.z);
  const Real b = n.x * n.y * a;
  return {Real(1) + sign * n.x * n.x * a, sign * b, -sign * n.x};
}

template <class Real>
LocalFrameT<Real> make_local_frame(const glm::vec<3, Real>& normal,
                                   const glm::vec<3, Real>& tangent_ref) {
  LocalFrameT<Real> f;
  f.n = glm::normalize(normal);
  glm::vec<3, Real> t = tangent_ref - glm::dot(tangent_ref, f.n) * f.n;
  const Real len = glm::length(t);
  f.t = len > Real(1e-6) ? t / len : any_perpendicular(f.n);
  f.b = glm::cross(f.n, f.t);
  return f;
}

}  // namespace trillium::conventions
