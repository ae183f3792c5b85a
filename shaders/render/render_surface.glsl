// The surface a sample sees, the texels and lobe slices it blends: mirrored line by line by
// runtime/cpu/surface_kernel.cpp (runtime/cpu/shading_kernel.h gives the contract of a sample).
#ifndef TRILLIUM_RENDER_SURFACE_GLSL
#define TRILLIUM_RENDER_SURFACE_GLSL

#include "render_math.glsl"
#include "render_scene.glsl"

struct TrilliumSurface {
  uint primitive, material, atlas;
  vec3 t, b, n;
  vec3 view;
  vec2 atlas_uv;
  vec2 uv0;           // the material's texcoords (TEXCOORD_0)
  vec4 uv0_gradient;  // their change to the next samples (trillium_uv0_gradient)
  mat3 rotation;  // local -> map frame
  vec3 footprint;  // the normal's slope covariance over the footprint (trillium_footprint)
  // Where a normal map turned the frame (surface_kernel.h SurfaceSample): V's frame -> map
  // frame, the view whose sliced lobe peaks there where the turned lobe does, and V's normal in
  // the local frame.
  bool normal_mapped;
  mat3 visibility_rotation;
  vec3 visibility_view;
  vec3 visibility_normal;
  // The normal map, its tangent basis and V's frame (world), and the sample's ray.
  uint normal_map;
  mat3 tangents, visibility_frame;
  vec3 dir;
};

