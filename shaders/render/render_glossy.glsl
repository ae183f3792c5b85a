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

// Heitz 2018, the part that depends on the view only (glossy.cpp VisibleNormals).
struct TrilliumVisibleNormals {
  float alpha, s;
  vec3 v, t1, t2;
};

TrilliumVisibleNormals trillium_visible_normals(float alpha, vec3 wo) {
  TrilliumVisibleNormals f;
  f.alpha = alpha;
  f.v = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  float len2 = f.v.x * f.v.x + f.v.y * f.v.y;
  f.t1 = len2 > 0.0 ? vec3(-f.v.y, f.v.x, 0.0) / sqrt(len2) : vec3(1.0, 0.0, 0.0);
  f.t2 = cross(f.v, f.t1);
  f.s = 0.5 * (1.0 + f.v.z);
  return f;
}

vec3 trillium_visible_normal(TrilliumVisibleNormals f, vec2 u) {
  float r = sqrt(u.x), phi = 2.0 * TRILLIUM_GLOSSY_PI * u.y;
  float p1 = r * cos(phi);
  float p2 = (1.0 - f.s) * sqrt(max(0.0, 1.0 - p1 * p1)) + f.s * (r * sin(phi));
  vec3 nh = p1 * f.t1 + p2 * f.t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * f.v;
  return normalize(vec3(f.alpha * nh.x, f.alpha * nh.y, max(0.0, nh.z)));
}

// The GGX of slope covariance a2 I + c, c = (xx, xy, yy) (glossy.h ggx_distribution), as
// glossy.cpp's Distribution: S's entries, 1 / det S and 1 / (pi sqrt det S).
struct TrilliumDistribution {
  float sxx, sxy, syy, inv_det, norm;
};

TrilliumDistribution trillium_distribution(float a2, vec3 c) {
  TrilliumDistribution d;
  d.sxx = a2 + c.x;
  d.sxy = c.y;
  d.syy = a2 + c.z;
  float det = d.sxx * d.syy - d.sxy * d.sxy;
  d.inv_det = 1.0 / det;
  d.norm = 1.0 / (TRILLIUM_GLOSSY_PI * sqrt(det));
  return d;
}

float trillium_distribution_at(TrilliumDistribution d, vec3 h) {
  if (h.z <= 0.0) return 0.0;
  float q = (d.syy * h.x * h.x - 2.0 * d.sxy * h.x * h.y + d.sxx * h.y * h.y) * d.inv_det;
  float k = q + h.z * h.z;
  return d.norm / (k * k);
}

// A lobe's terms at one view, spread and footprint (glossy.cpp LobeTerms).
struct TrilliumLobeTerms {
  bool specular;
  TrilliumDistribution d;
  float masking, go;
};

vec3 trillium_lobe_view(vec3 view) {
  vec3 w = view / sqrt(dot(view, view));
  if (w.z < TRILLIUM_MIN_VIEW_COS) {
    float r = sqrt(w.x * w.x + w.y * w.y);
    float s = r > 0.0 ? sqrt(1.0 - TRILLIUM_MIN_VIEW_COS * TRILLIUM_MIN_VIEW_COS) / r : 0.0;
    w = r > 0.0 ? vec3(w.x * s, w.y * s, TRILLIUM_MIN_VIEW_COS) : vec3(0.0, 0.0, 1.0);
  }
  return w;
}

TrilliumLobeTerms trillium_lobe_terms(TrilliumLobeShape p, vec3 wo, float spread, vec3 footprint) {
  TrilliumLobeTerms t;
  t.specular = p.c0 != 0.0 || p.c1 != 0.0;
  float a2 = p.alpha * p.alpha;
  t.d = trillium_distribution(a2 + spread, footprint);
  t.masking = a2 + 0.5 * (footprint.x + footprint.z);
  t.go = sqrt(wo.z * wo.z + t.masking * (wo.x * wo.x + wo.y * wo.y));
  return t;
}

float trillium_lobe_value_at(TrilliumLobeShape p, TrilliumLobeTerms t, vec3 wo, vec3 wi, vec3 h) {
  if (wi.z <= 0.0) return 0.0;
  float c = 1.0 - min(1.0, abs(dot(wo, h)));
  float c2 = c * c;
  float fs = c2 * c2 * c;
  float f = p.lambert * TRILLIUM_INV_PI + p.diffuse * (0.96 - 0.96 * fs) * TRILLIUM_INV_PI;
  if (t.specular) {
    float gi = sqrt(wi.z * wi.z + t.masking * (wi.x * wi.x + wi.y * wi.y));
    float vis = 0.5 / (wi.z * t.go + wo.z * gi);
    f += trillium_distribution_at(t.d, h) * vis * (p.c0 + p.c1 * fs);
  }
  return f * wi.z;
}

float trillium_lobe_value(TrilliumLobeShape p, vec3 wo, vec3 wi, float spread, vec3 footprint) {
  if (wi.z <= 0.0) return 0.0;
  return trillium_lobe_value_at(p, trillium_lobe_terms(p, wo, spread, footprint), wo, wi,
                                trillium_half_vector(wo, wi));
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
  // What depends on the view only, once for the lattice (glossy.cpp).
  TrilliumVisibleNormals normals = trillium_visible_normals(sqrt(a2), wo);
  TrilliumLobeTerms terms = trillium_lobe_terms(p, wo, 0.0, footprint);
  float ggx_share = q < 1.0 ? (1.0 - q) * trillium_ggx_g1(a2, wo) / (4.0 * wo.z) : 0.0;
  vec3 r = vec3(0.0);
  for (int i = 0; i < n; ++i) {
    vec3 wi, h;
    if (i < cosine) {
      wi = trillium_cosine_direction(trillium_lattice(i, cosine));
      h = trillium_half_vector(wo, wi);
    } else {
      h = trillium_visible_normal(normals, trillium_lattice(i - cosine, n - cosine));
      wi = 2.0 * dot(wo, h) * h - wo;
    }
    if (wi.z <= 0.0 || dot(wi, horizon) <= 0.0) continue;
    float pdf = q * wi.z / TRILLIUM_GLOSSY_PI +
                (dot(wo, h) > 0.0 ? ggx_share * trillium_ggx_d(a2, h) : 0.0);
    if (!(pdf > 0.0)) continue;
    vec3 m = rotation[0] * wi.x + rotation[1] * wi.y + rotation[2] * wi.z;
    float lod = trillium_octa_lod(u_remainder, 1.0 / (float(n) * pdf)) + TRILLIUM_GLOSSY_LOD_BIAS;
    vec2 uv = trillium_octa_uv_of_unit(m);
    vec3 light = above ? trillium_octa_trilinear(u_remainder_above, uv, lod)
                       : trillium_octa_trilinear(u_remainder, uv, lod);
    r = r + light * (trillium_lobe_value_at(p, terms, wo, wi, h) / pdf);
  }
  return r / float(n);
}

#endif  // TRILLIUM_RENDER_GLOSSY_GLSL
