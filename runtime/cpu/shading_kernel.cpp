// Mirrors shaders/render/render_surface.glsl, render_triple.glsl and render_shade.glsl: keep
// the two in step (same operations, same order; explicit square roots instead of normalize()).
#include "runtime/cpu/shading_kernel.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/packing.hpp>

#include "format/container/coefficient_set.h"
#include "format/conventions/octahedral_map.h"
#include "runtime/cpu/glossy.h"

namespace trillium::cpu {
namespace {

using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

constexpr uint32_t kNone = TRILLIUM_RENDER_NONE;
constexpr uint32_t kEnd = TRILLIUM_END_OF_LIST;

float bits_float(uint32_t w) {
  return std::bit_cast<float>(w);
}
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
vec3 normal_texel(const KernelData& k, const uvec4& rec, vec2 uv) {
  const int w = int(rec.x), h = int(rec.y);
  const float x = uv.x * float(w) - 0.5f, y = uv.y * float(h) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int i0 = wrap(int(fx0), w), i1 = wrap(int(fx0) + 1, w);
  const int j0 = wrap(int(fy0), h), j1 = wrap(int(fy0) + 1, h);
  const vec3 t00 = rgb8(k.words[rec.z + uint32_t(j0 * w + i0)]);
  const vec3 t10 = rgb8(k.words[rec.z + uint32_t(j0 * w + i1)]);
  const vec3 t01 = rgb8(k.words[rec.z + uint32_t(j1 * w + i0)]);
  const vec3 t11 = rgb8(k.words[rec.z + uint32_t(j1 * w + i1)]);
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

// Bilinear with wrapping on one level (w x h texels of `lobes` lobes from word `base`).
vec3 weight_bilinear(const KernelData& k, uint32_t base, int w, int h, uint32_t lobe, vec2 uv) {
  const float x = (uv.x - std::floor(uv.x)) * float(w) - 0.5f;
  const float y = (uv.y - std::floor(uv.y)) * float(h) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int i0 = wrap(int(fx0), w), i1 = wrap(int(fx0) + 1, w);
  const int j0 = wrap(int(fy0), h), j1 = wrap(int(fy0) + 1, h);
  const uint32_t row0 = base + 2u * uint32_t((int(lobe) * h + j0) * w);
  const uint32_t row1 = base + 2u * uint32_t((int(lobe) * h + j1) * w);
  const vec3 t00 = weight_texel(k, row0 + 2u * uint32_t(i0)),
             t10 = weight_texel(k, row0 + 2u * uint32_t(i1));
  const vec3 t01 = weight_texel(k, row1 + 2u * uint32_t(i0)),
             t11 = weight_texel(k, row1 + 2u * uint32_t(i1));
  return (t00 * (1.0f - fx) + t10 * fx) * (1.0f - fy) + (t01 * (1.0f - fx) + t11 * fx) * fy;
}

// One trilinear read of every level up to l1 (levels l0 and l1 blended by t) at uv.
vec3 weight_trilinear(const KernelData& k, const uvec4& rec, uint32_t lobe, vec2 uv, uint32_t l0,
                      uint32_t l1, float t) {
  uint32_t base = rec.w;
  vec3 sum(0.0f);
  for (uint32_t l = 0; l <= l1; ++l) {
    const int lw = std::max(1, int(rec.x >> l)), lh = std::max(1, int(rec.y >> l));
    if (l == l0) sum = sum + weight_bilinear(k, base, lw, lh, lobe, uv) * (1.0f - t);
    if (l == l1 && t > 0.0f) sum = sum + weight_bilinear(k, base, lw, lh, lobe, uv) * t;
    base += 2u * uint32_t(lw * lh) * rec.z;
  }
  return sum;
}

// The mean weight over the sample's footprint, the parallelogram the texcoords' steps to the
// next samples span: up to TRILLIUM_WEIGHT_TAPS trilinear taps spread along its longer side, each
// at the level whose filter has the second moment of a box as wide as the footprint's shorter
// side (a trilinear read at texel size h filters with variance h^2 / 4, a box of width F with
// F^2 / 12: h = F / sqrt(3), TRILLIUM_WEIGHT_LOD_BIAS).
vec3 material_weight(const KernelData& k, const uvec4& rec, uint32_t levels, uint32_t lobe,
                     const SurfaceSample& s) {
  const vec2 size(float(rec.x), float(rec.y));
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
  const uint32_t l0 = uint32_t(lod), l1 = std::min(l0 + 1u, levels - 1u);
  const float t = lod - float(l0);
  const vec2 step = ax / size / float(taps);
  vec3 sum(0.0f);
  for (int i = 0; i < taps; ++i) {
    const vec2 uv = s.uv0 + step * (float(i) + 0.5f - 0.5f * float(taps));
    sum = sum + weight_trilinear(k, rec, lobe, uv, l0, l1, t);
  }
  return sum / float(taps);
}

}  // namespace

vec3 weight_value(const KernelData& k, uint32_t texture, uint32_t lobe, const SurfaceSample& s) {
  const uvec4 rec = k.records[k.frame->records_b.y + 2u * texture];
  const uvec4 info = k.records[k.frame->records_b.y + 2u * texture + 1u];
  if (info.x != 0u) return material_weight(k, rec, info.y, lobe, s);
  int ti[4], tj[4];
  float tw[4];
  const int n = atlas_texels(rec.x, rec.y, s.atlas_uv, k.frame->mode.z != 0u, ti, tj, tw);
  vec3 sum(0.0f);
  for (int q = 0; q < n; ++q) {
    const uint32_t at = rec.w + 2u * ((lobe * rec.y + uint32_t(tj[q])) * rec.x + uint32_t(ti[q]));
    sum = sum + weight_texel(k, at) * tw[q];
  }
  return sum;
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
float energy_correction(const KernelData& k, const uvec4& lobe, const uint32_t slice[4],
                        const float beta[4], float position) {
  const uint32_t m = lobe.w;
  if (m < 2u) return 1.0f;
  float blended = 0.0f;
  for (int j = 0; j < 4; ++j) blended = blended + beta[j] * bits_float(k.words[lobe.z + slice[j]]);
  if (!(blended > 0.0f)) return 1.0f;
  const uint32_t at = lobe.z + lobe.y * lobe.y;
  const float t = position * float(m - 1u);
  const uint32_t i = std::min(static_cast<uint32_t>(t), m - 2u);
  const float f = std::clamp(t - float(i), 0.0f, 1.0f);
  const float e = (1.0f - f) * bits_float(k.words[at + i]) + f * bits_float(k.words[at + i + 1u]);
  return e / blended;
}

// ---- The lighting of the sample.

struct TableBlend {
  int count = 0;
  uint32_t base[TRILLIUM_MAX_ROTATION_SAMPLES] = {};
  float weight[TRILLIUM_MAX_ROTATION_SAMPLES] = {};
};

TableBlend table_blend(const KernelData& k, const glm::mat3& r) {
  const runtime::RotationBlend rb =
      runtime::rotation_lookup(*k.rotations, r, k.frame->mode.y != 0u);
  TableBlend t;
  for (int i = 0; i < rb.count; ++i) {
    if (rb.weight[i] == 0.0f) continue;
    t.base[t.count] = k.frame->table_layout.z + rb.sample[i] * k.frame->table_layout.y;
    t.weight[t.count++] = rb.weight[i];
  }
  return t;
}

vec3 light_vec3(const KernelData& k, uint32_t f) {
  return vec3(k.light_floats[f], k.light_floats[f + 1u], k.light_floats[f + 2u]);
}

vec3 table_value(const KernelData& k, const TableBlend& t, uint32_t offset) {
  vec3 s(0.0f);
  for (int e = 0; e < t.count; ++e) s = s + light_vec3(k, t.base[e] + offset) * t.weight[e];
  return s;
}

void table_coeffs(const KernelData& k, const TableBlend& t, uint32_t node, vec3& c0, vec3& c1,
                  vec3& c2) {
  c0 = c1 = c2 = vec3(0.0f);
  for (int e = 0; e < t.count; ++e) {
    const uint32_t f = t.base[e] + 60u + 9u * node;
    c0 = c0 + light_vec3(k, f) * t.weight[e];
    c1 = c1 + light_vec3(k, f + 3u) * t.weight[e];
    c2 = c2 + light_vec3(k, f + 6u) * t.weight[e];
  }
}

// ---- V: the sparse-set cursor of shaders/sparse_set.glsl, with the band limit and node cap.

struct VCursor {
  uint32_t npos[TRILLIUM_MAX_BANDS], nend[TRILLIUM_MAX_BANDS], cdelta[TRILLIUM_MAX_BANDS],
      head[TRILLIUM_MAX_BANDS];
};

float set_code(const gpu::SparseSetLayout& s, uint32_t k, float scale) {
  const auto e = static_cast<format::Encoding>(s.header.encoding);
  const auto* bytes = reinterpret_cast<const uint8_t*>(s.words.data());
  return format::decode_code(e, bytes + size_t(k) * format::encoding_bytes(e), scale);
}

vec2 set_scales(const gpu::SparseSetLayout& s, uint32_t item) {
  const auto e = static_cast<format::Encoding>(s.header.encoding);
  if (!format::encoding_has_scales(e)) return vec2(1.0f);
  return vec2(bits_float(s.words[s.header.scales_base + item]),
              bits_float(s.words[s.header.scales_base + s.header.item_count + item]));
}

float set_root(const gpu::SparseSetLayout& s, uint32_t item, uint32_t r, float root_scale) {
  return set_code(s, s.header.roots_base + 20u * item + r, root_scale);
}

void v_cursor_init(const gpu::SparseSetLayout& s, uint32_t item, uint32_t band_limit, uint32_t cap,
                   VCursor& c) {
  const gpu::TrilliumSparseSetHeader& h = s.header;
  const uint32_t bands = std::min(h.band_count, band_limit);
  uint32_t remaining = cap;
  for (uint32_t b = 0; b < TRILLIUM_MAX_BANDS; ++b) {
    c.npos[b] = 0u;
    c.nend[b] = 0u;
    c.cdelta[b] = 0u;
    c.head[b] = kEnd;
    if (b >= bands) continue;
    uint32_t origin;
    if (h.offsets_base[b] == TRILLIUM_DENSE_BAND) {
      const uint32_t n = h.dense_nodes[b];
      c.npos[b] = h.nodes_base[b];
      c.nend[b] = h.nodes_base[b] + n;
      origin = h.codes_base[b] + 3u * item * n;
    } else {
      const uint32_t e0 = s.words[h.offsets_base[b] + item];
      const uint32_t e1 = s.words[h.offsets_base[b] + item + 1u];
      c.npos[b] = h.nodes_base[b] + e0;
      c.nend[b] = h.nodes_base[b] + e1;
      origin = h.codes_base[b] + 3u * e0;
    }
    c.cdelta[b] = origin - 3u * c.npos[b];
    if (cap > 0u) {
      const uint32_t take = std::min(c.nend[b] - c.npos[b], remaining);
      c.nend[b] = c.npos[b] + take;
      remaining -= take;
    }
    if (c.npos[b] < c.nend[b]) c.head[b] = s.words[c.npos[b]];
  }
}

uint32_t v_head(const VCursor& c) {
  uint32_t m = c.head[0];
  for (int b = 1; b < TRILLIUM_MAX_BANDS; ++b) m = std::min(m, c.head[b]);
  return m;
}

bool v_take(const gpu::SparseSetLayout& s, VCursor& c, uint32_t id, float scale, vec3& coeff) {
  coeff = vec3(0.0f);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) {
    if (c.head[b] != id) continue;
    const uint32_t k = 3u * c.npos[b] + c.cdelta[b];
    coeff = vec3(set_code(s, k, scale), set_code(s, k + 1u, scale), set_code(s, k + 2u, scale));
    c.npos[b] += 1u;
    c.head[b] = c.npos[b] < c.nend[b] ? s.words[c.npos[b]] : kEnd;
    return true;
  }
  return false;
}

// ---- rho: one merged float32 list per slice (render_layout.h rho items).

struct RhoCursor {
  uint32_t pos = 0, end = 0, first = 0, coeffs = 0, roots = 0;
  vec3 weight{0.0f};
};

// sum_l (F_l G_l hm + F_l H_l gm) + fm G.H + sum_lmn T_lmn F_l G_m H_n, RGB F and H.
vec3 node_term(const gpu::TrilliumHaarNode& n, const vec3& f0, const vec3& f1, const vec3& f2,
               const vec3& fm, const vec3& g, float gm, const vec3& h0, const vec3& h1,
               const vec3& h2, const vec3& hm) {
  vec3 s = f0 * (g.x * hm + h0 * gm) + f1 * (g.y * hm + h1 * gm) + f2 * (g.z * hm + h2 * gm) +
           fm * (g.x * h0 + g.y * h1 + g.z * h2);
  const vec4 ta = n.t_a, tb = n.t_b;
  // Column (T_0mk, T_1mk, T_2mk) for each (m, k), as shaders/triple_product.glsl reads them.
  const vec3 c00(ta.x, ta.y, ta.z), c01(ta.y, ta.w, tb.x), c02(ta.z, tb.x, tb.y);
  const vec3 c11(ta.w, tb.z, tb.w), c12(tb.x, tb.w, n.t_122), c22(tb.y, n.t_122, n.t_222);
  const vec3* col[3][3] = {{&c00, &c01, &c02}, {&c01, &c11, &c12}, {&c02, &c12, &c22}};
  const vec3 hk[3] = {h0, h1, h2};
  const float gv[3] = {g.x, g.y, g.z};
  for (int m = 0; m < 3; ++m) {
    for (int q = 0; q < 3; ++q) {
      const vec3 gh = gv[m] * hk[q];
      if (gh == vec3(0.0f)) continue;
      const vec3& c = *col[m][q];
      s = s + (f0 * c.x + f1 * c.y + f2 * c.z) * gh;
    }
  }
  return s;
}

// One more than the largest child span of the wavelet nodes whose V-constant subtrees the
// occlusion form takes as the product of their means (0: none): depth >= max(
// TRILLIUM_MEAN_PRODUCT_DEPTH, L - 2), where a node at depth d has span (4^(L-1-d) - 1) / 3.
uint32_t mean_product_spans(uint32_t level) {
  const uint32_t d = std::max(TRILLIUM_MEAN_PRODUCT_DEPTH, level >= 2u ? level - 2u : 0u);
  if (d + 1u > level) return 0u;
  return ((1u << (2u * (level - 1u - d))) - 1u) / 3u + 1u;
}

struct StackEntry {
  uint32_t id = 0, span = 0;
  vec3 g{0.0f};
  float gm = 0.0f;
  vec3 h0{0.0f}, h1{0.0f}, h2{0.0f}, hm{0.0f};
  vec3 f0{0.0f}, f1{0.0f}, f2{0.0f}, lm{0.0f};
};

}  // namespace

vec3 camera_ray(const gpu::RenderFrame& f, float px, float py) {
  const float sx = (2.0f * px / f.image.z - 1.0f) * f.image.x;
  const float sy = (1.0f - 2.0f * py / f.image.w) * f.image.y;
  const vec3 d = vec3(f.camera_forward) + sx * vec3(f.camera_right) + sy * vec3(f.camera_up);
  return unit(d);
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

vec3 footprint_covariance(const KernelData& k, uint32_t triangle, const glm::mat3& tbn,
                          const vec3& dir, const vec3& dx, const vec3& dy) {
  const uvec4 t = k.triangles[triangle];
  const vec3 origin = vec3(k.frame->camera_position);
  const vec3 na = vec3(k.vertices[t.x].normal), nb = vec3(k.vertices[t.y].normal),
             nc = vec3(k.vertices[t.z].normal);
  // A ray along the plane, or normals that cancel: the widest footprint, isotropic.
  const vec3 widest(0.5f * TRILLIUM_MAX_NORMAL_VARIANCE, 0.0f, 0.5f * TRILLIUM_MAX_NORMAL_VARIANCE);
  const vec3 rays[3] = {dir, dx, dy};
  vec3 n[3];
  for (int i = 0; i < 3; ++i) {
    bool ok;
    const vec2 h = plane_barycentrics(k, triangle, origin, rays[i], ok);
    const vec3 m = na * (1.0f - h.x - h.y) + nb * h.x + nc * h.y;
    const float len2 = glm::dot(m, m);
    if (!ok || !(len2 > 0.0f)) return widest;
    n[i] = m / std::sqrt(len2);
  }
  const vec3 ex = n[1] - n[0], ey = n[2] - n[0];
  const vec2 a(glm::dot(ex, tbn[0]), glm::dot(ex, tbn[1]));
  const vec2 b(glm::dot(ey, tbn[0]), glm::dot(ey, tbn[1]));
  const vec3 c = vec3(a.x * a.x + b.x * b.x, a.x * a.y + b.x * b.y, a.y * a.y + b.y * b.y) / 12.0f;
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

SurfaceSample surface_sample(const KernelData& k, uint32_t triangle, const vec3& dir) {
  const gpu::RenderFrame& f = *k.frame;
  SurfaceSample s;
  const uvec4 t = k.triangles[triangle];
  const vec3 w = hit_barycentrics(k, triangle, vec3(f.camera_position), dir);
  const gpu::RenderVertex &a = k.vertices[t.x], &b = k.vertices[t.y], &c = k.vertices[t.z];
  const uvec4 prim = k.records[f.records_a.x + t.w];
  s.primitive = t.w;
  s.material = prim.x;
  s.atlas = prim.y;
  const vec3 n = interp(w, vec3(a.normal), vec3(b.normal), vec3(c.normal));
  const vec3 tf = interp(w, vec3(a.frame_tangent), vec3(b.frame_tangent), vec3(c.frame_tangent));
  const vec4 uv = interp(w, a.uv, b.uv, c.uv);
  s.atlas_uv = vec2(uv.x, uv.y);
  s.uv0 = vec2(uv.z, uv.w);
  vec3 N = unit(n);
  const vec3 tt = tf - glm::dot(tf, N) * N;
  const float len = std::sqrt(glm::dot(tt, tt));
  vec3 T = len > 1e-6f ? tt / len : any_perpendicular(N);
  vec3 B = glm::cross(N, T);
  // Normal map: rotate the frame by the rotation taking N to the perturbed normal.
  if (f.target.w != 0u && prim.w != kNone && (prim.z & 3u) == 3u) {
    const uvec4 rec = k.records[f.records_b.z + prim.w];
    const float scale = bits_float(rec.w);
    const vec3 c8 = normal_texel(k, rec, vec2(uv.z, uv.w));
    const vec3 nts((2.0f * c8.x - 1.0f) * scale, (2.0f * c8.y - 1.0f) * scale, 2.0f * c8.z - 1.0f);
    const vec4 tg = interp(w, a.tangent, b.tangent, c.tangent);
    const vec3 tgx = vec3(tg) - glm::dot(vec3(tg), N) * N;
    const float tl = std::sqrt(glm::dot(tgx, tgx));
    if (tl > 1e-6f) {
      const vec3 Tg = tgx / tl;
      const vec3 Bg = (tg.w < 0.0f ? -1.0f : 1.0f) * glm::cross(N, Tg);
      const vec3 np = unit(nts.x * Tg + nts.y * Bg + nts.z * N);
      const float cosang = glm::dot(N, np);
      if (cosang > -0.999f) {
        const vec3 ax = glm::cross(N, np);
        const float inv = 1.0f / (1.0f + cosang);
        T = T * cosang + glm::cross(ax, T) + ax * (glm::dot(ax, T) * inv);
        B = B * cosang + glm::cross(ax, B) + ax * (glm::dot(ax, B) * inv);
        N = np;
      }
    }
  }
  s.t = T;
  s.b = B;
  s.n = N;
  const vec3 wo = -dir;
  s.view = vec3(glm::dot(wo, T), glm::dot(wo, B), glm::dot(wo, N));
  const vec3 r0 = vec3(f.env_rotation0), r1 = vec3(f.env_rotation1), r2 = vec3(f.env_rotation2);
  s.rotation[0] = r0 * T.x + r1 * T.y + r2 * T.z;
  s.rotation[1] = r0 * B.x + r1 * B.y + r2 * B.z;
  s.rotation[2] = r0 * N.x + r1 * N.y + r2 * N.z;
  return s;
}

TexelBlend texel_blend(const KernelData& k, const SurfaceSample& s) {
  const uvec4 rec = k.records[k.frame->records_b.x + s.atlas];
  int ti[4], tj[4];
  float tw[4];
  const int n = atlas_texels(rec.x, rec.y, s.atlas_uv, k.frame->mode.z != 0u, ti, tj, tw);
  TexelBlend t;
  for (int q = 0; q < n; ++q) {
    if (tw[q] == 0.0f) continue;
    const uint32_t item = k.words[rec.z + uint32_t(tj[q]) * rec.x + uint32_t(ti[q])];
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
  const gpu::RenderFrame& f = *k.frame;
  const uvec4 mat = k.records[f.records_a.y + s.material];
  // The view's place on the view grids and on the albedo samples: the same for every lobe.
  const vec2 uv = hemi_oct_coords(s.view);
  const float position = albedo_position(s.view);
  RhoBlend r;
  for (uint32_t q = 0; q < mat.y; ++q) {
    const uvec4 ml = k.records[f.records_a.z + mat.x + q];
    const vec3 w = mat.z == kNone ? vec3(bits_float(ml.y), bits_float(ml.z), bits_float(ml.w))
                                  : weight_value(k, mat.z, q, s);
    if (w == vec3(0.0f)) continue;
    const uvec4 lobe = k.records[f.records_a.w + ml.x];
    if (lobe.z == TRILLIUM_LOBE_LAMBERT) {
      r.lambert_weight = r.lambert_weight + w;
    } else {
      r.analytic = r.analytic && f.words_a.w != 0u && k.records[f.words_a.z + 2u * ml.x].x != 0u;
      r.glossy_lobe[r.glossy] = ml.x;
      r.glossy_weight[r.glossy++] = w;
    }
    if (lobe.y == 1u) {
      r.item[r.count] = lobe.x;
      r.weight[r.count++] = w;
      continue;
    }
    const uint32_t res = lobe.y;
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
      r.item[r.count] = lobe.x + slice[j];
      r.weight[r.count++] = w * (beta[j] * c);
    }
  }
  return r;
}

vec3 shade_wavelet(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                   const RhoBlend& rb) {
  const gpu::RenderFrame& f = *k.frame;
  const bool table = f.mode.x == TRILLIUM_MODE_WAVELET_TABLE;
  const gpu::SparseSetLayout& V = *k.visibility[s.atlas];
  const gpu::BasisTables& bt = *k.basis;
  VCursor vc[TRILLIUM_MAX_TEXELS];
  vec2 vs[TRILLIUM_MAX_TEXELS];
  for (int i = 0; i < tx.count; ++i) {
    vs[i] = set_scales(V, tx.item[i]);
    v_cursor_init(V, tx.item[i], f.budget.x, f.budget.y, vc[i]);
  }
  RhoCursor rc[TRILLIUM_MAX_RHO_STREAMS];
  for (int j = 0; j < rb.count; ++j) {
    const uvec4 rec = k.records[f.records_b.w + rb.item[j]];
    rc[j].roots = rec.x;
    rc[j].first = rec.y;
    rc[j].pos = rec.y;
    rc[j].end = rec.y + rec.z;
    rc[j].coeffs = rec.w;
    rc[j].weight = rb.weight[j];
  }
  auto v_root = [&](uint32_t r) {
    float g = 0.0f;
    for (int i = 0; i < tx.count; ++i) g = g + set_root(V, tx.item[i], r, vs[i].x) * tx.weight[i];
    return g;
  };
  auto rho_root = [&](uint32_t r) {
    vec3 h(0.0f);
    for (int j = 0; j < rb.count; ++j) h = h + rc[j].weight * bits_float(k.words[rc[j].roots + r]);
    return h;
  };
  // Occlusion form (every lobe Lambert or analytic, and a prefiltered map to take the exact
  // unoccluded light from): the sample receives what its lobes receive unoccluded (Lambert: the
  // irradiance; the others: glossy.h) minus the triple product of L, O = 1 - V and rho, which is
  // 0 wherever nothing occludes; `occluded` turns V's means into O's (its coefficients change
  // sign). Both wavelet modes use it: they differ only in where L's coefficients come from.
  const bool occlusion = f.light.z > 0.0f && rb.analytic && rb.count > 0;
  auto occluded = [&](float v) { return occlusion ? 1.0f - v : v; };
  vec3 unoccluded(0.0f);
  // What the glossy lobes receive from each source, once: U adds them all, and in lookup mode
  // each source's leaf takes its own back where O occludes it.
  vec3 glossy_source[TRILLIUM_MAX_LIGHT_SOURCES];
  const int sources = occlusion && rb.glossy > 0
                          ? std::min(int(k.lookup_light.sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES)
                          : 0;
  if (occlusion) {
    unoccluded =
        rb.lambert_weight * (unoccluded_irradiance(k.lookup_light, s.rotation) * f.light.z);
    const vec3 wo = lobe_view(s.view);
    for (int i = 0; i < sources; ++i) glossy_source[i] = vec3(0.0f);
    for (int g = 0; g < rb.glossy; ++g) {
      const LobeShape p = lobe_shape(k.records, f.words_a.z, rb.glossy_lobe[g]);
      const vec3 u = lobe_remainder(k.lookup_light, s.rotation, p, wo, s.footprint);
      unoccluded = unoccluded + rb.glossy_weight[g] * (u * f.light.z);
      for (int i = 0; i < sources; ++i) {
        glossy_source[i] =
            glossy_source[i] +
            rb.glossy_weight[g] *
                lobe_from_source(p, s.rotation, wo, k.lookup_light.sources[size_t(1 + 2 * i)],
                                 vec3(k.lookup_light.sources[size_t(2 + 2 * i)]), s.footprint);
      }
    }
    for (int i = 0; i < sources; ++i) unoccluded = unoccluded + glossy_source[i] * f.light.z;
    // Without a V coefficient and with every root's mean 1, O is 0 everywhere.
    bool any = false;
    for (int i = 0; i < tx.count; ++i) any = any || v_head(vc[i]) != kEnd;
    for (uint32_t r = 0; r < 20u && !any; ++r) {
      any = std::abs(1.0f - v_root(r) * bt.roots[r].inv_sqrt_area) > TRILLIUM_OCCLUSION_EPSILON;
    }
    if (!any) return unoccluded;
  }
  TableBlend tb;
  if (table) tb = table_blend(k, s.rotation);
  vec3 root_lm[20];
  SourceLeaves src;
  if (!table) {
    root_light_means(k.lookup_light, s.rotation, root_lm);
    src = locate_sources(k.lookup_light, s.rotation);
  }
  vec3 sum(0.0f);
  for (uint32_t r = 0; r < 20u; ++r) {
    const float g = v_root(r);
    const vec3 h = rho_root(r);
    const float inv = bt.roots[r].inv_sqrt_area;
    if (table) {
      sum = sum + table_value(k, tb, 3u * r) * (occluded(g * inv) * h);
    } else {
      const vec4 ca = bt.roots[r].centre_area;
      sum = sum + root_lm[r] * (ca.w * occluded(g * inv) * (h * inv));
    }
  }
  // Each source leaf starts from V's and rho's root means (the traversal adds their detail).
  for (int u = 0; u < src.count; ++u) {
    const float inv = bt.roots[src.root[u]].inv_sqrt_area;
    src.v[u] = v_root(src.root[u]) * inv;
    src.h[u] = rho_root(src.root[u]) * inv;
  }
  StackEntry st[TRILLIUM_TRAVERSAL_STACK];
  int top = 0;
  const uint32_t root_span = bt.info.wavelet_root_span;
  // Lookup mode only: its L there is the split's remainder, whose contrast the split caps (the
  // sources, evaluated at their leaves, hold the rest). A table's L keeps a sun's peak, whose
  // covariance with the cosine inside a triangle is not small (sphere-sun: -1.8 dB).
  const uint32_t mean_spans = table ? 0u : mean_product_spans(bt.info.level);
  for (;;) {
    uint32_t id = kEnd;
    for (int i = 0; i < tx.count; ++i) id = std::min(id, v_head(vc[i]));
    for (int j = 0; j < rb.count; ++j) {
      if (rc[j].pos < rc[j].end) id = std::min(id, k.words[f.words_a.x + rc[j].pos]);
    }
    if (id == kEnd) break;
    vec3 G(0.0f);
    bool v_listed = false;
    for (int i = 0; i < tx.count; ++i) {
      vec3 c;
      if (v_take(V, vc[i], id, vs[i].y, c)) {
        G = G + c * tx.weight[i];
        v_listed = true;
      }
    }
    vec3 H0(0.0f), H1(0.0f), H2(0.0f);
    for (int j = 0; j < rb.count; ++j) {
      if (rc[j].pos >= rc[j].end || k.words[f.words_a.x + rc[j].pos] != id) continue;
      const uint32_t c = rc[j].coeffs + 3u * (rc[j].pos - rc[j].first);
      H0 = H0 + rc[j].weight * bits_float(k.words[c]);
      H1 = H1 + rc[j].weight * bits_float(k.words[c + 1u]);
      H2 = H2 + rc[j].weight * bits_float(k.words[c + 2u]);
      rc[j].pos += 1u;
    }
    while (top > 0 && !(id - st[top - 1].id < 4u * st[top - 1].span + 1u)) --top;
    float gm;
    vec3 hm;
    if (top == 0) {
      const uint32_t r = id / root_span;
      const float inv = bt.roots[r].inv_sqrt_area;
      gm = v_root(r) * inv;
      hm = rho_root(r) * inv;
    } else {
      const StackEntry& a = st[top - 1];
      const uint32_t c = (id - a.id - 1u) / a.span;
      const vec4 p = bt.nodes[a.id].psi[c];
      gm = a.gm + a.g.x * p.x + a.g.y * p.y + a.g.z * p.z;
      hm = a.hm + a.h0 * p.x + a.h1 * p.y + a.h2 * p.z;
    }
    const gpu::TrilliumHaarNode& node = bt.nodes[id];
    const uint32_t span = node.child_span;
    if (occlusion && !v_listed &&
        (std::abs(1.0f - gm) <= TRILLIUM_OCCLUSION_EPSILON || span < mean_spans)) {
      // Unless V has a coefficient below, O is gm over the subtree: with gm 0 it adds nothing,
      // and deep enough (TRILLIUM_MEAN_PRODUCT_DEPTH) it adds O L rho from the means alone.
      const uint32_t last = id + 4u * span;
      bool below = false;
      for (int i = 0; i < tx.count; ++i) below = below || v_head(vc[i]) <= last;
      if (!below) {
        for (int j = 0; j < rb.count; ++j) {
          while (rc[j].pos < rc[j].end && k.words[f.words_a.x + rc[j].pos] <= last) rc[j].pos += 1u;
        }
        continue;
      }
    }
    vec3 F0, F1, F2, lm(0.0f);
    // L's mean on the node: the root's, or the nearest listed ancestor's child mean, then down
    // through the unlisted nodes between (table: with their coefficients; lookup: each a
    // mass-conserving split of its mean).
    uint32_t at;
    if (top == 0) {
      const uint32_t r = id / root_span;
      at = r * root_span;
      lm = table ? table_value(k, tb, 3u * r) * bt.roots[r].inv_sqrt_area : root_lm[r];
    } else {
      const StackEntry& a = st[top - 1];
      const uint32_t c = (id - a.id - 1u) / a.span;
      const vec4 p = bt.nodes[a.id].psi[c];
      lm = a.lm + a.f0 * p.x + a.f1 * p.y + a.f2 * p.z;
      at = a.id + 1u + c * a.span;
    }
    if (table) {
      table_coeffs(k, tb, id, F0, F1, F2);
      while (at != id) {
        const uint32_t ns = bt.nodes[at].child_span;
        const uint32_t c = (id - at - 1u) / ns;
        vec3 a0, a1, a2;
        table_coeffs(k, tb, at, a0, a1, a2);
        const vec4 p = bt.nodes[at].psi[c];
        lm = lm + a0 * p.x + a1 * p.y + a2 * p.z;
        at = at + 1u + c * ns;
      }
    } else {
      while (at != id) {
        const uint32_t ns = bt.nodes[at].child_span;
        const uint32_t c = (id - at - 1u) / ns;
        lm = node_light(k.lookup_light, s.rotation, at, lm, c).picked;
        at = at + 1u + c * ns;
      }
      const NodeLight nl = node_light(k.lookup_light, s.rotation, id, lm, 0u);
      F0 = nl.f0;
      F1 = nl.f1;
      F2 = nl.f2;
      // The sources' leaves below this node take its V and rho detail on their child.
      for (int u = 0; u < src.count; ++u) {
        const uint32_t rel = src.node[u] - id;
        if (!(rel < 4u * span + 1u)) continue;
        const uint32_t c = rel == 0u ? src.child[u] : (rel - 1u) / span;
        const vec4 p = node.psi[c];
        src.v[u] = src.v[u] + (G.x * p.x + G.y * p.y + G.z * p.z);
        src.h[u] = src.h[u] + H0 * p.x + H1 * p.y + H2 * p.z;
      }
    }
    sum = sum + node_term(node, F0, F1, F2, lm, occlusion ? -G : G, occluded(gm), H0, H1, H2, hm);
    if (top < TRILLIUM_TRAVERSAL_STACK) {
      StackEntry& e = st[top++];
      e.id = id;
      e.span = span;
      e.g = G;
      e.gm = gm;
      e.h0 = H0, e.h1 = H1, e.h2 = H2, e.hm = hm;
      e.f0 = F0, e.f1 = F1, e.f2 = F2, e.lm = lm;
    }
  }
  // A source is a point: rho is exact there in occlusion form (the Lambert cosine that E(n) used,
  // and each other lobe at its own direction, as U used them), else rho's leaf mean.
  vec3 exact[TRILLIUM_MAX_LIGHT_SOURCES];
  for (int u = 0; u < src.count; ++u) exact[u] = rb.lambert_weight * src.lambert[u];
  if (!table) {
    for (int i = 0; i < sources; ++i) exact[src.leaf[i]] = exact[src.leaf[i]] + glossy_source[i];
  }
  for (int u = 0; u < src.count; ++u) {
    const vec3 received = occlusion ? exact[u] : src.power[u] * src.h[u];
    sum = sum + received * occluded(src.v[u]);
  }
  return occlusion ? unoccluded - sum : sum;
}

vec3 shade_paper(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                 const RhoBlend& rb) {
  const gpu::RenderFrame& f = *k.frame;
  const uint32_t atlases = f.words_a.y;
  const uint32_t leaves = 20u << (2u * f.budget.z);
  const uint32_t v_base = k.paper[s.atlas];
  const uint32_t rho_base = k.paper[atlases];
  const uint32_t inv_base = k.paper[atlases + 1u];
  const TableBlend tb = table_blend(k, s.rotation);
  vec3 sum(0.0f);
  for (uint32_t t = 0; t < leaves; ++t) {
    float v = 0.0f;
    for (int i = 0; i < tx.count; ++i) {
      const vec2 pair = glm::unpackHalf2x16(k.paper[v_base + tx.item[i] * (leaves / 2u) + t / 2u]);
      v = v + ((t & 1u) == 0u ? pair.x : pair.y) * tx.weight[i];
    }
    vec3 h(0.0f);
    for (int j = 0; j < rb.count; ++j)
      h = h + rb.weight[j] * bits_float(k.paper[rho_base + rb.item[j] * leaves + t]);
    const vec3 l = table_value(k, tb, 3u * t);
    sum = sum + l * (v * h * bits_float(k.paper[inv_base + t]));
  }
  return sum;
}

glm::vec4 shade_sample(const KernelData& k, uint32_t id, uint32_t x, uint32_t y_down) {
  const gpu::RenderFrame& f = *k.frame;
  const float n = float(f.target.x);
  const vec3 dir = camera_ray(f, (float(x) + 0.5f) / n, (float(y_down) + 0.5f) / n);
  if (id == 0u) {
    if (f.mode.w == 0u || !k.environment) return vec4(0.0f);
    const vec3 r0 = vec3(f.env_rotation0), r1 = vec3(f.env_rotation1), r2 = vec3(f.env_rotation2);
    const vec3 m = r0 * dir.x + r1 * dir.y + r2 * dir.z;
    const vec2 uv = conventions::octahedral_uv(m);
    const int size = k.environment->size(0);
    const int i = std::clamp(int(uv.x * float(size)), 0, size - 1);
    const int j = std::clamp(int(uv.y * float(size)), 0, size - 1);
    return vec4(k.environment->level(0)[size_t(j) * size_t(size) + size_t(i)] * f.light.y, 0.0f);
  }
  SurfaceSample s = surface_sample(k, id - 1u, dir);
  const vec3 dx = camera_ray(f, (float(x) + 1.5f) / n, (float(y_down) + 0.5f) / n);
  const vec3 dy = camera_ray(f, (float(x) + 0.5f) / n, (float(y_down) + 1.5f) / n);
  // A weight texture over the material's texcoords is filtered over the sample's footprint.
  const uint32_t weights = k.records[f.records_a.y + s.material].z;
  if (weights != kNone && k.records[f.records_b.y + 2u * weights + 1u].x != 0u)
    s.uv0_gradient = uv0_gradient(k, id - 1u, s.uv0, dx, dy);
  const TexelBlend tx = texel_blend(k, s);
  const RhoBlend rb = rho_blend(k, s);
  // Only the wavelet modes' analytic glossy lobes read the footprint: three plane solves a
  // sample, so the paper mode and Lambert-only samples skip them.
  if (f.mode.x != TRILLIUM_MODE_PAPER && rb.glossy > 0)
    s.footprint = footprint_covariance(k, id - 1u, glm::mat3(s.t, s.b, s.n), dir, dx, dy);
  const vec3 b =
      f.mode.x == TRILLIUM_MODE_PAPER ? shade_paper(k, s, tx, rb) : shade_wavelet(k, s, tx, rb);
  return vec4(b * f.light.x, 1.0f);
}

}  // namespace trillium::cpu
