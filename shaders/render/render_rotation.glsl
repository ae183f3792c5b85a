// The rotation-grid lookup of a lighting table (runtime/scene/rotation_lookup.cpp, mirrored
// line by line): euler-zyz trilinear over the Euler cell, hopf-icosa barycentric over the
// axis' geodesic triangle times linear in each corner's twist; nearest = the candidate with the
// largest trace(R_s^T R). Tables: the light records (render_layout.h), offsets in frame.hopf.
#ifndef TRILLIUM_RENDER_ROTATION_GLSL
#define TRILLIUM_RENDER_ROTATION_GLSL

#include "basis_numbering.glsl"

#ifndef TRILLIUM_RENDER_GRID
#define TRILLIUM_RENDER_GRID TRILLIUM_GRID_HOPF_ICOSA
#endif
#include "render_math.glsl"
#include "render_scene.glsl"

struct TrilliumRotationBlend {
  int count;
  uint sample_[TRILLIUM_MAX_ROTATION_SAMPLES];
  float weight[TRILLIUM_MAX_ROTATION_SAMPLES];
};

const float TRILLIUM_TWO_PI = 6.28318530717958647692;
const float TRILLIUM_PI = 3.14159265358979323846;

void trillium_periodic_split(float a, uint n, out uint i0, out uint i1, out float f) {
  a = a - TRILLIUM_TWO_PI * floor(a / TRILLIUM_TWO_PI);
  float x = a / TRILLIUM_TWO_PI * float(n);
  float fl = floor(x);
  i0 = uint(fl) % n;
  i1 = (i0 + 1u) % n;
  f = x - fl;
}

void trillium_euler_interpolate(mat3 r, out TrilliumRotationBlend w) {
  uvec3 dims = uvec3(frame.table.dim0, frame.table.dim1, frame.table.dim2);
  float cb = clamp(r[2][2], -1.0, 1.0);
  float sb = sqrt(r[2][0] * r[2][0] + r[2][1] * r[2][1]);
  float b = trillium_atan2(sb, cb);
  float a, g;
  if (sb < 1e-6) {
    a = cb > 0.0 ? trillium_atan2(r[0][1], r[0][0]) : trillium_atan2(-r[0][1], -r[0][0]);
    g = 0.0;
  } else {
    a = trillium_atan2(r[2][1], r[2][0]);
    g = trillium_atan2(r[1][2], -r[0][2]);
  }
  uint a0, a1, g0, g1;
  float fa, fg;
  trillium_periodic_split(a, dims.x, a0, a1, fa);
  trillium_periodic_split(g, dims.z, g0, g1, fg);
  float x = b / TRILLIUM_PI * float(dims.y - 1u);
  uint b0 = min(uint(max(x, 0.0)), dims.y - 2u);
  uint b1 = b0 + 1u;
  float fb = clamp(x - float(b0), 0.0, 1.0);
  uint ai[2] = uint[2](a0, a1);
  uint bi[2] = uint[2](b0, b1);
  uint gi[2] = uint[2](g0, g1);
  float aw[2] = float[2](1.0 - fa, fa);
  float bw[2] = float[2](1.0 - fb, fb);
  float gw[2] = float[2](1.0 - fg, fg);
  w.count = 0;
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      for (int s = 0; s < 2; ++s) {
        w.sample_[w.count] = (ai[p] * dims.y + bi[q]) * dims.z + gi[s];
        w.weight[w.count] = aw[p] * bw[q] * gw[s];
        w.count += 1;
      }
    }
  }
}

float trillium_side(vec4 n, vec3 d) { return d.x * n.x + d.y * n.y + d.z * n.z; }

