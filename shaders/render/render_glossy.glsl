// The glossy occlusion form's exact side, mirrored line by line by runtime/cpu/glossy.cpp (see
// glossy.h for what it computes and why): a lobe's analytic form at the sample's own view, and
// what it receives from the unoccluded light (the sources exactly, the remainder by a fixed
// lobe-distributed lattice reading prefiltered mips). Needs render_irradiance.glsl's
// light_sources and u_remainder.
#ifndef TRILLIUM_RENDER_GLOSSY_GLSL
#define TRILLIUM_RENDER_GLOSSY_GLSL

#define TRILLIUM_GLOSSY_PI 3.14159265358979
#define TRILLIUM_GOLDEN_FRACTION 0.618033988749895

struct TrilliumLobeShape {
  bool known;
  float alpha, lambert, diffuse, c0, c1, cosine_fraction;
};

TrilliumLobeShape trillium_lobe_shape(uint lobe) {
  uvec4 a = records[frame.words_a.lobe_models + 2u * lobe];
  uvec4 b = records[frame.words_a.lobe_models + 2u * lobe + 1u];
  TrilliumLobeShape p;
  p.known = a.x != 0u;
  p.alpha = uintBitsToFloat(a.y);
  p.lambert = uintBitsToFloat(a.z);
  p.diffuse = uintBitsToFloat(a.w);
  p.c0 = uintBitsToFloat(b.x);
  p.c1 = uintBitsToFloat(b.y);
  p.cosine_fraction = uintBitsToFloat(b.z);
  return p;
}

float trillium_ggx_d(float a2, vec3 h) {
  if (h.z <= 0.0) return 0.0;
  float k = (h.x * h.x + h.y * h.y) + a2 * h.z * h.z;
  return a2 / (TRILLIUM_GLOSSY_PI * k * k);
}

// The GGX of slope covariance a2 I + c, c = (xx, xy, yy) (glossy.h ggx_distribution).
float trillium_ggx_distribution(float a2, vec3 c, vec3 h) {
  if (h.z <= 0.0) return 0.0;
  float sxx = a2 + c.x, sxy = c.y, syy = a2 + c.z;
  float det = sxx * syy - sxy * sxy;
  float q = (syy * h.x * h.x - 2.0 * sxy * h.x * h.y + sxx * h.y * h.y) / det;
  float k = q + h.z * h.z;
  return 1.0 / (TRILLIUM_GLOSSY_PI * sqrt(det) * k * k);
}

float trillium_ggx_vis(float a2, vec3 wo, vec3 wi) {
  float go = sqrt(wo.z * wo.z + a2 * (wo.x * wo.x + wo.y * wo.y));
  float gi = sqrt(wi.z * wi.z + a2 * (wi.x * wi.x + wi.y * wi.y));
  return 0.5 / (wi.z * go + wo.z * gi);
}

float trillium_ggx_g1(float a2, vec3 wo) {
  float t = a2 * (wo.x * wo.x + wo.y * wo.y) / (wo.z * wo.z);
  return 1.0 / (1.0 + 0.5 * t / (sqrt(1.0 + t) + 1.0));
}

vec3 trillium_half_vector(vec3 wo, vec3 wi) {
  vec3 s = wo + wi;
  float len = sqrt(dot(s, s));
  return len > 0.0 ? s / len : vec3(0.0, 0.0, 1.0);
}

vec2 trillium_lattice(int i, int n) {
  float y = float(i) * TRILLIUM_GOLDEN_FRACTION;
  return vec2((float(i) + 0.5) / float(n), y - floor(y));
}

vec3 trillium_cosine_direction(vec2 u) {
  float r = sqrt(u.x), phi = 2.0 * TRILLIUM_GLOSSY_PI * u.y;
  return vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u.x)));
}

vec3 trillium_visible_normal_direction(float alpha, vec3 wo, vec2 u) {
  vec3 v = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  float len2 = v.x * v.x + v.y * v.y;
  vec3 t1 = len2 > 0.0 ? vec3(-v.y, v.x, 0.0) / sqrt(len2) : vec3(1.0, 0.0, 0.0);
  vec3 t2 = cross(v, t1);
  float r = sqrt(u.x), phi = 2.0 * TRILLIUM_GLOSSY_PI * u.y;
  float p1 = r * cos(phi);
  float s = 0.5 * (1.0 + v.z);
  float p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * (r * sin(phi));
  vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * v;
  vec3 h = normalize(vec3(alpha * nh.x, alpha * nh.y, max(0.0, nh.z)));
  return 2.0 * dot(wo, h) * h - wo;
}

