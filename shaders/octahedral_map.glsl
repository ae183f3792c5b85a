// The equal-area octahedral map (format/conventions/octahedral_map.h, the same formulas and
// orientation) and filtered lookups of a prefiltered RGB mip chain stored in a sampler2D (one
// texture, levels 0 .. mip_count - 1, texel (column i, row j) at texelFetch(ivec2(i, j))).
// Filtering is done here with texelFetch, not by the sampler, so that the CPU mirror
// (runtime/lighting/octahedral_sampler.h) computes the same values: bilinear within a level
// with the octahedral seam rules for neighbours across the square's edges, linear between
// levels (trilinear).
//
//   trillium_octa_uv(d), trillium_octa_uv_of_unit(d), trillium_octa_direction(uv),
//   trillium_octa_wrap(p, n)
//   trillium_octa_bilinear(env, level, uv)   texel centres at ((i + 0.5) / n, (j + 0.5) / n)
//   trillium_octa_trilinear(env, uv, lod)    lod clamped to [0, levels - 1]
//   trillium_octa_lod(env, solid_angle)      the level whose texels have that solid angle:
//                                            0.5 log2(omega N^2 / 4 pi), N the base size
//   trillium_octa_mean(env, d, solid_angle)  a filtered mean of L over a region of that solid
//                                            angle around d (the generic lookup form; the
//                                            renderer's taps are render_light.glsl's,
//                                            docs/design.md §4)
#ifndef TRILLIUM_OCTAHEDRAL_MAP_GLSL
#define TRILLIUM_OCTAHEDRAL_MAP_GLSL

// copysign(a, s), sign bit included (-0.0 counts as negative), as std::copysign.
float trillium_copysign(float a, float s) {
  return uintBitsToFloat((floatBitsToUint(a) & 0x7fffffffu) | (floatBitsToUint(s) & 0x80000000u));
}

// atan2(y, x) for y, x >= 0: the polynomial of octahedral_atan2_positive() in
// format/conventions/octahedral_map.h, so that GLSL and C++ agree whatever the driver's atan.
float trillium_atan2_positive(float y, float x) {
  if (x == 0.0 && y == 0.0) return 0.0;
  bool swap_ = y > x;
  float t = swap_ ? x / y : y / x;
  float t2 = t * t;
  float p = 2.766283462e-03;
  p = p * t2 + -1.573124900e-02;
  p = p * t2 + 4.213762283e-02;
  p = p * t2 + -7.456854731e-02;
  p = p * t2 + 1.061837077e-01;
  p = p * t2 + -1.419779807e-01;
  p = p * t2 + 1.999187171e-01;
  p = p * t2 + -3.333303630e-01;
  p = p * t2 + 1.000000000e+00;
  float a = t * p;
  return swap_ ? 1.57079632679489661923 - a : a;
}

vec2 trillium_octa_uv(vec3 dir) {
  float m = max(abs(dir.x), max(abs(dir.y), abs(dir.z)));
  float x0 = dir.x / m, y0 = dir.y / m, z0 = dir.z / m;
  float len = sqrt(x0 * x0 + y0 * y0 + z0 * z0);
  float x = x0 / len, y = y0 / len, z = z0 / len;
  float r = min(sqrt((x * x + z * z) / (1.0 + abs(y))), 1.0);
  float phi = trillium_atan2_positive(abs(z), abs(x));
  float b = r * (phi / 1.57079632679489661923);
  float a = r - b;
  if (y < 0.0) {
    float a0 = a;
    a = 1.0 - b;
    b = 1.0 - a0;
  }
  float s = trillium_copysign(a, x), t = trillium_copysign(b, z);
  return vec2((s + 1.0) * 0.5, (t + 1.0) * 0.5);
}

