// Mirrors shaders/render/render_glossy.glsl: keep the two in step.
#include "runtime/cpu/glossy.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>

#include "format/conventions/octahedral_map.h"

namespace trillium::cpu {
namespace {

using glm::vec2;
using glm::vec3;

constexpr float kPi = 3.14159265358979f;
constexpr float kGoldenFraction = 0.618033988749895f;

float bits_float(uint32_t w) {
  return std::bit_cast<float>(w);
}

float ggx_d(float a2, const vec3& h) {
  if (h.z <= 0.0f) return 0.0f;
  const float k = (h.x * h.x + h.y * h.y) + a2 * h.z * h.z;
  return a2 / (kPi * k * k);
}

// Smith's G1 for the view (wo.z > 0).
float ggx_g1(float a2, const vec3& wo) {
  const float t = a2 * (wo.x * wo.x + wo.y * wo.y) / (wo.z * wo.z);
  return 1.0f / (1.0f + 0.5f * t / (std::sqrt(1.0f + t) + 1.0f));
}

vec3 half_vector(const vec3& wo, const vec3& wi) {
  const vec3 s = wo + wi;
  const float len = std::sqrt(glm::dot(s, s));
  return len > 0.0f ? s / len : vec3(0.0f, 0.0f, 1.0f);
}

// Point i of an n-point Fibonacci lattice on [0, 1)^2.
vec2 lattice(int i, int n) {
  const float y = float(i) * kGoldenFraction;
  return {(float(i) + 0.5f) / float(n), y - std::floor(y)};
}

vec3 cosine_direction(const vec2& u) {
  const float r = std::sqrt(u.x), phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u.x))};
}

// Heitz 2018, the part that depends on the view only: the view stretched by alpha, and the frame
// about it that the visible normals are drawn in.
struct VisibleNormals {
  float alpha = 0.0f, s = 0.0f;
  vec3 v{0.0f}, t1{0.0f}, t2{0.0f};
};
VisibleNormals visible_normals(float alpha, const vec3& wo) {
  VisibleNormals f;
  f.alpha = alpha;
  f.v = glm::normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  const float len2 = f.v.x * f.v.x + f.v.y * f.v.y;
  f.t1 = len2 > 0.0f ? vec3(-f.v.y, f.v.x, 0.0f) / std::sqrt(len2) : vec3(1.0f, 0.0f, 0.0f);
  f.t2 = glm::cross(f.v, f.t1);
  f.s = 0.5f * (1.0f + f.v.z);
  return f;
}

// The visible normal of lattice point u (unit).
vec3 visible_normal(const VisibleNormals& f, const vec2& u) {
  const float r = std::sqrt(u.x), phi = 2.0f * kPi * u.y;
  const float p1 = r * std::cos(phi);
  const float p2 =
      (1.0f - f.s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + f.s * (r * std::sin(phi));
  const vec3 nh = p1 * f.t1 + p2 * f.t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * f.v;
  return glm::normalize(vec3(f.alpha * nh.x, f.alpha * nh.y, std::max(0.0f, nh.z)));
}

// The GGX's slope covariance S = a2 I + c and what D needs of it: S^-1's entries times det S,
// 1 / det S and D's factor 1 / (pi sqrt det S).
struct Distribution {
  float sxx = 0.0f, sxy = 0.0f, syy = 0.0f, inv_det = 0.0f, norm = 0.0f;
};
Distribution distribution(float a2, const vec3& c) {
  Distribution d;
  d.sxx = a2 + c.x;
  d.sxy = c.y;
  d.syy = a2 + c.z;
  const float det = d.sxx * d.syy - d.sxy * d.sxy;
  d.inv_det = 1.0f / det;
  d.norm = 1.0f / (kPi * std::sqrt(det));
  return d;
}
float distribution_at(const Distribution& d, const vec3& h) {
  if (h.z <= 0.0f) return 0.0f;
  // h.z^2 s^T S^-1 s, with S^-1 = (syy, -sxy; -sxy, sxx) / det.
  const float q = (d.syy * h.x * h.x - 2.0f * d.sxy * h.x * h.y + d.sxx * h.y * h.y) * d.inv_det;
  const float k = q + h.z * h.z;
  return d.norm / (k * k);
}

// A lobe's terms at one view, spread and footprint: all that lobe_value needs besides wi and
// the half vector. Masking widens by the footprint's mean slope variance: with alpha's alone, a
// footprint far wider than the lobe (a chrome sphere a few pixels across) gains energy at grazing
// directions, where unmasked microfacets reflect 1 / cos.
struct LobeTerms {
  bool specular = false;
  Distribution d;
  float masking = 0.0f, go = 0.0f;  // Vis's width, and its view factor
};
LobeTerms lobe_terms(const LobeShape& p, const vec3& wo, float spread, const vec3& footprint) {
  LobeTerms t;
  t.specular = p.c0 != 0.0f || p.c1 != 0.0f;
  const float a2 = p.alpha * p.alpha;
  t.d = distribution(a2 + spread, footprint);
  t.masking = a2 + 0.5f * (footprint.x + footprint.z);
  t.go = std::sqrt(wo.z * wo.z + t.masking * (wo.x * wo.x + wo.y * wo.y));
  return t;
}

float lobe_value_at(const LobeShape& p, const LobeTerms& t, const vec3& wo, const vec3& wi,
                    const vec3& h) {
  if (wi.z <= 0.0f) return 0.0f;
  const float c = 1.0f - std::min(1.0f, std::fabs(glm::dot(wo, h)));
  const float c2 = c * c;
  const float fs = c2 * c2 * c;
  float f = p.lambert * TRILLIUM_INV_PI + p.diffuse * (0.96f - 0.96f * fs) * TRILLIUM_INV_PI;
  if (t.specular) {
    const float gi = std::sqrt(wi.z * wi.z + t.masking * (wi.x * wi.x + wi.y * wi.y));
    const float vis = 0.5f / (wi.z * t.go + wo.z * gi);
    f += distribution_at(t.d, h) * vis * (p.c0 + p.c1 * fs);
  }
  return f * wi.z;
}

}  // namespace

