// The id pass: triangle index + 1 (0 stays the background).
#version 450 core

layout(location = 0) out uint o_id;

void main() { o_id = uint(gl_PrimitiveID) + 1u; }