// trillium_octa_uv for a direction of unit length to float rounding, without the normalising
// passes (octahedral_uv_of_unit in format/conventions/octahedral_map.h).
vec2 trillium_octa_uv_of_unit(vec3 dir) {
  float r = min(sqrt((dir.x * dir.x + dir.z * dir.z) / (1.0 + abs(dir.y))), 1.0);
  float phi = trillium_atan2_positive(abs(dir.z), abs(dir.x));
  float b = r * (phi * 0.636619772367581343076);
  float a = r - b;
  if (dir.y < 0.0) {
    float a0 = a;
    a = 1.0 - b;
    b = 1.0 - a0;
  }
  float s = trillium_copysign(a, dir.x), t = trillium_copysign(b, dir.z);
  return vec2((s + 1.0) * 0.5, (t + 1.0) * 0.5);
}

vec3 trillium_octa_direction(vec2 uv) {
  float s = 2.0 * uv.x - 1.0, t = 2.0 * uv.y - 1.0;
  float a = abs(s), b = abs(t);
  float e = 1.0 - (a + b);
  float r = 1.0 - abs(e);
  float phi = r > 0.0 ? ((b - a) / r + 1.0) * 0.785398163397448309616 : 0.785398163397448309616;
  float y = trillium_copysign(1.0 - r * r, e);
  float rho = r * sqrt(max(2.0 - r * r, 0.0));
  return vec3(trillium_copysign(cos(phi) * rho, s), y, trillium_copysign(sin(phi) * rho, t));
}

ivec2 trillium_octa_wrap(ivec2 p, int n) {
  if (p.x < 0) {
    p.x = -1 - p.x;
    p.y = n - 1 - p.y;
  } else if (p.x >= n) {
    p.x = 2 * n - 1 - p.x;
    p.y = n - 1 - p.y;
  }
  if (p.y < 0) {
    p.y = -1 - p.y;
    p.x = n - 1 - p.x;
  } else if (p.y >= n) {
    p.y = 2 * n - 1 - p.y;
    p.x = n - 1 - p.x;
  }
  return p;
}

vec3 trillium_octa_bilinear(sampler2D env, int level, vec2 uv) {
  // The level's size from the base size: textureSize(env, level) with a level that differs
  // between invocations returns one invocation's answer for all on llvmpipe (Mesa 22.3).
  int n = max(textureSize(env, 0).x >> level, 1);
  vec2 x = clamp(uv, 0.0, 1.0) * float(n) - 0.5;
  vec2 f = floor(x);
  vec2 w = x - f;
  ivec2 p = ivec2(f);
  vec3 t00 = texelFetch(env, trillium_octa_wrap(p, n), level).rgb;
  vec3 t10 = texelFetch(env, trillium_octa_wrap(p + ivec2(1, 0), n), level).rgb;
  vec3 t01 = texelFetch(env, trillium_octa_wrap(p + ivec2(0, 1), n), level).rgb;
  vec3 t11 = texelFetch(env, trillium_octa_wrap(p + ivec2(1, 1), n), level).rgb;
  vec3 row0 = t00 * (1.0 - w.x) + t10 * w.x;
  vec3 row1 = t01 * (1.0 - w.x) + t11 * w.x;
  return row0 * (1.0 - w.y) + row1 * w.y;
}

vec3 trillium_octa_trilinear(sampler2D env, vec2 uv, float lod) {
  int levels = textureQueryLevels(env);
  float l = clamp(lod, 0.0, float(levels - 1));
  int m0 = int(floor(l));
  float t = l - float(m0);
  vec3 c0 = trillium_octa_bilinear(env, m0, uv);
  if (t == 0.0 || m0 + 1 >= levels) return c0;
  vec3 c1 = trillium_octa_bilinear(env, m0 + 1, uv);
  return c0 * (1.0 - t) + c1 * t;
}

float trillium_octa_lod(sampler2D env, float solid_angle) {
  float n = float(textureSize(env, 0).x);
  return 0.5 * log2(solid_angle * (n * n) / 12.5663706143591729539);
}

vec3 trillium_octa_mean(sampler2D env, vec3 dir, float solid_angle) {
  return trillium_octa_trilinear(env, trillium_octa_uv(dir), trillium_octa_lod(env, solid_angle));
}

#endif  // TRILLIUM_OCTAHEDRAL_MAP_GLSL