float trillium_mixture_pdf(float a2, float q, vec3 wo, vec3 wi) {
  if (wi.z <= 0.0) return 0.0;
  float pdf = q * wi.z / TRILLIUM_GLOSSY_PI;
  if (q < 1.0) {
    vec3 h = trillium_half_vector(wo, wi);
    if (dot(wo, h) > 0.0) {
      pdf += (1.0 - q) * trillium_ggx_g1(a2, wo) * trillium_ggx_d(a2, h) / (4.0 * wo.z);
    }
  }
  return pdf;
}

vec3 trillium_lobe_view(vec3 view) {
  vec3 w = view / sqrt(dot(view, view));
  if (w.z < TRILLIUM_MIN_VIEW_COS) {
    float r = sqrt(w.x * w.x + w.y * w.y);
    float s = r > 0.0 ? sqrt(1.0 - TRILLIUM_MIN_VIEW_COS * TRILLIUM_MIN_VIEW_COS) / r : 0.0;
    w = r > 0.0 ? vec3(w.x * s, w.y * s, TRILLIUM_MIN_VIEW_COS) : vec3(0.0, 0.0, 1.0);
  }
  return w;
}

float trillium_lobe_value(TrilliumLobeShape p, vec3 wo, vec3 wi, float spread, vec3 footprint) {
  if (wi.z <= 0.0) return 0.0;
  vec3 h = trillium_half_vector(wo, wi);
  float c = 1.0 - min(1.0, abs(dot(wo, h)));
  float c2 = c * c;
  float fs = c2 * c2 * c;
  float a2 = p.alpha * p.alpha;
  float f = p.lambert * TRILLIUM_INV_PI + p.diffuse * (0.96 - 0.96 * fs) * TRILLIUM_INV_PI;
  if (p.c0 != 0.0 || p.c1 != 0.0) {
    float masking = a2 + 0.5 * (footprint.x + footprint.z);
    f += trillium_ggx_distribution(a2 + spread, footprint, h) * trillium_ggx_vis(masking, wo, wi) *
         (p.c0 + p.c1 * fs);
  }
  return f * wi.z;
}

// `horizon`: V's normal in the local frame; nothing arrives from below its plane (glossy.h).
vec3 trillium_lobe_from_source(TrilliumLobeShape p, mat3 rotation, vec3 wo, vec4 d, vec3 power,
                               vec3 footprint, vec3 horizon) {
  vec3 wi = vec3(dot(rotation[0], d.xyz), dot(rotation[1], d.xyz), dot(rotation[2], d.xyz));
  if (dot(wi, horizon) <= 0.0) return vec3(0.0);
  return power * trillium_lobe_value(p, wo, wi, d.w, footprint);
}

// U's remainder part (the sources' terms the caller computes once per source).
vec3 trillium_lobe_remainder(mat3 rotation, TrilliumLobeShape p, vec3 wo, vec3 footprint,
                             vec3 horizon) {
  int n = TRILLIUM_GLOSSY_SAMPLES;
  int cosine = int(round(p.cosine_fraction * float(n)));
  float q = float(cosine) / float(n);
  float a2 = p.alpha * p.alpha + footprint.x + footprint.z;
  // Clipped at the map's horizon (a floor): the chain mirrored below it (glossy.cpp).
  float up = rotation[0].y * horizon.x + rotation[1].y * horizon.y + rotation[2].y * horizon.z;
  bool above = up >= TRILLIUM_HORIZON_ALIGNED;
  vec3 r = vec3(0.0);
  for (int i = 0; i < n; ++i) {
    vec3 wi = i < cosine ? trillium_cosine_direction(trillium_lattice(i, cosine))
                         : trillium_visible_normal_direction(
                               sqrt(a2), wo, trillium_lattice(i - cosine, n - cosine));
    float pdf = trillium_mixture_pdf(a2, q, wo, wi);
    if (!(pdf > 0.0) || dot(wi, horizon) <= 0.0) continue;
    vec3 m = rotation[0] * wi.x + rotation[1] * wi.y + rotation[2] * wi.z;
    float lod = trillium_octa_lod(u_remainder, 1.0 / (float(n) * pdf)) + TRILLIUM_GLOSSY_LOD_BIAS;
    vec2 uv = trillium_octa_uv(m);
    vec3 light = above ? trillium_octa_trilinear(u_remainder_above, uv, lod)
                       : trillium_octa_trilinear(u_remainder, uv, lod);
    r = r + light * (trillium_lobe_value(p, wo, wi, 0.0, footprint) / pdf);
  }
  return r / float(n);
}

#endif  // TRILLIUM_RENDER_GLOSSY_GLSL