uint trillium_hopf_locate(vec3 d) {
  int depth = int(frame.table.dim0);
  uint root_edges = frame.hopf.root_edges, inner = frame.hopf.inner;
  int root = -1, best_root = 0;
  float best = -3.402823466e+38;
  for (int r = 0; r < 20; ++r) {
    uint e = root_edges + 3u * uint(r);
    float m = min(trillium_side(light_records[e], d),
                  min(trillium_side(light_records[e + 1u], d), trillium_side(light_records[e + 2u], d)));
    if (m >= 0.0) {
      root = r;
      break;
    }
    if (m > best) {
      best = m;
      best_root = r;
    }
  }
  if (root < 0) root = best_root;
  int wd = depth > 0 ? depth - 1 : 0;  // wavelet numbering: the tree of depth D - 1
  uint wavelet = depth > 0 ? uint(root) * trillium_subtree_size(wd, 0) : 0u;
  uint leaf = uint(root);
  for (int lv = 0; lv < depth; ++lv) {
    uint n = inner + 3u * wavelet;
    uint k = 3u;
    if (trillium_side(light_records[n], d) < 0.0) {
      k = 0u;
    } else if (trillium_side(light_records[n + 1u], d) < 0.0) {
      k = 1u;
    } else if (trillium_side(light_records[n + 2u], d) < 0.0) {
      k = 2u;
    }
    leaf = leaf * 4u + k;
    if (lv + 1 < depth) wavelet = trillium_child_id(wd, wavelet, lv, int(k));
  }
  return leaf;
}

void trillium_hopf_interpolate(mat3 r, out TrilliumRotationBlend w) {
  vec3 axis = r[2];
  uint leaf = trillium_hopf_locate(axis);
  uvec4 lc = floatBitsToUint(light_records[frame.hopf.leaf_corners + leaf]);
  uint corner[3] = uint[3](lc.x, lc.y, lc.z);
  uint frames = frame.hopf.vertex_frames;
  vec3 c[3];
  for (int k = 0; k < 3; ++k) c[k] = light_records[frames + 3u * corner[k] + 2u].xyz;
  vec3 e1 = c[1] - c[0], e2 = c[2] - c[0];
  vec3 n = cross(e1, e2);
  vec3 p = axis * (dot(n, c[0]) / dot(n, axis));
  float nn = dot(n, n);
  float bw[3];
  for (int k = 0; k < 3; ++k) {
    bw[k] = dot(cross(c[(k + 1) % 3] - p, c[(k + 2) % 3] - p), n) / nn;
    bw[k] = max(0.0, bw[k]);
  }
  float sum = bw[0] + bw[1] + bw[2];
  uint m = frame.table.dim1;
  w.count = 0;
  for (int k = 0; k < 3; ++k) {
    uint f0 = frames + 3u * corner[k];
    vec3 tv = light_records[f0].xyz, bv = light_records[f0 + 1u].xyz;
    float psi = trillium_atan2(dot(bv, r[0]), dot(tv, r[0]));
    uint k0, k1;
    float f;
    trillium_periodic_split(psi, m, k0, k1, f);
    float base = sum > 0.0 ? bw[k] / sum : (k == 0 ? 1.0 : 0.0);
    w.sample_[w.count] = corner[k] * m + k0;
    w.weight[w.count] = base * (1.0 - f);
    w.count += 1;
    w.sample_[w.count] = corner[k] * m + k1;
    w.weight[w.count] = base * f;
    w.count += 1;
  }
}

// TRILLIUM_RENDER_GRID (the table's grid kind) selects the lookup at compile time, so each
// program carries one grid's code.
void trillium_rotation_lookup(mat3 r, bool interpolate, out TrilliumRotationBlend w) {
  TrilliumRotationBlend all;
#if TRILLIUM_RENDER_GRID == TRILLIUM_GRID_EULER_ZYZ
  trillium_euler_interpolate(r, all);
#else
  trillium_hopf_interpolate(r, all);
#endif
  if (interpolate) {
    w = all;
    return;
  }
  float best = -3.402823466e+38;
  w.count = 1;
  w.sample_[0] = all.sample_[0];
  w.weight[0] = 1.0;
  for (int i = 0; i < all.count; ++i) {
    uint s = 3u * all.sample_[i];
    float trace = dot(light_records[s].xyz, r[0]) + dot(light_records[s + 1u].xyz, r[1]) +
                  dot(light_records[s + 2u].xyz, r[2]);
    if (trace > best) {
      best = trace;
      w.sample_[0] = all.sample_[i];
    }
  }
}

#endif  // TRILLIUM_RENDER_ROTATION_GLSL
