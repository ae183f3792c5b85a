// The lookup mode's lighting in a sample's local frame, mirrored line by line by
// runtime/cpu/light_tree.cpp (see light_tree.h for what it guarantees): the capped remainder's
// lookups refined mass-conservingly down the tree, and the compact sources located in the basis.
// Needs triple_product.glsl's basis buffers (TRILLIUM_TRIPLE_LOOKUP), g_trillium_rotation and
// render_irradiance.glsl's light_sources and u_remainder (render_triple.glsl includes them first).
#ifndef TRILLIUM_RENDER_LIGHT_GLSL
#define TRILLIUM_RENDER_LIGHT_GLSL

layout(std430, binding = TRILLIUM_BINDING_LOCATE) readonly restrict buffer TrilliumLocate {
  vec4 trillium_locate[];
};

// The flat surfaces' shared lights (light_tree.h pack_shared_lights has the layout).
layout(std430, binding = TRILLIUM_RENDER_BINDING_SHARED_LIGHT) readonly restrict buffer
    TrilliumSharedLight {
  vec4 trillium_shared_light[];
};

// The offset of the shared light at rotation r, or -1 (light_tree.h shared_light_at).
int trillium_shared_light_at(mat3 r) {
  int count = int(trillium_shared_light[0].x), stride = int(trillium_shared_light[0].y);
  for (int i = 0; i < count; ++i) {
    int at = 1 + i * stride;
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      vec3 d = abs(trillium_shared_light[at + c].xyz - r[c]);
      same = same && max(d.x, max(d.y, d.z)) <= TRILLIUM_SHARED_ROTATION_EPSILON;
    }
    if (same) return at;
  }
  return -1;
}

void trillium_shared_root_means(int at, out vec3 means[20]) {
  for (int r = 0; r < 20; ++r) means[r] = trillium_shared_light[at + 3 + r].xyz;
}

void trillium_shared_node_light(int at, uint w, uint pick, out vec3 f0, out vec3 f1, out vec3 f2,
                                out vec3 picked) {
  int node = at + TRILLIUM_SHARED_LIGHT_HEADER + TRILLIUM_SHARED_LIGHT_PER_WAVELET * int(w);
  picked = trillium_shared_light[node + int(pick)].xyz;
  f0 = trillium_shared_light[node + 4].xyz;
  f1 = trillium_shared_light[node + 5].xyz;
  f2 = trillium_shared_light[node + 6].xyz;
}

// One bilinear read of the mip level nearest to the triangle's lod (light_tree.h).
vec3 trillium_remainder_lookup(vec4 ca) {
  vec2 uv = trillium_octa_uv_of_unit(trillium_rotate(g_trillium_rotation, ca.xyz));
  float lod = clamp(trillium_octa_lod(u_remainder, ca.w) + TRILLIUM_TRIANGLE_LOD_BIAS, 0.0,
                    float(textureQueryLevels(u_remainder) - 1));
  return trillium_octa_bilinear(u_remainder, int(floor(lod + 0.5)), uv);
}

uint trillium_fine_light_span() {
  uint level = trillium_basis_info.level;
  uint rest = level >= TRILLIUM_FINE_LIGHT_DEPTH ? 2u * (level - TRILLIUM_FINE_LIGHT_DEPTH) : 0u;
  return max(1u, ((1u << rest) - 1u) / 3u);
}

vec3 trillium_fine_remainder(uint child_wavelet) {
  vec3 sum = vec3(0.0);
  float area = 0.0;
  for (uint g = 0u; g < 4u; ++g) {
    vec4 ga = trillium_lookup_nodes[child_wavelet].child[g];
    sum = sum + trillium_remainder_lookup(ga) * ga.w;
    area = area + ga.w;
  }
  return sum / area;
}

vec3 trillium_mass_scale(vec3 target, vec3 raw) {
  return vec3(raw.x > 0.0 ? target.x / raw.x : -1.0, raw.y > 0.0 ? target.y / raw.y : -1.0,
              raw.z > 0.0 ? target.z / raw.z : -1.0);
}

float trillium_scaled(float value, float scale, float even) {
  return scale >= 0.0 ? value * scale : even;
}

vec3 trillium_scaled(vec3 value, vec3 scale, vec3 even) {
  return vec3(trillium_scaled(value.x, scale.x, even.x), trillium_scaled(value.y, scale.y, even.y),
              trillium_scaled(value.z, scale.z, even.z));
}

void trillium_root_light_means(out vec3 means[20]) {
  vec3 raw = vec3(0.0);
  float area = 0.0;
  uint span = trillium_basis_info.level > 0u ? trillium_haar_nodes[0].child_span : 0u;
  bool fine = trillium_basis_info.level > 0u && span >= trillium_fine_light_span();
  for (uint r = 0u; r < 20u; ++r) {
    vec4 ca = trillium_basis_roots[r].centre_area;
    uint w = r * trillium_basis_info.wavelet_root_span;
    vec3 m = vec3(0.0);
    for (uint c = 0u; c < 4u; ++c) {
      vec4 cc = trillium_locate[TRILLIUM_LOCATE_ROOT_CHILDREN + 4u * r + c];
      vec3 cm = fine ? trillium_fine_remainder(w + 1u + c * span) : trillium_remainder_lookup(cc);
      m = m + cm * cc.w;
    }
    m = m / ca.w;
    means[r] = m;
    raw = raw + m * ca.w;
    area = area + ca.w;
  }
  vec3 total = light_sources[0].xyz;
  vec3 s = trillium_mass_scale(total, raw);
  vec3 even = total / area;
  for (uint r = 0u; r < 20u; ++r) means[r] = trillium_scaled(means[r], s, even);
}

