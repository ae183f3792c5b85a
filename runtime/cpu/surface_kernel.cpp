// Mirrors shaders/render/render_surface.glsl: keep the two in step (same operations, same order;
// explicit square roots instead of normalize()).
#include "runtime/cpu/surface_kernel.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/packing.hpp>

namespace trillium::cpu {
namespace {

using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

constexpr uint32_t kNone = TRILLIUM_RENDER_NONE;
constexpr uint32_t kUv0AndTangents = TRILLIUM_PRIMITIVE_HAS_UV0 | TRILLIUM_PRIMITIVE_HAS_TANGENTS;

vec3 unit(const vec3& v) {
  return v / std::sqrt(glm::dot(v, v));
}

vec3 any_perpendicular(const vec3& n) {
  const float s = std::copysign(1.0f, n.z);
  const float a = -1.0f / (s + n.z);
  const float b = n.x * n.y * a;
  return {1.0f + s * n.x * n.x * a, s * b, -s * n.x};
}

template <class T>
T interp(const vec3& w, const T& a0, const T& a1, const T& a2) {
  return w.x * a0 + w.y * a1 + w.z * a2;
}

vec3 rgb8(uint32_t w) {
  return vec3(float(w & 255u) / 255.0f, float((w >> 8) & 255u) / 255.0f,
              float((w >> 16) & 255u) / 255.0f);
}

int wrap(int i, int n) {
  return ((i % n) + n) % n;
}

// Bilinear RGB8 with repeat wrapping (glTF's default sampler), texel centres at (i + 0.5) / n.
vec3 normal_texel(const KernelData& k, const gpu::NormalMapRecord& rec, vec2 uv) {
  const int w = int(rec.width), h = int(rec.height);
  const float x = uv.x * float(w) - 0.5f, y = uv.y * float(h) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int i0 = wrap(int(fx0), w), i1 = wrap(int(fx0) + 1, w);
  const int j0 = wrap(int(fy0), h), j1 = wrap(int(fy0) + 1, h);
  const vec3 t00 = rgb8(k.words[rec.texels + uint32_t(j0 * w + i0)]);
  const vec3 t10 = rgb8(k.words[rec.texels + uint32_t(j0 * w + i1)]);
  const vec3 t01 = rgb8(k.words[rec.texels + uint32_t(j1 * w + i0)]);
  const vec3 t11 = rgb8(k.words[rec.texels + uint32_t(j1 * w + i1)]);
  const vec3 row0 = t00 * (1.0f - fx) + t10 * fx;
  const vec3 row1 = t01 * (1.0f - fx) + t11 * fx;
  return row0 * (1.0f - fy) + row1 * fy;
}

// Texel coordinates of an atlas lookup: the four texels around uv with bilinear weights, or the
// texel holding uv (weight 1). Returns the count (4 or 1).
int atlas_texels(uint32_t w, uint32_t h, vec2 uv, bool bilinear, int* ti, int* tj, float* tw) {
  if (!bilinear) {
    ti[0] = std::clamp(int(std::floor(uv.x * float(w))), 0, int(w) - 1);
    tj[0] = std::clamp(int(std::floor(uv.y * float(h))), 0, int(h) - 1);
    tw[0] = 1.0f;
    return 1;
  }
  const float x = uv.x * float(w) - 0.5f, y = uv.y * float(h) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int i0 = int(fx0), j0 = int(fy0);
  const int i[2] = {std::clamp(i0, 0, int(w) - 1), std::clamp(i0 + 1, 0, int(w) - 1)};
  const int j[2] = {std::clamp(j0, 0, int(h) - 1), std::clamp(j0 + 1, 0, int(h) - 1)};
  ti[0] = i[0], tj[0] = j[0], tw[0] = (1.0f - fx) * (1.0f - fy);
  ti[1] = i[1], tj[1] = j[0], tw[1] = fx * (1.0f - fy);
  ti[2] = i[0], tj[2] = j[1], tw[2] = (1.0f - fx) * fy;
  ti[3] = i[1], tj[3] = j[1], tw[3] = fx * fy;
  return 4;
}

vec3 weight_texel(const KernelData& k, uint32_t at) {
  const vec2 rg = glm::unpackHalf2x16(k.words[at]);
  const vec2 ba = glm::unpackHalf2x16(k.words[at + 1u]);
  return vec3(rg.x, rg.y, ba.x);
}

// Where a bilinear read with wrapping of one level (w x h texels from word `base`) lands.
WeightBilinear weight_bilinear(uint32_t base, int w, int h, vec2 uv) {
  const float x = (uv.x - std::floor(uv.x)) * float(w) - 0.5f;
  const float y = (uv.y - std::floor(uv.y)) * float(h) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  WeightBilinear r;
  r.base = base;
  r.lobe_stride = 2u * uint32_t(w * h);
  r.column[0] = 2u * uint32_t(wrap(int(fx0), w));
  r.column[1] = 2u * uint32_t(wrap(int(fx0) + 1, w));
  r.row[0] = 2u * uint32_t(wrap(int(fy0), h) * w);
  r.row[1] = 2u * uint32_t(wrap(int(fy0) + 1, h) * w);
  r.fx = x - fx0;
  r.fy = y - fy0;
  return r;
}

vec3 bilinear_value(const KernelData& k, const WeightBilinear& r, uint32_t lobe) {
  const uint32_t plane = r.base + lobe * r.lobe_stride;
  const vec3 t00 = weight_texel(k, plane + r.row[0] + r.column[0]),
             t10 = weight_texel(k, plane + r.row[0] + r.column[1]);
  const vec3 t01 = weight_texel(k, plane + r.row[1] + r.column[0]),
             t11 = weight_texel(k, plane + r.row[1] + r.column[1]);
  const float fx = r.fx, fy = r.fy;
  return (t00 * (1.0f - fx) + t10 * fx) * (1.0f - fy) + (t01 * (1.0f - fx) + t11 * fx) * fy;
}

// The first word of level l of a weight texture (levels after the first are the box-mean mips).
uint32_t level_base(const gpu::WeightTextureRecord& rec, uint32_t l) {
  uint32_t base = rec.texels;
  for (uint32_t i = 0; i < l; ++i)
    base += 2u * uint32_t(std::max(1, int(rec.width >> i)) * std::max(1, int(rec.height >> i))) *
            rec.lobe_count;
  return base;
}

// The mean weight over the sample's footprint, the parallelogram the texcoords' steps to the
// next samples span: up to TRILLIUM_WEIGHT_TAPS trilinear taps spread along its longer side, each
// at the level whose filter has the second moment of a box as wide as the footprint's shorter
// side (a trilinear read at texel size h filters with variance h^2 / 4, a box of width F with
// F^2 / 12: h = F / sqrt(3), TRILLIUM_WEIGHT_LOD_BIAS).
void material_footprint(const gpu::WeightTextureRecord& rec, uint32_t levels,
                        const SurfaceSample& s, WeightFootprint& f) {
  const vec2 size(float(rec.width), float(rec.height));
  vec2 ax = vec2(s.uv0_gradient.x, s.uv0_gradient.y) * size;
  vec2 ay = vec2(s.uv0_gradient.z, s.uv0_gradient.w) * size;
  if (glm::dot(ay, ay) > glm::dot(ax, ax)) std::swap(ax, ay);
  const float major = std::sqrt(glm::dot(ax, ax));
  const float minor_from_area = major > 0.0f ? std::fabs(ax.x * ay.y - ax.y * ay.x) / major : 0.0f;
  const int taps =
      std::clamp(int(std::ceil(major / std::max(minor_from_area, 1e-6f))), 1, TRILLIUM_WEIGHT_TAPS);
  const float minor = std::max(minor_from_area, major / float(taps));
  const float lod = std::clamp(std::log2(std::max(minor, 1e-6f)) + TRILLIUM_WEIGHT_LOD_BIAS, 0.0f,
                               float(levels - 1u));
  const uint32_t l[2] = {uint32_t(lod), std::min(uint32_t(lod) + 1u, levels - 1u)};
  f.material = true;
  f.taps = taps;
  f.t = lod - float(l[0]);
  const vec2 step = ax / size / float(taps);
  for (int e = 0; e < (f.t > 0.0f ? 2 : 1); ++e) {
    const uint32_t base = level_base(rec, l[e]);
    const int lw = std::max(1, int(rec.width >> l[e])), lh = std::max(1, int(rec.height >> l[e]));
    for (int i = 0; i < taps; ++i) {
      const vec2 uv = s.uv0 + step * (float(i) + 0.5f - 0.5f * float(taps));
      f.level[i][e] = weight_bilinear(base, lw, lh, uv);
    }
  }
}

}  // namespace

WeightFootprint weight_footprint(const KernelData& k, uint32_t texture, const SurfaceSample& s) {
  const uint32_t at = k.frame->records_b.weight_textures + 2u * texture;
  const gpu::WeightTextureRecord rec = gpu::trillium_weight_texture_record(k.records[at]);
  const gpu::WeightLevelsRecord levels = gpu::trillium_weight_levels_record(k.records[at + 1u]);
  WeightFootprint f;
  if (levels.material_coordinates != 0u) {
    material_footprint(rec, levels.levels, s, f);
    return f;
  }
  int ti[4], tj[4];
  f.texels = atlas_texels(rec.width, rec.height, s.atlas_uv, k.frame->mode.texel_bilinear != 0u, ti,
                          tj, f.texel_weight);
  f.base = rec.texels;
  f.lobe_stride = 2u * rec.height * rec.width;
  for (int q = 0; q < f.texels; ++q)
    f.texel[q] = 2u * (uint32_t(tj[q]) * rec.width + uint32_t(ti[q]));
  return f;
}

vec3 weight_value(const KernelData& k, const WeightFootprint& f, uint32_t lobe) {
  vec3 sum(0.0f);
  if (!f.material) {
    for (int q = 0; q < f.texels; ++q)
      sum = sum + weight_texel(k, f.base + lobe * f.lobe_stride + f.texel[q]) * f.texel_weight[q];
    return sum;
  }
  for (int i = 0; i < f.taps; ++i) {
    vec3 tap = bilinear_value(k, f.level[i][0], lobe) * (1.0f - f.t);
    if (f.t > 0.0f) tap = tap + bilinear_value(k, f.level[i][1], lobe) * f.t;
    sum = sum + tap;
  }
  return sum / float(f.taps);
}

namespace {

// hemi-octahedral (u, v) of a local view (format/conventions/view_grid.h hemi_oct_coords).
vec2 hemi_oct_coords(vec3 w) {
  w.z = std::max(w.z, 0.0f);
  const float s = std::fabs(w.x) + std::fabs(w.y) + w.z;
  if (s == 0.0f) return vec2(0.5f);
  const float x = w.x / s, y = w.y / s;
  return {std::clamp((x - y + 1.0f) / 2.0f, 0.0f, 1.0f),
          std::clamp((x + y + 1.0f) / 2.0f, 0.0f, 1.0f)};
}

// theta_view / 90 degrees, in [0, 1]: where the view falls on a lobe's albedo samples.
float albedo_position(const vec3& view) {
  const float z = std::clamp(view.z / glm::length(view), 0.0f, 1.0f);
  return std::acos(z) * (2.0f / 3.14159265f);
}

// E(theta_view) / sum_j beta_j E_j for a lobe record with albedo samples, else 1
// (format/conventions/view_grid.h energy correction; render_surface.glsl, same order of sums).
// `position` is albedo_position(view).
float energy_correction(const KernelData& k, const gpu::LobeRecord& lobe, const uint32_t slice[4],
                        const float beta[4], float position) {
  const uint32_t m = lobe.albedo_samples;
  if (m < 2u) return 1.0f;
  float blended = 0.0f;
  for (int j = 0; j < 4; ++j)
    blended = blended + beta[j] * gpu::uintBitsToFloat(k.words[lobe.energy_base + slice[j]]);
  if (!(blended > 0.0f)) return 1.0f;
  const uint32_t at = lobe.energy_base + lobe.view_resolution * lobe.view_resolution;
  const float t = position * float(m - 1u);
  const uint32_t i = std::min(static_cast<uint32_t>(t), m - 2u);
  const float f = std::clamp(t - float(i), 0.0f, 1.0f);
  const float e = (1.0f - f) * word_float(k, at + i) + f * word_float(k, at + i + 1u);
  return e / blended;
}

// (w1, w2) of the ray's hit on the triangle's plane, unclamped; `ok` false when the ray runs
// along the plane.
vec2 plane_barycentrics(const KernelData& k, uint32_t triangle, const vec3& origin, const vec3& dir,
                        bool& ok) {
  const uvec4 t = k.triangles[triangle];
  const vec3 p0 = vec3(k.vertices[t.x].position), p1 = vec3(k.vertices[t.y].position),
             p2 = vec3(k.vertices[t.z].position);
  const vec3 e1 = p1 - p0, e2 = p2 - p0;
  const vec3 pv = glm::cross(dir, e2);
  const float det = glm::dot(e1, pv);
  ok = det != 0.0f;
  if (!ok) return vec2(1.0f / 3.0f);
  const vec3 tv = origin - p0;
  const vec3 qv = glm::cross(tv, e1);
  return vec2(glm::dot(tv, pv) / det, glm::dot(dir, qv) / det);
}

}  // namespace

vec3 camera_ray(const gpu::RenderFrame& f, float px, float py) {
  const float sx = (2.0f * px / f.image.z - 1.0f) * f.image.x;
  const float sy = (1.0f - 2.0f * py / f.image.w) * f.image.y;
  const vec3 d = vec3(f.camera_forward) + sx * vec3(f.camera_right) + sy * vec3(f.camera_up);
  return unit(d);
}

vec3 hit_barycentrics(const KernelData& k, uint32_t triangle, const vec3& origin, const vec3& dir) {
  bool ok;
  const vec2 h = plane_barycentrics(k, triangle, origin, dir, ok);
  if (!ok) return vec3(1.0f / 3.0f);
  float u = h.x, v = h.y;
  u = std::clamp(u, 0.0f, 1.0f);
  v = std::clamp(v, 0.0f, 1.0f);
  if (u + v > 1.0f) {
    const float s = u + v;
    u = u / s;
    v = v / s;
  }
  return vec3(1.0f - u - v, u, v);
}

namespace {

// The box filter's slope covariance (xx, xy, yy) in tbn's (t, b) spanned by the normal's
// changes ex and ey across one sample.
vec3 box_covariance(const glm::mat3& tbn, const vec3& ex, const vec3& ey) {
  const vec2 a(glm::dot(ex, tbn[0]), glm::dot(ex, tbn[1]));
  const vec2 b(glm::dot(ey, tbn[0]), glm::dot(ey, tbn[1]));
  return vec3(a.x * a.x + b.x * b.x, a.x * a.y + b.x * b.y, a.y * a.y + b.y * b.y) / 12.0f;
}

// The unit interpolated normal of `triangle` where `ray` meets its plane; false for a ray along
// the plane or normals that cancel.
bool normal_on_plane(const KernelData& k, uint32_t triangle, const vec3& origin, const vec3& ray,
                     vec3& normal) {
  const uvec4 t = k.triangles[triangle];
  bool ok;
  const vec2 h = plane_barycentrics(k, triangle, origin, ray, ok);
  const vec3 m = interp(vec3(1.0f - h.x - h.y, h.x, h.y), vec3(k.vertices[t.x].normal),
                        vec3(k.vertices[t.y].normal), vec3(k.vertices[t.z].normal));
  const float len2 = glm::dot(m, m);
  if (!ok || !(len2 > 0.0f)) return false;
  normal = m / std::sqrt(len2);
  return true;
}

}  // namespace

vec3 footprint_covariance(const KernelData& k, uint32_t triangle, const glm::mat3& tbn,
                          const vec3& dir, const vec3& dx, const vec3& dy,
                          const glm::uvec2& next_ids) {
  const vec3 origin = vec3(k.frame->camera_position);
  // A ray along the plane, or normals that cancel: the widest footprint, isotropic.
  const vec3 widest(0.5f * TRILLIUM_MAX_NORMAL_VARIANCE, 0.0f, 0.5f * TRILLIUM_MAX_NORMAL_VARIANCE);
  const vec3 rays[3] = {dir, dx, dy};
  vec3 n[3];
  for (int i = 0; i < 3; ++i) {
    if (!normal_on_plane(k, triangle, origin, rays[i], n[i])) return widest;
  }
  vec3 c = box_covariance(tbn, n[1] - n[0], n[2] - n[0]);
  // The next samples' own triangles, where they are others of the same primitive.
  vec3 hit[2] = {n[1], n[2]};
  for (int i = 0; i < 2; ++i) {
    const uint32_t next = next_ids[i];
    if (next == 0u || next - 1u == triangle || k.triangles[next - 1u].w != k.triangles[triangle].w)
      continue;
    vec3 m;
    if (normal_on_plane(k, next - 1u, origin, rays[i + 1], m)) hit[i] = m;
  }
  const vec3 seen = box_covariance(tbn, hit[0] - n[0], hit[1] - n[0]);
  if (seen.x + seen.z > c.x + c.z) c = seen;
  const float trace = c.x + c.z;
  return trace > TRILLIUM_MAX_NORMAL_VARIANCE ? c * (TRILLIUM_MAX_NORMAL_VARIANCE / trace) : c;
}

vec4 uv0_gradient(const KernelData& k, uint32_t triangle, const vec2& uv0, const vec3& dx,
                  const vec3& dy) {
  const uvec4 t = k.triangles[triangle];
  const vec3 origin = vec3(k.frame->camera_position);
  const vec4 ua = k.vertices[t.x].uv, ub = k.vertices[t.y].uv, uc = k.vertices[t.z].uv;
  const vec3 rays[2] = {dx, dy};
  vec2 d[2];
  for (int i = 0; i < 2; ++i) {
    bool ok;
    const vec2 h = plane_barycentrics(k, triangle, origin, rays[i], ok);
    if (!ok) return vec4(0.0f);
    const vec4 m = ua * (1.0f - h.x - h.y) + ub * h.x + uc * h.y;
    d[i] = vec2(m.z, m.w) - uv0;
  }
  return vec4(d[0], d[1]);
}

namespace {

// The local frame of a sample from its interpolated normal n and frame tangent tf: N = n
// normalised, T = tf made perpendicular to it (any perpendicular where tf is along n), B = N x T.
void local_frame(const vec3& n, const vec3& tf, vec3& T, vec3& B, vec3& N) {
  N = unit(n);
  const vec3 tt = tf - glm::dot(tf, N) * N;
  const float len = std::sqrt(glm::dot(tt, tt));
  T = len > 1e-6f ? tt / len : any_perpendicular(N);
  B = glm::cross(N, T);
}

// The rotation from the local frame (T, B, N, world) to the map frame: R_y(phi) (T, B, N).
glm::mat3 map_rotation(const gpu::RenderFrame& f, const vec3& T, const vec3& B, const vec3& N) {
  const vec3 r0 = vec3(f.env_rotation0), r1 = vec3(f.env_rotation1), r2 = vec3(f.env_rotation2);
  glm::mat3 m;
  m[0] = r0 * T.x + r1 * T.y + r2 * T.z;
  m[1] = r0 * B.x + r1 * B.y + r2 * B.z;
  m[2] = r0 * N.x + r1 * N.y + r2 * N.z;
  return m;
}

// V's frame (s.visibility_frame) turned by the rotation taking its normal to the normal map's
// normal at uv, into T, B, N; false (T, B, N left as they are) where the map's normal points
// straight back.
bool turn_frame(const KernelData& k, const SurfaceSample& s, vec2 uv, vec3& T, vec3& B, vec3& N) {
  const gpu::NormalMapRecord rec =
      gpu::trillium_normal_map_record(k.records[k.frame->records_b.normal_maps + s.normal_map]);
  const float scale = rec.scale;
  const vec3 c8 = normal_texel(k, rec, uv);
  const vec3 nts((2.0f * c8.x - 1.0f) * scale, (2.0f * c8.y - 1.0f) * scale, 2.0f * c8.z - 1.0f);
  const vec3 N0 = s.visibility_frame[2];
  const vec3 np = unit(nts.x * s.tangents[0] + nts.y * s.tangents[1] + nts.z * N0);
  const float cosang = glm::dot(N0, np);
  if (!(cosang > -0.999f)) return false;
  const vec3 ax = glm::cross(N0, np);
  const float inv = 1.0f / (1.0f + cosang);
  const vec3 T0 = s.visibility_frame[0], B0 = s.visibility_frame[1];
  T = T0 * cosang + glm::cross(ax, T0) + ax * (glm::dot(ax, T0) * inv);
  B = B0 * cosang + glm::cross(ax, B0) + ax * (glm::dot(ax, B0) * inv);
  N = np;
  return true;
}

}  // namespace

SurfaceSample surface_sample(const KernelData& k, uint32_t triangle, const vec3& dir) {
  const gpu::RenderFrame& f = *k.frame;
  SurfaceSample s;
  const uvec4 t = k.triangles[triangle];
  const vec3 w = hit_barycentrics(k, triangle, vec3(f.camera_position), dir);
  const gpu::RenderVertex &a = k.vertices[t.x], &b = k.vertices[t.y], &c = k.vertices[t.z];
  const gpu::PrimitiveRecord prim =
      gpu::trillium_primitive_record(k.records[f.records_a.primitives + t.w]);
  s.primitive = t.w;
  s.material = prim.material;
  s.atlas = prim.atlas;
  const vec3 n = interp(w, vec3(a.normal), vec3(b.normal), vec3(c.normal));
  const vec3 tf = interp(w, vec3(a.frame_tangent), vec3(b.frame_tangent), vec3(c.frame_tangent));
  const vec4 uv = interp(w, a.uv, b.uv, c.uv);
  s.atlas_uv = vec2(uv.x, uv.y);
  s.uv0 = vec2(uv.z, uv.w);
  vec3 T, B, N;
  local_frame(n, tf, T, B, N);
  const vec3 T0 = T, B0 = B, N0 = N;
  // Normal map: rotate the frame by the rotation taking N to the perturbed normal.
  if (f.target.normal_maps != 0u && prim.normal_map != kNone &&
      (prim.flags & kUv0AndTangents) == kUv0AndTangents) {
    const vec4 tg = interp(w, a.tangent, b.tangent, c.tangent);
    const vec3 tgx = vec3(tg) - glm::dot(vec3(tg), N) * N;
    const float tl = std::sqrt(glm::dot(tgx, tgx));
    if (tl > 1e-6f) {
      const vec3 Tg = tgx / tl;
      s.normal_map = prim.normal_map;
      s.tangents = glm::mat3(Tg, (tg.w < 0.0f ? -1.0f : 1.0f) * glm::cross(N, Tg), N);
      s.visibility_frame = glm::mat3(T0, B0, N0);
      s.normal_mapped = turn_frame(k, s, vec2(uv.z, uv.w), T, B, N);
    }
  }
  s.t = T;
  s.b = B;
  s.n = N;
  const vec3 wo = -dir;
  s.view = vec3(glm::dot(wo, T), glm::dot(wo, B), glm::dot(wo, N));
  s.rotation = map_rotation(f, T, B, N);
  if (s.normal_mapped) {
    s.visibility_rotation = map_rotation(f, T0, B0, N0);
    // The turned lobe's mirror direction, in V's frame, and the view that mirrors to it there.
    const vec3 r = (2.0f * glm::dot(wo, N)) * N - wo;
    s.visibility_view = vec3(-glm::dot(r, T0), -glm::dot(r, B0), glm::dot(r, N0));
    s.visibility_normal = vec3(glm::dot(N0, T), glm::dot(N0, B), glm::dot(N0, N));
    s.dir = dir;
  } else {
    s.visibility_rotation = s.rotation;
    s.visibility_view = s.view;
  }
  return s;
}

std::vector<glm::mat3> flat_surface_rotations(const gpu::RenderFrame& f,
                                              std::span<const gpu::RenderVertex> vertices,
                                              std::span<const uvec4> triangles) {
  // Per primitive: its first vertex, and whether every vertex has that normal and tangent.
  std::vector<uint32_t> first;
  std::vector<char> flat;
  for (const uvec4& t : triangles) {
    if (t.w >= first.size()) {
      first.resize(t.w + 1u, kNone);
      flat.resize(t.w + 1u, 1);
    }
    if (first[t.w] == kNone) first[t.w] = t.x;
    const gpu::RenderVertex& a = vertices[first[t.w]];
    for (uint32_t v : {t.x, t.y, t.z}) {
      flat[t.w] = flat[t.w] && vertices[v].normal == a.normal &&
                  vertices[v].frame_tangent == a.frame_tangent;
    }
  }
  std::vector<glm::mat3> out;
  for (size_t q = 0; q < first.size(); ++q) {
    if (first[q] == kNone || !flat[q]) continue;
    // The frame surface_sample builds from these attributes.
    const gpu::RenderVertex& a = vertices[first[q]];
    vec3 T, B, N;
    local_frame(vec3(a.normal), vec3(a.frame_tangent), T, B, N);
    const glm::mat3 r = map_rotation(f, T, B, N);
    if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  }
  return out;
}

TexelBlend texel_blend(const KernelData& k, const SurfaceSample& s) {
  const gpu::AtlasRecord rec =
      gpu::trillium_atlas_record(k.records[k.frame->records_b.atlases + s.atlas]);
  int ti[4], tj[4];
  float tw[4];
  const int n = atlas_texels(rec.width, rec.height, s.atlas_uv, k.frame->mode.texel_bilinear != 0u,
                             ti, tj, tw);
  TexelBlend t;
  for (int q = 0; q < n; ++q) {
    if (tw[q] == 0.0f) continue;
    const uint32_t item = k.words[rec.item_map + uint32_t(tj[q]) * rec.width + uint32_t(ti[q])];
    bool merged = false;
    for (int p = 0; p < t.count; ++p) {
      if (t.item[p] == item) {
        t.weight[p] = t.weight[p] + tw[q];
        merged = true;
      }
    }
    if (merged) continue;
    t.item[t.count] = item;
    t.weight[t.count++] = tw[q];
  }
  return t;
}

RhoBlend rho_blend(const KernelData& k, const SurfaceSample& s) {
  return rho_blend(k, s, s.view);
}

FootprintFrames footprint_frames(const KernelData& k, const SurfaceSample& s) {
  FootprintFrames fr;
  if (!s.normal_mapped) return fr;
  const gpu::RenderFrame& f = *k.frame;
  const vec2 gx(s.uv0_gradient.x, s.uv0_gradient.y), gy(s.uv0_gradient.z, s.uv0_gradient.w);
  const vec2 axis = glm::dot(gx, gx) >= glm::dot(gy, gy) ? gx : gy;
  const gpu::NormalMapRecord rec =
      gpu::trillium_normal_map_record(k.records[f.records_b.normal_maps + s.normal_map]);
  const float texels = std::sqrt(axis.x * axis.x * float(rec.width) * float(rec.width) +
                                 axis.y * axis.y * float(rec.height) * float(rec.height));
  const int n = std::clamp(int(std::ceil(texels / TRILLIUM_NORMAL_FOOTPRINT_TEXELS)), 1,
                           TRILLIUM_NORMAL_FOOTPRINT_FRAMES);
  if (n < 2) return fr;
  const vec3 wo = -s.dir;
  const vec3 N0 = s.visibility_frame[2];
  for (int i = 0; i < n; ++i) {
    vec3 T, B, N;
    const vec2 uv = s.uv0 + ((float(i) + 0.5f) / float(n) - 0.5f) * axis;
    if (!turn_frame(k, s, uv, T, B, N)) continue;
    const int at = fr.count++;
    fr.rotation[at] = map_rotation(f, T, B, N);
    fr.view[at] = vec3(glm::dot(wo, T), glm::dot(wo, B), glm::dot(wo, N));
    fr.horizon[at] = vec3(glm::dot(N0, T), glm::dot(N0, B), glm::dot(N0, N));
  }
  return fr;
}

RhoBlend rho_blend(const KernelData& k, const SurfaceSample& s, const vec3& slice_view) {
  const gpu::RenderFrame& f = *k.frame;
  const gpu::MaterialRecord mat =
      gpu::trillium_material_record(k.records[f.records_a.materials + s.material]);
  // The view's place on the view grids and on the albedo samples: the same for every lobe.
  const vec2 uv = hemi_oct_coords(slice_view);
  const float position = albedo_position(s.view);
  WeightFootprint footprint;
  if (mat.weight_texture != kNone) footprint = weight_footprint(k, mat.weight_texture, s);
  RhoBlend r;
  for (uint32_t q = 0; q < mat.lobe_count; ++q) {
    const gpu::MaterialLobeRecord ml = gpu::trillium_material_lobe_record(
        k.records[f.records_a.material_lobes + mat.first_lobe + q]);
    const vec3 w = mat.weight_texture == kNone ? ml.weight : weight_value(k, footprint, q);
    if (w == vec3(0.0f)) continue;
    const gpu::LobeRecord lobe = gpu::trillium_lobe_record(k.records[f.records_a.lobes + ml.lobe]);
    if (lobe.energy_base == TRILLIUM_LOBE_LAMBERT) {
      r.lambert_weight = r.lambert_weight + w;
    } else {
      r.analytic = r.analytic && f.words_a.exact_lobes != 0u &&
                   gpu::trillium_lobe_model_known(k.records[f.words_a.lobe_models + 2u * ml.lobe]);
      r.glossy_lobe[r.glossy] = ml.lobe;
      r.glossy_weight[r.glossy++] = w;
    }
    if (lobe.view_resolution == 1u) {
      r.item[r.count] = lobe.first_rho_item;
      r.weight[r.count++] = w;
      continue;
    }
    const uint32_t res = lobe.view_resolution;
    const float x = uv.x * float(res - 1u), y = uv.y * float(res - 1u);
    const uint32_t i0 = std::min(static_cast<uint32_t>(x), res - 2u);
    const uint32_t j0 = std::min(static_cast<uint32_t>(y), res - 2u);
    const float fx = std::clamp(x - float(i0), 0.0f, 1.0f),
                fy = std::clamp(y - float(j0), 0.0f, 1.0f);
    const uint32_t slice[4] = {j0 * res + i0, j0 * res + i0 + 1u, (j0 + 1u) * res + i0,
                               (j0 + 1u) * res + i0 + 1u};
    const float beta[4] = {(1.0f - fx) * (1.0f - fy), fx * (1.0f - fy), (1.0f - fx) * fy, fx * fy};
    const float c = energy_correction(k, lobe, slice, beta, position);
    for (int j = 0; j < 4; ++j) {
      if (beta[j] == 0.0f) continue;
      r.item[r.count] = lobe.first_rho_item + slice[j];
      r.weight[r.count++] = w * (beta[j] * c);
    }
  }
  return r;
}
}  // namespace trillium::cpu
