// The packed scene and the frame block of render_layout.h, as the shading passes read them
// (runtime/cpu/kernel_data.h holds the same arrays for the CPU evaluator).
#ifndef TRILLIUM_RENDER_SCENE_GLSL
#define TRILLIUM_RENDER_SCENE_GLSL

#include "gpu_layout.h"
#include "render_layout.h"

layout(std140, binding = TRILLIUM_RENDER_UBO_FRAME) uniform TrilliumRenderFrame { RenderFrame frame; };

layout(std430, binding = TRILLIUM_RENDER_BINDING_VERTICES) readonly restrict buffer TrilliumVertices {
  RenderVertex vertices[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_TRIANGLES) readonly restrict buffer TrilliumTriangles {
  uvec4 triangles[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_RECORDS) readonly restrict buffer TrilliumRecords {
  uvec4 records[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_WORDS) readonly restrict buffer TrilliumWords {
  uint words[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_LIGHT_FLOATS) readonly restrict buffer TrilliumLightFloats {
  float light_floats[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_LIGHT_RECORDS) readonly restrict buffer TrilliumLightRecords {
  vec4 light_records[];
};

float trillium_word_float(uint w) { return uintBitsToFloat(words[w]); }

vec3 trillium_light_vec3(uint f) {
  return vec3(light_floats[f], light_floats[f + 1u], light_floats[f + 2u]);
}

#endif  // TRILLIUM_RENDER_SCENE_GLSL