// Wavelet node w with mean `mean`: its coefficients (f0, f1, f2) and child `pick`'s mean.
void trillium_node_light(uint w, vec3 mean, uint pick, out vec3 f0, out vec3 f1, out vec3 f2,
                         out vec3 picked) {
  vec3 raw = vec3(0.0), chosen = vec3(0.0);
  float area = 0.0;
  f0 = vec3(0.0);
  f1 = vec3(0.0);
  f2 = vec3(0.0);
  uint span = trillium_haar_nodes[w].child_span;
  bool fine = span >= trillium_fine_light_span();
  for (uint c = 0u; c < 4u; ++c) {
    vec4 ca = trillium_lookup_nodes[w].child[c];
    vec4 p = trillium_haar_nodes[w].psi[c];
    vec3 cm = fine ? trillium_fine_remainder(w + 1u + c * span) : trillium_remainder_lookup(ca);
    raw = raw + cm * ca.w;
    area = area + ca.w;
    f0 = f0 + cm * (p.x * ca.w);
    f1 = f1 + cm * (p.y * ca.w);
    f2 = f2 + cm * (p.z * ca.w);
    if (c == pick) chosen = cm;
  }
  vec3 s = trillium_mass_scale(mean * area, raw);
  f0 = trillium_scaled(f0, s, vec3(0.0));
  f1 = trillium_scaled(f1, s, vec3(0.0));
  f2 = trillium_scaled(f2, s, vec3(0.0));
  picked = trillium_scaled(chosen, s, mean);
}

// trillium_side() is render_rotation.glsl's (the same plane test as the Hopf grid's location).
uint trillium_locate_root(vec3 p) {
  uint best_root = 0u;
  float best = -1.0e38;
  for (uint r = 0u; r < 20u; ++r) {
    float m = min(trillium_side(trillium_locate[3u * r], p),
                  min(trillium_side(trillium_locate[3u * r + 1u], p),
                      trillium_side(trillium_locate[3u * r + 2u], p)));
    if (m >= 0.0) return r;
    if (m > best) {
      best = m;
      best_root = r;
    }
  }
  return best_root;
}

uint trillium_locate_child(uint w, vec3 p) {
  uint at = TRILLIUM_LOCATE_INNER + 3u * w;
  if (trillium_side(trillium_locate[at], p) < 0.0) return 0u;
  if (trillium_side(trillium_locate[at + 1u], p) < 0.0) return 1u;
  if (trillium_side(trillium_locate[at + 2u], p) < 0.0) return 2u;
  return 3u;
}

struct TrilliumSourceLeaves {
  int count;
  uint root[TRILLIUM_MAX_LIGHT_SOURCES];
  uint node[TRILLIUM_MAX_LIGHT_SOURCES];
  uint child[TRILLIUM_MAX_LIGHT_SOURCES];
  vec3 power[TRILLIUM_MAX_LIGHT_SOURCES];
  vec3 lambert[TRILLIUM_MAX_LIGHT_SOURCES];
  float v[TRILLIUM_MAX_LIGHT_SOURCES];
  vec3 h[TRILLIUM_MAX_LIGHT_SOURCES];
  int leaf[TRILLIUM_MAX_LIGHT_SOURCES];  // by source (packed order): the leaf holding it
};

// `lambert_rotation`: the frame whose normal the Lambert sums take (light_tree.h).
void trillium_locate_sources(mat3 rotation, mat3 lambert_rotation, out TrilliumSourceLeaves s) {
  s.count = 0;
  int n = min(int(light_sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES);
  uint level = trillium_basis_info.level;
  for (int i = 0; i < n; ++i) {
    vec3 d = light_sources[1 + 2 * i].xyz;
    vec3 power = light_sources[2 + 2 * i].xyz;
    vec3 p = vec3(dot(rotation[0], d), dot(rotation[1], d), dot(rotation[2], d));
    uint r = trillium_locate_root(p);
    uint node = TRILLIUM_END_OF_LIST, child = 0u;
    if (level > 0u) {
      uint w = r * trillium_basis_info.wavelet_root_span;
      for (uint lv = 0u; lv < level; ++lv) {
        uint c = trillium_locate_child(w, p);
        if (lv + 1u == level) {
          node = w;
          child = c;
        } else {
          w = w + 1u + c * trillium_haar_nodes[w].child_span;
        }
      }
    }
    int at = 0;
    while (at < s.count && !(s.root[at] == r && s.node[at] == node && s.child[at] == child)) ++at;
    if (at == s.count) {
      s.root[at] = r;
      s.node[at] = node;
      s.child[at] = child;
      s.power[at] = vec3(0.0);
      s.lambert[at] = vec3(0.0);
      s.count += 1;
    }
    s.leaf[i] = at;
    s.power[at] = s.power[at] + power;
    s.lambert[at] = s.lambert[at] + trillium_lambert_from_source(lambert_rotation, d, power);
  }
}

#endif  // TRILLIUM_RENDER_LIGHT_GLSL
