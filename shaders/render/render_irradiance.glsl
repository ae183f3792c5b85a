// What a Lambert lobe receives unoccluded, for the occlusion form of both wavelet modes,
// mirrored by unoccluded_irradiance() in runtime/cpu/light_tree.cpp: the remainder's irradiance
// map (runtime/lighting/irradiance_map.h) and the compact sources of the prefiltered map's split
// (RenderFrame.light.z takes it to the surface factor's units; 0 without a prefiltered map).
#ifndef TRILLIUM_RENDER_IRRADIANCE_GLSL
#define TRILLIUM_RENDER_IRRADIANCE_GLSL

// The sources as lighting::SplitEnvironment::packed() lays them out, R's irradiance map, and R
// itself (the lookup mode's light and the glossy occlusion form read it).
layout(std430, binding = TRILLIUM_RENDER_BINDING_SOURCES) readonly restrict buffer TrilliumSources {
  vec4 light_sources[];
};
layout(binding = TRILLIUM_UNIT_IRRADIANCE) uniform sampler2D u_irradiance;
layout(binding = TRILLIUM_UNIT_REMAINDER) uniform sampler2D u_remainder;
layout(binding = TRILLIUM_UNIT_REMAINDER_ABOVE) uniform sampler2D u_remainder_above;

// What a Lambert lobe of unit weight at the local normal rotation[2] receives from a source of
// `power` in direction d: power x max(n . d, 0) / pi (render_light.glsl's located sources add the
// same terms, so that a fully occluded source cancels).
vec3 trillium_lambert_from_source(mat3 rotation, vec3 d, vec3 power) {
  float c = dot(rotation[2], d);
  return c > 0.0 ? power * (c * TRILLIUM_INV_PI) : vec3(0.0);
}

// R's irradiance map at the local normal, bilinear, plus every source's power x max(n . d, 0) /
// pi, exactly.
vec3 trillium_unoccluded_irradiance(mat3 rotation) {
  vec3 n = rotation[2];
  vec3 e = trillium_octa_bilinear(u_irradiance, 0, trillium_octa_uv(n));
  int count = min(int(light_sources[0].w), TRILLIUM_MAX_LIGHT_SOURCES);
  for (int i = 0; i < count; ++i) {
    e = e + trillium_lambert_from_source(rotation, light_sources[1 + 2 * i].xyz,
                                         light_sources[2 + 2 * i].xyz);
  }
  return e;
}

#endif
