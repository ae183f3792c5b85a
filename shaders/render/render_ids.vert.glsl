// The id pass: every triangle of the scene in one draw of 3 x triangle-count vertices, fetched
// from the scene buffers. The projection is the camera convention of render_layout.h's frame
// (x_ndc = (d . r) / ((d . f) tan(fov_x / 2)), likewise y), with reversed, infinite-far depth:
// z_clip = near, w = d . f (glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE), depth test GREATER),
// so a fragment's depth is near / (d . f). runtime/cpu/rasterizer.cpp does the same.
#version 450 core

#include "render_scene.glsl"

uniform float u_near;

void main() {
  uint tri = uint(gl_VertexID) / 3u;
  uint corner = uint(gl_VertexID) % 3u;
  uvec4 t = triangles[tri];
  uint v = corner == 0u ? t.x : (corner == 1u ? t.y : t.z);
  vec3 d = vertices[v].position.xyz - frame.camera_position.xyz;
  float xc = dot(d, frame.camera_right.xyz);
  float yc = dot(d, frame.camera_up.xyz);
  float zc = dot(d, frame.camera_forward.xyz);
  gl_Position = vec4(xc / frame.image.x, yc / frame.image.y, u_near, zc);
}
