// Display of the resolved linear image: exposure, tone mapper, sRGB (tonemap.glsl), letterboxed
// into the window by the viewport the caller sets.
#version 450 core

#include "tonemap.glsl"

layout(binding = 0) uniform sampler2D u_image;
uniform ivec2 u_origin;
uniform int u_mapper;
uniform float u_exposure;
layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
  vec3 c = texelFetch(u_image, p, 0).rgb;
  o_color = vec4(trillium_display_encode(c, u_mapper, u_exposure), 1.0);
}
