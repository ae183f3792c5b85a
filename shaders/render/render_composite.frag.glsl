// The composite of runtime/embed (docs/embedding.md): the last frame, resolved, written into the
// caller's framebuffer with the caller's depth, one full-screen triangle over the caller's
// viewport per pass (render_fullscreen.vert.glsl).
//
// Depth: the id pass stores near / (d . f) per sample (reversed, infinite far; 0: no triangle).
// A pixel's depth is its nearest sample's, d . f = near / stored, i.e. eye z = -(d . f); the
// caller's projection maps it (z_clip = P22 z + P32, w_clip = P23 z + P33: the only terms of a
// symmetric perspective that z reaches), and the caller's clip depth mode and depth range map
// NDC to window depth, exactly as they would map the caller's own triangles. A pixel beyond the
// caller's near or far plane is discarded, as the caller's geometry there would be clipped.
//
// Pass 0 (object): pixels with coverage, depth-tested with the caller's glDepthFunc, depth
// written. Pass 1 (background, environment only): pixels without coverage at the caller's far
// depth, where the caller's depth buffer still holds it (depth func LEQUAL or GEQUAL).
#version 450 core

#include "tonemap.glsl"

layout(binding = 0) uniform sampler2D u_image;  // resolved linear RGBA, A = coverage
layout(binding = 1) uniform sampler2D u_depth;  // the id pass's depth, N W x N H
uniform ivec2 u_origin;     // the viewport's lower-left corner
uniform int u_samples;      // N
uniform int u_flip;         // 1: the caller's clip origin is GL_UPPER_LEFT
uniform int u_pass;         // 0 object, 1 background
uniform float u_near;       // the id pass's near plane
uniform vec4 u_projection;  // (P22, P32, P23, P33) of the caller's projection
uniform vec4 u_window;      // (NDC z minimum: -1 or 0, depth range near, far, background depth)
uniform int u_display;      // 1: exposure, tone mapper and sRGB (tonemap.glsl)
uniform int u_mapper;
uniform float u_exposure;
layout(location = 0) out vec4 o_color;

// The largest stored depth (the nearest sample) of the pixel's N x N samples; 0: none covered.
float nearest_sample(ivec2 p) {
  float d = 0.0;
  for (int b = 0; b < u_samples; ++b) {
    for (int a = 0; a < u_samples; ++a)
      d = max(d, texelFetch(u_depth, p * u_samples + ivec2(a, b), 0).r);
  }
  return d;
}

// Window depth of eye depth `dist` (= d . f) in the caller's convention; < 0: clipped.
float caller_depth(float dist) {
  float z = -dist;
  float ndc = (u_projection.x * z + u_projection.y) / (u_projection.z * z + u_projection.w);
  if (ndc < u_window.x || ndc > 1.0) return -1.0;
  float t = u_window.x < 0.0 ? 0.5 * ndc + 0.5 : ndc;
  return u_window.y + (u_window.z - u_window.y) * t;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
  ivec2 size = textureSize(u_image, 0);
  if (u_flip != 0) p.y = size.y - 1 - p.y;
  float stored = nearest_sample(p);
  if (u_pass == 0) {
    if (stored <= 0.0) discard;
    float depth = caller_depth(u_near / stored);
    if (depth < 0.0) discard;
    gl_FragDepth = depth;
  } else {
    if (stored > 0.0) discard;
    gl_FragDepth = u_window.w;
  }
  vec4 c = texelFetch(u_image, p, 0);
  o_color = u_display != 0 ? vec4(trillium_display_encode(c.rgb, u_mapper, u_exposure), 1.0) : c;
}