// A minified normal map's frames over the sample's footprint (surface_kernel.h FootprintFrames).
struct TrilliumFootprintFrames {
  int count;
  mat3 rotation[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
  vec3 view[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
  vec3 horizon[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
};

struct TrilliumTexels {
  int count;
  uint item[TRILLIUM_MAX_TEXELS];
  float weight[TRILLIUM_MAX_TEXELS];
};

struct TrilliumRho {
  int count;
  uint item[TRILLIUM_MAX_RHO_STREAMS];
  vec3 weight[TRILLIUM_MAX_RHO_STREAMS];
  // The occlusion form's exact side (render_glossy.glsl): the Lambert lobes' summed weight, and
  // the other lobes with their weights; `analytic` when every lobe is Lambert or has an
  // analytic form (render_layout.h lobe model records).
  bool analytic;
  vec3 lambert_weight;
  int glossy;
  uint glossy_lobe[TRILLIUM_MAX_RHO_STREAMS];
  vec3 glossy_weight[TRILLIUM_MAX_RHO_STREAMS];
};

vec3 trillium_camera_ray(float px, float py) {
  float sx = (2.0 * px / frame.image.z - 1.0) * frame.image.x;
  float sy = (1.0 - 2.0 * py / frame.image.w) * frame.image.y;
  vec3 d = frame.camera_forward.xyz + sx * frame.camera_right.xyz + sy * frame.camera_up.xyz;
  return trillium_unit(d);
}

// (w1, w2) on the triangle's plane, unclamped; ok false for a ray along the plane.
vec2 trillium_plane_barycentrics(uint tri, vec3 origin, vec3 dir, out bool ok) {
  uvec4 t = triangles[tri];
  vec3 p0 = vertices[t.x].position.xyz, p1 = vertices[t.y].position.xyz,
       p2 = vertices[t.z].position.xyz;
  vec3 e1 = p1 - p0, e2 = p2 - p0;
  vec3 pv = cross(dir, e2);
  float det = dot(e1, pv);
  ok = det != 0.0;
  if (!ok) return vec2(1.0 / 3.0);
  vec3 tv = origin - p0;
  vec3 qv = cross(tv, e1);
  return vec2(dot(tv, pv) / det, dot(dir, qv) / det);
}

vec3 trillium_hit_barycentrics(uint tri, vec3 origin, vec3 dir) {
  bool ok;
  vec2 h = trillium_plane_barycentrics(tri, origin, dir, ok);
  if (!ok) return vec3(1.0 / 3.0);
  float u = h.x, v = h.y;
  u = clamp(u, 0.0, 1.0);
  v = clamp(v, 0.0, 1.0);
  if (u + v > 1.0) {
    float s = u + v;
    u = u / s;
    v = v / s;
  }
  return vec3(1.0 - u - v, u, v);
}

vec3 trillium_rgb8(uint w) {
  return vec3(float(w & 255u) / 255.0, float((w >> 8u) & 255u) / 255.0,
              float((w >> 16u) & 255u) / 255.0);
}

int trillium_wrap(int i, int n) { return ((i % n) + n) % n; }

vec3 trillium_normal_texel(NormalMapRecord rec, vec2 uv) {
  int w = int(rec.width), h = int(rec.height);
  float x = uv.x * float(w) - 0.5, y = uv.y * float(h) - 0.5;
  float fx0 = floor(x), fy0 = floor(y);
  float fx = x - fx0, fy = y - fy0;
  int i0 = trillium_wrap(int(fx0), w), i1 = trillium_wrap(int(fx0) + 1, w);
  int j0 = trillium_wrap(int(fy0), h), j1 = trillium_wrap(int(fy0) + 1, h);
  vec3 t00 = trillium_rgb8(words[rec.texels + uint(j0 * w + i0)]);
  vec3 t10 = trillium_rgb8(words[rec.texels + uint(j0 * w + i1)]);
  vec3 t01 = trillium_rgb8(words[rec.texels + uint(j1 * w + i0)]);
  vec3 t11 = trillium_rgb8(words[rec.texels + uint(j1 * w + i1)]);
  vec3 row0 = t00 * (1.0 - fx) + t10 * fx;
  vec3 row1 = t01 * (1.0 - fx) + t11 * fx;
  return row0 * (1.0 - fy) + row1 * fy;
}

int trillium_atlas_texels(uint w, uint h, vec2 uv, bool bilinear, out ivec2 tx[4], out float tw[4]) {
  tx[1] = ivec2(0);
  tx[2] = ivec2(0);
  tx[3] = ivec2(0);
  tw[1] = 0.0;
  tw[2] = 0.0;
  tw[3] = 0.0;
  if (!bilinear) {
    tx[0] = ivec2(clamp(int(floor(uv.x * float(w))), 0, int(w) - 1),
                  clamp(int(floor(uv.y * float(h))), 0, int(h) - 1));
    tw[0] = 1.0;
    return 1;
  }
  float x = uv.x * float(w) - 0.5, y = uv.y * float(h) - 0.5;
  float fx0 = floor(x), fy0 = floor(y);
  float fx = x - fx0, fy = y - fy0;
  int i0 = int(fx0), j0 = int(fy0);
  int ia = clamp(i0, 0, int(w) - 1), ib = clamp(i0 + 1, 0, int(w) - 1);
  int ja = clamp(j0, 0, int(h) - 1), jb = clamp(j0 + 1, 0, int(h) - 1);
  tx[0] = ivec2(ia, ja);
  tw[0] = (1.0 - fx) * (1.0 - fy);
  tx[1] = ivec2(ib, ja);
  tw[1] = fx * (1.0 - fy);
  tx[2] = ivec2(ia, jb);
  tw[2] = (1.0 - fx) * fy;
  tx[3] = ivec2(ib, jb);
  tw[3] = fx * fy;
  return 4;
}

vec3 trillium_weight_texel(uint at) {
  vec2 rg = unpackHalf2x16(words[at]);
  vec2 ba = unpackHalf2x16(words[at + 1u]);
  return vec3(rg.x, rg.y, ba.x);
}

// Where a sample reads a weight texture, for every lobe at once (surface_kernel.h
// WeightFootprint): lobe q's texel at offset o is word base + q * lobe_stride + o.
struct TrilliumWeightBilinear {
  uint base, lobe_stride;
  uint row0, row1, column0, column1;
  float fx, fy;
};

struct TrilliumWeightFootprint {
  bool material;
  int texels;
  uint base, lobe_stride;
  uint texel[4];
  float texel_weight[4];
  int taps;
  float t;
  TrilliumWeightBilinear level0[TRILLIUM_WEIGHT_TAPS];
  TrilliumWeightBilinear level1[TRILLIUM_WEIGHT_TAPS];
};

TrilliumWeightBilinear trillium_weight_bilinear(uint base, int w, int h, vec2 uv) {
  float x = (uv.x - floor(uv.x)) * float(w) - 0.5;
  float y = (uv.y - floor(uv.y)) * float(h) - 0.5;
  float fx0 = floor(x), fy0 = floor(y);
  TrilliumWeightBilinear r;
  r.base = base;
  r.lobe_stride = 2u * uint(w * h);
  r.column0 = 2u * uint(trillium_wrap(int(fx0), w));
  r.column1 = 2u * uint(trillium_wrap(int(fx0) + 1, w));
  r.row0 = 2u * uint(trillium_wrap(int(fy0), h) * w);
  r.row1 = 2u * uint(trillium_wrap(int(fy0) + 1, h) * w);
  r.fx = x - fx0;
  r.fy = y - fy0;
  return r;
}

vec3 trillium_bilinear_value(TrilliumWeightBilinear r, uint lobe) {
  uint plane = r.base + lobe * r.lobe_stride;
  vec3 t00 = trillium_weight_texel(plane + r.row0 + r.column0),
       t10 = trillium_weight_texel(plane + r.row0 + r.column1);
  vec3 t01 = trillium_weight_texel(plane + r.row1 + r.column0),
       t11 = trillium_weight_texel(plane + r.row1 + r.column1);
  float fx = r.fx, fy = r.fy;
  return (t00 * (1.0 - fx) + t10 * fx) * (1.0 - fy) + (t01 * (1.0 - fx) + t11 * fx) * fy;
}

uint trillium_weight_level_base(WeightTextureRecord rec, uint l) {
  uint base = rec.texels;
  for (uint i = 0u; i < l; ++i)
    base += 2u * uint(max(1, int(rec.width >> i)) * max(1, int(rec.height >> i))) * rec.lobe_count;
  return base;
}

// The mean weight over the sample's footprint (surface_kernel.cpp material_footprint).
void trillium_material_footprint(WeightTextureRecord rec, uint levels, TrilliumSurface s,
                                 inout TrilliumWeightFootprint f) {
  vec2 size = vec2(float(rec.width), float(rec.height));
  vec2 ax = s.uv0_gradient.xy * size;
  vec2 ay = s.uv0_gradient.zw * size;
  if (dot(ay, ay) > dot(ax, ax)) {
    vec2 swap_ = ax;
    ax = ay;
    ay = swap_;
  }
  float major = sqrt(dot(ax, ax));
  float minor_from_area = major > 0.0 ? abs(ax.x * ay.y - ax.y * ay.x) / major : 0.0;
  int taps = clamp(int(ceil(major / max(minor_from_area, 1e-6))), 1, TRILLIUM_WEIGHT_TAPS);
  float minor = max(minor_from_area, major / float(taps));
  float lod = clamp(log2(max(minor, 1e-6)) + TRILLIUM_WEIGHT_LOD_BIAS, 0.0, float(levels - 1u));
  uint l0 = uint(lod), l1 = min(l0 + 1u, levels - 1u);
  f.material = true;
  f.taps = taps;
  f.t = lod - float(l0);
  vec2 step_ = ax / size / float(taps);
  uint base0 = trillium_weight_level_base(rec, l0), base1 = trillium_weight_level_base(rec, l1);
  int w0 = max(1, int(rec.width >> l0)), h0 = max(1, int(rec.height >> l0));
  int w1 = max(1, int(rec.width >> l1)), h1 = max(1, int(rec.height >> l1));
  for (int i = 0; i < taps; ++i) {
    vec2 uv = s.uv0 + step_ * (float(i) + 0.5 - 0.5 * float(taps));
    f.level0[i] = trillium_weight_bilinear(base0, w0, h0, uv);
    if (f.t > 0.0) f.level1[i] = trillium_weight_bilinear(base1, w1, h1, uv);
  }
}

TrilliumWeightFootprint trillium_weight_footprint(uint texture_, TrilliumSurface s) {
  uint at = frame.records_b.weight_textures + 2u * texture_;
  WeightTextureRecord rec = trillium_weight_texture_record(records[at]);
  WeightLevelsRecord levels = trillium_weight_levels_record(records[at + 1u]);
  TrilliumWeightFootprint f;
  f.material = false;
  f.texels = 0;
  f.taps = 0;
  f.t = 0.0;
  if (levels.material_coordinates != 0u) {
    trillium_material_footprint(rec, levels.levels, s, f);
    return f;
  }
  ivec2 tx[4];
  f.texels = trillium_atlas_texels(rec.width, rec.height, s.atlas_uv,
                                   frame.mode.texel_bilinear != 0u, tx, f.texel_weight);
  f.base = rec.texels;
  f.lobe_stride = 2u * rec.height * rec.width;
  for (int q = 0; q < 4; ++q) f.texel[q] = 2u * (uint(tx[q].y) * rec.width + uint(tx[q].x));
  return f;
}

vec3 trillium_weight_value(TrilliumWeightFootprint f, uint lobe) {
  vec3 sum = vec3(0.0);
  if (!f.material) {
    for (int q = 0; q < f.texels; ++q)
      sum = sum + trillium_weight_texel(f.base + lobe * f.lobe_stride + f.texel[q]) *
                      f.texel_weight[q];
    return sum;
  }
  for (int i = 0; i < f.taps; ++i) {
    vec3 tap = trillium_bilinear_value(f.level0[i], lobe) * (1.0 - f.t);
    if (f.t > 0.0) tap = tap + trillium_bilinear_value(f.level1[i], lobe) * f.t;
    sum = sum + tap;
  }
  return sum / float(f.taps);
}

vec2 trillium_hemi_oct_coords(vec3 w) {
  w.z = max(w.z, 0.0);
  float s = abs(w.x) + abs(w.y) + w.z;
  if (s == 0.0) return vec2(0.5);
  float x = w.x / s, y = w.y / s;
  return vec2(clamp((x - y + 1.0) / 2.0, 0.0, 1.0), clamp((x + y + 1.0) / 2.0, 0.0, 1.0));
}

// The rotation from the local frame (T, B, N, world) to the map frame (surface_kernel.cpp
// map_rotation).
mat3 trillium_map_rotation(vec3 T, vec3 B, vec3 N) {
  vec3 r0 = frame.env_rotation0.xyz, r1 = frame.env_rotation1.xyz, r2 = frame.env_rotation2.xyz;
  mat3 m;
  m[0] = r0 * T.x + r1 * T.y + r2 * T.z;
  m[1] = r0 * B.x + r1 * B.y + r2 * B.z;
  m[2] = r0 * N.x + r1 * N.y + r2 * N.z;
  return m;
}

// V's frame turned to the normal map's normal at uv (surface_kernel.cpp turn_frame).
bool trillium_turn_frame(TrilliumSurface s, vec2 uv, inout vec3 T, inout vec3 B, inout vec3 N) {
  NormalMapRecord rec =
      trillium_normal_map_record(records[frame.records_b.normal_maps + s.normal_map]);
  float scale = rec.scale;
  vec3 c8 = trillium_normal_texel(rec, uv);
  vec3 nts = vec3((2.0 * c8.x - 1.0) * scale, (2.0 * c8.y - 1.0) * scale, 2.0 * c8.z - 1.0);
  vec3 N0 = s.visibility_frame[2];
  vec3 np = trillium_unit(nts.x * s.tangents[0] + nts.y * s.tangents[1] + nts.z * N0);
  float cosang = dot(N0, np);
  if (!(cosang > -0.999)) return false;
  vec3 ax = cross(N0, np);
  float inv = 1.0 / (1.0 + cosang);
  vec3 T0 = s.visibility_frame[0], B0 = s.visibility_frame[1];
  T = T0 * cosang + cross(ax, T0) + ax * (dot(ax, T0) * inv);
  B = B0 * cosang + cross(ax, B0) + ax * (dot(ax, B0) * inv);
  N = np;
  return true;
}

TrilliumSurface trillium_surface(uint tri, vec3 dir) {
  TrilliumSurface s;
  uvec4 t = triangles[tri];
  vec3 w = trillium_hit_barycentrics(tri, frame.camera_position.xyz, dir);
  PrimitiveRecord prim = trillium_primitive_record(records[frame.records_a.primitives + t.w]);
  s.primitive = t.w;
  s.material = prim.material;
  s.atlas = prim.atlas;
  vec3 n = w.x * vertices[t.x].normal.xyz + w.y * vertices[t.y].normal.xyz +
           w.z * vertices[t.z].normal.xyz;
  vec3 tf = w.x * vertices[t.x].frame_tangent.xyz + w.y * vertices[t.y].frame_tangent.xyz +
            w.z * vertices[t.z].frame_tangent.xyz;
  vec4 uv = w.x * vertices[t.x].uv + w.y * vertices[t.y].uv + w.z * vertices[t.z].uv;
  s.atlas_uv = uv.xy;
  s.uv0 = uv.zw;
  s.uv0_gradient = vec4(0.0);
  vec3 N = trillium_unit(n);
  vec3 tt = tf - dot(tf, N) * N;
  float len = sqrt(dot(tt, tt));
  vec3 T = len > 1e-6 ? tt / len : trillium_any_perpendicular(N);
  vec3 B = cross(N, T);
  vec3 T0 = T, B0 = B, N0 = N;
  s.normal_mapped = false;
  s.normal_map = TRILLIUM_RENDER_NONE;
  s.tangents = mat3(1.0);
  s.visibility_frame = mat3(1.0);
  s.dir = vec3(0.0);
  const uint uv0_and_tangents = TRILLIUM_PRIMITIVE_HAS_UV0 | TRILLIUM_PRIMITIVE_HAS_TANGENTS;
  if (frame.target.normal_maps != 0u && prim.normal_map != TRILLIUM_RENDER_NONE &&
      (prim.flags & uv0_and_tangents) == uv0_and_tangents) {
    vec4 tg = w.x * vertices[t.x].tangent + w.y * vertices[t.y].tangent + w.z * vertices[t.z].tangent;
    vec3 tgx = tg.xyz - dot(tg.xyz, N) * N;
    float tl = sqrt(dot(tgx, tgx));
    if (tl > 1e-6) {
      vec3 Tg = tgx / tl;
      s.normal_map = prim.normal_map;
      s.tangents = mat3(Tg, (tg.w < 0.0 ? -1.0 : 1.0) * cross(N, Tg), N);
      s.visibility_frame = mat3(T0, B0, N0);
      s.normal_mapped = trillium_turn_frame(s, uv.zw, T, B, N);
    }
  }
  s.t = T;
  s.b = B;
  s.n = N;
  vec3 wo = -dir;
  s.view = vec3(dot(wo, T), dot(wo, B), dot(wo, N));
  s.rotation = trillium_map_rotation(T, B, N);
  s.footprint = vec3(0.0);
  s.visibility_normal = vec3(0.0, 0.0, 1.0);
  if (s.normal_mapped) {
    s.visibility_rotation = trillium_map_rotation(T0, B0, N0);
    // The turned lobe's mirror direction, in V's frame, and the view that mirrors to it there.
    vec3 r = (2.0 * dot(wo, N)) * N - wo;
    s.visibility_view = vec3(-dot(r, T0), -dot(r, B0), dot(r, N0));
    s.visibility_normal = vec3(dot(N0, T), dot(N0, B), dot(N0, N));
    s.dir = dir;
  } else {
    s.visibility_rotation = s.rotation;
    s.visibility_view = s.view;
  }
  return s;
}

// The material's texcoords at the next samples, less the sample's (shading_kernel.h
// uv0_gradient).
vec4 trillium_uv0_gradient(uint tri, vec2 uv0, vec3 dx, vec3 dy) {
  uvec4 t = triangles[tri];
  vec3 origin = frame.camera_position.xyz;
  vec4 ua = vertices[t.x].uv, ub = vertices[t.y].uv, uc = vertices[t.z].uv;
  vec3 rays[2] = vec3[2](dx, dy);
  vec2 d[2];
  for (int i = 0; i < 2; ++i) {
    bool ok;
    vec2 h = trillium_plane_barycentrics(tri, origin, rays[i], ok);
    if (!ok) return vec4(0.0);
    vec4 m = ua * (1.0 - h.x - h.y) + ub * h.x + uc * h.y;
    d[i] = m.zw - uv0;
  }
  return vec4(d[0], d[1]);
}

// The box filter's slope covariance (xx, xy, yy) in tbn's (t, b) spanned by the normal's
// changes ex and ey across one sample.
vec3 trillium_box_covariance(mat3 tbn, vec3 ex, vec3 ey) {
  vec2 a = vec2(dot(ex, tbn[0]), dot(ex, tbn[1]));
  vec2 b = vec2(dot(ey, tbn[0]), dot(ey, tbn[1]));
  return vec3(a.x * a.x + b.x * b.x, a.x * a.y + b.x * b.y, a.y * a.y + b.y * b.y) / 12.0;
}

// The unit interpolated normal of triangle tri where `ray` meets its plane; false for a ray
// along the plane or normals that cancel.
bool trillium_normal_on_plane(uint tri, vec3 origin, vec3 ray, out vec3 normal) {
  uvec4 t = triangles[tri];
  bool ok;
  vec2 h = trillium_plane_barycentrics(tri, origin, ray, ok);
  vec3 m = vertices[t.x].normal.xyz * (1.0 - h.x - h.y) + vertices[t.y].normal.xyz * h.x +
           vertices[t.z].normal.xyz * h.y;
  float len2 = dot(m, m);
  normal = vec3(0.0);
  if (!ok || !(len2 > 0.0)) return false;
  normal = m / sqrt(len2);
  return true;
}

// How the interpolated normal spreads over the sample's footprint, as the slope covariance
// (xx, xy, yy) in tbn's (t, b); next_ids: the ids of the samples across and down
// (runtime/cpu/surface_kernel.h footprint_covariance).
vec3 trillium_footprint(uint tri, mat3 tbn, vec3 dir, vec3 dx, vec3 dy, uvec2 next_ids) {
  vec3 origin = frame.camera_position.xyz;
  vec3 widest = vec3(0.5 * TRILLIUM_MAX_NORMAL_VARIANCE, 0.0, 0.5 * TRILLIUM_MAX_NORMAL_VARIANCE);
  vec3 rays[3] = vec3[3](dir, dx, dy);
  vec3 n[3];
  for (int i = 0; i < 3; ++i) {
    if (!trillium_normal_on_plane(tri, origin, rays[i], n[i])) return widest;
  }
  vec3 c = trillium_box_covariance(tbn, n[1] - n[0], n[2] - n[0]);
  // The next samples' own triangles, where they are others of the same primitive.
  vec3 hit[2] = vec3[2](n[1], n[2]);
  for (int i = 0; i < 2; ++i) {
    uint next = next_ids[i];
    if (next == 0u || next - 1u == tri || triangles[next - 1u].w != triangles[tri].w) continue;
    vec3 m;
    if (trillium_normal_on_plane(next - 1u, origin, rays[i + 1], m)) hit[i] = m;
  }
  vec3 seen = trillium_box_covariance(tbn, hit[0] - n[0], hit[1] - n[0]);
  if (seen.x + seen.z > c.x + c.z) c = seen;
  float trace = c.x + c.z;
  return trace > TRILLIUM_MAX_NORMAL_VARIANCE ? c * (TRILLIUM_MAX_NORMAL_VARIANCE / trace) : c;
}

TrilliumTexels trillium_texel_blend(TrilliumSurface s) {
  AtlasRecord rec = trillium_atlas_record(records[frame.records_b.atlases + s.atlas]);
  ivec2 tx[4];
  float tw[4];
  int n = trillium_atlas_texels(rec.width, rec.height, s.atlas_uv, frame.mode.texel_bilinear != 0u,
                                tx, tw);
  TrilliumTexels t;
  t.count = 0;
  for (int q = 0; q < TRILLIUM_MAX_TEXELS; ++q) {
    t.item[q] = 0u;
    t.weight[q] = 0.0;
  }
  for (int q = 0; q < n; ++q) {
    if (tw[q] == 0.0) continue;
    uint item = words[rec.item_map + uint(tx[q].y) * rec.width + uint(tx[q].x)];
    bool merged = false;
    for (int p = 0; p < t.count; ++p) {
      if (t.item[p] == item) {
        t.weight[p] = t.weight[p] + tw[q];
        merged = true;
      }
    }
    if (merged) continue;
    t.item[t.count] = item;
    t.weight[t.count] = tw[q];
    t.count += 1;
  }
  return t;
}

// theta_view / 90 degrees, in [0, 1]: where the view falls on a lobe's albedo samples.
float trillium_albedo_position(vec3 view) {
  float z = clamp(view.z / length(view), 0.0, 1.0);
  return acos(z) * (2.0 / 3.14159265);
}

// E(theta_view) / sum_j beta_j E_j for a lobe record with albedo samples, else 1
// (format/conventions/view_grid.h energy correction; runtime/cpu/surface_kernel.cpp).
// `position` is trillium_albedo_position(view).
float trillium_energy_correction(LobeRecord lobe, uint slice[4], float beta[4], float position) {
  uint m = lobe.albedo_samples;
  if (m < 2u) return 1.0;
  float blended = 0.0;
  for (int j = 0; j < 4; ++j) {
    blended = blended + beta[j] * uintBitsToFloat(words[lobe.energy_base + slice[j]]);
  }
  if (!(blended > 0.0)) return 1.0;
  uint at = lobe.energy_base + lobe.view_resolution * lobe.view_resolution;
  float t = position * float(m - 1u);
  uint i = min(uint(t), m - 2u);
  float f = clamp(t - float(i), 0.0, 1.0);
  float e = (1.0 - f) * uintBitsToFloat(words[at + i]) + f * uintBitsToFloat(words[at + i + 1u]);
  return e / blended;
}

// The lobes and weights of the sample, their slices read at `slice_view` and their energy at the
// sample's view (surface_kernel.h rho_blend).
TrilliumRho trillium_rho_blend_at(TrilliumSurface s, vec3 slice_view) {
  MaterialRecord mat = trillium_material_record(records[frame.records_a.materials + s.material]);
  // The view's place on the view grids and on the albedo samples: the same for every lobe.
  vec2 uv = trillium_hemi_oct_coords(slice_view);
  float position = trillium_albedo_position(s.view);
  TrilliumRho r;
  r.count = 0;
  r.analytic = true;
  r.lambert_weight = vec3(0.0);
  r.glossy = 0;
  TrilliumWeightFootprint footprint;
  if (mat.weight_texture != TRILLIUM_RENDER_NONE)
    footprint = trillium_weight_footprint(mat.weight_texture, s);
  for (uint q = 0u; q < mat.lobe_count; ++q) {
    MaterialLobeRecord ml =
        trillium_material_lobe_record(records[frame.records_a.material_lobes + mat.first_lobe + q]);
    vec3 w = mat.weight_texture == TRILLIUM_RENDER_NONE
                 ? ml.weight
                 : trillium_weight_value(footprint, q);
    if (w == vec3(0.0)) continue;
    LobeRecord lobe = trillium_lobe_record(records[frame.records_a.lobes + ml.lobe]);
    if (lobe.energy_base == TRILLIUM_LOBE_LAMBERT) {
      r.lambert_weight = r.lambert_weight + w;
    } else {
      r.analytic = r.analytic && frame.words_a.exact_lobes != 0u &&
                   trillium_lobe_model_known(records[frame.words_a.lobe_models + 2u * ml.lobe]);
      r.glossy_lobe[r.glossy] = ml.lobe;
      r.glossy_weight[r.glossy] = w;
      r.glossy += 1;
    }
    if (lobe.view_resolution == 1u) {
      r.item[r.count] = lobe.first_rho_item;
      r.weight[r.count] = w;
      r.count += 1;
      continue;
    }
    uint res = lobe.view_resolution;
    float x = uv.x * float(res - 1u), y = uv.y * float(res - 1u);
    uint i0 = min(uint(x), res - 2u);
    uint j0 = min(uint(y), res - 2u);
    float fx = clamp(x - float(i0), 0.0, 1.0), fy = clamp(y - float(j0), 0.0, 1.0);
    uint slice[4] = uint[4](j0 * res + i0, j0 * res + i0 + 1u, (j0 + 1u) * res + i0,
                            (j0 + 1u) * res + i0 + 1u);
    float beta[4] = float[4]((1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy);
    float c = trillium_energy_correction(lobe, slice, beta, position);
    for (int j = 0; j < 4; ++j) {
      if (beta[j] == 0.0) continue;
      r.item[r.count] = lobe.first_rho_item + slice[j];
      r.weight[r.count] = w * (beta[j] * c);
      r.count += 1;
    }
  }
  return r;
}

TrilliumRho trillium_rho_blend(TrilliumSurface s) {
  return trillium_rho_blend_at(s, s.view);
}

TrilliumFootprintFrames trillium_footprint_frames(TrilliumSurface s) {
  TrilliumFootprintFrames fr;
  fr.count = 0;
  if (!s.normal_mapped) return fr;
  vec2 gx = s.uv0_gradient.xy, gy = s.uv0_gradient.zw;
  vec2 axis = dot(gx, gx) >= dot(gy, gy) ? gx : gy;
  NormalMapRecord rec =
      trillium_normal_map_record(records[frame.records_b.normal_maps + s.normal_map]);
  float texels = sqrt(axis.x * axis.x * float(rec.width) * float(rec.width) +
                      axis.y * axis.y * float(rec.height) * float(rec.height));
  int n = clamp(int(ceil(texels / TRILLIUM_NORMAL_FOOTPRINT_TEXELS)), 1,
                TRILLIUM_NORMAL_FOOTPRINT_FRAMES);
  if (n < 2) return fr;
  vec3 wo = -s.dir;
  vec3 N0 = s.visibility_frame[2];
  for (int i = 0; i < n; ++i) {
    vec3 T = vec3(0.0), B = vec3(0.0), N = vec3(0.0);
    vec2 uv = s.uv0 + ((float(i) + 0.5) / float(n) - 0.5) * axis;
    if (!trillium_turn_frame(s, uv, T, B, N)) continue;
    int at = fr.count;
    fr.count += 1;
    fr.rotation[at] = trillium_map_rotation(T, B, N);
    fr.view[at] = vec3(dot(wo, T), dot(wo, B), dot(wo, N));
    fr.horizon[at] = vec3(dot(N0, T), dot(N0, B), dot(N0, N));
  }
  return fr;
}

#endif  // TRILLIUM_RENDER_SURFACE_GLSL
