#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 tint;
    float glow;
    float lantern_passCount;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;

void main()
{
    gl_Position = globals.worldViewProj * a_POSITION0;
    v_TEXCOORD0 = a_TEXCOORD0;
}

