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

float ggx_vis(float a2, const vec3& wo, const vec3& wi) {
  const float go = std::sqrt(wo.z * wo.z + a2 * (wo.x * wo.x + wo.y * wo.y));
  const float gi = std::sqrt(wi.z * wi.z + a2 * (wi.x * wi.x + wi.y * wi.y));
  return 0.5f / (wi.z * go + wo.z * gi);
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

// Heitz 2018: a visible normal of the GGX of width alpha seen from wo, reflected into wi.
vec3 visible_normal_direction(float alpha, const vec3& wo, const vec2& u) {
  const vec3 v = glm::normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  const float len2 = v.x * v.x + v.y * v.y;
  const vec3 t1 = len2 > 0.0f ? vec3(-v.y, v.x, 0.0f) / std::sqrt(len2) : vec3(1.0f, 0.0f, 0.0f);
  const vec3 t2 = glm::cross(v, t1);
  const float r = std::sqrt(u.x), phi = 2.0f * kPi * u.y;
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1.0f + v.z);
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * (r * std::sin(phi));
  const vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * v;
  const vec3 h = glm::normalize(vec3(alpha * nh.x, alpha * nh.y, std::max(0.0f, nh.z)));
  return 2.0f * glm::dot(wo, h) * h - wo;
}

// The mixture's density at wi: a share `q` of cosine samples, the rest visible normals of the
// GGX of width^2 a2.
float mixture_pdf(float a2, float q, const vec3& wo, const vec3& wi) {
  if (wi.z <= 0.0f) return 0.0f;
  float pdf = q * wi.z / kPi;
  if (q < 1.0f) {
    const vec3 h = half_vector(wo, wi);
    if (glm::dot(wo, h) > 0.0f) pdf += (1.0f - q) * ggx_g1(a2, wo) * ggx_d(a2, h) / (4.0f * wo.z);
  }
  return pdf;
}

}  // namespace

float ggx_distribution(float a2, const vec3& c, const vec3& h) {
  if (h.z <= 0.0f) return 0.0f;
  const float sxx = a2 + c.x, sxy = c.y, syy = a2 + c.z;
  const float det = sxx * syy - sxy * sxy;
  // h.z^2 s^T S^-1 s, with S^-1 = (syy, -sxy; -sxy, sxx) / det.
  const float q = (syy * h.x * h.x - 2.0f * sxy * h.x * h.y + sxx * h.y * h.y) / det;
  const float k = q + h.z * h.z;
  return 1.0f / (kPi * std::sqrt(det) * k * k);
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
  const vec3 h = half_vector(wo, wi);
  const float c = 1.0f - std::min(1.0f, std::fabs(glm::dot(wo, h)));
  const float c2 = c * c;
  const float fs = c2 * c2 * c;
  const float a2 = p.alpha * p.alpha;
  float f = p.lambert * TRILLIUM_INV_PI + p.diffuse * (0.96f - 0.96f * fs) * TRILLIUM_INV_PI;
  if (p.c0 != 0.0f || p.c1 != 0.0f) {
    // Masking widens with the footprint's mean slope variance: with alpha's alone, a footprint
    // far wider than the lobe (a chrome sphere a few pixels across) gains energy at grazing
    // directions, where unmasked microfacets reflect 1 / cos.
    const float masking = a2 + 0.5f * (footprint.x + footprint.z);
    f +=
        ggx_distribution(a2 + spread, footprint, h) * ggx_vis(masking, wo, wi) * (p.c0 + p.c1 * fs);
  }
  return f * wi.z;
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
  vec3 r(0.0f);
  for (int i = 0; i < n; ++i) {
    const vec3 wi =
        i < cosine ? cosine_direction(lattice(i, cosine))
                   : visible_normal_direction(std::sqrt(a2), wo, lattice(i - cosine, n - cosine));
    const float pdf = mixture_pdf(a2, q, wo, wi);
    if (!(pdf > 0.0f) || glm::dot(wi, horizon) <= 0.0f) continue;
    const vec3 m = rotation[0] * wi.x + rotation[1] * wi.y + rotation[2] * wi.z;
    const float lod = l.remainder->lod(1.0f / (float(n) * pdf)) + TRILLIUM_GLOSSY_LOD_BIAS;
    r = r + chain.trilinear(conventions::octahedral_uv(m), lod) *
                (lobe_value(p, wo, wi, 0.0f, footprint) / pdf);
  }
  return r / float(n);
}

}  // namespace trillium::cpu