float ggx_distribution(float a2, const vec3& c, const vec3& h) {
  return distribution_at(distribution(a2, c), h);
}

LobeShape lobe_shape(std::span<const glm::uvec4> records, uint32_t models, uint32_t lobe) {
  const glm::uvec4 a = records[models + 2u * lobe], b = records[models + 2u * lobe + 1u];
  LobeShape p;
  p.known = a.x != 0u;
  p.alpha = bits_float(a.y);
  p.lambert = bits_float(a.z);
  p.diffuse = bits_float(a.w);
  p.c0 = bits_float(b.x);
  p.c1 = bits_float(b.y);
  p.cosine_fraction = bits_float(b.z);
  return p;
}

vec3 lobe_view(const vec3& view) {
  vec3 w = view / std::sqrt(glm::dot(view, view));
  if (w.z < TRILLIUM_MIN_VIEW_COS) {
    const float r = std::sqrt(w.x * w.x + w.y * w.y);
    const float s =
        r > 0.0f ? std::sqrt(1.0f - TRILLIUM_MIN_VIEW_COS * TRILLIUM_MIN_VIEW_COS) / r : 0.0f;
    w = r > 0.0f ? vec3(w.x * s, w.y * s, TRILLIUM_MIN_VIEW_COS) : vec3(0.0f, 0.0f, 1.0f);
  }
  return w;
}

float lobe_value(const LobeShape& p, const vec3& wo, const vec3& wi, float spread,
                 const vec3& footprint) {
  if (wi.z <= 0.0f) return 0.0f;
  return lobe_value_at(p, lobe_terms(p, wo, spread, footprint), wo, wi, half_vector(wo, wi));
}

vec3 lobe_from_source(const LobeShape& p, const glm::mat3& rotation, const vec3& wo,
                      const glm::vec4& d, const vec3& power, const vec3& footprint,
                      const vec3& horizon) {
  const vec3 wi(glm::dot(rotation[0], vec3(d)), glm::dot(rotation[1], vec3(d)),
                glm::dot(rotation[2], vec3(d)));
  if (glm::dot(wi, horizon) <= 0.0f) return vec3(0.0f);
  return power * lobe_value(p, wo, wi, d.w, footprint);
}

vec3 lobe_remainder(const LightView& l, const glm::mat3& rotation, const LobeShape& p,
                    const vec3& wo, const vec3& footprint, const vec3& horizon) {
  const int n = TRILLIUM_GLOSSY_SAMPLES;
  const int cosine = int(std::round(p.cosine_fraction * float(n)));
  const float q = float(cosine) / float(n);
  const float a2 = p.alpha * p.alpha + footprint.x + footprint.z;
  // Clipped at the map's horizon (a floor): a sample's filter that reaches below the plane reads
  // the light just above it, mirrored, instead of the map's ground, which the lobe never sees.
  const float up =
      rotation[0].y * horizon.x + rotation[1].y * horizon.y + rotation[2].y * horizon.z;
  const lighting::OctahedralMipChain& chain =
      up >= TRILLIUM_HORIZON_ALIGNED && l.remainder_above ? *l.remainder_above : *l.remainder;
  // What depends on the view only, once for the lattice: the visible normals' frame, the lobe's
  // terms, and the mixture's GGX share (1 - q) G1(wo) / (4 wo.z).
  const VisibleNormals normals = visible_normals(std::sqrt(a2), wo);
  const LobeTerms terms = lobe_terms(p, wo, 0.0f, footprint);
  const float ggx_share = q < 1.0f ? (1.0f - q) * ggx_g1(a2, wo) / (4.0f * wo.z) : 0.0f;
  vec3 r(0.0f);
  for (int i = 0; i < n; ++i) {
    // A visible normal is the half vector of the direction it reflects the view into.
    vec3 wi, h;
    if (i < cosine) {
      wi = cosine_direction(lattice(i, cosine));
      h = half_vector(wo, wi);
    } else {
      h = visible_normal(normals, lattice(i - cosine, n - cosine));
      wi = 2.0f * glm::dot(wo, h) * h - wo;
    }
    if (wi.z <= 0.0f || glm::dot(wi, horizon) <= 0.0f) continue;
    const float pdf = q * wi.z / kPi + (glm::dot(wo, h) > 0.0f ? ggx_share * ggx_d(a2, h) : 0.0f);
    if (!(pdf > 0.0f)) continue;
    // The direction is a unit one turned by a rotation: the map without its normalising passes.
    const vec3 m = rotation[0] * wi.x + rotation[1] * wi.y + rotation[2] * wi.z;
    const float lod = l.remainder->lod(1.0f / (float(n) * pdf)) + TRILLIUM_GLOSSY_LOD_BIAS;
    r = r + chain.trilinear(conventions::octahedral_uv_of_unit(m), lod) *
                (lobe_value_at(p, terms, wo, wi, h) / pdf);
  }
  return r / float(n);
}

}  // namespace trillium::cpu
